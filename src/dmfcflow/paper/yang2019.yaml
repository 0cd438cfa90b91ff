# The numbers of the source paper that the workflow compares against, as data.
# Every item has `where` (section, table or figure of the paper) and, where the paper
# states the number in words, `quote` (verbatim from the paper's text, LaTeX as printed).
# Units are those of the table of quantities (dmfcflow.model.quantities): T in K, C_M in
# mol/L, F_M in cm3/min, F_A in sccm, j in A/cm2, V in V. The paper prints every flow in
# "ccm"; its "M" is mol/L.
citation: >-
  Q.-W. Yang, X.-Q. Hu, X.-C. Lei, Y. Zhu, X.-Y. Wang, S.-C. Ji, "Adaptive operation
  strategy for voltage stability enhancement in active DMFCs", Energy Conversion and
  Management
short_citation: Yang et al., Energy Convers. Manag.

printed_coefficients:
  where: Sec. 2.2, after eq. (1)
  quote: >-
    The determined coefficients are listed as follows, $k_1=-3.7534 \times 10^{-5}$, ...,
    $k_{23}=-36.4679$ and $k_{24}=29.8714$.
  parameter_set: yang_printed
  V_th_V: 1.21
  V_th_where: >-
    Sec. 2.2: "$V_{th}$ denotes the reversible 'no-loss' voltage which theoretically
    equals to 1.21 V"

# Table 2 and Sec. 3.1: the two unoptimised cases with large voltage variation.
unoptimised_cases:
  where: Sec. 3.1, Table 2
  quote: >-
    the output voltage is found to decrease from 0.3556 V to 0.0768 V for Case 1, and
    from 0.4638 V to 0.2092 V for Case 2
  cases:
    - case: 1
      where: Sec. 3.1, Table 2 case 1
      operating_point: {T_K: 323.0, C_M_mol_L: 0.25, F_M_ccm: 4.0, F_A_sccm: 81.2}
      voltages:
        - {j_A_cm2: 0.02, V_V: 0.3556}
        - {j_A_cm2: 0.06, V_V: 0.0768}
    - case: 2
      where: Sec. 3.1, Table 2 case 2
      operating_point: {T_K: 323.0, C_M_mol_L: 0.50, F_M_ccm: 5.0, F_A_sccm: 140.8}
      voltages:
        - {j_A_cm2: 0.02, V_V: 0.4638}
        - {j_A_cm2: 0.06, V_V: 0.2092}

# Sec. 3.2, Fig. 4 (bottom): the regular optimum for V_set = 0.3 V on [0.02, 0.06].
regular_optimum:
  where: Sec. 3.2, Fig. 4 (bottom)
  quote: >-
    Assuming that the permitted output voltage $V_{set}$ equals to 0.3 V and the current
    density varies between 0.02 and 0.06 $\rm A/cm^2$ ... which is $T=322.8~\rm K$,
    $C_M=0.6~\rm M$, $F_M=5.5~\rm ccm$ and $F_A=140.8~\rm ccm$. ... the voltage deviation
    can be deduced to about $\pm40\%$ (-41.8\% to 40.93\%) by regular optimizations.
  algorithm: GA
  V_set_V: 0.3
  j_min_A_cm2: 0.02
  j_max_A_cm2: 0.06
  operating_point: {T_K: 322.8, C_M_mol_L: 0.6, F_M_ccm: 5.5, F_A_sccm: 140.8}
  # The curve falls with j, so the +40.93 % end is at j_min and the -41.8 % end at
  # j_max: V = V_set (1 + deviation) = 0.42279 V and 0.1746 V (implied, not printed).
  ends:
    - point: regular_j_min
      where: Sec. 3.2, regular optimum (+40.93 %)
      j_A_cm2: 0.02
      deviation_pct: 40.93
    - point: regular_j_max
      where: Sec. 3.2, regular optimum (-41.8 %)
      j_A_cm2: 0.06
      deviation_pct: -41.8

