"""
Compiled core of bogie (SI units): the linear model, the delayed control's CTA, the nonlinear RK4.
"""
from __future__ import annotations
from . import linear
from . import delay
from . import nonlinear
from . import design
__all__: list[str] = ['delay', 'design', 'linear', 'nonlinear']
