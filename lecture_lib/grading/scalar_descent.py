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
        "wrong sign: your step moves f away from the goal; the gap to close runs from the "
        "value f(x) to g.": x + beta * (fx - goal) / s,
        "you left out β: the lecture takes only the fraction β of the tangent's full step, "
        "to be safe (notebook 03, 'Taking Safer Steps').": x + (goal - fx) / s,
        "multiply by (df/dx)⁻¹ = 1 / f'(x): divide by the slope, do not multiply.":
            x + beta * (goal - fx) * s,
        "that step aims at f(x) = 0; the lecture's step aims at the goal g: the gap to "
        "close is the one between f(x) and g.": x + beta * (-fx) / s,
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
    hint="the step goes to where the tangent line at x reaches the goal g, shortened by β "
         "for safety (notebook 03, 'Solving f(x)=g' and 'Taking Safer Steps'). Check that it "
         "moves f toward g, and that you return the new x, not the step.",
    returns="a float")

LOOP = Task(
    name="solve_descent", exercise=EXERCISE,
    title="the lecture's loop toward f(x) = g, with β and a stopping rule",
    weight=2.0, timeout=5.0, make_cases=loop_cases, rtol=1e-8, atol=1e-10,
    hint="follow the lecture's loop (notebook 03, 'Gradient Descent Algorithm' and 'Stopping "
         "the Descent'): before each step, test whether f(x) is within tol of g; take the "
         "step of task 1 from the current x; keep every x, the start first; stop after "
         "max_iter steps at the latest.",
    compare=_loop_compare, returns="an ndarray of every x_i, starting with x0")



# --- task 3: how many steps each β takes ----------------------------------------------------

#: (A Named's text is how a grading kernel rebuilds the function: numpy's names need np.)
CUBE_ROOT = (Named(np.cbrt, "np.cbrt(x)"), Named(lambda x: 1.0 / (3.0 * np.cbrt(x) ** 2),
                                                 "1 / (3 * np.cbrt(x)**2)"))
LECTURE_CUBIC = (Named(lambda x: x**3 - 2 * x + 2, "x**3 - 2*x + 2"),
                 Named(lambda x: 3 * x**2 - 2, "3*x**2 - 2"))


def _steps_taken(f: Scalar, dfdx: Scalar, x0: float, goal: float, beta: float, tol: float,
                 max_iter: int) -> int | None:
    """How many steps the lecture's plain loop takes (``max_iter`` if it never gets within
    ``tol``), from the library's loop; ``None`` if that loop stops another way (a zero or
    non-finite slope), where a plain loop would not."""
    r = gradient_descent(f, x0, goal=goal, dfdx=dfdx, beta=beta, tol=tol, max_iter=max_iter,
                         patience=max_iter + 1)  # no "stalled": the plain loop goes on
    return r.iterations if r.status in ("converged", "max_iter") else None


def _steady_counts(f: Scalar, dfdx: Scalar, x0: float, goal: float, betas: list[float],
                   tol: float, max_iter: int) -> list[int] | None:
    """The counts per β, or ``None`` unless they stay the same for a tol a millionth
    smaller or larger (so no last bit of a float decides them)."""
    runs = [[_steps_taken(f, dfdx, x0, goal, b, t, max_iter) for b in betas]
            for t in (tol, tol * (1 - 1e-6), tol * (1 + 1e-6))]
    if any(n is None for n in runs[0]) or runs[1] != runs[0] or runs[2] != runs[0]:
        return None
    return [int(n) for n in runs[0] if n is not None]


def count_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    draws: list[tuple[Named, Named, float, float, list[float], float, int, str]] = [
        (*SQUARE, 1.0, 2.0, [1.0, 0.5, 0.25], 1e-10, 100, "x**2 = 2 from x0 = 1"),
        (*CUBE_ROOT, 1.0, 0.0, [1 / 3, 0.5, 1.0], 1e-6, 100,
         "the cube root: a full step doubles the distance"),
        (*LECTURE_CUBIC, 0.0, 0.0, [1.0, 0.5], 1e-10, 100,
         "the lecture notebook's cubic from x0 = 0"),
        (*EXP, 0.0, 3.0, [1.0, 0.8, 0.2], 1e-10, 30, "max_iter = 30 stops the smallest β")]
    n_fixed = len(draws)
    while len(draws) < n_fixed + (10 if hidden else 4):
        f, dfdx = _random_cubic(rng)
        betas = sorted({1.0, _draw(rng, 0.5, 0.95, 2), _draw(rng, 0.2, 0.5, 2)}, reverse=True)
        draws.append((f, dfdx, _draw(rng, -2, 2, 3), _draw(rng, -3, 3, 3), betas, 1e-10,
                      int(rng.choice([25, 100])), ""))
    cases: list[Case] = []
    for i, (f, dfdx, x0, goal, betas, tol, max_iter, about) in enumerate(draws):
        counts = _steady_counts(f, dfdx, x0, goal, betas, tol, max_iter)
        if counts is None:  # not a fixed case: each is steady
            continue
        expected = np.array(counts, dtype=float)
        capped = expected == max_iter
        mistakes = {
            "you counted the entries of the history, x0 included: the start value is not a "
            "step, so a loop that stops at once took 0 steps.": expected + 1,
            "a β whose loop never gets within tol does not take 0 steps: it takes all "
            "max_iter of them.": np.where(capped, 0.0, expected),
            "each β needs its own run of the loop: your counts are all those of the first "
            "β.": np.full_like(expected, expected[0]),
        }
        cases.append(Case(
            case_label(i, n_fixed) if i < n_fixed else f"random case {len(cases) - n_fixed + 1}",
            {"f": f, "dfdx": dfdx, "x0": x0, "goal": goal, "betas": betas, "tol": tol,
             "max_iter": max_iter}, expected, mistakes, about))
    return cases


def _count_compare(got: FloatArray, case: Case) -> str | None:
    if got.shape == (len(case.inputs["betas"]), 1) or got.ndim == 2:
        return "return one count per β, a flat array, not the histories themselves."
    if got.shape == np.shape(case.expected) and np.any(got != np.round(got)):
        return "a count of steps is a whole number: how many times the loop stepped."
    return None


COUNTS = Task(
    name="iterations_for", exercise=EXERCISE,
    title="how many steps your loop takes for each β",
    weight=1.0, timeout=5.0, make_cases=count_cases, rtol=0.0, atol=1e-9,
    hint="run your solve_descent once per β and count its steps: one fewer than the "
         "entries of its history.",
    compare=_count_compare, returns="an ndarray of one count per β")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (STEP, LOOP, COUNTS)
