"""Exercise 01_finite_differences: the lecture's forward difference and the central one."""

from __future__ import annotations

import numpy as np

from ..derivatives import derivative
from .tasks import Case, Named, Task, case_label

EXERCISE = "01_finite_differences"

FUNCTIONS = (
    Named(lambda x: x**2, "x**2"),
    Named(np.sin, "sin(x)"),
    Named(np.exp, "exp(x)"),
    Named(lambda x: x**3 - 2.0 * x, "x**3 - 2*x"),
    Named(lambda x: np.cos(3.0 * x), "cos(3*x)"),
)


def _inputs(rng: np.random.Generator, hidden: bool) -> list[tuple[Named, float, float, str]]:
    """(f, x, h, about) for the fixed cases, then seeded random ones."""
    fixed = [
        (FUNCTIONS[0], 3.0, 0.1, "the lecture's example, f(x) = x**2 at x = 3"),
        (FUNCTIONS[1], 1.0, 1e-3, ""),
        (FUNCTIONS[2], 0.5, 1e-2, ""),
    ]
    for _ in range(12 if hidden else 5):
        f = FUNCTIONS[int(rng.integers(len(FUNCTIONS)))]
        fixed.append((f, float(np.round(rng.uniform(-2.0, 2.0), 3)),
                      float(10.0 ** np.round(rng.uniform(-4.0, -1.0), 1)), ""))
    return fixed


def forward_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (f, x, h, about) in enumerate(_inputs(rng, hidden)):
        fx, fxh = f(x), f(x + h)
        mistakes = {
            "that is the central difference (f(x + h) - f(x - h)) / 2h; the forward one is "
            "(f(x + h) - f(x)) / h.": derivative(f, x, h=h, method="central"),
            "that is the backward difference (f(x) - f(x - h)) / h; the forward one steps "
            "to x + h.": derivative(f, x, h=h, method="backward"),
            "you forgot to divide by h: the slope is Δf / Δx.": fxh - fx,
            "wrong sign: it is f(x + h) - f(x), the value at x + h first.": (fx - fxh) / h,
            "divide by h, not 2h: only the central difference spans 2h.": (fxh - fx) / (2 * h),
            "Python reads `/ 2 * h` as `(... / 2) * h`: write `/ h`.": (fxh - fx) / 2 * h,
        }
        cases.append(Case(case_label(i, 3), {"f": f, "x": x, "h": h},
                          derivative(f, x, h=h, method="forward"), mistakes, about))
    return cases


def central_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (f, x, h, about) in enumerate(_inputs(rng, hidden)):
        fxh, fxmh = f(x + h), f(x - h)
        mistakes = {
            "you divided by h: the central difference spans from x - h to x + h, so divide "
            "by 2h.": (fxh - fxmh) / h,
            "Python reads `/ 2 * h` as `(... / 2) * h`: write `/ (2 * h)`.": (fxh - fxmh) / 2 * h,
            "that is the forward difference (f(x + h) - f(x)) / h; the central one is "
            "(f(x + h) - f(x - h)) / 2h.": derivative(f, x, h=h, method="forward"),
            "that is the backward difference (f(x) - f(x - h)) / h; the central one uses "
            "both neighbours.": derivative(f, x, h=h, method="backward"),
            "wrong sign: it is f(x + h) - f(x - h), the value at x + h first.":
                (fxmh - fxh) / (2 * h),
        }
        cases.append(Case(case_label(i, 3), {"f": f, "x": x, "h": h},
                          derivative(f, x, h=h, method="central"), mistakes, about))
    return cases


FORWARD = Task(
    name="forward_difference", exercise=EXERCISE,
    title="the forward difference (f(x + h) - f(x)) / h",
    weight=1.0, timeout=2.0, make_cases=forward_cases, rtol=1e-7, atol=1e-9,
    hint="the forward difference is (f(x + h) - f(x)) / h: evaluate f twice, subtract, "
         "divide by h.",
    returns="a float")

CENTRAL = Task(
    name="central_difference", exercise=EXERCISE,
    title="the central difference (f(x + h) - f(x - h)) / 2h",
    weight=1.0, timeout=2.0, make_cases=central_cases, rtol=1e-7, atol=1e-9,
    hint="the central difference is (f(x + h) - f(x - h)) / (2 h).",
    returns="a float")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (FORWARD, CENTRAL)
