"""Jacobian inverse kinematics: the lecture's loop with swappable step rules.

:func:`solve_ik` is the lecture's "Basic Jacobian IK Technique" for one goal
(:mod:`lecture_lib.ik.solve`); :func:`solve_ik_batch` runs the same loop for many goals at
once (:mod:`lecture_lib.ik.batch`). Both are built from the same parts: the step rules
(:mod:`~lecture_lib.ik.steps`: how ΔΦ comes from J and Δe, or one CCD sweep), the stopping
rule (:mod:`~lecture_lib.ik.stopping`) and the options (:mod:`~lecture_lib.ik.settings`).
"""

from .batch import solve_ik_batch
from .results import IKBatchResult, IKResult
from .settings import METHODS, default_phi0
from .solve import solve_ik
from .steps import (
    SINGULAR_COND,
    STEPS,
    adaptive_damping,
    ccd_sweep,
    clamp_step,
    step_dls,
    step_inverse,
    step_pinv,
    step_transpose,
)
from .stopping import STATUSES

__all__ = [
    "METHODS",
    "SINGULAR_COND",
    "STATUSES",
    "STEPS",
    "IKBatchResult",
    "IKResult",
    "adaptive_damping",
    "ccd_sweep",
    "clamp_step",
    "default_phi0",
    "solve_ik",
    "solve_ik_batch",
    "step_dls",
    "step_inverse",
    "step_pinv",
    "step_transpose",
]
