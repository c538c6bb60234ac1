"""The interactive demos: sliders wired to the artists of :mod:`lecture_lib.plotting`.

Each demo is a thin function that builds its figure once and returns a :class:`Demo`: the
figure, its artists, its controls and an ``update`` callback. On every control change only
the artists are updated (``set_data``, ``set_offsets``, ...) and the canvas redraws idle.
A test drives a demo without a browser: ``demo.set(phi1=0.5)`` moves the slider exactly as
a student would, then the test reads ``demo.artists`` and ``demo.readout.value``.

In a notebook, run ``%matplotlib widget`` (ipympl) first; displaying a demo shows the live
widget, and also stores a PNG of the figure, so the notebook reads well with no kernel.
"""

from __future__ import annotations

import base64
import io
from dataclasses import dataclass, field

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import to_hex

from . import plotting
from .chain import planar_arm
from .derivatives import derivative, numerical_jacobian
from .descent import gradient_descent
from .ik import METHODS, solve_ik


def css_class(name: str) -> str:
    """The CSS class that marks control ``name`` for a browser test: ``goal_x`` -> ``ik-goal-x``."""
    return "ik-" + name.replace("_", "-")


def slider(name: str, value: float, lo: float, hi: float, step: float = 0.01,
           description: str | None = None, readout_format: str = ".2f") -> widgets.FloatSlider:
    """A FloatSlider whose default lies inside its range, with the CSS class ``ik-<name>``.

    The class (underscores become hyphens: :func:`css_class`) lets a browser test find the
    slider, e.g. ``.ik-goal-x [role='slider']``. The range is rounded inward to multiples of
    ``step`` and the value to the nearest multiple: a browser slider snaps to the grid
    ``min + k step``, so this way what Python computes is what the slider shows.
    """
    if not lo <= value <= hi:
        raise ValueError(f"slider {name!r}: value {value} must lie in [{lo}, {hi}]")

    lo = round(float(np.ceil(lo / step - 1e-9)) * step, 10) + 0.0
    hi = round(float(np.floor(hi / step + 1e-9)) * step, 10) + 0.0
    value = min(max(round(round(value / step) * step, 10), lo), hi) + 0.0
    s = widgets.FloatSlider(value=value, min=lo, max=hi, step=step,
                            description=description if description is not None else name,
                            readout_format=readout_format, continuous_update=True,
                            layout=widgets.Layout(width="420px"))
    s.add_class(css_class(name))
    return s


def new_figure(*args, **kwargs):
    """``plt.subplots`` without showing the figure: the demo shows it inside its widget."""
    with plt.ioff():
        fig, ax = plt.subplots(*args, **kwargs)
    canvas = fig.canvas
    if isinstance(canvas, widgets.DOMWidget):  # ipympl: a clean, fixed-size canvas
        canvas.header_visible = False
        canvas.footer_visible = False
        canvas.toolbar_visible = False
        canvas.resizable = False
    return fig, ax


@dataclass
class Demo:
    """An interactive figure: controls, a figure, its artists and a text readout.

    Attributes
    ----------
    fig : matplotlib.figure.Figure
    artists : dict
        The artists ``update`` changes, by name (a test reads their data).
    controls : dict
        The widgets a student moves, by name (``demo.controls["phi1"].value``).
    readout : ipywidgets.HTML
        Numbers for the current state (e.g. ``e = [1.23, 0.45]``); CSS class ``ik-readout``.
    update : callable
        ``update(**values)`` redraws for the given control values; wired to every control.
    state : dict
        Whatever ``update`` computed last (e.g. ``phi``, ``e``, ``J``), for tests.
    """

    fig: object
    artists: dict
    controls: dict
    readout: widgets.HTML
    update: object
    state: dict = field(default_factory=dict)
    title: str = ""

    def __post_init__(self):
        self.readout.add_class("ik-readout")
        for control in self.controls.values():
            control.observe(self._on_change, names="value")
        self._refresh()

    def values(self) -> dict:
        """The current value of every control."""
        return {name: c.value for name, c in self.controls.items()}

    def set(self, **values) -> Demo:
        """Move controls as a student would; the figure follows through the observers."""
        unknown = set(values) - set(self.controls)
        if unknown:
            raise KeyError(f"no control named {sorted(unknown)}; controls: {sorted(self.controls)}")
        for name, v in values.items():
            self.controls[name].value = v
        return self

    def _on_change(self, change):
        self._refresh()

    def _refresh(self):
        self.state = dict(self.update(**self.values()) or {})
        if isinstance(self.fig.canvas, widgets.DOMWidget):  # a live ipympl canvas
            self.fig.canvas.draw_idle()  # a non-interactive canvas renders on savefig

    @property
    def widget(self) -> widgets.Widget:
        """The whole demo as one widget: controls, then the figure, then the readout."""
        if not hasattr(self, "_widget"):
            canvas = self.fig.canvas
            figure = canvas if isinstance(canvas, widgets.DOMWidget) else widgets.Output()
            box = widgets.VBox([widgets.VBox(list(self.controls.values())), figure, self.readout])
            self._widget = box
        return self._widget

    def png(self, dpi: int = 72) -> bytes:
        """The figure as it is now, as PNG bytes."""
        buf = io.BytesIO()
        self.fig.savefig(buf, format="png", dpi=dpi)
        return buf.getvalue()

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = self.widget._repr_mimebundle_(include=include, exclude=exclude) or {}
        bundle = dict(bundle)
        bundle["text/plain"] = f"<{self.title or 'demo'}: {', '.join(self.controls)}>"
        bundle["image/png"] = base64.b64encode(self.png()).decode("ascii")
        return bundle


