"""Statics: gravity torques and inverse dynamics against Pinocchio on hyperarm's
own URDF (with mimic joints and without), cable tensions held in MuJoCo with
the exported tendons, the mass model through the URDF, and bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hyperarm as ha
from hyperarm.interop import export

pin = pytest.importorskip("pinocchio")  # a declared test dependency


def _arm():
    """The paper's arm with one heavier segment, an off-axis centre and a full inertia."""
    inertia = np.array([[2e-4, 1e-5, -2e-5], [1e-5, 3e-4, 3e-5], [-2e-5, 3e-5, 1.5e-4]])
    base = ha.Arm.paper()
    masses = list(base.link_masses)
    masses[2] = 0.2
    coms = np.array(base.link_coms)
    coms[2] = [0.004, -0.003, 0.04]
    inertias = np.array(base.link_inertias)
    inertias[2] = inertia
    return ha.Arm(link_mass=masses, link_com=coms, link_inertia=inertias)


PAYLOAD = {"mass": 0.3, "com": [0.01, -0.02, 0.03], "inertia": np.diag([1e-3, 2e-3, 1.5e-3])}


def _pin_model(arm, tmp_path, mimic, payload=None):
    path = tmp_path / f"arm_{mimic}.urdf"
    arm.to_urdf(path)
    model = (
        pin.buildModelFromUrdf(str(path), mimic=True)
        if mimic
        else pin.buildModelFromUrdf(str(path))
    )
    if payload is not None:
        last = model.njoints - 1
        L = arm.link_lengths[-1]
        lever = np.array([0.0, 0.0, L]) + np.asarray(payload["com"])
        model.inertias[last] = model.inertias[last] + pin.Inertia(
            payload["mass"], lever, np.asarray(payload["inertia"])
        )
    return model


def _ids(model, arm, mimic):
    """Pinocchio's joint ids of hyperarm's coordinates: every axis in DH-table
    order, or the active axes ``s{i}_j1_pitch``, ``s{i}_j1_yaw`` (theta_i1, theta_i2)."""
    if mimic:
        names = [f"s{i}_j1_{k}" for i in range(1, arm.segments + 1) for k in ("pitch", "yaw")]
    else:
        names = export.joint_names(arm)
    return [model.joints[model.getJointId(n)] for n in names]


def _to_pin(model, arm, mimic, values, kind="q"):
    """hyperarm's coordinates (active pairs or axis values) as Pinocchio's q or v."""
    out = pin.neutral(model) if kind == "q" else np.zeros(model.nv)
    for j, v in zip(_ids(model, arm, mimic), np.asarray(values).ravel()):
        out[j.idx_q if kind == "q" else j.idx_v] = v
    return out


def _from_pin(model, arm, mimic, tau):
    return np.array([tau[j.idx_v] for j in _ids(model, arm, mimic)])


