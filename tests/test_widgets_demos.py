"""The demos of notebooks 10 and 11, driven as a student drives them (``demo.set``): what
their artists hold is checked against the filter, the solver and FK computed here."""

import ipywidgets
import matplotlib.pyplot as plt
import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib import analysis, plotting, widgets
from lecture_lib.widgets import methods

ARM2 = ll.planar_arm([1.0, 1.0])
ARM3 = ll.planar_arm([1.0, 0.8, 0.6])
GOAL = np.array([1.2, 0.8])


def xy(line):
    return np.column_stack(line.get_data()).astype(float)


@pytest.fixture(scope="module")
def dls():
    d = widgets.dls_demo()
    yield d
    plt.close(d.fig)


@pytest.fixture(scope="module")
def ccd():
    d = widgets.ccd_demo()
    yield d
    plt.close(d.fig)


@pytest.fixture(scope="module")
def basins():
    d = widgets.basins_demo(resolution=51)
    yield d
    plt.close(d.fig)


# --- the log slider ---------------------------------------------------------------------------
def test_log_slider_snaps_to_its_grid_and_checks_its_range():
    s = widgets.log_slider("lam", 0.3, 1e-3, 1.0)
    assert isinstance(s, ipywidgets.FloatLogSlider) and "ik-lam" in s._dom_classes
    assert (s.min, s.max, s.step) == (-3.0, 0.0, 0.05)
    assert s.value == pytest.approx(10 ** -0.5)  # 0.3 is not on the grid: its nearest point
    with pytest.raises(ValueError, match="'lam'"):
        widgets.log_slider("lam", 2.0, 1e-3, 1.0)
    with pytest.raises(ValueError, match="positive"):
        widgets.log_slider("lam", 0.1, 0.0, 1.0)


# --- dls_demo -------------------------------------------------------------------------------
def test_dls_demo_has_a_log_slider_for_lambda(dls):
    lam = dls.controls["lam"]
    assert isinstance(lam, ipywidgets.FloatLogSlider) and "ik-lam" in lam._dom_classes
    assert 10 ** lam.min <= lam.value <= 10 ** lam.max
    assert list(dls.controls) == ["lam"] and dls.plays == {}


@pytest.mark.parametrize("lam", [0.001, 0.01, 10 ** -1.5, 0.1, 10 ** -0.5, 1.0])
def test_dls_filter_curve_cap_and_marks_are_the_filter_at_lambda(dls, lam):
    dls.set(lam=lam)
    f = dls.artists["filter"]
    s, gain = f["filter"].get_data()
    np.testing.assert_allclose(gain, s / (s**2 + lam**2), rtol=1e-12)
    np.testing.assert_allclose(xy(f["inverse"])[:, 1], 1.0 / s)
    np.testing.assert_allclose(f["cap"].get_ydata(), [1 / (2 * lam)] * 2)
    assert float(np.max(gain)) <= 1 / (2 * lam) * (1 + 1e-12)
    sigmas = np.linalg.svd(ARM2.jacobian([0.0, 0.0]), compute_uv=False)  # the stretched arm
    assert sigmas[1] < 1e-12  # singular: its σ₂ = 0 is not drawn on the log axis
    np.testing.assert_allclose(xy(f["sigmas"]), [[sigmas[0], sigmas[0] / (sigmas[0]**2 + lam**2)]])
    assert f"λ = {lam:.3g}" in dls.readout.value


