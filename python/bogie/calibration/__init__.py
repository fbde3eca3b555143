"""Calibration: fit a bogie's uncertain parameters to target statements (measured or published
numbers) within bounds, and predict the statements held out (:mod:`bogie.calibration.targets`,
:mod:`bogie.calibration.fit`)."""

from bogie.calibration.fit import Calibration, FreeParameter, TargetResult, calibrate, free_parameter
from bogie.calibration.targets import PAPER_TARGETS, QUANTITIES, Target, evaluate, load_targets

__all__ = ["Calibration", "FreeParameter", "PAPER_TARGETS", "QUANTITIES", "Target", "TargetResult", "calibrate",
           "evaluate", "free_parameter", "load_targets"]
