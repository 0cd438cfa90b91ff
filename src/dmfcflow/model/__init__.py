"""The semi-empirical model and what it is made of.

:mod:`.semi_empirical` evaluates paper eq. 1 vectorised over operating points and current
densities; :mod:`.parameters` reads parameter sets stored as data; :mod:`.constants` holds
the physical constants with their sources; :mod:`.crossover` is the methanol-crossover
sub-model used by the efficiency analysis (paper Sec. 5.2).
"""
