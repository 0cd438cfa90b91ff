"""Stage 5: main-effects sensitivity of the output voltage (paper Sec. 2.2, Fig. 2).

Two views: the design-data main effects with an ANOVA (Minitab style), and one-factor
sweeps and local derivatives of the identified model.
"""
