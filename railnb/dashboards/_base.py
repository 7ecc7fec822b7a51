"""What every railnb dashboard shares: bounded sliders, one figure built once, timing.

A dashboard is a small class. Its constructor builds the controls (with
:func:`slider`) and the figure (in :meth:`Dashboard.build`), once; every change of a
control calls :meth:`Dashboard.update`, which only sets the data of existing artists,
and then redraws. The redraw blits where it can: the artists a dashboard lists in
:meth:`Dashboard.animated_artists` are drawn over a saved background of everything
else, so a slider move costs a few lines, not the axes, ticks and legend. When an
update changes axis limits (detected automatically), the figure is drawn again whole, and
a legend is drawn again only when what lies under it changed. That engine is
:class:`._blit.Blitter`, one per dashboard (``Dashboard.blit``).
:meth:`Dashboard.fit_limits` rescales an axis only when the data leave it or shrink
well inside it, so that most moves keep the limits and blit. Tests drive it headless with
:meth:`Dashboard.set` and read the artists back; in JupyterLab (``%matplotlib
widget``) :attr:`Dashboard.widget` lays out the controls, the read-outs and the
ipympl canvas: the controls in as many columns as fit, beside the figure when there is room
and above it otherwise, and the figure as wide as the room it gets (:meth:`Dashboard.fit_figure`,
told the width by the browser, :mod:`._frontend`).

Every update is timed (:attr:`Dashboard.timings`, seconds), so a notebook can show
how long a slider move costs. Under ipympl each frame goes to the browser as a PNG, encoded
with less CPU than Matplotlib's own encoding (:mod:`._frames`).
"""

from __future__ import annotations

import re
import threading
import time
from contextlib import contextmanager
from functools import cached_property

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np

from . import _frames
from ._blit import Blitter

__all__ = ["slider", "choice", "picked", "Memo", "Dashboard"]

# The label's width is set by the dashboard's style sheet (the widest label of the
# dashboard, measured in the browser); "initial" (its text's width) where that is missing.
_STYLE = {"description_width": "initial"}


def _text(markup: str) -> str:
    """A read-out cell's text: its inline tags left out, the rest as written."""
    return re.sub(r"<[^>]+>", "", markup).strip()


def slider(description, value, low, high, step, fmt=".3g", *, integer=False, tooltip=""):
    """A bounded slider whose description carries the unit, e.g. ``"speed [km/h]"``.

    The value is clipped into [low, high] so that a preset never starts out of range,
    and kept on the slider's grid (see the code) so that the browser does not round it.
    ``continuous_update`` is on: the figure follows the mouse while dragging.
    """
    cls = widgets.IntSlider if integer else widgets.FloatSlider
    kwargs = {} if integer else {"readout_format": fmt}
    value = min(max(value, low), high)
    if not integer:
        # The browser snaps a slider to min + k·step and sends that back: raise min by
        # the remainder (less than one step, never below the physical bound) so that
        # the preset's value is on the grid and survives unchanged.
        offset = (value - low) % step
        if 1e-9 * step < offset < step * (1 - 1e-9):
            low += offset
    return cls(
        value=value,
        min=low,
        max=high,
        step=step,
        description=description,
        continuous_update=True,
        style=dict(_STYLE),
        tooltip=tooltip,
        **kwargs,
    )


def choice(description, options, value=None, *, tooltip=""):
    """A drop-down list of ``options`` (a list, or a dict label → value) for a dashboard."""
    options = list(options.items()) if isinstance(options, dict) else list(options)
    kwargs = {} if value is None else {"value": value}
    return widgets.Dropdown(options=options, description=description, style=dict(_STYLE),
                            tooltip=tooltip, **kwargs)


def picked(event, ax, x, y, within=12.0):
    """The index of the point (``x[i]``, ``y[i]``, in ``ax``'s data) nearest a plain click on ``ax``
    (left button, no zoom or pan active), if it lies within ``within`` pixels of it; else None."""
    mode = getattr(getattr(event.canvas, "toolbar", None), "mode", "")
    if event.inaxes is not ax or event.xdata is None or mode or event.button != 1:
        return None
    pixels = ax.transData.transform(np.column_stack([x, y]))
    d = np.hypot(pixels[:, 0] - event.x, pixels[:, 1] - event.y)
    i = int(np.argmin(d))
    return i if d[i] <= within else None


