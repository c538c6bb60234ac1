"""The library's own answers, per exercise: removed from a grading kernel, and looked for in
the graded function's source.

``lecture_lib`` *is* the reference solution of every exercise (``planar_arm(l).jacobian``
is the answer to "write the 2-D Jacobian"). While a submission is graded, the kernel has
the library loaded, but the functions listed here for its exercise have had their code
replaced by a stub that raises :class:`RuntimeError` (:func:`remove_references`), before
any of the student's code runs: every reference to them (a saved alias, a bound method, a
dict of step rules, the library's own callers) reaches the stub, and the original code is
gone from the process. :func:`flagged_calls` reads the source of each graded function in
the grader's process and names the obvious uses, so feedback can say why points were lost.
"""

from __future__ import annotations

import ast
import sys
import types
from collections.abc import Iterable, Mapping
from typing import Any

#: Whole modules (and packages, with every loaded submodule) a kernel never needs.
ALWAYS = ("lecture_lib.grading", "lecture_lib.course.grade", "lecture_lib.course.release",
          "lecture_lib.course.slides", "lecture_lib.course.folders")

_CHAIN_JACOBIAN = ("lecture_lib.chain:Chain.jacobian", "lecture_lib.chain:Chain.jacobian_at",
                   "lecture_lib.chain:Chain.fk_and_jacobian",
                   "lecture_lib.chain:Chain.frame_and_jacobian",
                   "lecture_lib.chain:Chain._columns", "lecture_lib.chain:PlanarArm._columns",
                   "lecture_lib.chain:Chain.numerical_jacobian",
                   "lecture_lib.derivatives:numerical_jacobian",
                   "lecture_lib.derivatives:_jacobian_columns")

#: Exercise -> what its kernel loses: ``"module"`` (every function and method defined in
#: it, and in its submodules) or ``"module:Qualified.name"``.
REMOVED: Mapping[str, tuple[str, ...]] = {
    "01_finite_differences": ("lecture_lib.derivatives", "lecture_lib.analysis:path_derivatives",
                              "lecture_lib.chain:Chain.numerical_jacobian"),
    "02_scalar_descent": ("lecture_lib.descent",),
    "03_arm_2d": ("lecture_lib.chain", "lecture_lib.tree", "lecture_lib.ik", "lecture_lib.robots",
                  "lecture_lib.derivatives:numerical_jacobian",
                  "lecture_lib.analysis:ellipse_axes"),
    "04_ik_loop": ("lecture_lib.ik",),
    "05_jacobian_3d": ("lecture_lib.ik", "lecture_lib.tree",
                       "lecture_lib.transforms:transform_point",
                       "lecture_lib.transforms:transform_direction", *_CHAIN_JACOBIAN),
    "06_full_pose": ("lecture_lib.ik", "lecture_lib.tree", "lecture_lib.transforms:rotation_vector",
                     "lecture_lib.transforms:_rotation_vector_one",
                     "lecture_lib.chain:Chain.kinematics", "lecture_lib.chain:Chain.joint_axes",
                     # the forward-kinematics pass behind kinematics: its axes are the rows
                     "lecture_lib.chain:Chain._pass", "lecture_lib.chain:Chain._kinematics_one",
                     "lecture_lib.chain:Chain._kinematics_batch",
                     "lecture_lib.chain:PlanarArm._pass", *_CHAIN_JACOBIAN),
    "07_beyond_inverse": ("lecture_lib.ik",),
    "08_null_space": ("lecture_lib.ik", "lecture_lib.tree"),
}

