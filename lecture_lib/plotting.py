"""Pure drawing functions: an axes in, artists out.

Every function takes a matplotlib ``ax`` and options and returns the artists it made, so a
notebook cell that draws is one line and a widget can later update those artists in place
(``set_data``, ``set_offsets``, ``set_xy``) instead of redrawing the figure.
Nothing here computes kinematics: the numbers come from ``lecture_lib``'s other modules.
"""

from __future__ import annotations

import textwrap

import numpy as np
from matplotlib.collections import LineCollection


# --- scalar functions: derivatives, secants and tangents, error studies, descent paths ------
def draw_function(ax, f, lo: float, hi: float, n: int = 400, **options):
    """Draw the curve y = f(x) for ``lo <= x <= hi``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    f : callable
        A scalar function, called once per sample (it need not be vectorized).
    lo, hi : float
        The x range.
    n : int
        Number of samples.
    **options
        Passed to ``ax.plot`` (``color``, ``label``, ...).

    Returns
    -------
    matplotlib.lines.Line2D

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> line = draw_function(ax, lambda x: x**2, -1.0, 1.0, n=3)
    >>> line.get_xydata().tolist()
    [[-1.0, 1.0], [0.0, 0.0], [1.0, 1.0]]
    >>> plt.close(fig)
    """
    xs = np.linspace(lo, hi, n)
    ys = np.array([float(f(x)) for x in xs])
    options.setdefault("color", "C0")
    options.setdefault("label", "f(x)")
    (line,) = ax.plot(xs, ys, **options)
    return line


def draw_points(ax, xs, ys, **options):
    """Mark points (x, y) with dots, e.g. f(x + Δx) and its linear estimate.

    Returns
    -------
    matplotlib.lines.Line2D
        A marker-only line; move it with ``set_data``.
    """
    options.setdefault("marker", "o")
    options.setdefault("linestyle", "none")
    options.setdefault("zorder", 3)
    (line,) = ax.plot(np.atleast_1d(xs), np.atleast_1d(ys), **options)
    return line


def update_secant(line, f, x: float, dx: float) -> None:
    """Put the secant ``line`` through (x, f(x)) and (x + Δx, f(x + Δx))."""
    line.set_data([x, x + dx], [float(f(x)), float(f(x + dx))])


def draw_secant(ax, f, x: float, dx: float, **options):
    """Draw the secant of f through (x, f(x)) and (x + Δx, f(x + Δx)).

    Its slope is the difference quotient Δf/Δx; as Δx → 0 it turns into the tangent.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    f : callable
    x, dx : float
        The two points are x and x + dx.
    **options
        Passed to ``ax.plot``.

    Returns
    -------
    matplotlib.lines.Line2D
        Exactly the two points (with markers); update it with :func:`update_secant`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> draw_secant(ax, lambda x: x**2, 1.0, 0.5).get_xydata().tolist()
    [[1.0, 1.0], [1.5, 2.25]]
    >>> plt.close(fig)
    """
    options.setdefault("color", "C3")
    options.setdefault("marker", "o")
    options.setdefault("label", "secant")
    (line,) = ax.plot([x, x + dx], [float(f(x)), float(f(x + dx))], **options)
    return line


def update_secant_line(line, f, x: float, dx: float, half_width: float = 1.0) -> None:
    """Put the extended secant ``line`` through both points, from x − w to x + Δx + w."""
    slope = (float(f(x + dx)) - float(f(x))) / dx
    xs = np.array([min(x, x + dx) - half_width, max(x, x + dx) + half_width])
    line.set_data(xs, float(f(x)) + slope * (xs - x))


def draw_secant_line(ax, f, x: float, dx: float, half_width: float = 1.0, **options):
    """Draw the secant through (x, f(x)) and (x + Δx, f(x + Δx)) as a long thin line.

    Extended ``half_width`` beyond both points, it lies on top of the tangent once Δx is small.

    Returns
    -------
    matplotlib.lines.Line2D
        Update it with :func:`update_secant_line`.
    """
    options.setdefault("color", "C3")
    options.setdefault("linewidth", 0.9)
    options.setdefault("alpha", 0.7)
    (line,) = ax.plot([], [], **options)
    update_secant_line(line, f, x, dx, half_width)
    ax.update_datalim(np.column_stack(line.get_data()))
    return line


def update_rise_run(line, f, x: float, dx: float) -> None:
    """Put the legs Δx (across) and Δf (up) of the secant's triangle into ``line``."""
    fx, fx_dx = float(f(x)), float(f(x + dx))
    line.set_data([x, x + dx, x + dx], [fx, fx, fx_dx])


def draw_rise_run(ax, f, x: float, dx: float, **options):
    """Draw the triangle legs Δx and Δf under the secant: the slope is Δf/Δx.

    Returns
    -------
    matplotlib.lines.Line2D
        Three vertices (x, f(x)), (x + Δx, f(x)), (x + Δx, f(x + Δx)); update with
        :func:`update_rise_run`.
    """
    options.setdefault("color", "0.4")
    options.setdefault("linestyle", ":")
    options.setdefault("linewidth", 1.2)
    (line,) = ax.plot([x, x + dx, x + dx], [float(f(x)), float(f(x)), float(f(x + dx))],
                      **options)
    return line


def update_tangent(line, x: float, fx: float, slope: float, half_width: float = 1.0) -> None:
    """Put the tangent ``line`` through (x, f(x)) with the given slope, ``x ± half_width``."""
    xs = np.array([x - half_width, x + half_width])
    line.set_data(xs, fx + slope * (xs - x))


