# Helpers shared by all stage files (configuration checks, paths, targets).
from importlib.resources import files
from pathlib import Path

from dmfcflow.config import check_config

check_config(config)

RAW_DIR = Path(config["raw_dir"])
RAW_TABLES = ["runs", "polarization", "hfr", "steps", "step_response"]
SCENARIOS = list(config["scenarios"])
ALGORITHMS = list(config["optimisation"]["algorithms"])

# Marker written by the validation rule; every rule that reads raw data depends on it,
# so nothing downstream runs on invalid data.
VALIDATED = "results/validated/raw_data.json"
# The coefficient table every downstream stage uses (fitted or published, per config).
ACTIVE_COEFFICIENTS = "results/model/coefficients.csv"

# The virtual bench's parameter file: the configured one, or the calibrated set shipped in
# the package. Rules that run the bench take it as an input, so a recalibration reruns them.
BENCH_PARAMETERS = config["bench"].get("parameters") or str(
    files("dmfcflow") / "bench" / "calibrated.yaml"
)

# Each rule file registers its final outputs here; `rule all` asks for all of them.
STAGE_TARGETS = {}


def raw_file(name, ext="csv"):
    """Path of a raw-data file in the configured raw_dir."""
    return str(RAW_DIR / f"{name}.{ext}")


def raw_files():
    return [raw_file(t) for t in RAW_TABLES] + [raw_file("cell", "yaml")]


def all_targets(wildcards):
    return sorted({t for targets in STAGE_TARGETS.values() for t in targets})


def bench_truth_file(wildcards):
    """The virtual bench's truth file, when the raw data come from the bench."""
    path = RAW_DIR / "bench_truth.json"
    return [str(path)] if path.exists() else []


# Robust strategies (workflow/rules/deployment.smk, docs/deployment.md): the uncertainty
# inputs and settings of the jobs that solve or evaluate them.
def manual_margin(scenario):
    """A scenario with margin_pct > 0 is held with that manual margin, not robustly."""
    return config["scenarios"][scenario].get("margin_pct", 0.0) > 0


def uncertainty_inputs(w):
    if manual_margin(w.scenario):
        return {}
    return {
        "ensemble": "results/fit/ensemble.csv",
        "mismatch": "results/fit/mismatch.json",
    }


def robustness_params(scenario):
    if manual_margin(scenario):
        return {"confidence": None}
    return {"confidence": config["robustness"]["confidence"]}


def adjustable_params(kind):
    """The adjustable variables (config actuators.*.adjustable) of the adaptive kinds."""
    if kind == "regular":
        return None
    return [k for k, a in config["actuators"].items() if a["adjustable"]]


def scenario_profile(scenario):
    own = config["scenarios"][scenario].get("load_profile")
    return own or config["deployment"]["default_profile"]


def strategy_files(w, kinds=KINDS):
    return expand(
        "results/strategy/{scenario}/{kind}_{algorithm}.json",
        scenario=w.scenario,
        kind=kinds,
        algorithm=ALGORITHMS,
    )


def schedule_files(kinds, scenario="{{scenario}}", ext="json"):
    return expand(
        f"results/schedule/{scenario}/{{kind}}_{{algorithm}}/schedule.{ext}",
        kind=kinds,
        algorithm=ALGORITHMS,
    )


def scenario_requirement(name):
    """A scenario's requirement keys only: editing its load_profile reruns no solve."""
    spec = config["scenarios"][name]
    keys = ("V_set_V", "j_min_A_cm2", "j_max_A_cm2", "band_pct", "margin_pct")
    return {k: spec[k] for k in keys if k in spec}
