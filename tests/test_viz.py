"""Pictures, animation, the HTML viewer (opened in headless Chromium), the
progress bar, and the ``view`` / ``animate`` commands, on a synthetic
trajectory written in the documented ``trajectory.csv`` format."""

from __future__ import annotations

import csv
import io
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

import hyperarm as ha
from hyperarm import results
from hyperarm.cli import main
from hyperarm.progress import progress
from hyperarm.viz import figure, geometry, plots, viewer
from hyperarm.viz.animate import ANIMATION_SIZE, animate, frame_nodes

PIL = pytest.importorskip("PIL")
from PIL import Image  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def synthetic(arm, nodes=25):
    """theta (nodes, N, 2) moving smoothly between two poses within +-15 deg, the
    full-chain end positions as targets, and small made-up errors (m, rad)."""
    n = arm.segments
    rng = np.random.default_rng(7)
    th0 = np.radians(rng.uniform(-12, 12, size=(n, 2)))
    th1 = np.radians(rng.uniform(-12, 12, size=(n, 2)))
    w = (0.5 - 0.5 * np.cos(np.pi * np.linspace(0, 1, nodes)))[:, None, None]
    thetas = (1 - w) * th0 + w * th1
    assert np.all(np.abs(thetas) <= np.radians(15))
    targets = np.array([arm.fk_joints(t)[:3, 3] for t in thetas])
    pos_err = 1e-9 * 10 ** rng.uniform(0, 2, nodes)
    dir_err = 1e-9 * 10 ** rng.uniform(0, 2, nodes)
    return thetas, targets, pos_err, dir_err


def write_trajectory(folder, arm, thetas, targets, summary=True, dt=0.1):
    """Writes trajectory.csv (the documented columns, SI units) and summary.json."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    n = arm.segments
    head = "node,t,px_target,py_target,pz_target,ax_target,ay_target,az_target"
    head += ",px,py,pz,ax,ay,az,pos_err,dir_err"
    cols = head.split(",")
    cols += [f"{k}_{i}" for i in range(1, n + 1) for k in ("beta", "alpha")]
    cols += [f"theta_{i}_{k}" for i in range(1, n + 1) for k in (1, 2)]
    with open(folder / "trajectory.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for i, (th, pt) in enumerate(zip(thetas, targets)):
            T = arm.fk_joints(th)
            a = T[:3, 2]
            perr = float(np.linalg.norm(T[:3, 3] - pt))
            row = [i, i * dt, *pt, *a, *T[:3, 3], *a, perr, 0.0]
            row += list(arm.equivalent(th)) + list(np.ravel(th))
            w.writerow([repr(float(v)) if not isinstance(v, int) else v for v in row])
    if summary:
        (folder / "summary.json").write_text(
            json.dumps(
                {
                    "ok": True,
                    "arm": {
                        "segments": n,
                        "subsegments": arm.subsegments,
                        "link_length": arm.link_lengths,
                        "joint_limits": arm.joint_limits.tolist(),
                        "base": arm.base.tolist(),
                    },
                }
            )
        )
    return folder / "trajectory.csv"


@pytest.fixture(scope="module")
def paper():
    arm = ha.Arm.paper()
    return (arm, *synthetic(arm))


OBSTACLES = [
    {"shape": "sphere", "center": [0.4, 0.2, 2.2], "radius": 0.15},
    {"shape": "capsule", "a": [-0.4, 0.0, 1.0], "b": [-0.4, 0.3, 1.8], "radius": 0.05},
    {"shape": "box", "center": [0.3, -0.5, 1.0], "size": [0.2, 0.2, 0.4]},
]


# ---------------------------------------------------------------------------
# progress


def test_progress_draws_only_when_enabled():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    out = Tty()
    with progress(3, "frames", stream=out) as bar:
        for _ in range(3):
            bar.update()
    text = out.getvalue()
    assert "frames [" in text and "3/3 100%" in text and text.endswith("\n")
    nest = Tty()  # a bar inside another shares its line and hands it back
    with progress(2, "outputs", stream=nest) as outer:
        outer.update()
        with progress(4, "frames", stream=nest) as inner:
            inner.update(4)
        outer.update()
    lines = nest.getvalue().split("\r")
    assert any(ln.startswith("outputs 1/2 | frames [") and "4/4" in ln for ln in lines)
    assert lines[-1].startswith("outputs [") and "2/2 100%" in lines[-1]
    assert nest.getvalue().count("\n") == 1 and nest.getvalue().endswith("\n")
    log = io.StringIO()  # not a terminal: one line per stage, when it is done
    with progress(3, "frames", stream=log) as bar:
        bar.update(3)
    assert re.fullmatch(r"frames: 3/3 done in \d+\.\ds\n", log.getvalue())
    assert bar.count == 3
    failed = io.StringIO()  # a stage that fails writes nothing (the error says why)
    with pytest.raises(KeyError), progress(3, "frames", stream=failed) as bar:
        raise KeyError("x")
    assert failed.getvalue() == ""
    quiet = io.StringIO()  # disabled: nothing at all
    with progress(3, "frames", stream=quiet, enabled=False) as bar:
        bar.update(3)
    assert quiet.getvalue() == ""


# ---------------------------------------------------------------------------
# PNG pictures

PLOT_SCRIPT = """
import sys, numpy as np, hyperarm as ha
from hyperarm.viz import plots
d = np.load(sys.argv[1])
arm = ha.Arm.paper()
out = sys.argv[2]
plots.plot_errors(np.arange(len(d["pe"])), d["pe"], d["de"], out + "/errors.png",
                  tolerance_pos=1e-5, tolerance_dir=np.radians(1e-3))