def draw_tangent(ax, x: float, fx: float, slope: float, half_width: float = 1.0, **options):
    """Draw the tangent line y = f(x) + slope (t - x) for ``x - half_width <= t <= x + half_width``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, fx : float
        The point of contact (x, f(x)).
    slope : float
        df/dx at x.
    half_width : float
        How far the line reaches either side of x.

    Returns
    -------
    matplotlib.lines.Line2D
        Update it with :func:`update_tangent`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> draw_tangent(ax, 1.0, 1.0, 2.0, half_width=0.5).get_xydata().tolist()
    [[0.5, 0.0], [1.5, 2.0]]
    >>> plt.close(fig)
    """
    options.setdefault("color", "C2")
    options.setdefault("linestyle", "--")
    options.setdefault("label", "tangent")
    xs = np.array([x - half_width, x + half_width])
    (line,) = ax.plot(xs, fx + slope * (xs - x), **options)
    return line


def draw_error_study(ax, study, label: str | None = None, mark_best: bool = True, **options):
    """Draw an :class:`~lecture_lib.ErrorStudy` on log-log axes: error against step h.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Set to log scale on both axes.
    study : ErrorStudy
        From :func:`~lecture_lib.finite_difference_error`.
    label : str, optional
        Default: the study's method.
    mark_best : bool
        Also mark the best step (the bottom of the V) with a star.

    Returns
    -------
    dict
        ``line``: the errors against ``study.hs`` (steps with exactly zero error are left
        out, as a log axis cannot show them); ``best``: the star at
        ``(study.best_step(), min error)``, or None.
    """
    ax.set_xscale("log")
    ax.set_yscale("log")
    keep = study.errors > 0
    options.setdefault("marker", ".")
    (line,) = ax.plot(study.hs[keep], study.errors[keep],
                      label=label if label is not None else study.method, **options)
    best = None
    if mark_best:
        best = draw_points(ax, study.best_step(), float(np.min(study.errors)), marker="*",
                           markersize=14, color=line.get_color(), markeredgecolor="k",
                           label=f"best h = {study.best_step():.1e}")
    ax.set_xlabel("step h")
    ax.set_ylabel("|approximation - exact|")
    return {"line": line, "best": best}


def draw_power_law(ax, hs, c: float, p: float, **options):
    """Draw the guide line c·h**p over ``hs``: a straight line of slope p on log-log axes.

    Returns
    -------
    matplotlib.lines.Line2D
    """
    hs = np.asarray(hs, dtype=float)
    options.setdefault("color", "0.5")
    options.setdefault("linestyle", ":")
    options.setdefault("label", f"∝ h^{p:g}")
    (line,) = ax.plot(hs, c * hs**p, **options)
    return line


def mark_steps(ax, steps: dict, **options):
    """Draw a vertical line at each named step h, e.g. ``{"√ε": 1.5e-8}``.

    Returns
    -------
    list of matplotlib.lines.Line2D
        One per step, labelled with its name and value.
    """
    lines = []
    for i, (name, h) in enumerate(steps.items()):
        kw = {"color": f"C{i + 4}", "linestyle": "--", "linewidth": 1.0, **options}
        lines.append(ax.axvline(h, label=f"{name} = {h:.1e}", **kw))
    return lines


def draw_goal(ax, goal: float, **options):
    """Draw the horizontal line y = g that the descent aims for.

    Returns
    -------
    matplotlib.lines.Line2D
        Move it with ``line.set_ydata([g, g])``.
    """
    options.setdefault("color", "k")
    options.setdefault("linewidth", 0.8)
    options.setdefault("label", "g")
    return ax.axhline(goal, **options)


def _descent_segments(result, k: int):
    """Tangent segments and vertical drops of the first k steps of a descent."""
    xs, fs, slopes = result.xs, result.fs, result.slopes
    tangents, drops = [], []
    for i in range(k):
        x_next = xs[i + 1]
        y_tangent = fs[i] + slopes[i] * (x_next - xs[i])  # where the tangent line is at x_{i+1}
        tangents.append([(xs[i], fs[i]), (x_next, y_tangent)])
        drops.append([(x_next, y_tangent), (x_next, fs[i + 1])])
    return tangents, drops


def update_descent_path(artists: dict, result, k: int | None = None) -> int:
    """Show the first ``k`` steps of ``result`` in the artists of :func:`draw_descent_path`.

    Returns
    -------
    int
        The number of steps shown, ``min(k, result.iterations)``.
    """
    k = result.iterations if k is None else int(np.clip(k, 0, result.iterations))
    artists["points"].set_data(result.xs[: k + 1], result.fs[: k + 1])
    tangents, drops = _descent_segments(result, k)
    artists["tangents"].set_segments(tangents)
    artists["drops"].set_segments(drops)
    artists["current"].set_data([result.xs[k]], [result.fs[k]])
    return k


