# Helpers shared by all stage files: configuration checks, the path of every result
# artifact (defined here once; rules, scripts and notebooks get paths from these), and
# targets. Contents of the artifacts: docs/output_contract.md.
import os
import sys
from importlib.resources import files
from pathlib import Path

from dmfcflow.bench.parameters import bench_parameter_file
from snakemake.exceptions import WorkflowError
from snakemake.logging import logger

from dmfcflow.cluster import slurm_settings_warning
from dmfcflow.strategy.kinds import strategy_labels
from dmfcflow.model.parameters import parameter_set_file
from dmfcflow.sources import code_versions, package_root
from dmfcflow.data import availability, preflight
from dmfcflow import workspace

# glibc's allocator in every job: large numpy temporaries (the engine's grids and tables)
# taken from the heap and the heap kept, instead of mapped and unmapped at every operation
# (page faults were 19 % of the solves' time, issue 25; docs/strategy.md). A value set
# in the environment wins.
for _name, _value in {
    "MALLOC_MMAP_THRESHOLD_": "268435456",
    "MALLOC_TRIM_THRESHOLD_": "268435456",
}.items():
    os.environ.setdefault(_name, _value)

# A SLURM run without account or partition goes out with guessed ones: say so (dry runs too).
_slurm_warning = slurm_settings_warning(
    sys.argv, getattr(workflow.resource_settings.default_resources, "args", None)
)
if _slurm_warning:
    logger.warning(_slurm_warning)

RAW_DIR = Path(config["raw_dir"])
RAW_TABLES = ["runs", "polarization", "hfr", "steps", "step_response"]
# The parse-time plan (dmfcflow.data.preflight.run_plan, also run by `dmfcflow validate
# --configfile`). Missing inputs are errors here, before any job runs (naming the config
# key and what the file is for), so a typo never reruns nothing and leaves old results
# in place; so is a config whose every scenario needs data raw_dir lacks.
try:
    PLAN = preflight.run_plan(config)
except (availability.MissingInputError, preflight.PlanError) as err:
    raise WorkflowError(str(err)) from None
# What the data allow (docs/data_contract.md): a stage the data cannot support is left
# out of the DAG, and so is a scenario whose objective needs such a stage (key
# "scenarios.<name>"); each sentence goes to the validation marker, summary.json and
# the reports.
RAW_FACTS = PLAN.facts
STAGE_PLAN = PLAN.stages
# degradation.reference_time_h: null is the start of the campaign (the first start_h in
# runs.csv); every rule reads the value resolved here.
config["degradation"]["reference_time_h"] = PLAN.reference_time_h
# A factor constant over the training runs is not identified, so not a decision variable:
# the strategies' bounds collapse onto its value (summary.json: decision_bounds).
CONSTANT_FACTORS = PLAN.constant_factors
STRATEGY_BOUNDS = PLAN.strategy_bounds
# The scenarios solved: those of the config whose needs the data meet.
SCENARIOS = PLAN.scenarios
ALGORITHMS = list(config["optimisation"]["algorithms"])
# The (kind, algorithm) pairs of every scenario: GA/PSO for the paper's kinds, the engine
# for ours (dmfcflow.strategy.kinds.strategy_labels, the one list)
LABELS = strategy_labels(ALGORITHMS)

# ---------------------------------------------------------------------------------------
# Result paths, one constant per artifact (wildcards: {scenario}, {kind}, {algorithm}),
# all under config results_dir (default "results"): a data set's results, logs and
# benchmarks live in a folder of their own, stamped with the raw data they come from.
# ---------------------------------------------------------------------------------------
RESULTS_DIR = config["results_dir"]


def result(name):
    """Path of result artifact ``name`` (wildcards kept) under config results_dir."""
    return f"{RESULTS_DIR}/{name}"


def logfile(name):
    """Path of a job's log or benchmark file ``name``, under ``<results_dir>/logs``."""
    return f"{RESULTS_DIR}/logs/{name}"


