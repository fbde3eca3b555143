"""bogie: active stabilisation of high-speed railway bogies against hunting.

The linear model and stability analysis of Yao, Li, Sardahi & Sun (Vehicle System Dynamics 57(3),
2019). SI units inside; speeds at the interface are in km/h and named ``speed_kmh``.
"""

from bogie.linear.parameters import PARAMETER_SPECS, SCENARIOS, BogieParameters, scenario
from bogie.linear.model import DOF_NAMES, PAPER_GAINS, LinearModel
from bogie.linear.stability import (
    CriticalSpeed,
    ModalAnalysis,
    RootLocus,
    critical_speed,
    eigenvalues,
    modal_analysis,
    root_locus,
    zeta_max,
)

__all__ = [
    "PARAMETER_SPECS",
    "SCENARIOS",
    "BogieParameters",
    "scenario",
    "DOF_NAMES",
    "PAPER_GAINS",
    "LinearModel",
    "CriticalSpeed",
    "ModalAnalysis",
    "RootLocus",
    "critical_speed",
    "eigenvalues",
    "modal_analysis",
    "root_locus",
    "zeta_max",
]

__version__ = "0.1.0"
