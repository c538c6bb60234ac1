"""A second task in the null space of J: redundancy put to use.

When the chain has more joints than e has numbers (M > N), many ΔΦ give the same J ΔΦ.
The motions that do not move e at all, J ΔΦ = 0, are the null space of J, and
I − J⁺J projects any joint motion z onto them. Adding the projected z to the step

.. math:: \\Delta\\Phi = J^+ \\Delta\\mathbf{e} + (I - J^+ J)\\, \\mathbf{z}, \\qquad
          \\mathbf{z} = -k \\nabla H(\\Phi), \\quad
          |\\mathbf{z}| \\le \\|\\Delta\\mathbf{e}\\| / L

reaches for g as before and, with the joints left over, descends a secondary objective
H(Φ) (k is the ``gain``; the cap is explained below: above it, a larger k changes
nothing). With damped least squares, J_λ⁺ = Jᵀ(J Jᵀ + λ² I)⁻¹ takes J⁺'s place in both
terms.

The projected motion leaves e alone only to first order: a joint motion of size |z| moves e
by about L|z|² (L the chain's length), so a z of fixed size would hold e that far from g for
ever. Each step's z is therefore shortened to at most ‖Δe‖/L: the second task moves the
joints no more than the first task's own step does, fades as e reaches g, and the primary
task converges as it does without it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import cast

import numpy as np

from .._validation import FloatArray, as_float, as_vector
from .skeleton import Skeleton
from .steps import StepRule, matvec

#: The methods whose step is linear in Δe, ΔΦ = S Δe, so that I − S J is a projector.
NULLSPACE_METHODS = ("pinv", "dls")

Gradient = Callable[[FloatArray], FloatArray]


def nullspace_projector(J: FloatArray, damping: float | None = None) -> FloatArray:
    """I − J⁺J (or, with ``damping`` λ, I − J_λ⁺J with J_λ⁺ = Jᵀ(J Jᵀ + λ² I)⁻¹).

    For the pseudo-inverse, J (I − J⁺J) = 0: a joint motion projected by it leaves e where
    it is (to first order). The damped version is close to that when λ is small:
    J (I − J_λ⁺J) = λ² (J Jᵀ + λ² I)⁻¹ J.

    Parameters
    ----------
    J : array_like, shape (N, M)
    damping : float, optional

    Returns
    -------
    ndarray, shape (M, M)

    Examples
    --------
    >>> J = np.array([[1.0, 1.0]])          # e = φ₁ + φ₂: the null space is (1, -1)
    >>> nullspace_projector(J)
    array([[ 0.5, -0.5],
           [-0.5,  0.5]])
    """
    J = np.asarray(J, dtype=float)
    if J.ndim != 2 or not np.all(np.isfinite(J)):
        raise ValueError(f"J must be a finite matrix of shape (N, M), got shape {J.shape}")
    S = np.linalg.pinv(J, rcond=1e-10) if damping is None else J.T @ np.linalg.inv(
        J @ J.T + as_float("damping", damping, positive=True) ** 2 * np.eye(J.shape[0]))
    return cast(FloatArray, np.eye(J.shape[1]) - S @ J)


def null_step(step: StepRule, J: FloatArray, z: FloatArray,
              damping: FloatArray | float) -> FloatArray:
    """(I − S J) z for the linear step rule ΔΦ = S Δe of ``step``: z − S (J z).

    For one J (N, M) with z (M,), or a batch (B, N, M) with (B, M).
    """
    return z - step(J, matvec(J, z), damping)


def center_gradient(lower: FloatArray, upper: FloatArray) -> Gradient:
    """∇H for H(Φ) = Σᵢ ((φᵢ − midᵢ) / rangeᵢ)², midᵢ and rangeᵢ the middle and width of
    joint i's limits: ∂H/∂φᵢ = 2 (φᵢ − midᵢ) / rangeᵢ². A joint without two finite limits
    has no middle and is left out of H."""
    both = np.isfinite(lower) & np.isfinite(upper) & (upper > lower)
    mid = np.where(both, 0.5 * (np.where(both, lower, 0.0) + np.where(both, upper, 0.0)), 0.0)
    width = np.where(both, np.where(both, upper, 1.0) - np.where(both, lower, 0.0), 1.0)
    weight = np.where(both, 2.0 / width**2, 0.0)

    def gradient(phi: FloatArray) -> FloatArray:
        return cast(FloatArray, weight * (phi - mid))

    return gradient


def center_objective(chain: Skeleton, phi: object) -> FloatArray:
    """H(Φ) = Σᵢ ((φᵢ − midᵢ) / rangeᵢ)² over the joints with two finite limits: 0 when every
    joint is in the middle of its range, 1/4 per joint at a limit. ``phi`` (M,) or (B, M)."""
    arr = chain.check_phi(phi, batch=True)  # type: ignore[arg-type]
    lo, hi = chain.lower, chain.upper
    both = np.isfinite(lo) & np.isfinite(hi) & (hi > lo)
    mid = 0.5 * (np.where(both, lo, 0.0) + np.where(both, hi, 0.0))
    width = np.where(both, hi - lo, 1.0)
    return cast(FloatArray, np.sum(np.where(both, ((arr - mid) / width) ** 2, 0.0), axis=-1))


@dataclass(frozen=True)
class Secondary:
    """The secondary task, checked: ∇H(Φ) and the gain k, so z = −k ∇H(Φ)."""

    gradient: Gradient
    gain: float
    dof: int
    length: float = 1.0  # L, the chain's length: |z| <= |Δe| / L
    vectorized: bool = False  # the gradient takes a batch (B, M) as well

    def z(self, phi: FloatArray, de: FloatArray) -> FloatArray:
        """z = −k ∇H(Φ), shortened to at most ‖Δe‖/L, for one pose (M,) with Δe (N,) or
        each pose of a batch (B, M) with (B, N)."""
        if self.vectorized:
            grad = self.gradient(phi)
        elif phi.ndim == 1:
            grad = self._checked(phi)
        else:
            grad = np.array([self._checked(p) for p in phi]).reshape(phi.shape)
        z = -self.gain * grad
        size = np.sqrt(np.sum(z * z, axis=-1))
        cap = np.sqrt(np.sum(de * de, axis=-1)) / self.length
        shrink = np.where(size > cap, cap / np.maximum(size, 1e-300), 1.0)
        return cast(FloatArray, z * np.asarray(shrink)[..., None])

    def _checked(self, phi: FloatArray) -> FloatArray:
        value = self.gradient(phi.copy())
        try:
            return as_vector("secondary(phi)", value, self.dof)
        except (TypeError, ValueError) as err:
            raise ValueError(f"secondary must return ∇H(Φ), a finite array of shape "
                             f"({self.dof},), for every pose; {err}") from None


def check_secondary(chain: Skeleton, secondary: object, gain: object, method: str,
                    length: float = 1.0) -> Secondary | None:
    """``secondary`` ("center", a callable ∇H(Φ) or None) and ``gain`` checked, naming the
    argument that is wrong; ``length`` is the chain's L."""
    k = as_float("gain", gain, positive=True)
    if secondary is None:
        return None
    if method not in NULLSPACE_METHODS:
        raise ValueError(f"secondary= needs a method whose step has a null-space projector "
                         f"({', '.join(repr(m) for m in NULLSPACE_METHODS)}), got "
                         f"method={method!r}")
    if isinstance(secondary, str):
        if secondary != "center":
            raise ValueError(f"secondary must be None, 'center' or a callable returning "
                             f"∇H(Φ), got {secondary!r}")
        if not np.any(np.isfinite(chain.lower) & np.isfinite(chain.upper)):
            raise ValueError("secondary='center' keeps joints near the middle of their limits, "
                             "but no joint of this chain has both limits")
        return Secondary(center_gradient(chain.lower, chain.upper), k, chain.dof, length,
                         vectorized=True)
    if not callable(secondary):
        raise TypeError(f"secondary must be None, 'center' or a callable returning ∇H(Φ), "
                        f"got {secondary!r}")
    return Secondary(cast(Gradient, secondary), k, chain.dof, length)

