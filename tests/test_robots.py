"""The reference robots against an independent forward kinematics, Chain.from_dh, and the
solver's success rates on them, measured by forward kinematics (never by the solver's flag).

The independent FK is written here from the published parameter tables, as plain 4x4
products: standard DH A_i = R_z(θ) T_z(d) T_x(a) R_x(α), modified (Craig) DH
A_i = R_x(α) T_x(a) R_z(θ) T_z(d), and for the iiwa 14 the URDF's chain of joint origins and
axis rotations. None of it calls the library.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

import lecture_lib as ll

DEG = np.pi / 180
INCH = 0.0254
PI = np.pi


# --- an independent forward kinematics ------------------------------------------------------
def Rz(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def Rx(alpha):
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def Tr(x, y, z):
    M = np.eye(4)
    M[:3, 3] = (x, y, z)
    return M


def R_about(axis, angle):
    """Rotation about a unit axis (Rodrigues), 4x4."""
    x, y, z = axis
    K = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0.0]])
    M = np.eye(4)
    M[:3, :3] += np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    return M


@dataclass(frozen=True)
class DHRow:
    """One DH joint: a hinge ("R", θ = φ + theta) or a slider ("P", d = φ + d)."""

    kind: str = "R"
    theta: float = 0.0
    d: float = 0.0
    a: float = 0.0
    alpha: float = 0.0


def dh_fk(rows, q, convention="standard", tool=None):
    """The product of DH matrices at joint values q, then a tool transform."""
    F = np.eye(4)
    for row, qi in zip(rows, q, strict=True):
        theta = row.theta + (qi if row.kind == "R" else 0.0)
        d = row.d + (qi if row.kind == "P" else 0.0)
        if convention == "standard":
            F = F @ Rz(theta) @ Tr(0, 0, d) @ Tr(row.a, 0, 0) @ Rx(row.alpha)
        else:
            F = F @ Rx(row.alpha) @ Tr(row.a, 0, 0) @ Rz(theta) @ Tr(0, 0, d)
    return F if tool is None else F @ tool


def urdf_fk(origins, axes, q, tool):
    """URDF revolute joints with zero-rotation origins: T(origin_i) R(axis_i, q_i) ... T(tool)."""
    F = np.eye(4)
    for r, a, qi in zip(origins, axes, q, strict=True):
        F = F @ Tr(*r) @ R_about(a, qi)
    return F @ Tr(*tool)


def log_angle(R):
    """The angle of a rotation, robust at 0 and π: atan2(sin θ, cos θ)."""
    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return float(np.arctan2(np.linalg.norm(w), 0.5 * (np.trace(R) - 1.0)))


def small_log(R):
    """The rotation vector of a rotation by a small angle: vee((R − Rᵀ)/2) = sin θ a."""
    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = np.linalg.norm(w)
    return w if s == 0 else w * (np.arcsin(min(s, 1.0)) / s)


# --- the published tables, written from the robots' sources ---------------------------------
@dataclass(frozen=True)
class Reference:
    fk: object  # q (M,) -> 4x4 end frame
    limits: tuple  # ((lo, hi), ...) per joint
    hinge: tuple  # True for a hinge
    rtb: str | None = None  # robotics-toolbox-python's model, if it has one


def _dh(rows, convention="standard", tool=None):
    return lambda q: dh_fk(rows, q, convention, tool)


PUMA560 = [DHRow(d=26.45 * INCH, alpha=PI / 2), DHRow(a=0.4318),
           DHRow(d=0.15005, a=0.0203, alpha=-PI / 2), DHRow(d=0.4318, alpha=PI / 2),
           DHRow(alpha=-PI / 2), DHRow()]
UR5 = [DHRow(d=0.089459, alpha=PI / 2), DHRow(a=-0.425), DHRow(a=-0.39225),
       DHRow(d=0.10915, alpha=PI / 2), DHRow(d=0.09465, alpha=-PI / 2), DHRow(d=0.0823)]
STANFORD = [DHRow(d=0.412, alpha=-PI / 2), DHRow(d=0.154, alpha=PI / 2),
            DHRow(kind="P", theta=-PI / 2, a=0.0203), DHRow(alpha=-PI / 2),
            DHRow(alpha=PI / 2), DHRow()]
COBRA600 = [DHRow(d=0.387, a=0.325), DHRow(a=0.275, alpha=PI), DHRow(kind="P"), DHRow()]
# Franka Emika's modified DH table (a, d, α per joint), then the flange 0.107 along z
PANDA = [DHRow(d=0.333), DHRow(alpha=-PI / 2), DHRow(d=0.316, alpha=PI / 2),
         DHRow(a=0.0825, alpha=PI / 2), DHRow(a=-0.0825, d=0.384, alpha=-PI / 2),
         DHRow(alpha=PI / 2), DHRow(a=0.088, alpha=PI / 2)]
# ROS-Industrial kuka_lbr_iiwa_support, lbr_iiwa_14_r820: joint origins, axes, tool0
IIWA14_ORIGINS = [(0, 0, 0), (-0.00043624, 0, 0.36), (0, 0, 0), (0.00043624, 0, 0.42),
                  (0, 0, 0), (0, 0, 0.4), (0, 0, 0)]
IIWA14_AXES = [(0, 0, 1), (0, 1, 0), (0, 0, 1), (0, -1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1)]

REFERENCES = {
    "puma560": Reference(_dh(PUMA560), tuple((lo * DEG, hi * DEG) for lo, hi in [
        (-160, 160), (-45, 225), (-225, 45), (-110, 170), (-100, 100), (-266, 266)]),
        (True,) * 6, "Puma560"),
    "ur5": Reference(_dh(UR5), ((-2 * PI, 2 * PI),) * 6, (True,) * 6, "UR5"),
    "stanford": Reference(_dh(STANFORD), (
        (-170 * DEG, 170 * DEG), (-170 * DEG, 170 * DEG), (12 * INCH, 50 * INCH),
        (-170 * DEG, 170 * DEG), (-90 * DEG, 90 * DEG), (-170 * DEG, 170 * DEG)),
        (True, True, False, True, True, True), "Stanford"),
    "cobra600": Reference(_dh(COBRA600), (
        (-50 * DEG, 50 * DEG), (-88 * DEG, 88 * DEG), (0.0, 0.21), (-2 * PI, 2 * PI)),
        (True, True, False, True), "Cobra600"),
    "panda": Reference(_dh(PANDA, "modified", Tr(0, 0, 0.107)), (
        (-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
        (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)), (True,) * 7, "Panda"),
    "iiwa14": Reference(lambda q: urdf_fk(IIWA14_ORIGINS, IIWA14_AXES, q, (0, 0, 0.126)), (
        (-2.9668, 2.9668), (-2.0942, 2.0942), (-2.9668, 2.9668), (-2.0942, 2.0942),
        (-2.9668, 2.9668), (-2.0942, 2.0942), (-3.0541, 3.0541)), (True,) * 7, None),
}
NAMES = sorted(REFERENCES)
SIX_OR_SEVEN = [name for name in NAMES if len(REFERENCES[name].limits) >= 6]



def poses(ref, n, seed):
    """n poses uniform within the published limits (not the library's sample_phi)."""
    lo, hi = np.array(ref.limits).T
    return np.random.default_rng(seed).uniform(lo, hi, size=(n, lo.size))


def test_the_tables_cover_every_reference_robot():
    assert set(ll.robots.ROBOTS) == set(REFERENCES)


# --- forward kinematics ----------------------------------------------------------------------
@pytest.mark.parametrize("name", NAMES)
def test_end_frame_matches_the_published_parameters(name):
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    qs = poses(ref, 200, seed=1)
    frames = chain.end_frame(qs)  # a batch
    assert frames.shape == (200, 4, 4)
    for q, F in zip(qs, frames, strict=True):
        expected = ref.fk(q)
        np.testing.assert_allclose(chain.end_frame(q), expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(F, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_end_effector_and_frame_up_to_a_fixed_tool_rotation(name):
    """Position exactly; orientation R_e(φ) = R_ref(φ) C with one constant C for all poses
    (for every robot but the Panda, C = I: that is the test above)."""
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    qs = poses(ref, 200, seed=2)
    expected = np.array([ref.fk(q) for q in qs])
    np.testing.assert_allclose(chain.end_effector(qs), expected[:, :3, 3], rtol=0, atol=1e-12)
    for q, T in zip(qs[:20], expected[:20], strict=True):
        np.testing.assert_allclose(chain.end_effector(q), T[:3, 3], rtol=0, atol=1e-12)
    frames = chain.end_frame(qs)
    C = expected[0, :3, :3].T @ frames[0, :3, :3]
    np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(expected[:, :3, :3] @ C, frames[:, :3, :3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(frames[:, 3], np.broadcast_to([0, 0, 0, 1.0], (200, 4)))


@pytest.mark.parametrize("name", NAMES)
def test_full_pose_jacobian_matches_finite_differences_of_the_published_fk(name):
    """Position rows vs central differences of the position; orientation rows vs the log map
    of R(φ + h) R(φ − h)ᵀ / 2h, the angular velocity per unit φᵢ."""
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    h = 1e-6
    qs = poses(ref, 30, seed=3)
    Js = chain.jacobian(qs, orientation=True)
    assert Js.shape == (30, 6, chain.dof)
    for q, J_batch in zip(qs, Js, strict=True):
        J = chain.jacobian(q, orientation=True)
        assert J.shape == (6, chain.dof)
        np.testing.assert_allclose(J_batch, J, rtol=0, atol=1e-12)
        np.testing.assert_allclose(chain.jacobian(q), J[:3], rtol=0, atol=1e-12)
        for i in range(chain.dof):
            step = np.zeros(chain.dof)
            step[i] = h
            plus, minus = ref.fk(q + step), ref.fk(q - step)
            np.testing.assert_allclose(J[:3, i], (plus[:3, 3] - minus[:3, 3]) / (2 * h),
                                       rtol=0, atol=1e-8)
            omega = small_log(plus[:3, :3] @ minus[:3, :3].T) / (2 * h)
            np.testing.assert_allclose(J[3:, i], omega, rtol=0, atol=1e-8)
        # a slider turns nothing
        assert np.all(J[3:, ~np.array(ref.hinge)] == 0.0)


@pytest.mark.parametrize("name", NAMES)
def test_frame_and_jacobian_is_one_pass_of_both(name):
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    qs = poses(ref, 10, seed=4)
    T, J = chain.frame_and_jacobian(qs)
    np.testing.assert_allclose(T, chain.end_frame(qs), rtol=0, atol=1e-15)
    np.testing.assert_allclose(J, chain.jacobian(qs, orientation=True), rtol=0, atol=1e-15)
    e, Jp = chain.fk_and_jacobian(qs[0])
    np.testing.assert_allclose(e, chain.end_effector(qs[0]), rtol=0, atol=1e-15)
    np.testing.assert_allclose(Jp, chain.jacobian(qs[0]), rtol=0, atol=1e-15)


@pytest.mark.parametrize("name", NAMES)
def test_robotics_toolbox_agrees(name):
    rtb = pytest.importorskip("roboticstoolbox")
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    model = rtb.models.URDF.LBR() if ref.rtb is None else getattr(rtb.models.DH, ref.rtb)()
    if ref.rtb is not None:
        model.tool = np.eye(4)  # the Panda's model carries a gripper; the flange is ours
    if ref.rtb is None:
        given = list(np.asarray(model.qlim).T)
    else:  # a DH link without qlim gets the toolbox's default: compare the published ones
        given = [link.qlim for link in model.links]
    for theirs, ours in zip(given, ref.limits, strict=True):
        if theirs is not None:
            np.testing.assert_allclose(theirs, ours, rtol=0, atol=1e-12)
    for q in poses(ref, 20, seed=5):
        T = np.asarray(model.fkine(q).A)
        ours = chain.end_frame(q)
        np.testing.assert_allclose(ours[:3, 3], T[:3, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(ref.fk(q), T, rtol=0, atol=1e-12)  # our table is theirs
        # J0 = [v; ω] in the world frame; a fixed tool rotation does not change ω
        J0 = np.asarray(model.jacob0(q))
        np.testing.assert_allclose(chain.jacobian(q, orientation=True), J0, rtol=0, atol=1e-12)


# --- Chain.from_dh ---------------------------------------------------------------------------
def random_table(rng, M):
    rows, dicts = [], []
    for _ in range(M):
        kind = "R" if rng.random() < 0.7 else "P"
        a, alpha, fixed, offset = rng.normal(), rng.uniform(-PI, PI), rng.uniform(-PI, PI), \
            rng.normal()
        if kind == "R":
            d = rng.normal()
            rows.append(DHRow("R", theta=offset, d=d, a=a, alpha=alpha))
            dicts.append({"d": d, "a": a, "alpha": alpha, "offset": offset})
        else:
            rows.append(DHRow("P", theta=fixed, d=offset, a=a, alpha=alpha))
            dicts.append({"kind": "P", "theta": fixed, "a": a, "alpha": alpha,
                          "offset": offset})
    return rows, dicts


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(8))
def test_from_dh_matches_the_dh_product_for_random_tables(convention, seed):
    rng = np.random.default_rng(seed)
    M = int(rng.integers(1, 8))
    rows, table = random_table(rng, M)
    chain = ll.Chain.from_dh(table, convention=convention)
    assert chain.dof == M
    assert chain.is_hinge.tolist() == [row.kind == "R" for row in rows]
    for q in rng.uniform(-2, 2, size=(20, M)):
        expected = dh_fk(rows, q, convention)
        np.testing.assert_allclose(chain.end_frame(q), expected, rtol=0, atol=1e-12)
        J = chain.jacobian(q, orientation=True)
        h = 1e-6
        for i in range(M):
            step = np.zeros(M)
            step[i] = h
            plus, minus = dh_fk(rows, q + step, convention), dh_fk(rows, q - step, convention)
            np.testing.assert_allclose(J[:3, i], (plus[:3, 3] - minus[:3, 3]) / (2 * h),
                                       atol=1e-7)
            np.testing.assert_allclose(J[3:, i], small_log(plus[:3, :3] @ minus[:3, :3].T)
                                       / (2 * h), atol=1e-7)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_from_dh_tip_as_a_point_and_as_a_tool_frame(convention, rng):
    rows, table = random_table(rng, 5)
    point = rng.normal(size=3)
    tool = R_about(np.array([1.0, 2.0, 2.0]) / 3.0, 0.7) @ Tr(*rng.normal(size=3))
    at_point = ll.Chain.from_dh(table, convention=convention, tip=point)
    with_tool = ll.Chain.from_dh(table, convention=convention, tip=tool)
    for q in rng.uniform(-2, 2, size=(10, 5)):
        F = dh_fk(rows, q, convention)
        np.testing.assert_allclose(at_point.end_effector(q), (F @ Tr(*point))[:3, 3],
                                   atol=1e-12)
        np.testing.assert_allclose(at_point.end_frame(q)[:3, :3], F[:3, :3], atol=1e-12)
        np.testing.assert_allclose(with_tool.end_frame(q), F @ tool, atol=1e-12)


def test_from_dh_sliders_and_limits():
    table = [{"d": 0.5, "limits": (-1.0, 1.0)},
             {"kind": "P", "theta": PI / 2, "a": 0.2, "limits": (0.1, 0.4)},
             {"a": 0.3}]
    chain = ll.Chain.from_dh(table)
    assert chain.is_hinge.tolist() == [True, False, True]
    assert chain.lower.tolist() == [-1.0, 0.1, -np.inf]
    assert chain.upper.tolist() == [1.0, 0.4, np.inf]
    assert isinstance(chain.joints[1], ll.Slider)
    # the slider's column is its axis, a unit vector, and it moves e by exactly its travel
    q = np.array([0.3, 0.25, -0.4])
    e0 = chain.end_effector(q)
    e1 = chain.end_effector(q + np.array([0.0, 0.1, 0.0]))
    np.testing.assert_allclose(np.linalg.norm(e1 - e0), 0.1, atol=1e-12)
    np.testing.assert_allclose(chain.jacobian(q)[:, 1], (e1 - e0) / 0.1, atol=1e-12)
    # the limits argument overrides the rows'
    other = ll.Chain.from_dh(table, limits=[None, (0.0, 2.0), (-3.0, 3.0)])
    assert other.lower.tolist() == [-np.inf, 0.0, -3.0]
    assert other.upper.tolist() == [np.inf, 2.0, 3.0]


def test_from_dh_two_link_arm_is_the_planar_arm(rng):
    arm, planar = ll.Chain.from_dh([{"a": 1.0}, {"a": 0.5}]), ll.planar_arm([1.0, 0.5])
    for q in rng.uniform(-PI, PI, size=(20, 2)):
        np.testing.assert_allclose(arm.end_effector(q)[:2], planar.end_effector(q), atol=1e-12)
        np.testing.assert_allclose(arm.end_frame(q), planar.end_frame(q), atol=1e-12)


@pytest.mark.parametrize("table, kwargs, error, words", [
    ([], {}, ValueError, "table"),
    ("a=1", {}, TypeError, "table"),
    ({"a": 1.0}, {}, TypeError, "table"),
    (5, {}, TypeError, "table"),
    ([{"a": 1.0}, 3], {}, TypeError, "table[1]"),
    ([{"a": 1.0, "lenght": 2.0}], {}, ValueError, "lenght"),
    ([{"a": float("nan")}], {}, ValueError, "table[0]['a']"),
    ([{"d": float("inf")}], {}, ValueError, "table[0]['d']"),
    ([{"alpha": "pi"}], {}, TypeError, "table[0]['alpha']"),
    ([{"alpha": 1j}], {}, TypeError, "table[0]['alpha']"),
    ([{"a": 10**400}], {}, ValueError, "table[0]['a']"),
    ([{"kind": "X"}], {}, ValueError, "kind"),
    ([{"kind": "r"}], {}, ValueError, "kind"),
    ([{"a": 1.0}], {"convention": "craig"}, ValueError, "convention"),
    ([{"a": 1.0}], {"limits": [(0, 1), (0, 1)]}, ValueError, "limits"),
    ([{"a": 1.0}], {"limits": 5}, ValueError, "limits"),
    ([{"a": 1.0, "limits": (2.0, 1.0)}], {}, ValueError, "limits"),
    ([{"a": 1.0, "limits": "wide"}], {}, TypeError, "limits"),
    ([{"a": 1.0}], {"tip": np.ones((4, 4))}, ValueError, "tip"),
    ([{"a": 1.0}], {"tip": (1.0, 2.0)}, ValueError, "tip"),
    ([{"a": 1.0}], {"tip": np.eye(3)}, ValueError, "tip"),
])
def test_from_dh_rejects_bad_tables_naming_what_is_wrong(table, kwargs, error, words):
    with pytest.raises(error) as info:
        ll.Chain.from_dh(table, **kwargs)
    assert words in str(info.value)


@pytest.mark.parametrize("row", [{"theta": 0.5, "a": 1.0}, {"kind": "P", "d": 0.5}])
def test_from_dh_does_not_drop_a_parameter_it_was_given(row):
    with pytest.raises(ValueError, match=r"theta|'d'"):
        ll.Chain.from_dh([row])


# --- limits ----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", NAMES)
def test_every_robot_has_its_published_limits(name):
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    assert chain.has_limits
    assert chain.is_hinge.tolist() == list(ref.hinge)
    lo, hi = np.array(ref.limits).T
    np.testing.assert_allclose(chain.lower, lo, rtol=0, atol=1e-12)
    np.testing.assert_allclose(chain.upper, hi, rtol=0, atol=1e-12)
    assert np.all(np.isfinite(chain.lower)) and np.all(np.isfinite(chain.upper))


@pytest.mark.parametrize("name", NAMES)
def test_sample_phi_stays_inside_the_limits_and_fills_them(name):
    chain = ll.robots.ROBOTS[name]()
    phis = chain.sample_phi(np.random.default_rng(6), 20000)
    assert phis.shape == (20000, chain.dof)
    assert np.all(phis >= chain.lower) and np.all(phis <= chain.upper)
    assert chain.within_limits(phis)
    span = chain.upper - chain.lower
    assert np.all(phis.min(axis=0) < chain.lower + 0.01 * span)
    assert np.all(phis.max(axis=0) > chain.upper - 0.01 * span)
    one = chain.sample_phi(np.random.default_rng(6))
    assert one.shape == (chain.dof,) and chain.within_limits(one)


@pytest.mark.parametrize("name", NAMES)
def test_reachable_goals_are_fk_of_poses_within_the_limits(name):
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    goals = ll.robots.reachable_goals(chain, 50, seed=7)
    np.testing.assert_array_equal(goals, ll.robots.reachable_goals(chain, 50, seed=7))
    assert not np.array_equal(goals, ll.robots.reachable_goals(chain, 50, seed=8))
    phis = chain.sample_phi(np.random.default_rng(7), 50)
    np.testing.assert_allclose(goals, [ref.fk(q)[:3, 3] for q in phis], atol=1e-12)
    assert np.all(np.linalg.norm(goals - chain.base, axis=1) <= chain.reach)


# --- success rates, measured by FK and within the limits -------------------------------------
TOL = 1e-6
N_POSITION, N_POSE = 1000, 500


def reached_positions(ref, phis, goals):
    e = np.array([ref.fk(q)[:3, 3] for q in phis])
    return np.linalg.norm(e - goals, axis=1) <= TOL


def tool_rotation(ref, chain):
    """C with R_e(φ) = R_ref(φ) C: I for every robot but the Panda (whose constancy
    test_end_effector_and_frame_up_to_a_fixed_tool_rotation checks)."""
    q = np.zeros(chain.dof)
    C = np.eye(4)
    C[:3, :3] = ref.fk(q)[:3, :3].T @ chain.end_frame(q)[:3, :3]
    return C


def reached_frames(ref, phis, frames, C):
    ok = []
    for q, G in zip(phis, frames, strict=True):
        F = ref.fk(q) @ C
        ok.append(np.linalg.norm(F[:3, 3] - G[:3, 3]) <= TOL
                  and log_angle(G[:3, :3] @ F[:3, :3].T) <= TOL)
    return np.array(ok)


def within(ref, phis):
    lo, hi = np.array(ref.limits).T
    return np.all((phis >= lo) & (phis <= hi), axis=-1)


@pytest.mark.parametrize("name", NAMES)
def test_default_solver_reaches_995_permille_of_reachable_positions(name):
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    goals = ll.robots.reachable_goals(chain, N_POSITION, seed=11)
    rs = ll.solve_ik_batch(chain, goals)
    assert np.all(within(ref, rs.phi))
    reached = reached_positions(ref, rs.phi, goals)
    assert reached.mean() >= 0.995, f"{name}: {reached.mean():.2%} of position goals"
    # a few single solves: the same answers as the batch
    for b in range(0, N_POSITION, 200):
        r = ll.solve_ik(chain, goals[b])
        assert (r.status, r.iterations, r.restarts) == (rs.status[b], rs.iterations[b],
                                                        rs.restarts[b])
        np.testing.assert_allclose(r.phi, rs.phi[b], rtol=0, atol=1e-9)
        assert np.all(within(ref, r.phis))
        assert reached_positions(ref, [r.phi], goals[b:b + 1])[0] == reached[b]


@pytest.mark.parametrize("name", SIX_OR_SEVEN)
def test_default_solver_reaches_99_percent_of_reachable_full_poses(name):
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    frames = chain.end_frame(chain.sample_phi(np.random.default_rng(12), N_POSE))
    rs = ll.solve_ik_batch(chain, frames, tol=TOL, angle_tol=TOL)
    assert np.all(within(ref, rs.phi))
    C = tool_rotation(ref, chain)
    reached = reached_frames(ref, rs.phi, frames, C)
    assert reached.mean() >= 0.99, f"{name}: {reached.mean():.2%} of full-pose goals"
    for b in range(0, N_POSE, 125):
        r = ll.solve_ik(chain, frames[b], tol=TOL, angle_tol=TOL)
        assert (r.status, r.iterations, r.restarts) == (rs.status[b], rs.iterations[b],
                                                        rs.restarts[b])
        np.testing.assert_allclose(r.phi, rs.phi[b], rtol=0, atol=1e-9)
        assert np.all(within(ref, r.phis))
        assert reached_frames(ref, [r.phi], frames[b:b + 1], C)[0] == reached[b]


@pytest.mark.parametrize("name", NAMES)
def test_history_stays_within_the_limits(name):
    ref, chain = REFERENCES[name], ll.robots.ROBOTS[name]()
    goals = ll.robots.reachable_goals(chain, 40, seed=13)
    for r in ll.solve_ik_batch(chain, goals, restarts=3):
        assert np.all(within(ref, r.phis))
        assert r.phis.shape == (r.iterations + 1, chain.dof)


@pytest.mark.parametrize("name, pose", [("puma560", False), ("ur5", True), ("panda", True)])
def test_restarts_zero_is_one_plain_descent(name, pose):
    chain = ll.robots.ROBOTS[name]()
    rng = np.random.default_rng(14)
    goals = (chain.end_frame(chain.sample_phi(rng, 200)) if pose
             else ll.robots.reachable_goals(chain, 200, seed=14))
    plain = ll.solve_ik_batch(chain, goals, restarts=0, max_iter=50)
    assert np.all(plain.restarts == 0)
    assert np.all(plain.iterations <= 50)
    default = ll.solve_ik_batch(chain, goals, max_iter=50)
    needed = np.isin(plain.status, ["stalled", "max_iter"])
    assert needed.any(), "the plain loop should leave some goals for restarts to rescue"
    assert np.all(default.restarts[needed] >= 1)
    # where the first descent ended otherwise, restarts change nothing
    same = ~needed
    assert np.all(default.restarts[same] == 0)
    np.testing.assert_array_equal(default.iterations[same], plain.iterations[same])
    np.testing.assert_array_equal(default.phi[same], plain.phi[same])
    for b in np.flatnonzero(needed)[:3]:
        r = ll.solve_ik(chain, goals[b], restarts=0, max_iter=50)
        assert r.restarts == 0 and r.iterations <= 50
        assert len(r.phis) == r.iterations + 1 and r.status == plain.status[b]
        np.testing.assert_array_equal(r.phis[0], ll.ik.default_phi0(chain))
