# Metadata for the Snakemake workflow catalog.
usage:
  mandatory-flags:
    desc: >-
      dmfcflow's jobs import its Python package: install it into the environment that
      runs Snakemake (pip install dmfcflow, or pip install -e . in a clone). The conda
      env file workflow/envs/dmfcflow.yaml is only needed with --sdm conda.
    flags: ""
  software-stack-deployment:
    conda: true
  report: true
