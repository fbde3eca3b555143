"""The nonlinear bogie (paper section 6): the simulation with saturated creep, contact geometry
and flange (:mod:`bogie.nonlinear.simulation`), the paper's cases (:mod:`bogie.nonlinear.cases`),
bifurcation diagrams and the ramp test (:mod:`bogie.nonlinear.bifurcation`), limit cycles and
their continuation (:mod:`bogie.nonlinear.continuation`, :mod:`bogie.nonlinear.branches`)."""

from bogie.nonlinear.simulation import (ContactGeometry, Disturbance, LimitCrossing, Simulation, SimulationSettings,
                                        check_memory, check_step, history_nodes, initial_state, simulate,
                                        simulate_many, state_names, wheel_rail_rhs)

__all__ = ["ContactGeometry", "Disturbance", "LimitCrossing", "Simulation", "SimulationSettings", "check_memory",
           "check_step", "history_nodes", "initial_state", "simulate", "simulate_many", "state_names", "wheel_rail_rhs"]
