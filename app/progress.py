"""A terminal progress bar usable as an engine ``progress(fraction, message)`` callback."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class TerminalProgress:
    """Draws ``label [#####.....]  42%  message`` on stderr; silent when not enabled."""

    def __init__(self, label: str, enabled: bool = True, stream: TextIO | None = None,
                 width: int = 30):
        self.label, self.enabled, self.width = label, enabled, width
        self.stream = stream if stream is not None else sys.stderr
        self._start = time.perf_counter()
        self._last = ""

    def __call__(self, fraction: float, message: str = "") -> None:
        if not self.enabled:
            return
        f = min(max(fraction, 0.0), 1.0)
        filled = int(round(f * self.width))
        bar = "#" * filled + "." * (self.width - filled)
        line = f"\r{self.label} [{bar}] {100 * f:5.1f}%  {message[:60]:<60}"
        if line != self._last:
            self.stream.write(line)
            self.stream.flush()
            self._last = line

    def close(self) -> None:
        if self.enabled and self._last:
            elapsed = time.perf_counter() - self._start
            self.stream.write(f"\n{self.label}: done in {elapsed:.2f} s\n")
            self.stream.flush()
