"""Exercise 01_finite_differences: the lecture's forward difference and the central one,
and the step h at which each is most accurate, measured."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from ..derivatives import derivative, finite_difference_error
from .tasks import Case, FloatArray, Named, Task, case_label

EXERCISE = "01_finite_differences"
EPS = float(np.finfo(float).eps)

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
            "that is the central difference, which looks both ways; the forward one looks "
            "only ahead, from x itself to x + h.": derivative(f, x, h=h, method="central"),
            "that is the backward difference, which looks back to x - h; the forward one "
            "looks ahead, to x + h.": derivative(f, x, h=h, method="backward"),
            "you forgot to divide by h: the slope is Δf / Δx.": fxh - fx,
            "wrong sign: your slope points the other way; the rise is measured in the "
            "direction of the step, from x to x + h.": (fx - fxh) / h,
            "divide by h, not 2h: only the central difference spans 2h.": (fxh - fx) / (2 * h),
            "Python reads `/ 2 * h` as `(... / 2) * h`, which multiplies by h; and the "
            "forward difference's run is h alone, not 2h.": (fxh - fx) / 2 * h,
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
            "Python reads `/ 2 * h` as `(... / 2) * h`: it divides by 2, then multiplies by "
            "h. The whole width 2h is the run, so all of it must divide.": (fxh - fxmh) / 2 * h,
            "that is the forward difference, which looks only ahead of x; the central one "
            "looks both ways, from x - h to x + h.": derivative(f, x, h=h, method="forward"),
            "that is the backward difference, which looks only back from x; the central one "
            "uses both neighbours, x - h and x + h.": derivative(f, x, h=h, method="backward"),
            "wrong sign: your slope points the other way; the rise is measured in the "
            "direction of increasing x, from x - h to x + h.": (fxmh - fxh) / (2 * h),
        }
        cases.append(Case(case_label(i, 3), {"f": f, "x": x, "h": h},
                          derivative(f, x, h=h, method="central"), mistakes, about))
    return cases


FORWARD = Task(
    name="forward_difference", exercise=EXERCISE,
    title="the forward difference (f(x + h) - f(x)) / h",
    weight=1.0, timeout=2.0, make_cases=forward_cases, rtol=1e-7, atol=1e-9,
    hint="the forward difference is the slope of the secant from x to one step h ahead: the "
         "rise of f over that step, divided by its run. Compare yours with the lecture's "
         "quotient term by term (notebook 02, 'Approximate Derivative').",
    returns="a float")

CENTRAL = Task(
    name="central_difference", exercise=EXERCISE,
    title="the central difference (f(x + h) - f(x - h)) / 2h",
    weight=1.0, timeout=2.0, make_cases=central_cases, rtol=1e-7, atol=1e-9,
    hint="the central difference is the slope of the secant through the points one step h "
         "behind and one step h ahead of x: its run is the whole width between them "
         "(notebook 02, 'Three difference quotients').",
    returns="a float")



# --- task 3: the best step h, measured ------------------------------------------------------

#: The steps the library measures: 301 from 1e-15 to 1, 20 per decade.
STEPS = np.logspace(-15.0, 0.0, 301)
#: The error is smoothed over a decade of steps (21 of them) before its bottom is taken:
#: round-off makes it jump by a factor of ten from one step to the next.
_WINDOW = 21
#: A step is good when its error, or the smoothed error around it, is at most this many
#: times the bottom of the smoothed V.
GOOD = 30.0


def _v_shape(f: Named, x: float, exact: float, kind: str) -> FloatArray:
    """log10 of the error of the ``kind`` difference over :data:`STEPS`, smoothed: the
    median over a decade of steps around each (an exact 0 counts as 1e-17)."""
    errors = finite_difference_error(f, x, exact, hs=STEPS, method=kind).errors
    logs = np.log10(np.maximum(errors, 1e-17))
    half = _WINDOW // 2
    smooth: FloatArray = np.median(sliding_window_view(np.pad(logs, half, mode="edge"),
                                                       _WINDOW), axis=1)
    return smooth


def _smoothed(curve: FloatArray, h: float) -> float:
    """The smoothed log10 error at step ``h`` (the end values outside 1e-15 to 1)."""
    return float(np.interp(np.log10(h), np.log10(STEPS), curve))


def _band(curve: FloatArray) -> tuple[float, float]:
    """The good steps: the run of steps around the bottom within :data:`GOOD` of it."""
    good = curve <= curve.min() + np.log10(GOOD)
    lo = hi = int(np.argmin(curve))
    while lo > 0 and good[lo - 1]:
        lo -= 1
    while hi < len(curve) - 1 and good[hi + 1]:
        hi += 1
    return float(STEPS[lo]), float(STEPS[hi])


def _error_at(f: Named, x: float, exact: float, kind: str, h: float) -> float:
    return abs(derivative(f, x, h=h, method=kind) - exact)


def _step_check(h: float, err: float, case: Case, kind: str) -> str | None:
    """What is off with (h, err) as the ``kind`` difference's best step, or ``None``."""
    f, x, exact = case.inputs["f"], case.inputs["x"], case.inputs["exact"]
    if not h > 0:
        return f"h = {h:.3g} is not a step: it must be > 0."
    curve = case.extra["curves"][kind]
    floor = 10.0 ** float(curve.min())
    actual = _error_at(f, x, exact, kind, h)
    near = 10.0 ** _smoothed(curve, h)  # round-off makes `actual` jump: a lucky h is fine
    if min(near, actual) > GOOD * floor:
        lo, hi = _band(curve)
        return (f"the error of the {kind} difference at h = {h:.3g} is {actual:.2g} (about "
                f"{near:.2g} nearby), {min(near, actual) / floor:.3g} times the bottom of its "
                f"V ({floor:.2g}); the tolerance is {GOOD:g} times, so good steps run from "
                f"{lo:.1g} to {hi:.1g}.")
    slack = 0.5 * actual + 8 * EPS * max(1.0, abs(exact))
    if abs(err - actual) > slack:
        return (f"you report the error {err:.3g}, but |D(h) - exact| of the {kind} "
                f"difference at your h = {h:.3g} is {actual:.3g} (tolerance: within 50 %).")
    return None