plots.plot_configurations(arm, d["th"], d["tg"], out + "/configurations.png",
                          obstacles=%r)
plots.plot_cables(np.arange(len(d["pe"])) * 0.1, d["cd"], out + "/cables.png")
"""


def _draw_all(arm, thetas, targets, pe, de, out):
    out.mkdir()
    cd = np.array([arm.cable_displacements(t) for t in thetas])
    plots.plot_errors(
        np.arange(len(pe)),
        pe,
        de,
        out / "errors.png",
        tolerance_pos=1e-5,
        tolerance_dir=np.radians(1e-3),
    )
    plots.plot_configurations(arm, thetas, targets, out / "configurations.png", obstacles=OBSTACLES)
    plots.plot_cables(np.arange(len(pe)) * 0.1, cd, out / "cables.png")
    return cd


def test_pngs_have_expected_size_and_are_byte_identical_across_runs(paper, tmp_path):
    arm, thetas, targets, pe, de = paper
    cd = _draw_all(arm, thetas, targets, pe, de, tmp_path / "a")
    px = {
        "errors.png": plots.ERRORS_SIZE,
        "configurations.png": plots.CONFIGURATIONS_SIZE,
        "cables.png": plots.cables_size(arm.segments),
    }
    sizes = {k: tuple(int(round(v * figure.DPI)) for v in s) for k, s in px.items()}
    assert sizes["cables.png"] == (800, 920)
    for name, size in sizes.items():
        data = (tmp_path / "a" / name).read_bytes()
        assert data[:8] == PNG_MAGIC, name
        with Image.open(tmp_path / "a" / name) as im:
            im.verify()
        with Image.open(tmp_path / "a" / name) as im:
            assert im.size == size, name
            assert np.asarray(im.convert("L")).std() > 5, f"{name} looks blank"
        assert b"Software" not in data and b"matplotlib" not in data.lower(), name
    # a second run, in a fresh interpreter: the very same bytes
    np.savez(tmp_path / "d.npz", th=thetas, tg=targets, pe=pe, de=de, cd=cd)
    (tmp_path / "b").mkdir()
    subprocess.run(
        [sys.executable, "-c", PLOT_SCRIPT % (OBSTACLES,), str(tmp_path / "d.npz"),
         str(tmp_path / "b")],
        check=True,
        cwd=tmp_path,
    )  # fmt: skip
    for name in sizes:
        a = (tmp_path / "a" / name).read_bytes()
        b = (tmp_path / "b" / name).read_bytes()
        assert a == b, f"{name} differs between two runs"
    assert not [p for p in tmp_path.glob("a/.*")], "temporary files left behind"


def test_plots_reject_bad_input(paper, tmp_path):
    arm, thetas, targets, pe, de = paper
    with pytest.raises(ha.ShapeError, match="thetas: expected shape"):
        plots.plot_configurations(arm, thetas[:, :3], targets, tmp_path / "c.png")
    with pytest.raises(ha.ShapeError, match="target_points"):
        plots.plot_configurations(arm, thetas, targets[:-1], tmp_path / "c.png")
    with pytest.raises(ha.ShapeError, match="nodes_to_draw"):
        plots.plot_configurations(arm, thetas, targets, tmp_path / "c.png", nodes_to_draw=[99])
    with pytest.raises(ha.ConfigError, match=r"obstacles\[0\].shape: unknown shape 'cone'"):
        plots.plot_configurations(
            arm, thetas, targets, tmp_path / "c.png", obstacles=[{"shape": "cone"}]
        )
    with pytest.raises(ha.ConfigError, match=r"obstacles\[0\].radius"):
        geometry.obstacle_lines([{"shape": "sphere", "center": [0, 0, 0], "radius": -1}])
    with pytest.raises(ha.ShapeError, match="pos_err and dir_err"):
        plots.plot_errors(np.arange(3), pe[:3], de[:4], tmp_path / "e.png")
    with pytest.raises(ha.OutputError, match="does not exist"):
        plots.plot_errors(np.arange(3), pe[:3], de[:3], tmp_path / "no" / "e.png")
    assert not (tmp_path / "c.png").exists()


def test_obstacle_wireframes_lie_on_the_shapes():
    s, c, b = geometry.obstacle_lines([OBSTACLES[0]]), OBSTACLES[0]["center"], OBSTACLES[2]
    for ln in s:
        assert np.allclose(np.linalg.norm(ln - c, axis=1), 0.15)
    box = np.concatenate(geometry.obstacle_lines([b]))
    assert np.allclose(np.abs(box - b["center"]), np.array(b["size"]) / 2)
    cap = geometry.obstacle_lines([OBSTACLES[1]])
    a, e = np.array(OBSTACLES[1]["a"]), np.array(OBSTACLES[1]["b"])
    for ln in cap:  # distance to the axis segment = radius
        u = np.clip((ln - a) @ (e - a) / ((e - a) @ (e - a)), 0, 1)
        d = np.linalg.norm(ln - (a + u[:, None] * (e - a)), axis=1)
        assert np.allclose(d, 0.05)


# ---------------------------------------------------------------------------
# animation


def test_gif_has_one_frame_per_drawn_node(paper, tmp_path):
    arm, thetas, targets, pe, de = paper
    out = animate(arm, thetas, targets, tmp_path / "arm.gif", fps=5, max_frames=6, pos_err=pe)
    assert len(frame_nodes(len(thetas), 6)) == 6
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.n_frames == 6
        assert im.size == tuple(int(round(v * 80)) for v in ANIMATION_SIZE)
        assert im.info.get("duration") == 200  # ms (GIF stores centiseconds)
    assert list(frame_nodes(25, 6)) == [0, 5, 10, 14, 19, 24]
    assert list(frame_nodes(4, 60)) == [0, 1, 2, 3]
    if shutil.which("ffmpeg") is None:
        with pytest.raises(ha.ConfigError, match="needs ffmpeg"):
            animate(arm, thetas, targets, tmp_path / "arm.mp4")
    with pytest.raises(ha.ConfigError, match="unsupported animation format"):
        animate(arm, thetas, targets, tmp_path / "arm.avi")


# ---------------------------------------------------------------------------
# HTML viewer


def test_html_is_self_contained(paper, tmp_path):
    arm, thetas, targets, pe, de = paper
    out = viewer.write_html(
        arm, thetas, targets, tmp_path / "v.html", title="a <b> & c", pos_err=pe, dir_err=de
    )
    text = out.read_text()
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:)?//""", text, re.I)
    assert "http://" not in text and "https://" not in text
    assert "<link" not in text and not re.search(r"<script[^>]*\bsrc=", text)
    assert "<title>a &lt;b&gt; &amp; c</title>" in text
    data = json.loads(re.search(r'<script id="data"[^>]*>(.*?)</script>', text, re.S).group(1))
    assert data["nodes"] == len(thetas) and data["npoints"] == 31
    assert data["starts"] == [0, 6, 12, 18, 24, 30]
    pts = np.array(data["points"]).reshape(len(thetas), 31, 3)
    assert np.allclose(pts[:, -1], targets, atol=1e-6)
    assert data["title"] == "a <b> & c"


