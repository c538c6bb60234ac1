"""Pure drawing functions, by subject: an axes in, artists out.

Every function takes a matplotlib ``ax`` and options and returns the artists it made, so a
notebook cell that draws is one line and a widget can later update those artists in place
(``set_data``, ``set_offsets``, ``set_xy``) instead of redrawing the figure. Every
``draw_X`` makes its artists and fills them with ``update_X``, so what they show is
computed in one place. Nothing here computes kinematics: the numbers come from
``lecture_lib``'s other modules (:mod:`lecture_lib.analysis` for the figures' own math).

- :mod:`~lecture_lib.plotting.common`: new figures, still pictures, points and paths;
- :mod:`~lecture_lib.plotting.scalar`: functions, secants, tangents, error studies, the
  scalar descent path;
- :mod:`~lecture_lib.plotting.chains`: chains, shadows, arrows, Jacobian columns, the
  manipulability ellipse, in 2-D and 3-D;
- :mod:`~lecture_lib.plotting.solvers`: error histories and convergence curves, comparison
  bars, basins of convergence.
"""

from ..analysis import basin_labels
from .chains import (
    VectorArtists,
    draw_chain,
    draw_goal_marker,
    draw_jacobian_columns,
    draw_manipulability,
    draw_shadow,
    draw_vectors,
    draw_workspace,
    frame_chain,
    update_chain,
    update_jacobian_columns,
    update_manipulability,
    update_shadow,
    update_vectors,
)
from .common import (
    PALETTE,
    STILL_DPI,
    Picture,
    draw_points,
    image_bundle,
    live_figure,
    new_figure,
    picture,
    png_bytes,
    show,
    update_points,
    use_course_style,
)
from .frames import FRAME_STYLES, FrameArtists, draw_frame, update_frame
from .scalar import (
    DescentArtists,
    ErrorStudyArtists,
    draw_descent_path,
    draw_error_study,
    draw_function,
    draw_goal,
    draw_power_law,
    draw_rise_run,
    draw_secant,
    draw_secant_line,
    draw_tangent,
    mark_steps,
    update_descent_path,
    update_goal,
    update_rise_run,
    update_secant,
    update_secant_line,
    update_tangent,
)
from .solvers import (
    BASIN_CLASSES,
    METHOD_COLORS,
    BasinArtists,
    BasinLegend,
    draw_basin_legend,
    draw_basins,
    draw_comparison,
    draw_convergence,
    update_convergence,
)
from .trees import (
    MORE_METHOD_STYLES,
    TIP_STYLES,
    draw_fabrik_passes,
    draw_method_curves,
    draw_tree,
    draw_tree_goals,
    fabrik_stages,
    tree_branches,
    update_tree,
    update_tree_goals,
)

__all__ = [
    "BASIN_CLASSES",
    "FRAME_STYLES",
    "METHOD_COLORS",
    "MORE_METHOD_STYLES",
    "PALETTE",
    "STILL_DPI",
    "TIP_STYLES",
    "BasinArtists",
    "BasinLegend",
    "DescentArtists",
    "ErrorStudyArtists",
    "FrameArtists",
    "Picture",
    "VectorArtists",
    "basin_labels",
    "draw_basin_legend",
    "draw_basins",
    "draw_chain",
    "draw_comparison",
    "draw_convergence",
    "draw_descent_path",
    "draw_error_study",
    "draw_fabrik_passes",
    "draw_frame",
    "draw_function",
    "draw_goal",
    "draw_goal_marker",
    "draw_jacobian_columns",
    "draw_manipulability",
    "draw_method_curves",
    "draw_points",
    "draw_power_law",
    "draw_rise_run",
    "draw_secant",
    "draw_secant_line",
    "draw_shadow",
    "draw_tangent",
    "draw_tree",
    "draw_tree_goals",
    "draw_vectors",
    "draw_workspace",
    "fabrik_stages",
    "frame_chain",
    "image_bundle",
    "live_figure",
    "mark_steps",
    "new_figure",
    "picture",
    "png_bytes",
    "show",
    "tree_branches",
    "update_chain",
    "update_convergence",
    "update_descent_path",
    "update_frame",
    "update_goal",
    "update_jacobian_columns",
    "update_manipulability",
    "update_points",
    "update_rise_run",
    "update_secant",
    "update_secant_line",
    "update_shadow",
    "update_tangent",
    "update_tree",
    "update_tree_goals",
    "update_vectors",
    "use_course_style",
]
