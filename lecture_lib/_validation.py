"""Checks at the public boundary: every message names the argument and what was expected."""

from __future__ import annotations

import numbers
from collections.abc import Callable

import numpy as np


def as_float(name: str, value, *, positive: bool = False) -> float:
    """Return ``value`` as a finite Python float, or raise naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.ndarray)):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    arr = np.asarray(value, dtype=float)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got an array of shape {arr.shape}")
    x = float(arr)
    if not np.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    if positive and x <= 0:
        raise ValueError(f"{name} must be > 0, got {x}")
    return x


def as_vector(name: str, value, size: int | None = None) -> np.ndarray:
    """Return ``value`` as a finite float vector of shape ``(size,)``, or raise naming ``name``."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a sequence of numbers, got {value!r}") from None
    if arr.ndim != 1 or (size is not None and arr.shape[0] != size):
        want = f"({size},)" if size is not None else "(n,)"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def as_array(name: str, value, shape: tuple) -> np.ndarray:
    """Return a finite float array whose shape matches ``shape`` (``None`` = any length)."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of numbers, got {value!r}") from None
    wrong = arr.ndim != len(shape) or any(
        s is not None and a != s for a, s in zip(arr.shape, shape, strict=True))
    if wrong:
        dims = ["n" if s is None else str(s) for s in shape]
        want = f"({dims[0]},)" if len(dims) == 1 else "(" + ", ".join(dims) + ")"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def check_beta(beta) -> float:
    """The lecture's step scale: 0 < beta <= 1."""
    b = as_float("beta", beta)
    if not 0.0 < b <= 1.0:
        raise ValueError(f"beta must be in (0, 1], got {b}")
    return b


def check_tol(tol) -> float:
    return as_float("tol", tol, positive=True)


def check_max_iter(max_iter, name: str = "max_iter") -> int:
    if isinstance(max_iter, bool) or not isinstance(max_iter, numbers.Integral):
        raise TypeError(f"{name} must be an integer >= 1, got {max_iter!r}")
    if max_iter < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {max_iter}")
    return int(max_iter)


def check_callable(name: str, f) -> Callable:
    if not callable(f):
        raise TypeError(f"{name} must be a callable, got {type(f).__name__}")
    return f


def check_choice(name: str, value, choices) -> str:
    if value not in choices:
        options = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {options}; got {value!r}")
    return value


def unit_vector(name: str, value) -> np.ndarray:
    """A 3-vector scaled to unit length; a zero vector is rejected."""
    v = as_vector(name, value, 3)
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        raise ValueError(f"{name} must be a non-zero 3-vector, got {v.tolist()}")
    return v / n