def _chromium():
    for exe in ("chromium", "chromium-browser"):
        if shutil.which(exe):
            return shutil.which(exe)
    r = subprocess.run(
        ["bash", str(ROOT / "scripts" / "install-chromium.sh")],
        capture_output=True,
        text=True,
        check=False,
    )
    if r.returncode == 0 and shutil.which("chromium"):
        return shutil.which("chromium")
    tail = (r.stderr or r.stdout).strip().splitlines()[-1:] or ["no output"]
    why = f"chromium is not on PATH and scripts/install-chromium.sh failed: {tail[0]}"
    if os.environ.get("HYPERARM_REQUIRE_CHROMIUM"):
        pytest.fail(why)  # the test script installs it: a missing browser is a failure there
    pytest.skip(why)


def _run_chromium(exe, tmp_path, url, *extra):
    cmd = [
        exe,
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-extensions",
        f"--user-data-dir={tmp_path / 'chromium-profile'}",
        "--enable-logging=stderr",
        "--v=0",
        "--window-size=1000,700",
        *extra,
        url,
    ]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0, r.stderr[-2000:]
    console = [ln for ln in r.stderr.splitlines() if "CONSOLE" in ln or "Uncaught" in ln]
    return r.stdout, console


def _dom_state(dom):
    html_tag = re.search(r"<html[^>]*>", dom).group(0)
    body_tag = re.search(r"<body[^>]*>", dom).group(0)
    errors = re.search(r'<div id="errors"[^>]*>(.*?)</div>', dom, re.S)
    rendered = re.search(r'data-rendered="(\d+)"', body_tag)
    node = re.search(r'data-node="(\d+)"', body_tag)
    return {
        "errors_attr": "data-errors" in html_tag,
        "errors_text": errors.group(1).strip() if errors else None,
        "rendered": int(rendered.group(1)) if rendered else 0,
        "node": int(node.group(1)) if node else None,
    }