# The data-set stamp, which raw data this folder holds (written by results.smk).
DATASET_STAMP = result("dataset.json")
# Stage 1, audit of the printed coefficients
AUDIT_PAPER_POINTS = result("audit/paper_points.csv")
AUDIT_REACHABILITY = result("audit/reachability.json")
AUDIT_ROUNDING = result("audit/rounding_sensitivity.csv")
AUDIT_FIGURE = result("audit/audit.png")
# Stage 2, validation marker: every rule that reads raw data lists it as an input, so
# nothing downstream runs on invalid data.
VALIDATED = result("validated/raw_data.json")
# Stage 3, degradation compensation
DEGRADATION_FIT = result("preprocess/degradation_fit.csv")
DEGRADATION_SUMMARY = result("preprocess/degradation_summary.json")
COMPENSATED = result("preprocess/polarization_compensated.csv")
DEGRADATION_FIGURE = result("preprocess/degradation.png")
# Stage 4, model fit, crossover sub-model and the active coefficient table (fitted or
# published, per config) that every downstream stage uses
FIT_COEFFICIENTS = result("fit/coefficients.csv")
FIT_SUMMARY = result("fit/fit_summary.json")
FIT_RESIDUALS = result("fit/residuals.csv")
FIT_PARITY_FIGURE = result("fit/parity.png")
FIT_RUNS_FIGURE = result("fit/runs.png")
FIT_VALIDATION_FIGURE = result("fit/validation.png")
CROSSOVER_MODEL = result("fit/crossover.json")
FIT_BENCH_COMPARISON = result("fit/bench_comparison.json")
FIT_BENCH_COMPARISON_GRID = result("fit/bench_comparison.csv")
CROSSOVER_FIGURE = result("fit/crossover.png")
ACTIVE_COEFFICIENTS = result("model/coefficients.csv")
# Stage 5, sensitivity
SENSITIVITY_RESPONSES = result("sensitivity/responses.csv")
SENSITIVITY_MAIN_EFFECTS = result("sensitivity/main_effects.csv")
SENSITIVITY_RESPONSE_TABLE = result("sensitivity/response_table.csv")
SENSITIVITY_ANOVA = result("sensitivity/anova.csv")
SENSITIVITY_LEVEL_SNAPS = result("sensitivity/level_snaps.csv")
SENSITIVITY_MISSING = result("sensitivity/missing_responses.csv")
SENSITIVITY_DESIGN = result("sensitivity/design.json")
SENSITIVITY_FIGURE = result("sensitivity/main_effects.png")
SENSITIVITY_SWEEPS = result("sensitivity/model_sweeps.csv")
SENSITIVITY_DERIVATIVES = result("sensitivity/model_derivatives.csv")
SENSITIVITY_SWEEP_SUMMARY = result("sensitivity/model_sweep_summary.csv")
SENSITIVITY_SWEEPS_FIGURE = result("sensitivity/model_sweeps.png")
SENSITIVITY_PAPER_COMPARISON = result("sensitivity/paper_comparison.csv")
# Stages 6-7, strategies per scenario
STRATEGY_DIR = result("strategy/{scenario}")
STRATEGY_RESULT = result("strategy/{scenario}/{kind}_{algorithm}.json")
CERTIFICATION = result("strategy/{scenario}/certification.json")
CURVES = result("strategy/{scenario}/curves.csv")
STRATEGIES_FIGURE = result("strategy/{scenario}/strategies.png")
CONVERGENCE_FIGURE = result("strategy/{scenario}/convergence.png")
PLANT_CHECK = result("strategy/{scenario}/plant_check.csv")
OVERVIEW_FIGURE = result("strategy/{scenario}/overview.png")
STRATEGY_SUMMARY = result("strategy/summary.csv")
SCENARIOS_FIGURE = result("strategy/scenarios.png")
# Reach per scenario: the voltages the box can make at each j (reach.smk)
REACH_TABLE = result("reach/{scenario}.csv")
REACH_FIGURE = result("reach/{scenario}.png")
# The uncertainty band (fit.smk, docs/uncertainty.md): fold refits, out-of-sample
# calibration table and verdict, one band per scenario, its coverage on the plant, and
# the summary of both (band.json, coverage.csv)
FIT_ENSEMBLE = result("fit/ensemble.csv")
FIT_COEFFICIENT_INTERVALS = result("fit/coefficient_intervals.csv")
FIT_BAND_CALIBRATION = result("fit/band_calibration.csv")
FIT_BAND_REFITS = result("fit/band_refits.json")
FIT_SCENARIO_BAND = result("fit/band/{scenario}.json")
FIT_SCENARIO_COVERAGE = result("fit/coverage/{scenario}.csv")
FIT_SCENARIO_COVERAGE_FIGURE = result("fit/coverage/{scenario}.png")
FIT_BAND = result("fit/band.json")
FIT_COVERAGE = result("fit/coverage.csv")
# From strategy to controller (deployment.smk, docs/deployment.md)
DYNAMICS_DIR = result("dynamics/{scenario}")
SCHEDULE_DIR = result("schedule/{scenario}")
LIFETIME_DIR = result("lifetime/{scenario}")
# The decision layer (SPEC section 9; deployment.smk, docs/deployment.md): the decision
# card and the feedback baseline; it reads the reach table and the band facts above.
DECISION = result("decision/{scenario}.json")
FEEDBACK_SCHEDULE = result("schedule/{scenario}/feedback_PI/schedule.json")
FEEDBACK_CHECK = result("schedule/{scenario}/feedback_check.csv")
# The virtual bench's own artifacts (bench.smk; not part of `all`)
BENCH_DIR = result("bench")
# trade-off fronts per scenario and the comparison of both objectives
FRONT_REGULAR = result("strategy/{scenario}/front_regular.csv")
FRONT_ADAPTIVE = result("strategy/{scenario}/front_adaptive.csv")
FRONT_MARKS = result("strategy/{scenario}/front_marks.csv")
FRONT_FIGURE = result("strategy/{scenario}/front.png")
EFFICIENCY_OBJECTIVES = result("analysis/efficiency_objectives.csv")
EFFICIENCY_CLAIMS = result("analysis/efficiency_claims.csv")
# requirement maps (config sweeps)
SWEEP_CHUNK = result("sweeps/{sweep}/chunk_{chunk}.csv")
SWEEP_MAP = result("sweeps/{sweep}/map.csv")
SWEEP_MAP_SUMMARY = result("sweeps/{sweep}/map.json")
SWEEP_MAP_FIGURE = result("sweeps/{sweep}/map.png")
# Stages 8-10, analyses
EFFICIENCY_TABLE = result("analysis/{scenario}/efficiency.csv")
EFFICIENCY_SUMMARY = result("analysis/{scenario}/efficiency_summary.json")
EFFICIENCY_FIGURE = result("analysis/{scenario}/efficiency.png")
EFFICIENCY_VALIDATION_TABLE = result("analysis/efficiency_validation.csv")
EFFICIENCY_VALIDATION_SUMMARY = result("analysis/efficiency_validation.json")
EFFICIENCY_VALIDATION_FIGURE = result("analysis/efficiency_validation.png")
MECHANISM_TABLE = result("analysis/{scenario}/mechanism.csv")
MECHANISM_PROFILES = result("analysis/{scenario}/mechanism_profiles.csv")
MECHANISM_FIGURE = result("analysis/{scenario}/mechanism.png")
PROFILES_FIGURE = result("analysis/{scenario}/profiles.png")
RESPONSE_TABLE = result("analysis/response.csv")
RESPONSE_FIGURE = result("analysis/response.png")
# Stage 11, headline numbers and reports
SCENARIO_SUMMARY = result("summary/{scenario}.json")
SUMMARY = result("summary.json")
PAPER_COMPARISON = result("paper_comparison.csv")
SCENARIO_REPORT_NOTEBOOK = result("reports/scenario_{scenario}.ipynb")
SCENARIO_REPORT = result("reports/scenario_{scenario}.html")
CAMPAIGN_REPORT_NOTEBOOK = result("reports/campaign.ipynb")
CAMPAIGN_REPORT = result("reports/campaign.html")