# Sec. 3.2, Fig. 4 (bottom): the adaptive strategy for the same requirement.
adaptive_optimum:
  where: Sec. 3.2, Fig. 4 (bottom)
  quote: >-
    the voltage deviation can be effectively decreased to less than 20\% using the
    adaptive operation strategies ... an operational adjustment is imposed at around the
    current density of 0.04 $\rm A/cm^2$
  algorithm: GA
  V_set_V: 0.3
  band_pct: 20.0
  max_abs_deviation_pct: 20.0
  n_adjustments: 1
  switch_j_A_cm2: 0.04
  sections:
    - name: adaptive_GA_left
      where: Sec. 3.2, adaptive GA left curve
      quote: >-
        The left I-V curve is implemented at $T=325.3~\rm K$, $C_M=1.2~\rm M$,
        $F_M=5.4~\rm ccm$ and $F_A=140.6~\rm ccm$
      j_start_A_cm2: 0.02
      j_end_A_cm2: 0.04
      operating_point: {T_K: 325.3, C_M_mol_L: 1.2, F_M_ccm: 5.4, F_A_sccm: 140.6}
    - name: adaptive_GA_right
      where: Sec. 3.2, adaptive GA right curve
      quote: >-
        the right one is at $T=342.3~\rm K$, $C_M=0.3~\rm M$, $F_M=5.5~\rm ccm$ and
        $F_A=140.7~\rm ccm$
      j_start_A_cm2: 0.04
      j_end_A_cm2: 0.06
      operating_point: {T_K: 342.3, C_M_mol_L: 0.3, F_M_ccm: 5.5, F_A_sccm: 140.7}

# Sec. 3.4, Fig. 7: on-demand adaptive operations (V_set = 0.3 V).
on_demand:
  tight_band:
    where: Sec. 3.4, Fig. 7 (first plot)
    quote: >-
      For a required output voltage 0.3 V, the voltage deviation is successfully
      decreased to about $\pm$15\% in the first plot ... one needs to implement twice
      adjustments
    V_set_V: 0.3
    band_pct: 15.0
    j_min_A_cm2: 0.02
    j_max_A_cm2: 0.06
    n_adjustments: 2
    sections:
      - name: tight_left
        where: Sec. 3.4, +-15 % left section
        quote: >-
          the left I-V curve section in [0.02, 0.035] $\rm A/cm^2$ corresponds to the
          operation conditions of $T=314.7~\rm K$, $C_M=1.1~\rm M$, $F_M=5.5~\rm ccm$ and
          $F_A=136.3~\rm ccm$
        j_start_A_cm2: 0.02
        j_end_A_cm2: 0.035
        operating_point: {T_K: 314.7, C_M_mol_L: 1.1, F_M_ccm: 5.5, F_A_sccm: 136.3}
      - name: tight_middle
        where: Sec. 3.4, +-15 % middle section
        quote: >-
          the middle one in [0.035, 0.052] $\rm A/cm^2$ corresponds to the operating
          conditions of $T=339.9~\rm K$, $C_M=0.3~\rm M$, $F_M=5.5~\rm ccm$ and
          $F_A=126.8~\rm ccm$
        j_start_A_cm2: 0.035
        j_end_A_cm2: 0.052
        operating_point: {T_K: 339.9, C_M_mol_L: 0.3, F_M_ccm: 5.5, F_A_sccm: 126.8}
      - name: tight_right
        where: Sec. 3.4, +-15 % right section
        quote: >-
          the right one in [0.05, 0.06] $\rm A/cm^2$ corresponds to the operating
          conditions of $T=342.8~\rm K$, $C_M=0.3~\rm M$, $F_M=5.5~\rm ccm$ and
          $F_A=140.6~\rm ccm$
        j_start_A_cm2: 0.05
        j_end_A_cm2: 0.06
        operating_point: {T_K: 342.8, C_M_mol_L: 0.3, F_M_ccm: 5.5, F_A_sccm: 140.6}
  wide_range:
    where: Sec. 3.4, Fig. 7 (second plot)
    quote: >-
      the operating current density is extended to [0.015, 0.065] $\rm A/cm^2$ in the
      second one ... one needs to implement twice adjustments
    V_set_V: 0.3
    j_min_A_cm2: 0.015
    j_max_A_cm2: 0.065
    n_adjustments: 2

# Sec. 3.3, Fig. 6 (a): facet average of the methanol concentration on the interface
# plane between diffusion and catalyst layers (3-D CFD), j from 0.02 to 0.06 A/cm2.
interface_methanol:
  where: Sec. 3.3, Fig. 6 (a)
  quote: >-
    the facet average of methanol concentration gradually decreases from 0.3 to 0.17
    mol/L for regular case, while it declines sharply from 0.63 to 0.08 mol/L for the
    adaptive one
  j_min_A_cm2: 0.02
  j_max_A_cm2: 0.06
  regular: {j_min: 0.30, j_max: 0.17}
  adaptive: {j_min: 0.63, j_max: 0.08}

