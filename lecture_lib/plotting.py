"""Pure drawing functions: an axes in, artists out.

Every function takes a matplotlib ``ax`` and options and returns the artists it made, so a
notebook cell that draws is one line and a widget can later update those artists in place
(``set_data``, ``set_offsets``, ``set_xy``) instead of redrawing the figure.
Nothing here computes kinematics: the numbers come from ``lecture_lib``'s other modules.
"""

from __future__ import annotations


# --- scalar functions: derivatives, secants and tangents, error studies, descent paths ------

# --- chains: 2-D and 3-D arms, Jacobian columns, manipulability, IK paths -------------------

# --- comparing solvers: convergence curves, basins of convergence -------------------------
