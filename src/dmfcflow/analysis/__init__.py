"""Stages 8-10: what the strategies mean for the cell.

:mod:`.efficiency` computes the energy conversion efficiency along strategies (paper
Sec. 5.2), :mod:`.mechanism` the interface methanol concentration on the bench (paper
Sec. 4.2, Figs. 5-6), :mod:`.response` the voltage change and response times of the step
experiments (paper Sec. 5.3, Fig. 10).
"""