class Picture:
    """A still image of a figure for a notebook cell: PNG plus a fixed text.

    Under ``%matplotlib widget`` a plain figure would show as a live canvas whose saved
    output embeds its PNG in HTML (which nbval compares byte for byte). A Picture saves the
    PNG as ``image/png`` (which nbval skips and every page renders) and a short,
    deterministic ``text/plain``. The figure is closed.
    """

    def __init__(self, fig, dpi: int = 80):
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        self.data = buf.getvalue()
        self.text = repr(fig)
        plt.close(fig)

    def _repr_mimebundle_(self, include=None, exclude=None):
        return {"image/png": base64.b64encode(self.data).decode("ascii"), "text/plain": self.text}


def picture(fig, dpi: int = 80) -> Picture:
    """``fig`` as a still image: end a static plotting cell with ``ll.widgets.picture(fig)``."""
    return Picture(fig, dpi=dpi)


# --- scalar functions -------------------------------------------------------------------
def int_slider(name: str, value: int, lo: int, hi: int,
               description: str | None = None) -> widgets.IntSlider:
    """An IntSlider (e.g. the iteration ``step`` to show) with the CSS class ``ik-<name>``.

    The integer twin of :func:`slider`: the default must lie inside the range.
    """
    if not lo <= value <= hi:
        raise ValueError(f"slider {name!r}: value {value} must lie in [{lo}, {hi}]")
    s = widgets.IntSlider(value=value, min=lo, max=hi, step=1,
                          description=description if description is not None else name,
                          continuous_update=True, layout=widgets.Layout(width="420px"))
    s.add_class(css_class(name))
    return s


def _square(x):
    return x**2


def _twice(x):
    return 2.0 * x


def secant_demo(f=None, dfdx=None, x: float = 1.0, dx: float = 1.0,
                x_range: tuple = (-1.0, 1.5), dx_range: tuple = (0.01, 1.5),
                exact_label: str = "2x") -> Demo:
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

    Returns
    -------
    Demo
        Controls ``x``, ``dx``; artists ``curve``, ``secant`` (the two points),
        ``secant_line`` (the secant extended), ``rise_run``, ``tangent``;
        ``state`` holds ``quotient`` = Δf/Δx, ``exact`` = df/dx and ``error``.
    """
    if f is None:
        f, dfdx = _square, _twice
    if dfdx is None:
        exact_label = "numerical"

        def dfdx(t):
            return derivative(f, t)

    controls = {"x": slider("x", x, *x_range),
                "dx": slider("dx", dx, *dx_range, step=0.001, description="Δx",
                             readout_format=".3f")}
    lo, hi = x_range[0] - 0.5, x_range[1] + dx_range[1]
    fig, ax = new_figure(figsize=(6, 4))
    artists = {"curve": plotting.draw_function(ax, f, lo, hi)}
    artists["tangent"] = plotting.draw_tangent(ax, x, f(x), dfdx(x), label="tangent, slope df/dx")
    artists["rise_run"] = plotting.draw_rise_run(ax, f, x, dx)
    artists["secant_line"] = plotting.draw_secant_line(ax, f, x, dx)
    artists["secant"] = plotting.draw_secant(ax, f, x, dx, label="secant, slope Δf/Δx")
    ys = artists["curve"].get_ydata()
    pad = 0.1 * (ys.max() - ys.min())
    ax.set_xlim(lo, hi)
    ax.set_ylim(ys.min() - pad, ys.max() + pad)
    ax.set_xlabel("x")
    ax.set_ylabel("f(x)")
    ax.legend(loc="upper left")
    fig.tight_layout()
    readout = widgets.HTML()

    def update(x, dx):
        quotient = (f(x + dx) - f(x)) / dx  # Δf/Δx
        exact = float(dfdx(x))
        plotting.update_secant(artists["secant"], f, x, dx)
        plotting.update_secant_line(artists["secant_line"], f, x, dx)
        plotting.update_rise_run(artists["rise_run"], f, x, dx)
        plotting.update_tangent(artists["tangent"], x, f(x), exact)
        error = quotient - exact
        readout.value = (f"Δx = {dx:.3f} &nbsp; Δf/Δx = {quotient:.4f} &nbsp; "
                         f"df/dx = {exact_label} = {exact:.4f} &nbsp; error = {error:.4f}")
        return {"x": x, "dx": dx, "quotient": quotient, "exact": exact, "error": error}

    return Demo(fig, artists, controls, readout, update, title="secant_demo")


def _cubic(x):
    return x**3 - 2.0 * x + 2.0


def _cubic_slope(x):
    return 3.0 * x**2 - 2.0


def descent_demo(f=None, dfdx=None, x0: float = 2.0, goal: float = 0.0, beta: float = 1.0,
                 x_range: tuple = (-2.5, 2.5), goal_range: tuple = (-4.0, 6.0),
                 y_range: tuple = (-8.0, 10.0), max_iter: int = 50, tol: float = 1e-10) -> Demo:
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
        Passed to :func:`~lecture_lib.gradient_descent`; ``step`` runs from 0 to ``max_iter``.

    Returns
    -------
    Demo
        Controls ``x0``, ``goal``, ``beta``, ``step`` (show the first k steps); artists
        ``curve``, ``goal``, ``points``, ``tangents``, ``drops``, ``current`` (left) and
        ``errors``, ``error_now`` (right); ``state`` holds ``result`` and ``k``.
    """
    if f is None:
        f, dfdx = _cubic, _cubic_slope
    fig, (ax, ax_err) = new_figure(1, 2, figsize=(9, 3.8), width_ratios=(3, 2))
    artists = {"curve": plotting.draw_function(ax, f, *x_range),
               "goal": plotting.draw_goal(ax, goal)}
    r0 = gradient_descent(f, x0, goal, dfdx, beta, tol, max_iter)
    artists.update(plotting.draw_descent_path(ax, r0))
    ax.set_xlim(*x_range)
    ax.set_ylim(*y_range)
    ax.set_xlabel("x")
    ax.set_ylabel("f(x)")
    ax.legend(loc="upper left", fontsize="small")
    artists["errors"] = plotting.draw_error_curve(ax_err, np.abs(goal - r0.fs), color="C3")
    artists["error_now"] = plotting.draw_points(ax_err, [0], [1.0], color="C3", markersize=10,
                                                markerfacecolor="none", markeredgewidth=2)
    ax_err.set_ylim(1e-18, 1e3)
    ax_err.set_title("error per iteration", fontsize="medium")
    fig.tight_layout()
    controls = {"x0": slider("x0", x0, *x_range, description="x₀"),
                "goal": slider("goal", goal, *goal_range, description="g"),
                "beta": slider("beta", beta, 0.05, 1.0, description="β"),
                "step": int_slider("step", max_iter, 0, max_iter)}
    readout = widgets.HTML()

    def update(x0, goal, beta, step):
        r = gradient_descent(f, x0, goal, dfdx, beta, tol, max_iter)
        k = plotting.update_descent_path(artists, r, step)
        artists["goal"].set_ydata([goal, goal])
        errors = np.abs(goal - r.fs)
        plotting.update_error_curve(artists["errors"], errors[: k + 1])
        plotting.update_error_curve(artists["error_now"], errors[k : k + 1])
        artists["error_now"].set_xdata([k])
        ax_err.set_xlim(-0.5, max(r.iterations, 1) + 0.5)
        readout.value = (f"step {k} of {r.iterations}: x<sub>{k}</sub> = {r.xs[k]:.6f}, "
                         f"f(x<sub>{k}</sub>) = {r.fs[k]:.6f}, |g − f| = {errors[k]:.2e}"
                         f"<br>status: <b>{r.status}</b> after {r.iterations} iterations, "
                         f"x = {r.x:.6f}")
        return {"result": r, "k": k, "x": float(r.xs[k]), "error": float(errors[k])}

    return Demo(fig, artists, controls, readout, update, title="descent_demo")


