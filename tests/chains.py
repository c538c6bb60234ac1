"""Chains shared by the tests: the lecture's arm, a longer planar arm, a 7-joint spatial arm."""

import numpy as np

import lecture_lib as ll


def seven_joint_arm(limits: bool = False) -> ll.Chain:
    """A 7-hinge spatial arm with the Franka Panda's published geometry (DH offsets, metres).

    With ``limits=True`` it gets the Panda's published joint limits (radians).
    """
    lim = [(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
           (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)]
    spec = [((0, 0, 0.333), (0, 0, 1)), ((0, 0, 0), (0, 1, 0)), ((0, 0, 0.316), (0, 0, 1)),
            ((0.0825, 0, 0), (0, -1, 0)), ((-0.0825, 0, 0.384), (0, 0, 1)),
            ((0, 0, 0), (0, -1, 0)), ((0.088, 0, 0), (0, 0, -1))]
    joints = [ll.Hinge(offset=o, axis=a, limits=lim[i] if limits else None)
              for i, (o, a) in enumerate(spec)]
    return ll.Chain(joints, tip=(0, 0, -0.107))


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