# Sec. 2.2, Fig. 2: Minitab main-effects analysis. Listed in the order of the paper's
# sentence (C_M falls; "the other three" rise).
effect_directions:
  where: Sec. 2.2, Fig. 2
  citation: Yang et al., Sec. 2.2 and Fig. 2 (Minitab main-effects analysis)
  quote: >-
    the increase of methanol concentration is observed to be accompanied by a decrease
    of output voltage, but the situation for the other three parameters reverses
  directions: {T_K: rises, C_M_mol_L: falls, F_A_sccm: rises, F_M_ccm: rises}
  weakest: F_M_ccm
  weakest_quote: >-
    even if the change of methanol flow rate seems to take relatively small effect
    compared with the other three parameters

# Sec. 4.2, Fig. 9: controller validation on a second stack (5 x 5 cm2 MEA).
second_stack:
  where: Sec. 4.2, Fig. 9
  quote: >-
    a customized DMFC stack that integrates a $\rm 5 \times 5 ~cm^2$ MEA ... required to
    work at an output voltage 0.38 V, and the current density lies in the range of
    [0.5, 2.5] $\rm A/cm^2$
  active_area_cm2: 25.0
  V_set_V: 0.38
  j_min_A_cm2: 0.5
  j_max_A_cm2: 2.5
  unoptimised_operating_point: {T_K: 338.0, C_M_mol_L: 0.5, F_M_ccm: 2.0, F_A_sccm: 1000.0}
  switch_j_A_cm2: 1.4
  deviation_pct:
    where: Sec. 4.2, Fig. 9 (top)
    quote: >-
      The voltage deviation is significantly decreased from 18.4\% to 13.7\% as the
      adaptive operation is implemented.
    unoptimised: 18.4
    adaptive: 13.7
  mean_efficiency_pct:
    where: Sec. 4.2, Fig. 9 (bottom)
    quote: >-
      the mean efficiency of adaptive operation (12.2\%) is slightly higher than that of
      unadjusted one (11.4\%)
    unoptimised: 11.4
    adaptive: 12.2

# Sec. 4.3, Fig. 10: system response to step adjustments of the flows.
response:
  where: Sec. 4.3, Fig. 10
  quote: >-
    a quick response takes place in the DMFC system, which results in an obvious
    voltage increase from 0.34 to 0.38 $\rm V$ in 5 seconds ... the response time of DMFC
    system to operational adjustments can be as short as less than 5 seconds
  max_response_time_s: 5.0
  single_parameter:
    where: Sec. 4.3, Fig. 10 (single parameter)
    operating_point: {T_K: 328.0, C_M_mol_L: 0.5, F_M_ccm: 3.0}
    F_A_sccm: {before: 200.0, after: 800.0}
    V_V: {before: 0.34, after: 0.38}
  double_parameter:
    where: Sec. 4.3, Fig. 10 (double parameters)
    operating_point: {T_K: 328.0, C_M_mol_L: 0.5}
    F_A_sccm: {before: 500.0, after: 100.0}
    F_M_ccm: {before: 3.0, after: 1.0}

# Sec. 4.1, Table 3: operating points of the semi-empirical model validation.
validation_cases:
  where: Sec. 4.1, Table 3
  quote: The operating parameters are summarized in Table \ref{tab:OperatSemiModel}.
  cases:
    - {case: 1, T_K: 298.0, C_M_mol_L: 1.00, F_M_ccm: 4.5, F_A_sccm: 125.2}
    - {case: 2, T_K: 323.0, C_M_mol_L: 0.25, F_M_ccm: 4.0, F_A_sccm: 81.2}
    - {case: 3, T_K: 343.0, C_M_mol_L: 0.50, F_M_ccm: 5.0, F_A_sccm: 140.8}

# Sec. 2.1, Table 1: value ranges of the operating parameters.
operating_ranges:
  where: Sec. 2.1, Table 1
  T_K: [298.0, 343.0]
  C_M_mol_L: [0.25, 2.0]
  F_M_ccm: [3.5, 5.5]
  F_A_sccm: [81.2, 186.0]
