"""benchmarks/solver_budget.py: what a smaller n_gen would have returned, read off the
per-generation history of every optimiser run in the strategy JSONs."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _module():
    spec = importlib.util.spec_from_file_location(
        "solver_budget", ROOT / "benchmarks/solver_budget.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _history(section, attempt, f, cv):
    return [
        {"section": section, "attempt": attempt, "generation": g + 1, "f_best": fv, "cv_best": c}
        for g, (fv, c) in enumerate(zip(f, cv, strict=True))
    ]


def test_budget_table_reads_each_run_at_generation_n(tmp_path):
    # run A improves at generations 2 and 4; run B is infeasible until generation 3
    doc = {
        "history": _history(0, 0, [4.0, 2.0, 2.0, 1.0], [0, 0, 0, 0])
        + _history(1, 0, [9.0, 9.0, 5.0, 5.0], [1.0, 0.5, 0, 0])
    }
    folder = tmp_path / "results" / "strategy" / "s"
    folder.mkdir(parents=True)
    (folder / "adaptive_GA.json").write_text(json.dumps(doc))
    (folder / "certification.json").write_text(json.dumps({"history": doc["history"]}))
    record = _module().main([str(tmp_path / "results"), "--n-gen", "2", "3", "4"])
    assert record["runs"] == 2 and record["generations"] == 4  # certification.json skipped
    assert record["last_improvement_generation"]["max"] == 4
    at = record["at_n_gen"]
    assert at["2"]["runs_with_the_final_best"] == 0
    assert at["2"]["feasibility_changes"] == 1  # run B still infeasible at generation 2
    assert at["2"]["relative_gap_max"] == pytest.approx(1.0)  # A: (2 - 1) / 1
    assert at["3"]["runs_with_the_final_best"] == 1 and at["3"]["feasibility_changes"] == 0
    assert at["4"]["runs_with_the_final_best"] == 2 and at["4"]["relative_gap_max"] == 0.0


def test_no_history_is_an_error(tmp_path):
    (tmp_path / "strategy").mkdir()
    with pytest.raises(SystemExit, match="no optimiser history"):
        _module().main([str(tmp_path)])