#: Task -> names whose use in its function's source is the library's answer to it.
FLAGGED: Mapping[str, frozenset[str]] = {
    "forward_difference": frozenset({"derivative", "numerical_jacobian", "default_step"}),
    "central_difference": frozenset({"derivative", "numerical_jacobian", "default_step"}),
    "best_step": frozenset({"derivative", "finite_difference_error", "ErrorStudy",
                            "default_step"}),
    "descent_step": frozenset({"gradient_descent"}),
    "solve_descent": frozenset({"gradient_descent"}),
    "iterations_for": frozenset({"gradient_descent"}),
    "fk_2d": frozenset({"planar_arm", "end_effector", "kinematics", "joint_positions",
                        "end_frame", "PlanarArm", "Chain", "solve_ik"}),
    "jacobian_2d": frozenset({"planar_arm", "jacobian", "fk_and_jacobian", "frame_and_jacobian",
                              "jacobian_at", "numerical_jacobian", "PlanarArm", "Chain"}),
    "slowest_direction": frozenset({"planar_arm", "jacobian", "ellipse_axes",
                                    "manipulability_ellipse", "PlanarArm", "Chain"}),
    "ik_step": frozenset({"solve_ik", "solve_ik_batch", "step_inverse", "descend"}),
    "solve_ik_loop": frozenset({"solve_ik", "solve_ik_batch", "descend", "with_restarts"}),
    "reaches_goal": frozenset({"solve_ik", "solve_ik_batch", "descend", "with_restarts"}),
    "pivot_and_axis": frozenset({"transform_point", "transform_direction"}),
    "jacobian_3d": frozenset({"jacobian", "fk_and_jacobian", "frame_and_jacobian",
                              "jacobian_at", "numerical_jacobian"}),
    "singular_angle": frozenset({"jacobian", "fk_and_jacobian", "frame_and_jacobian",
                                 "jacobian_at", "numerical_jacobian"}),
    "orientation_rows": frozenset({"jacobian", "fk_and_jacobian", "frame_and_jacobian",
                                   "jacobian_at", "joint_axes", "kinematics", "_pass",
                                   "_kinematics_one", "_kinematics_batch"}),
    "orientation_error": frozenset({"rotation_vector", "_rotation_vector_one", "solve_ik",
                                    "solve_ik_batch"}),
    "transpose_step": frozenset({"step_transpose", "solve_ik", "solve_ik_batch"}),
    "dls_step": frozenset({"step_dls", "solve_ik", "solve_ik_batch"}),
    "dls_gain": frozenset({"step_dls", "solve_ik", "solve_ik_batch"}),
    "null_space_projector": frozenset({"nullspace_projector", "null_step", "solve_ik",
                                       "solve_ik_batch"}),
    "null_motion": frozenset({"nullspace_projector", "null_step", "solve_ik", "solve_ik_batch"}),
}

#: Names that load code around the kernel's copy of the library; a note for the instructor.
SUSPICIOUS = frozenset({"importlib", "spec_from_file_location", "__code__", "__import__",
                        "getsource", "ctypes", "sys.modules", "runpy", "exec", "eval",
                        "compile", "gc", "_getframe", "__globals__", "__closure__"})

UNAVAILABLE = ("{name} is not available while this exercise is graded: it is the library's "
               "own answer to the task. Write it yourself.")


def _stub(func: types.FunctionType, message: str) -> types.CodeType:
    """A code object that raises ``RuntimeError(message)``, with ``func``'s free variables."""
    free = func.__code__.co_freevars
    inner = "    def stub(*args, **kwargs):\n"
    if free:
        inner = f"    {' = '.join(free)} = None\n" + inner + f"        {', '.join(free)}\n"
    inner += f"        raise RuntimeError({message!r})\n"
    namespace: dict[str, Any] = {}
    exec(compile("def factory():\n" + inner + "    return stub\n", "<removed>", "exec"),
         namespace)
    code: types.CodeType = namespace["factory"]().__code__
    return code


def _remove_function(func: Any, name: str, done: set[int]) -> int:
    """Replace the code of ``func`` (and of what it wraps) by a stub; how many were replaced."""
    count = 0
    while isinstance(func, types.FunctionType) and id(func) not in done:
        done.add(id(func))
        func.__code__ = _stub(func, UNAVAILABLE.format(name=name))
        func.__defaults__ = func.__kwdefaults__ = None
        count += 1
        func = getattr(func, "__wrapped__", None)
    return count


