"""Benchmark: compiled force F(u) against scikit-fuzzy's ControlSystemSimulation.

Per evaluated input, measured in one run on the design of ``examples/paper.yaml``:

* scikit-fuzzy ``ControlSystemSimulation`` (Mamdani, centroid), a Python loop over a few
  hundred random inputs: the baseline;
* ``fuzzynsb.fuzzy.centroid`` (``defuzzify: centroid``, the same universes) on 10^6 inputs;
* ``Design.force`` with ``defuzzify: center-average`` (eq. 3) on 10^6 inputs.

Targets: centroid at least 1,000x, center-average at least 10,000x faster
per element than the baseline. Run ``python benchmarks/bench_fis.py [--quick]`` from the
repository root.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

Arr = NDArray[np.float64]
#: Input peaks of examples/paper.yaml (the range of the random inputs).
PEAKS = (-10.0, -6.0, -3.0, 0.0, 10.0, 25.0, 50.0)


@dataclasses.dataclass
class Setup:
    label: str
    points_in: int
    points_out: int
    simulation: Any  # skfuzzy ControlSystemSimulation
    centroid: Callable[[Arr], Arr]
    center_average: Callable[[Arr], Arr] | None
    center_average_source: str


def _fis_setup(points_out: int | None) -> Setup:
    """The design of examples/paper.yaml through fuzzynsb.fuzzy.design (file's universes by
    default).
    """
    from skfuzzy import control as ctrl

    from fuzzynsb.fuzzy.design import build_design, control_system, load_design

    design = load_design(ROOT / "examples" / "paper.yaml")
    spec = design.spec
    if points_out is not None:
        spec = dataclasses.replace(spec, output=dataclasses.replace(spec.output, points=points_out))
    centroid = build_design(dataclasses.replace(spec, defuzzify="centroid"))
    sim = ctrl.ControlSystemSimulation(control_system(spec))
    return Setup(
        "examples/paper.yaml via fuzzynsb.fuzzy.design",
        spec.input.points,
        spec.output.points,
        sim,
        centroid.force,
        design.force,
        "fuzzynsb.fuzzy.design.load_design(...).force",
    )


def _gaussian_setup() -> Setup:
    """examples/gaussian.yaml: gaussian sets, ``defuzzify: centroid`` (no center-average)."""
    from skfuzzy import control as ctrl

    from fuzzynsb.fuzzy.design import control_system, load_design

    design = load_design(ROOT / "examples" / "gaussian.yaml")
    sim = ctrl.ControlSystemSimulation(control_system(design.spec))
    spec = design.spec
    return Setup(
        "examples/gaussian.yaml via fuzzynsb.fuzzy.design",
        spec.input.points,
        spec.output.points,
        sim,
        design.force,
        None,
        "",
    )


def make_setup(points_out: int | None) -> Setup:
    """The benchmark's design: ``examples/paper.yaml`` (output grid ``points_out`` if given)."""
    return _fis_setup(points_out)


def per_element(fn: Callable[[Arr], Any], u: Arr, repeat: int) -> float:
    """Best wall time per element over ``repeat`` runs."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(u)
        best = min(best, time.perf_counter() - t0)
    return best / u.size


def skfuzzy_loop(sim: Any, u: Arr) -> Arr:
    out = np.empty(u.size)
    for i, v in enumerate(u):
        sim.input["u"] = float(v)
        sim.compute()
        out[i] = sim.output["f"]
    return out


def run(setup: Setup, n_sk: int, n_fast: int, repeat: int) -> dict[str, float]:
    rng = np.random.default_rng(12345)
    u_sk = rng.uniform(PEAKS[0], PEAKS[-1], n_sk)
    u_fast = rng.uniform(PEAKS[0] - 5, PEAKS[-1] + 5, n_fast)
    skfuzzy_loop(setup.simulation, u_sk[:5])  # warm-up
    t0 = time.perf_counter()
    ref = skfuzzy_loop(setup.simulation, u_sk)
    t_sk = (time.perf_counter() - t0) / n_sk
    err = float(np.max(np.abs(setup.centroid(u_sk) - ref)))
    t_cen = per_element(setup.centroid, u_fast, repeat)
    res = {"skfuzzy": t_sk, "centroid": t_cen, "centroid_err": err}
    print(
        f"design: {setup.label}; input points {setup.points_in}, output points {setup.points_out}"
    )
    print(f"  skfuzzy ControlSystemSimulation  {t_sk * 1e6:10.1f} us/input   ({n_sk} inputs)")
    print(
        f"  fuzzynsb centroid                {t_cen * 1e9:10.1f} ns/input   ({n_fast} inputs)"
        f"   ratio {t_sk / t_cen:9.0f}x  (target >= 1,000x: "
        f"{'met' if t_sk / t_cen >= 1000 else 'MISSED'})"
    )
    print(f"    max |centroid - skfuzzy| on the baseline inputs: {err:.1e}")
    if setup.center_average is not None:
        t_ca = per_element(setup.center_average, u_fast, repeat)
        res["center_average"] = t_ca
        print(f"  center-average ({setup.center_average_source})")
        print(
            f"                                   {t_ca * 1e9:10.1f} ns/input   ({n_fast} inputs)"
            f"   ratio {t_sk / t_ca:9.0f}x  (target >= 10,000x: "
            f"{'met' if t_sk / t_ca >= 10_000 else 'MISSED'})"
        )
    return res


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--quick", action="store_true", help="fewer inputs, one design size")
    args = parser.parse_args(argv)
    n_sk, n_fast, repeat = (60, 100_000, 2) if args.quick else (300, 1_000_000, 3)
    sizes: list[int | None] = [None] if args.quick else [None, 1001]
    for points_out in sizes:
        run(make_setup(points_out), n_sk, n_fast, repeat)
        print()
    if not args.quick:
        try:
            gauss = _gaussian_setup()
        except (ImportError, AttributeError, TypeError, OSError) as exc:
            print(f"(gaussian design skipped: {exc!r})")
        else:
            run(gauss, n_sk, n_fast, repeat)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
