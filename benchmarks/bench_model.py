"""Throughput of the vectorised semi-empirical model (point evaluations per second).

Usage: python benchmarks/bench_model.py [--points N] [--j M] [--repeats R]

Evaluates ``voltage_grid`` for N random operating points x M current densities (the
optimisers' shape) and reports the best of R repeats. numpy's elementwise kernels use
one core, so this is a one-core number. Target: >= 1e7 point evaluations per second.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from dmfcflow.model.parameters import published_parameters
from dmfcflow.model.semi_empirical import voltage_grid


def measure(n_points: int, n_j: int, repeats: int) -> dict:
    rng = np.random.default_rng(0)
    X = rng.uniform([298, 0.25, 3.5, 81.2], [343, 2.0, 5.5, 140.8], size=(n_points, 4))
    j = np.linspace(0.02, 0.06, n_j)
    p = published_parameters()
    voltage_grid(X[:10], j, p)  # warm-up
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        voltage_grid(X, j, p)
        best = min(best, time.perf_counter() - t0)
    return {
        "operating_points": n_points,
        "current_densities": n_j,
        "evaluations": n_points * n_j,
        "best_seconds": best,
        "evaluations_per_second": n_points * n_j / best,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=20000)
    ap.add_argument("--j", type=int, default=81)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json", action="store_true", help="print JSON only")
    args = ap.parse_args()
    result = measure(args.points, args.j, args.repeats)
    if args.json:
        print(json.dumps(result))
    else:
        print(
            f"{result['evaluations']:,} evaluations ({args.points:,} points x {args.j} j) "
            f"in {result['best_seconds'] * 1e3:.1f} ms: "
            f"{result['evaluations_per_second'] / 1e6:.1f} M evaluations/s"
        )


if __name__ == "__main__":
    main()
