"""A tiny progress bar on standard error, with no dependency.

>>> from hyperarm.progress import progress
>>> with progress(3, "frames") as bar:
...     for _ in range(3):
...         bar.update()

The bar is drawn only when the stream (standard error by default) is a
terminal. It redraws at most ten times a second and ends with one final
line, ``label [####] 3/3 100% 0.4s``. On anything else (a log file, a pipe,
CI) each bar writes one line when its stage is done, ``label: 3/3 done in
0.4s``, and nothing while it runs, so logs stay short; ``enabled=False``
writes nothing at all.

Bars nest: a bar opened while another is drawing shares its line
(``writing outputs 6/9 | animate arm.gif [###---] 12/60 ...``) and, when it
closes, hands the line back to the outer bar.
"""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO

__all__ = ["Progress", "progress"]

_ACTIVE: list = []  # the bars being drawn, outermost first


class Progress:
    """A progress bar over ``total`` steps; use it through :func:`progress`."""

    width = 30

    def __init__(
        self,
        total: int,
        label: str = "",
        stream: Optional[TextIO] = None,
        enabled: Optional[bool] = None,
    ) -> None:
        self.total = max(int(total), 0)
        self.label = label
        self.count = 0
        self.info = ""
        self.stream = sys.stderr if stream is None else stream
        #: one line when done, for a stream that is not a terminal
        self.lines = False
        if enabled is None:
            isatty = getattr(self.stream, "isatty", None)
            enabled = bool(isatty and isatty())
            self.lines = not enabled
        self.enabled = enabled
        self._start = time.monotonic()
        self._last = -1.0
        self._closed = False

    def update(self, n: int = 1, info: str = "") -> None:
        """Advances the bar by ``n`` steps; ``info`` is shown after the counts."""
        self.count = min(self.count + n, self.total) if self.total else self.count + n
        if info:
            self.info = info
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last >= 0.1 or self.count >= self.total:
            self._last = now
            self._draw(now)

    def _line(self, now: float) -> str:
        elapsed = now - self._start
        if self.total:
            frac = self.count / self.total
            filled = int(round(frac * self.width))
            bar = "#" * filled + "-" * (self.width - filled)
            text = f"{self.label} [{bar}] {self.count}/{self.total} {100 * frac:3.0f}%"
        else:
            text = f"{self.label} {self.count}"
        text += f" {elapsed:.1f}s"
        if self.info:
            text += f" {self.info}"
        outer = _ACTIVE[: _ACTIVE.index(self)] if self in _ACTIVE else []
        outer = [b for b in outer if b.stream is self.stream]
        if outer:
            text = " | ".join(f"{b.label} {b.count}/{b.total}" for b in outer) + " | " + text
        return text

    def _draw(self, now: float) -> None:
        try:
            self.stream.write("\r" + self._line(now) + "\x1b[K")
            self.stream.flush()
        except (OSError, ValueError):  # closed or broken stream: stop drawing
            self.enabled = False

    def close(self, done: bool = True) -> None:
        """Draws the final state and ends the line (once); for a stream that is
        not a terminal, writes the stage's one line (if ``done``)."""
        if self._closed:
            return
        self._closed = True
        if self.lines and done:
            counts = f"{self.count}/{self.total}" if self.total else f"{self.count}"
            info = f" ({self.info})" if self.info else ""
            try:
                self.stream.write(
                    f"{self.label}: {counts} done in {time.monotonic() - self._start:.1f}s{info}\n"
                )
                self.stream.flush()
            except (OSError, ValueError):
                pass
        if self.enabled:
            self._draw(time.monotonic())
        outer = None
        if self in _ACTIVE:
            i = _ACTIVE.index(self)
            del _ACTIVE[i]
            if i > 0 and _ACTIVE[i - 1].stream is self.stream:
                outer = _ACTIVE[i - 1]
        if not self.enabled:
            return
        if outer is not None and outer.enabled:
            outer._draw(time.monotonic())  # the outer bar takes its line back
            return
        try:
            self.stream.write("\n")
            self.stream.flush()
        except (OSError, ValueError):
            pass

    def __enter__(self) -> Progress:
        if self.enabled:
            _ACTIVE.append(self)
            self._draw(time.monotonic())
        return self

    def __exit__(self, exc_type, *exc) -> None:
        self.close(done=exc_type is None)


def progress(
    total: int,
    label: str = "",
    stream: Optional[TextIO] = None,
    enabled: Optional[bool] = None,
) -> Progress:
    """A progress bar over ``total`` steps, as a context manager.

    ``stream`` defaults to ``sys.stderr``; ``enabled`` defaults to whether the
    stream is a terminal (if not, one line is written when the stage is done;
    ``enabled=False``: nothing). ``bar.update(n=1, info="")`` advances it.
    """
    return Progress(total, label, stream=stream, enabled=enabled)
