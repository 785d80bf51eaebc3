"""A small dependency-free progress bar for long commands (stderr).

On a terminal it redraws one line at most ten times a second; elsewhere (logs,
CI) it prints a line at every 10 % so the output stays short.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _clock(seconds: float) -> str:
    m, s = divmod(int(seconds + 0.5), 60)
    return f"{m}:{s:02d}"


class Progress:
    """``Progress("train", 1500, unit="games")``; call ``update(done)``, then ``close()``."""

    def __init__(self, desc: str, total: int, unit: str = "", stream: TextIO | None = None):
        self.desc = desc
        self.total = max(int(total), 1)
        self.unit = unit
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = time.monotonic()
        self.done = 0
        self._last_draw = 0.0
        self._last_decile = -1

    def _line(self) -> str:
        frac = min(self.done / self.total, 1.0)
        width = 30
        filled = int(frac * width)
        elapsed = time.monotonic() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else 0.0
        bar = "#" * filled + "." * (width - filled)
        return (
            f"{self.desc} [{bar}] {self.done}/{self.total} {self.unit} "
            f"{frac:4.0%} {rate:.1f}/s elapsed {_clock(elapsed)} eta {_clock(eta)}"
        )

    def update(self, done: int) -> None:
        """Sets the number of finished items."""
        self.done = done
        now = time.monotonic()
        if self.tty:
            if now - self._last_draw >= 0.1 or done >= self.total:
                self.stream.write("\r" + self._line())
                self.stream.flush()
                self._last_draw = now
        else:
            decile = int(10 * min(done / self.total, 1.0))
            if decile > self._last_decile:
                self._last_decile = decile
                self.stream.write(self._line() + "\n")
                self.stream.flush()

    def close(self) -> None:
        """Draws the final state and ends the line."""
        if self.tty:
            self.stream.write("\r" + self._line() + "\n")
        elif self._last_decile < 10:
            self.stream.write(self._line() + "\n")
        self.stream.flush()
