# Efficiency objective (per scenario `objective: efficiency`), trade-off fronts per scenario,
# and the comparison of both objectives with the paper's efficiency claims (Sec. 4.2, Fig. 9).
rule strategy_front:
    input:
        coefficients=ACTIVE_COEFFICIENTS,
        crossover="results/fit/crossover.json",
        strategies=lambda w: expand(
            f"{STRATEGY_DIR}/{{strategy}}_{{algorithm}}.json",
            scenario=w.scenario,
            strategy=KINDS,
            algorithm=ALGORITHMS,
        ),
    output:
        regular=f"{STRATEGY_DIR}/front_regular.csv",
        adaptive=f"{STRATEGY_DIR}/front_adaptive.csv",
        marks=f"{STRATEGY_DIR}/front_marks.csv",
        figure=report(
            f"{STRATEGY_DIR}/front.png",
            caption="../report/strategy_front.rst",
            category="6 Strategies",
            subcategory="{scenario}",
        ),
    log:
        "logs/strategy/{scenario}/front.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenario=lambda w: config["scenarios"][w.scenario],
        bounds=config["bounds"],
        j_grid_points=config["optimisation"]["j_grid_points"],
        reference_grid_points=config["optimisation"]["reference_grid_points"],
        seed=config["optimisation"]["seed"],
        fronts=FRONTS,
        LHV_kJ_mol=config["efficiency"]["LHV_kJ_mol"],
        load_weighting=lambda w: scenario_load_weighting(w.scenario),
        reference_cases=config["reference_cases"],
    script:
        "../scripts/strategy_front.py"


rule analysis_objectives:
    input:
        adaptive=expand(f"{STRATEGY_DIR}/front_adaptive.csv", scenario=SCENARIOS),
        marks=expand(f"{STRATEGY_DIR}/front_marks.csv", scenario=SCENARIOS),
    output:
        table="results/analysis/efficiency_objectives.csv",
        claims="results/analysis/efficiency_claims.csv",
    log:
        "logs/analysis/efficiency_objectives.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenario_names=SCENARIOS,
        scenarios=config["scenarios"],
    script:
        "../scripts/analysis_objectives.py"


STAGE_TARGETS["objectives"] = [
    *expand(f"{STRATEGY_DIR}/front.png", scenario=SCENARIOS),
    "results/analysis/efficiency_objectives.csv",
    "results/analysis/efficiency_claims.csv",
]
