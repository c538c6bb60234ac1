"""Scalar calculus demos: the secant turning into the tangent, the descent toward f(x) = g,
and a point moving on a path with its velocity and acceleration."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import plotting
from .._validation import FloatArray
from ..analysis import path_derivatives
from ..derivatives import derivative
from ..descent import gradient_descent
from ..plotting import PALETTE
from .base import Demo, View, int_slider, iteration_axis_end, slider

ScalarFunction = Callable[[float], Any]


def _square(x: float) -> float:
    return x**2


def _twice(x: float) -> float:
    return 2.0 * x


def secant_demo(f: ScalarFunction | None = None, dfdx: ScalarFunction | None = None,
                x: float = 1.0, dx: float = 1.0, x_range: tuple[float, float] = (-1.0, 1.5),
                dx_range: tuple[float, float] = (0.01, 1.5), exact_label: str = "2x",
                title: str = "the secant turning into the tangent") -> Demo:
    """The secant through (x, f(x)) and (x + Δx, f(x + Δx)) turning into the tangent as Δx → 0.

    Parameters
    ----------
    f, dfdx : callable, optional
        The function and its exact derivative. Default: the lecture's f(x) = x², 2x.
    x, dx : float
        Initial slider values.
    x_range, dx_range : tuple of float
        Slider ranges (Δx > 0).
    exact_label : str
        How the readout names the exact derivative (``df/dx = <label>``).
    title : str

    Returns
    -------
    Demo
        Controls ``x``, ``dx``; artists ``curve``, ``secant`` (the two points),
        ``secant_line`` (the secant extended), ``rise_run``, ``tangent``;
        ``state`` holds ``quotient`` = Δf/Δx, ``exact`` = df/dx and ``error``.
    """
    curve = "f(x)"
    if f is None:
        f, dfdx, curve = _square, _twice, "f(x) = x²"
    func: ScalarFunction = f
    if dfdx is None:
        exact_label = "numerical"

        def dfdx(t: float) -> float:
            return derivative(func, t)

    slope: ScalarFunction = dfdx
    controls = {"x": slider("x", x, *x_range),
                "dx": slider("dx", dx, *dx_range, step=0.001, description="Δx",
                             readout_format=".3f")}
    lo, hi = x_range[0] - 0.5, x_range[1] + dx_range[1]
    fig, ax = plotting.new_figure(live=True, figsize=(6, 4))
    artists = {"curve": plotting.draw_function(ax, func, lo, hi)}
    artists["tangent"] = plotting.draw_tangent(ax, x, func(x), slope(x),
                                               label="tangent, slope df/dx")
    artists["rise_run"] = plotting.draw_rise_run(ax, func, x, dx)
    artists["secant_line"] = plotting.draw_secant_line(ax, func, x, dx)
    artists["secant"] = plotting.draw_secant(ax, func, x, dx, label="secant, slope Δf/Δx")
    ys = np.asarray(artists["curve"].get_ydata(), dtype=float)
    pad = 0.1 * (ys.max() - ys.min())
    ax.set(xlim=(lo, hi), ylim=(ys.min() - pad, ys.max() + pad), xlabel="x", ylabel="f(x)")
    ax.legend(loc="upper left")
    fig.tight_layout()

    def update(x: float, dx: float) -> View:
        exact = float(slope(x))
        plotting.update_secant(artists["secant"], func, x, dx)
        quotient = plotting.update_secant_line(artists["secant_line"], func, x, dx)  # Δf/Δx
        plotting.update_rise_run(artists["rise_run"], func, x, dx)
        plotting.update_tangent(artists["tangent"], x, func(x), exact)
        error = quotient - exact
        return (f"Δx = {dx:.3f} &nbsp; Δf/Δx = {quotient:.4f} &nbsp; "
                f"df/dx = {exact_label} = {exact:.4f} &nbsp; error = {error:.4f}",
                {"x": x, "dx": dx, "quotient": quotient, "exact": exact, "error": error})

    description = (f"The curve {curve} in blue; the secant in vermillion through the dots "
                   f"at x and x + Δx (extended thin), with the run Δx and the rise Δf dotted "
                   f"grey; the tangent at x, slope df/dx, dashed green. The sliders move x "
                   f"and Δx: as Δx shrinks, the secant turns into the tangent.")
    return Demo(fig, artists, controls, update, title=title, description=description)


def _cubic(x: float) -> float:
    return x**3 - 2.0 * x + 2.0


def _cubic_slope(x: float) -> float:
    return 3.0 * x**2 - 2.0


def descent_demo(f: ScalarFunction | None = None, dfdx: ScalarFunction | None = None,
                 x0: float = 2.0, goal: float = 0.0, beta: float = 1.0,
                 x_range: tuple[float, float] = (-2.5, 2.5),
                 goal_range: tuple[float, float] = (-4.0, 6.0),
                 y_range: tuple[float, float] = (-8.0, 10.0), max_iter: int = 50,
                 tol: float = 1e-10, title: str = "the descent toward f(x) = g") -> Demo:
    """The lecture's descent toward f(x) = g, step by step, with its error per iteration.

    Parameters
    ----------
    f, dfdx : callable, optional
        Default: f(x) = x³ − 2x + 2 and its slope 3x² − 2 (from x0 = 0 with β = 1 it
        cycles 0, 1, 0, 1, ... and gets stuck).
    x0, goal, beta : float
        Initial slider values.
    x_range, goal_range : tuple of float
        Ranges of the ``x0`` and ``goal`` sliders (``x_range`` is also the plotted x range).
    y_range : tuple of float
        The plotted f range.
    max_iter, tol : int, float
        Passed to :func:`~lecture_lib.gradient_descent`; ``step`` runs from 0 to the
        iterations of the current descent (at most ``max_iter``; at its right end it follows
        the last iteration), and its Play button (``demo.plays["step"]``) animates them.
    title : str

    Returns
    -------
    Demo
        Controls ``x0``, ``goal``, ``beta``, ``step`` (show the first k steps); artists
        ``curve``, ``goal``, ``points``, ``tangents``, ``drops``, ``current`` (left) and
        ``errors``, ``error_now`` (right); ``state`` holds ``result`` and ``k``.
    """
    curve = "f(x)"
    if f is None:
        f, dfdx, curve = _cubic, _cubic_slope, "f(x) = x³ − 2x + 2"
    func: ScalarFunction = f

    def descend(x0: float, goal: float, beta: float) -> Any:
        return gradient_descent(func, x0, goal, dfdx, beta, tol, max_iter)

    fig, (ax, ax_err) = plotting.new_figure(1, 2, figsize=(9, 3.8), width_ratios=(3, 2), live=True)
    artists: dict[str, Any] = {"curve": plotting.draw_function(ax, func, *x_range),
                               "goal": plotting.draw_goal(ax, goal)}
    r0 = descend(x0, goal, beta)
    path = plotting.draw_descent_path(ax, r0)
    artists.update(path)
    ax.set(xlim=x_range, ylim=y_range, xlabel="x", ylabel="f(x)")
    ax.legend(loc="upper left", fontsize="small")
    artists["errors"] = plotting.draw_convergence(
        ax_err, np.abs(goal - r0.fs), floor=1e-17, color=PALETTE[3], linewidth=1.5, markersize=4,
        xlabel="iteration i", ylabel="|g - f(x_i)|", legend=False, grid=False)["errors"]
    artists["error_now"] = plotting.draw_points(ax_err, [0.0, 1.0], color=PALETTE[3], markersize=10,
                                                markerfacecolor="none", markeredgewidth=2)
    ax_err.set_ylim(1e-18, 1e3)
    ax_err.set_title("error per iteration", fontsize="medium")
    fig.tight_layout()
    controls = {"x0": slider("x0", x0, *x_range, description="x₀"),
                "goal": slider("goal", goal, *goal_range, description="g"),
                "beta": slider("beta", beta, 0.05, 1.0, description="β"),
                "step": int_slider("step", max_iter, 0, max_iter)}

    def update(x0: float, goal: float, beta: float, step: int) -> View:
        r = descend(x0, goal, beta)
        scrubber = controls["step"]
        if scrubber.max != r.iterations:  # its range is the iterations (Play runs over it)
            follow = scrubber.value >= scrubber.max  # at the end: stay at the end
            scrubber.max = max(r.iterations, 1)  # moves its value too: the Demo runs again
            if follow:
                scrubber.value = scrubber.max
        k = plotting.update_descent_path(path, r, min(step, r.iterations))
        plotting.update_goal(artists["goal"], goal)
        errors = np.abs(goal - r.fs)
        plotting.update_convergence({"errors": artists["errors"]}, errors[: k + 1], floor=1e-17)
        plotting.update_points(artists["error_now"], [k, max(errors[k], 1e-17)])
        ax_err.set_xlim(-0.5, iteration_axis_end(r.iterations, ax_err.get_xlim()[1]))
        return (f"step {k} of {r.iterations}: x<sub>{k}</sub> = {r.xs[k]:.6f}, "
                f"f(x<sub>{k}</sub>) = {r.fs[k]:.6f}, |g − f| = {errors[k]:.2e}"
                f"<br>status: <b>{r.status}</b> after {r.iterations} iterations, "
                f"x = {r.x:.6f}",
                {"result": r, "k": k, "x": float(r.xs[k]), "error": float(errors[k])})

    description = (f"Left: the curve {curve} in blue, the goal line f = g in black, and the "
                   f"descent's first k steps in vermillion: the points (x_i, f(x_i)), each "
                   f"step's tangent (dashed) to the next x and the drop (dotted) onto the "
                   f"curve, x_k circled. Right: the error |g − f(x_i)| per iteration in "
                   f"vermillion, log scale, iteration k circled. Sliders set the start x₀, "
                   f"the goal g and β; the step slider (with Play) shows the first k steps.")
    return Demo(fig, artists, controls, update, title=title, description=description)


def _figure_eight(t: ArrayLike) -> FloatArray:
    s = float(np.ravel(t)[0])
    return np.array([np.cos(s / 2.0), np.sin(s)])


def _figure_eight_v(t: float) -> FloatArray:
    return np.array([-0.5 * np.sin(t / 2.0), np.cos(t)])


def _figure_eight_a(t: float) -> FloatArray:
    return np.array([-0.25 * np.cos(t / 2.0), -np.sin(t)])


def velocity_demo(r: Callable[[FloatArray], ArrayLike] | None = None,
                  v: Callable[[float], ArrayLike] | None = None,
                  a: Callable[[float], ArrayLike] | None = None, t: float = 1.0,
                  t_range: tuple[float, float] = (0.0, 4 * np.pi),
                  limits: tuple[float, float] = (-2.0, 2.0),
                  title: str = "velocity and acceleration along a path") -> Demo:
    """A point moving along a planar path r(t), with its velocity and acceleration arrows.

    The arrows are numerical derivatives of r (central differences per component, see
    :func:`~lecture_lib.analysis.path_derivatives`); the readout compares them with the
    exact ones.

    Parameters
    ----------
    r : callable, optional
        ``r(t) -> (2,)`` (``t`` may arrive as a length-1 array). Default: the figure eight
        r(t) = [cos(t/2), sin t], with v = [−½ sin(t/2), cos t], a = [−¼ cos(t/2), −sin t].
    v, a : callable, optional
        The exact velocity and acceleration, for the comparison in the readout.
    t : float
        Initial time.
    t_range : tuple of float
        Range of the ``t`` slider, also the sampled part of the path.
    limits : tuple of float
        Axis limits in x and y (arrows are drawn in data units, at full length).
    title : str

    Returns
    -------
    Demo
        Control ``t``; artists ``path``, ``point``, ``velocity``, ``acceleration`` (the
        latter two as :func:`~lecture_lib.plotting.draw_vectors` made them); ``state`` holds
        ``t``, ``r``, ``v``, ``a`` (numerical) and ``v_exact``, ``a_exact``.
    """
    curve = "the path r(t)"
    if r is None:
        r, v, a = _figure_eight, _figure_eight_v, _figure_eight_a
        curve = "the figure-eight path r(t) = [cos(t/2), sin t]"
    path: Callable[[FloatArray], ArrayLike] = r

    def position(t: float) -> FloatArray:
        return np.asarray(path(np.array([t])), dtype=float)

    fig, ax = plotting.new_figure(live=True, figsize=(5.5, 4.5))
    artists: dict[str, Any] = {"path": plotting.draw_points(
        ax, [position(s) for s in np.linspace(*t_range, 400)], connect=True, color="0.6",
        label="r(t)")}
    artists["point"] = plotting.draw_points(ax, position(t), color="k", markersize=7)
    for name, color, label in (("velocity", PALETTE[0], "v = dr/dt"),
                               ("acceleration", PALETTE[3], "a = dv/dt")):
        artists[name] = plotting.draw_vectors(ax, position(t), [0.0, 0.0], colors=color,
                                              label=label, width=0.006, zorder=1)
    ax.set(xlim=limits, ylim=limits, aspect="equal", xlabel="x", ylabel="y")
    ax.legend(loc="lower left", fontsize="small")
    fig.tight_layout()
    controls = {"t": slider("t", t, *t_range)}

    def update(t: float) -> View:
        pos = position(t)
        vel, acc = path_derivatives(path, t)
        plotting.update_points(artists["point"], pos)
        plotting.update_vectors(artists["velocity"], pos, vel)
        plotting.update_vectors(artists["acceleration"], pos, acc)
        state: dict[str, Any] = {"t": t, "r": pos, "v": vel, "a": acc}
        text = (f"t = {t:.2f} &nbsp; r = [{pos[0]:.3f}, {pos[1]:.3f}] &nbsp; "
                f"v = [{vel[0]:.4f}, {vel[1]:.4f}] &nbsp; a = [{acc[0]:.4f}, {acc[1]:.4f}]")
        if v is not None and a is not None:
            state["v_exact"], state["a_exact"] = np.asarray(v(t)), np.asarray(a(t))
            dv = np.max(np.abs(vel - state["v_exact"]))
            da = np.max(np.abs(acc - state["a_exact"]))
            text += f"<br>numerical − exact: |Δv| = {dv:.1e}, |Δa| = {da:.1e}"
        return text, state

    description = (f"In the x, y plane, {curve} in grey and the point r(t) on it (black "
                   f"dot), with its velocity v = dr/dt as a blue arrow and its acceleration "
                   f"a = dv/dt as a vermillion arrow, both drawn from the point. The slider "
                   f"t moves the point along the path.")
    return Demo(fig, artists, controls, update, title=title, description=description)
