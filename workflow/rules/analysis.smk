# Stages 8-10: efficiency, mechanism (interface methanol) and system-response analyses.

CROSSOVER_MODEL = "results/fit/crossover.json"


rule analysis_efficiency:
    input:
        curves="results/strategy/{scenario}/curves.csv",
        crossover=CROSSOVER_MODEL,
    output:
        table="results/analysis/{scenario}/efficiency.csv",
        summary="results/analysis/{scenario}/efficiency_summary.json",
        figure=report(
            "results/analysis/{scenario}/efficiency.png",
            caption="../report/analysis_efficiency.rst",
            category="08 Efficiency",
            subcategory="{scenario}",
        ),
    log:
        "logs/analysis/efficiency_{scenario}.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenario=lambda wildcards: wildcards.scenario,
        LHV_kJ_mol=config["efficiency"]["LHV_kJ_mol"],
    script:
        "../scripts/analysis_efficiency.py"


rule analysis_efficiency_validation:
    input:
        validated=VALIDATED,
        raw=raw_files(),
        coefficients=ACTIVE_COEFFICIENTS,
        crossover=CROSSOVER_MODEL,
    output:
        table="results/analysis/efficiency_validation.csv",
        summary="results/analysis/efficiency_validation.json",
        figure=report(
            "results/analysis/efficiency_validation.png",
            caption="../report/analysis_efficiency_validation.rst",
            category="08 Efficiency",
            subcategory="validation runs",
        ),
    log:
        "logs/analysis/efficiency_validation.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        # the raw folder, derived from the inputs (works without a shared file system)
        raw_dir=lambda wildcards, input: str(Path(input.raw[0]).parent),
        purposes=config["efficiency"]["measured_purposes"],
        LHV_kJ_mol=config["efficiency"]["LHV_kJ_mol"],
    script:
        "../scripts/analysis_efficiency_validation.py"


rule analysis_mechanism:
    input:
        bench=BENCH_PARAMETERS,
        regular=expand(
            "results/strategy/{{scenario}}/regular_{algorithm}.json",
            algorithm=ALGORITHMS,
        ),
        adaptive=expand(
            "results/strategy/{{scenario}}/adaptive_{algorithm}.json",
            algorithm=ALGORITHMS,
        ),
    output:
        table="results/analysis/{scenario}/mechanism.csv",
        profiles="results/analysis/{scenario}/mechanism_profiles.csv",
        figure=report(
            "results/analysis/{scenario}/mechanism.png",
            caption="../report/analysis_mechanism.rst",
            category="09 Mechanism",
            subcategory="{scenario}",
        ),
        profiles_figure=report(
            "results/analysis/{scenario}/profiles.png",
            caption="../report/analysis_profiles.rst",
            category="09 Mechanism",
            subcategory="{scenario}",
        ),
    log:
        "logs/analysis/mechanism_{scenario}.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenario=lambda wildcards: wildcards.scenario,
        algorithms=ALGORITHMS,
        degradation_h=config["degradation"]["reference_time_h"],
    script:
        "../scripts/analysis_mechanism.py"


rule analysis_response:
    input:
        validated=VALIDATED,
        raw=raw_files(),
    output:
        table="results/analysis/response.csv",
        figure=report(
            "results/analysis/response.png",
            caption="../report/analysis_response.rst",
            category="10 System response",
        ),
    log:
        "logs/analysis/response.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        # the raw folder, derived from the inputs (works without a shared file system)
        raw_dir=lambda wildcards, input: str(Path(input.raw[0]).parent),
        level_window_s=config["response"]["level_window_s"],
        smooth_s=config["response"]["smooth_s"],
        levels_pct=config["response"]["levels_pct"],
        noise_margin_sigma=config["response"]["noise_margin_sigma"],
    script:
        "../scripts/analysis_response.py"


# One glance at a scenario; it needs the efficiency of stage 8 besides the strategy stage.
rule strategy_overview:
    input:
        curves="results/strategy/{scenario}/curves.csv",
        plant="results/strategy/{scenario}/plant_check.csv",
        efficiency="results/analysis/{scenario}/efficiency.csv",
    output:
        report(
            "results/strategy/{scenario}/overview.png",
            caption="../report/strategy_overview.rst",
            category="06 Strategies",
            subcategory="{scenario}",
        ),
    log:
        "logs/strategy/{scenario}/overview.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenario=lambda w: config["scenarios"][w.scenario],
    script:
        "../scripts/strategy_overview.py"


STAGE_TARGETS["analysis"] = [
    *expand(
        "results/analysis/{scenario}/{name}",
        scenario=SCENARIOS,
        name=[
            "efficiency.csv",
            "efficiency_summary.json",
            "efficiency.png",
            "mechanism.csv",
            "mechanism_profiles.csv",
            "mechanism.png",
            "profiles.png",
        ],
    ),
    *rules.analysis_efficiency_validation.output,
    *rules.analysis_response.output,
    *expand("results/strategy/{scenario}/overview.png", scenario=SCENARIOS),
]
