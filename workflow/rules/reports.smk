# Stage 11: the headline numbers (summary.json) and the papermill-executed reports.


rule scenario_summary:
    input:
        strategies=expand(
            "results/strategy/{{scenario}}/{strategy}_{algorithm}.json",
            strategy=["regular", "adaptive"],
            algorithm=ALGORITHMS,
        ),
        certification="results/strategy/{scenario}/certification.json",
        plant="results/strategy/{scenario}/plant_check.csv",
        efficiency="results/analysis/{scenario}/efficiency_summary.json",
        mechanism="results/analysis/{scenario}/mechanism.csv",
    output:
        "results/summary/{scenario}.json",
    log:
        "logs/reports/scenario_summary_{scenario}.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenario=lambda w: config["scenarios"][w.scenario],
        coefficients=config["model"]["coefficients"],
    script:
        "../scripts/reports_scenario_summary.py"


rule summary:
    input:
        audit="results/audit/reachability.json",
        paper_points="results/audit/paper_points.csv",
        validated=VALIDATED,
        degradation="results/preprocess/degradation_summary.json",
        fit="results/fit/fit_summary.json",
        crossover="results/fit/crossover.json",
        coefficients=ACTIVE_COEFFICIENTS,
        sensitivity="results/sensitivity/paper_comparison.csv",
        response="results/analysis/response.csv",
        efficiency_claims="results/analysis/efficiency_claims.csv",
        scenarios=expand("results/summary/{scenario}.json", scenario=SCENARIOS),
        curves=expand("results/strategy/{scenario}/curves.csv", scenario=SCENARIOS),
        schema="workflow/schemas/summary.schema.yaml",
        truth=bench_truth_file,
    output:
        summary="results/summary.json",
        comparison="results/paper_comparison.csv",
    log:
        "logs/reports/summary.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        scenarios=config["scenarios"],
        coefficients=config["model"]["coefficients"],
    script:
        "../scripts/reports_summary.py"


rule render_scenario_report:
    input:
        notebook="workflow/notebooks/scenario.ipynb",
        summary="results/summary/{scenario}.json",
        figures=lambda w: [
            f"results/strategy/{w.scenario}/strategies.png",
            f"results/analysis/{w.scenario}/efficiency.png",
            f"results/analysis/{w.scenario}/mechanism.png",
        ],
    output:
        notebook="results/reports/scenario_{scenario}.ipynb",
        html="results/reports/scenario_{scenario}.html",
    log:
        "logs/reports/scenario_{scenario}.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        kernel=config["reports"]["kernel"],
    shell:
        "(papermill {input.notebook} {output.notebook} -k {params.kernel}"
        " -p scenario {wildcards.scenario} -p results_dir results --cwd . --no-progress-bar"
        " && jupyter nbconvert --to html --no-input {output.notebook}"
        " --output-dir results/reports) > {log} 2>&1"


rule render_campaign_report:
    input:
        notebook="workflow/notebooks/campaign.ipynb",
        summary="results/summary.json",
        comparison="results/paper_comparison.csv",
        figures=[
            "results/audit/audit.png",
            "results/preprocess/degradation.png",
            "results/sensitivity/main_effects.png",
            "results/analysis/response.png",
        ],
    output:
        notebook="results/reports/campaign.ipynb",
        html="results/reports/campaign.html",
    log:
        "logs/reports/campaign.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        kernel=config["reports"]["kernel"],
    shell:
        "(papermill {input.notebook} {output.notebook} -k {params.kernel}"
        " -p results_dir results --cwd . --no-progress-bar"
        " && jupyter nbconvert --to html --no-input {output.notebook}"
        " --output-dir results/reports) > {log} 2>&1"


STAGE_TARGETS["reports"] = [
    "results/summary.json",
    "results/reports/campaign.html",
    *expand("results/reports/scenario_{scenario}.html", scenario=SCENARIOS),
]
