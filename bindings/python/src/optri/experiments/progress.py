"""A dependency-free progress bar on stderr."""

from __future__ import annotations

import sys
import time


class Progress:
    """Counts work done out of `total` and shows it on `stream`.

    On a terminal the bar is redrawn in place (at most ten times a second);
    elsewhere (a log, CI) one line is printed per tenth of the work, so that
    the output stays short.
    """

    def __init__(self, total: int, label: str, stream=None, enabled: bool = True):
        self.total = max(int(total), 1)
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.done = 0
        self.start = time.monotonic()
        self._last_draw = 0.0
        self._last_tenth = -1
        self._tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.update(0)

    def update(self, n: int, note: str = "") -> None:
        self.done = min(self.done + n, self.total)
        if not self.enabled:
            return
        now = time.monotonic()
        finished = self.done >= self.total
        if self._tty:
            if finished or now - self._last_draw >= 0.1:
                self._last_draw = now
                self.stream.write("\r" + self._line(now, note))
                self.stream.flush()
        else:
            tenth = self.done * 10 // self.total
            if tenth != self._last_tenth:
                self._last_tenth = tenth
                self.stream.write(self._line(now, note) + "\n")
                self.stream.flush()

    def close(self) -> None:
        if self.enabled and self._tty:
            self.stream.write("\n")
            self.stream.flush()

    def _line(self, now: float, note: str) -> str:
        frac = self.done / self.total
        width = 30
        filled = int(round(frac * width))
        elapsed = now - self.start
        left = f"{elapsed / frac - elapsed:6.1f}s" if frac > 0 else "     ?s"
        bar = "#" * filled + "-" * (width - filled)
        tail = f" {note}" if note else ""
        return (
            f"{self.label} [{bar}] {self.done}/{self.total} trials {100 * frac:5.1f}% "
            f"{elapsed:6.1f}s elapsed, {left} left{tail}"
        )
