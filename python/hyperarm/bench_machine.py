"""The machine a benchmark runs on: the CPU, the cores this process may use,
the load, and the versions of what is measured (``hyperarm bench``)."""

from __future__ import annotations

import os
import platform
from typing import Any

import numpy as np

from . import __version__


def machine() -> dict[str, Any]:
    """The CPU model, the core counts and the versions of what was measured."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    usable = machine_cores()
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):
        load = None
    info: dict[str, Any] = {
        "cpu": cpu,
        "cores": os.cpu_count() or 1,
        "usable_cores": usable,
        "load_average_1min": load,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "hyperarm": __version__,
        "pinocchio": None,
    }
    pin = _pinocchio()
    if pin is not None:
        info["pinocchio"] = str(pin.__version__)
    return info


def _pinocchio():
    try:
        import pinocchio  # noqa: PLC0415

        return pinocchio
    except ImportError:
        return None


# ---------------------------------------------------------------- resolved-rate steps


def machine_cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1