def test_viewer_renders_in_headless_chromium(paper, tmp_path):
    exe = _chromium()
    arm, thetas, targets, pe, de = paper
    page = viewer.write_html(
        arm, thetas, targets, tmp_path / "view.html", obstacles=OBSTACLES, pos_err=pe, dir_err=de
    )
    url = page.as_uri()
    # 1. the DOM after 1.5 s of (virtual) time playing from node 3: no script error,
    #    the canvas drew more than once and the node moved on
    dom, console = _run_chromium(
        exe, tmp_path, url + "#node=3&play", "--virtual-time-budget=1500", "--dump-dom"
    )
    st = _dom_state(dom)
    assert console == [], console
    assert not st["errors_attr"] and st["errors_text"] == "", st
    assert st["rendered"] > 1, st
    assert st["node"] is not None and st["node"] != 3, st
    assert re.search(r'id="readout"[^>]*>node \d+', dom), "readout missing"
    # 2. a screenshot: exists, 1000 x 700, not blank, shows the coloured segments
    shot = tmp_path / "viewer.png"
    _, console = _run_chromium(
        exe, tmp_path, url + "#node=12", f"--screenshot={shot}", "--hide-scrollbars"
    )
    assert console == [], console
    assert shot.is_file()
    with Image.open(shot) as im:
        assert im.size == (1000, 700)
        rgb = np.asarray(im.convert("RGB")).astype(int)
    assert rgb.std() > 10, "screenshot looks blank"
    blue = np.all(np.abs(rgb - [0x1F, 0x77, 0xB4]) < 30, axis=-1).sum()
    orange = np.all(np.abs(rgb - [0xFF, 0x7F, 0x0E]) < 30, axis=-1).sum()
    assert blue > 50 and orange > 50, (blue, orange)
    print(f"viewer screenshot: {shot}")


INTERACT = """<script>
(function () {
  var c = document.getElementById('view'), r = c.getBoundingClientRect();
  var x = r.left + r.width / 2, y = r.top + r.height / 2, before = document.body.dataset.rendered;
  function ptr(type, dx, shift) {
    c.dispatchEvent(new PointerEvent(type, {clientX: x + dx, clientY: y + dx, pointerId: 1,
      bubbles: true, shiftKey: !!shift}));
  }
  ptr('pointerdown', 0); ptr('pointermove', 40); ptr('pointermove', 80); ptr('pointerup', 80);
  ptr('pointerdown', 0, true); ptr('pointermove', 30, true); ptr('pointerup', 30, true);
  c.dispatchEvent(new WheelEvent('wheel', {deltaY: -300, bubbles: true, cancelable: true}));
  c.dispatchEvent(new MouseEvent('dblclick', {bubbles: true}));
  document.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight', bubbles: true}));
  var s = document.getElementById('slider');
  s.value = '7'; s.dispatchEvent(new Event('input', {bubbles: true}));
  var p = document.getElementById('persp');
  p.checked = false; p.dispatchEvent(new Event('change', {bubbles: true}));
  document.getElementById('play').click(); document.getElementById('play').click();
  document.body.dataset.interacted = String(Number(document.body.dataset.rendered) - before);
})();
</script></body>"""


