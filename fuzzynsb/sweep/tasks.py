r"""One point of a sweep computed: a design, a task, a result row.

:func:`run_point` builds the point's design (the rules file, its ``design_edits``, scaled to
``distance`` with :func:`fuzzynsb.fuzzy.transforms.scale_design`) or scenario, and runs the
task through the toolkit's own entry points:

* ``certify`` -- :func:`fuzzynsb.bounds.farthest.certify_radius` checked by
  :func:`~fuzzynsb.bounds.check.check_certificate`, the V-based bound
  (:func:`~fuzzynsb.bounds.vbound.vdot_sum_sq_bound`) and the eventual radius
  (:func:`~fuzzynsb.bounds.eventual_search.certify_eventual`): bounds only, no search;
* ``verify`` -- :func:`fuzzynsb.theory.verify.verify_design` (what ``fuzzynsb verify`` decides);
* ``simulate`` -- :func:`fuzzynsb.swarm.simulate.simulate` of the scenario.

Each returns a flat mapping of JSON values (:data:`TASK_COLUMNS`). A point that fails (an
invalid design, a run that cannot go on) is a row too, with ``status: failed`` and the error:
it does not stop the sweep.
"""

from __future__ import annotations

import dataclasses
import math
import time
import traceback
from pathlib import Path
from typing import Any

from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.eventual_search import certify_eventual
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.vbound import vdot_sum_sq_bound
from fuzzynsb.errors import FuzzyNSBError, InputError, RuleFileError
from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.transforms import scale_design
from fuzzynsb.io.yamldoc import YamlDocument, load_yaml, parse_yaml_text
from fuzzynsb.swarm.overrides import apply_overrides
from fuzzynsb.swarm.scenario import Scenario, load_scenario
from fuzzynsb.swarm.simulate import check_work, simulate
from fuzzynsb.sweep.points import PointJob
from fuzzynsb.theory.paper import READINGS, paper_bound, reading_values
from fuzzynsb.theory.verify import verify_design

__all__ = ["TASK_COLUMNS", "check_point", "point_design", "point_scenario", "run_point"]

#: The result columns of each task, in order.
TASK_COLUMNS: dict[str, tuple[str, ...]] = {
    "certify": (
        "sigma_paper",
        "R_star",
        "R_star_status",
        "R_star_checked",
        "vbound_sum_sq",
        "eventual",
        "eventual_status",
    ),
    "verify": (
        "status",
        "sigma_paper",
        "bound",
        "R_star",
        "eventual",
        "equilibrium_radius",
        "observed_max_radius",
        "observed_sum_sq",
        "observed_diameter",
        "verdict_sum_sq",
        "verdict_max_radius",
        "verdict_diameter",
        "tightness",
        "bracket",
        "consistent",
        "stopped",
    ),
    "simulate": (
        "status",
        "converged",
        "steps",
        *(f"final_{kind}_radius" for kind in ("max", "nearest", "rms")),
        "sum_sq",
        "min_pair_distance",
        "min_obstacle_clearance",
        "reached_goal",
        "sigma_paper",
        *(f"holds_{name}" for name in READINGS),
    ),
}