def _rel(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(np.max(np.abs(b)), 1e-300)


def _thetas(arm, count, seed):
    rng = np.random.default_rng(seed)
    lim = np.asarray(arm.joint_limits)
    return [rng.uniform(lim[:, :, 0], lim[:, :, 1]) for _ in range(count)]


@pytest.mark.parametrize("payload", [None, PAYLOAD])
def test_axis_gravity_torques_are_pinocchios_generalized_gravity(tmp_path, payload):
    arm = _arm()
    model = _pin_model(arm, tmp_path, False, payload)
    data = model.createData()
    assert model.nq == arm.axis_count
    for theta in _thetas(arm, 5, 1):
        q = _to_pin(model, arm, False, arm.expand(theta))
        ours = arm.axis_gravity_torques(theta, payload)
        theirs = _from_pin(model, arm, False, pin.computeGeneralizedGravity(model, data, q))
        assert _rel(ours, theirs) < 1e-9


@pytest.mark.parametrize("payload", [None, PAYLOAD])
def test_active_gravity_torques_are_pinocchios_with_mimic_joints(tmp_path, payload):
    arm = _arm()
    model = _pin_model(arm, tmp_path, True, payload)
    data = model.createData()
    assert model.nv == arm.dof
    for theta in _thetas(arm, 5, 2):
        q = _to_pin(model, arm, True, theta)
        ours = arm.gravity_torques(theta, payload).ravel()
        theirs = _from_pin(model, arm, True, pin.computeGeneralizedGravity(model, data, q))
        assert _rel(ours, theirs) < 1e-9


def test_batched_gravity_torques_are_the_single_calls():
    arm = _arm()
    thetas = np.array(_thetas(arm, 300, 3))
    many = arm.gravity_torques(thetas, PAYLOAD)
    axes = arm.axis_gravity_torques(thetas, PAYLOAD)
    assert many.shape == (300, arm.segments, 2)
    assert axes.shape == (300, arm.axis_count)
    for i in (0, 137, 299):
        assert np.array_equal(many[i], arm.gravity_torques(thetas[i], PAYLOAD))
        assert np.array_equal(axes[i], arm.axis_gravity_torques(thetas[i], PAYLOAD))


@pytest.mark.parametrize("payload", [None, PAYLOAD])
def test_inverse_dynamics_is_pinocchios_rnea(tmp_path, payload):
    arm = _arm()
    full = _pin_model(arm, tmp_path, False, payload)
    mimic = _pin_model(arm, tmp_path, True, payload)
    rng = np.random.default_rng(4)
    for theta in _thetas(arm, 4, 5):
        td = rng.uniform(-1, 1, (arm.segments, 2))
        tdd = rng.uniform(-3, 3, (arm.segments, 2))
        q = _to_pin(full, arm, False, arm.expand(theta))
        v, a = (_to_pin(full, arm, False, arm.expand(x), "v") for x in (td, tdd))
        tau = pin.rnea(full, full.createData(), q, v, a)
        theirs = _from_pin(full, arm, False, tau)
        ours = arm.axis_inverse_dynamics(theta, td, tdd, payload)
        assert _rel(ours, theirs) < 1e-9
        qm = _to_pin(mimic, arm, True, theta)
        vm, am = (_to_pin(mimic, arm, True, x, "v") for x in (td, tdd))
        tau_m = _from_pin(mimic, arm, True, pin.rnea(mimic, mimic.createData(), qm, vm, am))
        assert _rel(arm.inverse_dynamics(theta, td, tdd, payload).ravel(), tau_m) < 1e-9
        # the active level is the virtual work of the axis level (eq. 1)
        active = arm.inverse_dynamics(theta, td, tdd, payload)
        jac = np.zeros((arm.axis_count, arm.dof))
        for c in range(arm.dof):
            e = np.zeros(arm.dof)
            e[c] = 1.0
            jac[:, c] = np.asarray(arm.expand(e.reshape(-1, 2))) - np.asarray(
                arm.expand(np.zeros((arm.segments, 2)))
            )
        assert _rel(active.ravel(), jac.T @ theirs) < 1e-9


def test_batched_inverse_dynamics_are_pinocchios_rnea_and_the_single_calls(tmp_path):
    arm = _arm()
    full = _pin_model(arm, tmp_path, False, PAYLOAD)
    mimic = _pin_model(arm, tmp_path, True, PAYLOAD)
    rng = np.random.default_rng(11)
    thetas = np.array(_thetas(arm, 64, 7))
    td = rng.uniform(-1, 1, thetas.shape)
    tdd = rng.uniform(-3, 3, thetas.shape)
    active = arm.inverse_dynamics(thetas, td, tdd, PAYLOAD)
    axes = arm.axis_inverse_dynamics(thetas, td, tdd, PAYLOAD)
    assert active.shape == (64, arm.segments, 2)
    assert axes.shape == (64, arm.axis_count)
    for i in (0, 5, 31, 63):
        assert np.array_equal(active[i], arm.inverse_dynamics(thetas[i], td[i], tdd[i], PAYLOAD))
        assert np.array_equal(axes[i], arm.axis_inverse_dynamics(thetas[i], td[i], tdd[i], PAYLOAD))
        q = _to_pin(full, arm, False, arm.expand(thetas[i]))
        v, a = (_to_pin(full, arm, False, arm.expand(x[i]), "v") for x in (td, tdd))
        theirs = _from_pin(full, arm, False, pin.rnea(full, full.createData(), q, v, a))
        assert _rel(axes[i], theirs) < 1e-9
        qm = _to_pin(mimic, arm, True, thetas[i])
        vm, am = (_to_pin(mimic, arm, True, x[i], "v") for x in (td, tdd))
        tau_m = _from_pin(mimic, arm, True, pin.rnea(mimic, mimic.createData(), qm, vm, am))
        assert _rel(active[i].ravel(), tau_m) < 1e-9
    with pytest.raises(ha.errors.HyperarmError, match="theta_dot"):
        arm.inverse_dynamics(thetas, td[:10], tdd, PAYLOAD)
    with pytest.raises(ha.errors.HyperarmError, match="theta_ddot"):
        arm.axis_inverse_dynamics(thetas, td, np.full_like(tdd, np.nan), PAYLOAD)


def test_urdf_carries_the_mass_model_back(tmp_path):
    arm = _arm()
    path = tmp_path / "arm.urdf"
    arm.to_urdf(path)
    back = ha.Arm.from_urdf(path)
    assert np.allclose(back.link_masses, arm.link_masses, rtol=1e-15, atol=0)
    assert np.allclose(back.link_coms, arm.link_coms, rtol=1e-15, atol=1e-18)
    assert np.allclose(back.link_inertias, arm.link_inertias, rtol=1e-15, atol=1e-18)


#: MuJoCo's time step in the holding test (s).
TIMESTEP = 2e-5


def _holds(arm, theta, payload):
    """Simulates 1 s in MuJoCo with hyperarm's tensions on the exported tendons;
    returns the largest drift of any axis (deg)."""
    mujoco = pytest.importorskip("mujoco")
    xml = arm.to_mjcf()
    if payload is not None:
        inertia = np.asarray(payload["inertia"])
        full = " ".join(
            repr(float(x))
            for x in (
                inertia[0, 0],
                inertia[1, 1],
                inertia[2, 2],
                inertia[0, 1],
                inertia[0, 2],
                inertia[1, 2],
            )
        )
        site = xml.index('<site name="end_effector"')
        end = xml.index("/>", site) + 2
        pos = xml[site:end].split('pos="')[1].split('"')[0]
        com = " ".join(repr(float(x)) for x in payload["com"])
        body = (
            f'<body name="payload" pos="{pos}"><inertial pos="{com}" '
            f'mass="{payload["mass"]!r}" fullinertia="{full}"/></body>'
        )
        xml = xml[:end] + body + xml[end:]
    model = mujoco.MjModel.from_xml_string(xml)
    # the coupling of eq. 1 carries the torques the cables put on the passive
    # joints: stiff equality constraints, and a time step to match
    model.opt.timestep = TIMESTEP
    model.eq_solref[:] = [2 * TIMESTEP, 1.0]
    model.eq_solimp[:] = [0.9999, 0.9999, 0.001, 0.5, 2.0]
    data = mujoco.MjData(model)
    q0 = np.asarray(arm.expand(theta))
    data.qpos[:] = q0
    data.ctrl[:] = arm.cable_tensions(theta, payload).ravel()
    drift = 0.0
    for _ in range(int(round(1.0 / model.opt.timestep))):
        mujoco.mj_step(model, data)
        drift = max(drift, float(np.max(np.abs(data.qpos - q0))))
    return np.degrees(drift)


BENT = 0.1 * np.array(
    [[0.006, -0.025], [-0.02, -0.0197], [0.0766, 0.0209], [0.0274, -0.0267], [0.028, -0.059]]
)
SPHERE = {"mass": 0.1, "com": [0.0, 0.0, 0.02], "inertia": np.eye(3) * 1e-5}


@pytest.mark.parametrize(
    "theta, payload",
    [(np.zeros((5, 2)), SPHERE), (BENT, None), (BENT, SPHERE)],
    ids=["straight+payload", "bent", "bent+payload"],
)
def test_mujoco_holds_the_pose_with_the_tensions(theta, payload):
    arm = ha.Arm.paper()
    assert _holds(arm, theta, payload) < 0.1


def test_without_the_tensions_mujoco_sags():
    # the check can fail: the same pose with the cables slack falls
    mujoco = pytest.importorskip("mujoco")
    arm = ha.Arm.paper()
    model = mujoco.MjModel.from_xml_string(arm.to_mjcf())
    data = mujoco.MjData(model)
    q0 = np.asarray(arm.expand(BENT))
    data.qpos[:] = q0
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert np.degrees(np.max(np.abs(data.qpos - q0))) > 0.1


def test_infeasible_pose_names_the_cable_and_the_excess():
    arm = ha.Arm.paper()
    theta = np.full((5, 2), 0.2)
    need = arm.cable_tensions(theta)
    limit = 0.5 * float(np.max(need))
    with pytest.raises(ha.CableTensionError, match=r"cable \d of segment \d .* max_tension"):
        arm.cable_tensions(theta, max_tension=limit)
    path = arm.cable_tensions_along(np.stack([np.zeros((5, 2)), theta]), max_tension=limit)
    assert path["feasible"] == [True, False]
    s = path["shortfalls"][1]
    assert s["bound"] == "max_tension" and s["required"] > limit
    assert abs(s["excess"] - (s["required"] - limit)) < 1e-9 * s["required"]


def test_tensions_balance_the_torques():
    arm = _arm()
    for theta in _thetas(arm, 3, 7):
        t = arm.cable_tensions(theta, PAYLOAD, min_tension=2.0)
        tau = arm.gravity_torques(theta, PAYLOAD).ravel()
        jac = arm.cable_jacobian(theta)
        assert _rel(-jac.T @ t.ravel(), tau) < 1e-9
        assert np.all(t >= 2.0)
        drum = np.asarray(arm.cable_routing["drum_radius"])[:, None]
        assert np.array_equal(arm.motor_torques(t), t * drum)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"link_mass": -1.0}, r"link_mass.*-1"),
        ({"link_mass": [0.1, 0.1, float("nan"), 0.1, 0.1]}, r"link_mass"),
        ({"link_inertia": -np.eye(3)}, r"link_inertia.*positive definite"),
        ({"link_inertia": np.diag([1.0, 1.0, 5.0])}, r"link_inertia.*triangle"),
        ({"gravity": [0.0, 0.0, float("inf")]}, r"gravity"),
    ],
)
def test_bad_mass_model_names_the_field(kwargs, match):
    with pytest.raises(ha.HyperarmError, match=match):
        ha.Arm(**kwargs)


