"""The progress of a study: a bar on a terminal, a line a minute otherwise.

The bar shows done, running, failed, the rate and the time left; the lines
(logs, batch jobs) show the same.
"""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO

from ..progress import Progress

__all__ = ["StudyProgress", "LOG_INTERVAL", "duration"]

#: Seconds between two progress lines when the stream is not a terminal.
LOG_INTERVAL = 60.0


def duration(seconds: float) -> str:
    """``seconds`` as ``1h02m``, ``3m05s`` or ``12s``."""
    if seconds != seconds or seconds == float("inf"):
        return "?"
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    if s >= 60:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s}s"


class StudyProgress:
    """Reports ``done`` of ``total`` designs (``resumed`` of them from disk)."""

    def __init__(
        self,
        total: int,
        resumed: int = 0,
        stream: Optional[TextIO] = None,
        terminal: Optional[bool] = None,
        interval: float = LOG_INTERVAL,
        enabled: bool = True,
    ) -> None:
        self.stream = sys.stderr if stream is None else stream
        if terminal is None:
            isatty = getattr(self.stream, "isatty", None)
            terminal = bool(isatty and isatty())
        self.total, self.resumed = total, resumed
        self.done, self.running, self.failed = resumed, 0, 0
        self.enabled = enabled
        self.interval = interval
        self._start = time.monotonic()
        self._last_line = self._start
        self._bar = Progress(total, "study", stream=self.stream, enabled=enabled and terminal)
        self._bar.count = resumed
        self._bar.__enter__()
        self._terminal = terminal

    def rate(self) -> float:
        """Designs per second finished by this run."""
        dt = time.monotonic() - self._start
        return (self.done - self.resumed) / dt if dt > 0 else 0.0

    def text(self) -> str:
        """``running R, failed F, X designs/s, T left``."""
        rate = self.rate()
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        return (
            f"running {self.running}, failed {self.failed}, {rate:.3g} designs/s, "
            f"{duration(left) if self.done < self.total else '0s'} left"
        )

    def update(self, done: int, running: int, failed: int) -> None:
        """The counts now (``done`` includes the designs resumed from disk)."""
        step = done - self.done
        self.done, self.running, self.failed = done, running, failed
        if not self.enabled:
            return
        if self._terminal:
            self._bar.update(step, info=self.text())
            return
        now = time.monotonic()
        if now - self._last_line >= self.interval:
            self._last_line = now
            self._line()

    def _line(self) -> None:
        try:
            print(f"study: {self.done}/{self.total} done, {self.text()}", file=self.stream)
            self.stream.flush()
        except (OSError, ValueError):
            self.enabled = False

    def close(self) -> None:
        """Ends the bar, or writes the last line."""
        if self._terminal:
            self._bar.info = self.text()
            self._bar.close()
        elif self.enabled:
            self._line()
