"""Chains shared by the tests: the lecture's arm, a longer planar arm, a 7-joint spatial arm."""

import numpy as np

import lecture_lib as ll


def seven_joint_arm(limits: bool = False) -> ll.Chain:
    """The Panda's 7-hinge geometry, without its limits unless asked."""
    return ll.robots.panda(limits=limits)


CHAINS = {
    "planar-2": lambda: ll.planar_arm([1.0, 1.0]),
    "planar-6": lambda: ll.planar_arm([1 / 6] * 6),
    "spatial-7": seven_joint_arm,
}


def reachable_goals(chain, n, seed):
    """goal = FK(phi*) for n seeded random poses phi* within the limits."""
    rng = np.random.default_rng(seed)
    phis = chain.sample_phi(rng, n)
    return np.array([chain.end_effector(p) for p in phis])