def _velocity_acceleration(r, t: float):
    """v = dr/dt and a = d²r/dt² of a path r(t) by central differences (one column each).

    v uses the default step (∛ε); a differentiates that numerical v again with the larger
    step ε^(1/4), which balances truncation (∝ h²) against the noise of the inner v (∝ 1/h).
    """
    v = numerical_jacobian(r, [t])[:, 0]
    h = np.finfo(float).eps ** 0.25 * max(1.0, abs(t))
    a = numerical_jacobian(lambda s: numerical_jacobian(r, s)[:, 0], [t], h=h)[:, 0]
    return v, a


def _figure_eight(t):
    t = float(np.ravel(t)[0])
    return np.array([np.cos(t / 2.0), np.sin(t)])


def _figure_eight_v(t):
    return np.array([-0.5 * np.sin(t / 2.0), np.cos(t)])


def _figure_eight_a(t):
    return np.array([-0.25 * np.cos(t / 2.0), -np.sin(t)])


def velocity_demo(r=None, v=None, a=None, t: float = 1.0, t_range: tuple = (0.0, 4 * np.pi),
                  limits: tuple = (-2.0, 2.0)) -> Demo:
    """A point moving along a planar path r(t), with its velocity and acceleration arrows.

    The arrows are numerical derivatives of r (central differences per component, see
    ``numerical_jacobian``); the readout compares them with the exact ones.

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

    Returns
    -------
    Demo
        Control ``t``; artists ``path``, ``point``, ``velocity``, ``acceleration`` (Quivers);
        ``state`` holds ``t``, ``r``, ``v``, ``a`` (numerical) and ``v_exact``, ``a_exact``.
    """
    if r is None:
        r, v, a = _figure_eight, _figure_eight_v, _figure_eight_a
    ts = np.linspace(*t_range, 400)
    fig, ax = new_figure(figsize=(5.5, 4.5))
    artists = {"path": plotting.draw_path(ax, np.array([r(np.array([s])) for s in ts]),
                                          label="r(t)")}
    r0 = np.asarray(r(np.array([t])), dtype=float)
    artists["point"] = plotting.draw_points(ax, [r0[0]], [r0[1]], color="k", markersize=7)
    artists["velocity"] = plotting.draw_arrows(ax, r0, [0.0, 0.0], color="C0",
                                               label="v = dr/dt")
    artists["acceleration"] = plotting.draw_arrows(ax, r0, [0.0, 0.0], color="C3",
                                                   label="a = dv/dt")
    ax.set_xlim(*limits)
    ax.set_ylim(*limits)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(loc="lower left", fontsize="small")
    fig.tight_layout()
    controls = {"t": slider("t", t, *t_range)}
    readout = widgets.HTML()

    def update(t):
        pos = np.asarray(r(np.array([t])), dtype=float)
        vel, acc = _velocity_acceleration(r, t)
        artists["point"].set_data([pos[0]], [pos[1]])
        plotting.update_arrows(artists["velocity"], pos, vel)
        plotting.update_arrows(artists["acceleration"], pos, acc)
        state = {"t": t, "r": pos, "v": vel, "a": acc}
        text = (f"t = {t:.2f} &nbsp; r = [{pos[0]:.3f}, {pos[1]:.3f}] &nbsp; "
                f"v = [{vel[0]:.4f}, {vel[1]:.4f}] &nbsp; a = [{acc[0]:.4f}, {acc[1]:.4f}]")
        if v is not None and a is not None:
            state["v_exact"], state["a_exact"] = np.asarray(v(t)), np.asarray(a(t))
            dv = np.max(np.abs(vel - state["v_exact"]))
            da = np.max(np.abs(acc - state["a_exact"]))
            text += f"<br>numerical − exact: |Δv| = {dv:.1e}, |Δa| = {da:.1e}"
        readout.value = text
        return state

    return Demo(fig, artists, controls, readout, update, title="velocity_demo")


