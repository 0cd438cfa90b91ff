# Virtual DMFC bench parameter set (dmfcflow.bench). Units in every name.
name: bench_v1
citation: 'dmfcflow virtual DMFC bench v1 (generator 1.0.0): literature values and a calibration to the
  open-circuit and resistance sub-models and the Table 2 voltages of Yang et al. only; kept for comparison
  with the default bench_v2'
parameters:
  active_area_cm2:
    value: 9.483
    unit: cm2
    description: active area, 30.94 x 30.65 mm2
    origin: paper
    citation: Yang et al., Adaptive operation strategy for voltage stability enhancement in active DMFCs,
      Sec. 2.1
    source: Yang et al., Adaptive operation strategy for voltage stability enhancement in active DMFCs,
      Sec. 2.1
  channel_length_cm:
    value: 41.506
    unit: cm
    description: serpentine channel length (12 U-turns)
    origin: paper
    citation: Yang et al., Adaptive operation strategy for voltage stability enhancement in active DMFCs,
      Sec. 2.1
    source: Yang et al., Adaptive operation strategy for voltage stability enhancement in active DMFCs,
      Sec. 2.1
  n_segments:
    value: 26
    unit: '1'
    description: segments of the along-channel discretisation
    origin: model choice
    citation: model choice
    source: model choice
  E_rev_298_V:
    value: 1.21
    unit: V
    description: reversible cell voltage at 298.15 K
    origin: paper
    citation: Yang et al., Adaptive operation strategy for voltage stability enhancement in active DMFCs
      (V_th = 1.21 V)
    source: Yang et al., Adaptive operation strategy for voltage stability enhancement in active DMFCs
      (V_th = 1.21 V)
  dE_rev_dT_V_K:
    value: -0.00014
    unit: V/K
    description: dE_rev/dT = dS/(6F), liquid methanol + O2 -> CO2 + liquid water
    origin: literature
    citation: NIST-JANAF thermochemical tables (dS = -80.9 J/(mol K))
    source: NIST-JANAF thermochemical tables (dS = -80.9 J/(mol K))
  k_channel_ref_cm_s:
    value: 0.0011497144476229773
    unit: cm/s
    description: anode channel-side mass-transfer coefficient at F_M_ref, 323.15 K
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: Leveque estimate for the 1 mm serpentine channel, 1e-4..1e-2 cm/s (Scott et al. 1999 use 1e-3
      cm/s)
  F_M_ref_ccm:
    value: 4.5
    unit: cm3/min
    description: reference feed flow of the channel mass transfer
    origin: model choice
    citation: model choice
    source: model choice
  channel_flow_exponent:
    value: 0.3333333333333333
    unit: '1'
    description: 'k_channel ~ F_M^exponent (Leveque: 1/3)'
    origin: literature
    citation: M. A. Leveque (1928); laminar developing concentration layer
    source: M. A. Leveque (1928); laminar developing concentration layer
  k_diffusion_layer_ref_cm_s:
    value: 0.000996169296027142
    unit: cm/s
    description: anode diffusion-layer mass-transfer coefficient D_eff/delta at 323.15 K
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: D_eff/delta of a 0.02-0.04 cm carbon-paper backing with liquid, 1e-4..5e-3 cm/s (K. Scott,
      W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 (methanol diffusivity, 2436 K activation
      temperature))
  E_diffusion_K:
    value: 2436.0
    unit: K
    description: activation temperature of methanol diffusion in water
    origin: literature
    citation: K. Scott, W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 (methanol diffusivity,
      2436 K activation temperature)
    source: K. Scott, W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 (methanol diffusivity,
      2436 K activation temperature)
  membrane_thickness_cm:
    value: 0.0178
    unit: cm
    description: membrane thickness (Nafion 117 assumed)
    origin: literature
    citation: DuPont Nafion 117 data sheet (178 um)
    source: DuPont Nafion 117 data sheet (178 um)
  D_membrane_ref_cm2_s:
    value: 3.9e-06
    unit: cm2/s
    description: methanol diffusivity in the membrane at 323.15 K
    origin: literature
    citation: 'K. Scott, W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 (methanol diffusivity,
      2436 K activation temperature): 4.9e-6 exp(2436 (1/333 - 1/T)) cm2/s'
    source: 'K. Scott, W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 (methanol diffusivity,
      2436 K activation temperature): 4.9e-6 exp(2436 (1/333 - 1/T)) cm2/s'
  E_membrane_K:
    value: 2436.0
    unit: K
    description: activation temperature of methanol diffusion in the membrane
    origin: literature
    citation: K. Scott, W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 (methanol diffusivity,
      2436 K activation temperature)
    source: K. Scott, W. Taama, P. Argyropoulos, J. Power Sources 79 (1999) 43-59 (methanol diffusivity,
      2436 K activation temperature)
  drag_water_ref:
    value: 2.64
    unit: '1'
    description: electro-osmotic drag coefficient of water at 323.15 K
    origin: literature
    citation: B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci.
      Technol. 1 (2004) 43-48 (2.9 at 333 K); X. Ren et al., J. Electrochem. Soc. 147 (2000) 92
    source: B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci. Technol.
      1 (2004) 43-48 (2.9 at 333 K); X. Ren et al., J. Electrochem. Soc. 147 (2000) 92
  E_drag_K:
    value: 1029.0
    unit: K
    description: temperature dependence of the drag coefficient
    origin: literature
    citation: B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci.
      Technol. 1 (2004) 43-48
    source: B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci. Technol.
      1 (2004) 43-48
  c_water_mol_L:
    value: 55.5
    unit: mol/L
    description: water concentration of the dilute feed
    origin: literature
    citation: liquid water, 55.5 mol/L
    source: liquid water, 55.5 mol/L
  j0_anode_ref_A_cm2:
    value: 0.009999999999999995
    unit: A/cm2
    description: anode exchange current density at c_ref, 323.15 K (geometric)
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: Pt-Ru methanol oxidation, geometric 1e-6..1e-1 A/cm2 (B. L. Garcia, V. A. Sethuraman, J. W.
      Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci. Technol. 1 (2004) 43-48)
  alpha_anode:
    value: 0.3288825968276104
    unit: '1'
    description: anode transfer coefficient
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: 0.25..1 (B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell
      Sci. Technol. 1 (2004) 43-48)
  order_anode:
    value: 0.9999999999999999
    unit: '1'
    description: reaction order of methanol oxidation
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: 0..1 (Langmuir-Hinshelwood kinetics); 0.5 in K. Scott et al. 1999
  E_anode_K:
    value: 4280.0
    unit: K
    description: activation temperature of methanol oxidation (35.57 kJ/mol)
    origin: literature
    citation: B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci.
      Technol. 1 (2004) 43-48
    source: B. L. Garcia, V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci. Technol.
      1 (2004) 43-48
  c_ref_mol_L:
    value: 1.0
    unit: mol/L
    description: reference methanol concentration of the kinetics
    origin: model choice
    citation: model choice
    source: model choice
  methanol_adsorption_L_mol:
    value: 0.0
    unit: L/mol
    description: 'Langmuir adsorption constant of methanol on Pt-Ru: j0_a ~ (Kc/(1 + Kc))^order (0 = power
      law)'
    origin: literature
    citation: 0.1-10 L/mol; J. P. Meyers, J. Newman, J. Electrochem. Soc. 149 (2002) A718; B. L. Garcia,
      V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci. Technol. 1 (2004) 43-48
    source: 0.1-10 L/mol; J. P. Meyers, J. Newman, J. Electrochem. Soc. 149 (2002) A718; B. L. Garcia,
      V. A. Sethuraman, J. W. Weidner, R. E. White, R. Dougal, J. Fuel Cell Sci. Technol. 1 (2004) 43-48
  j0_cathode_ref_A_cm2:
    value: 2.4427027012649613e-05
    unit: A/cm2
    description: cathode exchange current density at 323.15 K in air (geometric)
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: Pt/C oxygen reduction, geometric 1e-8..1e-3 A/cm2 (K. C. Neyerlin et al., J. Electrochem.
      Soc. 153 (2006) A1955)
  alpha_cathode:
    value: 0.3605800432189043
    unit: '1'
    description: effective cathode transfer coefficient (mixed potential)
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: 0.25..1 (60-240 mV/decade at 323 K; F. Liu, C. Y. Wang, J. Electrochem. Soc. 154 (2007) B514
      (DMFC cathode mixed potential))
  E_cathode_K:
    value: 5729.923853120813
    unit: K
    description: activation temperature of oxygen reduction
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: 67 kJ/mol = 8060 K (Neyerlin et al. 2006); 3000-9000 K in DMFC models
  x_O2_air:
    value: 0.2095
    unit: '1'
    description: oxygen mole fraction of dry air
    origin: literature
    citation: ISO 2533 standard atmosphere
    source: ISO 2533 standard atmosphere
  h_O2_mol_s_cm2:
    value: 0.0009999999999435894
    unit: mol/(s cm2)
    description: cathode O2 transport coefficient of the dry diffusion and catalyst layers at F_A_ref
      (per mole fraction)
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: 'D. R. Baker, D. A. Caulk, K. C. Neyerlin, M. W. Murphy, J. Electrochem. Soc. 156 (2009) B991
      (O2 transport resistance of PEMFC cathodes 0.3-3 s/cm, h = c_gas/R); thicker, wetter DMFC cathodes
      up to ~12 s/cm (air limiting currents >= 0.25 A/cm2, F. Liu, C. Y. Wang, J. Electrochem. Soc. 154
      (2007) B514): 3e-6..1.3e-4 mol/(s cm2)'
  F_A_ref_sccm:
    value: 110.0
    unit: sccm
    description: reference air flow of the cathode mass transfer
    origin: model choice
    citation: model choice
    source: model choice
  h_O2_flow_exponent:
    value: 1.3270353383735862e-15
    unit: '1'
    description: 'h_O2 ~ F_A^exponent of the dry transport (0: the flow acts through the water balance
      instead)'
    origin: calibrated
    citation: calibrated (dmfcflow.bench.calibration, see provenance)
    source: model choice (v2); calibrated in v1
  flooding_coefficient_cm2_s_mol:
    value: 0.0
    unit: s cm2/mol
    description: liquid saturation of the cathode diffusion layer s = kN/(1 + kN), N the liquid water
      flux the air cannot evaporate (0 = no flooding)
    origin: literature
    citation: F. Liu, C. Y. Wang, J. Electrochem. Soc. 154 (2007) B514 (DMFC cathode mixed potential);
      U. Pasaogullari, C. Y. Wang, J. Electrochem. Soc. 151 (2004) A399
    source: F. Liu, C. Y. Wang, J. Electrochem. Soc. 154 (2007) B514 (DMFC cathode mixed potential); U.
      Pasaogullari, C. Y. Wang, J. Electrochem. Soc. 151 (2004) A399
  water_permeation_mol_s_cm2:
    value: 0.0
    unit: mol/(s cm2)
    description: water permeating the membrane from the liquid-fed anode at 323.15 K (diffusion and hydraulic
      permeation; Arrhenius with E_membrane_K)
    origin: literature
    citation: 1e-8..3e-6 mol/(s cm2) for Nafion 117 with liquid feed (X. Ren, W. Henderson, S. Gottesfeld,
      J. Electrochem. Soc. 144 (1997) L267; F. Liu, C. Y. Wang, J. Electrochem. Soc. 154 (2007) B514 (DMFC
      cathode mixed potential))
    source: 1e-8..3e-6 mol/(s cm2) for Nafion 117 with liquid feed (X. Ren, W. Henderson, S. Gottesfeld,
      J. Electrochem. Soc. 144 (1997) L267; F. Liu, C. Y. Wang, J. Electrochem. Soc. 154 (2007) B514 (DMFC
      cathode mixed potential))
  flooding_exponent:
    value: 2.0
    unit: '1'
    description: O2 transport of a flooded layer h = h_dry (1 - s)^n
    origin: literature
    citation: J. H. Nam, M. Kaviany, Int. J. Heat Mass Transfer 46 (2003) 4595 (n = 2)
    source: J. H. Nam, M. Kaviany, Int. J. Heat Mass Transfer 46 (2003) 4595 (n = 2)
  cathode_pressure_Pa:
    value: 101325.0
    unit: Pa
    description: cathode gas pressure (air at ambient outlet)
    origin: literature
    citation: 1 atm
    source: 1 atm
  blocking_coefficient_cm2_s_mol:
    value: 0.0
    unit: s cm2/mol
    description: 'cathode Pt sites blocked by crossover intermediates: j0_c/(1 + k N_cross) (0 = no blocking)'
    origin: literature
    citation: F. Liu, C. Y. Wang, J. Electrochem. Soc. 154 (2007) B514 (DMFC cathode mixed potential);
      X. H. Yan, T. S. Zhao et al., Int. J. Hydrogen Energy 40 (2015) 16540 (mixed potential and Pt poisoning);
      M. Zago et al., J. Power Sources 325 (2016) 714 (cathode overpotential 0.25-0.43 V at OCV)
    source: F. Liu, C. Y. Wang, J. Electrochem. Soc. 154 (2007) B514 (DMFC cathode mixed potential); X.
      H. Yan, T. S. Zhao et al., Int. J. Hydrogen Energy 40 (2015) 16540 (mixed potential and Pt poisoning);
      M. Zago et al., J. Power Sources 325 (2016) 714 (cathode overpotential 0.25-0.43 V at OCV)
  asr_ref_ohm_cm2:
    value: 1.1533267623311634
    unit: ohm cm2
    description: area-specific resistance at 323.15 K
    origin: paper
    citation: fitted to the paper's resistance sub-model k5 exp(k6/T + k7), 298-343 K
    source: fitted to the paper's resistance sub-model k5 exp(k6/T + k7), 298-343 K
  E_asr_K:
    value: 916.9099999999992
    unit: K
    description: activation temperature of the ASR
    origin: paper
    citation: fitted to the paper's resistance sub-model (equals k6)
    source: fitted to the paper's resistance sub-model (equals k6)
  degradation_rate_V_h:
    value: 0.0003
    unit: V/h
    description: voltage loss per operating hour, uniform in j
    origin: model choice
    citation: bench choice (early-life DMFC decay is 0.1-1 mV/h)
    source: bench choice (early-life DMFC decay is 0.1-1 mV/h)