def draw_descent_path(ax, result, k: int | None = None, color: str = "C3"):
    """Draw the iterations of a :class:`~lecture_lib.DescentResult` on the curve of f.

    Step i follows the tangent at (x_i, f(x_i)) to x_{i+1} (with β = 1, to where the tangent
    reaches g), then drops vertically to (x_{i+1}, f(x_{i+1})).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    result : DescentResult
        From :func:`~lecture_lib.gradient_descent`.
    k : int, optional
        Show only the first k steps (``xs[:k + 1]``). Default: all of them.
    color : str

    Returns
    -------
    dict
        ``points`` (Line2D of x_0..x_k against f(x_0)..f(x_k)), ``tangents`` and ``drops``
        (LineCollections, one segment per step), ``current`` (Line2D, the point x_k).
        Update them with :func:`update_descent_path`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import gradient_descent
    >>> r = gradient_descent(lambda x: x**2, 1.0, goal=2.0, dfdx=lambda x: 2 * x)
    >>> fig, ax = plt.subplots()
    >>> artists = draw_descent_path(ax, r, k=1)
    >>> artists["points"].get_xydata().tolist()
    [[1.0, 1.0], [1.5, 2.25]]
    >>> artists["tangents"].get_segments()[0].tolist()  # tangent at x0 reaches g = 2
    [[1.0, 1.0], [1.5, 2.0]]
    >>> plt.close(fig)
    """
    artists = {
        "tangents": ax.add_collection(LineCollection([], colors=color, linestyles="--",
                                                     linewidths=1.2, label="tangent steps")),
        "drops": ax.add_collection(LineCollection([], colors=color, linestyles=":",
                                                  linewidths=1.0)),
    }
    (artists["points"],) = ax.plot([], [], "o", color=color, markersize=5, zorder=3,
                                   label="x_i, f(x_i)")
    (artists["current"],) = ax.plot([], [], "o", color=color, markersize=10, zorder=4,
                                    markerfacecolor="none", markeredgewidth=2)
    k = update_descent_path(artists, result, k)
    ax.update_datalim(np.column_stack([result.xs[: k + 1], result.fs[: k + 1]]))
    ax.autoscale_view()
    return artists


def update_error_curve(line, errors, floor: float = 1e-17) -> None:
    """Put ``errors`` (indexed by iteration) into ``line``; exact zeros are drawn at ``floor``."""
    errors = np.asarray(errors, dtype=float)
    line.set_data(np.arange(errors.size), np.maximum(errors, floor))


def draw_error_curve(ax, errors, floor: float = 1e-17, **options):
    """Draw |g − f(x_i)| against the iteration i on a log y-axis.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    errors : array_like, shape (K,)
        One error per iteration, e.g. ``abs(r.goal - r.fs)``.
    floor : float
        Errors that are exactly zero are drawn at this height (a log axis has no 0).

    Returns
    -------
    matplotlib.lines.Line2D
        Update it with :func:`update_error_curve`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> draw_error_curve(ax, [1.0, 0.1, 0.0]).get_xydata().tolist()
    [[0.0, 1.0], [1.0, 0.1], [2.0, 1e-17]]
    >>> plt.close(fig)
    """
    ax.set_yscale("log")
    options.setdefault("marker", "o")
    options.setdefault("markersize", 4)
    errors = np.asarray(errors, dtype=float)
    (line,) = ax.plot(np.arange(errors.size), np.maximum(errors, floor), **options)
    ax.set_xlabel("iteration i")
    ax.set_ylabel("|g - f(x_i)|")
    return line


def draw_path(ax, points, **options):
    """Draw a planar path through ``points``, shape (K, 2), e.g. r(t) sampled over t.

    Returns
    -------
    matplotlib.lines.Line2D
    """
    points = np.asarray(points, dtype=float)
    options.setdefault("color", "0.6")
    (line,) = ax.plot(points[:, 0], points[:, 1], **options)
    return line


def update_arrows(quiver, origins, vectors) -> None:
    """Move the arrows of ``quiver`` to start at ``origins`` with ``vectors``, shapes (K, 2)."""
    origins = np.atleast_2d(np.asarray(origins, dtype=float))
    vectors = np.atleast_2d(np.asarray(vectors, dtype=float))
    quiver.set_offsets(origins)
    quiver.set_UVC(vectors[:, 0], vectors[:, 1])


def draw_arrows(ax, origins, vectors, **options):
    """Draw arrows from ``origins`` along ``vectors`` in data units (length = |vector|).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    origins, vectors : array_like, shape (K, 2) or (2,)
    **options
        Passed to ``ax.quiver`` (``color``, ``label``, ...).

    Returns
    -------
    matplotlib.quiver.Quiver
        ``quiver.U``, ``quiver.V`` hold the vectors; move it with :func:`update_arrows`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> q = draw_arrows(ax, [0.0, 0.0], [1.0, 2.0])
    >>> q.get_offsets().tolist(), q.U.tolist(), q.V.tolist()
    ([[0.0, 0.0]], [1.0], [2.0])
    >>> plt.close(fig)
    """
    origins = np.atleast_2d(np.asarray(origins, dtype=float))
    vectors = np.atleast_2d(np.asarray(vectors, dtype=float))
    options = {"angles": "xy", "scale_units": "xy", "scale": 1.0, "width": 0.006, **options}
    quiver = ax.quiver(origins[:, 0], origins[:, 1], vectors[:, 0], vectors[:, 1], **options)
    ax.update_datalim(np.vstack([origins, origins + vectors]))  # make room for the tips
    ax.autoscale_view()
    return quiver


# --- chains: 2-D and 3-D arms, Jacobian columns, manipulability, IK paths -------------------
def _is_3d(ax) -> bool:
    """True for an ``Axes3D`` (made with ``projection="3d"``)."""
    return getattr(ax, "name", "") == "3d"


def _as_xyz(points) -> np.ndarray:
    """Points (K, 2) or (K, 3) as (K, 3), a planar arm lying in z = 0."""
    points = np.asarray(points, dtype=float)
    if points.shape[1] == 3:
        return points
    return np.column_stack([points, np.zeros(len(points))])


