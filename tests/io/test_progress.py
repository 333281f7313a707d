"""The progress bar draws only on a terminal."""

from __future__ import annotations

import io

from fuzzynsb.io.progress import Progress


class FakeTTY(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_draws_on_a_tty_only() -> None:
    tty, pipe = FakeTTY(), io.StringIO()
    for stream in (tty, pipe):
        bar = Progress(4, label="work", stream=stream)
        for _ in range(4):
            bar.advance()
        bar.close()
    assert "work [" in tty.getvalue() and "100.0%" in tty.getvalue()
    assert pipe.getvalue() == ""


def test_closed_stream_is_not_a_tty() -> None:
    s = io.StringIO()
    s.close()
    bar = Progress(2, stream=s)
    bar.advance()
    bar.close()
