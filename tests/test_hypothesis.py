"""Property-based tests of the Python API, with hypothesis (docs/errors.md).

Random arms, and arrays of random shapes, dtypes and memory layouts (Fortran
order, non-contiguous, negative strides, read-only, big-endian), with NaN
and infinities, go into every array-taking method of ``Arm``. Each call must
either return the same result as the same values given as a C-order float64
array, or raise a subclass of :class:`hyperarm.HyperarmError` with a message;
never another exception, never a crash. Randomly mutated URDF files, task
files and waypoint CSV files give a result or a ``ConfigError``.

The default run is short (``derandomize``: the same examples every run);
``HYPOTHESIS_PROFILE=long`` explores with many more random examples.
See docs/errors.md.
"""

from __future__ import annotations

import math
import os
import pathlib

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import hyperarm as ha  # noqa: E402

settings.register_profile(
    "ci",
    max_examples=40,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    database=None,
)
settings.register_profile(
    "long",
    max_examples=1000,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"

# ---------------------------------------------------------------- strategies

FLOATS = st.one_of(
    st.floats(-4.0, 4.0),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, math.pi, -math.pi, 1e300, -1e300, 5e-324, np.nan, np.inf]),
)


@st.composite
def rotations(draw):
    axis = np.array(draw(st.lists(st.floats(-1, 1), min_size=3, max_size=3)))
    n = np.linalg.norm(axis)
    axis = np.array([0.0, 0.0, 1.0]) if n < 1e-3 else axis / n
    ang = draw(st.floats(-math.pi, math.pi))
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(ang) * k + (1 - math.cos(ang)) * (k @ k)


@st.composite
def arms(draw, max_segments=4, max_sub=6):
    n = draw(st.integers(1, max_segments))
    kw = {"segments": n}
    if draw(st.booleans()):
        kw["subsegments"] = draw(st.integers(1, max_sub))
    else:
        kw["subsegments"] = draw(st.lists(st.integers(1, max_sub), min_size=n, max_size=n))
    if draw(st.booleans()):
        kw["link_length"] = draw(st.floats(0.02, 1.0))
    else:
        kw["link_length"] = draw(st.lists(st.floats(0.02, 1.0), min_size=n, max_size=n))
    if draw(st.booleans()):
        kw["joint_limit_deg"] = draw(st.floats(0.0, 85.0))
    else:
        lim = np.array(draw(st.lists(st.floats(-1.5, 1.5), min_size=4 * n, max_size=4 * n)))
        lim = np.sort(lim.reshape(n, 2, 2), axis=2)
        kw["joint_limits"] = lim
    if draw(st.booleans()):
        base = np.eye(4)
        base[:3, :3] = draw(rotations())
        base[:3, 3] = draw(st.lists(st.floats(-3, 3), min_size=3, max_size=3))
        kw["base"] = base
    return ha.Arm(**kw)


DTYPES = [
    np.float64,
    np.float32,
    np.float16,
    np.int64,
    np.int32,
    np.uint8,
    np.dtype(">f8"),
    np.bool_,
    np.complex128,
    object,
]


@st.composite
def arrays(draw, shape):
    """An array of `shape` with random values, dtype and layout."""
    size = int(np.prod(shape)) if shape else 1
    values = np.array(draw(st.lists(FLOATS, min_size=size, max_size=size)), dtype=np.float64)
    values = values.reshape(shape)
    dtype = draw(st.sampled_from(DTYPES))
    with np.errstate(all="ignore"):
        if np.dtype(dtype).kind in "iub":
            a = np.nan_to_num(values, nan=0.0, posinf=3.0, neginf=-3.0)
            a = np.clip(a, 0 if np.dtype(dtype).kind == "u" else -100, 100).astype(dtype)
        else:
            a = values.astype(dtype)
    layout = draw(st.sampled_from(["c", "f", "strided", "reversed", "readonly", "list"]))
    if layout == "f":
        a = np.asfortranarray(a)
    elif layout == "strided" and a.ndim >= 1:
        big = np.zeros(a.shape[:-1] + (2 * a.shape[-1],), dtype=a.dtype)
        big[..., ::2] = a
        a = big[..., ::2]
    elif layout == "reversed" and a.ndim >= 1:
        a = np.ascontiguousarray(a[..., ::-1])[..., ::-1]
    elif layout == "readonly":
        a = a.copy()
        a.setflags(write=False)
    elif layout == "list":
        return a.tolist()
    return a