provenance:
  calibrated_by: dmfcflow.bench.calibration.calibrate
  dmfcflow_version: 0.1.0
  free_parameters:
  - k_diffusion_layer_ref_cm_s
  - k_channel_ref_cm_s
  - j0_anode_ref_A_cm2
  - alpha_anode
  - order_anode
  - j0_cathode_ref_A_cm2
  - alpha_cathode
  - E_cathode_K
  - h_O2_mol_s_cm2
  - h_O2_flow_exponent
  targets: paper open-circuit sub-model at the 45 design points; resistance sub-model on 298-343 K; Table
    2 voltages at 0.02 and 0.06 A/cm2
  calibration:
    table2:
    - case: case_1
      j_A_cm2: 0.02
      V_target_V: 0.3556
      V_bench_V: 0.3813828446233835
      residual_V: 0.025782844623383483
    - case: case_1
      j_A_cm2: 0.06
      V_target_V: 0.0768
      V_bench_V: 0.07610884229900065
      residual_V: -0.0006911577009993397
    - case: case_2
      j_A_cm2: 0.02
      V_target_V: 0.4638
      V_bench_V: 0.416756519180409
      residual_V: -0.04704348081959098
    - case: case_2
      j_A_cm2: 0.06
      V_target_V: 0.2092
      V_bench_V: 0.21571966408943244
      residual_V: 0.006519664089432442
    table2_rms_V: 0.02702234206773834
    table2_max_abs_V: 0.04704348081959098
    ocv_mean_residual_V: 0.014244802087942796
    ocv_mean_abs_residual_V: 0.018253628563455457
    ocv_rms_residual_V: 0.02085776349730134
    ocv_max_abs_residual_V: 0.033922804504106285
    asr_max_abs_residual_ohm_cm2: 4.440892098500626e-16
    cost: 0.647521818255089
    n_evaluations: 83
    status: '`ftol` termination condition is satisfied.'