# A results folder holds one data set: a run whose raw data differ from those the folder
# was made from (its stamp, else its validation marker) stops here, naming the folder,
# the raw_dir and the key to set (dmfcflow.workspace; README "Your own results folder").
def on_disk(path):
    """Where a result path lies from the working directory (a module's prefix applied)."""
    return str(workflow.modifier.path_modifier.replace_prefix(path))


try:
    workspace.check_results_dir(
        on_disk(RESULTS_DIR), RAW_DIR, on_disk(DATASET_STAMP), on_disk(VALIDATED)
    )
except workspace.MixedResultsError as err:
    raise WorkflowError(str(err)) from None

# Files that ship with the workflow (notebooks, schemas), resolved from this file's own
# location, so that the workflow also runs as another workflow's `module`.
WORKFLOW_DIR = Path(workflow.current_basedir.get_path_or_uri(secret_free=True)).parent
# The project: the working directory, or the workflow's own folder when the working
# directory lies inside it (the quick profile's .test/).
PROJECT_DIR = Path.cwd().resolve()
if PROJECT_DIR.is_relative_to(WORKFLOW_DIR.parent.resolve()):
    PROJECT_DIR = WORKFLOW_DIR.parent.resolve()
PACKAGE_DIR = package_root().resolve()


def project_path(path):
    """``path`` as a declared input, marked local (a module's prefix does not move it):
    relative to the working directory when it lies in the project, so a moved or copied
    project reruns nothing; absolute when it lies elsewhere or in the installed package
    (whose code and data stay where they are when the project moves)."""
    path = Path(path).resolve()
    inside = path.is_relative_to(PROJECT_DIR) and not path.is_relative_to(PACKAGE_DIR)
    return local(os.path.relpath(path) if inside else str(path))