@st.composite
def inputs_for(draw, core):
    """An input for a method whose items have shape `core`: usually the right
    shape (one item or a batch), sometimes any shape or not an array at all."""
    kind = draw(st.integers(0, 9))
    if kind <= 4:
        shape = tuple(core)
    elif kind <= 6:
        shape = (draw(st.integers(0, 4)), *core)
    elif kind == 7:
        shape = tuple(draw(st.lists(st.integers(0, 5), min_size=0, max_size=4)))
    else:
        return draw(
            st.sampled_from(
                [None, "abc", 1.5, [], [[1.0], [1.0, 2.0]], {"a": 1}, [["x", "y"]], b"\x00"]
            )
        )
    return draw(arrays(shape))


def _methods(arm):
    n, m, axes, k = arm.segments, arm.dof, arm.axis_count, arm.cables_per_segment
    return {
        "fk": ((m,), arm.fk),
        "jacobian": ((m,), arm.jacobian),
        "joint_angles": ((m,), arm.joint_angles),
        "segment_frames": ((m,), arm.segment_frames),
        "fk_joints": ((n, 2), arm.fk_joints),
        "joint_jacobian": ((n, 2), arm.joint_jacobian),
        "equivalent": ((n, 2), arm.equivalent),
        "joint_frames": ((n, 2), arm.joint_frames),
        "real_segment_frames": ((n, 2), arm.real_segment_frames),
        "expand": ((n, 2), arm.expand),
        "check_limits": ((n, 2), arm.check_limits),
        "fk_chain": ((axes,), arm.fk_chain),
        "fk_chain_dh": ((axes,), arm.fk_chain_dh),
        "cable_lengths": ((n, 2), arm.cable_lengths),
        "cable_displacements": ((n, 2), arm.cable_displacements),
        "cable_jacobian": ((n, 2), arm.cable_jacobian),
        "motor_angles": ((n, 2), arm.motor_angles),
        "joint_angles_from_cables": ((n, k), arm.joint_angles_from_cables),
    }


METHODS = sorted(_methods(ha.Arm.paper()))


def _as_c_float64(x):
    """The same values as a C-order float64 array, or None if they are not numbers
    (what numpy makes of them is not of a real kind: bools, strings, None)."""
    try:
        with np.errstate(all="ignore"):
            kind = np.asarray(x).dtype.kind
            if kind not in "fiu":
                return None
            return np.array(x, dtype=np.float64, order="C")  # keeps 0-d as 0-d
    except (TypeError, ValueError):
        return None


def _check_error(e: BaseException):
    assert isinstance(e, ha.HyperarmError), f"{type(e).__name__}: {e}"
    assert not isinstance(e, ha.InternalError), f"internal error: {e}"
    assert str(e).strip(), f"{type(e).__name__} without a message"


def _same(a, b):
    if isinstance(a, tuple):
        assert isinstance(b, tuple) and len(a) == len(b)
        for x, y in zip(a, b):
            _same(x, y)
        return
    if a is None:
        assert b is None
        return
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


def _call(fn, x):
    try:
        return True, fn(x)
    except Exception as e:  # noqa: BLE001 - the point is to catch everything
        _check_error(e)
        return False, e


# ------------------------------------------------------------- the array API