# --- chains -------------------------------------------------------------------------------
def _vec(v, digits: int = 3) -> str:
    """A vector for a readout: ``[+1.234, -0.500]``."""
    return "[" + ", ".join(f"{x:+.{digits}f}" for x in np.asarray(v, dtype=float)) + "]"


def _matrix_html(name: str, A, digits: int = 3) -> str:
    """A small matrix for a readout, one row per line, in a ``<pre>`` block."""
    rows = [_vec(row, digits) for row in np.atleast_2d(A)]
    pad = " " * (len(name) + 3)
    return f"<pre>{name} = " + f"\n{pad}".join(rows) + "</pre>"


def _joint_sliders(chain, phi) -> dict:
    """One slider ``phi1`` … ``phiM`` per joint, over its limits (default [-π, π])."""
    controls = {}
    for i in range(chain.dof):
        lo = chain.lower[i] if np.isfinite(chain.lower[i]) else -np.pi
        hi = chain.upper[i] if np.isfinite(chain.upper[i]) else np.pi
        controls[f"phi{i + 1}"] = slider(f"phi{i + 1}", float(phi[i]), float(lo), float(hi),
                                         description=f"φ{i + 1}")
    return controls


def _chain_figure(chain, figsize):
    """A figure with one axes framed for ``chain``: 3-D for a spatial chain."""
    kw = {}
    if chain.e_size == 3:  # 3-D axes, with little margin: they need the room
        kw = {"subplot_kw": {"projection": "3d"},
              "gridspec_kw": {"left": 0.02, "right": 0.92, "bottom": 0.06, "top": 0.94}}
    fig, ax = new_figure(figsize=figsize, **kw)
    # in 3-D, a box a little smaller than the full reach: the chain shows larger, and only
    # a (nearly) stretched pose pokes out of it
    reach = chain.reach if np.isfinite(chain.reach) else 2.0
    plotting.frame_chain(ax, chain, margin=-0.2 * reach if chain.e_size == 3 else 0.15)
    if chain.e_size == 3:
        ax.view_init(elev=25, azim=-60)
    return fig, ax


def _default_phi(chain, phi):
    return np.full(chain.dof, 0.4) if phi is None else chain.check_phi(phi)


def fk_demo(chain=None, phi=None, title: str = "forward kinematics") -> Demo:
    """Forward kinematics e = f(Φ): one slider per joint, the chain drawn, e in the readout.

    Parameters
    ----------
    chain : Chain, optional
        A ``planar_arm`` (drawn in the plane) or a spatial ``Chain`` (drawn in 3-D).
        Default: the 3-link planar arm ``planar_arm([1.0, 0.8, 0.6])``.
    phi : array_like, shape (M,), optional
        The starting pose. Default: 0.4 rad at every joint.
    title : str

    Returns
    -------
    Demo
        Controls ``phi1`` … ``phiM``; ``artists["chain"]`` is what
        :func:`~lecture_lib.plotting.draw_chain` made (and, in 3-D, ``artists["shadow"]``
        its shadow on the floor); ``state`` holds ``phi`` and ``e``.

    Examples
    --------
    >>> import lecture_lib as ll
    >>> demo = fk_demo(ll.planar_arm([1.0, 1.0]), phi=[0.0, 0.0])
    >>> print(demo.set(phi2=1.5).state["e"].round(3))
    [1.071 0.997]
    """
    chain = planar_arm([1.0, 0.8, 0.6]) if chain is None else chain
    phi = _default_phi(chain, phi)
    fig, ax = _chain_figure(chain, (5.0, 4.5) if chain.e_size == 3 else (5.0, 4.0))
    ax.set_title(title)
    artists = {"chain": plotting.draw_chain(ax, chain, phi)}
    if chain.e_size == 3:
        artists["shadow"] = plotting.draw_shadow(ax, chain, phi)
    controls = _joint_sliders(chain, phi)
    readout = widgets.HTML()

    def update(**values):
        phi = np.array([values[f"phi{i + 1}"] for i in range(chain.dof)])
        plotting.update_chain(artists["chain"], chain, phi)
        if "shadow" in artists:
            plotting.update_shadow(artists["shadow"], chain, phi)
        e = chain.end_effector(phi)
        readout.value = f"<code>Φ = {_vec(phi)}  →  e = f(Φ) = {_vec(e)}</code>"
        return {"phi": phi, "e": e}

    return Demo(fig, artists, controls, readout, update, title=title)


