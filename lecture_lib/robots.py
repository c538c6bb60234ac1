"""Ready-made chains for examples, tests and benchmarks, and goals they can reach."""

from __future__ import annotations

import numpy as np

from ._validation import FloatArray, check_count
from .chain import Chain, Hinge

#: The Franka Emika Panda's published joint limits (radians), joints 1 to 7.
PANDA_LIMITS = ((-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
                (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973))


def panda(limits: bool = True) -> Chain:
    """The Franka Emika Panda arm (7 hinges) from its published kinematic parameters.

    The manufacturer's modified Denavit-Hartenberg table (metres: d1 = 0.333, d3 = 0.316,
    a4 = 0.0825, a5 = -0.0825, d5 = 0.384, a7 = 0.088, flange 0.107), written the lecture's
    way: at Φ = 0 every frame is aligned with the world, so each joint is an offset rᵢ and
    an axis aᵢ, and the end effector is the flange centre.

    Parameters
    ----------
    limits : bool
        Give each joint its published limits (:data:`PANDA_LIMITS`).

    Examples
    --------
    >>> arm = panda()
    >>> arm.dof, [round(float(v), 4) for v in arm.end_effector([0] * 7)]
    (7, [0.088, 0.0, 0.926])
    """
    spec = [((0, 0, 0.333), (0, 0, 1)), ((0, 0, 0), (0, 1, 0)), ((0, 0, 0.316), (0, 0, 1)),
            ((0.0825, 0, 0), (0, -1, 0)), ((-0.0825, 0, 0.384), (0, 0, 1)),
            ((0, 0, 0), (0, -1, 0)), ((0.088, 0, 0), (0, 0, -1))]
    joints = [Hinge(offset=r, axis=a, limits=PANDA_LIMITS[i] if limits else None)
              for i, (r, a) in enumerate(spec)]
    return Chain(joints, tip=(0, 0, -0.107))


def reachable_goals(chain: Chain, n: int, seed: int) -> FloatArray:
    """n goals the chain can reach: goal = FK(Φ*) for seeded random poses Φ* within the
    limits (see :meth:`Chain.sample_phi`), shape (n, N).

    Examples
    --------
    >>> arm = panda()
    >>> goals = reachable_goals(arm, 3, seed=0)
    >>> goals.shape, bool(np.all(np.linalg.norm(goals - arm.base, axis=1) <= arm.reach))
    ((3, 3), True)
    """
    if not isinstance(chain, Chain):
        raise TypeError(f"chain must be a lecture_lib Chain, got {chain!r}")
    rng = np.random.default_rng(check_count("seed", seed, minimum=0))
    return chain.end_effector(chain.sample_phi(rng, check_count("n", n, minimum=1)))
