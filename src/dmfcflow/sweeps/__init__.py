"""Requirement maps: many scenarios (V_set x band x j range) solved in vectorised chunks.

* :mod:`.grid` -- the scenarios and chunks of a ``sweeps.<name>`` config entry
* :mod:`.solve` -- one chunk: feasibility, minimal adjustments, best efficiency, certified
* :mod:`.maps` -- the tidy map table and its heat maps
"""
