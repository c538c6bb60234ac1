"""One way to print an array in results, feedback and readouts."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def format_array(v: ArrayLike, precision: int = 4) -> str:
    """``v`` rounded for reading, small values shown as 0, entries separated by commas.

    Examples
    --------
    >>> format_array([1.0, 2.0 / 3.0, 1e-20])
    '[1.    , 0.6667, 0.    ]'
    """
    return np.array2string(np.asarray(v, dtype=float), precision=precision,
                           suppress_small=True, separator=", ")