def _set_line(line, points) -> None:
    """Move a Line2D (x, y) or a 3-D Line3D (x, y, z) to ``points`` (K, 2) or (K, 3)."""
    if hasattr(line, "set_data_3d"):
        xyz = _as_xyz(points)
        line.set_data_3d(xyz[:, 0], xyz[:, 1], xyz[:, 2])
    else:
        line.set_data(points[:, 0], points[:, 1])


def _plot(ax, points, **kwargs):
    """One line through ``points``: 2-D on a plain axes, 3-D on an Axes3D."""
    if _is_3d(ax):
        xyz = _as_xyz(points)
        (line,) = ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], **kwargs)
    else:
        (line,) = ax.plot(points[:, 0], points[:, 1], **kwargs)
    return line


def _chain_points(ax, chain, phi) -> np.ndarray:
    """``chain.joint_positions(phi)`` in the axes' dimension: (M + 1, 3) on 3-D axes, else
    the xy-plane, (M + 1, 2) (a spatial chain on plain axes is seen from above)."""
    points = chain.joint_positions(phi)
    return _as_xyz(points) if _is_3d(ax) else points[:, :2]


def draw_chain(ax, chain, phi, *, color="C0", linewidth=3.0, markersize=7.0, alpha=1.0,
               label=None, base=True, tip=True, zorder=3) -> dict:
    """Draw a chain in pose ``phi``: links, joints, base and end effector.

    On a plain axes the chain is drawn in the xy-plane (a planar arm, or a spatial chain
    seen from above); on an ``Axes3D`` it is drawn in 3-D. The vertices are
    ``chain.joint_positions(phi)``: every pivot r'ᵢ, then the end effector e.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or mpl_toolkits.mplot3d.Axes3D
    chain : Chain
        A ``Chain`` or a ``planar_arm``.
    phi : array_like, shape (M,)
        Φ, the joint DOF values.
    color : color
        The links' and joints' color.
    linewidth, markersize, alpha : float
        Line width of the links, size of the joint markers, opacity of everything.
    label : str, optional
        Legend label for the links.
    base, tip : bool
        Draw the base (a black square) and the end effector (a red dot).
    zorder : float

    Returns
    -------
    dict
        ``"links"``: the line through all M + 1 vertices; ``"joints"``: markers at the M
        pivots; ``"base"``, ``"tip"`` (when drawn): markers at r'₁ and at e. Every value
        is a ``Line2D`` (a 3-D ``Line3D`` on an Axes3D); move them with :func:`update_chain`.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import planar_arm
    >>> fig, ax = plt.subplots()
    >>> arm = planar_arm([1.0, 1.0])
    >>> artists = draw_chain(ax, arm, [0.0, np.pi / 2])
    >>> sorted(artists)
    ['base', 'joints', 'links', 'tip']
    >>> np.round(np.column_stack(artists["links"].get_data()), 12) + 0.0
    array([[0., 0.],
           [1., 0.],
           [1., 1.]])
    >>> plt.close(fig)
    """
    points = _chain_points(ax, chain, phi)
    common = dict(alpha=alpha, zorder=zorder)
    artists = {
        "links": _plot(ax, points, color=color, linewidth=linewidth, solid_capstyle="round",
                       label=label, **common),
        "joints": _plot(ax, points[:-1], linestyle="none", marker="o", markersize=markersize,
                        markerfacecolor="white", markeredgecolor=color, markeredgewidth=2,
                        **common),
    }
    if base:
        artists["base"] = _plot(ax, points[:1], linestyle="none", marker="s",
                                markersize=1.6 * markersize, color="black",
                                alpha=alpha, zorder=zorder - 0.1)
    if tip:
        artists["tip"] = _plot(ax, points[-1:], linestyle="none", marker="o",
                               markersize=markersize, color="C3", **common)
    return artists


def update_chain(artists, chain, phi) -> np.ndarray:
    """Move the artists of :func:`draw_chain` to pose ``phi``, in place.

    Parameters
    ----------
    artists : dict
        What :func:`draw_chain` returned.
    chain : Chain
    phi : array_like, shape (M,)

    Returns
    -------
    ndarray, shape (M + 1, 2) or (M + 1, 3)
        The vertices now drawn (``chain.joint_positions(phi)`` in the axes' dimension).
    """
    points = _chain_points(artists["links"].axes, chain, phi)
    _set_line(artists["links"], points)
    _set_line(artists["joints"], points[:-1])
    if "base" in artists:
        _set_line(artists["base"], points[:1])
    if "tip" in artists:
        _set_line(artists["tip"], points[-1:])
    return points


def draw_shadow(ax, chain, phi, *, color="0.75", linewidth=2.0, **options):
    """The chain's shadow on the floor of an Axes3D: its vertices with z set to the lowest z.

    A 3-D chain is hard to read on a flat screen; its shadow on the floor tells where it is
    over the xy-plane. Call :func:`frame_chain` first, so the floor is where it stays.

    Returns
    -------
    Line3D
        Move it with :func:`update_shadow`.
    """
    points = _shadow_points(ax, chain, phi)
    return _plot(ax, points, color=color, linewidth=linewidth, marker="o", markersize=3,
                 zorder=1, **options)


def _shadow_points(ax, chain, phi) -> np.ndarray:
    points = _as_xyz(chain.joint_positions(phi)).copy()
    points[:, 2] = ax.get_zlim()[0]
    return points


def update_shadow(line, chain, phi) -> None:
    """Move the shadow of :func:`draw_shadow` to pose ``phi``."""
    _set_line(line, _shadow_points(line.axes, chain, phi))


