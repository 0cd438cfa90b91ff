# Stage 8: from strategy to controller (docs/deployment.md). Controller schedules with
# hysteresis and sequenced switches, load cycles on the plant's dynamics beside a
# feedback baseline, the lifetime under degradation and the decision per scenario. The
# robust solve's inputs (the uncertainty band, workflow/rules/fit.smk,
# docs/uncertainty.md) come from the helpers uncertainty_inputs / robustness_params in
# common.smk.

PROFILES = list(config["load_profiles"])
COMPARED = list(config["deployment"]["compared"])


wildcard_constraints:
    profile="|".join(PROFILES),


# One job per scenario: the controller schedules (sequenced switches), the feedback
# baseline, then every load profile played with the compared schedules on the plant's
# dynamics: the bench, or without a plant the identified model (model-based;
# dmfcflow.strategy.deployment_job). Editing a load profile reruns this job of every
# scenario, and no solve.
rule deployment_scenario:
    input:
        unpack(uncertainty_inputs),
        **if_stage("plant", {"bench": BENCH_PARAMETERS}),
        **if_stage("crossover", {"crossover": CROSSOVER_MODEL}),
        # the identified air-flow step response tunes the feedback baseline's PI
        **if_stage("response", {"response": RESPONSE_TABLE}),
        cell=raw_file("cell", "yaml"),
        profile_files=load_profile_files(),
        coefficients=ACTIVE_COEFFICIENTS,
        strategies=strategy_files,
    output:
        **load_cycle_outputs(),
        schedules=schedule_files(KINDS, ext="csv"),
        documents=schedule_files(KINDS, ext="json"),
        switches=f"{SCHEDULE_DIR}/switches.csv",
        band=f"{SCHEDULE_DIR}/prediction_band.csv",
        feedback_schedule=FEEDBACK_SCHEDULE,
        feedback_check=FEEDBACK_CHECK,
        figure=report(
            f"{SCHEDULE_DIR}/schedule.png",
            caption="../report/deployment_schedule.rst",
            category="10 Deployment",
            subcategory="{scenario}",
        ),
    log:
        logfile("deployment/{scenario}/deployment.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        code=package_code("deployment_scenario.py"),
        schedule=config["schedule"],
        actuators=config["actuators"],
        bounds=STRATEGY_BOUNDS,
        robustness=lambda w: robustness_params(w.scenario),
        settle_fraction=config["deployment"]["settle_fraction"],
        # the kinds played on the load cycles, and the load profiles
        compared=COMPARED,
        algorithms=ALGORITHMS,
        profiles=config["load_profiles"],
        feedback=config["decision"]["feedback"],
        scenario=lambda w: scenario_requirement(w.scenario),
        LHV_kJ_mol=config["efficiency"]["LHV_kJ_mol"],
        degradation_h=config["degradation"]["reference_time_h"],
    script:
        "../scripts/deployment_scenario.py"


rule deployment_lifetime:
    input:
        unpack(uncertainty_inputs),
        coefficients=ACTIVE_COEFFICIENTS,
        strategies=lambda w: strategy_files(w, COMPARED),
        degradation=DEGRADATION_SUMMARY,
    output:
        table=f"{LIFETIME_DIR}/lifetime.csv",
        replanned=f"{LIFETIME_DIR}/replanned.json",
        figure=report(
            f"{LIFETIME_DIR}/lifetime.png",
            caption="../report/deployment_lifetime.rst",
            category="10 Deployment",
            subcategory="{scenario}",
        ),
    log:
        logfile("deployment/{scenario}/lifetime.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        code=package_code("deployment_lifetime.py"),
        scenario=lambda w: scenario_requirement(w.scenario),
        bounds=config["bounds"],
        optimisation={
            k: config["optimisation"][k]
            for k in (
                "seed",
                "pop_size",
                "n_gen",
                "j_grid_points",
                "restarts",
                "w1",
                "w2",
            )
        },
        robustness=lambda w: robustness_params(w.scenario),
        lifetime=config["lifetime"],
        reference_time_h=config["degradation"]["reference_time_h"],
        adjustable=adjustable_params("adaptive"),
    script:
        "../scripts/deployment_lifetime.py"


# The decision card of a scenario (SPEC section 9, docs/deployment.md): the rule an
# engineer would sign on the deployment table, with the reach table (reach.smk) and the
# scenario's band facts (fit.smk; decision_inputs).
rule decision:
    input:
        unpack(decision_inputs),
        metrics=lambda w: expand(
            f"{DYNAMICS_DIR}/{{profile}}_metrics.csv",
            scenario=w.scenario,
            profile=PROFILES,
        ),
        switches=f"{SCHEDULE_DIR}/switches.csv",
        simulated=lambda w: expand(
            f"{DYNAMICS_DIR}/{{profile}}_switches.csv",
            scenario=w.scenario,
            profile=PROFILES,
        ),
        # the steady state: the bench check, or without a plant the model's curves
        steady=PLANT_CHECK if runs_stage("plant") else CURVES,
        strategies=lambda w: strategy_files(w, COMPARED),
        schedules=schedule_files(COMPARED),
        feedback_schedule=FEEDBACK_SCHEDULE,
        feedback_check=FEEDBACK_CHECK,
        degradation=DEGRADATION_SUMMARY,
        # the cross-validation residuals: the uncertainty where nothing else measures it
        residuals=FIT_RESIDUALS,
        # the model the margin's price in adjustments is counted on (decision/margin_cost.py)
        coefficients=ACTIVE_COEFFICIENTS,
    output:
        decision=DECISION,
        table=f"{DYNAMICS_DIR}/deployment.csv",
    log:
        logfile("deployment/{scenario}/decision.log"),
    conda:
        "../envs/dmfcflow.yaml"
    params:
        code=package_code("deployment_decision.py"),
        scenario=lambda w: scenario_requirement(w.scenario),
        plant="bench" if runs_stage("plant") else "model-based",
        profiles=PROFILES,
        profile=lambda w: scenario_profile(w.scenario),
        selection=config["deployment"]["selection"],
        decision={k: v for k, v in config["decision"].items() if k != "feedback"},
        bounds=STRATEGY_BOUNDS,
        j_grid_points=config["optimisation"]["j_grid_points"],
        grid_points=config["optimisation"]["reference_grid_points"],
        # the files the card names, under results_dir as configured (a host workflow's
        # module prefix is not part of them: summary.json is the same with or without)
        names=lambda w: {
            **{
                f"{k}_{a}": [
                    STRATEGY_RESULT.format(scenario=w.scenario, kind=k, algorithm=a),
                    f"{SCHEDULE_DIR}/{k}_{a}/schedule.json".format(
                        scenario=w.scenario
                    ),
                ]
                for k, a in strategy_labels(ALGORITHMS, COMPARED)
            },
            "feedback_PI": [None, FEEDBACK_SCHEDULE.format(scenario=w.scenario)],
        },
        confidence=config["robustness"]["confidence"],
        coverage_tolerance=config["robustness"]["coverage"]["tolerance"],
        # every stage the data do not allow, with its sentence (the card lists them)
        skipped=[f"{k}: {v}" for k, v in availability.skipped(STAGE_PLAN).items()],
    script:
        "../scripts/deployment_decision.py"


# Each part only where the data allow it (common.smk STAGE_PLAN): the lifetime needs the
# degradation rate. The load cycles and the decision run for every data set
# (model-based without a plant).
STAGE_TARGETS["deployment"] = [
    *expand(f"{SCHEDULE_DIR}/schedule.png", scenario=SCENARIOS),
    *expand(f"{DYNAMICS_DIR}/{{profile}}.png", scenario=SCENARIOS, profile=PROFILES),
    *if_stage("lifetime", expand(f"{LIFETIME_DIR}/lifetime.png", scenario=SCENARIOS)),
    *expand(DECISION, scenario=SCENARIOS),
]
