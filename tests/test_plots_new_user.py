"""What errors.png and configurations.png show a reader: the legends clear of
the data, the run's and the paper's tolerances labelled, the nodes where a
joint reaches its limit, and a view of the arm that shows the path."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hyperarm as ha
from hyperarm.viz import geometry, plots


@pytest.fixture(scope="module")
def paper_result():
    return ha.track()


def test_limit_events_finds_each_angle_as_it_reaches_a_limit():
    arm = ha.Arm(segments=2, joint_limit_deg=10)
    lim = math.radians(10)
    th = np.zeros((6, 2, 2))
    th[3:, 1, 0] = lim  # theta_2_1 reaches its upper limit at node 3 and stays
    th[0, 0, 1] = -lim  # theta_1_2 starts at its lower limit, leaves, comes back at 5
    th[5, 0, 1] = -lim
    assert plots.limit_events(th, arm.joint_limits) == [
        (0, "theta_1_2"),
        (3, "theta_2_1"),
        (5, "theta_1_2"),
    ]
    assert plots.limit_events(np.zeros((4, 2, 2)), arm.joint_limits) == []


def _captured(monkeypatch, draw):
    figs = []
    monkeypatch.setattr(plots, "save", lambda fig, path: figs.append(fig) or path)
    draw()
    assert len(figs) == 1
    fig = figs[0]
    fig.canvas.draw()
    return fig


def test_errors_figure_labels_both_tolerances_and_keeps_legends_off_the_data(
    paper_result, monkeypatch, tmp_path
):
    r = paper_result
    events = plots.limit_events(r.theta, r.arm.joint_limits)
    assert events == [(4, "theta_4_1")]  # the spike of the direction error at node 4
    fig = _captured(
        monkeypatch,
        lambda: plots.plot_errors(
            r.t, r.pos_err, r.dir_err, tmp_path / "e.png", r.options["tol_pos"],
            r.options["tol_dir"], paper=True, limit_events=events,
        ),
    )  # fmt: skip
    axes = fig.axes
    renderer = fig.canvas.get_renderer()
    labels = [t.get_text() for ax in axes for t in ax.get_legend().get_texts()]
    assert "run's tolerance 0.001 mm" in labels and "paper's claim < 0.01 mm" in labels
    assert "run's tolerance 0.0001 deg" in labels and "paper's claim < 0.001 deg" in labels
    assert "theta_4_1 reaches its limit" in labels
    for ax in axes:
        box = ax.get_legend().get_window_extent(renderer)
        for other in axes:  # no legend covers a panel's data area
            assert not box.overlaps(other.get_window_extent(renderer))
        marks = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
        assert [float(ln.get_xdata()[0]) for ln in marks] == [float(r.t[4])]
        # both tolerance lines inside the y range drawn
        lo, hi = ax.get_ylim()
        for ln in ax.get_lines():
            if ln.get_linestyle() in ("--", "-."):
                assert lo < ln.get_ydata()[0] < hi


def _openness(points, elev, azim):
    """The second singular value of the points seen from (elev, azim), over the
    points' own second singular value: 1 when seen face-on, 0 edge-on."""
    e, a = math.radians(elev), math.radians(azim)
    right = np.array([-math.sin(a), math.cos(a), 0.0])
    up = np.array([-math.sin(e) * math.cos(a), -math.sin(e) * math.sin(a), math.cos(e)])
    c = points - points.mean(axis=0)
    s3 = np.linalg.svd(c, compute_uv=False)
    s2 = np.linalg.svd(c @ np.column_stack([right, up]), compute_uv=False)
    return s2[1] / s3[1]


def test_configurations_view_shows_the_paper_arc_opened_up(paper_result, monkeypatch, tmp_path):
    r = paper_result
    fig = _captured(
        monkeypatch,
        lambda: plots.plot_configurations(r.arm, r.theta, r.path.positions, tmp_path / "c.png"),
    )
    ax = fig.axes[0]
    elev, azim = ax.elev, ax.azim
    targets = r.path.positions
    assert _openness(targets, elev, azim) > 0.5
    assert _openness(targets, 22.0, -58.0) < 0.45  # the former fixed view, nearly edge-on
    pts = geometry.arm_points(r.arm, r.theta[plots.default_nodes(len(r.theta))])
    assert (elev, azim) == plots.view_angles(pts.reshape(-1, 3), targets, r.arm.base[:3, 3])
    # an explicit view is kept
    fig = _captured(
        monkeypatch,
        lambda: plots.plot_configurations(
            r.arm, r.theta, targets, tmp_path / "c.png", elev=10.0, azim=20.0
        ),
    )
    assert (fig.axes[0].elev, fig.axes[0].azim) == (10.0, 20.0)