@pytest.mark.parametrize(
    "call, match",
    [
        (
            lambda a, t: a.cable_tensions(t, min_tension=10.0, max_tension=5.0),
            r"max_tension must be > min_tension = 10 N.*got 5",
        ),
        (lambda a, t: a.cable_tensions(t, min_tension=-1.0), r"min_tension.*-1"),
        (lambda a, t: a.gravity_torques(t, payload=float("nan")), r"payload.mass"),
        (
            lambda a, t: a.gravity_torques(t, payload={"mass": 1.0, "com": [0, 0, np.inf]}),
            r"payload.com",
        ),
        (lambda a, t: a.gravity_torques(t, payload={"weight": 1.0}), r"unknown key"),
    ],
)
def test_bad_statics_input_names_the_field(call, match):
    arm = ha.Arm.paper()
    with pytest.raises(ha.HyperarmError, match=match):
        call(arm, np.zeros((5, 2)))


def test_track_writes_the_tensions_and_names_the_nodes_not_held(tmp_path, capsys):
    from hyperarm.cli import main

    out = tmp_path / "out"
    args = ["track", "--out", str(out), "--no-plots"]
    assert main([*args, "--payload-mass", "0.1"]) == 0
    lines = (out / "tensions.csv").read_text().splitlines()
    assert lines[0].startswith("# hyperarm ") and "tension_i_m in N" in lines[0]
    lines = lines[1:]
    header = lines[0].split(",")
    rows = np.array([[float(x) for x in r.split(",")] for r in lines[1:]])
    assert len(rows) == 101 and header[-3:] == ["held", "binding_segment", "binding_cable"]
    tensions = rows[:, 2 : 2 + 15]
    assert np.all(rows[:, -3] == 1) and np.all(tensions >= ha.DEFAULT_MIN_TENSION)
    # the same nodes with the payload, recomputed through the API
    names = (out / "joints.csv").read_text().splitlines()[1].split(",")
    joints = np.loadtxt(out / "joints.csv", delimiter=",", skiprows=2, ndmin=2)
    active = [names.index(f"s{i}_j1_{k}") for i in range(1, 6) for k in ("pitch", "yaw")]
    theta = joints[:, active].reshape(-1, 5, 2)
    assert np.allclose(tensions.reshape(-1, 5, 3), ha.Arm.paper().cable_tensions(theta, 0.1))
    # a maximum below what the first node needs: reported, not an error
    limit = 0.5 * float(tensions.max())
    capsys.readouterr()
    assert main([*args, "--force", "--payload-mass", "0.1", "--max-tension", repr(limit)]) == 0
    printed = capsys.readouterr().out
    assert "not held: node" in printed and "max_tension" in printed
    summary = json.loads((out / "summary.json").read_text())["tensions"]
    assert summary["nodes_held"] < 101
    assert all(s["required"] > limit for s in summary["not_held"] if s["bound"] == "max_tension")


