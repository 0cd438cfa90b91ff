"""Generate the virtual bench campaign (rule bench_campaign) in the raw-data contract."""

from pathlib import Path

from dmfcflow.bench.campaign import CampaignSettings, generate_tables, write_campaign
from dmfcflow.bench.parameters import BenchParameterError, load_bench_parameters
from dmfcflow.workflow_support import DmfcflowError, run


def main(snakemake):
    try:
        settings = CampaignSettings.from_config(dict(snakemake.params.settings))
        params = load_bench_parameters(snakemake.input.parameters)
    except (ValueError, BenchParameterError, FileNotFoundError) as err:
        raise DmfcflowError(f"config bench: {err}") from None
    tables = generate_tables(settings, params)
    out_dir = Path(snakemake.output[0]).parent
    written = write_campaign(tables, out_dir)
    expected = {Path(p).name for p in snakemake.output}
    if {p.name for p in written} != expected:
        raise DmfcflowError(
            f"campaign wrote {sorted(p.name for p in written)}, rule expects {sorted(expected)}"
        )


run(snakemake, main)