@pytest.mark.parametrize("lam", [0.001, 0.01, 0.1, 10 ** -0.5, 1.0])
def test_dls_path_is_the_solvers_and_its_largest_step_keeps_the_bound(dls, lam):
    dls.set(lam=lam)
    r = ll.solve_ik(ARM2, GOAL, phi0=[0.0, 0.0], method="dls", damping=lam, restarts=0)
    state = dls.state
    np.testing.assert_array_equal(state["result"].phis, r.phis)
    np.testing.assert_allclose(xy(dls.artists["path"]),
                               [ARM2.end_effector(p) for p in r.phis])
    np.testing.assert_allclose(xy(dls.artists["chain"]["links"]),
                               ARM2.joint_positions(r.phis[-1]))
    faint = xy(dls.artists["iterations"])  # one arm per inner iterate, NaN between
    assert np.sum(np.isnan(faint[:, 0])) == r.iterations - 1
    steps = np.linalg.norm(np.diff(r.phis, axis=0), axis=1)
    k = int(np.argmax(steps))
    assert state["largest"] == k + 1
    de = GOAL - ARM2.end_effector(r.phis[k])
    de = de * min(1.0, 0.5 / np.linalg.norm(de))  # clamped to max_step = reach / 4 = 0.5
    bound = np.linalg.norm(de) / (2 * lam)
    assert state["bound"] == pytest.approx(bound)
    assert steps.max() <= bound + 1e-12  # ‖ΔΦ‖ ≤ ‖Δe‖/(2λ), every λ
    sigmas = np.linalg.svd(ARM2.jacobian(r.phis[k]), compute_uv=False)
    sigmas = sigmas[sigmas > 1e-12]  # a σ = 0 (λ = 1: the largest step is the first) is not drawn
    np.testing.assert_allclose(xy(dls.artists["before"]),
                               np.column_stack([sigmas, sigmas / (sigmas**2 + lam**2)]))
    np.testing.assert_allclose(xy(dls.artists["largest"]["links"]),
                               ARM2.joint_positions(r.phis[k]))
    text = dls.readout.value
    assert f"{r.status} after {r.iterations} iterations" in text
    assert f"largest ‖ΔΦ‖ = {steps.max():.3f} rad (step {k + 1})" in text
    assert f"first step ‖ΔΦ‖ = {steps[0]:.3f} rad" in text


def test_dls_demo_numbers_of_notebook_10(dls):
    """The numbers notebook 10's text quotes from this demo."""
    dls.set(lam=0.01)
    s = dls.state
    assert (s["largest"], round(float(s["steps"].max()), 3)) == (2, 10.879)
    assert round(float(s["sigmas_before"][1]), 3) == 0.032
    assert round(float(s["gains_before"][1]), 1) == 28.8
    dls.set(lam=1.0)
    assert (dls.state["result"].iterations, dls.state["largest"]) == (55, 1)


def test_dls_demo_on_a_redundant_arm_and_at_the_goal():
    d = widgets.dls_demo(ARM3, goal=(1.0, 1.0), phi0=[0.4, 0.5, 0.6], lam=0.3)
    assert d.controls["lam"].value == pytest.approx(10 ** -0.5)
    sigmas = np.linalg.svd(ARM3.jacobian([0.4, 0.5, 0.6]), compute_uv=False)
    assert len(d.artists["filter"]["sigmas"].get_xdata()) == 2
    np.testing.assert_allclose(d.artists["filter"]["sigmas"].get_xdata(), sigmas)
    at_goal = widgets.dls_demo(goal=ARM2.end_effector([0.3, 0.4]), phi0=[0.3, 0.4])
    assert at_goal.state["largest"] is None and "no step" in at_goal.readout.value
    plt.close(d.fig)
    plt.close(at_goal.fig)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"lam": 0.0}, ValueError, "lam"),
    ({"lam": 2.0}, ValueError, "lam"),
    ({"lam": "0.1"}, TypeError, "lam"),
    ({"goal": (1.0, 2.0, 3.0)}, ValueError, "goal"),
    ({"phi0": [0.0]}, ValueError, "phi0"),
    ({"max_iter": 0}, ValueError, "max_iter"),
    ({"chain": ll.robots.panda()}, ValueError, "planar"),
])
def test_dls_demo_rejects_bad_arguments(kwargs, error, match):
    with pytest.raises(error, match=match):
        widgets.dls_demo(**kwargs)


