"""The lab data sets run start to finish (issue 26 item 5; workflow tier).

Each set of ``tests/fixtures/lab_*`` is copied into a temporary copy of the repository as a
lab would bring it (``data/mylab``); ``dmfcflow init mylab --raw data/mylab`` writes the
config, and ``snakemake -c2 --configfile mylab/config.yaml`` runs on it unedited. A
second ``--configfile`` with small solver budgets only (``tests/fixtures/lab_budget.yaml``:
no collection, no data-dependent value) keeps the tier cheap; the weak cell's run also
chooses the shipped requirement as a second scenario, as a user choosing a scenario
would. Each run must reach summary.json and the reports (and the decision card, once the
decision work's rule is in the workflow), say in them what it skipped,
and leave no traceback in any log.

Until the uncertainty work (issue 23) lands its fallback for refits that fail on small
data sets ("bootstrap: 21 failed refits for 0 members" on the four-run set: stop 7 of
the issue's table; its ``robustness.mode`` key is the sign that it has landed), the
four-run set is run with ``fit.validation_purposes: []`` (the robust band off: the
validation runs are then held-out runs); once it has, with nothing but the budgets.
"""

import json
import shutil
import subprocess
import sys

import pytest
import yaml
from conftest import FIXTURES, ROOT, copy_repo
from conftest import snakemake as _snakemake

pytestmark = pytest.mark.workflow
# Each test reads its own module fixture (one lab set's run): one xdist group per test, so
# that `pytest -m workflow -n 2 --dist loadgroup` runs them on both workers (conftest).

BUDGET = FIXTURES / "lab_budget.yaml"
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
# The decision card (issue 22, results/decision/{scenario}.json): checked once its rule
# is part of the workflow.
DECISION = any(
    "decision/{scenario}.json" in path.read_text() for path in (ROOT / "workflow").rglob("*.smk")
)
SHIPPED_REQUIREMENT = {"V_set_V": 0.30, "j_min_A_cm2": 0.02, "j_max_A_cm2": 0.06, "band_pct": 20.0}


def robust_band_off() -> dict:
    """The config that turns the robust band off until the uncertainty work's fallback
    lands (see the module docstring), then nothing."""
    if "mode" in SCHEMA["properties"]["robustness"].get("properties", {}):
        return {}
    return {"fit": {"validation_purposes": []}}


