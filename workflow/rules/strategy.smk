# Stages 6-7: regular and adaptive operating strategies per scenario (GA and PSO),
# certified against a deterministic reference, checked on the virtual bench.
# Every config value reaches the jobs through params, restricted to what the job uses,
# so editing one scenario reruns only that scenario's jobs and the summary.


rule strategy_solve:
    input:
        unpack(uncertainty_inputs),
        code=package_code("strategy_solve.py"),
        # the ensemble and mismatch of the robust band (none for a manual margin_pct)
        coefficients=ACTIVE_COEFFICIENTS,
        crossover=lambda w: objective_inputs(w),
    output:
        f"{STRATEGY_DIR}/{{kind}}_{{algorithm}}.json",
    log:
        logfile("strategy/{scenario}/{kind}_{algorithm}.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        optimisation={
            k: config["optimisation"][k]
            for k in ("seed", "pop_size", "n_gen", "j_grid_points", "restarts")
        },
        # the eq. 2 weights reach the adaptive jobs only, so editing them reruns no regular solve
        weights=lambda w: (
            {k: config["optimisation"][k] for k in ("w1", "w2")}
            if w.kind != "regular"
            else {}
        ),
        scenario=lambda w: scenario_requirement(w.scenario),
        # collapsed onto the value of a factor constant in the data (common.smk)
        bounds=STRATEGY_BOUNDS,
        robustness=lambda w: robustness_params(w.scenario),
        adjustable=lambda w: adjustable_params(w.kind),
        objective=lambda w: objective_params(w),
    script:
        "../scripts/strategy_solve.py"


rule strategy_certify:
    input:
        unpack(uncertainty_inputs),
        code=package_code("strategy_certify.py"),
        coefficients=ACTIVE_COEFFICIENTS,
        crossover=lambda w: objective_inputs(w),
        regular=lambda w: expand(
            f"{STRATEGY_DIR}/regular_{{algorithm}}.json",
            scenario=w.scenario,
            algorithm=ALGORITHMS,
        ),
        adaptive=lambda w: expand(
            f"{STRATEGY_DIR}/adaptive_{{algorithm}}.json",
            scenario=w.scenario,
            algorithm=ALGORITHMS,
        ),
    output:
        f"{STRATEGY_DIR}/certification.json",
    log:
        logfile("strategy/{scenario}/certification.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        j_grid_points=config["optimisation"]["j_grid_points"],
        reference_grid_points=config["optimisation"]["reference_grid_points"],
        w1=config["optimisation"]["w1"],
        w2=config["optimisation"]["w2"],
        tolerance_rel=config["optimisation"]["tolerance_rel"],
        scenario=lambda w: scenario_requirement(w.scenario),
        # collapsed onto the value of a factor constant in the data (common.smk)
        bounds=STRATEGY_BOUNDS,
        robustness=lambda w: robustness_params(w.scenario),
        objective=lambda w: objective_params(w),
    script:
        "../scripts/strategy_certify.py"


rule strategy_curves:
    input:
        code=package_code("strategy_curves.py"),
        coefficients=ACTIVE_COEFFICIENTS,
        strategies=lambda w: expand(
            f"{STRATEGY_DIR}/{{strategy}}_{{algorithm}}.json",
            scenario=w.scenario,
            strategy=KINDS,
            algorithm=ALGORITHMS,
        ),
    output:
        curves=f"{STRATEGY_DIR}/curves.csv",
        figure=report(
            f"{STRATEGY_DIR}/strategies.png",
            caption="../report/strategy_curves.rst",
            category="06 Strategies",
            subcategory="{scenario}",
        ),
        convergence=report(
            f"{STRATEGY_DIR}/convergence.png",
            caption="../report/strategy_convergence.rst",
            category="06 Strategies",
            subcategory="{scenario}",
        ),
        power=report(
            f"{STRATEGY_DIR}/power.png",
            caption="../report/strategy_power.rst",
            category="06 Strategies",
            subcategory="{scenario}",
        ),
    log:
        logfile("strategy/{scenario}/curves.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        j_grid_points=config["optimisation"]["j_grid_points"],
        scenario=lambda w: scenario_requirement(w.scenario),
        # collapsed onto the value of a factor constant in the data (common.smk)
        bounds=STRATEGY_BOUNDS,
        reference_cases=config["reference_cases"],
    script:
        "../scripts/strategy_curves.py"


rule strategy_plant_check:
    input:
        code=package_code("strategy_plant.py"),
        bench=BENCH_PARAMETERS,
        coefficients=ACTIVE_COEFFICIENTS,
        strategies=lambda w: expand(
            f"{STRATEGY_DIR}/{{strategy}}_{{algorithm}}.json",
            scenario=w.scenario,
            strategy=KINDS,
            algorithm=ALGORITHMS,
        ),
    output:
        f"{STRATEGY_DIR}/plant_check.csv",
    log:
        logfile("strategy/{scenario}/plant_check.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        j_grid_points=config["optimisation"]["j_grid_points"],
        scenario=lambda w: scenario_requirement(w.scenario),
        # collapsed onto the value of a factor constant in the data (common.smk)
        bounds=STRATEGY_BOUNDS,
        reference_cases=config["reference_cases"],
        # the model is compensated to this cell age, so the bench runs at it too
        degradation_h=config["degradation"]["reference_time_h"],
    script:
        "../scripts/strategy_plant.py"


rule strategy_summary:
    input:
        **if_stage(
            "plant",
            {"plant": expand(f"{STRATEGY_DIR}/plant_check.csv", scenario=SCENARIOS)},
        ),
        code=package_code("strategy_summary.py"),
        # the plant checks, when a plant is configured for the data set
        strategies=expand(
            STRATEGY_RESULT,
            scenario=SCENARIOS,
            kind=KINDS,
            algorithm=ALGORITHMS,
        ),
        certification=expand(f"{STRATEGY_DIR}/certification.json", scenario=SCENARIOS),
        curves=expand(f"{STRATEGY_DIR}/curves.csv", scenario=SCENARIOS),
    output:
        summary=STRATEGY_SUMMARY,
        figure=report(
            SCENARIOS_FIGURE,
            caption="../report/strategy_scenarios.rst",
            category="06 Strategies",
        ),
    log:
        logfile("strategy/summary.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenario_names=SCENARIOS,
        scenarios={name: scenario_requirement(name) for name in SCENARIOS},
    script:
        "../scripts/strategy_summary.py"


STAGE_TARGETS["strategy"] = [
    *expand(
        f"{STRATEGY_DIR}/{{name}}",
        scenario=SCENARIOS,
        name=[
            "certification.json",
            "curves.csv",
            *if_stage("plant", ["plant_check.csv"]),
        ],
    ),
    STRATEGY_SUMMARY,
]