def test_viewer_controls_work_in_headless_chromium(paper, tmp_path):
    """Drag, shift-drag, wheel, double-click, arrow key, slider, projection and play
    buttons: each redraws, none throws."""
    exe = _chromium()
    arm, thetas, targets, pe, de = paper
    text = viewer.html_document(arm, thetas, targets, pos_err=pe)
    page = tmp_path / "interact.html"
    page.write_text(text.replace("</body>", INTERACT, 1))
    dom, console = _run_chromium(
        exe, tmp_path, page.as_uri(), "--virtual-time-budget=500", "--dump-dom"
    )
    st = _dom_state(dom)
    assert console == [], console
    assert not st["errors_attr"] and st["errors_text"] == "", st
    done = re.search(r'data-interacted="(\d+)"', dom)
    assert done and int(done.group(1)) >= 8, done and done.group(0)
    assert st["node"] == 7, st


def test_chromium_check_sees_script_errors(paper, tmp_path):
    """The harness above is not blind: a page whose script throws is reported."""
    exe = _chromium()
    arm, thetas, targets, _, _ = paper
    text = viewer.html_document(arm, thetas[:3], targets[:3])
    broken = text.replace("var P = D.npoints", "var P = D.npoints.no.such.thing", 1)
    assert broken != text
    page = tmp_path / "broken.html"
    page.write_text(broken)
    dom, console = _run_chromium(
        exe, tmp_path, page.as_uri(), "--virtual-time-budget=500", "--dump-dom"
    )
    st = _dom_state(dom)
    assert st["errors_attr"] and "TypeError" in st["errors_text"], st
    assert st["rendered"] == 0
    assert any("TypeError" in ln for ln in console), console


# ---------------------------------------------------------------------------
# reading trajectory.csv and the commands


def test_read_trajectory_round_trip(paper, tmp_path):
    arm, thetas, targets, _, _ = paper
    csv_path = write_trajectory(tmp_path, arm, thetas, targets)
    tr = results.read_trajectory(tmp_path)
    assert tr.path == csv_path and tr.segments == 5
    assert np.array_equal(tr.theta, thetas) and np.array_equal(tr.target, targets)
    assert tr.node.dtype == np.int64 and list(tr.node) == list(range(len(thetas)))
    assert tr.q.shape == (len(thetas), 10) and tr.pos_err.shape == (len(thetas),)
    assert tr.summary["arm"]["segments"] == 5
    assert repr(results.arm_from_summary(tr.summary)) == repr(arm)
    # the arm settings: under "arm" or at the top level; options on top; the paper's arm
    # where nothing is said
    base = np.eye(4)
    base[:3, 3] = [0.1, 0.2, 0.3]
    flat = {"segments": 2, "subsegments": [2, 3], "link_length": 0.2, "base": base.tolist()}
    a = results.arm_from_summary(flat, {"link_length": 0.05, "segments": None})
    assert a.subsegments == [2, 3] and a.link_lengths == [0.05, 0.05]
    assert np.allclose(geometry.arm_points(a, np.zeros((2, 2)))[0, 0], [0.1, 0.2, 0.3])
    assert repr(results.arm_from_summary(None)) == repr(arm)
    wider = results.arm_from_summary(tr.summary, {"joint_limit_deg": 20.0})
    assert np.allclose(np.abs(wider.joint_limits), np.radians(20))
    assert results.arm_from_summary(tr.summary, {"segments": 3}).segments == 3
    with pytest.raises(ha.ConfigError, match="summary.json: arm settings: segments"):
        results.arm_from_summary({"arm": {"segments": 0}}, where="summary.json")


