"""Pictures, animation and the interactive viewer of a trajectory.

- :mod:`hyperarm.viz.plots`: errors.png, configurations.png, cables.png
- :mod:`hyperarm.viz.animate`: arm.gif (or MP4)
- :mod:`hyperarm.viz.viewer`: view.html, one self-contained page
- :mod:`hyperarm.viz.geometry`: what they draw (joint centres, obstacles), in m
- :mod:`hyperarm.viz.figure`: the matplotlib figures they share

See docs/visualisation.md.
"""