# The virtual bench's parameter file: the configured one (a shipped set's name or a path),
# or the calibrated set shipped in the package. Rules that run the bench take it as an
# input, so a recalibration reruns them (local: a module prefix does not move it).
BENCH_PARAMETERS = project_path(bench_parameter_file(config["bench"].get("parameters")))


# The file of the "published" coefficient set (config model.published_set): an input of
# the rules that read it, so editing that YAML reruns them.
PUBLISHED_SET = project_path(parameter_set_file(config["model"]["published_set"]))


def package_code(script):
    """The version of the package code a script (or a notebook, "notebooks/x.ipynb")
    runs, as the job's parameter ``code``: one content hash per stage package
    (dmfcflow.sources.code_versions). Editing a module reruns exactly the jobs whose
    scripts import it; moving the project or the package reruns nothing."""
    folder = "." if script.endswith(".ipynb") else "scripts"
    return code_versions(WORKFLOW_DIR / folder / script)


def report_code(notebook):
    """The code version of a report job: its script (render_report.py) and the notebook's
    imports together."""
    return code_versions(
        WORKFLOW_DIR / "scripts/render_report.py", WORKFLOW_DIR / notebook
    )


def workflow_file(relative):
    """A file inside the workflow folder (e.g. "notebooks/x.ipynb") as an input path."""
    return project_path(WORKFLOW_DIR / relative)


# Each rule file registers its final outputs here; `rule all` asks for all of them.
STAGE_TARGETS = {}


def raw_file(name, ext="csv"):
    """Path of a raw-data file in the configured raw_dir (relative to the working
    directory: marked local, so a host workflow's module prefix does not move it)."""
    return local(str(RAW_DIR / f"{name}.{ext}"))


def raw_files():
    """The raw files of raw_dir: the required ones and the optional ones present."""
    return [
        raw_file(t)
        for t in RAW_TABLES
        if f"{t}.csv" in availability.REQUIRED_FILES
        or f"{t}.csv" in RAW_FACTS["optional_files"]
    ] + [raw_file("cell", "yaml")]