@pytest.mark.parametrize("method", METHODS)
@given(data=st.data())
def test_any_array_gives_the_c_order_result_or_a_typed_error(method, data):
    arm = data.draw(arms(), label="arm")
    core, fn = _methods(arm)[method]
    x = data.draw(inputs_for(core), label="x")
    ok, got = _call(fn, x)
    ref_in = _as_c_float64(x)
    if ref_in is None:
        assert not ok, f"{method} accepted {x!r}"
        assert isinstance(got, ha.DTypeError), got
        return
    ok_ref, ref = _call(fn, ref_in)
    assert ok == ok_ref, f"{method}: layout changed the outcome: {got!r} vs {ref!r}"
    if ok:
        _same(got, ref)
        if isinstance(got, np.ndarray):
            assert got.dtype == np.float64 and got.flags.c_contiguous
            assert np.all(np.isfinite(got)), f"{method} returned non-finite values"
    else:
        assert type(got) is type(ref) and str(got) == str(ref)
        if not np.all(np.isfinite(ref_in)) and ref_in.size and ref_in.shape[-len(core) :] == core:
            if ref_in.ndim in (len(core), len(core) + 1):
                assert isinstance(got, ha.NonFiniteError), got


@given(data=st.data())
def test_batches_equal_single_calls(data):
    arm = data.draw(arms(), label="arm")
    k = data.draw(st.integers(1, 5))
    q = np.array(
        data.draw(st.lists(st.floats(-3, 3), min_size=k * arm.dof, max_size=k * arm.dof))
    ).reshape(k, arm.dof)
    for name in ("fk", "jacobian", "joint_angles"):
        fn = getattr(arm, name)
        batch = fn(q)
        for i in range(k):
            np.testing.assert_array_equal(batch[i], fn(q[i]))
    theta = arm.joint_angles(q)
    for name in ("fk_joints", "joint_jacobian", "equivalent", "cable_lengths"):
        fn = getattr(arm, name)
        batch = fn(theta)
        for i in range(k):
            np.testing.assert_array_equal(batch[i], fn(theta[i]))


@given(data=st.data())
def test_two_argument_methods(data):
    arm = data.draw(arms(), label="arm")
    core = (arm.segments, 2)
    for fn in (arm.cable_velocities, arm.motor_speeds):
        a = data.draw(inputs_for(core))
        b = data.draw(inputs_for(core))
        ok, got = _call(lambda x: fn(x, b), a)  # noqa: B023
        ra, rb = _as_c_float64(a), _as_c_float64(b)
        if ra is None or rb is None:
            assert not ok
            continue
        ok_ref, ref = _call(lambda x: fn(x, rb), ra)  # noqa: B023
        assert ok == ok_ref
        if ok:
            _same(got, ref)


# ----------------------------------------------------------- arm construction

ANY = st.one_of(
    FLOATS,
    st.integers(-10, 400),
    st.none(),
    st.text(max_size=3),
    st.lists(FLOATS, max_size=4),
    st.lists(st.integers(-2, 300), max_size=4),
)


@given(
    segments=st.one_of(st.integers(-3, 300), st.just(5)),
    subsegments=ANY,
    link_length=ANY,
    joint_limit_deg=st.one_of(FLOATS, st.just(15.0)),
    joint_limits=st.one_of(st.none(), st.none(), ANY),
    base=st.one_of(st.none(), st.none(), ANY),
    cables=st.one_of(
        st.none(),
        st.dictionaries(
            st.sampled_from(["count", "hole_radius", "offset", "h1", "h2", "drum_radius", "bad"]),
            ANY,
            max_size=3,
        ),
    ),
)
def test_arm_construction_gives_an_arm_or_a_typed_error(
    segments, subsegments, link_length, joint_limit_deg, joint_limits, base, cables
):
    kw = {
        "segments": segments,
        "subsegments": subsegments,
        "link_length": link_length,
        "joint_limit_deg": joint_limit_deg,
        "joint_limits": joint_limits,
        "base": base,
        "cables": cables,
    }
    try:
        arm = ha.Arm(**kw)
    except Exception as e:  # noqa: BLE001
        _check_error(e)
        return
    assert 1 <= arm.segments <= ha.MAX_SEGMENTS
    t = arm.fk(np.zeros(arm.dof))
    assert np.all(np.isfinite(t))
    assert np.all(np.isfinite(arm.cable_rest_lengths()))


