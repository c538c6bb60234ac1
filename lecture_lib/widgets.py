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


def slider(name: str, value: float, lo: float, hi: float, step: float = 0.01,
           description: str | None = None, readout_format: str = ".2f") -> widgets.FloatSlider:
    """A FloatSlider whose default lies inside its range, with the CSS class ``ik-<name>``.

    The class lets a browser test find the slider (``.ik-phi1 [role='slider']``).
    """
    if not lo <= value <= hi:
        raise ValueError(f"slider {name!r}: value {value} must lie in [{lo}, {hi}]")
    s = widgets.FloatSlider(value=value, min=lo, max=hi, step=step,
                            description=description if description is not None else name,
                            readout_format=readout_format, continuous_update=True,
                            layout=widgets.Layout(width="420px"))
    s.add_class(f"ik-{name}")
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
        self.fig.canvas.draw_idle()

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

# --- chains -------------------------------------------------------------------------------

# --- comparing solvers ------------------------------------------------------------------