def lab_run(tmp_path_factory, name, extra=None):
    """(repo, results folder, summary) of one lab set run from its init-written config;
    ``extra(config)`` gives a further config file's content (the user's choices)."""
    repo = copy_repo(tmp_path_factory.mktemp(name))
    shutil.rmtree(repo / "data")
    shutil.copytree(FIXTURES / name, repo / "data" / "mylab")
    done = subprocess.run(
        [sys.executable, "-m", "dmfcflow", "init", "mylab", "--raw", "data/mylab"],
        cwd=repo,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    files = ["mylab/config.yaml", str(BUDGET)]
    if extra:
        written = yaml.safe_load((repo / "mylab/config.yaml").read_text())
        (repo / "extra.yaml").write_text(yaml.safe_dump(extra(written), sort_keys=False))
        files.append("extra.yaml")
    _snakemake(repo, "--configfile", *files)
    results = repo / "results_mylab"
    summary = json.loads((results / "summary.json").read_text())
    return repo, results, summary


def assert_ran_to_reports(results, summary, scenarios=("baseline",)):
    for path in ("reports/campaign.html", "summary.json", "fit/coefficients.csv"):
        assert (results / path).is_file(), path
    for name in scenarios:
        assert (results / f"reports/scenario_{name}.html").is_file(), name
        assert name in summary["scenarios"]
        if DECISION:
            assert (results / f"decision/{name}.json").is_file(), name
    for log in (results / "logs").rglob("*.log"):
        assert "Traceback" not in log.read_text(), log
    html = (results / "reports/campaign.html").read_text()
    assert "What this data set allowed" in html
    for why in summary.get("skipped", {}).values():  # every skipped stage, a sentence
        assert why.split(":")[0] in html


@pytest.fixture(scope="module")
def twelve(tmp_path_factory):
    def extra(written):  # the user adds the shipped efficiency scenario: no co2_ppm here
        efficiency = SHIPPED_REQUIREMENT | {"objective": "efficiency"}
        return {"scenarios": written["scenarios"] | {"efficient": efficiency}}

    return lab_run(tmp_path_factory, "lab_twelve_runs", extra)


@pytest.fixture(scope="module")
def four(tmp_path_factory):
    def extra(_):
        # fit.cv_folds 5 (the shipped value; init wrote 4): capped in the run, with a sentence
        off = robust_band_off()
        return off | {"fit": off.get("fit", {}) | {"cv_folds": 5}}

    return lab_run(tmp_path_factory, "lab_four_runs", extra)


@pytest.fixture(scope="module")
def no_timestamps(tmp_path_factory):
    return lab_run(tmp_path_factory, "lab_no_timestamps")


@pytest.fixture(scope="module")
def other_levels(tmp_path_factory):
    return lab_run(tmp_path_factory, "lab_other_levels")


@pytest.fixture(scope="module")
def weak(tmp_path_factory):
    def extra(written):  # the user keeps the template and chooses the shipped requirement
        return {"scenarios": written["scenarios"] | {"shipped": SHIPPED_REQUIREMENT}}

    return lab_run(tmp_path_factory, "lab_weak_cell", extra)


@pytest.mark.xdist_group("lab_twelve_runs")
def test_twelve_run_campaign(twelve):
    """Issue 26's first data set: stops 2 (reference time), 4 (ANOVA) and 5 (efficiency
    scenario) would each have stopped it at 965649c."""
    _, results, summary = twelve
    assert_ran_to_reports(results, summary)
    assert summary["degradation"]["reference_time_h"] == 0.5
    assert summary["degradation"]["rate_mV_h"] == pytest.approx(1.0, rel=0.2)  # bench: 1 mV/h
    assert any("start of the campaign, 0.5 h" in w for w in summary["data"]["validation_warnings"])
    warnings = summary["sensitivity_design"]["warnings"]
    assert warnings and all("main effects only" in w for w in warnings)
    anova = (results / "sensitivity/anova.csv").read_text()
    assert ",Residual,0," in anova
    assert set(summary["skipped"]) >= {"crossover", "efficiency", "validation", "plant"}
    assert "co2_ppm" in summary["skipped"]["crossover"]
    # stop 5: the efficiency scenario is left out by name, and the reports say why
    why = summary["skipped"]["scenarios.efficient"]
    assert why.startswith("scenario efficient skipped: its objective 'efficiency' needs")
    assert "efficient" not in summary["scenarios"]
    assert not (results / "reports/scenario_efficient.html").exists()
    assert "scenario efficient skipped" in (results / "reports/campaign.html").read_text()


@pytest.mark.xdist_group("lab_four_runs")
def test_four_runs_of_measured_like_curves(four):
    """Issue 26's second data set: stops 1 (t_h 0) and 6 (CV folds)."""
    _, results, summary = four
    assert_ran_to_reports(results, summary)
    assert any("read as no timestamps" in w for w in summary["data"]["validation_warnings"])
    assert summary["degradation"]["compensation"] == "skipped"
    (note,) = [w for w in summary["fit"]["warnings"] if w.startswith("cross-validation: fit.")]
    assert "fit.cv_folds = 5 exceeds the 4 distinct training operating points" in note
    fit = json.loads((results / "fit/fit_summary.json").read_text())
    assert fit["cross_validation"]["folds"] == 4 and fit["cross_validation"]["note"] == note
    assert set(summary["decision_bounds"]["held_constant"]) == {"C_M_mol_L", "F_M_ccm", "F_A_sccm"}


@pytest.mark.xdist_group("lab_no_timestamps")
def test_curves_only_without_timestamps(no_timestamps):
    _, results, summary = no_timestamps
    assert_ran_to_reports(results, summary)
    assert summary["degradation"]["compensation"] == "skipped"
    comp = (results / "preprocess/polarization_compensated.csv").read_text().splitlines()
    header = comp[0].split(",")
    assert all(line.split(",")[header.index("t_h")] == "" for line in comp[1:])
    assert "lifetime" in summary["skipped"]


@pytest.mark.xdist_group("lab_other_levels")
def test_other_design_levels(other_levels):
    """Levels 5 K apart (stop 3), CO2 and HFR: crossover, efficiency and the requirement
    map run too."""
    repo, results, summary = other_levels
    assert_ran_to_reports(results, summary)
    design = json.loads((results / "sensitivity/design.json").read_text())
    assert design["levels"]["T_K"] == [318.0, 323.0, 328.0, 333.0]
    assert all(b["balanced"] for f, b in design["balance"].items() if f != "F_M_ccm")
    for path in ("fit/crossover.json", "sweeps/requirement_map/map.csv"):
        assert (results / path).is_file(), path
    assert "crossover" not in summary.get("skipped", {})


def held(scenario: dict) -> bool:
    """Whether a scenario's requirement is met over its whole range: by one of its
    adaptive strategies, or by the deterministic reference its certification solves
    (the GA/PSO of this tier run on tiny budgets)."""
    adaptive = scenario["strategies"]["adaptive"].values()
    if any("band on all" in r["message"] and "within" in r["message"] for r in adaptive):
        return True
    certified = scenario.get("certification", {}).get("algorithms", {}).values()
    return any(c.get("adaptive", {}).get("reference_status") == "ok" for c in certified)


@pytest.mark.xdist_group("lab_weak_cell")
def test_a_cell_that_cannot_reach_the_shipped_set_point(weak):
    """The template is a set point the cell reaches; the shipped one, chosen as a second
    scenario, is reported infeasible in words, not as a traceback."""
    _, results, summary = weak
    assert_ran_to_reports(results, summary, ("baseline", "shipped"))
    own = summary["scenarios"]["baseline"]
    assert own["V_set_V"] < 0.30 and held(own)
    shipped = summary["scenarios"]["shipped"]
    assert not held(shipped)
    for kind in ("regular", "adaptive"):
        for r in shipped["strategies"][kind].values():
            said = ("cannot be met", "cannot be held with a margin", "exceeds the +-20 % band")
            assert any(words in r["message"] for words in said), r["message"]


# --- dmfcflow validate --configfile rejects exactly what the workflow's start rejects --


def _cases(repo):
    """(name, config files, expected fragment or None) of each input; the raw folders are
    copies under ``repo/data``."""
    data = repo / "data"
    for name in ("lab_twelve_runs", "lab_other_levels"):
        shutil.copytree(FIXTURES / name, data / name)
    bad = data / "celsius"
    shutil.copytree(FIXTURES / "lab_twelve_runs", bad)
    runs = (bad / "runs.csv").read_text().replace(",313,", ",40,", 1)
    (bad / "runs.csv").write_text(runs)
    no_start = data / "no_start"
    shutil.copytree(FIXTURES / "lab_twelve_runs", no_start)
    lines = (no_start / "runs.csv").read_text().splitlines()
    cut = [",".join(c for k, c in enumerate(x.split(",")) if k != 3) for x in lines]
    (no_start / "runs.csv").write_text("\n".join(cut) + "\n")
    for name in ("lab_twelve_runs", "lab_other_levels"):
        done = subprocess.run(
            [sys.executable, "-m", "dmfcflow", "init", f"cfg_{name}", "--raw", f"data/{name}"],
            cwd=repo,
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stderr
    (repo / "results_other" / "validated").mkdir(parents=True)
    marker = {"raw_dir": "data/raw", "files": {"runs.csv": {"sha256": "0" * 64}}}
    (repo / "results_other" / "validated" / "raw_data.json").write_text(json.dumps(marker))
    twelve = "cfg_lab_twelve_runs/config.yaml"
    efficiency = {"eff": SHIPPED_REQUIREMENT | {"objective": "efficiency"}}
    paper_levels = yaml.safe_load((ROOT / "config/config.yaml").read_text())["sensitivity"]
    # on the init-written config of the twelve-run set, but shipped_bounds and
    # efficiency_only (alone, over the shipped config) and paper_levels (on the
    # other-levels set's)
    user = {
        "shipped_bounds": {"raw_dir": "data/lab_twelve_runs", "sensitivity": {"levels": {}}},
        "paper_levels": {"sensitivity": {"levels": paper_levels["levels"]}},
        "typo": {"raw_dir": "data/lab_twelve_run"},
        "celsius": {"raw_dir": "data/celsius"},
        "no_start_h": {"raw_dir": "data/no_start"},
        "reference_time": {"degradation": {"reference_time_h": 0.0}},
        "efficiency_only": {"raw_dir": "data/lab_twelve_runs", "scenarios": efficiency},
        "other_results": {"results_dir": "results_other"},
    }
    expected = {
        "shipped_bounds": "bounds.T_K: [298, 343] reaches beyond the range",
        "paper_levels": "sensitivity.levels: run 'L01': T_K = 318 is not within",
        "typo": "config raw_dir: 'data/lab_twelve_run' is not a folder",
        "celsius": "this looks like degrees Celsius",
        "no_start_h": "t_h gives operating hours but runs.csv has no start_h column",
        "reference_time": "degradation.reference_time_h: 0 h is outside the campaign",
        "efficiency_only": "scenario eff skipped: its objective 'efficiency' needs",
        "other_results": "results folder 'results_other' holds the results of the raw data",
    }
    for k, (name, config) in enumerate(user.items()):
        path = repo / f"case_{name}.yaml"
        base = {
            "paper_levels": ["cfg_lab_other_levels/config.yaml"],
            "shipped_bounds": [],
            "efficiency_only": [],  # (the user's files merge: the template would stay)
        }
        config = {"results_dir": f"results_case{k}"} | config
        path.write_text(yaml.safe_dump(config, sort_keys=False))
        yield name, [*base.get(name, [twelve]), path.name], expected[name]
    yield "valid", [twelve], None


@pytest.mark.xdist_group("lab_validate")
def test_validate_rejects_exactly_what_the_workflow_start_rejects(tmp_path):
    """The same inputs to `dmfcflow validate --configfile` and to the workflow's start
    (parse + the validation job, `snakemake <results>/validated/raw_data.json`): the same
    verdict, the same problems, and for valid inputs the same marker, byte for byte."""
    repo = copy_repo(tmp_path / "repo")
    for name, files, fragment in _cases(repo):
        results = yaml.safe_load((repo / files[-1]).read_text()).get("results_dir")
        results = results or yaml.safe_load((repo / files[0]).read_text())["results_dir"]
        check = subprocess.run(
            [sys.executable, "-m", "dmfcflow", "validate", "--configfile", *files]
            + ["--json", str(tmp_path / f"{name}.json"), "-q"],
            cwd=repo,
            capture_output=True,
            text=True,
        )
        marker = f"{results}/validated/raw_data.json"
        before = (repo / marker).read_bytes() if (repo / marker).exists() else None
        start = _snakemake(repo, "-c1", marker, "--configfile", *files, check=False, cores=False)
        said = start.stdout + start.stderr
        assert (check.returncode == 0) == (start.returncode == 0), (name, check.stderr, said)
        if fragment is None:
            assert check.returncode == 0, check.stderr
            assert (repo / marker).read_bytes() == (tmp_path / f"{name}.json").read_bytes()
            continue
        assert check.returncode == 1 and fragment in check.stderr, (name, check.stderr)
        problems = [x.strip() for x in check.stderr.splitlines()[1:] if x.strip()]
        for line in problems or [check.stderr.split(": ", 1)[1].strip()]:
            assert line in said, (name, line, said[-3000:])
        # nothing written: no marker (or the other data set's, untouched), no --json file
        after = (repo / marker).read_bytes() if (repo / marker).exists() else None
        assert after == before and not (tmp_path / f"{name}.json").exists()
