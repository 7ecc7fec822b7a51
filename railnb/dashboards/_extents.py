"""Where an axes draws, by its limits: ``Axes.get_tightbbox``, cached.

A dashboard that redraws one axes of several (its limits changed) repaints the region the
axes covered before and covers now, ticks and labels included, and every neighbour that
reaches into it (:meth:`railnb.dashboards._blit.Blitter._redraw_axes`). Matplotlib's
``Axes.get_tightbbox`` gives that region (with the whole of the axis labels, which it cuts to
the axes' length before Matplotlib 3.11). It lays out the axes' ticks and labels each time,
so :class:`AxesExtents` keeps it by the axes' limits, its place (the canvas size, its
position in the figure) and the limits of every other axes of the figure: labels aligned
with another axes' (``Figure.align_ylabels``) move with that axes' tick labels.
"""

from __future__ import annotations

from matplotlib.transforms import Bbox

__all__ = ["AxesExtents"]


def _extent(ax, renderer):
    """``ax.get_tightbbox``, and the whole of its axis labels: before Matplotlib 3.11 a label
    longer than its axes counts only as far as the axes reaches, though all of it is drawn."""
    boxes = [ax.get_tightbbox(renderer)]
    for label in (ax.xaxis.label, ax.yaxis.label):
        if label.get_visible() and label.get_text():
            boxes.append(label.get_window_extent(renderer))
    return Bbox.union(boxes)


class AxesExtents:
    """``ax.get_tightbbox`` at any limits, cached (module docstring)."""

    def __init__(self, size: int = 64):
        self.size = size
        self._cache: dict = {}  # axes -> {(limits, place, the other axes' limits): Bbox}

    def get(self, ax, limits, renderer, canvas_size):
        """The extent of ``ax`` with ``limits`` ((xlim, ylim)) on a canvas of ``canvas_size``
        (width, height and origin, px), where the axes is now in the figure.

        Limits other than the current ones are put on the axes for the moment, without
        events and leaving autoscaling as it is."""
        cache = self._cache.setdefault(ax, {})
        place = (canvas_size, tuple(ax.get_position().bounds))  # a resized canvas, a new layout
        others = tuple((a.get_xlim(), a.get_ylim()) for a in ax.figure.axes if a is not ax)
        key = (limits, place, others)
        if key not in cache:
            if len(cache) >= self.size:
                cache.clear()
            now = (ax.get_xlim(), ax.get_ylim())
            if limits != now:
                ax.set_xlim(limits[0], emit=False, auto=None)
                ax.set_ylim(limits[1], emit=False, auto=None)
            try:
                cache[key] = _extent(ax, renderer)
            finally:
                if limits != now:
                    ax.set_xlim(now[0], emit=False, auto=None)
                    ax.set_ylim(now[1], emit=False, auto=None)
        return cache[key]