def test_view_and_animate_commands(paper, tmp_path, capsys):
    arm, thetas, targets, _, _ = paper
    csv_path = write_trajectory(tmp_path / "run", arm, thetas, targets)
    assert main(["view", "--trajectory", str(tmp_path / "run")]) == 0
    page = tmp_path / "run" / "view.html"
    assert page.is_file() and "wrote" in capsys.readouterr().err
    assert '"nodes":25' in page.read_text()
    obs = tmp_path / "obs.json"
    obs.write_text(json.dumps({"obstacles": OBSTACLES}))
    out = tmp_path / "anim" / "a.gif"
    out.parent.mkdir()
    code = main(
        ["animate", "--trajectory", str(csv_path), "--out", str(out), "--max-frames", "4",
         "--obstacles", str(obs), "--dpi", "40"]
    )  # fmt: skip
    assert code == 0
    assert "wrote" in capsys.readouterr().err
    with Image.open(out) as im:
        assert im.n_frames == 4
    assert [p.name for p in out.parent.iterdir()] == ["a.gif"]
    # no summary.json: the arm options describe the arm
    small = ha.Arm(segments=2, subsegments=3, link_length=0.2)
    th2 = thetas[:, :2]
    tg2 = np.array([small.fk_joints(t)[:3, 3] for t in th2])
    write_trajectory(tmp_path / "small", small, th2, tg2, summary=False)
    args = ["view", "--trajectory", str(tmp_path / "small"), "--out", str(tmp_path / "s.html")]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "2 segments" in err[0] and "--segments 2" in err[0], err
    args += ["--segments", "2", "--subsegments", "3", "--link-length", "0.2"]
    assert main(args) == 0
    data = json.loads(
        re.search(r'id="data"[^>]*>(.*?)</script>', (tmp_path / "s.html").read_text()).group(1)
    )
    assert np.allclose(np.array(data["points"]).reshape(25, 7, 3)[:, -1], tg2, atol=1e-6)


