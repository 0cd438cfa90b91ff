# dmfcflow: operating strategies that hold an active DMFC's voltage in a band.
# Thin entry point: configuration, validation, includes and the default target.
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version

from dmfcflow.schema import ConfigSchemaError, validate_config
from dmfcflow.strategy.types import KINDS

min_version("8.20")


configfile: "config/config.yaml"


# the schema's types and defaults (snakemake.utils.validate, with libyaml: dmfcflow.schema)
if not workflow.modifier.skip_validation:
    try:
        validate_config(
            config,
            Path(workflow.current_basedir.get_path_or_uri(secret_free=True))
            / "workflow/schemas/config.schema.yaml",
        )
    except ConfigSchemaError as err:
        raise WorkflowError(str(err)) from None


include: "workflow/rules/common.smk"
include: "workflow/rules/common_objectives.smk"


wildcard_constraints:
    scenario="|".join(SCENARIOS),
    algorithm="|".join(ALGORITHMS),
    kind="|".join(KINDS),


rule all:
    default_target: True
    input:
        all_targets,


include: "workflow/rules/audit.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/validate.smk"
include: "workflow/rules/results.smk"
include: "workflow/rules/preprocess.smk"
include: "workflow/rules/fit.smk"
include: "workflow/rules/strategy.smk"
include: "workflow/rules/objectives.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/bench.smk"
include: "workflow/rules/deployment.smk"
include: "workflow/rules/reports.smk"