def frame_chain(ax, chain, *, margin=0.15, grid=True) -> None:
    """Fix the axes' limits so ``chain`` fits in every pose, with equal scales.

    The limits are a box of half-width ``reach + margin`` about the base (in 3-D a cube,
    with labelled x, y, z axes), so the view does not jump as a slider moves the chain.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
    chain : Chain
    margin : float
        Extra room beyond the chain's reach, in chain units.
    grid : bool
    """
    reach = chain.reach if np.isfinite(chain.reach) else 2.0
    half = reach + margin
    base = chain.base
    ax.set_xlim(base[0] - half, base[0] + half)
    ax.set_ylim(base[1] - half, base[1] + half)
    if _is_3d(ax):
        ax.set_zlim(base[2] - half, base[2] + half)
        ax.set_box_aspect((1, 1, 1), zoom=1.1)
        ax.locator_params(nbins=5)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
    else:
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.grid(grid, alpha=0.3)


def _arrow_polyline(start, vector, head=0.2) -> np.ndarray:
    """One 3-D arrow as a polyline: the shaft, a gap (NaN), then the two barbs of the head.

    Rows: start, end, NaN, barb, end, barb; ``rows[1] - rows[0]`` is the vector.
    """
    start, vector = np.asarray(start, float), np.asarray(vector, float)
    end = start + vector
    length = np.linalg.norm(vector)
    if length < 1e-12:
        return np.vstack([start, end, np.full(3, np.nan), end, end, end])
    d = vector / length
    helper = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    side = np.cross(d, helper)
    side /= np.linalg.norm(side)
    size = head * min(length, 1.0)
    back = end - size * d
    return np.vstack([start, end, np.full(3, np.nan), back + 0.5 * size * side, end,
                      back - 0.5 * size * side])


def _label_position(start, vector, gap=0.08):
    """Where an arrow's label goes: ``gap`` (data units) past its head."""
    length = np.linalg.norm(vector)
    return start + vector * (1.0 + gap / length if length > 1e-12 else 1.0)


def _label_alignment(vector) -> str:
    """Left-align a label past an arrow pointing right, right-align one pointing left."""
    x, length = vector[0], np.linalg.norm(vector)
    return "left" if x > 0.3 * length else "right" if x < -0.3 * length else "center"


def draw_vectors(ax, starts, vectors, *, colors=None, labels=None, width=0.012,
                 zorder=4) -> dict:
    """Arrows from ``starts[k]`` to ``starts[k] + vectors[k]``, drawn to the axes' scale.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
    starts : array_like, shape (K, 2) or (K, 3)
        Where each arrow starts (on a plain axes only x and y are used).
    vectors : array_like, shape (K, 2) or (K, 3)
        Each arrow's vector, in data units (no rescaling).
    colors : sequence of colors, optional
        One per arrow; default ``C1``, ``C2``, ...
    labels : sequence of str, optional
        Text written just past each arrow's head (e.g. ``r"$\\partial e/\\partial\\phi_1$"``).
    width : float
        Shaft width of the 2-D arrows, as a fraction of the axes' width.
    zorder : float

    Returns
    -------
    dict
        ``"arrows"``: on a plain axes one ``Quiver`` (``get_offsets()`` are the starts,
        ``U``, ``V`` the vectors); on an Axes3D a list of one ``Line3D`` per arrow whose
        first two vertices are the start and the end. ``"labels"``: a list of ``Text``.
        Move them with :func:`update_vectors`.
    """
    starts, vectors = np.atleast_2d(starts), np.atleast_2d(vectors)
    K = len(vectors)
    colors = [f"C{k + 1}" for k in range(K)] if colors is None else list(colors)
    if _is_3d(ax):
        starts, vectors = _as_xyz(starts), _as_xyz(vectors)
        arrows = [_plot(ax, _arrow_polyline(s, v), color=c, linewidth=2.5, zorder=zorder)
                  for s, v, c in zip(starts, vectors, colors, strict=True)]
    else:
        starts, vectors = starts[:, :2], vectors[:, :2]
        arrows = ax.quiver(starts[:, 0], starts[:, 1], vectors[:, 0], vectors[:, 1],
                           color=colors, angles="xy", scale_units="xy", scale=1.0,
                           width=width, zorder=zorder)
    texts = []
    for k, text in enumerate(labels or []):
        where = _label_position(starts[k], vectors[k])
        texts.append(ax.text(*where, text, color=colors[k], fontsize=11,
                             ha=_label_alignment(vectors[k]), va="center", zorder=zorder))
    return {"arrows": arrows, "labels": texts}


def update_vectors(artists, starts, vectors) -> None:
    """Move the arrows (and labels) of :func:`draw_vectors` in place.

    Parameters
    ----------
    artists : dict
        What :func:`draw_vectors` returned.
    starts, vectors : array_like, shape (K, 2) or (K, 3)
    """
    starts, vectors = np.atleast_2d(starts), np.atleast_2d(vectors)
    arrows = artists["arrows"]
    if isinstance(arrows, list):  # 3-D: one polyline per arrow
        starts, vectors = _as_xyz(starts), _as_xyz(vectors)
        for line, s, v in zip(arrows, starts, vectors, strict=True):
            _set_line(line, _arrow_polyline(s, v))
    else:
        starts, vectors = starts[:, :2], vectors[:, :2]
        arrows.set_offsets(starts)
        arrows.set_UVC(vectors[:, 0], vectors[:, 1])
    for text, s, v in zip(artists["labels"], starts, vectors, strict=False):
        where = _label_position(s, v)
        if hasattr(text, "set_position_3d"):
            text.set_position_3d(where)
        else:
            text.set_position(where)
        text.set_horizontalalignment(_label_alignment(v))


