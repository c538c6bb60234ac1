"""Which tasks exist: every exercise's module lists its tasks, and this collects them."""

from __future__ import annotations

from collections.abc import Mapping

from . import (
    arm_2d,
    beyond_inverse,
    finite_differences,
    full_pose,
    ik_loop,
    jacobian_3d,
    null_space,
    scalar_descent,
)
from .tasks import Task

#: Exercise id -> its tasks, in the order the notebook asks for them.
EXERCISES: Mapping[str, tuple[Task, ...]] = {
    module.EXERCISE: module.TASKS
    for module in (finite_differences, scalar_descent, arm_2d, ik_loop, jacobian_3d,
                   full_pose, beyond_inverse, null_space)
}


def _by_name(exercises: Mapping[str, tuple[Task, ...]]) -> dict[str, Task]:
    tasks: dict[str, Task] = {}
    for exercise, listed in exercises.items():
        for task in listed:
            if task.exercise != exercise:
                raise ValueError(f"task {task.name!r} is listed under {exercise!r}, "
                                 f"but belongs to {task.exercise!r}")
            if task.name in tasks:
                raise ValueError(f"task {task.name!r} is listed twice")
            tasks[task.name] = task
    return tasks


#: Task name -> task, over every exercise.
TASKS: Mapping[str, Task] = _by_name(EXERCISES)


def get_task(name: str) -> Task:
    """The :class:`Task` called ``name``, or a KeyError listing the known ones."""
    try:
        return TASKS[name]
    except KeyError:
        known = ", ".join(sorted(TASKS))
        raise KeyError(f"no task called {name!r}; the tasks are: {known}") from None
