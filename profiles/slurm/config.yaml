# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm).
#   pip install -e ".[cluster]"
#   snakemake --profile profiles/slurm
# Set your account and partition below (or on the command line with
# --default-resources slurm_account=... slurm_partition=...).
executor: slurm
jobs: 50
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
keep-going: true
default-resources:
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"
  runtime: 15        # minutes
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  # The optimisers and the fit are the long steps; everything else takes seconds.
  fit_model:
    runtime: 30
    mem_mb: 4000
  strategy_solve:
    runtime: 30
  strategy_certify:
    runtime: 30
    mem_mb: 4000
  render_scenario_report:
    runtime: 20
  render_campaign_report:
    runtime: 20
  bench_calibrate:
    runtime: 30
