"""The results tables and the figures, read back independently."""

from __future__ import annotations

import csv
import io
import json
import math

from fuzzynsb.plotting.sweep import heatmap_figure, radius_figure
from fuzzynsb.sweep.results import csv_text, jsonl_text, table


def _points() -> list[tuple[dict[str, object], dict[str, object] | None]]:
    out: list[tuple[dict[str, object], dict[str, object] | None]] = []
    for n in (3, 4):
        for d in (10.0, 30.0):
            row = {
                "key": f"k{n}{d}",
                "status": "ok",
                "error": None,
                "elapsed": 0.1,
                "result": {
                    "R_star": n * d / 3 + 0.1,
                    "R_star_status": "proved",
                    "R_star_checked": True,
                    "eventual": None,
                    "sigma_paper": math.pi,
                },
            }
            out.append(({"robots": n, "distance": d}, row))
    out.append(({"robots": 5, "distance": 10.0}, None))  # not reached: missing
    return out


def test_csv_and_jsonl_read_back() -> None:
    head, rows = table(["robots", "distance"], "certify", _points())
    parsed = list(csv.DictReader(io.StringIO(csv_text(head, rows))))
    assert list(parsed[0]) == head
    assert [float(r["R_star"]) for r in parsed[:4]] == [
        3 * 10 / 3 + 0.1,
        3 * 30 / 3 + 0.1,
        4 * 10 / 3 + 0.1,
        4 * 30 / 3 + 0.1,
    ]
    assert float(parsed[0]["sigma_paper"]) == math.pi  # repr: every digit kept
    assert parsed[0]["R_star_checked"] == "true" and parsed[0]["eventual"] == ""
    assert parsed[-1]["status"] == "missing" and parsed[-1]["R_star"] == ""
    lines = [json.loads(x) for x in jsonl_text(head, rows).splitlines()]
    assert [list(x) for x in lines] == [head] * 5
    assert lines[1]["R_star"] == 3 * 30 / 3 + 0.1 and lines[-1]["key"] is None


def test_task_status_column_is_prefixed() -> None:
    head, _ = table(["robots"], "verify", [({"robots": 3}, None)])
    assert head[:2] == ["robots", "task_status"]
    assert head.count("status") == 1 and head[-4:] == ["status", "error", "elapsed", "key"]


def test_figures_show_the_table() -> None:
    head, rows = table(["robots", "distance"], "certify", _points())
    fig = radius_figure(["robots", "distance"], head, rows)
    assert fig is not None
    lines = {ln.get_label(): ln for ln in fig.axes[0].lines}
    shown = lines["distance=30.0"]
    assert list(shown.get_xdata()) == [3.0, 4.0]
    assert list(shown.get_ydata()) == [30.1, 40.1]
    heat = heatmap_figure("robots", "distance", "R_star", rows)
    assert heat is not None
    grid = heat.axes[0].images[0].get_array()
    assert grid[1, 0] == 30.1 and grid[0, 1] == 4 * 10 / 3 + 0.1
    assert radius_figure(["distance"], head, rows) is None  # no robots axis
