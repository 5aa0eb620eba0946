"""The tracking step timed from C, for ``hyperarm bench``: the C library of
``crates/hyperarm-c`` built with cargo, the program ``examples/c/step_bench.c``
compiled with the system's C compiler and run in every round of the bench,
beside the Rust and Python rows of the same run.

It needs the source tree (found from the current folder upwards, or from
``$HYPERARM_SOURCE_DIR``), cargo and a C compiler (``$CC``, else ``cc`` or
``gcc``); without them the bench leaves the C rows out and says why.
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import statistics
import subprocess
import tempfile
from typing import Any, Callable, Optional, Union

#: The crate of the C library, relative to the source tree.
CRATE = pathlib.Path("crates") / "hyperarm-c"
#: The bench program, relative to the source tree.
PROGRAM = pathlib.Path("examples") / "c" / "step_bench.c"


def source_dir() -> Optional[pathlib.Path]:
    """The source tree: ``$HYPERARM_SOURCE_DIR``, else the current folder or the
    first of its parents that holds ``crates/hyperarm-c``; None if there is none."""
    env = os.environ.get("HYPERARM_SOURCE_DIR")
    starts = [pathlib.Path(env)] if env else [pathlib.Path.cwd(), *pathlib.Path.cwd().parents]
    for d in starts:
        if (d / CRATE / "Cargo.toml").is_file():
            return d.resolve()
    return None


def build_library(root: pathlib.Path, profile: str = "test") -> dict[str, pathlib.Path]:
    """Builds the static and shared libraries with ``cargo build --profile PROFILE``
    and returns their paths by kind (``"staticlib"``, ``"cdylib"``).

    Raises RuntimeError with cargo's last lines when the build fails."""
    cmd = ["cargo", "build", "-q", "-p", "hyperarm-c", "--lib", "--profile", profile]
    out = subprocess.run(
        [*cmd, "--message-format=json"], cwd=root, capture_output=True, text=True, check=False
    )
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{out.stderr[-3000:]}")
    files: list[pathlib.Path] = []
    for line in out.stdout.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg["target"]["name"] == "hyperarm":
            files += [pathlib.Path(f) for f in msg["filenames"]]
    # the core's library target has the same name but makes an .rlib only
    return {
        "staticlib": next(f for f in files if f.suffix == ".a"),
        "cdylib": next(f for f in files if f.suffix in (".so", ".dylib")),
    }


def c_compiler() -> Optional[str]:
    """``$CC``, else ``cc`` or ``gcc`` on the PATH (None if none)."""
    for cc in (os.environ.get("CC"), "cc", "gcc"):
        if cc and shutil.which(cc):
            return cc
    return None


class StepTimer:
    """One repeat runs the compiled program: the median of its steps (ns); the
    99th percentiles and the means of the repeats are kept in :attr:`p99` and
    :attr:`mean`."""

    def __init__(self, exe: pathlib.Path, steps: int) -> None:
        self.exe, self.steps = exe, steps
        self.p99: list[float] = []
        self.mean: list[float] = []

    def __call__(self) -> float:
        out = subprocess.run(
            [str(self.exe), str(self.steps)], capture_output=True, text=True, check=True
        )
        values = dict(line.split() for line in out.stdout.splitlines())
        self.p99.append(float(values["p99_ns"]))
        self.mean.append(float(values["mean_ns"]))
        return float(values["median_ns"])


def step_timer(steps: int, profile: str) -> Union[StepTimer, str]:
    """The timer of the C step (the library built with ``profile``), or why there
    is none."""
    root = source_dir()
    if root is None:
        return "needs the source tree (crates/hyperarm-c; set HYPERARM_SOURCE_DIR)"
    cc = c_compiler()
    if cc is None or shutil.which("cargo") is None:
        return "needs cargo and a C compiler (CC, cc or gcc)"
    try:
        libs = build_library(root, profile)
    except (RuntimeError, OSError, StopIteration) as e:
        return f"the C library did not build ({str(e).strip().splitlines()[-1]})"
    exe = pathlib.Path(tempfile.mkdtemp(prefix="hyperarm-bench-c-")) / "step_bench"
    cmd = [cc, "-std=c11", "-O2", f"-I{root / CRATE / 'include'}", str(root / PROGRAM)]
    cmd += [str(libs["staticlib"]), "-lpthread", "-ldl", "-lm", "-o", str(exe)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        return f"{cc} failed: {out.stderr.strip()[-300:]}"
    return StepTimer(exe, steps)


#: The rows' labels.
MEDIAN_LABEL = "one tracking step from C: hyperarm_tracker_step, median"
P99_LABEL = "one tracking step from C: hyperarm_tracker_step, 99th percentile"
MEAN_LABEL = "one tracking step from C: hyperarm_tracker_step, mean (as the Rust row)"


def add_rows(row: Callable[..., None], steps: int, quick: bool) -> Union[Callable, str]:
    """Registers the C median row through ``row(key, label, where, timer)`` (the
    library built in the test profile for a quick run, else in release). Returns
    the function that appends the 99th-percentile and mean rows to the timed
    rows, or why there are no C rows."""
    timer = step_timer(steps, "test" if quick else "release")
    if isinstance(timer, str):
        return timer
    row("c_step", MEDIAN_LABEL, "C", timer)

    def finish(rows: list[dict[str, Any]]) -> None:
        for key, label, values in (
            ("c_step_p99", P99_LABEL, timer.p99),
            ("c_step_mean", MEAN_LABEL, timer.mean),
        ):
            rows.append(
                {
                    "key": key,
                    "label": label,
                    "where": "C",
                    "ns": float(statistics.median(values)),
                    "products": None,
                }
            )

    return finish