def jacobian_demo(chain=None, phi=None, scale: float = 0.5, singular_tol: float = 0.05,
                  title: str = "columns of J (× 0.5) and its ellipse") -> Demo:
    """A planar arm's Jacobian: its columns ∂e/∂φᵢ as arrows at e, and its ellipse.

    Sliders ``phi1`` … ``phiM`` move the arm. The arrows are the columns of
    ``chain.jacobian(phi)`` (times ``scale``); the dashed curve is the manipulability
    ellipse ``e + scale · {J u : |u| = 1}``, the end-effector velocities that unit joint
    speeds can produce, which flattens to a segment at a singular pose. The readout shows
    e, J and det J (for a square J; else the smallest singular value), with a warning near
    a singular pose.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: the lecture's 2-link arm ``planar_arm([1.0, 1.0])``.
    phi : array_like, shape (M,), optional
        Default: (0.5, 1.6), a bent pose.
    scale : float
        Drawing scale of the arrows and the ellipse.
    singular_tol : float
        Warn when |det J| (or the smallest singular value) is below this.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"chain"``, ``"columns"`` (see
        :func:`~lecture_lib.plotting.draw_jacobian_columns`) and ``"ellipse"``;
        ``state``: ``phi``, ``e``, ``J``, ``det`` (square J only), ``sigma_min``,
        ``singular``.
    """
    chain = planar_arm([1.0, 1.0]) if chain is None else chain
    if chain.e_size != 2:
        raise ValueError(f"chain must be a planar arm (e of size 2), got e of size {chain.e_size}")
    phi = (np.array(([0.5, 1.6] + [0.4] * chain.dof)[: chain.dof]) if phi is None
           else chain.check_phi(phi))
    fig, ax = _chain_figure(chain, (5.0, 4.2))
    ax.set_title(title)
    e, J = chain.end_effector(phi), chain.jacobian(phi)
    artists = {"chain": plotting.draw_chain(ax, chain, phi),
               "columns": plotting.draw_jacobian_columns(ax, chain, phi, scale=scale),
               "ellipse": plotting.draw_manipulability(ax, scale * J, e)}
    controls = _joint_sliders(chain, phi)
    readout = widgets.HTML()

    def update(**values):
        phi = np.array([values[f"phi{i + 1}"] for i in range(chain.dof)])
        plotting.update_chain(artists["chain"], chain, phi)
        J = plotting.update_jacobian_columns(artists["columns"], chain, phi, scale=scale)
        e = chain.end_effector(phi)
        plotting.update_manipulability(artists["ellipse"], scale * J, e)
        sigma_min = float(np.linalg.svd(J, compute_uv=False)[-1])
        state = {"phi": phi, "e": e, "J": J, "sigma_min": sigma_min}
        if J.shape[0] == J.shape[1]:
            state["det"] = float(np.round(np.linalg.det(J), 12)) + 0.0  # no "-0.000"
            measure = f"det J = {state['det']:+.3f}"
            state["singular"] = abs(state["det"]) < singular_tol
        else:
            measure = f"smallest singular value = {sigma_min:.3f}"
            state["singular"] = sigma_min < singular_tol
        flag = ("<b style='color:#c00'>near a singular pose: J is (almost) not invertible</b>"
                if state["singular"] else "J is invertible")
        readout.value = (f"<code>e = {_vec(e)}   {measure}</code> — {flag}"
                         + _matrix_html("J", J))
        return state

    return Demo(fig, artists, controls, readout, update, title=title)


