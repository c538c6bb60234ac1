"""ik-course's library: derivatives, scalar descent, kinematic chains and Jacobian IK.

Everything a notebook needs is here::

    import lecture_lib as ll
    arm = ll.planar_arm([1.0, 1.0])
    r = ll.solve_ik(arm, goal=[1.0, 1.0])

``lecture_lib.plotting`` and ``lecture_lib.widgets`` (which import matplotlib and
ipywidgets) are imported on first use, so ``import lecture_lib`` stays quick.
"""

from importlib import import_module
from types import ModuleType

from . import ik, robots, transforms
from .chain import Chain, Hinge, Kinematics, PlanarArm, Slider, planar_arm
from .derivatives import (
    ErrorStudy,
    default_step,
    derivative,
    finite_difference_error,
    numerical_jacobian,
)
from .descent import DescentResult, gradient_descent
from .ik import IKBatchResult, IKResult, solve_ik, solve_ik_batch
from .transforms import (
    goal_frame,
    rotation,
    rotation_from_vector,
    rotation_vector,
    rpy_angles,
    rpy_rotation,
    transform_direction,
    transform_point,
    translation,
)
from .tree import Tree

__version__ = "0.1.0"

__all__ = [
    "Chain",
    "DescentResult",
    "ErrorStudy",
    "Hinge",
    "IKBatchResult",
    "IKResult",
    "Kinematics",
    "PlanarArm",
    "Slider",
    "Tree",
    "default_step",
    "derivative",
    "finite_difference_error",
    "goal_frame",
    "gradient_descent",
    "ik",
    "numerical_jacobian",
    "planar_arm",
    "robots",
    "rotation",
    "rotation_from_vector",
    "rotation_vector",
    "rpy_angles",
    "rpy_rotation",
    "solve_ik",
    "solve_ik_batch",
    "transform_direction",
    "transform_point",
    "transforms",
    "translation",
]

_LAZY = ("plotting", "widgets")


def __getattr__(name: str) -> ModuleType:
    if name in _LAZY:
        return import_module(f".{name}", __name__)
    raise AttributeError(f"module 'lecture_lib' has no attribute {name!r}")
