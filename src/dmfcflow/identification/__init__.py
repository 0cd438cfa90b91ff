"""Stage 4: staged identification of the semi-empirical model (paper Sec. 2.2).

Resistance sub-model from the high-frequency resistance, open-circuit sub-model from the
j = 0 points (OLS), closed-circuit sub-model by nonlinear least squares on the
degradation-compensated curves, then uncertainty, cross-validation and figures.
"""