class Memo:
    """Results a dashboard keeps between slider moves, by key: the values they depend on.

    ``memo(key, compute)`` is the result for ``key``, computed by ``compute()`` the first
    time; a slider that does not change the key finds it again. When :attr:`size` results are
    held the memo forgets them all (a dashboard moves through its sliders' grid, and the few
    recent results are the ones a step back finds).
    """

    def __init__(self, size: int = 16):
        self.size = size
        self._results: dict = {}

    def __call__(self, key, compute):
        if key not in self._results:
            if len(self._results) >= self.size:
                self._results.clear()
            self._results[key] = compute()
        return self._results[key]


@contextmanager
def _figure(**kwargs):
    """A new figure that does not display itself on creation (ipympl's ``plt.ioff``)."""
    with plt.ioff():
        fig = plt.figure(**kwargs)
    yield fig


class Dashboard:
    """Base class: controls → :meth:`update` (artists only) → ``draw_idle``.

    Subclasses set :attr:`controls` (a dict name → widget) before calling
    ``super().__init__()``, and implement :meth:`build` (make the figure and its
    artists, once) and :meth:`update` (set their data from :meth:`values`).
    :attr:`readout` (an HTML widget) and :attr:`message` (for warnings such as a
    singular case) are theirs to fill.
    """

    title = ""
    figsize = (8.0, 4.5)
    #: The figure sits beside the controls only if it keeps this share of its width at
    #: :attr:`figsize` there; otherwise it goes below them, as wide as the row. [-]
    BESIDE_SCALE = 0.8
    #: The narrowest the figure is ever drawn, as a share of its width at :attr:`figsize`:
    #: a narrower room scrolls rather than squeeze the axes further. [-]
    MIN_SCALE = 0.5
    #: A figure narrower than its designed width leaves this much of its room free, and is
    #: resized only when it no longer fits or would gain more than twice this: the room
    #: changes by a few pixels when a read-out's numbers change width, and a resize costs a
    #: full draw. [CSS px]
    SLACK = 24

    def __init__(self):
        #: Held while the figure changes or draws. The browser's messages may reach the kernel
        #: on more than one thread (ipykernel's subshells: a slider's, the canvas's, the
        #: figure fit's), and a figure must not be laid out on one while it draws on another.
        self.lock = threading.RLock()
        self.readout = widgets.HTML()
        self.message = widgets.HTML()
        self.timings: list[float] = []
        #: How each change was shown: blitted, or drawn in full.
        self.redraws = {"blit": 0, "full": 0}
        with _figure(figsize=self.figsize) as fig:
            self.fig = fig
        self.build()
        #: The blit engine (:mod:`._blit`): the artists of :meth:`animated_artists` drawn over a
        #: saved background, the legends kept as pixels over them.
        self.blit = Blitter(self.fig, self.animated_artists())
        self._configure_canvas()
        self._first_fit = True  # the first update fits the axes tightly, without headroom
        self.update()
        self._first_fit = False
        self.layout()
        for control in self.controls.values():
            control.observe(self._on_change, names="value")

    # -- for subclasses -------------------------------------------------------------------
    def build(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def update(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def layout(self):
        """Lay the figure out, once: after the first :meth:`update`, so that the margins fit
        the preset's tick labels, not the placeholders :meth:`build` put on the axes (too
        narrow a margin lets a neighbour's labels reach into an axes). Default
        ``tight_layout``; a dashboard with its own grid keeps it.
        """
        self.fig.tight_layout()

    def animated_artists(self):
        """The artists that :meth:`update` changes, redrawn by blitting; [] for none.

        Everything not listed must stay as :meth:`build` made it, except axis limits
        (a change of limits triggers a full redraw).
        """
        return []

    def export_table(self) -> dict:
        """The plotted data as ``{name: (unit, values)}`` for the export row; {} for none.

        Subclasses that return columns get CSV / PNG / SVG buttons under the figure
        (:func:`._export.export_row`).
        """
        return {}

    # -- the machinery --------------------------------------------------------------------
    def values(self) -> dict:
        """The current value of every control, by name."""
        return {name: control.value for name, control in self.controls.items()}

    def set(self, **values):
        """Set controls by name, as a user dragging them would (tests, notebooks): all of them, then
        one update and redraw (none if nothing changed, as a slider set to its own value sends no
        event)."""
        unknown = set(values) - set(self.controls)
        if unknown:
            raise KeyError(f"no control named {sorted(unknown)}; controls: {sorted(self.controls)}")
        with self.batch():
            for name, value in values.items():
                self.controls[name].value = value
        return self

    @contextmanager
    def batch(self):
        """Change several controls as one move: no update while inside, one at the end if any value
        changed. Nested batches are one."""
        if self._holding:
            yield
            return
        before = self.values()
        self._holding = True
        try:
            yield
        finally:
            self._holding = False
        if self.values() != before:
            self._on_change(None)

    _holding = False

    def _on_change(self, _change):
        if self._holding:
            return
        with self.lock:
            start = time.perf_counter()
            before = self._limits()
            self.update()
            self._redraw_changed(before)
            self.timings.append(time.perf_counter() - start)
            self.after_update()

    def _redraw_changed(self, before):
        """Blit, or draw the whole figure if some axis limits changed since ``before`` (:meth:`_limits`)."""
        self.redraw(full=self._limits() != before)

    def after_update(self):
        """Called after each move has been shown (a control, or one :meth:`set`), under the lock:
        for what a dashboard does next — schedule a slow result for the release. Default nothing."""

    def _limits(self):
        return [(ax.get_xlim(), ax.get_ylim()) for ax in self.fig.axes]

    def redraw(self, full=True):
        """Show the updated artists: blit them over the saved background (``full=False``), or
        draw the whole figure (:meth:`._blit.Blitter.show`); counted in :attr:`redraws`."""
        self.redraws[self.blit.show(full)] += 1

    def fit_limits(self, ax, low, high, *, axis="y", pad=0.08, slack=0.3, log=False, headroom=0.3):
        """Fit an axis to the data range [low, high], with hysteresis.

        The limits change only when the data leave them, or fill less than ``slack``
        of them; then they are set to the data range plus ``pad`` on each side (in
        decades on a log axis), plus ``headroom`` on a side the data had left, so that
        data that keep growing do not rescale the axis on every move. An inverted axis
        stays inverted.
        """
        get, put = (ax.get_ylim, ax.set_ylim) if axis == "y" else (ax.get_xlim, ax.set_xlim)
        a, b = get()
        inverted = a > b
        lo, hi = min(a, b), max(a, b)
        if log:
            lo, hi, low, high = np.log10([lo, hi, low, high])
        span = high - low
        if not np.isfinite(span):
            return
        if span <= 0:
            span = abs(high) if high else 1.0
        if getattr(self, "_first_fit", False):
            headroom, lo, hi = 0.0, np.inf, -np.inf  # the build's placeholder limits mean nothing
        if low < lo or high > hi or span < slack * (hi - lo):
            below = pad + (headroom if low < lo else 0.0)
            above = pad + (headroom if high > hi else 0.0)
            new = (low - below * span, high + above * span)
            if log:
                new = tuple(10.0 ** np.asarray(new))
            put(*(new[::-1] if inverted else new))

    def _configure_canvas(self):
        canvas = self.fig.canvas
        # The dashboard draws its figure itself (redraw, fit_figure), and leaves it not stale
        # once shown (redraw, Blitter.on_draw). In interactive mode (%matplotlib widget) pyplot asks
        # for a full draw of every stale figure, at once (stale_callback) and after every
        # message from the browser (post_execute); the legends drawn over each new background
        # leave their axes stale, so the figure was drawn again after every draw, forever.
        self.fig.stale_callback = None
        draw = canvas.draw  # the canvas draws under the dashboard's lock, whoever asks

        def locked_draw(*args, **kwargs):
            with self.lock:
                return draw(*args, **kwargs)

        canvas.draw = locked_draw
        # The figure's size as designed, in CSS pixels (ipympl draws at dpi × the screen's
        # device pixel ratio and shows the canvas at this size).
        self._design_px = self._css_size()
        if isinstance(canvas, widgets.DOMWidget):  # ipympl
            _frames.install(canvas)  # the same frames for the browser, encoded faster
            canvas.header_visible = False
            canvas.footer_visible = False
            canvas.toolbar_position = "right"
            # The figure follows the room the layout gives it (fit_figure), not a drag handle.
            canvas.resizable = False

    def _css_size(self):
        """The figure's size in CSS pixels: (width, height)."""
        ratio = getattr(self.fig.canvas, "device_pixel_ratio", 1.0) or 1.0
        width, height = self.fig.get_size_inches() * self.fig.dpi / ratio
        return round(float(width), 2), round(float(height), 2)  # whole pixels, less fit_figure's hair

    def fit_figure(self, width):
        """Fit the figure to a room ``width`` CSS pixels wide (the room it has on the page),
        keeping its proportions: its designed width (:attr:`figsize`) if that fits, else the
        room less :attr:`SLACK`, never narrower than :attr:`MIN_SCALE` of its designed width.
        A figure that fits and is within twice :attr:`SLACK` of that is left as it is. After a
        resize the margins are laid out again, and the next draw saves a new background for
        the blits. Returns the figure's (width, height) [CSS px].

        The browser calls this (through :class:`._frontend.FigureFit`) whenever the room
        changes: a window or side bar resized, the controls moved beside or above the figure.
        """
        room = float(width)
        design_w, design_h = self._design_px
        target = design_w if room >= design_w else room - self.SLACK
        scale = min(1.0, max(self.MIN_SCALE, target / design_w))
        new = (round(design_w * scale), round(design_h * scale))
        with self.lock:
            old = self._css_size()
            fits = old[0] <= max(room, self.MIN_SCALE * design_w) + 0.5
            if fits and (abs(old[0] - new[0]) < 1 or (old[0] < design_w - 0.5 and room - old[0] <= 2 * self.SLACK)):
                return old
            ratio = getattr(self.fig.canvas, "device_pixel_ratio", 1.0) or 1.0
            # a hair over the whole pixels: inches × dpi must not fall a rounding error short
            # of them (Matplotlib 3.8's Agg canvas truncates its size, later ones round it)
            self.fig.set_size_inches((new[0] * ratio + 1e-3) / self.fig.dpi, (new[1] * ratio + 1e-3) / self.fig.dpi,
                                     forward=True)
            self.layout()
            self.fig.canvas.draw_idle()  # a full draw, which saves the background at the new size
            return self._css_size()

    def _fit_to_browser(self, change):
        self.fit_figure(change["new"])
        self.figure_fit.fitted = change["new"]

    def warn(self, text: str = ""):
        """Show a warning above the figure (empty text clears it)."""
        self.message.value = (
            f'<div style="color:#a15c00;font-weight:bold">⚠ {text}</div>' if text else ""
        )

    def show_readout(self, rows):
        """Fill the read-out with a two-column table of (label, formatted value) rows.

        The cells never wrap (the dashboard's style sheet): the read-out is as wide as its
        longest row, and the layout gives it that room.
        """
        rows = [(str(label), str(value)) for label, value in rows]
        self._readout_data = rows
        body = "".join(
            f"<tr><td style='padding-right:1em;white-space:nowrap'>{label}</td>"
            f"<td style='white-space:nowrap'><b>{value}</b></td></tr>"
            for label, value in rows
        )
        self.readout.value = f"<table class='railnb-readout-table'>{body}</table>"

    def readout_rows(self) -> dict:
        """The read-out's rows as shown, {label: value}, their inline tags (bold, sub) left out: the
        data :meth:`show_readout` was given (tests, notebooks)."""
        return {_text(label): _text(value) for label, value in getattr(self, "_readout_data", [])}

    @cached_property
    def widget(self):
        """The dashboard as one widget: title, warnings, controls and read-out, figure, export.

        The layout is the browser's, by CSS (:data:`._frontend.STYLE`): the controls take as
        many columns as fit, each as wide as the widest label plus a slider; the controls and
        the read-out sit beside the figure when the figure keeps at least :attr:`BESIDE_SCALE`
        of its width there, and above it otherwise; the figure is then drawn as wide as its
        room (:meth:`fit_figure`, told the width by :class:`._frontend.FigureFit`).
        """
        from ._frontend import FigureFit

        canvas = self.fig.canvas
        if not isinstance(canvas, widgets.DOMWidget):  # not under ipympl: a static picture
            canvas = widgets.Output()
            with canvas:
                from IPython.display import display

                display(self.fig)
        design_w, _ = self._design_px
        self.figure_fit = FigureFit(preferred=round(design_w), slack=self.SLACK)
        self.figure_fit.observe(self._fit_to_browser, names="width")
        beside = round(self.BESIDE_SCALE * design_w) + 16  # + ipympl's margins round the canvas
        slot = widgets.VBox([canvas, self.figure_fit], layout=widgets.Layout(
            flex=f"1000 1 {beside}px", min_width=f"min(100%, {beside}px)",
            max_width=f"{round(design_w) + 16}px"))
        controls = widgets.Box(list(self.controls.values()))
        panel = widgets.Box([controls, self.readout])
        body = widgets.Box([panel, slot])
        for box, name in ((slot, "figure"), (controls, "controls"), (panel, "panel"),
                          (body, "body"), (self.readout, "readout"), (self.message, "message")):
            box.add_class(f"railnb-{name}")
        header = [widgets.HTML(f"<h3>{self.title}</h3>")] if self.title else []
        children = [*header, self.message, body]
        if self.export_table():
            from ._export import export_row

            children.append(export_row(self))
        root = widgets.VBox(children)
        root.add_class("railnb-dashboard")
        return root

    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget)
