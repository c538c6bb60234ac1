"""Ready-made chains for examples, tests and benchmarks, and goals they can reach."""

from __future__ import annotations

import numpy as np

from ._validation import FloatArray, check_count
from .chain import Chain, Hinge
from .tree import Tree

_DEG = np.pi / 180
_INCH = 0.0254

#: The Franka Emika Panda's published joint limits (radians), joints 1 to 7.
PANDA_LIMITS = ((-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
                (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973))


def panda(limits: bool = True) -> Chain:
    """The Franka Emika Panda arm (7 hinges) from its published kinematic parameters.

    The manufacturer's modified Denavit-Hartenberg table (metres: d1 = 0.333, d3 = 0.316,
    a4 = 0.0825, a5 = -0.0825, d5 = 0.384, a7 = 0.088, flange 0.107), written the lecture's
    way: at Φ = 0 every frame is aligned with the world, so each joint is an offset rᵢ and
    an axis aᵢ; the end effector is the flange, whose frame at Φ = 0 is Franka's
    (x along the world's x, z pointing down: ``tip_rotation`` = diag(1, −1, −1)).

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
    return Chain(joints, tip=(0, 0, -0.107), tip_rotation=np.diag([1.0, -1.0, -1.0]))



def puma560() -> Chain:
    """The Unimation Puma 560 (6 hinges, a spherical wrist), standard DH, metres.

    Corke's parameter set (robotics-toolbox-python ``models.DH.Puma560``, after Corke &
    Armstrong-Hélouvry, "A search for consensus among model parameters reported for the
    PUMA 560 robot", ICRA 1994): d₁ = 26.45 in (mounting surface to shoulder),
    a₂ = 0.4318, d₃ = 0.15005, a₃ = 0.0203, d₄ = 0.4318; limits in degrees ±160,
    [−45, 225], [−225, 45], [−110, 170], ±100, ±266.

    Examples
    --------
    >>> [round(float(v), 4) for v in puma560().end_effector([0] * 6)]
    [0.4521, -0.15, 1.1036]
    """
    pi = np.pi
    rows: list[dict[str, object]] = [
        {"d": 26.45 * _INCH, "alpha": pi / 2, "limits": (-160 * _DEG, 160 * _DEG)},
        {"a": 0.4318, "limits": (-45 * _DEG, 225 * _DEG)},
        {"d": 0.15005, "a": 0.0203, "alpha": -pi / 2, "limits": (-225 * _DEG, 45 * _DEG)},
        {"d": 0.4318, "alpha": pi / 2, "limits": (-110 * _DEG, 170 * _DEG)},
        {"alpha": -pi / 2, "limits": (-100 * _DEG, 100 * _DEG)},
        {"limits": (-266 * _DEG, 266 * _DEG)},
    ]
    return Chain.from_dh(rows)


def ur5() -> Chain:
    """The Universal Robots UR5 (6 hinges), standard DH, metres.

    Universal Robots' "Parameters for calculations of kinematics and dynamics" (as in
    robotics-toolbox-python ``models.DH.UR5``): d₁ = 0.089459, a₂ = −0.425, a₃ = −0.39225,
    d₄ = 0.10915, d₅ = 0.09465, d₆ = 0.0823; every joint turns ±360°.

    Examples
    --------
    >>> [round(float(v), 4) for v in ur5().end_effector([0] * 6)]
    [-0.8173, -0.1915, -0.0052]
    """
    pi = np.pi
    turn = (-2 * pi, 2 * pi)
    rows = [{"d": 0.089459, "alpha": pi / 2}, {"a": -0.425}, {"a": -0.39225},
            {"d": 0.10915, "alpha": pi / 2}, {"d": 0.09465, "alpha": -pi / 2}, {"d": 0.0823}]
    return Chain.from_dh([{**row, "limits": turn} for row in rows])


def stanford() -> Chain:
    """The Stanford arm (hinge, hinge, slider, spherical wrist), standard DH, metres.

    Stanford AIM-177, figure 2.3 (as in robotics-toolbox-python ``models.DH.Stanford``):
    d₁ = 0.412, d₂ = 0.154, the slider's fixed angle −90° with a₃ = 0.0203 and travel
    12 to 50 in; limits ±170°, ±170°, ±170°, ±90°, ±170° for the hinges.

    Examples
    --------
    >>> arm = stanford()
    >>> arm.is_hinge.tolist()
    [True, True, False, True, True, True]
    """
    pi = np.pi
    rows: list[dict[str, object]] = [
        {"d": 0.412, "alpha": -pi / 2, "limits": (-170 * _DEG, 170 * _DEG)},
        {"d": 0.154, "alpha": pi / 2, "limits": (-170 * _DEG, 170 * _DEG)},
        {"kind": "P", "theta": -pi / 2, "a": 0.0203, "limits": (12 * _INCH, 50 * _INCH)},
        {"alpha": -pi / 2, "limits": (-170 * _DEG, 170 * _DEG)},
        {"alpha": pi / 2, "limits": (-90 * _DEG, 90 * _DEG)},
        {"limits": (-170 * _DEG, 170 * _DEG)},
    ]
    return Chain.from_dh(rows)


def cobra600() -> Chain:
    """The Adept (Omron) Cobra 600 SCARA: hinge, hinge, slider, hinge; standard DH, metres.

    As in robotics-toolbox-python ``models.DH.Cobra600``: d₁ = 0.387, a₁ = 0.325,
    a₂ = 0.275 with α₂ = 180° (the quill points down), a 0.21 m vertical stroke;
    limits ±50°, ±88°, [0, 0.21] m and ±360° for the wrist.

    Examples
    --------
    >>> [round(float(v), 4) for v in cobra600().end_effector([0, 0, 0.1, 0])]
    [0.6, 0.0, 0.287]
    """
    rows: list[dict[str, object]] = [
        {"d": 0.387, "a": 0.325, "limits": (-50 * _DEG, 50 * _DEG)},
        {"a": 0.275, "alpha": np.pi, "limits": (-88 * _DEG, 88 * _DEG)},
        {"kind": "P", "limits": (0.0, 0.21)},
        {"limits": (-2 * np.pi, 2 * np.pi)},
    ]
    return Chain.from_dh(rows)


#: The KUKA LBR iiwa 14 R820's limits (radians), joints A1 to A7.
IIWA14_LIMITS = ((-2.9668, 2.9668), (-2.0942, 2.0942), (-2.9668, 2.9668), (-2.0942, 2.0942),
                 (-2.9668, 2.9668), (-2.0942, 2.0942), (-3.0541, 3.0541))


def iiwa14() -> Chain:
    """The KUKA LBR iiwa 14 R820 (7 hinges), metres, from its URDF.

    ROS-Industrial's ``kuka_lbr_iiwa_support`` description (``lbr_iiwa_14_r820``, which
    robotics-toolbox-python's ``models.URDF.LBR`` loads): every joint origin has zero
    rotation, so the URDF's origins and axes are the lecture's offsets rᵢ and axes aᵢ
    directly; the flange (``tool0``) is 0.126 m past joint A7. Limits: :data:`IIWA14_LIMITS`.

    Examples
    --------
    >>> [round(float(v), 4) for v in iiwa14().end_effector([0] * 7)]
    [0.0, 0.0, 1.306]
    """
    spec = [((0, 0, 0), (0, 0, 1)), ((-0.00043624, 0, 0.36), (0, 1, 0)),
            ((0, 0, 0), (0, 0, 1)), ((0.00043624, 0, 0.42), (0, -1, 0)),
            ((0, 0, 0), (0, 0, 1)), ((0, 0, 0.4), (0, 1, 0)), ((0, 0, 0), (0, 0, 1))]
    joints = [Hinge(offset=r, axis=a, limits=IIWA14_LIMITS[i]) for i, (r, a) in enumerate(spec)]
    return Chain(joints, tip=(0, 0, 0.126))


def y_tree(limits: bool = False) -> Tree:
    """Buss's Y-shaped test tree: a trunk that forks into two arms, one end effector each.

    From Buss's IK demo (``BuildTreeYShape`` in Buss & Kim's selectively damped least
    squares code, used in Buss 2004 and Buss & Kim 2005): seven hinges, given there by their
    world positions and axes at rest, here as offsets rᵢ from the parent's pivot:

    ====  ======  ====================  ================  ===========
    i     parent  rest pivot            axis              branch
    ====  ======  ====================  ================  ===========
    0     base    (0, −0.5, 0)          z                 trunk
    1     0       (0, 0.4, 0)           z                 right
    2     0       (0, 0.4, 0)           z                 left
    3     1       (0.5, 1.0, 0)         x                 right
    4     2       (−0.5, 1.0, 0)        x                 left
    5     3       (0.7, 1.3, 0)         (√14, 1, 7)/8     right
    6     4       (−0.8, 1.5, 0)        (√14, 1, 7)/8     left
    ====  ======  ====================  ================  ===========

    End effector 0 is at (0.7, 2.0, 0) on joint 5, end effector 1 at (−0.8, 1.9, 0) on
    joint 6. Joints 1 and 2 share a pivot and an axis: one hinge per arm.

    Parameters
    ----------
    limits : bool
        Give every hinge the ±180° limits of Buss's nodes. His demo leaves joint limits off,
        and so does the default here: with them a hinge cannot turn past ±π, and descents
        stall there (``secondary="center"`` needs them, though).

    Examples
    --------
    >>> tree = y_tree()
    >>> tree.dof, tree.tip_count, tree.parents, tree.has_limits
    (7, 2, (-1, 0, 0, 1, 2, 3, 4), False)
    >>> np.round(tree.end_effectors(np.zeros(7)), 12) + 0.0
    array([[ 0.7,  2. ,  0. ],
           [-0.8,  1.9,  0. ]])
    """
    unit1 = (np.sqrt(14.0) / 8.0, 1.0 / 8.0, 7.0 / 8.0)
    spec = [(-1, (0.0, -0.5, 0.0), (0, 0, 1)), (0, (0.0, 0.4, 0.0), (0, 0, 1)),
            (0, (0.0, 0.4, 0.0), (0, 0, 1)), (1, (0.5, 1.0, 0.0), (1, 0, 0)),
            (2, (-0.5, 1.0, 0.0), (1, 0, 0)), (3, (0.7, 1.3, 0.0), unit1),
            (4, (-0.8, 1.5, 0.0), unit1)]
    rest = np.array([p for _, p, _ in spec])
    joints = [Hinge(offset=tuple(rest[i] - (rest[parent] if parent >= 0 else 0.0)), axis=a,
                    limits=(-np.pi, np.pi) if limits else None)
              for i, (parent, _, a) in enumerate(spec)]
    tips = [(5, tuple(np.array([0.7, 2.0, 0.0]) - rest[5])),
            (6, tuple(np.array([-0.8, 1.9, 0.0]) - rest[6]))]
    return Tree(joints, [parent for parent, _, _ in spec], tips)


#: Every reference robot by name, each with its published limits.
ROBOTS = {"panda": panda, "puma560": puma560, "ur5": ur5, "stanford": stanford,
          "cobra600": cobra600, "iiwa14": iiwa14}

def reachable_goals(chain: Chain | Tree, n: int, seed: int) -> FloatArray:
    """n goals the chain can reach: goal = FK(Φ*) for seeded random poses Φ* within the
    limits (see :meth:`Chain.sample_phi`), shape (n, N); for a :class:`~lecture_lib.tree.Tree`
    the K end effectors of each pose, shape (n, K, 3).

    Examples
    --------
    >>> arm = panda()
    >>> goals = reachable_goals(arm, 3, seed=0)
    >>> goals.shape, bool(np.all(np.linalg.norm(goals - arm.base, axis=1) <= arm.reach))
    ((3, 3), True)
    """
    if not isinstance(chain, (Chain, Tree)):
        raise TypeError(f"chain must be a lecture_lib Chain or Tree, got {chain!r}")
    rng = np.random.default_rng(check_count("seed", seed, minimum=0))
    phis = chain.sample_phi(rng, check_count("n", n, minimum=1))
    if isinstance(chain, Tree):
        return chain.end_effectors(phis)
    return chain.end_effector(phis)