def _fin(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(float(x)) else float(x)


def _rules_doc(job: PointJob, path: Path) -> YamlDocument:
    """The rules document: from the text the job carries, else read from ``path``."""
    if job.rules_text is not None and job.rules is not None and path == job.rules:
        return parse_yaml_text(job.rules_text, path, error=RuleFileError)
    return load_yaml(path, error=RuleFileError)


def point_design(job: PointJob, base: Design | None = None) -> Design:
    """The design of ``job``: its rules file with the design edits, scaled to its distance.

    ``base`` is used instead of reading ``job.rules`` (the scenario's design for ``simulate``).
    """
    if job.design_edits:
        if job.rules is None:
            if base is None or base.spec.source is None:
                raise RuleFileError("no rules file to edit", expected="a rules file")
            path = base.spec.source
        else:
            path = job.rules
        doc = _rules_doc(job, path)
        data, _ = apply_overrides(doc.data, [f"{k}={t}" for k, t in job.design_edits])
        design = build_design(parse_rules(data, source=path))
    elif base is not None:
        design = base
    else:
        if job.rules is None:
            raise RuleFileError("the point names no rules file", expected="a rules file")
        design = build_design(parse_rules(_rules_doc(job, job.rules)))
    if job.distance is not None:
        design = scale_design(design, job.distance)
    return design


def _certify(job: PointJob) -> dict[str, Any]:
    design = point_design(job)
    robots, dim = int(job.robots or 0), int(job.dim or 2)
    cert = certify_radius(design, robots=robots, dim=dim)
    checked = cert.status == "proved" and bool(check_certificate(cert, design))
    vb = vdot_sum_sq_bound(design, robots)
    ev = certify_eventual(design, cert if checked else vb)
    return {
        "sigma_paper": _fin(paper_bound(design, robots).sigma),
        "R_star": float(cert.bound) if checked and cert.bound is not None else None,
        "R_star_status": cert.status if checked or cert.status != "proved" else "not-checked",
        "R_star_checked": checked,
        "vbound_sum_sq": None if vb.bound_sum_sq is None else float(vb.bound_sum_sq),
        "eventual": None if ev.bound is None else float(ev.bound),
        "eventual_status": ev.status,
    }


def _verify(job: PointJob) -> dict[str, Any]:
    design = point_design(job)
    rep = verify_design(
        design,
        int(job.robots or 0),
        int(job.dim or 2),
        counts=job.counts,
        seed=int(job.seed or 0),
        time_limit=job.time_limit,
    )
    cert = rep.certificate
    eq = rep.equilibria
    out: dict[str, Any] = {
        "status": rep.status,
        "sigma_paper": _fin(rep.sigma),
        "bound": rep.bound,
        "R_star": float(cert.bound) if cert.status == "proved" and cert.bound else None,
        "eventual": None if rep.eventual.bound is None else float(rep.eventual.bound),
        "equilibrium_radius": None if eq is None or eq.status != "found" else eq.worst_radius,
        "tightness": rep.tightness,
        "bracket": rep.bracket,
        "consistent": rep.consistent,
        "stopped": rep.falsification.stopped,
    }
    for name in READINGS:
        out[f"observed_{name}"] = _fin(rep.observed[name])
        out[f"verdict_{name}"] = rep.falsification.readings[name].status
    return out


def point_scenario(job: PointJob) -> Scenario:
    """The scenario of a ``simulate`` point: its overrides applied, its design, its size
    checked against the limits of ``fuzzynsb simulate``
    (:func:`~fuzzynsb.io.limits.check_simulation`)."""
    overrides = list(job.overrides)
    if job.rules is not None:
        overrides.append(f"rules={job.rules}")
    for key, value in (("count", job.robots), ("dim", job.dim), ("seed", job.seed)):
        if value is not None:
            overrides.append(f"robots.{key}={value}")
    if job.scenario is None:
        raise RuleFileError("the point names no scenario file", expected="a scenario file")
    sc = load_scenario(job.scenario, overrides=overrides)
    check_work(sc, file=job.scenario)
    if job.design_edits or job.distance is not None:
        sc = dataclasses.replace(sc, design=point_design(job, sc.design))
    return sc


def check_point(job: PointJob) -> None:
    """Build the point's design (``simulate``: its scenario, with its size checked), compute
    nothing: what :func:`~fuzzynsb.sweep.study.run_sweep` does for
    :func:`~fuzzynsb.sweep.points.probes` before any point runs.

    Raises
    ------
    InputError
        The error of the design or scenario file, its message prefixed by the point.
    """
    try:
        if job.task == "simulate":
            point_scenario(job)
        else:
            point_design(job)
    except InputError as exc:  # the grid's values reach the files as overrides: say so
        message = exc.message.replace("(from --set)", "(a grid value)")
        message = message.replace("(after --set ", "(after the grid values ")
        raise type(exc)(
            f"the point {job.label}: {message}",
            file=exc.file,
            line=exc.line,
            key=exc.key,
            expected=exc.expected,
        ) from None


def _simulate(job: PointJob) -> dict[str, Any]:
    sc = point_scenario(job)
    result = simulate(sc)
    m = result.metrics()
    out = {k: m[k] for k in TASK_COLUMNS["simulate"] if k in m}
    sigma = paper_bound(sc.design, sc.robots.count).sigma
    out["sigma_paper"] = _fin(sigma)
    for name, (_, _, ok) in reading_values(result.final_positions, sigma).items():
        out[f"holds_{name}"] = bool(ok)
    return out


_TASKS = {"certify": _certify, "verify": _verify, "simulate": _simulate}


def run_point(job: PointJob) -> dict[str, Any]:
    """Compute one point: ``{"key", "index", "values", "status", "error", "elapsed", "result"}``.

    ``status`` is ``"ok"``, or ``"failed"`` with ``error`` the error's one-line message (a
    :class:`~fuzzynsb.errors.FuzzyNSBError`) or its type, message and traceback (anything
    else, a bug to report).
    """
    t0 = time.perf_counter()
    status, error, result = "ok", None, None
    try:
        result = _TASKS[job.task](job)
    except FuzzyNSBError as exc:
        status, error = "failed", f"{type(exc).__name__}: {exc}"
    except Exception as exc:  # recorded in the row, with its traceback: the sweep goes on
        status = "failed"
        error = f"{type(exc).__name__}: {exc}\n" + "".join(traceback.format_tb(exc.__traceback__))
    return {
        "key": job.key,
        "index": job.index,
        "values": dict(job.values),
        "status": status,
        "error": error,
        "elapsed": time.perf_counter() - t0,
        "result": result,
    }