# --- ccd_demo -------------------------------------------------------------------------------
def ccd_by_hand(chain, phi, goal, sweeps):
    """Notebook 10's own CCD: joint M to 1, each turned by the angle from d_e to d_g."""
    poses = [np.array(phi, dtype=float)]
    for _ in range(sweeps):
        for i in reversed(range(chain.dof)):
            points = chain.joint_positions(poses[-1])
            d_e, d_g = points[-1] - points[i], goal - points[i]
            turn = np.arctan2(d_e[0] * d_g[1] - d_e[1] * d_g[0], d_e @ d_g)
            poses.append(poses[-1] + turn * np.eye(chain.dof)[i])
    return np.array(poses)


def test_ccd_turns_are_the_solvers_sweeps():
    poses = methods.ccd_turns(ARM3, [0.4, 0.5, 0.6], GOAL, sweeps=3)
    r = ll.solve_ik(ARM3, GOAL, phi0=[0.4, 0.5, 0.6], method="ccd", max_iter=3, tol=1e-12,
                    restarts=0)
    np.testing.assert_array_equal(poses[::3], r.phis)  # each sweep's end: the solver's pose
    np.testing.assert_allclose(poses, ccd_by_hand(ARM3, [0.4, 0.5, 0.6], GOAL, 3),
                               atol=1e-12)


def test_ccd_demo_step_is_a_scrubber_with_play(ccd):
    step = ccd.controls["step"]
    assert isinstance(step, ipywidgets.IntSlider) and "ik-step" in step._dom_classes
    assert (step.min, step.max) == (0, 9) and "step" in ccd.plays


@pytest.mark.parametrize("turn", range(10))
def test_ccd_demo_draws_each_turn(ccd, turn):
    ccd.set(step=turn)
    poses = ccd_by_hand(ARM3, [0.4, 0.5, 0.6], GOAL, 3)
    tips = np.array([ARM3.end_effector(p) for p in poses])
    np.testing.assert_allclose(xy(ccd.artists["chain"]["links"]),
                               ARM3.joint_positions(poses[turn]), atol=1e-12)
    np.testing.assert_allclose(xy(ccd.artists["path"]), tips[: turn + 1], atol=1e-12)
    error = np.linalg.norm(GOAL - tips[turn])
    np.testing.assert_allclose(xy(ccd.artists["current"]), [[turn, error]])
    text = ccd.readout.value
    assert f"|g − e| = {error:.3f}" in text and f"turn {turn} of 9" in text
    wrapped = ccd.state["phi"] if turn == 0 else analysis.wrap_angles(poses[turn])
    assert np.all((-np.pi < wrapped) & (wrapped <= np.pi))
    if turn == 0:
        assert ccd.state["joint"] is None and len(xy(ccd.artists["d_e"])) == 0
        return
    i = 2 - (turn - 1) % 3  # joint 3, 2, 1, then again
    assert ccd.state["joint"] == i + 1 and f"joint {i + 1} turned" in text
    moved = np.flatnonzero(poses[turn] != poses[turn - 1])
    assert set(moved) <= {i}  # one joint only
    assert ccd.state["dphi"] == pytest.approx(poses[turn, i] - poses[turn - 1, i])
    pivot = ARM3.joint_positions(poses[turn - 1])[i]
    np.testing.assert_allclose(xy(ccd.artists["joint"]), [pivot], atol=1e-12)
    np.testing.assert_allclose(xy(ccd.artists["d_e"]), [pivot, tips[turn - 1]], atol=1e-12)
    np.testing.assert_allclose(xy(ccd.artists["d_g"]), [pivot, GOAL], atol=1e-12)
    np.testing.assert_allclose(xy(ccd.artists["previous"]["links"]),
                               ARM3.joint_positions(poses[turn - 1]), atol=1e-12)
    # after the turn the tip lies on the ray d_g (a turn is exact for its joint)
    d_g, d_new = GOAL - pivot, tips[turn] - pivot
    assert abs(d_g[0] * d_new[1] - d_g[1] * d_new[0]) < 1e-9 and d_g @ d_new > 0