def ik_demo(chain=None, goal_x: float = -0.9, goal_y: float = 1.1, beta: float = 0.5,
            method: str = "inverse", phi0=None, tol: float = 1e-6, max_iter: int = 60,
            title: str = "Jacobian IK, step by step") -> Demo:
    """The basic Jacobian IK loop: pick a goal, β and a method, then scrub the iterations.

    Controls: sliders ``goal_x``, ``goal_y`` (g) and ``beta`` (β); ``method``, toggle
    buttons over the methods of :func:`~lecture_lib.ik.solve_ik` (CSS class ``ik-method``);
    ``step``, an integer slider over the iterations 0 … n (CSS class ``ik-step``). Each
    change runs ``solve_ik(chain, g, phi0, method, beta, tol, max_iter)``; the left panel
    shows the arm at iteration k (the start pose faint), the end effector's path
    e(Φ₀) … e(Φ_k) and the goal; the right panel the error |g − e| per iteration (log
    scale), iteration k marked. With ``step`` at its right end, the scrubber follows the
    last iteration when a new solve takes more steps.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: the lecture's 2-link arm ``planar_arm([1.0, 0.8])``.
    goal_x, goal_y, beta : float
        Starting control values.
    method : str
        Starting method ("inverse" needs a square J, i.e. a 2-link arm).
    phi0 : array_like, shape (M,), optional
        The start pose of every solve. Default: (-0.3, 1.2, 0.4, …), a bent pose.
    tol, max_iter
        As for :func:`~lecture_lib.ik.solve_ik`.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"chain"``, ``"start"`` (draw_chain dicts), ``"path"``, ``"goal"``,
        ``"errors"``, ``"current"``, ``"tol"``; ``state``: ``result`` (the IKResult),
        ``k``, ``phi`` (= ``result.phis[k]``), ``e``, ``path``.
    """
    chain = planar_arm([1.0, 0.8]) if chain is None else chain
    if chain.e_size != 2:
        raise ValueError(f"chain must be a planar arm (e of size 2), got e of size {chain.e_size}")
    methods = [m for m in METHODS if m != "inverse" or chain.dof == chain.e_size]
    if method not in methods:
        raise ValueError(f"method must be one of {methods}, got {method!r}")
    phi0 = (np.array(([-0.3, 1.2] + [0.4] * chain.dof)[: chain.dof]) if phi0 is None
            else chain.check_phi(phi0, "phi0"))
    lim = 1.15 * chain.reach
    goal = np.array([goal_x, goal_y])

    fig, (ax, ax_err) = new_figure(1, 2, figsize=(9.0, 4.0),
                                   gridspec_kw={"width_ratios": [1.0, 1.1], "wspace": 0.35})
    plotting.frame_chain(ax, chain, margin=0.2 * chain.reach)  # room for every goal
    ax.set_title(title)
    t = np.linspace(0.0, 2.0 * np.pi, 181)
    lengths = np.linalg.norm(chain.joint_positions(np.zeros(chain.dof))[1:]
                             - chain.joint_positions(np.zeros(chain.dof))[:-1], axis=1)
    for radius in (lengths.sum(), 2.0 * lengths.max() - lengths.sum()):
        if radius > 0:  # the workspace: goals between these circles can be reached
            ax.plot(radius * np.cos(t), radius * np.sin(t), ":", color="0.6", linewidth=1)
    artists = {
        "start": plotting.draw_chain(ax, chain, phi0, color="0.6", alpha=0.5, base=False,
                                     tip=False, zorder=2),
        "path": plotting.draw_ik_path(ax, chain.end_effector(phi0)),
        "chain": plotting.draw_chain(ax, chain, phi0),
        "goal": plotting.draw_goal_marker(ax, goal, zorder=5),
    }
    artists["errors"] = plotting.draw_error_history(ax_err, [1.0])
    (artists["current"],) = ax_err.plot([0], [1.0], "o", color="C3", markersize=8, zorder=4)
    artists["tol"] = ax_err.axhline(tol, color="0.5", linestyle=":", linewidth=1)
    ax_err.set_ylim(1e-13, 10.0)
    ax_err.set_title("error per iteration")

    controls = {
        "goal_x": slider("goal_x", goal_x, -lim, lim, description="g_x"),
        "goal_y": slider("goal_y", goal_y, -lim, lim, description="g_y"),
        "beta": slider("beta", beta, 0.05, 1.0, description="β"),
        "method": widgets.ToggleButtons(options=methods, value=method, description="method"),
        "step": widgets.IntSlider(value=max_iter, min=0, max=max_iter, description="k",
                                  continuous_update=True, layout=widgets.Layout(width="420px")),
    }
    controls["method"].add_class("ik-method")
    controls["step"].add_class("ik-step")
    readout = widgets.HTML()
    cache = {}

    def solve(goal, beta, method):
        key = (goal[0], goal[1], beta, method)
        if key not in cache:
            cache.clear()
            cache[key] = solve_ik(chain, goal, phi0=phi0, method=method, beta=beta, tol=tol,
                                  max_iter=max_iter)
        return cache[key]

    def update(**values):
        goal = np.array([values["goal_x"], values["goal_y"]])
        r = solve(goal, values["beta"], values["method"])
        step = controls["step"]
        if step.max != r.iterations:  # this may move step.value: that re-runs update (cached)
            follow = step.value >= step.max
            step.max = r.iterations
            if follow:
                step.value = r.iterations
        k = min(step.value, r.iterations)
        path = np.array([chain.end_effector(p) for p in r.phis[: k + 1]])
        phi, e = r.phis[k], path[-1]
        plotting.update_chain(artists["chain"], chain, phi)
        plotting.update_points(artists["path"], path)
        plotting.update_points(artists["goal"], goal)
        errors = np.maximum(r.errors, 1e-16)
        plotting.update_error_history(artists["errors"], errors)
        artists["current"].set_data([k], [errors[k]])
        ax_err.set_xlim(-0.5, max(r.iterations, 1) + 0.5)
        readout.value = (
            f"<code>{r.method}: status = {r.status}, iterations = {r.iterations}, "
            f"best error = {r.error:.2e}</code><br>"
            f"<code>iteration k = {k}: Φ = {_vec(phi)}, e = {_vec(e)}, "
            f"|g − e| = {r.errors[k]:.2e}</code>")
        return {"result": r, "k": k, "phi": phi, "e": e, "path": path, "goal": goal}

    return Demo(fig, artists, controls, readout, update, title=title)


