"""Is the optimisers' budget slack? What a smaller ``optimisation.n_gen`` would have found.

Every strategy JSON of a finished run holds the history of each optimiser run (one per
regular solve or adaptive section, and per restart): the best objective and constraint
violation after every generation. pymoo's GA and PSO with a fixed seed take the same
path whatever the termination, so the best after generation N of that history is what
``n_gen: N`` would have returned for that run. (For adaptive strategies a different
section end moves the next section's start, so later sections are an estimate.)

Usage, from the folder of a finished ``snakemake -c2``::

    python benchmarks/solver_budget.py [results] [--n-gen 20 40 60]

Prints a JSON record: per N, how many runs end at the same best, the relative gap of the
best objective at N to the final one (median, 90th percentile, max) and how many runs
change between feasible and infeasible; and the generation of each run's last
improvement.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np


def optimiser_runs(document: dict) -> list[list[dict]]:
    """The history rows of every optimiser run of one strategy document, per run."""
    runs: dict[tuple, list[dict]] = defaultdict(list)
    for row in document.get("history") or []:
        runs[(row.get("section", 0), row.get("attempt", 0))].append(row)
    return [sorted(rows, key=lambda r: r["generation"]) for rows in runs.values()]


def _best(row: dict) -> tuple[float, float]:
    return (float(row["cv_best"]), float(row["f_best"]))


def budget_table(runs: list[list[dict]], n_gens: list[int]) -> dict:
    """What each budget in ``n_gens`` would have changed over ``runs`` (see module doc)."""
    last_improvement = []
    for rows in runs:
        final = _best(rows[-1])
        changed = [r["generation"] for r in rows if _best(r) != final]
        last_improvement.append(max(changed) + 1 if changed else rows[0]["generation"])
    table = {}
    for n in n_gens:
        gaps, same, flips = [], 0, 0
        for rows in runs:
            at = rows[min(n, len(rows)) - 1]
            final = rows[-1]
            same += _best(at) == _best(final)
            flips += (at["cv_best"] > 0) != (final["cv_best"] > 0)
            scale = max(abs(float(final["f_best"])), 1e-12)
            gaps.append(abs(float(at["f_best"]) - float(final["f_best"])) / scale)
        gaps = np.asarray(gaps)
        table[str(n)] = {
            "runs_with_the_final_best": int(same),
            "relative_gap_median": float(np.median(gaps)),
            "relative_gap_p90": float(np.percentile(gaps, 90)),
            "relative_gap_max": float(gaps.max()),
            "feasibility_changes": int(flips),
        }
    li = np.asarray(last_improvement)
    return {
        "runs": len(runs),
        "generations": int(max(len(rows) for rows in runs)),
        "last_improvement_generation": {
            "median": float(np.median(li)),
            "p90": float(np.percentile(li, 90)),
            "max": int(li.max()),
        },
        "at_n_gen": table,
    }


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", nargs="?", default="results")
    ap.add_argument("--n-gen", type=int, nargs="+", default=[20, 40, 60])
    args = ap.parse_args(argv)
    runs = []
    files = sorted(Path(args.results, "strategy").glob("*/*_*.json"))
    for path in files:
        if path.name == "certification.json":
            continue
        runs.extend(optimiser_runs(json.loads(path.read_text())))
    if not runs:
        raise SystemExit(f"no optimiser history under {args.results}/strategy/*/")
    record = {"strategy_files": len(files), **budget_table(runs, args.n_gen)}
    print(json.dumps(record, indent=2))
    return record


if __name__ == "__main__":
    main()
