# Virtual test bench (stands in for the paper's rig, Sec. 2.1, and its numerical model,
# Sec. 2.4): calibration of its physical parameters and regeneration
# of the shipped campaign. Target `snakemake bench` (not part of `all`): it regenerates
# data/raw/ into results/bench/raw/ and checks that the bytes match the shipped files.

BENCH_RAW = "results/bench/raw"
BENCH_FILES = [
    "runs.csv",
    "polarization.csv",
    "hfr.csv",
    "steps.csv",
    "step_response.csv",
    "cell.yaml",
    "bench_truth.json",
]


rule bench_calibrate:
    output:
        parameters="results/bench/calibrated.yaml",
        report="results/bench/calibration.json",
    log:
        "logs/bench/bench_calibrate.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        max_nfev=600,
    script:
        "../scripts/bench_calibrate.py"


rule bench_campaign:
    input:
        # the bench parameter YAML, when it is not the calibrated set shipped in the package
        lambda wildcards: (
            [config["bench"]["parameters"]]
            if config["bench"].get("parameters")
            else []
        ),
    output:
        [f"{BENCH_RAW}/{name}" for name in BENCH_FILES],
    log:
        "logs/bench/bench_campaign.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        settings={k: v for k, v in config["bench"].items() if k != "parameters"},
        parameters=config["bench"].get("parameters", ""),
    script:
        "../scripts/bench_campaign.py"


rule bench_compare:
    input:
        shipped=[f"data/raw/{name}" for name in BENCH_FILES],
        regenerated=[f"{BENCH_RAW}/{name}" for name in BENCH_FILES],
    output:
        "results/bench/regeneration.json",
    log:
        "logs/bench/bench_compare.log",
    conda:
        "../envs/dmfcflow.yaml"
    script:
        "../scripts/bench_compare.py"


rule bench:
    input:
        "results/bench/regeneration.json",
        "results/bench/calibration.json",