def _step_accept(got: FloatArray, case: Case) -> str | None:
    h, err = (float(v) for v in got)
    off = _step_check(h, err, case, case.inputs["kind"])
    if off is None:
        return None
    best, floor = case.expected
    lo, hi = _band(case.extra["curves"][case.inputs["kind"]])
    return (f"expected: a step h from {lo:.1g} to {hi:.1g} (the best measured: {best:.2g}, "
            f"error about {floor:.2g}) and the error your difference gives there\n"
            f"got:      h = {h:.3g}, error = {err:.3g}\n{off}")


def _step_compare(got: FloatArray, case: Case) -> str | None:
    """Name the mistake behind a wrong (h, error)."""
    kind = case.inputs["kind"]
    other = "central" if kind == "forward" else "forward"
    if got.shape != (2,):
        return "return two numbers, (h, error): the step you found and the error it gives."
    h, err = (float(v) for v in got)
    if _step_check(err, h, case, kind) is None:
        return "return (h, error) in this order: the step first, then its error."
    if err < 0:
        return "the error is a size, |D(h) - exact|: it is never negative."
    if h > 0 and _step_check(h, err, case, other) is None:
        return (f"those are the {other} difference's best step and error: for kind = "
                f"{kind!r} measure your {kind}_difference, whose V has its bottom elsewhere.")
    if not h > 0:
        return None
    curve = case.extra["curves"][kind]
    lo, hi = _band(curve)
    if h < lo:
        return ("smaller is not better: below the bottom of the V, round-off (about ε/h, "
                "ε ≈ 2.2e-16) grows as h shrinks. The best h balances it against the "
                "truncation error.")
    if h > hi:
        return ("at this h the truncation error (∝ h forward, ∝ h² central) still "
                "dominates: try smaller steps, down to where round-off takes over.")
    actual = _error_at(case.inputs["f"], case.inputs["x"], case.inputs["exact"], kind, h)
    if abs(err - actual / max(abs(case.inputs["exact"]), 1e-300)) <= 0.5 * err:
        return "report the error itself, |D(h) - exact|, not divided by |exact|."
    return ("the error you report is not what your difference gives at your h: return "
            "|D(h) - exact| measured at the h you return.")