# ----------------------------------------------------------------- URDF import


def _mutate_xml(draw, text: str) -> bytes:
    """A few random edits of an XML text: attribute values, deleted or doubled
    lines, truncation, random bytes, renamed tags."""
    lines = text.splitlines(keepends=True)
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.integers(0, 6))
        i = draw(st.integers(0, len(lines) - 1))
        line = lines[i]
        if op == 0 and '"' in line:  # change one attribute value
            parts = line.split('"')
            j = draw(st.integers(0, len(parts) // 2 - 1)) * 2 + 1 if len(parts) >= 3 else None
            if j is not None:
                parts[j] = draw(
                    st.sampled_from(
                        [
                            "",
                            "nan",
                            "inf",
                            "-1",
                            "0",
                            "1e999",
                            "1 2",
                            "0 0 0",
                            "1 0 0",
                            "0 1 0",
                            "0 0 1",
                            "x",
                            "0.3 0.2 0.1",
                            "s1_j1_pitch",
                            "base",
                            "continuous",
                            "prismatic",
                            "fixed",
                            "end_effector",
                            "1e300 1e300 1e300",
                        ]
                    )
                )
                lines[i] = '"'.join(parts)
        elif op == 1:
            del lines[i]
        elif op == 2:
            lines.insert(i, line)
        elif op == 3:
            lines[i] = line.replace("joint", "jiont", 1)
        elif op == 4:
            lines[i] = line.replace("link", "lnk", 1)
        elif op == 5 and len(lines) > 2:
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        if not lines:
            lines = [""]
    data = "".join(lines).encode()
    if draw(st.integers(0, 5)) == 0:
        data = data[: draw(st.integers(0, len(data)))]
    if draw(st.integers(0, 5)) == 0:
        pos = draw(st.integers(0, len(data)))
        data = data[:pos] + draw(st.binary(min_size=1, max_size=8)) + data[pos:]
    return data


@settings(max_examples=60)
@given(data=st.data())
def test_urdf_import_of_mutated_files(data, tmp_path_factory):
    arm = data.draw(arms(max_segments=3, max_sub=3), label="arm")
    text = arm.to_urdf()
    blob = _mutate_xml(data.draw, text)
    path = tmp_path_factory.mktemp("urdf") / "arm.urdf"
    path.write_bytes(blob)
    try:
        got = ha.Arm.from_urdf(path)
    except ha.ConfigError as e:
        assert str(e).startswith(str(path)), e
        return
    except Exception as e:  # noqa: BLE001
        raise AssertionError(f"{type(e).__name__}: {e}") from e
    assert isinstance(got, ha.Arm)
    assert np.all(np.isfinite(got.fk(np.zeros(got.dof))))


@settings(max_examples=20)
@given(data=st.data())
def test_urdf_round_trip_of_random_arms(data, tmp_path_factory):
    arm = data.draw(arms(max_segments=3, max_sub=4), label="arm")
    path = tmp_path_factory.mktemp("urdf") / "arm.urdf"
    arm.to_urdf(path)
    back = ha.Arm.from_urdf(path)
    assert back.subsegments == arm.subsegments
    np.testing.assert_allclose(back.link_lengths, arm.link_lengths, rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.joint_limits, arm.joint_limits, rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.base, arm.base, rtol=0, atol=1e-12)


# ------------------------------------------------- task files and waypoint CSV

config = pytest.importorskip("hyperarm.config")
hpaths = pytest.importorskip("hyperarm.paths")

TOML_VALUES = [
    "0",
    "-1",
    "1e400",
    "nan",
    "inf",
    '"x"',
    '"arc"',
    '"line"',
    '"waypoints"',
    "true",
    "[]",
    "[1, 2]",
    "[0.0, 0.0, 0.0]",
    "[1.0, 0.0, 0.0]",
    "{}",
    "1.5",
    "100000000000",
    '"eq29"',
    '"joint"',
    '"pinv"',
]
KEYS = sorted({k.split(".")[-1] for table in config.SCHEMA.values() for k in table} | {"bogus"})


def _mutate_toml(draw, text: str) -> str:
    lines = text.splitlines()
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.integers(0, 4))
        i = draw(st.integers(0, max(0, len(lines) - 1)))
        if op == 0 and lines and "=" in lines[i]:
            key = lines[i].split("=")[0]
            lines[i] = f"{key}= {draw(st.sampled_from(TOML_VALUES))}"
        elif op == 1 and lines:
            del lines[i]
        elif op == 2:
            lines.insert(i, f"{draw(st.sampled_from(KEYS))} = {draw(st.sampled_from(TOML_VALUES))}")
        elif op == 3:
            lines.insert(i, draw(st.sampled_from(["[arm]", "[path]", "[solver]", "[x]", "[[a]]"])))
        elif op == 4 and lines:
            lines[i] = lines[i][: draw(st.integers(0, len(lines[i])))]
    return "\n".join(lines) + "\n"


@pytest.mark.skipif(not (EXAMPLES / "paper.toml").exists(), reason="no example task file")
@settings(max_examples=80)
@given(data=st.data())
def test_task_file_parsing_of_mutated_files(data):
    name = data.draw(st.sampled_from(sorted(p.name for p in EXAMPLES.glob("*.toml"))))
    text = _mutate_toml(data.draw, (EXAMPLES / name).read_text())
    try:
        task = config.parse_task(text, source="mutated.toml", base_dir=EXAMPLES)
    except ha.ConfigError as e:
        assert str(e).startswith("mutated.toml"), e
        return
    except Exception as e:  # noqa: BLE001
        raise AssertionError(f"{type(e).__name__}: {e}\n{text}") from e
    # a task that parses builds an arm and a path, or says why not
    for build in (config.build_arm, config.build_path):
        try:
            build(task)
        except (ha.ConfigError, ha.InputFileNotFoundError) as e:
            assert str(e).strip()
        except Exception as e:  # noqa: BLE001
            raise AssertionError(f"{build.__name__}: {type(e).__name__}: {e}\n{text}") from e


CELLS = st.one_of(
    st.floats(-2, 2).map(repr),
    st.sampled_from(["", " ", "nan", "inf", "-inf", "1e999", "x", "1,2", '"3"', "0x10", "1_0"]),
)


@settings(max_examples=80)
@given(
    header=st.sampled_from(["x,y,z", "x,y,z,ax,ay,az", "x,y", "a,b,c", "", "x, y, z", "z,y,x"]),
    rows=st.lists(st.lists(CELLS, min_size=0, max_size=7), min_size=0, max_size=6),
    tail=st.sampled_from(["", "\n", "\n\n", "\r\n", "\x00", "\ufeff"]),
    direction=st.sampled_from(["tangent", (1.0, 0.0, 0.0), (0.0, 0.0, 0.0)]),
)
def test_waypoint_csv_reading(header, rows, tail, direction, tmp_path_factory):
    text = header + "\n" + "\n".join(",".join(r) for r in rows) + tail
    path = tmp_path_factory.mktemp("csv") / "w.csv"
    path.write_text(text, encoding="utf-8")
    try:
        p = hpaths.read_waypoints(path, direction=direction)
    except ha.ConfigError as e:
        assert str(path) in str(e), e
        return
    except ha.HyperarmError as e:  # e.g. a zero fixed direction: a typed error too
        assert isinstance(e, ValueError) and str(e).strip()
        return
    except Exception as e:  # noqa: BLE001
        raise AssertionError(f"{type(e).__name__}: {e}\n{text!r}") from e
    assert np.all(np.isfinite(p.positions)) and len(p.positions) >= 2
    norms = np.linalg.norm(p.directions, axis=1)
    np.testing.assert_allclose(norms, 1.0, atol=1e-12)
