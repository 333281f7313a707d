"""The points of a sweep: the grid's Cartesian product, and each point's content hash.

:func:`expand` turns a :class:`~fuzzynsb.sweep.spec.SweepSpec` into one :class:`PointJob` per
point (the first grid key varies slowest, then ``repeat``'s seeds), each carrying everything a
worker needs to compute it, and the content hash that names its result in the store: a SHA-256
over the design text (the rules file, and the scenario file for ``simulate``), the point's
values as written, the task's options and the fuzzynsb version. Change any of them and the
point is computed again; change nothing and a rerun reuses it.

Examples
--------
>>> content_hash({"a": 1}, version="0.1.0") == content_hash({"a": 1}, version="0.1.0")
True
>>> content_hash({"a": 1}, version="0.1.0") == content_hash({"a": 1}, version="0.2.0")
False
"""

from __future__ import annotations

import hashlib
import itertools
import json
import stat
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fuzzynsb import __version__
from fuzzynsb.errors import InputError
from fuzzynsb.io.limits import MAX_DOCUMENT_BYTES, check_document_size
from fuzzynsb.io.yamldoc import load_yaml
from fuzzynsb.sweep.spec import Axis, SweepSpec
from fuzzynsb.theory.counts import Counts, counts_for

__all__ = [
    "DEFAULT_ROBOTS",
    "SIZE_KEYS",
    "PointJob",
    "content_hash",
    "design_text",
    "expand",
    "probes",
]

#: Swarm size of ``verify``/``certify`` points when the grid has no ``robots``.
DEFAULT_ROBOTS = 10


@dataclass(frozen=True)
class PointJob:
    """One point of a sweep, ready to compute (:func:`fuzzynsb.sweep.tasks.run_point`).

    Attributes
    ----------
    key:
        The content hash (the point's file name in the store).
    index:
        Position in the sweep (the row order of the tables).
    task:
        ``"verify"``, ``"certify"`` or ``"simulate"``.
    values:
        The grid values of this point, by grid key (``seed`` added by ``repeat``).
    rules, scenario:
        The design file and (``simulate``) the scenario file.
    rules_text:
        The design file's text (``verify``/``certify``): workers on other machines do not
        need the file.
    design_edits:
        ``(key, text)`` changes of the rules document (``partition.a[4]``).
    distance:
        Scale the design to this distance, if given.
    overrides:
        ``KEY=VALUE`` overrides of the scenario (``simulate``).
    robots, dim, seed:
        Swarm size, dimension and seed (``None``: the scenario's own).
    counts, time_limit:
        The falsification search of ``verify``: its counts (the spec's ``counts:`` over
        :func:`~fuzzynsb.theory.counts.default_counts` of the point's size) and an optional
        wall-clock cap in seconds.
    """

    key: str
    index: int
    task: str
    values: tuple[tuple[str, Any], ...]
    rules: Path | None
    scenario: Path | None
    design_edits: tuple[tuple[str, str], ...] = ()
    distance: float | None = None
    overrides: tuple[str, ...] = ()
    robots: int | None = None
    dim: int | None = None
    seed: int | None = None
    counts: Counts | None = None
    time_limit: float | None = None
    rules_text: str | None = field(default=None, repr=False)

    @property
    def label(self) -> str:
        """``robots=5, dim=2`` (for messages)."""
        return ", ".join(f"{k}={v}" for k, v in self.values)


def content_hash(payload: Mapping[str, Any], *, version: str = __version__) -> str:
    """SHA-256 (24 hex digits) of ``payload`` (JSON, sorted keys) and the version."""
    text = json.dumps({"payload": payload, "version": version}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:24]


def _read(path: Path) -> str:
    """The text of the design or scenario file ``path``: a regular file of at most
    :data:`~fuzzynsb.io.limits.MAX_DOCUMENT_BYTES` (read no further than that)."""
    want = "a readable UTF-8 file"
    try:
        if not stat.S_ISREG(path.stat().st_mode):  # /dev/zero, a FIFO, a folder
            raise InputError("not a regular file", file=path, expected=want)
        with open(path, "rb") as fh:
            blob = fh.read(MAX_DOCUMENT_BYTES + 1)
        if len(blob) > MAX_DOCUMENT_BYTES:
            check_document_size(len(blob), file=path)
        return blob.decode("utf-8")
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"cannot read file: {exc}", file=path, expected=want) from None


def design_text(rules: Path | None, scenario: Path | None) -> str:
    """The text the hash covers: the rules file, or the scenario file and the rules it names."""
    if scenario is None:
        return "" if rules is None else _read(rules)
    text = _read(scenario)
    if rules is None:
        named = load_yaml(scenario).data
        name = named.get("rules") if isinstance(named, dict) else None
        if isinstance(name, str) and name.strip() and "\0" not in name:
            path = Path(name) if Path(name).is_absolute() else scenario.parent / name
            text += "\n---\n" + (_read(path) if path.is_file() else "")
    else:
        text += "\n---\n" + _read(rules)
    return text