def draw_jacobian_columns(ax, chain, phi, *, scale=1.0, labels=True, colors=None) -> dict:
    """The columns ∂e/∂φᵢ of ``chain.jacobian(phi)`` as arrows at the end effector.

    Each arrow shows how e moves per unit increase of one φᵢ (scaled by ``scale``).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
    chain : Chain
    phi : array_like, shape (M,)
    scale : float
        Arrow length per unit of ∂e/∂φᵢ.
    labels : bool
        Label each arrow ∂e/∂φᵢ.
    colors : sequence of colors, optional

    Returns
    -------
    dict
        As :func:`draw_vectors`; move them with :func:`update_jacobian_columns`.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import planar_arm
    >>> fig, ax = plt.subplots()
    >>> arm = planar_arm([1.0, 1.0])
    >>> q = draw_jacobian_columns(ax, arm, [0.0, np.pi / 2])["arrows"]
    >>> np.round(np.vstack([q.U, q.V]), 12) + 0.0  # = arm.jacobian(phi)
    array([[-1., -1.],
           [ 1.,  0.]])
    >>> plt.close(fig)
    """
    e, J = chain.end_effector(phi), chain.jacobian(phi)
    names = [rf"$\partial e/\partial\phi_{i + 1}$" for i in range(chain.dof)] if labels else None
    return draw_vectors(ax, np.tile(e, (chain.dof, 1)), scale * J.T, colors=colors,
                        labels=names)


def update_jacobian_columns(artists, chain, phi, *, scale=1.0) -> np.ndarray:
    """Move the arrows of :func:`draw_jacobian_columns` to pose ``phi``; returns J."""
    e, J = chain.end_effector(phi), chain.jacobian(phi)
    update_vectors(artists, np.tile(e, (chain.dof, 1)), scale * J.T)
    return J


def ellipse_points(J, center, n=121) -> np.ndarray:
    """Points ``center + J u`` for unit vectors u = (cos t, sin t), t in [0, 2π]: shape (n, 2).

    For a 2x2 Jacobian this is the manipulability ellipse {J u : |u| = 1}: the end-effector
    velocities that unit joint speeds can produce. It flattens to a segment when J is
    singular (det J = 0). For M > 2 joints, u runs over the unit circle spanned by J's two
    leading right singular vectors, which traces the same ellipse.

    Parameters
    ----------
    J : array_like, shape (2, M)
    center : array_like, shape (2,)
    n : int
        Number of points, the first and the last equal.

    Returns
    -------
    ndarray, shape (n, 2)

    Examples
    --------
    >>> J = np.array([[2.0, 0.0], [0.0, 1.0]])  # semi-axes 2 along x, 1 along y
    >>> ellipse_points(J, [1.0, 0.0], n=5).round(12) + 0.0
    array([[ 3.,  0.],
           [ 1.,  1.],
           [-1.,  0.],
           [ 1., -1.],
           [ 3.,  0.]])
    """
    J = np.asarray(J, dtype=float)
    t = np.linspace(0.0, 2.0 * np.pi, n)
    u = np.vstack([np.cos(t), np.sin(t)])
    if J.shape[1] != 2:
        _, _, vt = np.linalg.svd(J)
        u = vt[:2].T @ u
    return np.asarray(center, dtype=float)[:2] + (J[:2] @ u).T


def draw_manipulability(ax, J, center, *, n=121, color="C4", **options):
    """The manipulability ellipse {J u : |u| = 1} drawn at ``center`` (usually e).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    J : array_like, shape (2, M)
    center : array_like, shape (2,)
    n : int
        Number of points on the ellipse.
    color : color
    **options
        Passed to ``ax.plot``.

    Returns
    -------
    matplotlib.lines.Line2D
        Its vertices are :func:`ellipse_points`; move it with :func:`update_manipulability`.
    """
    points = ellipse_points(J, center, n)
    options = {"linewidth": 1.5, "linestyle": "--", **options}
    (line,) = ax.plot(points[:, 0], points[:, 1], color=color, **options)
    return line


def update_manipulability(line, J, center) -> np.ndarray:
    """Move the ellipse of :func:`draw_manipulability`; returns its new points."""
    points = ellipse_points(J, center, len(line.get_xdata()))
    line.set_data(points[:, 0], points[:, 1])
    return points


def draw_ik_path(ax, points, *, color="C3", marker=".", **options):
    """A polyline through ``points`` (K, 2) or (K, 3), e.g. the end effector's IK path.

    Returns
    -------
    Line2D or Line3D
        Move it with :func:`update_points`.
    """
    options = {"linewidth": 1.2, "markersize": 5, **options}
    return _plot(ax, np.atleast_2d(points), color=color, marker=marker, **options)


def update_points(line, points) -> None:
    """Move a line of :func:`draw_ik_path` (or :func:`draw_goal_marker`) to ``points``, in place."""
    _set_line(line, np.atleast_2d(np.asarray(points, dtype=float)))


def draw_goal_marker(ax, goal, *, color="C2", marker="*", markersize=16, **options):
    """The goal g as a star (2-D or 3-D), on top of the arm; move it with :func:`update_points`."""
    options = {"zorder": 5, **options}
    return _plot(ax, np.atleast_2d(goal), linestyle="none", color=color, marker=marker,
                 markersize=markersize, markeredgecolor="black", **options)


