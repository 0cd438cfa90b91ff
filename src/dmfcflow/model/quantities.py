"""The table of quantities: every variable's name, unit and plot label, defined once.

The operating point x = (T, C_M, F_M, F_A) of paper eq. 1 is the column tuple
:data:`OPERATING_POINT`; every module, table and figure takes its names from here.
"""

from __future__ import annotations

# Operating-point columns, in the order of paper eq. 1 (T, C_M, F_M, F_A).
OPERATING_POINT: tuple[str, ...] = ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")
