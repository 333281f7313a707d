"""A minimal progress bar that draws only on a terminal.

>>> bar = Progress(3, label="demo", enabled=False)
>>> for _ in range(3):
...     bar.advance()
>>> bar.close()
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """Count ``total`` units of work, drawing a bar on ``stream`` only when it is a TTY.

    Parameters
    ----------
    total:
        Number of units expected.
    label:
        Text shown before the bar.
    stream:
        Where to draw (default: ``sys.stderr`` at the time of the call).
    enabled:
        Force drawing on (``True``) or off (``False``); default: draw iff ``stream.isatty()``.
    """

    def __init__(
        self,
        total: int,
        *,
        label: str = "",
        stream: TextIO | None = None,
        enabled: bool | None = None,
    ) -> None:
        self.total = max(int(total), 1)
        self.label = label
        self.count = 0
        # resolved at call time: a default bound at import would outlive a replaced stderr
        self._stream = sys.stderr if stream is None else stream
        try:
            isatty = bool(self._stream.isatty())
        except (AttributeError, ValueError):  # no isatty, or a closed stream
            isatty = False
        self._enabled = isatty if enabled is None else enabled
        self._last = 0.0

    def advance(self, n: int = 1) -> None:
        """Record ``n`` more units done and redraw at most ten times a second."""
        self.count += n
        if not self._enabled:
            return
        now = time.monotonic()
        if now - self._last < 0.1 and self.count < self.total:
            return
        self._last = now
        frac = min(self.count / self.total, 1.0)
        width = 30
        filled = round(frac * width)
        self._stream.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] {frac:6.1%}")
        self._stream.flush()

    def close(self) -> None:
        """Finish the line (if anything was drawn)."""
        if self._enabled:
            self._stream.write("\n")
            self._stream.flush()