def _functions_of(owner: Any) -> Iterable[tuple[str, Any]]:
    """Every function held by a class's namespace: methods, static/class methods, properties."""
    for attr, value in vars(owner).items():
        if isinstance(value, (staticmethod, classmethod)):
            value = value.__func__
        if isinstance(value, property):
            yield from ((attr, f) for f in (value.fget, value.fset, value.fdel) if f)
        else:
            yield attr, value


def _remove_module(prefix: str, done: set[int]) -> int:
    count = 0
    for modname, module in list(sys.modules.items()):
        if module is None or not (modname == prefix or modname.startswith(prefix + ".")):
            continue
        for attr, value in list(vars(module).items()):
            if getattr(value, "__module__", None) != modname:
                continue
            if isinstance(value, type):
                for method, func in _functions_of(value):
                    count += _remove_function(func, f"{value.__name__}.{method}", done)
            else:
                count += _remove_function(value, attr, done)
    return count


def remove_references(exercise: str) -> int:
    """Take the library's answers to ``exercise`` (and the grader's code) out of this process.

    Call it in the kernel after importing the library and before any student code.

    Returns
    -------
    int
        How many functions now raise ``RuntimeError`` when called.

    Raises
    ------
    KeyError
        If ``exercise`` is unknown, or a listed target is not loaded (a stale list).
    """
    done: set[int] = set()
    count = 0
    for target in (*ALWAYS, *REMOVED[exercise]):
        modname, _, qualname = target.partition(":")
        if not qualname:
            count += _remove_module(modname, done)
            continue
        owner: Any = sys.modules[modname]
        *path, last = qualname.split(".")
        for part in path:
            owner = getattr(owner, part)
        value = vars(owner)[last] if isinstance(owner, type) else getattr(owner, last)
        if isinstance(value, (staticmethod, classmethod)):
            value = value.__func__
        count += _remove_function(value, qualname, done)
    return count


def _defined(tree: ast.Module, name: str) -> ast.FunctionDef | None:
    """The last top-level ``def name`` in a cell."""
    found = None
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and node.name == name:
            found = node
    return found


def _used_names(node: ast.AST) -> set[str]:
    used = set()
    for sub in ast.walk(node):
        if isinstance(sub, ast.Attribute):
            used.add(sub.attr)
            if isinstance(sub.value, ast.Name):
                used.add(f"{sub.value.id}.{sub.attr}")
        elif isinstance(sub, ast.Name) and isinstance(sub.ctx, ast.Load):
            used.add(sub.id)
        elif isinstance(sub, (ast.Import, ast.ImportFrom)):
            used.update(alias.name.split(".")[0] for alias in sub.names)
            if isinstance(sub, ast.ImportFrom) and sub.module:
                used.add(sub.module.split(".")[0])
        elif isinstance(sub, ast.Constant) and isinstance(sub.value, str):
            used.add(sub.value)  # getattr(ll, "planar_arm")
    return used


def flagged_calls(task: str, cells: Iterable[str]) -> list[str]:
    """The library names that the last ``def task`` among ``cells`` uses to give the answer.

    Examples
    --------
    >>> flagged_calls("jacobian_2d", ["def jacobian_2d(phi, lengths):\\n"
    ...                               "    return ll.planar_arm(lengths).jacobian(phi)"])
    ['jacobian', 'planar_arm']
    >>> flagged_calls("jacobian_2d", ["def jacobian_2d(phi, lengths):\\n    return phi"])
    []
    """
    found: ast.FunctionDef | None = None
    for source in cells:
        try:
            tree = ast.parse(source)
        except (SyntaxError, ValueError):
            continue
        found = _defined(tree, task) or found
    if found is None:
        return []
    return sorted(FLAGGED.get(task, frozenset()) & _used_names(found))


def suspicious_names(cells: Iterable[str]) -> list[str]:
    """Names in the submission that load or inspect code behind the library's back."""
    used: set[str] = set()
    for source in cells:
        try:
            used |= _used_names(ast.parse(source))
        except (SyntaxError, ValueError):
            continue
    return sorted(SUSPICIOUS & used)
