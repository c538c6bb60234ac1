"""Exercise 02_scalar_descent: one step toward f(x) = g, then the whole loop."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..descent import gradient_descent
from .compare import history_hint
from .tasks import Case, FloatArray, Named, Task, case_label

EXERCISE = "02_scalar_descent"


def _cubic(a: float, b: float) -> tuple[Named, Named]:
    return (Named(lambda x: a * x**3 + b * x, f"{a:g}*x**3 + {b:g}*x"),
            Named(lambda x: 3 * a * x**2 + b, f"{3 * a:g}*x**2 + {b:g}"))


def _draw(rng: np.random.Generator, lo: float, hi: float, digits: int) -> float:
    return round(float(rng.uniform(lo, hi)), digits)


def _random_cubic(rng: np.random.Generator) -> tuple[Named, Named]:
    """a x³ + b x with a, b > 0: increasing, so its slope is never 0."""
    return _cubic(_draw(rng, 0.2, 1.0, 2), _draw(rng, 0.5, 2.0, 2))


SQUARE = (Named(lambda x: x**2, "x**2"), Named(lambda x: 2 * x, "2*x"))
COSINE = (Named(np.cos, "cos(x)"), Named(lambda x: -np.sin(x), "-sin(x)"))
EXP = (Named(np.exp, "exp(x)"), Named(np.exp, "exp(x)"))


Scalar = Callable[[float], Any]


def _step(f: Scalar, dfdx: Scalar, x: float, goal: float, beta: float) -> float:
    """The library's one step: gradient_descent with max_iter = 1."""
    r = gradient_descent(f, x, goal=goal, dfdx=dfdx, beta=beta, tol=1e-300, max_iter=1)
    return float(r.xs[1])


def _step_mistakes(f: Scalar, dfdx: Scalar, x: float, goal: float,
                   beta: float) -> dict[str, Any]:
    """Hint -> the new x that a typical wrong step gives."""
    s, fx = dfdx(x), f(x)
    return {
        "wrong sign: step by (g - f(x)), the goal minus the value, so f moves toward g.":
            x + beta * (fx - goal) / s,
        "you left out β: Δx = β (g - f(x)) / f'(x).": x + (goal - fx) / s,
        "multiply by (df/dx)⁻¹ = 1 / f'(x): divide by the slope, do not multiply.":
            x + beta * (goal - fx) * s,
        "that step aims at f(x) = 0; the lecture's step aims at g: use (g - f(x)).":
            x + beta * (-fx) / s,
    }


def step_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    fixed: list[tuple[Named, Named, float, float, float, str]] = [
        (*SQUARE, 1.0, 2.0, 1.0, "x**2 = 2 from x = 1, β = 1"),
        (*SQUARE, 1.0, 2.0, 0.5, "the same with β = 0.5"),
        (*COSINE, 0.3, 0.5, 0.8, ""),
        (*EXP, 0.0, 3.0, 0.25, "")]
    for _ in range(12 if hidden else 4):
        f, dfdx = _random_cubic(rng)
        fixed.append((f, dfdx, _draw(rng, -2, 2, 3), _draw(rng, -3, 3, 3), _draw(rng, 0.2, 0.9, 2),
                      ""))
    cases: list[Case] = []
    for i, (f, dfdx, x, goal, beta, about) in enumerate(fixed):
        mistakes = _step_mistakes(f, dfdx, x, goal, beta)
        mistakes["you returned the step Δx; return the new value x + Δx."] = \
            beta * (goal - f(x)) / dfdx(x)
        label = case_label(i, 4)
        cases.append(Case(label, {"f": f, "dfdx": dfdx, "x": x, "goal": goal, "beta": beta},
                          _step(f, dfdx, x, goal, beta), mistakes, about))
    return cases


def loop_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    fixed: list[tuple[Named, Named, float, float, float, float, int, str]] = [
        (*SQUARE, 1.0, 2.0, 1.0, 1e-10, 100, "x**2 = 2 from x0 = 1, β = 1"),
        (*SQUARE, 1.0, 2.0, 0.5, 1e-10, 100, "the same with β = 0.5"),
        (*COSINE, 0.3, 0.5, 1.0, 1e-10, 100, ""),
        (*_cubic(1.0, 1.0), 2.0, 1.0, 0.1, 1e-10, 5, "max_iter = 5 stops it first")]
    n_fixed = len(fixed)
    while len(fixed) < n_fixed + (12 if hidden else 4):
        f, dfdx = _random_cubic(rng)
        max_iter = int(rng.choice([6, 100]))
        fixed.append((f, dfdx, _draw(rng, -2, 2, 3), _draw(rng, -3, 3, 3), _draw(rng, 0.3, 1.0, 2),
                      1e-10, max_iter, ""))
    cases: list[Case] = []
    for i, (f, dfdx, x0, goal, beta, tol, max_iter, about) in enumerate(fixed):
        r = gradient_descent(f, x0, goal=goal, dfdx=dfdx, beta=beta, tol=tol, max_iter=max_iter)
        if r.status == "stalled":  # not the lecture's plain loop any more: skip such draws
            continue
        label = case_label(i, n_fixed)
        cases.append(Case(
            label,
            {"f": f, "dfdx": dfdx, "x0": x0, "goal": goal, "beta": beta, "tol": tol,
             "max_iter": max_iter},
            r.xs, {}, about,
            extra={"step_mistakes": _step_mistakes(f, dfdx, x0, goal, beta)}))
    return cases


def _loop_compare(got: FloatArray, case: Case) -> str | None:
    return history_hint(got, case, LOOP, "|g - f(x)|")


STEP = Task(
    name="descent_step", exercise=EXERCISE,
    title="one step x + β (g - f(x)) / f'(x)",
    weight=1.0, timeout=2.0, make_cases=step_cases, rtol=1e-9, atol=1e-12,
    hint="the step is x + β (g - f(x)) / f'(x), with f'(x) = dfdx(x).",
    returns="a float")

LOOP = Task(
    name="solve_descent", exercise=EXERCISE,
    title="the lecture's loop toward f(x) = g, with β and a stopping rule",
    weight=2.0, timeout=5.0, make_cases=loop_cases, rtol=1e-8, atol=1e-10,
    hint="each pass: test |g - f(x)| <= tol, then step x += β (g - f(x)) / f'(x) and append x.",
    compare=_loop_compare, returns="an ndarray of every x_i, starting with x0")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (STEP, LOOP)
