"""load_spec reads every format bounded by the document limit, before parsing anything."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats import load_spec, parse_design
from fuzzynsb.io.limits import MAX_DOCUMENT_BYTES

DATA = Path(__file__).resolve().parent / "data"
ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("name", ["paper_matlab.fis", "paper_points.fcl", "paper.fll"])
def test_file_over_the_limit_refused(name: str, tmp_path: Path) -> None:
    text = (DATA / name).read_text()
    comment = {"fis": "%", "fcl": "//", "fll": "#"}[name.rsplit(".", 1)[1]]
    pad = (comment + " padding\n") * (MAX_DOCUMENT_BYTES // 10)
    path = tmp_path / name
    path.write_text(pad + text)
    assert path.stat().st_size > MAX_DOCUMENT_BYTES
    with pytest.raises(RuleFileError, match=rf"file larger than {MAX_DOCUMENT_BYTES} bytes"):
        load_spec(path, distance=10)
    with pytest.raises(RuleFileError, match="larger than"):
        parse_design(pad + text, name.rsplit(".", 1)[1], distance=10)
    # the same file under the limit loads
    path.write_text(text)
    load_spec(path, distance=10)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
@pytest.mark.parametrize("fmt", ["fis", "fcl", "fll"])
def test_endless_file_ends_promptly_in_one_line(fmt: str) -> None:
    cmd = [sys.executable, "-m", "fuzzynsb", "design", "/dev/zero", "--format", fmt]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run(
        [*cmd, "--distance", "10"], capture_output=True, text=True, env=env, timeout=120
    )
    assert run.returncode == 2
    lines = run.stderr.splitlines()
    assert len(lines) == 1 and "larger than" in lines[0] and "Traceback" not in run.stderr
