from dmfcflow.sweeps.grid import chunk_scenarios, n_chunks, sweep_settings

# Helpers of the efficiency objective, fronts and requirement-map rules (objectives.smk,
# sweeps.smk): which scenarios optimise efficiency, their settings, and the sweep chunks.

SWEEPS = config.get("sweeps") or {}


wildcard_constraints:
    chunk=r"\d+",


def sweep_chunks(wildcards):
    spec = SWEEPS[wildcards.sweep]
    n = n_chunks(wildcards.sweep, spec)
    return expand(SWEEP_CHUNK, sweep=wildcards.sweep, chunk=range(n))


OBJECTIVES = config.get("objectives") or {}
FRONTS = config.get("fronts") or {}


def scenario_objective(name):
    return config["scenarios"][name].get("objective", "deviation")


def scenario_load_weighting(name):
    return config["scenarios"][name].get(
        "load_weighting", OBJECTIVES.get("load_weighting", "uniform")
    )


def objective_inputs(wildcards):
    """The crossover model, for efficiency scenarios only (deviation jobs do not read it)."""
    if scenario_objective(wildcards.scenario) == "efficiency":
        return [CROSSOVER_MODEL]
    return []


def objective_params(wildcards):
    """Settings of the efficiency objective ({} for the paper's deviation objective)."""
    if scenario_objective(wildcards.scenario) != "efficiency":
        return {}
    return {
        "LHV_kJ_mol": config["efficiency"]["LHV_kJ_mol"],
        "load_weighting": scenario_load_weighting(wildcards.scenario),
        "reference_grid_points": config["optimisation"]["reference_grid_points"],
        "max_sections": OBJECTIVES.get("max_sections", 4),
    }
