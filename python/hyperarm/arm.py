"""The arm model and its kinematics (the Python face of the Rust core).

All angles are in radians and lengths in metres. Arrays are float64 numpy
arrays; functions that take one configuration also take a batch with a
leading dimension k.
"""

from __future__ import annotations

import numpy as np

from . import _core
from .errors import JointLimitError
from .interop import export, urdf_import

__all__ = ["Arm", "DH_DTYPE"]

#: dtype of the structured array returned by :meth:`Arm.dh_table`.
DH_DTYPE = np.dtype(
    [
        ("segment", np.int64),
        ("joint", np.int64),
        ("axis", np.int64),
        ("kind", "U5"),
        ("active", np.int64),
        ("a", np.float64),
        ("alpha", np.float64),
        ("d", np.float64),
        ("theta_offset", np.float64),
    ]
)


class Arm(_core.Arm):
    """A hybrid active and passive cable-driven segmented hyper-redundant arm.

    ``Arm(segments=5, subsegments=6, link_length=0.1, joint_limit_deg=15.0,
    joint_limits=None, base=None)``: N segments, each of ``subsegments``
    universal joints followed by a link of ``link_length`` metres (one value,
    or one per segment). Only the first joint of each segment is driven; the
    others copy its angles (eq. 1). ``joint_limit_deg`` is the symmetric limit
    of every axis in degrees (eq. 28); ``joint_limits`` (rad, shape (N, 2, 2))
    overrides it per segment and axis. ``base`` is the 4x4 pose of the base.

    Kinematics (see the methods for shapes):

    - ``fk(q)``: equivalent arm, closed form (eqs. 5-6), q = [beta_1, alpha_1, ...]
    - ``fk_joints(theta)``: real arm from the active angles theta (N, 2)
    - ``fk_chain(angles)``: real arm from all 2*N*n axis angles (DH-table order)
    - ``joint_angles(q)`` / ``equivalent(theta)``: the exact mapping (eqs. 20-24
      with the roll correction)
    - ``jacobian(q)`` / ``joint_jacobian(theta)``: 6 x 2N Jacobians
    """

    __slots__ = ()

    #: Default ``tolerance`` of :meth:`joint_angles_from_cables` (m).
    CABLE_TOLERANCE = _core.CABLE_TOLERANCE

    def __new__(
        cls,
        segments=None,
        subsegments=None,
        link_length=None,
        joint_limit_deg=None,
        joint_limits=None,
        base=None,
        cables=None,
    ):
        # every argument is checked by the core's bindings (types strictly:
        # a bool is not a number, a float not an integer)
        return super().__new__(
            cls, segments, subsegments, link_length, joint_limit_deg, joint_limits, base, cables
        )

    def joint_angles_from_cables(
        self, lengths, tolerance=None, return_residual=False, check_limits=True
    ):
        """The active angles theta (N, 2) in rad whose cable lengths fit ``lengths``
        (m, (N, k), as :meth:`cable_lengths` returns) in the least-squares sense;
        with ``return_residual=True`` the pair ``(theta, residual)``, the largest
        cable-length residual in m. Raises ``InvalidParameterError`` when no
        configuration fits within ``tolerance`` (m, default
        :attr:`CABLE_TOLERANCE`; raise it for measured, noisy
        lengths), and ``JointLimitError`` when the best fit lies beyond the
        joint limits (lengths no pose of the arm produces; ``check_limits=False``
        returns that fit anyway)."""
        return super().joint_angles_from_cables(lengths, tolerance, return_residual, check_limits)

    @classmethod
    def paper(cls) -> Arm:
        """The paper's prototype: 5 segments x 6 subsegments, L = 0.1 m, +-15 deg."""
        return cls(segments=5, subsegments=6, link_length=0.1, joint_limit_deg=15.0)

    def dh_table(self) -> np.ndarray:
        """The standard DH table of the real arm, one row per revolute axis.

        A structured array with fields ``segment, joint, axis`` (0-based),
        ``kind`` (``"pitch"`` about y or ``"yaw"`` about x), ``active`` (0 for
        theta_i1, 1 for theta_i2), ``a`` (m), ``alpha`` (rad), ``d`` (m),
        ``theta_offset`` (rad). With ``dh_base()`` and ``dh_tool()``:
        ``T = dh_base @ prod_k DH(a_k, alpha_k, d_k, angle_k + offset_k) @ dh_tool``.
        """
        return np.array(self._dh_rows(), dtype=DH_DTYPE)

    @classmethod
    def from_urdf(cls, path) -> Arm:
        """The arm a URDF file of this family describes (see
        :mod:`hyperarm.interop.urdf_import`).

        Raises :class:`ConfigError` naming the file and the rule for a URDF that is
        not such an arm, :class:`InputFileNotFoundError` for a missing file.
        """
        return urdf_import.arm_from_urdf(path, cls)

    def to_urdf(self, path=None, name: str = "hyperarm") -> str:
        """The real arm as URDF text (see :mod:`hyperarm.interop.export`); written to
        ``path`` if given."""
        return export.to_urdf(self, path, name=name)

    def to_mjcf(self, path=None, name: str = "hyperarm") -> str:
        """The real arm as MuJoCo MJCF text (see :mod:`hyperarm.interop.export`); written
        to ``path`` if given."""
        return export.to_mjcf(self, path, name=name)

    def within_limits(self, theta) -> bool:
        """Whether the active angles theta (N, 2), or all of a batch (k, N, 2),
        lie within the joint limits. Bad input raises the same errors as the
        other methods (ShapeError, NonFiniteError, DTypeError)."""
        self.equivalent(theta)  # validates shape, dtype and finiteness
        t = np.asarray(theta, dtype=np.float64)
        if t.ndim == 2:
            try:
                self.check_limits(t)
            except JointLimitError:
                return False
            return True
        lim = self.joint_limits
        return bool(np.all(t >= lim[:, :, 0]) and np.all(t <= lim[:, :, 1]))

    def __repr__(self) -> str:
        subs = self.subsegments
        lens = self.link_lengths
        s = subs[0] if len(set(subs)) == 1 else subs
        ln = lens[0] if len(set(lens)) == 1 else lens
        return f"Arm(segments={self.segments}, subsegments={s}, link_length={ln})"
