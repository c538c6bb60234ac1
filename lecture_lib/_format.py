"""One way to print an array in results, feedback and readouts."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def format_array(v: ArrayLike, precision: int = 4, *, fixed: bool = False, width: int = 75,
                 threshold: int = 1000) -> str:
    """``v`` rounded for reading, small values shown as 0, entries separated by commas.

    ``fixed``: always ``precision`` decimals, and no ``-0`` (as grading feedback prints,
    so two answers that differ only past the shown digits print alike); ``width`` and
    ``threshold`` as for ``numpy.array2string``.

    Examples
    --------
    >>> format_array([1.0, 2.0 / 3.0, 1e-20])
    '[1.    , 0.6667, 0.    ]'
    >>> format_array([1.0, -0.0], fixed=True)
    '[1.0000, 0.0000]'
    """
    arr = np.asarray(v, dtype=float)
    if fixed:
        arr = arr + 0.0  # -0.0 + 0.0 is 0.0
    return np.array2string(arr, precision=precision, suppress_small=True, separator=", ",
                           max_line_width=width, threshold=threshold,
                           floatmode="fixed" if fixed else "maxprec")
