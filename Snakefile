# dmfcflow: operating strategies that hold an active DMFC's voltage in a band.
# Thin entry point: configuration, validation, includes and the default target.
from snakemake.utils import min_version, validate

min_version("8.20")


configfile: "config/config.yaml"


validate(config, schema="workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"


rule all:
    input:
        all_targets,
    default_target: True