def draw_error_history(ax, errors, *, color="C0", marker="o", **options):
    """``errors[k] = |g - e(Φ_k)|`` against iteration k on a log scale.

    Returns
    -------
    Line2D
        Move it with :func:`update_error_history`.
    """
    errors = np.asarray(errors, dtype=float)
    options = {"markersize": 3, "linewidth": 1.2, **options}
    (line,) = ax.semilogy(np.arange(len(errors)), errors, color=color, marker=marker,
                          **options)
    ax.set_xlabel("iteration k")
    ax.set_ylabel(r"error $|g - e|$")
    ax.grid(True, which="both", alpha=0.3)
    return line


def update_error_history(line, errors) -> None:
    """Move the line of :func:`draw_error_history` to a new error history."""
    errors = np.asarray(errors, dtype=float)
    line.set_data(np.arange(len(errors)), errors)


# --- comparing solvers: convergence curves, basins of convergence -------------------------
#: One color per IK method, shared by every comparison figure and demo.
METHOD_COLORS = {"inverse": "C5", "transpose": "C1", "pinv": "C2", "dls": "C0", "ccd": "C4"}

#: The classes of a basins picture: (name, color), indexed by :func:`basin_labels`.
BASIN_CLASSES = (
    ("converged, elbow up (sin φ₂ < 0)", "#4c9be8"),
    ("converged, elbow down (sin φ₂ > 0)", "#f5a142"),
    ("stalled", "#222222"),
    ("singular", "#d62728"),
    ("max_iter", "#9a9a9a"),
    ("unreachable", "#9467bd"),
)


def _curve_color(name, i, colors):
    if colors is not None and name in colors:
        return colors[name]
    return METHOD_COLORS.get(name, f"C{i % 10}")


def draw_convergence(ax, errors, *, x=None, colors=None, styles=None, tol=None,
                     xscale="linear", yscale="log", xlabel="iteration k",
                     ylabel="error |g − e|", linewidth=2.0, legend=True) -> dict:
    """Draw one curve per method (or per setting): typically the errors of an IK history.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    errors : dict of str to array_like, shape (K,)
        The curves by name, e.g. ``{"dls": r.errors, "pinv": r2.errors}``; ``errors[k]``
        is drawn at ``x[k]`` (default: ``k``, the iteration). Names that are methods get
        their :data:`METHOD_COLORS`.
    x : array_like, shape (K,), optional
        Common abscissae, e.g. the distance to a singular pose.
    colors : dict of str to color, optional
        Overrides the colors by name.
    styles : dict of str to dict, optional
        Extra line properties by name, e.g. ``{"inverse": {"linewidth": 6}}`` to show a
        curve that another one covers.
    tol : float, optional
        Also draw the stopping tolerance as a dotted horizontal line (key ``"tol"``).
    xscale, yscale : {"linear", "log"}
    xlabel, ylabel : str
    linewidth : float
    legend : bool

    Returns
    -------
    dict of str to Line2D
        One line per name, holding exactly the data given (move it with
        :func:`update_convergence`); plus ``"tol"`` when ``tol`` is given.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> lines = draw_convergence(ax, {"dls": [1.0, 0.1, 0.001], "ccd": [1.0, 0.5]})
    >>> lines["dls"].get_ydata().tolist(), lines["ccd"].get_xdata().tolist()
    ([1.0, 0.1, 0.001], [0.0, 1.0])
    >>> plt.close(fig)
    """
    lines = {}
    for i, (name, ys) in enumerate(errors.items()):
        ys = np.asarray(ys, dtype=float)
        xs = np.arange(ys.size, dtype=float) if x is None else np.asarray(x, dtype=float)
        style = dict(color=_curve_color(name, i, colors), linewidth=linewidth, marker="o",
                     markersize=3, label=name)
        style.update((styles or {}).get(name, {}))
        (lines[name],) = ax.plot(xs, ys, **style)
    if tol is not None:
        lines["tol"] = ax.axhline(tol, color="black", linestyle=":", linewidth=1.0,
                                  label=f"tol = {tol:g}")
    ax.set_xscale(xscale)
    ax.set_yscale(yscale)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="major", alpha=0.3)
    if legend:
        ax.legend(fontsize="small")
    return lines


def update_convergence(lines, errors) -> None:
    """Give the curves of :func:`draw_convergence` new data, in place.

    Parameters
    ----------
    lines : dict of str to Line2D
        What :func:`draw_convergence` returned.
    errors : dict of str to array_like, shape (K,)
        New curves for some or all of the names; each is drawn at k = 0, 1, ..., K - 1.
    """
    for name, ys in errors.items():
        ys = np.asarray(ys, dtype=float)
        lines[name].set_data(np.arange(ys.size, dtype=float), ys)


