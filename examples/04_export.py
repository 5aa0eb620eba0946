"""Export the real arm as a URDF and an MJCF model (docs/export.md), read the
URDF back, and load both in Pinocchio and MuJoCo when they are installed
(``pip install pin mujoco``; each check is skipped with a note otherwise).

The URDF has one revolute joint per universal-joint axis (60 for the paper's
arm) with the passive joints as ``<mimic>`` of their segment's active joint
(eq. 1); the MJCF has the same hinges with the coupling as joint equality
constraints. Their end-effector poses must equal hyperarm's full-chain forward
kinematics. Units: m and rad. Files go to a temporary folder. Exits non-zero
if a check fails.

    python examples/04_export.py
"""

import pathlib
import sys
import tempfile

import numpy as np

import hyperarm as ha

arm = ha.Arm.paper()  # 5 x 6, L = 0.1 m, +-15 deg; any Arm(...) exports the same way
lim = arm.joint_limits  # (N, 2, 2) rad
rng = np.random.default_rng(0)
thetas = [rng.uniform(lim[:, :, 0], lim[:, :, 1]) for _ in range(20)]  # (N, 2) each
worst = {}

with tempfile.TemporaryDirectory() as tmp:
    urdf = pathlib.Path(tmp) / "arm.urdf"
    mjcf = pathlib.Path(tmp) / "arm.xml"
    arm.to_urdf(urdf)  # also: hyperarm urdf --out arm.urdf
    arm.to_mjcf(mjcf)  # also: hyperarm mjcf --out arm.xml
    print(
        f"wrote {urdf.name} ({urdf.stat().st_size // 1024} kB), {mjcf.name} "
        f"({mjcf.stat().st_size // 1024} kB): {arm!r}, {arm.axis_count} joints"
    )

    # the URDF read back gives the same arm
    back = ha.Arm.from_urdf(urdf)
    print(f"read back: {back!r}, limits equal: {np.array_equal(back.joint_limits, lim)}")
    worst["from_urdf"] = max(np.abs(back.fk_joints(t) - arm.fk_joints(t)).max() for t in thetas)

    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio not installed: skipped")
    else:
        # mimic=True: only the 2N active joints are coordinates
        model = pin.buildModelFromUrdf(str(urdf), mimic=True)
        data = model.createData()
        print(f"pinocchio: nq = {model.nq} (2N = {arm.dof})")
        active = [
            model.joints[model.getJointId(f"s{i}_j1_{kind}")].idx_q
            for i in range(1, arm.segments + 1)
            for kind in ("pitch", "yaw")  # theta_i1 turns about y, theta_i2 about x
        ]
        fid = model.getFrameId("end_effector")
        err = 0.0
        for t in thetas:
            q = pin.neutral(model)
            q[active] = t.ravel()
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacements(model, data)
            err = max(err, np.abs(data.oMf[fid].homogeneous - arm.fk_joints(t)).max())
        worst["pinocchio"] = err if model.nq == arm.dof else np.inf

    try:
        import mujoco
    except ImportError:
        print("mujoco not installed: skipped")
    else:
        model = mujoco.MjModel.from_xml_path(str(mjcf))
        data = mujoco.MjData(model)
        print(f"mujoco: {model.njnt} hinges, {model.neq} joint equalities (eq. 1)")
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "end_effector")
        err = 0.0
        for t in thetas:
            data.qpos[:] = arm.expand(t)  # every axis angle, by eq. 1
            mujoco.mj_kinematics(model, data)
            ref = arm.fk_joints(t)
            err = max(err, np.abs(data.site_xpos[site] - ref[:3, 3]).max())
            err = max(err, np.abs(data.site_xmat[site].reshape(3, 3) - ref[:3, :3]).max())
        worst["mujoco"] = err

for name, err in worst.items():
    print(f"{name}: largest difference to fk_joints over {len(thetas)} poses {err:.1e}")
if max(worst.values()) > 1e-12:
    sys.exit("an export does not match the full-chain forward kinematics")
print("ok")
