"""A minimal progress bar that draws only on a terminal.

>>> bar = Progress(3, label="demo", stream=None)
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
        Where to draw (default ``sys.stderr``); ``None`` disables drawing.
    enabled:
        Force drawing on (``True``) or off (``False``); default: draw iff ``stream.isatty()``.
    """

    def __init__(
        self,
        total: int,
        *,
        label: str = "",
        stream: TextIO | None = sys.stderr,
        enabled: bool | None = None,
    ) -> None:
        self.total = max(int(total), 1)
        self.label = label
        self.count = 0
        self._stream = stream
        isatty = bool(stream is not None and hasattr(stream, "isatty") and stream.isatty())
        self._enabled = isatty if enabled is None else (enabled and stream is not None)
        self._last = 0.0

    def advance(self, n: int = 1) -> None:
        """Record ``n`` more units done and redraw at most ten times a second."""
        self.count += n
        if not self._enabled or self._stream is None:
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
        if self._enabled and self._stream is not None:
            self._stream.write("\n")
            self._stream.flush()
