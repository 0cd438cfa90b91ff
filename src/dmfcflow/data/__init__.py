"""Stages 2-3: the raw test runs and what is done to them before the fit.

:mod:`.rawdata` loads and validates the raw-data folder (contract: ``docs/data_contract.md``;
file parsing in :mod:`.readers`, point identity and time order in :mod:`.timeline`,
curve plausibility in :mod:`.plausibility`),
:mod:`.design` snaps run values to the uniform-design levels (paper appendix table),
:mod:`.degradation` regresses the degradation runs on operating hours and compensates
every run to a reference time (paper Sec. 2.2).
"""
