"""The interactive demos, by subject: sliders wired to the artists of :mod:`lecture_lib.plotting`.

Each demo is a thin function that builds its figure once and returns a :class:`Demo`: the
figure, its artists, its controls and an ``update`` callback. On every control change only
the artists are updated (``set_data``, ``set_offsets``, ...) and the canvas redraws idle.
A test drives a demo without a browser: ``demo.set(phi1=0.5)`` moves the slider exactly as
a student would, then the test reads ``demo.artists`` and ``demo.readout.value``.

In a notebook, run ``%matplotlib widget`` (ipympl) first; displaying a demo shows the live
widget, and also stores a PNG of the figure, so the notebook reads well with no kernel.
Still figures (``new_figure``, ``picture``) live in :mod:`lecture_lib.plotting`.

- :mod:`~lecture_lib.widgets.base`: sliders with CSS classes, the Demo, readouts;
- :mod:`~lecture_lib.widgets.scalar`: ``secant_demo``, ``descent_demo``, ``velocity_demo``;
- :mod:`~lecture_lib.widgets.chains`: ``fk_demo``, ``jacobian_demo``, ``jacobian3d_demo``
  (built by :func:`~lecture_lib.widgets.chains.chain_demo`);
- :mod:`~lecture_lib.widgets.solvers`: ``ik_demo``, ``ik_methods_demo``, ``follow_demo``;
- :mod:`~lecture_lib.widgets.methods`: ``dls_demo`` (the λ filter), ``ccd_demo`` (turn by
  turn), ``basins_demo`` (pick a start on the basins picture);
- :mod:`~lecture_lib.widgets.poses`: ``pose_demo`` (position only vs the full pose);
- :mod:`~lecture_lib.widgets.trees`: ``y_tree_demo`` (two end effectors), ``nullspace_demo``.
"""

from .base import Demo, View, css_class, int_slider, log_slider, slider, toggle
from .chains import fk_demo, jacobian3d_demo, jacobian_demo, joint_sliders
from .methods import basins_demo, ccd_demo, dls_demo
from .poses import pose_demo
from .scalar import descent_demo, secant_demo, velocity_demo
from .solvers import follow_demo, goal_sliders, ik_demo, ik_methods_demo
from .trees import null_motion, nullspace_demo, y_tree_demo

__all__ = [
    "Demo",
    "View",
    "basins_demo",
    "ccd_demo",
    "css_class",
    "descent_demo",
    "dls_demo",
    "fk_demo",
    "follow_demo",
    "goal_sliders",
    "ik_demo",
    "ik_methods_demo",
    "int_slider",
    "jacobian3d_demo",
    "jacobian_demo",
    "joint_sliders",
    "log_slider",
    "null_motion",
    "nullspace_demo",
    "pose_demo",
    "secant_demo",
    "slider",
    "toggle",
    "velocity_demo",
    "y_tree_demo",
]
