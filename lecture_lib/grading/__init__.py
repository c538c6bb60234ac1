"""Feedback in the exercise notebooks: ``check(name, func)`` against the library's answer.

Each exercise has a few tasks; each task is one function the student writes. ``check``
runs it on fixed and seeded random cases, compares with lecture_lib (``derivative``,
``gradient_descent``, ``planar_arm``, ``Chain.jacobian``, ``solve_ik``), and prints which
case failed, its inputs, expected vs got, and a hint that names the likely mistake::

    from lecture_lib.grading import check
    check("jacobian_2d", jacobian_2d)

The autograder (``python -m lecture_lib.grade``) runs the same checks, plus hidden ones.
"""

from . import arm_2d, beyond_inverse, finite_differences, ik_loop, jacobian_3d, scalar_descent
from .core import (
    TASKS,
    Case,
    CheckResult,
    Named,
    Task,
    check,
    evaluate,
    get_task,
    recording,
)

#: Exercise id -> its tasks, in the order the notebook asks for them.
EXERCISES = {
    module.EXERCISE: [t for t in TASKS.values() if t.exercise == module.EXERCISE]
    for module in (finite_differences, scalar_descent, arm_2d, jacobian_3d, ik_loop,
                   beyond_inverse)
}

__all__ = ["EXERCISES", "TASKS", "Case", "CheckResult", "Named", "Task", "check", "evaluate",
           "get_task", "recording"]
