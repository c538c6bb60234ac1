"""What the IK loop moves: a chain, or a tree with several end effectors.

Both offer the same kinematics API (``dof``, ``e_size``, ``lower``/``upper``, ``has_limits``,
``is_hinge``, ``reach``, ``segments``, ``check_phi``, ``sample_phi``, ``kinematics``,
``fk_and_jacobian``), so one loop serves both; for a tree, e and g are its K end effectors
stacked.
"""

from __future__ import annotations

from typing import TypeAlias

from ..chain import Chain
from ..tree import Tree

Skeleton: TypeAlias = Chain | Tree