def _one_line_error(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("hyperarm: error: ") and "Traceback" not in err[0]
    return err[0]


@pytest.mark.parametrize("command", ["view", "animate"])
def test_commands_report_bad_files_in_one_line(paper, tmp_path, capsys, command):
    arm, thetas, targets, _, _ = paper
    good = write_trajectory(tmp_path / "good", arm, thetas[:3], targets[:3])
    lines = good.read_text().splitlines()
    bad = tmp_path / "bad"
    bad.mkdir()

    def run(text, name="trajectory.csv"):
        (bad / name).write_text(text)
        return main([command, "--trajectory", str(bad / name), "--out", str(bad / "o.x")])

    # a missing column
    head = lines[0].split(",")
    i = head.index("py_target")
    cut = "\n".join(",".join(c for j, c in enumerate(ln.split(",")) if j != i) for ln in lines)
    assert run(cut) == 2
    msg = _one_line_error(capsys)
    assert str(bad / "trajectory.csv") in msg and "missing column 'py_target'" in msg
    # a missing theta column
    i = head.index("theta_3_2")
    cut = "\n".join(",".join(c for j, c in enumerate(ln.split(",")) if j != i) for ln in lines)
    assert run(cut) == 2
    assert "missing column 'theta_3_2'" in _one_line_error(capsys)
    # a value that is not a number
    row = lines[2].split(",")
    row[head.index("theta_2_1")] = "abc"
    assert run("\n".join([lines[0], lines[1], ",".join(row)])) == 2
    assert "line 3, column 'theta_2_1': not a number: 'abc'" in _one_line_error(capsys)
    # an empty file, a header only, a short row
    assert run("") == 2
    assert "empty file" in _one_line_error(capsys)
    assert run(lines[0] + "\n") == 2
    assert "no data rows" in _one_line_error(capsys)
    assert run(lines[0] + "\n1,2,3\n") == 2
    assert "line 2: 3 fields" in _one_line_error(capsys)
    # summary.json that disagrees with the CSV, or is not JSON
    (bad / "summary.json").write_text('{"arm": {"segments": 4}}')
    assert run("\n".join(lines)) == 2
    assert "describe 5 segments but the arm" in _one_line_error(capsys)
    (bad / "summary.json").write_text("{oops")
    assert run("\n".join(lines)) == 2
    assert "summary.json: not valid JSON" in _one_line_error(capsys)
    # missing files: exit code 4 (I/O)
    assert main([command, "--trajectory", str(tmp_path / "nowhere")]) == 4
    assert "trajectory file not found" in _one_line_error(capsys)
    args = [command, "--trajectory", str(good), "--obstacles", str(tmp_path / "none.json")]
    assert main(args) == 4
    assert "obstacles file not found" in _one_line_error(capsys)
    assert not (bad / "o.x").exists()


def test_viewer_page_is_package_data():
    """The page, its style and its script ship inside the package and make the document."""
    import importlib.resources

    assets = importlib.resources.files("hyperarm.viz") / "assets"
    script = (assets / "viewer.js").read_text(encoding="utf-8")
    style = (assets / "viewer.css").read_text(encoding="utf-8")
    page = (assets / "viewer.html").read_text(encoding="utf-8")
    for slot in ("@TITLE@", "@CSS@", "@JS@", "@DATA@"):
        assert slot in page, slot
    arm = ha.Arm.paper()
    text = viewer.html_document(arm, np.zeros((2, 5, 2)), np.zeros((2, 3)) + [0, 0, 3.0])
    assert script in text and style in text
    assert "@" + "JS@" not in text and "@" + "DATA@" not in text


def test_write_html_takes_the_arguments_of_html_document_and_a_path(tmp_path):
    import inspect

    names = list(inspect.signature(viewer.write_html).parameters)
    assert names[:4] == ["arm", "thetas", "target_points", "path"]
    assert names[4:] == list(inspect.signature(viewer.html_document).parameters)[3:]
    arm = ha.Arm.paper()
    thetas, targets = np.zeros((2, 5, 2)), np.zeros((2, 3)) + [0, 0, 3.0]
    out = viewer.write_html(arm, thetas, targets, tmp_path / "v.html", "T", None, t=[0.0, 0.1])
    assert out.read_text(encoding="utf-8") == viewer.html_document(
        arm, thetas, targets, "T", None, t=[0.0, 0.1]
    )


def _viridis_pixels(rgb):
    """Pixels of the viridis dots: near a viridis colour, alone (60 % over
    white) or stacked (the colour itself)."""
    import matplotlib

    cmap = matplotlib.colormaps["viridis"]
    ref = np.array([cmap(v)[:3] for v in np.linspace(0, 1, 21)]) * 255
    ref = np.concatenate([ref, 0.6 * ref + 0.4 * 255, 0.84 * ref + 0.16 * 255])
    d = np.abs(rgb[:, :, None, :] - ref[None, None, :, :]).max(axis=-1)
    return int((d.min(axis=-1) < 12).sum())


def test_workspace_viewer_draws_the_voxel_cloud_in_headless_chromium(tmp_path):
    exe = _chromium()
    from hyperarm.cli import main

    out = tmp_path / "ws"
    argv = ["workspace", "--segments", "2", "--subsegments", "3", "--resolution", "0.01"]
    assert main([*argv, "--samples", "65536", "--out", str(out)]) == 0
    ws = ha.Workspace.load(out / "workspace.hws")
    page = out / "workspace.html"
    n = len(ws.voxels(max_points=viewer.CLOUD_MAX_POINTS)[1])
    assert ws.reached_voxels > viewer.CLOUD_MAX_POINTS  # subsampled
    assert viewer.CLOUD_MAX_POINTS / 2 < n <= viewer.CLOUD_MAX_POINTS
    dom, console = _run_chromium(exe, tmp_path, page.as_uri(), "--dump-dom")
    assert console == [], console
    st = _dom_state(dom)
    assert not st["errors_attr"] and st["errors_text"] == "", st
    body = re.search(r"<body[^>]*>", dom).group(0)
    assert re.search(r'data-cloud="(\d+)"', body).group(1) == str(n)
    # the screenshot shows the dots, coloured by dexterity; the same page
    # without its cloud does not
    shots = {}
    for name, text in [
        ("cloud", page.read_text()),
        ("none", re.sub(r'"cloud":\[[^\]]*\],"cloud_values":\[[^\]]*\]',
                        '"cloud":[],"cloud_values":[]', page.read_text())),
    ]:  # fmt: skip
        p = tmp_path / f"{name}.html"
        p.write_text(text)
        shot = tmp_path / f"{name}.png"
        _, console = _run_chromium(exe, tmp_path, p.as_uri(), f"--screenshot={shot}")
        assert console == [], console
        with Image.open(shot) as im:
            shots[name] = _viridis_pixels(np.asarray(im.convert("RGB")).astype(float))
    assert shots["cloud"] > 2000 and shots["none"] < shots["cloud"] / 20, shots
