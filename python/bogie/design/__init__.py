"""Optimal feedback gains (paper section 3): Pareto fronts of Eq. 12 by NSGA-II
(:mod:`bogie.design.optimize`) or the epsilon-constraint method (:mod:`bogie.design.epsilon`), the
Eq. 13 design and the least reachable zeta_max (:mod:`bogie.design.eq13`, by the gradient method of
:mod:`bogie.design.gradient` or DE), and the oscillator design maps of Figs. 2 and 4
(:mod:`bogie.design.maps`)."""

from bogie.design.epsilon import epsilon_front
from bogie.design.eq13 import METHODS, GainDesign, MinimumZeta, minimum_zeta_max, select_gains, warm_population
from bogie.design.maps import DesignMap, MassEffect, design_map, design_sweep, mass_effect
from bogie.design.optimize import ParetoFront, SelectedDesign, optimize_gains, select_design

__all__ = ["METHODS", "DesignMap", "GainDesign", "MassEffect", "MinimumZeta", "ParetoFront", "SelectedDesign",
           "design_map", "design_sweep", "epsilon_front", "mass_effect", "minimum_zeta_max", "optimize_gains", "select_design",
           "select_gains", "warm_population"]
