"""The arm in the files of other tools: :mod:`hyperarm.interop.export` writes
URDF (ROS, Pinocchio, RViz) and MJCF (MuJoCo), :mod:`hyperarm.interop.urdf_import`
reads a URDF of this family of arms back. See docs/export.md.

These modules know the formats, not the :class:`~hyperarm.Arm` class: they
read the arm's properties and are given the class to build.
"""