def draw_comparison(ax, table, *, colors=None, ylabel="", yscale="linear", fmt="{:.0f}",
                    wrap=None, legend=True) -> dict:
    """Grouped bars: one group per chain (or case), one bar per method, value on top.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    table : dict of str to dict of str to float
        ``table[group][method]``, e.g. ``{"2-link": {"dls": 100.0, "ccd": 82.7}}``. Each
        group's bars are centred on its tick; a method may be missing from a group.
    colors : dict of str to color, optional
        Overrides :data:`METHOD_COLORS`.
    ylabel : str
    yscale : {"linear", "log"}
    fmt : str
        Format of the value written above each bar.
    wrap : int, optional
        Break the group names into lines of at most this many characters (at spaces).
    legend : bool

    Returns
    -------
    dict of (str, str) to Rectangle
        ``bars[group, method]``, whose height is ``table[group][method]``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> bars = draw_comparison(ax, {"a": {"dls": 3.0, "ccd": 5.0}, "b": {"dls": 4.0}})
    >>> float(bars["a", "ccd"].get_height()), len(bars)
    (5.0, 3)
    >>> plt.close(fig)
    """
    groups = list(table)
    methods = list(dict.fromkeys(m for g in groups for m in table[g]))
    width = 0.8 / max(max(len(table[g]) for g in groups), 1)
    bars = {}
    for i, group in enumerate(groups):
        present = [m for m in methods if m in table[group]]
        for k, method in enumerate(present):
            value = float(table[group][method])
            x = i + (k - 0.5 * (len(present) - 1)) * width
            (bar,) = ax.bar(x, value, width=0.92 * width,
                            color=_curve_color(method, methods.index(method), colors),
                            label=method if method not in {m for _, m in bars} else None)
            ax.annotate(fmt.format(value), (x, value), ha="center", va="bottom", fontsize=7,
                        xytext=(0, 1), textcoords="offset points")
            bars[group, method] = bar
    names = groups if wrap is None else [textwrap.fill(g, wrap) for g in groups]
    ax.set_xticks(range(len(groups)), names)
    ax.set_yscale(yscale)
    ax.set_ylabel(ylabel)
    ax.margins(y=0.15)
    if legend:
        ax.legend(fontsize="small", ncols=len(methods), loc="lower center",
                  bbox_to_anchor=(0.5, 1.0), frameon=False)
    return bars


def basin_labels(status, phi, elbow: int = 1) -> np.ndarray:
    """The class of each solve in a basins picture: which solution, or why it failed.

    Parameters
    ----------
    status : array_like of str, shape (B,)
        ``rs.status`` of an :class:`~lecture_lib.ik.IKBatchResult`.
    phi : array_like, shape (B, M)
        ``rs.phi``; the sign of sin φ at joint ``elbow`` tells the two solutions of a
        2-link arm apart.
    elbow : int
        Index of the elbow joint (1 for the lecture's 2-link arm).

    Returns
    -------
    ndarray of int, shape (B,)
        An index into :data:`BASIN_CLASSES`: 0 converged with sin φ_elbow < 0 (elbow up),
        1 converged with sin φ_elbow > 0 (elbow down), 2 stalled, 3 singular,
        4 max_iter, 5 unreachable.

    Examples
    --------
    >>> basin_labels(["converged", "converged", "singular"], [[0, -1.0], [0, 1.0], [0, 0]])
    array([0, 1, 3])
    """
    status = np.asarray(status).astype(str)
    phi = np.asarray(phi, dtype=float)
    names = ["converged", "converged", "stalled", "singular", "max_iter", "unreachable"]
    labels = np.array([names.index(s) for s in status], dtype=int)
    down = np.sin(phi[:, elbow]) > 0
    labels[(status == "converged") & down] = 1
    return labels


def draw_basins(ax, result, shape, extent, *, elbow: int = 1, title=None) -> dict:
    """Colour a grid of start poses by the outcome of solving from each one.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    result : IKBatchResult
        :func:`~lecture_lib.ik.solve_ik_batch` run from the grid's start poses, in
        row-major order: start ``k`` is cell ``(k // shape[1], k % shape[1])``, row = φ₂,
        column = φ₁ (as ``np.meshgrid(phi1s, phi2s)`` gives them).
    shape : (int, int)
        (number of φ₂ values, number of φ₁ values).
    extent : (float, float, float, float)
        (φ₁ min, φ₁ max, φ₂ min, φ₂ max) of the grid, for the axes.
    elbow : int
        See :func:`basin_labels`.
    title : str, optional

    Returns
    -------
    dict
        ``"image"``: the AxesImage, whose array is ``basin_labels(...)`` in ``shape``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import planar_arm, solve_ik_batch
    >>> arm = planar_arm([1.0, 1.0])
    >>> P1, P2 = np.meshgrid([-1.0, 1.0], [-1.0, 1.0])
    >>> starts = np.column_stack([P1.ravel(), P2.ravel()])
    >>> rs = solve_ik_batch(arm, np.tile([1.2, 0.8], (4, 1)), phi0=starts)
    >>> fig, ax = plt.subplots()
    >>> draw_basins(ax, rs, (2, 2), (-1, 1, -1, 1))["image"].get_array().shape
    (2, 2)
    >>> plt.close(fig)
    """
    from matplotlib.colors import ListedColormap

    labels = basin_labels(result.status, result.phi, elbow=elbow).reshape(shape)
    cmap = ListedColormap([c for _, c in BASIN_CLASSES])
    image = ax.imshow(labels, origin="lower", extent=extent, cmap=cmap, vmin=-0.5,
                      vmax=len(BASIN_CLASSES) - 0.5, interpolation="nearest", aspect="auto")
    ax.set_xlabel("start φ₁")
    ax.set_ylabel("start φ₂")
    if title is not None:
        ax.set_title(title, fontsize="medium")
    return {"image": image}


def draw_basin_legend(ax, classes=None) -> dict:
    """Turn ``ax`` into the legend of :func:`draw_basins` (one patch per class).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        An axes to give up for the legend (its frame is hidden).
    classes : sequence of int, optional
        Which classes of :data:`BASIN_CLASSES` to list (default: all).

    Returns
    -------
    dict
        ``"legend"``: the Legend; ``"patches"``: its handles, in order.
    """
    from matplotlib.patches import Patch

    classes = range(len(BASIN_CLASSES)) if classes is None else classes
    patches = [Patch(color=BASIN_CLASSES[k][1], label=BASIN_CLASSES[k][0]) for k in classes]
    ax.set_axis_off()
    legend = ax.legend(handles=patches, loc="center", fontsize="small", frameon=False)
    return {"legend": legend, "patches": patches}
