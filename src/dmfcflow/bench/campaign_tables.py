"""Operating points of the paper's experiments, transcribed exactly (Yang et al.).

Run ids of the generated campaign: ``D01..D45`` design runs (appendix table, run number
= id number), ``G01..G20`` degradation runs (repeats of one reference point), ``V1..V3``
the semi-empirical validation cases (Table 3), ``R1..R2`` the unoptimised cases
(Table 2).
"""

from __future__ import annotations

from dmfcflow.data.design import PAPER_DESIGN_LEVELS
from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.paper import operating_point, paper, validation_cases

#: The 45 uniform-design runs of the paper's appendix table, transcribed exactly
#: (run, T_K, C_M_mol_L, F_M_ccm, F_A_sccm). Run 2's air flow is printed 125.5 (every
#: other run at that level is 125.2); the printed value is kept.
DESIGN_RUNS: tuple[tuple[int, float, float, float, float], ...] = (
    (1, 298.0, 1.0, 5.5, 93.6),
    (2, 333.0, 1.0, 4.5, 125.5),
    (3, 323.0, 2.0, 4.0, 81.2),
    (4, 333.0, 0.25, 3.5, 81.2),
    (5, 323.0, 1.5, 5.0, 93.6),
    (6, 298.0, 1.5, 4.0, 81.2),
    (7, 323.0, 0.5, 4.0, 125.2),
    (8, 323.0, 0.5, 4.5, 125.2),
    (9, 343.0, 2.0, 3.5, 93.6),
    (10, 313.0, 1.0, 4.0, 108.7),
    (11, 298.0, 0.5, 4.5, 125.2),
    (12, 343.0, 1.5, 4.5, 81.2),
    (13, 333.0, 0.5, 5.5, 108.7),
    (14, 313.0, 1.5, 4.5, 108.7),
    (15, 323.0, 1.5, 5.0, 125.2),
    (16, 323.0, 0.25, 5.5, 93.6),
    (17, 313.0, 2.0, 4.5, 140.8),
    (18, 333.0, 1.5, 3.5, 108.7),
    (19, 313.0, 1.0, 3.5, 81.2),
    (20, 323.0, 1.5, 3.5, 140.8),
    (21, 313.0, 2.0, 5.5, 81.2),
    (22, 298.0, 0.5, 3.5, 93.6),
    (23, 313.0, 0.25, 3.5, 108.7),
    (24, 298.0, 1.5, 5.5, 140.8),
    (25, 298.0, 2.0, 3.5, 125.2),
    (26, 313.0, 0.25, 5.5, 125.2),
    (27, 333.0, 1.0, 5.0, 81.2),
    (28, 313.0, 0.5, 4.5, 93.6),
    (29, 343.0, 0.5, 5.5, 81.2),
    (30, 333.0, 1.0, 5.5, 140.8),
    (31, 343.0, 0.25, 5.0, 140.8),
    (32, 333.0, 2.0, 4.0, 140.8),
    (33, 343.0, 0.5, 3.5, 140.8),
    (34, 333.0, 0.25, 4.5, 93.6),
    (35, 343.0, 1.5, 5.0, 108.7),
    (36, 298.0, 0.25, 5.0, 81.2),
    (37, 323.0, 1.0, 4.0, 93.6),
    (38, 333.0, 2.0, 4.5, 93.6),
    (39, 298.0, 0.25, 4.0, 140.8),
    (40, 343.0, 0.25, 4.0, 108.7),
    (41, 343.0, 2.0, 5.5, 125.2),
    (42, 313.0, 1.0, 5.0, 140.8),
    (43, 298.0, 2.0, 5.0, 108.7),
    (44, 323.0, 0.5, 5.0, 108.7),
    (45, 343.0, 1.0, 4.0, 125.2),
)

#: Table 3 (validation of the semi-empirical model): (case, T_K, C_M, F_M, F_A).
VALIDATION_RUNS: tuple[tuple[int, float, float, float, float], ...] = tuple(
    (int(c["case"]), *(float(c[k]) for k in OPERATING_POINT)) for c in validation_cases()
)

#: Table 2 (unoptimised cases with large voltage variation): (case, T_K, C_M, F_M, F_A).
REFERENCE_RUNS: tuple[tuple[int, float, float, float, float], ...] = tuple(
    (int(c["case"]), *operating_point(c)) for c in paper()["unoptimised_cases"]["cases"]
)

#: The five design levels of each factor (F_A: 125.2; run 2's 125.5 is a printed outlier).
DESIGN_LEVELS: dict[str, tuple[float, ...]] = PAPER_DESIGN_LEVELS
