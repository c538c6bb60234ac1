"""What a check is made of: a :class:`Task` (one function a student writes) and its
:class:`Case` objects (inputs, the library's answer, what typical mistakes return)."""

from __future__ import annotations

import zlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: A student's answer turned into numbers.
FloatArray = NDArray[np.float64]


class Named:
    """A callable with a readable formula, so feedback can say ``f(x) = sin(x)``.

    Examples
    --------
    >>> f = Named(lambda x: x**2, "x**2")
    >>> f(3.0), repr(f)
    (9.0, 'x**2')
    """

    def __init__(self, func: Callable[..., Any], text: str) -> None:
        self.func, self.text = func, text

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.func(*args, **kwargs)

    def __repr__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Case:
    """One input for a student's function and the library's answer.

    Attributes
    ----------
    label : str
        How feedback names the case, e.g. ``"fixed case 2"`` or ``"random case 4"``.
    inputs : dict
        Argument name -> value, passed positionally in this order.
    expected : array_like
        The library's answer.
    mistakes : dict
        Hint -> the value a typical mistake returns (compared like ``expected``).
    about : str
        What the case is (``"the lecture's example"``), shown with the inputs.
    shown : str
        How to print the inputs when ``repr`` of them would be unreadable (a chain).
    extra : dict
        Anything a task's own ``compare`` needs (e.g. what one wrong step gives).
    """

    label: str
    inputs: dict[str, Any]
    expected: Any
    mistakes: dict[str, Any] = field(default_factory=dict)
    about: str = ""
    shown: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


#: ``make_cases(rng, hidden) -> list[Case]``.
MakeCases = Callable[[np.random.Generator, bool], list[Case]]
#: ``compare(got_array, case) -> str | None``.
Compare = Callable[[FloatArray, Case], "str | None"]
#: ``accept(got_array, case) -> str | None``: ``None`` if the answer is right, else what is
#: off (lines that name the largest error and the tolerance).
Accept = Callable[[FloatArray, Case], "str | None"]


@dataclass(frozen=True)
class Task:
    """One function a student writes, with its cases, weight and timeout.

    Attributes
    ----------
    name : str
        The function's name, also the task's name in ``check(name, func)``.
    exercise : str
        The exercise it belongs to, e.g. ``"03_arm_2d"``.
    title : str
        One line: what the function computes.
    weight : float
        Points for the task in the autograder.
    timeout : float
        Seconds allowed for all cases of one check together.
    make_cases : callable
        ``make_cases(rng, hidden) -> list[Case]``; hidden checks draw more random cases.
    rtol, atol : float
        Tolerances for ``np.allclose(got, expected)``.
    hint : str
        Said when a value is wrong and matches no known mistake.
    compare : callable, optional
        ``compare(got_array, case) -> str | None``: a task-specific message for a wrong
        answer (e.g. an off-by-one in a loop), tried before the known mistakes.
    returns : str
        The contract's return type, for messages (``"an ndarray of shape (2,)"``).
    accept : callable, optional
        ``accept(got_array, case) -> str | None``, for an answer that is right within a
        range rather than equal to ``expected`` (a measured step, a direction of either
        sign): ``None`` if it is right, else the lines that say what is off, with the
        largest error and the tolerance. Without it, ``np.allclose`` with ``rtol`` and
        ``atol`` decides.
    error_hints : mapping
        Exception name -> the hint when the function raises it (``"LinAlgError"``).
    """

    name: str
    exercise: str
    title: str
    weight: float
    timeout: float
    make_cases: MakeCases
    rtol: float = 1e-7
    atol: float = 1e-9
    hint: str = ""
    compare: Compare | None = None
    returns: str = "an ndarray"
    accept: Accept | None = None
    error_hints: Mapping[str, str] = field(default_factory=dict)


def default_seed(name: str) -> int:
    """A fixed seed per task, so visible random cases are the same on every run.

    Examples
    --------
    >>> default_seed("fk_2d") == default_seed("fk_2d")
    True
    """
    return zlib.crc32(name.encode()) % 100_000


def case_seed(task: Task, hidden: bool = False, seed: int | None = None) -> int:
    """The seed of a check's random cases: ``seed``, else fixed per task and case set."""
    return default_seed(task.name) + (1 if hidden else 0) if seed is None else int(seed)


def make_cases(task: Task, hidden: bool = False, seed: int | None = None) -> list[Case]:
    """The cases of one check of ``task``, drawn from :func:`case_seed`."""
    return task.make_cases(np.random.default_rng(case_seed(task, hidden, seed)), hidden)


def case_label(i: int, n_fixed: int) -> str:
    """How feedback names case ``i`` (from 0) of a list whose first ``n_fixed`` are fixed.

    Examples
    --------
    >>> case_label(0, 3), case_label(3, 3)
    ('fixed case 1', 'random case 1')
    """
    return f"fixed case {i + 1}" if i < n_fixed else f"random case {i - n_fixed + 1}"