def _seed_axis(spec: SweepSpec) -> tuple[Axis, ...]:
    if spec.repeat is None:
        return spec.axes
    seeds = tuple(range(spec.repeat))
    return (*spec.axes, Axis("seed", "special", seeds, tuple(str(s) for s in seeds)))


def _job(
    spec: SweepSpec,
    axes: tuple[Axis, ...],
    pick: tuple[int, ...],
    index: int,
    texts: dict[tuple[str | None, str | None], str],
) -> PointJob:
    """The point ``pick`` (one value index per axis); ``texts`` caches the design texts."""
    opts: dict[str, Any] = {"rules": spec.rules, "scenario": spec.scenario}
    edits: list[tuple[str, str]] = []
    overrides: list[str] = []
    for axis, i in zip(axes, pick, strict=True):
        value, text = axis.values[i], axis.texts[i]
        if axis.kind == "special":
            opts[axis.key] = value
        elif axis.kind == "rules":
            opts["rules"] = Path(value)
        elif axis.kind == "design":
            edits.append((axis.key, text))
        else:
            overrides.append(f"{axis.key}={text}")
    rules, scenario = opts["rules"], opts["scenario"]
    where = (None if rules is None else str(rules), None if scenario is None else str(scenario))
    if where not in texts:
        texts[where] = design_text(rules, scenario)
    values = tuple((a.key, a.values[i]) for a, i in zip(axes, pick, strict=True))
    robots = opts.get("robots", DEFAULT_ROBOTS if spec.task != "simulate" else None)
    verify = spec.task == "verify"
    limit = opts.get("time_limit", spec.time_limit)
    time_limit = None if limit is None or not verify else float(limit)
    counts = counts_for(int(robots or DEFAULT_ROBOTS), spec.counts) if verify else None
    payload = {
        "task": spec.task,
        "design": texts[where],
        "point": [(a.key, a.texts[i]) for a, i in zip(axes, pick, strict=True)],
        "defaults": {"robots": robots, "time_limit": time_limit},
        "counts": None if counts is None else vars(counts),
    }
    return PointJob(
        key=content_hash(payload),
        index=index,
        task=spec.task,
        values=values,
        rules=rules,
        scenario=scenario,
        design_edits=tuple(edits),
        distance=opts.get("distance"),
        overrides=tuple(overrides),
        robots=robots,
        dim=opts.get("dim", 2 if spec.task != "simulate" else None),
        seed=opts.get("seed", 0 if spec.task != "simulate" else None),
        counts=counts,
        time_limit=time_limit,
        rules_text=texts[where] if scenario is None else None,
    )


def expand(spec: SweepSpec) -> list[PointJob]:
    """Every point of ``spec``, in order, with its content hash.

    The number of points is bounded by :data:`~fuzzynsb.io.limits.MAX_SWEEP_POINTS`, checked
    by :func:`~fuzzynsb.sweep.spec.parse_sweep` before this runs.

    Raises
    ------
    InputError
        If a design or scenario file cannot be read.
    """
    axes = _seed_axis(spec)
    texts: dict[tuple[str | None, str | None], str] = {}
    choices = [range(len(a.values)) for a in axes]
    return [
        _job(spec, axes, pick, index, texts)
        for index, pick in enumerate(itertools.product(*choices))
    ]


#: First parts of the scenario keys that set a simulation's size (robots, steps, frames).
SIZE_KEYS: tuple[str, ...] = ("robots", "dim", "time")


def _sizes(axis: Axis) -> bool:
    head = axis.key.split(".")[0].split("[")[0]
    return axis.kind in ("special", "scenario") and head in SIZE_KEYS and axis.key != "seed"


def probes(spec: SweepSpec) -> list[PointJob]:
    """The points checked before a sweep runs: each grid value once, and every size.

    The first point; each point that differs from it in one axis only (for every file of a
    ``rules`` axis, too), so that each value of the grid is built once with the other axes at
    their first values; and, for ``simulate``, every combination of the values of the axes
    that set the simulation's size (``robots``, ``dim``, ``robots.*``, ``time.*``). The seeds
    of ``repeat`` are not varied (every seed is valid). In all, about the sum of the axis
    lengths, not their product.
    """
    axes = _seed_axis(spec)
    grid = range(len(spec.axes))  # without the seeds of repeat
    texts: dict[tuple[str | None, str | None], str] = {}
    first = tuple(0 for _ in axes)

    def vary(base: tuple[int, ...], a: int) -> list[tuple[int, ...]]:
        return [(*base[:a], i, *base[a + 1 :]) for i in range(len(axes[a].values))]

    bases = [first]
    for a in grid:
        if axes[a].kind == "rules":
            bases = vary(first, a)
    picks: dict[tuple[int, ...], None] = {}
    for base in bases:
        picks[base] = None
        for a in grid:
            picks.update(dict.fromkeys(vary(base, a)))
    if spec.task == "simulate":
        sizes = [first]
        for a in grid:
            if _sizes(axes[a]):
                sizes = [p for b in sizes for p in vary(b, a)]
        picks.update(dict.fromkeys(sizes))
    return [_job(spec, axes, pick, -1, texts) for pick in picks]
