"""The "comparing solvers" plot helpers hold exactly the data they were given."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib import analysis, plotting


@pytest.fixture
def ax():
    fig, ax = plt.subplots()
    yield ax
    plt.close(fig)


def test_convergence_curves_hold_the_errors(ax, rng):
    arm = ll.planar_arm([1.0, 1.0])
    goal = arm.end_effector(arm.sample_phi(rng))
    results = {m: ll.solve_ik(arm, goal, phi0=[0.3, 0.4], method=m) for m in ll.ik.METHODS}
    lines = plotting.draw_convergence(ax, {m: r.errors for m, r in results.items()}, tol=1e-6)
    for m, r in results.items():
        x, y = lines[m].get_data()
        np.testing.assert_array_equal(y, r.errors)
        np.testing.assert_array_equal(x, np.arange(r.iterations + 1))
        assert lines[m].get_color() == plotting.METHOD_COLORS[m]
    assert lines["tol"].get_ydata()[0] == 1e-6
    assert ax.get_yscale() == "log"


def test_convergence_with_common_x_and_update(ax):
    x = np.array([1e-1, 1e-2, 1e-3])
    lines = plotting.draw_convergence(ax, {"a": [1.0, 2.0, 3.0], "b": [4.0, 5.0, 6.0]}, x=x,
                                      xscale="log", colors={"a": "red"},
                                      styles={"b": {"linewidth": 6.0, "linestyle": "--"}})
    np.testing.assert_array_equal(lines["b"].get_xdata(), x)
    assert lines["b"].get_linewidth() == 6.0 and lines["b"].get_linestyle() == "--"
    assert ax.get_xscale() == "log"
    assert lines["a"].get_color() == "red"
    plotting.update_convergence(lines, {"a": [9.0, 8.0]})
    np.testing.assert_array_equal(lines["a"].get_xdata(), [0.0, 1.0])
    np.testing.assert_array_equal(lines["a"].get_ydata(), [9.0, 8.0])
    np.testing.assert_array_equal(lines["b"].get_ydata(), [4.0, 5.0, 6.0])


def test_comparison_bars_hold_the_table(ax, rng):
    table = {g: {m: float(v) for m, v in zip(["dls", "pinv", "ccd"], rng.uniform(0, 100, 3),
                                             strict=True)}
             for g in ["2-link", "6-link"]}
    del table["6-link"]["pinv"]
    bars = plotting.draw_comparison(ax, table, ylabel="success %", wrap=6)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["2-link", "6-link"]
    assert set(bars) == {(g, m) for g in table for m in table[g]}
    for (g, m), bar in bars.items():
        assert bar.get_height() == pytest.approx(table[g][m])
    # within a group, bars sit side by side in the order of the methods
    assert bars["2-link", "dls"].get_x() < bars["2-link", "pinv"].get_x()
    assert bars["2-link", "ccd"].get_x() < bars["6-link", "dls"].get_x()
    # each group's bars are centred on its tick
    for i, g in enumerate(table):
        centres = [bars[g, m].get_x() + bars[g, m].get_width() / 2 for m in table[g]]
        assert np.mean(centres) == pytest.approx(i)


@pytest.mark.parametrize("method", ["inverse", "transpose", "pinv", "dls", "ccd"])
def test_basins_image_is_what_solve_ik_batch_gives(ax, method):
    arm = ll.planar_arm([1.0, 1.0])
    goal = np.array([1.2, 0.8])
    phi1s = np.linspace(-np.pi, np.pi, 7)
    phi2s = np.linspace(-np.pi, np.pi, 5)
    P1, P2 = np.meshgrid(phi1s, phi2s)
    starts = np.column_stack([P1.ravel(), P2.ravel()])
    rs = ll.solve_ik_batch(arm, np.tile(goal, (starts.shape[0], 1)), phi0=starts, method=method)
    image = plotting.draw_basins(ax, rs, (5, 7), (-np.pi, np.pi, -np.pi, np.pi))["image"]
    got = np.asarray(image.get_array())
    assert got.shape == (5, 7)
    for k, start in enumerate(starts):
        i, j = divmod(k, 7)
        assert (P1[i, j], P2[i, j]) == tuple(start)  # row = φ2, column = φ1
        r = ll.solve_ik(arm, goal, phi0=start, method=method)
        if r.status == "converged":
            assert got[i, j] == (1 if np.sin(r.phi[1]) > 0 else 0)
            np.testing.assert_allclose(arm.end_effector(r.phi), goal, atol=1e-6)
        else:
            name = plotting.BASIN_CLASSES[got[i, j]][0]
            assert name == r.status


def test_comparison_wraps_long_group_names(ax):
    plotting.draw_comparison(ax, {"Panda + limits": {"dls": 90.0}}, wrap=8, legend=False)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["Panda +\nlimits"]


def test_basin_classes_name_the_labels_of_analysis():
    assert plotting.basin_labels is analysis.basin_labels  # the notebooks' old name
    assert [name for name, _ in plotting.BASIN_CLASSES] == list(analysis.BASIN_NAMES)


def test_basin_legend_lists_every_class(ax):
    out = plotting.draw_basin_legend(ax)
    texts = [t.get_text() for t in out["legend"].get_texts()]
    assert texts == [name for name, _ in plotting.BASIN_CLASSES]
    assert not ax.axison
