"""Jacobian inverse kinematics: the lecture's loop with swappable step rules.

:func:`solve_ik` is the lecture's "Basic Jacobian IK Technique" for one goal
(:mod:`lecture_lib.ik.solve`); :func:`solve_ik_batch` runs the same loop for many goals at
once (:mod:`lecture_lib.ik.batch`). Both are built from the same parts: the step rules
(:mod:`~lecture_lib.ik.steps`: how ΔΦ comes from J and Δe, or one CCD sweep), the stopping
rule (:mod:`~lecture_lib.ik.stopping`) and the options (:mod:`~lecture_lib.ik.settings`).

Beyond the lecture, from the same parts: selectively damped least squares
(:mod:`~lecture_lib.ik.sdls`), FABRIK (:mod:`~lecture_lib.ik.fabrik`), a second task in the
null space of J (:mod:`~lecture_lib.ik.nullspace`), and trees with several end effectors
(:class:`~lecture_lib.tree.Tree`).
"""

from .batch import solve_ik_batch
from .fabrik import fabrik_pass
from .nullspace import NULLSPACE_METHODS, center_objective, nullspace_projector
from .results import IKBatchResult, IKResult
from .sdls import SDLS_MAX_ANGLE, step_sdls
from .settings import ALL_METHODS, METHODS, MORE_METHODS, default_phi0
from .solve import solve_ik
from .steps import (
    LAMBDA0,
    SINGULAR_COND,
    STEPS,
    adaptive_damping,
    ccd_sweep,
    ccd_sweep_tree,
    clamp_step,
    null_step,
    step_dls,
    step_inverse,
    step_pinv,
    step_transpose,
)
from .stopping import STATUSES

__all__ = [
    "ALL_METHODS",
    "LAMBDA0",
    "METHODS",
    "MORE_METHODS",
    "NULLSPACE_METHODS",
    "SDLS_MAX_ANGLE",
    "SINGULAR_COND",
    "STATUSES",
    "STEPS",
    "IKBatchResult",
    "IKResult",
    "adaptive_damping",
    "ccd_sweep",
    "ccd_sweep_tree",
    "center_objective",
    "clamp_step",
    "default_phi0",
    "fabrik_pass",
    "null_step",
    "nullspace_projector",
    "solve_ik",
    "solve_ik_batch",
    "step_dls",
    "step_inverse",
    "step_pinv",
    "step_sdls",
    "step_transpose",
]