def jacobian3d_demo(chain=None, phi=None, axis_length: float = 0.5, scale: float = 0.5,
                    title: str = "the Jacobian in 3-D") -> Demo:
    """A spatial chain's geometric Jacobian: world axes at the pivots, columns at e.

    Sliders ``phi1`` … ``phiM`` move the chain. At each pivot r'ᵢ an arrow shows the world
    axis a'ᵢ = W_parent · aᵢ (length ``axis_length``); at the end effector e, arrows show
    the columns ∂e/∂φᵢ = a'ᵢ × (e − r'ᵢ) of ``chain.jacobian(phi)`` (times ``scale``),
    in its joint's color (the legend pairs them). The readout prints e and J.

    Parameters
    ----------
    chain : Chain, optional
        Default: a 4-hinge arm, the base turning about z, two elbows about y and a
        wrist about z.
    phi : array_like, shape (M,), optional
        Default: (0.6, -0.5, 0.9, 0.8, 0.4, …).
    axis_length, scale : float
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"chain"``, ``"shadow"``, ``"axes"`` and ``"columns"`` (draw_vectors
        dicts, one arrow per joint); ``state``: ``phi``, ``e``, ``J``, ``pivots``, ``axes``.
    """
    if chain is None:
        from .chain import Chain, Hinge

        chain = Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)),
                       Hinge(offset=(0, 0, 0.5), axis=(0, 1, 0)),
                       Hinge(offset=(1.0, 0, 0), axis=(0, 1, 0)),
                       Hinge(offset=(0.8, 0, 0), axis=(0, 0, 1))], tip=(0.5, 0, 0))
    if chain.e_size != 3:
        raise ValueError(f"chain must be a spatial Chain (e of size 3), got {chain.e_size}")
    phi = (np.array(([0.6, -0.5, 0.9, 0.8] + [0.4] * chain.dof)[: chain.dof]) if phi is None
           else chain.check_phi(phi))
    fig, ax = _chain_figure(chain, (6.0, 5.0))
    ax.set_title(title)
    colors = [f"C{i + 1}" for i in range(chain.dof)]
    pivots = chain.joint_positions(phi)[:-1]
    artists = {
        "chain": plotting.draw_chain(ax, chain, phi),
        "shadow": plotting.draw_shadow(ax, chain, phi),
        "axes": plotting.draw_vectors(ax, pivots, axis_length * chain.joint_axes(phi),
                                      colors=colors),
        "columns": plotting.draw_jacobian_columns(ax, chain, phi, scale=scale, colors=colors,
                                                  labels=False),
    }
    for i, line in enumerate(artists["axes"]["arrows"]):
        line.set_label(rf"$a'_{i + 1}$ at $r'_{i + 1}$,  $\partial e/\partial\phi_{i + 1}$ at e")
    ax.legend(loc="upper left", fontsize=8, frameon=False)
    controls = _joint_sliders(chain, phi)
    readout = widgets.HTML()

    def update(**values):
        phi = np.array([values[f"phi{i + 1}"] for i in range(chain.dof)])
        points = plotting.update_chain(artists["chain"], chain, phi)
        plotting.update_shadow(artists["shadow"], chain, phi)
        axes = chain.joint_axes(phi)
        plotting.update_vectors(artists["axes"], points[:-1], axis_length * axes)
        J = plotting.update_jacobian_columns(artists["columns"], chain, phi, scale=scale)
        e = points[-1]
        readout.value = f"<code>e = {_vec(e)}</code>" + _matrix_html("J", J)
        return {"phi": phi, "e": e, "J": J, "pivots": points[:-1], "axes": axes}

    return Demo(fig, artists, controls, readout, update, title=title)


# --- comparing solvers ------------------------------------------------------------------
def ik_methods_demo(chain=None, goal_x: float = 1.2, goal_y: float = 1.0, methods=None,
                    phi0=None, tol: float = 1e-6, max_iter: int = 200) -> Demo:
    """Every IK method on the same goal: their solutions drawn at once, with their errors.

    Sliders ``goal_x`` and ``goal_y`` (CSS classes ``ik-goal-x``, ``ik-goal-y``) move the goal
    g. For each method, ``ll.solve_ik(chain, g, phi0, method)`` runs from the same start;
    the left panel draws the arm at each result's ``phi`` (one color per method, see
    :data:`~lecture_lib.plotting.METHOD_COLORS`), the right panel its ``errors`` per
    iteration, and the readout lists status, iterations and final error.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: the planar 3-link arm ``planar_arm([1.0, 0.8, 0.6])``.
    goal_x, goal_y : float
        The starting goal, inside the sliders' range (±1.1 × the reach).
    methods : sequence of str, optional
        Default: every method the chain allows ("inverse" only for a square J).
    phi0 : array_like, shape (M,), optional
        The common start pose. Default: 0.4 rad at every joint (a bent arm, not singular).
    tol, max_iter
        As for :func:`~lecture_lib.ik.solve_ik`.

    Returns
    -------
    Demo
        ``artists["arms"][method]`` (what ``draw_chain`` made), ``artists["curves"][method]``
        (a Line2D of the errors) and ``artists["goal"]``; ``state["results"][method]`` is the
        :class:`~lecture_lib.ik.IKResult`.
    """
    chain = planar_arm([1.0, 0.8, 0.6]) if chain is None else chain
    if chain.e_size != 2:
        raise ValueError(f"chain must be a planar arm (e of size 2), got e of size {chain.e_size}")
    if methods is None:
        methods = [m for m in METHODS if m != "inverse" or chain.dof == chain.e_size]
    methods = list(methods)
    phi0 = np.full(chain.dof, 0.4) if phi0 is None else chain.check_phi(phi0, "phi0")
    lim = 1.1 * chain.reach

    fig, (ax_arm, ax_err) = new_figure(1, 2, figsize=(9.0, 4.0),
                                       gridspec_kw={"width_ratios": [1.0, 1.1]})
    ax_arm.set_aspect("equal")
    ax_arm.set_xlim(-lim, lim)
    ax_arm.set_ylim(-lim, lim)
    angle = np.linspace(0.0, 2.0 * np.pi, 181)
    ax_arm.plot(chain.reach * np.cos(angle), chain.reach * np.sin(angle), color="0.7",
                linestyle="--", linewidth=1.0)
    ax_arm.set_title("solutions from the same start", fontsize="medium")
    plotting.draw_chain(ax_arm, chain, phi0, color="0.75", linewidth=2.0, label="start Φ₀",
                        tip=False, zorder=2)
    # widest first, so arms that reach the same pose show as nested stripes
    arms = {m: plotting.draw_chain(ax_arm, chain, phi0, color=plotting.METHOD_COLORS[m],
                                   linewidth=8.0 - 5.0 * i / max(len(methods) - 1, 1),
                                   label=m, tip=False, zorder=3 + 0.01 * i)
            for i, m in enumerate(methods)}
    (goal_marker,) = ax_arm.plot([goal_x], [goal_y], marker="*", markersize=14, color="C3",
                                 linestyle="none", label="goal g", zorder=5)
    ax_arm.legend(fontsize="x-small", loc="lower left")
    curves = plotting.draw_convergence(ax_err, {m: [1.0] for m in methods}, tol=tol)
    ax_err.set_title("error per iteration", fontsize="medium")
    ax_err.set_ylim(1e-12, 10 * lim)
    fig.tight_layout()
    readout = widgets.HTML()

    def update(goal_x, goal_y):
        goal = np.array([goal_x, goal_y])
        goal_marker.set_data([goal_x], [goal_y])
        results = {m: solve_ik(chain, goal, phi0=phi0, method=m, tol=tol, max_iter=max_iter)
                   for m in methods}
        for m, r in results.items():
            plotting.update_chain(arms[m], chain, r.phi)
        plotting.update_convergence(curves, {m: r.errors for m, r in results.items()})
        longest = max(r.iterations for r in results.values())
        ax_err.set_xlim(-0.5, max(longest, 1) + 0.5)
        rows = "".join(
            f"<tr><td style='color:{to_hex(plotting.METHOD_COLORS[m])}'><b>{m}</b></td>"
            f"<td>{r.status}</td><td>{r.iterations}</td><td>{r.error:.1e}</td></tr>"
            for m, r in results.items())
        readout.value = (f"g = ({goal_x:.2f}, {goal_y:.2f})<table><tr><th>method</th>"
                         f"<th>status</th><th>iterations</th><th>|g − e|</th></tr>{rows}</table>")
        return {"goal": goal, "results": results,
                "phi": {m: r.phi for m, r in results.items()}}

    controls = {"goal_x": slider("goal-x", goal_x, -lim, lim, description="goal x"),
                "goal_y": slider("goal-y", goal_y, -lim, lim, description="goal y")}
    return Demo(fig=fig, artists={"arms": arms, "curves": curves, "goal": goal_marker},
                controls=controls, readout=readout, update=update, title="ik_methods_demo")


