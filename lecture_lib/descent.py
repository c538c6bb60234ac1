"""The lecture's scalar "gradient descent" toward f(x) = g.

Each step moves to where the tangent line reaches the goal, scaled by β:

.. math:: x_{i+1} = x_i + \\beta \\, (g - f(x_i)) \\left(\\frac{df}{dx}(x_i)\\right)^{-1}

With β = 1 this is Newton's method for the root of f(x) - g.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ._validation import (
    FloatArray,
    as_float,
    check_beta,
    check_callable,
    check_max_iter,
    check_tol,
    function_values,
)
from .derivatives import derivative

STATUSES = ("converged", "max_iter", "stalled")


@dataclass(frozen=True, repr=False)
class DescentResult:
    """What :func:`gradient_descent` found, with its whole history.

    Attributes
    ----------
    x : float
        The best x found (smallest ``|g - f(x)|``); never worse than ``x0``.
    converged : bool
        ``|g - f(x)| <= tol``.
    status : {"converged", "max_iter", "stalled"}
        ``stalled`` (the lecture's "stuck"): the slope vanished, the step left the finite
        numbers, or no step improved the error for ``patience`` iterations.
    iterations : int
        Steps taken, ``len(xs) - 1``.
    xs, fs : ndarray, shape (iterations + 1,)
        Every x_i and f(x_i), starting with ``x0``.
    slopes : ndarray, shape (iterations,)
        The slope s_i used for each step (for drawing the tangent lines).
    goal : float
    """

    x: float
    converged: bool
    status: str
    iterations: int
    xs: FloatArray
    fs: FloatArray
    slopes: FloatArray
    goal: float

    @property
    def error(self) -> float:
        """``|g - f(x)|`` at the returned x."""
        return float(np.min(np.abs(self.goal - self.fs)))

    def __repr__(self) -> str:
        return (
            f"DescentResult(status={self.status!r}, x={self.x:.12g}, "
            f"error={self.error:.3g}, iterations={self.iterations})"
        )


def gradient_descent(
    f: Callable[[float], float],
    x0: float,
    goal: float = 0.0,
    dfdx: Callable[[float], float] | None = None,
    beta: float = 1.0,
    tol: float = 1e-10,
    max_iter: int = 100,
    *,
    patience: int = 10,
) -> DescentResult:
    """Step from ``x0`` toward a solution of f(x) = g, the lecture's loop exactly.

    Parameters
    ----------
    f : callable
        Scalar function ``f(x) -> float``.
    x0 : float
        Starting value.
    goal : float
        The target value g (the lecture first solves f(x) = 0, then f(x) = g).
    dfdx : callable, optional
        The exact derivative. ``None``: a central finite difference (:func:`derivative`).
    beta : float
        Step scale, 0 < β <= 1: "taking safer steps".
    tol : float
        Stop when ``|g - f(x_i)| <= tol``, "close enough".
    max_iter : int
        At most this many steps.
    patience : int
        Give up as ``"stalled"`` after this many steps in a row that did not beat the best error.

    Returns
    -------
    DescentResult

    Notes
    -----
    The lecture's algorithm::

        x_0 = initial starting value; f_0 = f(x_0)
        while (f_i != g):                       # here: |g - f_i| > tol
            s_i = df/dx(x_i)                    # compute slope
            x_{i+1} = x_i + beta (g - f_i) / s_i   # take step along dx
            f_{i+1} = f(x_{i+1})

    Examples
    --------
    Solve x² = 2 from x0 = 1:

    >>> r = gradient_descent(lambda x: x**2, 1.0, goal=2.0, dfdx=lambda x: 2 * x)
    >>> r.status, round(r.x, 10), r.iterations
    ('converged', 1.4142135624, 4)

    At a zero slope there is no tangent to follow:

    >>> gradient_descent(lambda x: x**2, 0.0, goal=2.0).status
    'stalled'
    """
    check_callable("f", f)
    if dfdx is not None:
        check_callable("dfdx", dfdx)
    x = as_float("x0", x0)
    g = as_float("goal", goal)
    beta = check_beta(beta)
    tol = check_tol(tol)
    max_iter = check_max_iter(max_iter)
    patience = check_max_iter(patience, "patience")

    def value(x: float, start: bool = False) -> float:
        with np.errstate(all="ignore"):  # non-finite values end the descent as "stalled"
            try:
                out = f(x)
            except OverflowError:  # Python's floats raise where numpy's give inf
                if start:
                    raise ValueError(f"f(x0) must be finite, but f overflows at x0 = {x}"
                                     ) from None
                return float("nan")
            fx = function_values("f", out)
        if fx.ndim != 0:
            raise ValueError(f"f must return a scalar, got an array of shape {fx.shape}")
        return float(fx)

    def slope(x: float) -> float:
        if dfdx is None:
            try:
                return derivative(value, x)
            except ValueError:
                return float("nan")
        with np.errstate(all="ignore"):
            try:
                s = function_values("dfdx", dfdx(x))
            except OverflowError:
                return float("nan")
        if s.ndim != 0:
            raise ValueError(f"dfdx must return a scalar, got an array of shape {s.shape}")
        return float(s)

    f_i = value(x, start=True)
    if not np.isfinite(f_i):
        raise ValueError(f"f(x0) must be finite, got {f_i} at x0 = {x}")
    if not np.isfinite(g - f_i):
        raise ValueError(f"goal - f(x0) must be finite, but goal = {g} and f(x0) = {f_i} "
                         f"(at x0 = {x}) are too far apart for a float")
    xs: list[float] = [x]
    fs: list[float] = [f_i]
    slopes: list[float] = []
    best, since_best = 0, 0
    status = "max_iter"
    for _ in range(max_iter + 1):
        if abs(g - f_i) <= tol:
            status = "converged"
            break
        if len(slopes) == max_iter:
            break
        if since_best >= patience:
            status = "stalled"
            break
        s_i = slope(x)  # compute slope
        if not np.isfinite(s_i) or s_i == 0.0:
            status = "stalled"
            break
        with np.errstate(all="ignore"):
            x_next = x + beta * (g - f_i) / s_i  # take step along Δx
        f_next = value(x_next) if np.isfinite(x_next) else float("nan")
        if not np.isfinite(f_next) or not np.isfinite(g - f_next) or x_next == x:
            status = "stalled"
            break
        x, f_i = x_next, f_next
        xs.append(x)
        fs.append(f_i)
        slopes.append(s_i)
        if abs(g - f_i) < abs(g - fs[best]):
            best, since_best = len(fs) - 1, 0
        else:
            since_best += 1

    fs_arr = np.array(fs)
    return DescentResult(
        x=xs[best],
        converged=status == "converged",
        status=status,
        iterations=len(slopes),
        xs=np.array(xs),
        fs=fs_arr,
        slopes=np.array(slopes),
        goal=g,
    )
