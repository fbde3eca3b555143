"""Time delay in the control (paper section 4): the CTA, its band-limited stability index, root
loci with delay (:mod:`bogie.delay.cta`) and its check against the exact delayed loop
(:mod:`bogie.delay.accuracy`)."""

from bogie._internal.convergence import CTA_SPREAD_TOLERANCE, CtaConvergenceWarning
from bogie.delay.accuracy import (CtaAccuracy, NodeConvergence, RefinedRoots, cta_accuracy, delay_system,
                                  node_convergence, refine_roots, scalar_delay_roots)
from bogie.delay.cta import (DEFAULT_BAND_HZ, DEFAULT_NODES, FORMS, MIN_RESOLVED_DELAY_S, DelayedRootLocus, DelayIndex,
                             delay_matrix, delayed_eigenvalues, delayed_hunting_mode, delayed_index, delayed_root_locus,
                             delayed_zeta_max)
from bogie.delay.sensitivity import delayed_mode_sensitivities

__all__ = ["CTA_SPREAD_TOLERANCE", "CtaAccuracy", "CtaConvergenceWarning", "DEFAULT_BAND_HZ", "DEFAULT_NODES", "FORMS",
           "MIN_RESOLVED_DELAY_S", "DelayIndex", "DelayedRootLocus", "NodeConvergence", "RefinedRoots", "cta_accuracy",
           "delay_matrix", "delay_system", "delayed_eigenvalues", "delayed_hunting_mode", "delayed_index",
           "delayed_mode_sensitivities", "delayed_root_locus", "delayed_zeta_max", "node_convergence", "refine_roots", "scalar_delay_roots"]