def test_ccd_demo_numbers_of_notebook_10(ccd):
    ccd.set(step=1)
    assert (ccd.state["joint"], round(ccd.state["dphi"], 3)) == (3, 2.422)
    ccd.set(step=3)
    assert round(ccd.state["error"], 3) == 0.255


@pytest.mark.parametrize("kwargs, error, match", [
    ({"sweeps": 0}, ValueError, "sweeps"),
    ({"sweeps": 2.5}, TypeError, "sweeps"),
    ({"step": 10}, ValueError, "step"),
    ({"goal": [1.0]}, ValueError, "goal"),
    ({"phi0": [0.0, 0.0]}, ValueError, "phi0"),
    ({"chain": ll.robots.panda()}, ValueError, "planar"),
])
def test_ccd_demo_rejects_bad_arguments(kwargs, error, match):
    with pytest.raises(error, match=match):
        widgets.ccd_demo(**kwargs)


# --- basins_demo ----------------------------------------------------------------------------
def test_basins_demo_controls(basins):
    assert list(basins.controls) == ["phi1", "phi2", "method"]
    for name in ("phi1", "phi2", "method"):
        assert f"ik-{name}" in basins.controls[name]._dom_classes
    assert list(basins.controls["method"].options) == list(ll.ik.METHODS)
    assert basins.goal_drag is not None


@pytest.mark.parametrize("method", ["inverse", "dls", "ccd"])
def test_basins_picture_is_the_batch_solve_of_the_grid(basins, method):
    basins.set(method=method)
    n = 51
    axis = np.linspace(-np.pi, np.pi, n)
    P1, P2 = np.meshgrid(axis, axis)
    rs = ll.solve_ik_batch(ARM2, np.tile(GOAL, (n * n, 1)),
                           phi0=np.column_stack([P1.ravel(), P2.ravel()]), method=method,
                           restarts=0)
    image = basins.artists["basins"]["image"]
    np.testing.assert_array_equal(image.get_array(),
                                  plotting.basin_labels(rs.status, rs.phi).reshape(n, n))
    assert basins.artists["title"].get_text() == method
    assert basins.artists["chain"]["links"].get_color() == plotting.METHOD_COLORS[method]


@pytest.mark.parametrize("click", [(0.31, -1.02), (-2.9, 2.95), (0.5, 0.05), (3.1, -3.1)])
def test_a_click_picks_the_start_on_the_grid(basins, click):
    basins.set(method="pinv")
    basins.goal_drag.press(*click)
    basins.goal_drag.release()
    h = 2 * np.pi / 50
    expected = np.round((np.array(click) + np.pi) / h) * h - np.pi  # the nearest grid point
    start = basins.state["start"]
    np.testing.assert_allclose(start, expected, atol=1e-9)
    cross_x, cross_y = basins.artists["cross"]
    np.testing.assert_allclose(cross_x.get_xdata(), [start[0]] * 2)
    np.testing.assert_allclose(cross_y.get_ydata(), [start[1]] * 2)
    np.testing.assert_allclose(xy(basins.artists["start_mark"]), [start])
    r = ll.solve_ik(ARM2, GOAL, phi0=start, method="pinv", restarts=0)
    np.testing.assert_array_equal(basins.state["result"].phis[0], start)  # the path's first pose
    np.testing.assert_array_equal(basins.state["result"].phis, r.phis)
    np.testing.assert_allclose(xy(basins.artists["start"]["links"]), ARM2.joint_positions(start))
    np.testing.assert_allclose(xy(basins.artists["path"]), [ARM2.end_effector(p) for p in r.phis])
    np.testing.assert_allclose(xy(basins.artists["end_mark"]), [analysis.wrap_angles(r.phi)])
    label = plotting.basin_labels([r.status], r.phi[None])[0]
    row, col = basins.state["pixel"]
    assert basins.state["label"] == label == basins.state["pixel_label"]
    assert basins.artists["basins"]["image"].get_array()[row, col] == label
    travel = np.linalg.norm(np.diff(r.phis, axis=0), axis=1).sum()
    assert basins.state["travel"] == pytest.approx(travel)
    text = basins.readout.value
    assert ll.analysis.BASIN_NAMES[label] in text and f"{travel:.2f} rad" in text
    assert f"{r.status} after {r.iterations} iterations" in text
    assert basins.controls["phi1"].value == pytest.approx(expected[0], abs=1e-9)


