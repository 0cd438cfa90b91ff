# dmfcflow configuration. Every key is documented (with its default) in
# workflow/schemas/config.schema.yaml and in the README's "Configuration" section.

# Folder with the raw test runs (data contract: README "Raw data").
raw_dir: data/raw

# Decision bounds of the operating point (the paper's design levels). The paper's
# Table 1 prints 186 sccm as the air upper bound, but no run and no optimum exceeds
# 140.8 sccm; we use the design range.
bounds:
  T_K: [298.0, 343.0]
  C_M_mol_L: [0.25, 2.0]
  F_M_ccm: [3.5, 5.5]
  F_A_sccm: [81.2, 140.8]

model:
  # Which coefficient set drives every stage downstream of the fit:
  # "fitted" (identified from raw_dir) or "published" (the paper's printed set).
  coefficients: fitted
  # Parameter set used as "published": a shipped name or a YAML file path.
  published_set: yang_printed
  # Reversible no-loss voltage; fixed during the fit (only V_th + k4 is identifiable).
  V_th_V: 1.21

audit:
  # Current densities at which the reachable voltage range is reported (A/cm2).
  j_A_cm2: [0.02, 0.04, 0.06]
  # Grid points per decision variable for the reachability search.
  grid_points: 21

degradation:
  # Operating hours every run is compensated to (h); 0 = the fresh cell.
  reference_time_h: 0.0
  # Current densities at which degradation runs are read off their curves (A/cm2).
  j_A_cm2: [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06]

fit:
  # Random starts of the closed-circuit nonlinear least squares (the printed set is
  # always one more start).
  n_starts: 8
  # Folds of leave-runs-out cross-validation.
  cv_folds: 5
  seed: 20190101

sensitivity:
  # Reference current densities of the main-effects study (A/cm2).
  j_ref_A_cm2: [0.02, 0.04, 0.06]
  # Relative tolerance for snapping a factor value to its design level.
  level_tolerance: 0.01
  # What to do with a run whose curve does not reach a reference j:
  # "drop" (exclude that run at that j and report it) or "error".
  missing_response: drop

optimisation:
  seed: 1
  algorithms: [GA, PSO]
  # Points of the dense current-density grid over [j_min, j_max].
  j_grid_points: 81
  pop_size: 60
  n_gen: 120
  # Adaptive strategy (paper eq. 2): weights of the voltage drop within a section (1/V)
  # and of the inverse section width (cm2/A).
  w1: 1.0
  w2: 0.001
  # Candidate operating points per axis for the deterministic reference search.
  reference_grid_points: 11

# Requirement scenarios: hold V_set within +-band_pct % over [j_min, j_max].
scenarios:
  paper_baseline: {V_set_V: 0.30, j_min_A_cm2: 0.02, j_max_A_cm2: 0.06, band_pct: 20.0}
  tight_band: {V_set_V: 0.30, j_min_A_cm2: 0.02, j_max_A_cm2: 0.06, band_pct: 15.0}
  wide_range: {V_set_V: 0.30, j_min_A_cm2: 0.015, j_max_A_cm2: 0.065, band_pct: 20.0}

# The paper's two unoptimised cases (Table 2), drawn beside the strategies.
reference_cases:
  case_1: {T_K: 323.0, C_M_mol_L: 0.25, F_M_ccm: 4.0, F_A_sccm: 81.2}
  case_2: {T_K: 323.0, C_M_mol_L: 0.50, F_M_ccm: 5.0, F_A_sccm: 140.8}

efficiency:
  # Lower heating value of liquid methanol (kJ/mol).
  LHV_kJ_mol: 638.0

bench:
  # Seed of the virtual test bench campaign (target `snakemake bench`).
  seed: 20190101

reports:
  # Jupyter kernel papermill runs the report notebooks with.
  kernel: python3
