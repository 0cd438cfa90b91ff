# Runtime environment of every rule (used with `snakemake --sdm conda`).
# The dmfcflow package itself is installed from this repository (see README).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - numpy>=1.26
  - scipy>=1.11
  - pandas>=2.2
  - matplotlib-base>=3.8
  - statsmodels>=0.14
  - pymoo>=0.6.1
  - papermill>=2.6
  - ipykernel>=6.29
  - nbconvert>=7.16
  - pyyaml>=6.0
  - jsonschema>=4.20
  - pip:
      - -e ../..