# --- following a goal: IK while the goal moves ------------------------------------------
def follow_demo(chain=None, phi=None, method: str = "dls", max_iter: int = 50,
                title: str = "the arm follows the goal") -> Demo:
    """Drag the goal in 3-D; the arm follows, solving IK from its last pose each time.

    Each slider move runs ``solve_ik(chain, g, phi0=<the last solution>, method=method)``:
    a warm start, so a small move of the goal takes a few iterations. The goal's trail and
    the end effector are drawn with the arm.

    Parameters
    ----------
    chain : Chain, optional
        A spatial chain. Default: the Panda arm with its joint limits (:func:`~lecture_lib.
        robots.panda`), starting from a bent "ready" pose.
    phi : array_like, shape (M,), optional
        The start pose; the goal sliders start at its end effector.
    method : str
        As for :func:`~lecture_lib.ik.solve_ik`.
    max_iter : int

    Returns
    -------
    Demo
        Controls ``goal_x``, ``goal_y``, ``goal_z``; ``state``: ``result`` (the last
        IKResult), ``phi``, ``e``, ``goal``.

    Examples
    --------
    >>> demo = follow_demo()
    >>> r = demo.set(goal_x=0.4).state["result"]
    >>> r.status, bool(abs(demo.state["e"][0] - 0.4) < 1e-6)
    ('converged', True)
    """
    from .robots import panda

    if chain is None:
        chain = panda(limits=True)
        phi = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785] if phi is None else phi
    if chain.e_size != 3:
        raise ValueError(f"chain must be a spatial chain (e of size 3), got {chain.e_size}")
    phi = chain.clamp(np.zeros(chain.dof)) if phi is None else chain.check_phi(phi)
    e0 = chain.end_effector(phi)
    fig, ax = _chain_figure(chain, (5.0, 4.5))
    ax.set_title(title)
    artists = {
        "chain": plotting.draw_chain(ax, chain, phi),
        "goal": ax.plot(*e0[:, None], marker="*", markersize=14, color="C2", zorder=5)[0],
        "trail": ax.plot(*e0[:, None], color="C2", linewidth=1, alpha=0.6)[0],
    }
    reach, base = chain.reach, chain.base
    controls = {
        f"goal_{axis}": slider(f"goal_{axis}", round(float(e0[k]), 2),
                               round(float(base[k] - reach), 2), round(float(base[k] + reach), 2),
                               description=f"g_{axis}")
        for k, axis in enumerate("xyz")
    }
    readout = widgets.HTML()
    memory = {"phi": phi, "trail": [e0]}

    def update(goal_x, goal_y, goal_z):
        goal = np.array([goal_x, goal_y, goal_z])
        r = solve_ik(chain, goal, phi0=memory["phi"], method=method, max_iter=max_iter)
        memory["phi"] = r.phi  # warm start for the next move
        memory["trail"] = (memory["trail"] + [goal])[-200:]
        plotting.update_chain(artists["chain"], chain, r.phi)
        artists["goal"].set_data_3d(*goal[:, None])
        artists["trail"].set_data_3d(*np.array(memory["trail"]).T)
        readout.value = (f"<code>{r.method}: {r.status} in {r.iterations} iterations, "
                         f"|g − e| = {r.error:.1e}; e = {_vec(r.e)}</code>")
        return {"result": r, "phi": r.phi, "e": r.e, "goal": goal}

    return Demo(fig, artists, controls, readout, update, title=title)
