"""Benchmark of the requirement maps (issue 13): scenarios per second through Snakemake.

Target: a 1,000-scenario map (25 V_set x 40 bands) in <= 60 s wall with ``snakemake -c2``,
certification included, from the fitted coefficients. Also shows how the time grows
from 10 to 100 to 1,000 to 10,000 scenarios. Run from the repository root after the fit
(``snakemake -c2 results/model/coefficients.csv results/fit/crossover.json``)::

    PYTHONPATH=$PWD/src python benchmarks/bench_sweep.py [--sizes 10 100 1000 10000]
        [--cores 2] [--chunk-size 500]

Each size is a sweep ``bench_<n>`` added through an extra ``--configfile``; only the
sweep rules may run (``--allowed-rules``), from a clean ``results/sweeps/bench_<n>/``.
Prints a table and a JSON record. The default chunk of 500 scenarios gives each of the
two cores one chunk of the 1,000-scenario map: a chunk job pays ~2-10 s of Python imports
(pandas, scipy, pymoo; more under load) before ~30 ms per scenario of solving.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

#: (V_set values, bands) of each size; 1,000 is the issue's 25 x 40.
SHAPES = {10: (2, 5), 100: (10, 10), 1000: (25, 40), 10000: (100, 100)}


def sweep_spec(n: int, chunk_size: int) -> dict:
    nv, nb = SHAPES.get(n) or (int(math.sqrt(n)), int(math.ceil(n / int(math.sqrt(n)))))
    return {
        "V_set_V": {"start": 0.20, "stop": 0.45, "num": nv},
        "band_pct": {"start": 5.0, "stop": 30.0, "num": nb},
        "j_min_A_cm2": 0.02,
        "j_max_A_cm2": 0.06,
        "chunk_size": chunk_size,
    }


def run_size(n: int, cores: int, chunk_size: int) -> dict:
    name = f"bench_{n}"
    out = Path("results/sweeps") / name
    shutil.rmtree(out, ignore_errors=True)
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        yaml.safe_dump({"sweeps": {name: sweep_spec(n, chunk_size)}}, fh)
        extra = fh.name
    cmd = [
        "snakemake",
        f"-c{cores}",
        "--quiet",
        "all",
        "--configfile",
        "config/config.yaml",
        extra,
        "--allowed-rules",
        "sweep_chunk",
        "sweep_map",
        "--",
        f"{out}/map.csv",
    ]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=os.environ.copy())
    wall = time.perf_counter() - t0
    os.unlink(extra)
    if proc.returncode:
        sys.stderr.write(proc.stdout[-3000:] + proc.stderr[-3000:])
        raise SystemExit(f"snakemake failed for {n} scenarios")
    summary = json.loads((out / "map.json").read_text())
    return {
        "n_scenarios": summary["n_scenarios"],
        "n_chunks": -(-summary["n_scenarios"] // chunk_size),
        "wall_s": round(wall, 2),
        "scenarios_per_s": round(summary["n_scenarios"] / wall, 1),
        "n_feasible": summary["n_feasible"],
        "n_certified": summary["n_certified"],
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--chunk-size", type=int, default=500)
    ap.add_argument("--budget-s", type=float, default=60.0, help="target for 1,000 scenarios")
    args = ap.parse_args(argv)
    for need in ("results/model/coefficients.csv", "results/fit/crossover.json"):
        if not Path(need).is_file():
            raise SystemExit(f"{need} is missing: run the fit first (fitted coefficients)")
    rows = [run_size(n, args.cores, args.chunk_size) for n in args.sizes]
    print(f"{'scenarios':>10} {'chunks':>7} {'wall (s)':>9} {'scen/s':>8} {'certified':>10}")
    for r in rows:
        print(
            f"{r['n_scenarios']:>10} {r['n_chunks']:>7} {r['wall_s']:>9.2f} "
            f"{r['scenarios_per_s']:>8.1f} {r['n_certified']:>10}"
        )
    target = next((r for r in rows if r["n_scenarios"] == 1000), None)
    record = {"cores": args.cores, "chunk_size": args.chunk_size, "runs": rows}
    if target:
        record["target_1000_within_budget"] = bool(target["wall_s"] <= args.budget_s)
    print(json.dumps(record, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
