"""A stderr progress bar for long runs (DSMC, scenes): silent for short ones."""

from __future__ import annotations

import math
import sys
import time
from typing import TextIO


class ProgressBar:
    """Call with the fraction done (0..1); the bar appears once the run has lasted ``delay``
    seconds and is redrawn at most every ``every`` seconds (always at 1.0). ``close()`` ends
    its line."""

    def __init__(self, label: str, stream: TextIO | None = None, delay: float = 1.0,
                 every: float = 0.2) -> None:
        self.label, self.stream = label, sys.stderr if stream is None else stream
        self.delay, self.every = delay, every
        self.start = time.perf_counter()
        self.last = -math.inf
        self.shown = False

    def __call__(self, fraction: float) -> None:
        now = time.perf_counter()
        elapsed = now - self.start
        if elapsed < self.delay or (now - self.last < self.every and fraction < 1.0):
            return
        self.last = now
        filled = int(30 * fraction)
        eta = elapsed * (1.0 - fraction) / max(fraction, 1e-9)
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (30 - filled)}] "
                          f"{100 * fraction:5.1f}% {elapsed:6.1f} s, ~{eta:.0f} s left ")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """End the bar's line (if it was shown)."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