def runs_stage(stage):
    """Whether the data allow ``stage`` (availability.STAGES); else it is not in the DAG."""
    return STAGE_PLAN[stage] is None


def if_stage(stage, paths):
    """``paths`` (a list, or a dict of named inputs) when ``stage`` runs, else empty."""
    if runs_stage(stage):
        return paths
    return {} if isinstance(paths, dict) else []


def optional_raw_file(name):
    """Named input of an optional raw file, {} when raw_dir lacks it."""
    return (
        {name: raw_file(name)} if f"{name}.csv" in RAW_FACTS["optional_files"] else {}
    )


def strategy_results(kinds=None, **wildcards):
    """The strategy JSONs of every (kind, algorithm) of strategy_labels (of ``kinds``
    only, when given), keeping {scenario} unless given."""
    return [
        expand(STRATEGY_RESULT, kind=k, algorithm=a, allow_missing=True, **wildcards)[0]
        for k, a in strategy_labels(ALGORITHMS, kinds)
    ]


def all_targets(wildcards):
    return sorted({t for targets in STAGE_TARGETS.values() for t in targets})


def bench_truth_file(wildcards):
    """The virtual bench's truth file, when the raw data come from the bench."""
    path = RAW_DIR / "bench_truth.json"
    return [local(str(path))] if path.exists() else []


# Report-notebook parameters whose input is absent when its stage is skipped; they are
# passed as "" (never left at the notebook's default path, which may hold old results).
# One list for the rules and `dmfcflow report` (dmfcflow.report.report_inputs: no
# papermill or nbconvert import at parse time).
from dmfcflow.report.report_inputs import OPTIONAL_REPORT_INPUTS


def papermill_parameters(wildcards, input):
    """The papermill parameters of a report job: every named input but the notebook, its
    code and the HTML template, by name (a report notebook reads exactly its rule's
    declared inputs); "" for each of its OPTIONAL_REPORT_INPUTS the rule lacks (its stage
    is skipped); and the scenario wildcard, if the rule has one."""
    names = set(input.keys())
    given = {
        name: str(path)
        for name, path in input.items()
        if name not in ("notebook", "code", "template")
    }
    optional = OPTIONAL_REPORT_INPUTS[Path(input.notebook).name]
    given.update({n: "" for n in optional if n not in names})
    if "scenario" in wildcards.keys():
        given["scenario"] = wildcards.scenario
    return given


# Robust strategies (docs/uncertainty.md): the uncertainty band's inputs and settings of
# the jobs that solve or evaluate them. robustness.mode: calibrated | margin | none; a
# scenario's margin_pct > 0 is its own margin (solved on the nominal model with the
# narrowed band, as before).
def manual_margin(scenario):
    """A scenario with margin_pct > 0 is held with that manual margin, not robustly."""
    return config["scenarios"][scenario].get("margin_pct", 0.0) > 0


# Every mode but none solves on a band (calibrated, or the margin it falls back to); a
# calibrated band needs the fitted coefficients (with model.coefficients: published the
# strategies are nominal, as band.json says, and the fit stays out of their DAG).
CALIBRATED = (
    config["robustness"]["mode"] == "calibrated"
    and config["model"]["coefficients"] == "fitted"
)
ROBUST = CALIBRATED or config["robustness"]["mode"] == "margin"


def uncertainty_inputs(w):
    """The band's files of a scenario's robust jobs: the fold members (``ensemble``) and
    the scenario's band document (named ``mismatch``: its out-of-sample error)."""
    if manual_margin(w.scenario) or not ROBUST:
        return {}
    return {
        "ensemble": FIT_ENSEMBLE,
        "mismatch": FIT_SCENARIO_BAND.replace("{scenario}", w.scenario),
    }


def robustness_params(scenario):
    if manual_margin(scenario) or not ROBUST:
        return {"confidence": None}
    return {"confidence": config["robustness"]["confidence"]}


