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
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fuzzynsb import __version__
from fuzzynsb.errors import InputError
from fuzzynsb.io.yamldoc import load_yaml
from fuzzynsb.sweep.spec import Axis, SweepSpec
from fuzzynsb.theory.counts import Counts

__all__ = ["DEFAULT_ROBOTS", "PointJob", "content_hash", "design_text", "expand"]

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
    budget, counts:
        The falsification budget of ``verify``.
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
    budget: float = 5.0
    counts: Counts | None = None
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
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise InputError(
            f"cannot read file: {exc}", file=path, expected="a readable file"
        ) from None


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


def expand(spec: SweepSpec) -> list[PointJob]:
    """Every point of ``spec``, in order, with its content hash.

    Raises
    ------
    InputError
        If a design or scenario file cannot be read.
    """
    axes = _seed_axis(spec)
    texts: dict[tuple[str | None, str | None], str] = {}
    jobs: list[PointJob] = []
    choices = [range(len(a.values)) for a in axes]
    for index, pick in enumerate(itertools.product(*choices)):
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
        budget = float(opts.get("budget", spec.budget))
        counts = spec.counts
        payload = {
            "task": spec.task,
            "design": texts[where],
            "point": [(a.key, a.texts[i]) for a, i in zip(axes, pick, strict=True)],
            "defaults": {"robots": robots, "budget": budget if spec.task == "verify" else None},
            "counts": None if counts is None or spec.task != "verify" else vars(counts),
        }
        jobs.append(
            PointJob(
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
                budget=budget,
                counts=counts,
                rules_text=texts[where] if scenario is None else None,
            )
        )
    return jobs
