"""Checks at the public boundary: every message names the argument and what was expected."""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence
from typing import Any, TypeAlias, TypeVar

import numpy as np
from numpy.typing import NDArray

FloatArray: TypeAlias = NDArray[np.float64]
T = TypeVar("T")


def _reject_complex(name: str, value: object) -> None:
    if isinstance(value, complex) or (isinstance(value, (np.ndarray, np.generic))
                                      and np.iscomplexobj(value)):
        raise TypeError(f"{name} must be real, got a complex value: {value!r}")


def as_float(name: str, value: object, *, positive: bool = False,
             allow_inf: bool = False) -> float:
    """Return ``value`` as a finite Python float, or raise naming ``name``."""
    if type(value) is float:  # the common case, checked without numpy
        x = value
    else:
        if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.ndarray)):
            raise TypeError(f"{name} must be a real number, got {value!r}")
        _reject_complex(name, value)
        try:
            arr = np.asarray(value, dtype=float)
        except OverflowError:
            raise ValueError(f"{name} must be finite, got {value!r}") from None
        if arr.ndim != 0:
            raise ValueError(f"{name} must be a scalar, got an array of shape {arr.shape}")
        x = float(arr)
    if math.isnan(x) or (not allow_inf and not math.isfinite(x)):
        raise ValueError(f"{name} must be finite, got {x}")
    if positive and x <= 0:
        raise ValueError(f"{name} must be > 0, got {x}")
    return x


def _float_array(name: str, value: object, what: str) -> FloatArray:
    _reject_complex(name, value)
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be {what} of numbers, got {value!r}") from None
    kind = raw.dtype.kind
    if kind in "USV" or (kind == "O" and any(isinstance(v, (str, bytes, complex))
                                             for v in raw.flat)):
        raise TypeError(f"{name} must be {what} of numbers (not text), got {value!r}")
    if kind == "c":
        raise TypeError(f"{name} must be real, got a complex value: {value!r}")
    try:
        return np.array(raw, dtype=float)
    except OverflowError:
        raise ValueError(f"{name} must be finite, got a value too large for a float") from None
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be {what} of numbers, got {value!r}") from None


def function_values(name: str, value: object) -> FloatArray:
    """What a caller's function ``name`` returned, as a float array of any shape; NaN and inf
    are kept for the caller to judge. Text, complex numbers and other objects are a
    TypeError, a number too large for a float a ValueError, each naming the function."""
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must return real numbers, got text: {value!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must return real numbers, got {value!r}") from None
    kind = raw.dtype.kind
    if kind == "c" or (kind == "O" and any(isinstance(v, complex) for v in raw.flat)):
        raise TypeError(f"{name} must return real numbers, got a complex value: {value!r}")
    if kind in "USaV" or (kind == "O" and any(isinstance(v, (str, bytes)) for v in raw.flat)):
        raise TypeError(f"{name} must return real numbers, got {value!r}")
    try:
        return np.asarray(raw, dtype=np.float64)
    except OverflowError:
        raise ValueError(f"{name} must return finite numbers, got a value too large for a "
                         f"float") from None
    except (TypeError, ValueError):
        raise TypeError(f"{name} must return real numbers, got {value!r}") from None


def call_function(name: str, f: Callable[[Any], object], x: object, where: str) -> FloatArray:
    """``f(x)`` through :func:`function_values`; an OverflowError inside ``f`` (Python's
    floats raise one where numpy's give inf) is a ValueError naming ``name`` and ``where``."""
    try:
        out = f(x)
    except OverflowError:
        raise ValueError(f"{name} overflows near {where}: its values are too large for a "
                         f"float there") from None
    return function_values(name, out)


def as_vector(name: str, value: object, size: int | None = None) -> FloatArray:
    """Return ``value`` as a finite float vector of shape ``(size,)``, or raise naming ``name``."""
    arr = _float_array(name, value, "a sequence")
    if arr.ndim != 1 or (size is not None and arr.shape[0] != size):
        want = f"({size},)" if size is not None else "(n,)"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def as_array(name: str, value: object, shape: Sequence[int | None]) -> FloatArray:
    """Return a finite float array whose shape matches ``shape`` (``None`` = any length)."""
    arr = _float_array(name, value, "an array")
    wrong = arr.ndim != len(shape) or any(
        s is not None and a != s for a, s in zip(arr.shape, shape, strict=True))
    if wrong:
        dims = ["n" if s is None else str(s) for s in shape]
        want = f"({dims[0]},)" if len(dims) == 1 else "(" + ", ".join(dims) + ")"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def as_stack(name: str, value: object, tail: Sequence[int]) -> FloatArray:
    """A finite float array of shape ``(..., *tail)``: one item, or a batch of them."""
    arr = _float_array(name, value, "an array")
    if arr.ndim < len(tail) or arr.shape[arr.ndim - len(tail):] != tuple(tail):
        dims = ", ".join(str(s) for s in tail)
        raise ValueError(f"{name} must have shape ({dims}) or (..., {dims}), "
                         f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def check_beta(beta: object) -> float:
    """The lecture's step scale: 0 < beta <= 1."""
    b = as_float("beta", beta)
    if not 0.0 < b <= 1.0:
        raise ValueError(f"beta must be in (0, 1], got {b}")
    return b


def check_tol(tol: object, name: str = "tol") -> float:
    return as_float(name, tol, positive=True)


#: Lengths, travels and goals beyond this many units are refused: their squares (and the
#: sums of squares every norm takes) would overflow a float.
LARGEST = 1e150


def safe_ndim(value: object) -> int:
    """``np.ndim(value)``, or -1 for a ragged sequence numpy cannot shape (validation then
    says what is wrong, naming the argument)."""
    try:
        return int(np.ndim(value))  # type: ignore[arg-type]
    except (ValueError, TypeError):
        return -1


def check_count(name: str, value: object, minimum: int = 1, maximum: int = 10**9) -> int:
    """An integer in [``minimum``, ``maximum``]: TypeError for a non-integer, ValueError
    when out of range."""
    if type(value) is not int and (isinstance(value, bool)
                                   or not isinstance(value, numbers.Integral)):
        raise TypeError(f"{name} must be an integer >= {minimum}, got {value!r}")
    count = int(value)
    if not minimum <= count <= maximum:
        raise ValueError(f"{name} must be an integer from {minimum} to {maximum}, got {count}")
    return count


def check_max_iter(max_iter: object, name: str = "max_iter") -> int:
    return check_count(name, max_iter, minimum=1)


def check_callable(name: str, f: T) -> T:
    if not callable(f):
        raise TypeError(f"{name} must be a callable, got {type(f).__name__}")
    return f


def check_choice(name: str, value: Any, choices: Sequence[str]) -> str:
    if not isinstance(value, str) or value not in choices:
        options = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} must be one of {options}; got {value!r}")
    return value


def unit_vector(name: str, value: object) -> FloatArray:
    """A 3-vector scaled to unit length; a zero vector is rejected."""
    v = as_vector(name, value, 3)
    scale = float(np.max(np.abs(v)))
    if scale == 0.0 or not np.isfinite(scale):
        raise ValueError(f"{name} must be a non-zero 3-vector, got {v.tolist()}")
    v = v / scale  # no overflow in the norm, whatever the size
    n = float(np.linalg.norm(v))
    if scale * n < 1e-12:
        raise ValueError(f"{name} must be a non-zero 3-vector, got {(v * scale).tolist()}")
    return v / n
