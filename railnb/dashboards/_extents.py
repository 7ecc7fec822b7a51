"""Where an axes draws, by its limits: ``get_tightbbox`` in parts, each cached.

A dashboard that redraws one axes of several (its limits changed) repaints the region the
axes covered before and covers now, ticks and labels included, and every neighbour that
reaches into it (:meth:`railnb.dashboards._base.Dashboard._redraw_axes`). Matplotlib's
``Axes.get_tightbbox`` gives that region; it lays out both axes' ticks and labels and
the spines' ticks every time: 6–15 ms here, about half the cost of drawing the axes.

Yet a slider that rescales y leaves the x axis as it was. The extent is the union of

* the x axis (its tick labels, label, offset text), which depends on the x limits alone;
* the y axis, on the y limits alone;
* the frame: the axes' box and its spines with their tick marks, which stay where they
  are (the tick marks move along the spines; the frame counts them as if one were in
  view, as it nearly always is);
* the titles and any unclipped artist (a text, an annotation), measured every time.

Legends are left out: the dashboards keep them as pixels of their own, over everything.
:class:`AxesExtents` caches the first three by what they depend on and by the axes' place
(the canvas size, its position in the figure), so that a move that rescales one axis
measures that axis only. An axes whose parts are not independent gets Matplotlib's whole
``get_tightbbox``: a fixed aspect, a spine moved into the data (its x axis would follow
the y limits), a colorbar, labels aligned with another axes', or a title that Matplotlib
places above the tick labels on each draw.

Three of those facts are private to Matplotlib (:mod:`._mpl_compat` reads them, checked);
where one is unknown — another Matplotlib, or ``RAILNB_PUBLIC_MPL=1`` — the axes gets the
whole ``get_tightbbox``, cached by the limits of every axes of the figure.
"""

from __future__ import annotations

from matplotlib.legend import Legend
from matplotlib.spines import Spine
from matplotlib.ticker import NullLocator
from matplotlib.transforms import Bbox

from . import _mpl_compat as compat

__all__ = ["AxesExtents"]


class AxesExtents:
    """``ax.get_tightbbox`` at any limits, cached: whole, and in parts (module docstring)."""

    def __init__(self, size: int = 64):
        self.size = size
        self._whole: dict = {}  # axes -> {(limits, canvas size): Bbox}
        self._parts: dict = {}  # axes -> {(part, its limits, canvas size): Bbox or None}

    def get(self, ax, limits, renderer, canvas_size):
        """The extent of ``ax`` with ``limits`` ((xlim, ylim)) on a canvas of ``canvas_size``
        (width, height and origin, px), where the axes is now in the figure.

        Limits other than the current ones are put on the axes for the moment, without
        events and leaving autoscaling as it is."""
        cache = self._whole.setdefault(ax, {})
        place = (canvas_size, tuple(ax.get_position().bounds))  # a resized canvas, a new layout
        key = (limits, place)
        aligned = compat.labels_aligned(ax)
        if aligned is None:  # unknown: its labels may follow the other axes' tick labels
            key += (tuple((a.get_xlim(), a.get_ylim()) for a in ax.figure.axes if a is not ax),)
        elif aligned:  # its labels follow other axes' tick labels: nothing to keep
            cache.clear()
        if key not in cache:
            if len(cache) >= self.size:
                cache.clear()
            now = (ax.get_xlim(), ax.get_ylim())
            if limits != now:
                ax.set_xlim(limits[0], emit=False, auto=None)
                ax.set_ylim(limits[1], emit=False, auto=None)
            try:
                cache[key] = self._measure(ax, limits, renderer, place)
            finally:
                if limits != now:
                    ax.set_xlim(now[0], emit=False, auto=None)
                    ax.set_ylim(now[1], emit=False, auto=None)
        return cache[key]

    def _measure(self, ax, limits, renderer, place):
        if not composable(ax):
            return ax.get_tightbbox(renderer)
        parts = self._parts.setdefault(ax, {})
        if len(parts) >= 2 * self.size:
            parts.clear()
        boxes = []
        for name, axis, lim in (("x", ax.xaxis, limits[0]), ("y", ax.yaxis, limits[1])):
            key = (name, lim, place)
            if key not in parts:
                parts[key] = axis.get_tightbbox(renderer) if ax.axison and axis.get_visible() else None
            boxes.append(parts[key])
        key = ("frame", place)
        if key not in parts:
            parts[key] = Bbox.union([_tick_reach(ax, renderer)]
                                    + [s.get_window_extent(renderer) for s in ax.spines.values()
                                       if s.get_visible()])
        boxes.append(parts[key])
        boxes += [t.get_window_extent(renderer) for t in _titles(ax) if t.get_visible() and t.get_text()]
        extra = [a.get_tightbbox(renderer) for a in ax.get_default_bbox_extra_artists()
                 if not isinstance(a, (Spine, Legend)) and a is not ax.patch]
        boxes += [b for b in extra if b is not None and compat.counts_in_tightbbox(b)]
        return Bbox.union([b for b in boxes if b is not None and (b.width or b.height)])


def _tick_reach(ax, renderer):
    """The axes' box, grown on each side by the tick marks that stick out of it there.

    Matplotlib grows a spine's extent by the length of its ticks when at least one is
    drawn, i.e. in view; the frame is cached across limits, so it assumes one is, unless
    the axis has no ticks at all (a NullLocator)."""
    x0, y0, x1, y1 = ax.get_window_extent(renderer).extents
    points = ax.figure.dpi / 72.0
    for axis, (low, high) in ((ax.xaxis, ("y0", "y1")), (ax.yaxis, ("x0", "x1"))):
        if not (ax.axison and axis.get_visible()):
            continue
        below = above = 0.0  # the longest tick mark out of each side (major and minor overlap)
        for tick, locator in ((axis.majorTicks[0], axis.get_major_locator()),
                              (axis.minorTicks[0], axis.get_minor_locator())):
            if isinstance(locator, NullLocator):  # never a tick to draw
                continue
            out = {"out": 1.0, "in": 0.0}.get(tick.get_tickdir(), 0.5) * tick.tick1line.get_markersize() * points
            if tick.tick1line.get_visible():  # bottom or left
                below = max(below, out)
            if tick.tick2line.get_visible():  # top or right
                above = max(above, out)
        x0, y0 = (x0, y0 - below) if low == "y0" else (x0 - below, y0)
        x1, y1 = (x1, y1 + above) if high == "y1" else (x1 + above, y1)
    return Bbox([[x0, y0], [x1, y1]])


def _titles(ax):
    """The titles of ``ax`` that can have an extent: all three, or the centre one alone when
    the left and right ones are empty and not to be had (:func:`composable` refuses the rest)."""
    return [ax.title, *(compat.side_titles(ax) or [])]


def composable(ax) -> bool:
    """Whether the extent of ``ax`` is the union of independent parts (module docstring)."""
    if ax.get_aspect() != "auto":  # its box would follow its limits
        return False
    if compat.labels_aligned(ax) is not False:  # aligned, or unknown
        return False
    for spine in ax.spines.values():  # a colorbar's outline, a polar axes: not these parts
        if spine.spine_type not in ("left", "right", "bottom", "top") or spine.get_position() != ("outward", 0.0):
            return False
    sides = ax.get_title("left") or ax.get_title("right")
    if sides and compat.side_titles(ax) is None:
        return False
    if (ax.get_title() or sides) and not compat.titles_fixed(ax):  # moved on each draw, or unknown
        return False
    return not ax.child_axes
