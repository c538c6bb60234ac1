"""Derivatives by finite differences: the lecture's "exact vs. approximate".

The lecture defines

.. math:: \\frac{df}{dx} = \\lim_{\\Delta x \\to 0} \\frac{f(x + \\Delta x) - f(x)}{\\Delta x}

and approximates it with a small but finite :math:`\\Delta x` (here ``h``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ._validation import (
    FloatArray,
    as_array,
    as_float,
    as_stack,
    call_function,
    check_callable,
    check_choice,
)

METHODS = ("forward", "backward", "central")
_EPS = np.finfo(float).eps


def default_step(x: ArrayLike, method: str = "central") -> FloatArray:
    """The step h that balances truncation and round-off error.

    About :math:`\\sqrt{\\epsilon}` for the one-sided differences (error ~ h) and
    :math:`\\sqrt[3]{\\epsilon}` for the central one (error ~ h²), scaled by ``max(1, |x|)``.

    Examples
    --------
    >>> print(f"{default_step(0.0, 'forward'):.3e}  {default_step(0.0, 'central'):.3e}")
    1.490e-08  6.055e-06
    >>> print(f"{default_step(100.0, 'central'):.3e}")  # scaled by |x|
    6.055e-04
    """
    check_choice("method", method, METHODS)
    scale: FloatArray = np.maximum(1.0, np.abs(as_stack("x", x, ())))
    base = float(np.sqrt(_EPS) if method in ("forward", "backward") else np.cbrt(_EPS))
    return base * scale


def _difference(f: Callable[[float], float], x: float, h: float, method: str) -> FloatArray:
    """One difference quotient; x and h broadcast together.

    numpy's warnings are silenced here: a non-finite result is reported by the caller,
    with the argument named, instead of a RuntimeWarning from deep inside numpy.
    """
    with np.errstate(all="ignore"):
        return _quotient(f, x, h, method)


def _quotient(f: Callable[[float], float], x: float, h: float, method: str) -> FloatArray:
    def val(t: float) -> FloatArray:
        return call_function("f", f, t, f"x = {x} (with h = {h})")

    if method == "forward":
        return (val(x + h) - val(x)) / h
    if method == "backward":
        return (val(x) - val(x - h)) / h
    return (val(x + h) - val(x - h)) / (2.0 * h)


def derivative(
    f: Callable[[float], float], x: float, h: float | None = None, method: str = "central"
) -> float:
    """Approximate df/dx at ``x`` with a finite difference.

    Parameters
    ----------
    f : callable
        A scalar function of a scalar, ``f(x) -> float``.
    x : float
        Where to take the derivative.
    h : float, optional
        The step :math:`\\Delta x` (> 0). Default: :func:`default_step`.
    method : {"central", "forward", "backward"}
        ``forward``: (f(x+h) - f(x)) / h, the lecture's quotient, error O(h);
        ``backward``: (f(x) - f(x-h)) / h, error O(h);
        ``central``: (f(x+h) - f(x-h)) / 2h, error O(h²).

    Returns
    -------
    float

    Examples
    --------
    The lecture's worked example, f(x) = x², df/dx = 2x:

    >>> round(derivative(lambda x: x**2, 3.0), 8)
    6.0
    >>> round(derivative(lambda x: x**2, 3.0, h=0.1, method="forward"), 8)  # 2x + h
    6.1
    """
    check_callable("f", f)
    check_choice("method", method, METHODS)
    x = as_float("x", x)
    step = float(default_step(x, method)) if h is None else as_float("h", h, positive=True)
    slope = _difference(f, x, step, method)
    slope = np.asarray(slope, dtype=np.float64)
    if slope.ndim != 0:
        raise ValueError(f"f must return a scalar, got an array of shape {slope.shape}")
    if not np.isfinite(slope):
        raise ValueError(f"f is not finite near x = {x} (with h = {step}): no derivative there")
    return float(slope)


def numerical_jacobian(
    f: Callable[[FloatArray], ArrayLike],
    x: ArrayLike,
    h: float | None = None,
    method: str = "central",
) -> FloatArray:
    """The Jacobian J = df/dx of a vector function, one finite difference per column.

    Column j is :math:`\\partial \\mathbf{f} / \\partial x_j`, found by nudging ``x[j]``
    alone: the lecture's "numerical approximation to the derivative", the fallback when no
    analytic Jacobian is at hand.

    Parameters
    ----------
    f : callable
        ``f(x) -> array_like, shape (N,)`` for ``x`` of shape ``(M,)``.
    x : array_like, shape (M,)
    h : float, optional
        The step for every component. Default: :func:`default_step` per component.
    method : {"central", "forward", "backward"}

    Returns
    -------
    J : ndarray, shape (N, M)

    Examples
    --------
    >>> J = numerical_jacobian(lambda x: [x[0] * x[1], x[0] + 3 * x[1]], [2.0, 5.0])
    >>> np.round(J, 6)
    array([[5., 2.],
           [1., 3.]])
    """
    check_callable("f", f)
    check_choice("method", method, METHODS)
    x = as_stack("x", x, ())
    if x.ndim > 1:
        raise ValueError(f"x must be a number or have shape (M,), got shape {x.shape}")
    x = x.reshape(-1)
    hs = default_step(x, method) if h is None else np.full(x.shape, as_float("h", h, positive=True))
    with np.errstate(all="ignore"):
        return _jacobian_columns(f, x, hs, method)


def _jacobian_columns(
    f: Callable[[FloatArray], ArrayLike], x: FloatArray, hs: FloatArray, method: str
) -> FloatArray:
    where = f"x = {x.tolist()}"
    f0 = np.atleast_1d(call_function("f", f, x, where))
    if f0.ndim != 1:
        raise ValueError(f"f must return a vector, got an array of shape {f0.shape}")

    def val(t: FloatArray) -> FloatArray:
        out = np.atleast_1d(call_function("f", f, t, where))
        if out.shape != f0.shape:
            raise ValueError(f"f must return the same shape at every x: {f0.shape} at x, "
                             f"{out.shape} at x = {t.tolist()}")
        return out

    J = np.empty((f0.size, x.size))
    for j in range(x.size):
        step = np.zeros_like(x)
        step[j] = hs[j]
        if method == "forward":
            col = (val(x + step) - f0) / hs[j]
        elif method == "backward":
            col = (f0 - val(x - step)) / hs[j]
        else:
            col = (val(x + step) - val(x - step)) / (2.0 * hs[j])
        J[:, j] = col
    if not np.all(np.isfinite(J)):
        raise ValueError(f"f is not finite near x = {x.tolist()}: no Jacobian there")
    return J


@dataclass(frozen=True)
class ErrorStudy:
    """How the error of a finite difference depends on the step h.

    Attributes
    ----------
    hs : ndarray, shape (K,)
        The steps, increasing.
    errors : ndarray, shape (K,)
        ``|approximation(h) - exact|`` for each step.
    method : str
    """

    hs: FloatArray
    errors: FloatArray
    method: str

    def slope(self, h_min: float, h_max: float) -> float:
        """The fitted exponent p in error ~ h**p over ``h_min <= h <= h_max`` (log-log fit).

        Steps whose error is exactly zero (round-off luck) are left out of the fit.
        """
        keep = (self.hs >= h_min) & (self.hs <= h_max) & (self.errors > 0)
        if keep.sum() < 2:
            raise ValueError(f"need at least two steps with non-zero error in [{h_min}, {h_max}]")
        p, _ = np.polyfit(np.log10(self.hs[keep]), np.log10(self.errors[keep]), 1)
        return float(p)

    def best_step(self) -> float:
        """The h with the smallest error: where truncation meets round-off (the V's bottom)."""
        return float(self.hs[int(np.argmin(self.errors))])


def finite_difference_error(
    f: Callable[[float], float],
    x: float,
    exact: float,
    hs: ArrayLike | None = None,
    method: str = "forward",
) -> ErrorStudy:
    """Measure ``|difference quotient - exact derivative|`` for many steps h.

    On a log-log plot the error falls like h (forward, backward) or h² (central) while
    truncation dominates, then rises like eps/h once round-off takes over: a V.

    Parameters
    ----------
    f : callable
        Scalar function, vectorized or not.
    x : float
    exact : float
        The exact derivative f'(x), e.g. 2x for f(x) = x².
    hs : array_like, optional
        Steps to try (> 0). Default: 61 steps from 1e-15 to 1, evenly spaced in log.
    method : {"forward", "backward", "central"}

    Returns
    -------
    ErrorStudy

    Examples
    --------
    >>> study = finite_difference_error(np.sin, 1.0, np.cos(1.0), method="forward")
    >>> round(study.slope(1e-6, 1e-2))  # error ~ h
    1
    >>> round(finite_difference_error(np.sin, 1.0, np.cos(1.0), method="central").slope(1e-4, 1e-1))
    2
    """
    check_callable("f", f)
    check_choice("method", method, METHODS)
    x = as_float("x", x)
    exact = as_float("exact", exact)
    hs = np.logspace(-15, 0, 61) if hs is None else np.sort(as_array("hs", hs, (None,)))
    if hs.size == 0 or np.any(hs <= 0):
        raise ValueError("hs must be a non-empty array of steps > 0")
    approx = np.array([_difference(f, x, float(h), method) for h in hs], dtype=np.float64)
    if not np.all(np.isfinite(approx)):
        raise ValueError(f"f is not finite near x = {x}")
    return ErrorStudy(hs=hs, errors=np.abs(approx - exact), method=method)