def refit_inputs(wildcards):
    """The fit's outputs the band's refits read: only for a calibrated band."""
    if not CALIBRATED:
        return {}
    return {
        **optional_raw_file("hfr"),
        "fitted": FIT_COEFFICIENTS,
        "summary": FIT_SUMMARY,
        "residuals": FIT_RESIDUALS,
    }


def refit_params():
    """The robustness keys the band's refits use (rule fit_uncertainty)."""
    keys = ("mode", "seed", "cv_folds", "n_starts", "max_decades", "confidence")
    return {k: config["robustness"][k] for k in keys}


def band_params():
    """The robustness keys a scenario's band uses (rule fit_band)."""
    keys = (
        "mode",
        "confidence",
        "window_factor",
        "min_operating_points",
        "margin_mV",
        "margin_pct",
    )
    return {k: config["robustness"][k] for k in keys}


def adjustable_params(kind):
    """The adjustable variables (config actuators.*.adjustable) of the adaptive kinds."""
    if kind == "regular":
        return None
    return [k for k, a in config["actuators"].items() if a["adjustable"]]


def scenario_profile(scenario):
    own = config["scenarios"][scenario].get("load_profile")
    return own or config["deployment"]["default_profile"]


def load_cycle_figure(scenario):
    """The load-cycle figure of a scenario's own profile."""
    return f"{DYNAMICS_DIR}/{scenario_profile(scenario)}.png".replace(
        "{scenario}", scenario
    )


def strategy_files(w, kinds=None):
    return strategy_results(kinds, scenario=w.scenario)


def schedule_files(kinds=None, ext="json"):
    return [
        f"{SCHEDULE_DIR}/{k}_{a}/schedule.{ext}"
        for k, a in strategy_labels(ALGORITHMS, kinds)
    ]


def scenario_requirement(name):
    """A scenario's requirement keys only: editing its load_profile reruns no solve."""
    spec = config["scenarios"][name]
    keys = ("V_set_V", "j_min_A_cm2", "j_max_A_cm2", "band_pct", "margin_pct")
    return {k: spec[k] for k in keys if k in spec}


def load_profile_files():
    """The csv files of the csv load profiles (load_profiles.<name>.path): inputs of the
    jobs that play them, so that editing one reruns them."""
    return [
        local(spec["path"])
        for spec in config["load_profiles"].values()
        if spec.get("kind") == "csv"
    ]


def load_cycle_outputs():
    """Named outputs of every load profile's series, metrics, switches and figure."""
    outputs = {}
    for name in config["load_profiles"]:
        outputs[f"series_{name}"] = f"{DYNAMICS_DIR}/{name}.csv"
        outputs[f"metrics_{name}"] = f"{DYNAMICS_DIR}/{name}_metrics.csv"
        outputs[f"switches_{name}"] = f"{DYNAMICS_DIR}/{name}_switches.csv"
        outputs[f"figure_{name}"] = report(
            f"{DYNAMICS_DIR}/{name}.png",
            caption="../report/deployment_dynamics.rst",
            category="10 Deployment",
            subcategory="{scenario}",
        )
    return outputs


def decision_inputs(wildcards):
    """Named inputs of the decision rule: ``reach`` (results/reach/{scenario}.csv); this
    scenario's band facts from its own files (``band``, ``band_refits`` and, with a
    plant, ``band_coverage``: what band.json says of it, so that editing another scenario
    reruns no decision of this one); ``lifetime`` where the degradation rate allows it.
    """
    name = wildcards.scenario
    out = {
        "reach": REACH_TABLE.replace("{scenario}", name),
        "band": FIT_SCENARIO_BAND.replace("{scenario}", name),
        "band_refits": FIT_BAND_REFITS,
    }
    if runs_stage("plant"):
        out["band_coverage"] = FIT_SCENARIO_COVERAGE.replace("{scenario}", name)
    if runs_stage("lifetime"):
        out["lifetime"] = f"{LIFETIME_DIR}/lifetime.csv".replace("{scenario}", name)
    return out
