"""Small studies shared by the study tests: designs that run in milliseconds."""

from __future__ import annotations

import textwrap

#: 2 x 2 x 3 = 12 designs of 0.6 m: a short path near the top that the
#: three-segment arms reach and the two-segment ones do not, two targets
#: (one with a direction, one without) and a region.
SMALL = textwrap.dedent(
    """
    [design]
    segments = [2, 3]
    subsegments = [2, 3]
    arm_length = 0.6
    joint_limit_deg = {min = 10.0, max = 20.0, count = 3}

    [path]
    kind = "line"
    start = [0.03, -0.02, 0.585]
    end = [0.03, 0.02, 0.585]
    nodes = 5
    direction = [0.0, 0.0, 1.0]

    [solver]
    node_time = 0.1

    [[target]]
    position = [0.02, 0.0, 0.59]
    direction = [0.0, 0.0, 1.0]

    [[target]]
    position = [0.1, 0.1, 0.5]

    [region]
    min = [-0.4, -0.4, 0.0]
    max = [0.4, 0.4, 0.9]
    resolution = 0.1

    [study]
    workspace_samples = 500
    """
)


def grid(count: int) -> str:
    """A study of about ``count`` designs: segments 2..3, subsegments 2..3 and
    ``count / 4`` joint limits, tracking a short line."""
    limits = max(1, count // 4)
    return textwrap.dedent(
        f"""
        [design]
        segments = [2, 3]
        subsegments = [2, 3]
        arm_length = 0.6
        joint_limit_deg = {{min = 8.0, max = 24.0, count = {limits}}}

        [path]
        kind = "line"
        start = [0.03, -0.02, 0.585]
        end = [0.03, 0.02, 0.585]
        nodes = 5
        direction = [0.0, 0.0, 1.0]

        [solver]
        node_time = 0.02
        """
    )
