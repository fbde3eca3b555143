"""Optimal feedback gains (paper section 3): NSGA-II Pareto fronts of Eq. 12
(:mod:`bogie.design.optimize`), the Eq. 13 design and the least reachable zeta_max
(:mod:`bogie.design.eq13`), and the oscillator design maps of Figs. 2 and 4 (:mod:`bogie.design.maps`)."""

from bogie.design.eq13 import METHODS, GainDesign, MinimumZeta, minimum_zeta_max, select_gains, warm_population
from bogie.design.maps import DesignMap, MassEffect, design_map, design_sweep, mass_effect
from bogie.design.optimize import ParetoFront, SelectedDesign, optimize_gains, select_design

__all__ = ["METHODS", "DesignMap", "GainDesign", "MassEffect", "MinimumZeta", "ParetoFront", "SelectedDesign",
           "design_map", "design_sweep", "mass_effect", "minimum_zeta_max", "optimize_gains", "select_design",
           "select_gains", "warm_population"]
