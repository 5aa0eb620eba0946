"""The paper's simulation (section V), the Python twin of
crates/hyperarm-examples/examples/02_paper_simulation.rs.

The 5 x 6 arm tracks the spatial arc of eq. 27 (101 nodes, 0.1 s per node) by
resolved rates (eqs. 13-19) in the Rust core, and every node is measured on
the real 60-axis chain. Then the same arc with the paper's own joint bounds,
the (beta, alpha) box of eq. 29: as accurate, but real joints leave +-15 deg.
Units: m and rad (printed in mm and deg). Exits non-zero if the paper's claim
(< 0.01 mm, < 0.001 deg, every joint within +-15 deg) fails with the defaults.
Writes no file (``r.write("hyperarm-out")`` would write every output).

    python examples/02_paper_simulation.py
"""

import sys

import numpy as np

import hyperarm as ha

arm = ha.Arm.paper()
path = ha.paths.paper_arc()  # eq. 27, 101 nodes; a_t = +x is hyperarm's choice

# the defaults are the paper scenario: active-joint coordinates, damped least
# squares, exact limits (eq. 28), K_p = 100 1/s, dt = 1 ms
exact = ha.track(arm, path)
print(
    f"exact limits (eq. 28): {int(exact.reached.sum())}/{len(path)} nodes reached, "
    f"max error {exact.max_pos_err * 1e3:.2e} mm, {np.degrees(exact.max_dir_err):.2e} deg, "
    f"largest joint {np.degrees(np.abs(exact.theta).max()):.2f} deg, "
    f"nodes with a joint beyond its limit: {exact.limit_violations}"
)

# the paper's loop: (beta, alpha) coordinates, pseudo-inverse (eq. 18),
# 6 task rows (eq. 17), the eq. 29 box
eq29 = ha.track(arm, path, coordinates="equivalent", solver="pinv", task="full", limits="eq29")
print(
    f"eq. 29 box:            max error {eq29.max_pos_err * 1e3:.2e} mm, "
    f"{np.degrees(eq29.max_dir_err):.2e} deg, "
    f"largest joint {np.degrees(np.abs(eq29.theta).max()):.2f} deg, "
    f"nodes with a joint beyond +-15 deg: {eq29.limit_violations}/{len(path)}"
)

# per-node figures, as in Fig. 6 (every 20th node)
print(" node   t (s)   pos err (mm)   dir err (deg)")
for i in range(0, len(path), 20):
    print(
        f"{i:5d} {exact.t[i]:7.1f} {exact.pos_err[i] * 1e3:14.3e} "
        f"{np.degrees(exact.dir_err[i]):15.3e}"
    )

# the paper claims < 0.01 mm and < 0.001 deg within +-15 deg
claim = (
    exact.ok
    and exact.all_within_limits
    and exact.max_pos_err < 1e-5
    and np.degrees(exact.max_dir_err) < 1e-3
)
if not claim:
    sys.exit("the paper's accuracy was not reached within the limits")
print("ok: the paper's claim holds on the full chain with every joint within +-15 deg")
