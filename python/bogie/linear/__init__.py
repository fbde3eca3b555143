"""The linear bogie (paper sections 2-3): parameters, model matrices, control, stability (modes,
zeta_max, critical speed, root loci) and the tracking of modes over speed."""

from bogie.linear.control import Control
from bogie.linear.model import DOF_NAMES, PAPER_GAINS, LinearModel
from bogie.linear.parameters import PARAMETER_SPECS, SCENARIOS, BogieParameters, scenario
from bogie.linear.sensitivity import ModeSensitivities, mode_sensitivities
from bogie.linear.stability import (CriticalSpeed, ModalAnalysis, RootLocus, critical_speed, eigenvalues, modal_analysis,
                                    root_locus, zeta_max)

__all__ = ["Control", "DOF_NAMES", "PAPER_GAINS", "LinearModel", "PARAMETER_SPECS", "SCENARIOS", "BogieParameters",
           "scenario", "CriticalSpeed", "ModalAnalysis", "RootLocus", "critical_speed", "eigenvalues", "modal_analysis",
           "root_locus", "zeta_max", "ModeSensitivities", "mode_sensitivities"]