def _step_draws(rng: np.random.Generator, hidden: bool) -> list[tuple[Named, float, str, str]]:
    fixed = [(FUNCTIONS[1], 1.0, "forward", "sin at x = 1, as in the lecture notebook"),
             (FUNCTIONS[1], 1.0, "central", "the same, central"),
             (FUNCTIONS[0], 3.0, "forward", "the lecture's f(x) = x**2 at x = 3"),
             (FUNCTIONS[2], 0.5, "central", "")]
    n = len(fixed) + (12 if hidden else 4)
    while len(fixed) < n:
        kind = ("forward", "central")[len(fixed) % 2]
        f = FUNCTIONS[int(rng.integers(len(FUNCTIONS)))]
        x = float(np.round(rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 2.0), 2))
        if kind == "central" and f is FUNCTIONS[0]:
            continue  # the central difference of x**2 is exact: no V at all
        if _clear_v(f, x, kind):
            fixed.append((f, x, kind, ""))
    return fixed


#: f' of each function above, by its formula.
SLOPES: dict[str, Callable[[float], float]] = {
    "x**2": lambda x: 2 * x, "sin(x)": np.cos, "exp(x)": np.exp,
    "x**3 - 2*x": lambda x: 3 * x**2 - 2, "cos(3*x)": lambda x: -3 * np.sin(3 * x)}


def _exact(f: Named, x: float) -> float:
    """f'(x) of the functions above, exactly."""
    return float(SLOPES[f.text](x))


def _clear_v(f: Named, x: float, kind: str) -> bool:
    """Whether the V of this draw is clear: its bottom well above 0, a scan of the decades
    1e-1 ... 1e-15 lands in it with room to spare, and the other difference's rule of thumb
    (√ε for forward, ∛ε for central) is far outside it."""
    exact = _exact(f, x)
    curve = _v_shape(f, x, exact, kind)
    floor = float(curve.min())
    if floor < -14.5:
        return False
    decades = 10.0 ** -np.arange(1.0, 16.0)
    errors = [_error_at(f, x, exact, kind, h) for h in decades]
    scanned = float(decades[int(np.argmin(errors))])
    other_rule = (np.cbrt(EPS) if kind == "forward" else np.sqrt(EPS)) * max(1.0, abs(x))
    room = np.log10(GOOD)
    return bool(_smoothed(curve, scanned) - floor <= room - 0.2
                and _smoothed(curve, other_rule) - floor >= room + 0.3)


def step_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (f, x, kind, about) in enumerate(_step_draws(rng, hidden)):
        exact = _exact(f, x)
        curves = {k: _v_shape(f, x, exact, k) for k in ("forward", "central")}
        curve = curves[kind]
        best = float(STEPS[int(np.argmin(curve))])
        cases.append(Case(case_label(i, 4), {"f": f, "x": x, "exact": exact, "kind": kind},
                          np.array([best, 10.0 ** float(curve.min())]), {}, about,
                          extra={"curves": curves}))
    return cases


BEST_STEP = Task(
    name="best_step", exercise=EXERCISE,
    title="the step h with the smallest error of your own difference, and that error",
    weight=1.0, timeout=5.0, make_cases=step_cases,
    hint="try many steps h, from large to very small, measure |D(h) - exact| for each with "
         "your own difference, and keep the h where it is smallest.",
    compare=_step_compare, accept=_step_accept, returns="(h, error), two floats")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (FORWARD, CENTRAL, BEST_STEP)
