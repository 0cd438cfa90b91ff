# Stage 3: degradation compensation (paper Sec. 2.2). The degradation runs'
# voltages at fixed current densities are regressed on operating hours (statsmodels
# OLS); every run is compensated to degradation.reference_time_h.


rule preprocess_degradation:
    input:
        # the bench's truth file, when the data came from the bench (comparison only)
        truth=bench_truth_file,
        validated=VALIDATED,
        runs=raw_file("runs"),
        polarization=raw_file("polarization"),
    output:
        fit=DEGRADATION_FIT,
        summary=DEGRADATION_SUMMARY,
        compensated=COMPENSATED,
        figure=report(
            DEGRADATION_FIGURE,
            caption="../report/degradation.rst",
            category="03 Degradation",
        ),
    log:
        "logs/preprocess/preprocess_degradation.log",
    conda:
        "../envs/dmfcflow.yaml"
    params:
        reference_time_h=config["degradation"]["reference_time_h"],
        j_A_cm2=config["degradation"]["j_A_cm2"],
        slope_model=config["degradation"]["slope_model"],
        alpha=config["degradation"]["alpha"],
    script:
        "../scripts/preprocess_degradation.py"


STAGE_TARGETS["preprocess"] = list(rules.preprocess_degradation.output)
