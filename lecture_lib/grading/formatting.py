"""Short, deterministic text for the values and inputs that feedback shows."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._format import format_array
from .tasks import Case, Named


def fmt(value: object, width: int = 72) -> str:
    """A short, deterministic text for a value: arrays at 4 decimals, long ones cut.

    Examples
    --------
    >>> fmt(np.array([1.0, 2.5]))
    '[1.0000, 2.5000]'
    >>> fmt(None)
    'None'
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu":
        value = float(value)
    if isinstance(value, np.ndarray) or (isinstance(value, (list, tuple)) and value
                                         and all(isinstance(v, (int, float, np.number))
                                                 for v in value)):
        try:
            text = " ".join(format_array(value, 4, fixed=True, width=width,
                                         threshold=24).split())
        except (TypeError, ValueError):
            text = repr(value)
    elif isinstance(value, (float, np.floating)):
        text = f"{float(value):.10g}"
    else:
        text = repr(value)
    return text if len(text) <= 3 * width else text[: 3 * width - 3] + "..."


def show_chain(chain: Any, phi: object, joints: str) -> str:
    """A chain and pose as feedback prints them: ``chain with 3 hinges: offsets = ...``."""
    return (f"chain with {chain.dof} {joints}: offsets = "
            f"{fmt(np.array([j.offset for j in chain.joints]))}, axes = "
            f"{fmt(np.array([j.axis for j in chain.joints]))}, tip = {fmt(chain.tip)}; "
            f"phi = {fmt(phi)}")


def show_inputs(case: Case) -> str:
    """A case's inputs as feedback prints them: ``case.shown``, else ``name = value, ...``."""
    if case.shown:
        return case.shown
    return ", ".join(f"{k}(x) = {v.text}" if isinstance(v, Named) else f"{k} = {fmt(v)}"
                     for k, v in case.inputs.items())
