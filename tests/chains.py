"""Chains shared by the tests: the lecture's arm, a longer planar arm, a 7-joint spatial arm."""

import lecture_lib as ll


def seven_joint_arm(limits: bool = False) -> ll.Chain:
    """The Panda's 7-hinge geometry, without its limits unless asked."""
    return ll.robots.panda(limits=limits)


CHAINS = {
    "planar-2": lambda: ll.planar_arm([1.0, 1.0]),
    "planar-6": lambda: ll.planar_arm([1 / 6] * 6),
    "spatial-7": seven_joint_arm,
}

reachable_goals = ll.robots.reachable_goals