def test_basins_are_solved_once_per_method(monkeypatch):
    calls = []
    solve = methods.solve_ik_batch

    def counting(*args, **kwargs):
        calls.append(kwargs["method"])
        return solve(*args, **kwargs)

    monkeypatch.setattr(methods, "solve_ik_batch", counting)
    d = widgets.basins_demo(resolution=21, method="dls")
    for v in np.linspace(-3.0, 3.0, 7):
        d.set(phi1=v)
        d.set(phi2=-v)
    d.goal_drag.press(1.0, 1.0)
    d.goal_drag.drag(1.2, 0.9)
    d.goal_drag.release()
    assert calls == ["dls"]
    d.set(method="ccd")
    d.set(phi1=0.3)
    d.set(method="dls")
    d.set(method="ccd")
    assert calls == ["dls", "ccd"]
    plt.close(d.fig)


def test_basins_demo_numbers_of_notebook_11():
    """The default start, just beside the singular line: notebook 11's text quotes these."""
    d = widgets.basins_demo()
    assert d.state["start"] == pytest.approx([16 * np.pi / 100, 2 * np.pi / 100])
    assert d.state["result"].method == "inverse" and d.state["label"] == 1
    assert d.artists["basins"]["image"].get_array().shape == (201, 201)
    plt.close(d.fig)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"resolution": 200}, ValueError, "resolution"),
    ({"resolution": 5}, ValueError, "resolution"),
    ({"resolution": 51.0}, TypeError, "resolution"),
    ({"method": "newton"}, ValueError, "method"),
    ({"method": "sdls"}, ValueError, "method"),
    ({"phi1": 4.0}, ValueError, "phi1"),
    ({"phi2": float("nan")}, ValueError, "phi2"),
    ({"goal": (1.0, 1.0, 1.0)}, ValueError, "goal"),
    ({"chain": ARM3}, ValueError, "2-link"),
    ({"chain": ll.robots.panda()}, ValueError, "planar"),
])
def test_basins_demo_rejects_bad_arguments(kwargs, error, match):
    with pytest.raises(error, match=match):
        widgets.basins_demo(**kwargs)


# --- every new demo ------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["dls_demo", "ccd_demo", "basins_demo"])
def test_demo_is_exported_renders_and_adds_no_artists(name):
    make = getattr(widgets, name)
    assert name in widgets.__all__ and make.__doc__ and ">>> demo = " in make.__doc__
    demo = make()
    assert demo.png()[:8] == b"\x89PNG\r\n\x1a\n"
    before = [list(ax.get_children()) for ax in demo.fig.axes]
    for key, control in demo.controls.items():
        if isinstance(control, ipywidgets.ToggleButtons):
            demo.set(**{key: control.options[-1]})
        elif isinstance(control, ipywidgets.FloatLogSlider):
            demo.set(**{key: 10 ** control.min})
        else:
            demo.set(**{key: control.max})
    assert [list(ax.get_children()) for ax in demo.fig.axes] == before
    assert demo.alt_text().startswith(f"Interactive demo: {demo.title}. ")
    for ax in demo.fig.axes:  # every plot says what its axes are
        assert ax.get_xlabel() and ax.get_ylabel()
    plt.close(demo.fig)
