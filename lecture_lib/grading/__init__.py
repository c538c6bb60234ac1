"""Feedback in the exercise notebooks: ``check(name, func)`` against the library's answer.

Each exercise has a few tasks; each task is one function the student writes. ``check``
runs it on fixed and seeded random cases, compares with lecture_lib (``derivative``,
``gradient_descent``, ``planar_arm``, ``Chain.jacobian``, ``solve_ik``), and prints which
case failed, its inputs, expected vs got, and a hint that names the likely mistake::

    from lecture_lib.grading import check
    check("jacobian_2d", jacobian_2d)

It needs numpy only. The parts, by concern: ``tasks`` (what a task and a case are),
``catalog`` (every exercise module's ``TASKS``), ``running`` (calling the student's function
with a time limit), ``compare`` (answers, shapes, tolerances), ``formatting`` and
``feedback`` (the messages), ``checking`` (``check`` itself). The autograder
(``lecture_lib.course``, ``ik-grade``) runs the same checks, plus hidden ones.
"""

from .catalog import EXERCISES, TASKS, get_task
from .checking import check, check_case, evaluate, recording, score
from .feedback import CheckResult
from .tasks import Case, Named, Task

__all__ = ["EXERCISES", "TASKS", "Case", "CheckResult", "Named", "Task", "check", "check_case",
           "evaluate", "get_task", "recording", "score"]