def test_tensions_along_a_motion_balance_the_inverse_dynamics():
    arm = ha.Arm.paper()
    rng = np.random.default_rng(8)
    theta = 0.02 * rng.uniform(-1, 1, (4, 5, 2))
    td, tdd = rng.uniform(-0.5, 0.5, (2, 4, 5, 2))
    path = arm.cable_tensions_along(theta, 0.1, theta_dot=td, theta_ddot=tdd)
    for i in range(4):
        tau = arm.inverse_dynamics(theta[i], td[i], tdd[i], 0.1)
        assert np.allclose(path["torques"][i], tau, rtol=1e-12, atol=1e-12)
        jac = arm.cable_jacobian(theta[i])
        assert _rel(-jac.T @ path["tensions"][i].ravel(), tau.ravel()) < 1e-9
    with pytest.raises(ha.HyperarmError, match="give both"):
        arm.cable_tensions_along(theta, theta_dot=td)


def _node_maxima(arm, result, payload):
    along = arm.cable_tensions_along(result.theta, payload)
    return np.asarray(along["tensions"]).reshape(len(result.theta), -1).max(axis=1)


def test_tracking_keeps_the_tensions_within_the_maximum_or_reports_the_node():
    arm, path, payload = ha.Arm.paper(), ha.paths.paper_arc(), 0.2
    plain = ha.track(arm, path)
    before = _node_maxima(arm, plain, payload)
    max_tension = float(np.sort(before)[len(before) * 2 // 3])
    objectives = {"tensions": 1.0, "max_tension": max_tension, "payload": payload}
    kept = ha.track(arm, path, objectives=objectives)
    after = _node_maxima(arm, kept, payload)
    assert (before > max_tension).sum() > 30
    assert (after > max_tension).sum() < (before > max_tension).sum()
    assert kept.ok
    # the end-effector errors stay within the paper's 0.01 mm and 0.001 deg
    assert kept.pos_err.max() < 1e-5 and kept.dir_err.max() < np.radians(1e-3)
    along = arm.cable_tensions_along(kept.theta, payload, None, max_tension)
    for m, feasible, s in zip(after, along["feasible"], along["shortfalls"]):
        assert feasible == (m <= max_tension)
        if s is not None:
            assert s["bound"] == "max_tension" and s["required"] > max_tension
    # off, the run is the plain one
    off = ha.track(arm, path, objectives={"tensions": 0.0, "max_tension": max_tension})
    assert np.array_equal(off.theta, plain.theta)


@pytest.mark.parametrize(
    "objectives, match",
    [
        ({"tensions": 1.0}, "objectives.max_tension"),
        ({"tensions": 1.0, "max_tension": np.inf}, "objectives.max_tension"),
        ({"tensions": 1.0, "max_tension": 10.0, "min_tension": 20.0}, "objectives.max_tension"),
        ({"tensions": -1.0, "max_tension": 10.0}, "objectives.tensions"),
        ({"max_tension": 10.0}, "objectives.max_tension is given without objectives.tensions"),
        ({"tensions": 1.0, "max_tension": 10.0, "payload": -1.0}, "payload"),
    ],
)
def test_bad_tension_objectives_name_the_key(objectives, match):
    with pytest.raises(ha.errors.HyperarmError, match=match):
        ha.track(ha.Arm.paper(), ha.paths.paper_arc(), objectives=objectives)


def test_a_task_file_keeps_the_tensions_of_its_statics_table(tmp_path):
    from hyperarm.cli import main

    task = tmp_path / "task.toml"
    task.write_text(
        "[objectives]\ntensions = 1.0\n\n"
        "[statics]\npayload_mass = 0.2\npayload_com = [0, 0, 0.02]\nmax_tension = 79371.0\n"
    )
    out = tmp_path / "out"
    assert main(["track", "--config", str(task), "--out", str(out), "--no-plots"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["tensions"]["nodes_held"] == 101
    assert summary["tensions"]["max_tension"] <= 79371.0
    # without the objective, the same limits are passed at a third of the nodes
    task.write_text(task.read_text().replace("tensions = 1.0", "motion = 0.0"))
    assert main(["track", "--config", str(task), "--out", str(out), "--no-plots", "--force"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["tensions"]["nodes_held"] < 101
