"""The blit engine of the dashboards: Matplotlib's ``BlitManager``, with legends kept as pixels.

As in Matplotlib's blitting tutorial (*Faster rendering by using blitting*), the artists that
change on a move are *animated*: a full draw paints everything else, and :meth:`Blitter.on_draw`
saves that as the background; a move restores the background, draws the animated artists over
it and blits (:meth:`Blitter.show`); a move that changes axis limits draws the whole figure.
railnb adds **legends kept as pixels**: legends are drawn once per background with an opaque
frame, and their pixels pasted back over each blit; a legend is drawn again only when it or
what lies under it changed.

A :class:`~railnb.dashboards._base.Dashboard` owns one (``Dashboard.blit``) and counts how each
move was shown. Measured where a person feels it, against a kernel with ``RAILNB_PLAIN_LEGENDS=1``
(the legends drawn again over every blit; read when a dashboard is built), the legends' pixels
save 37–70 ms a key step by the wall clock, 43–72 ms of kernel CPU (medians over the sliders of
notebooks 06, 08, 09: ``benchmarks/results/browser/blit_extras.md``). The same run measured
the axes whose limits changed redrawn in place instead of the whole figure: 0.2–1.3 ms of kernel
CPU a key step, under the 10 ms an optimisation must save, so that was removed.
"""

from __future__ import annotations

import os
from functools import partial

import matplotlib
import numpy as np
from matplotlib.image import AxesImage

__all__ = ["Blitter"]


def _drawn_although_animated(artist) -> bool:
    """Whether a full draw draws ``artist`` even when it is animated: an ``AxesImage`` before
    Matplotlib 3.11 (``Axes.draw`` kept animated images in its list)."""
    return tuple(matplotlib.__version_info__[:2]) < (3, 11) and isinstance(artist, AxesImage)


class Blitter:
    """Blit ``animated`` (the artists a dashboard's update changes) of ``fig`` over a saved
    background; legends kept as pixels over them.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    animated : iterable of matplotlib.artist.Artist
        Drawn over the background, in z-order; none: every move is a full draw.
    """

    def __init__(self, fig, animated):
        self.fig = fig
        self.animated = sorted(animated, key=lambda artist: artist.get_zorder())
        self.legends = []
        if self.animated:
            self.legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()]
            self.legends += list(fig.legends)
        for artist in self.animated + self.legends:
            artist.set_animated(True)
        # Matplotlib < 3.11 draws an animated image into every full draw all the same, and so
        # into the background: such an image draws itself only when the animated artists are
        # drawn, or in a savefig (which draws every artist in z-order).
        self._drawing = False
        for artist in self.animated:
            if _drawn_although_animated(artist):
                artist.draw = partial(self._draw_unless_background, artist)
        for legend in self.legends:
            legend.get_frame().set_alpha(1.0)
        #: (the background's pixels, the canvas size they were saved at), or None.
        self.background = None
        #: The legends' pixels over the present background, pasted back after each blit.
        self.legend_pixels = []
        #: legend -> (its state, the pixels under it, its pixels)
        self.legend_cache = {}
        #: Legends kept as pixels, unless the environment turns that off (module docstring).
        self.legends_as_pixels = not os.environ.get("RAILNB_PLAIN_LEGENDS")
        fig.canvas.mpl_connect("draw_event", self.on_draw)

    def show(self, full=True):
        """Show the updated artists: blit them over the saved background, or draw the whole
        figure; returns how: "blit" or "full".

        ``full=False`` blits when there is a background of the current size (saved by
        the last full draw); otherwise ``draw_idle`` redraws the whole figure (which
        saves a new background).
        """
        canvas = self.fig.canvas
        bg = self.background
        if not full and bg is not None and bg[1] == self._canvas_size():
            canvas.restore_region(bg[0])
            renderer = canvas.get_renderer()
            self._draw_animated(renderer)
            self._legends_on_top(renderer)
            canvas.blit(self.fig.bbox)
            self.fig.stale = False  # all of it is shown (the dashboard's _configure_canvas)
            return "blit"
        canvas.draw_idle()
        return "full"

    def _canvas_size(self):
        return tuple(self.fig.bbox.bounds)

    def on_draw(self, event):
        """After a full draw: save the background, then draw the animated artists."""
        canvas = self.fig.canvas
        renderer = event.renderer
        # Only the canvas's own renderer, drawing for the screen, is a valid background: not
        # a savefig at another dpi or format, nor one at the screen's dpi (which may draw a
        # transparent or another face colour on the canvas's own renderer).
        own = renderer is getattr(canvas, "renderer", None) and not canvas.is_saving()
        if not self.animated:
            return
        if not own:  # a savefig: Matplotlib drew the axes' animated artists, not the figure's
            for artist in self.animated + self.legends:
                if artist.axes is None:
                    artist.draw(renderer)
            return
        self._finish_background(renderer)
        self.fig.stale = False  # drawn, legends and animated artists included

    def _finish_background(self, renderer):
        """The canvas holds the static artists: save them as the background, put the
        legends over it, kept as pixels; then show exactly what a blit shows: background,
        animated artists, legend pixels pasted on top."""
        canvas = self.fig.canvas
        background = canvas.copy_from_bbox(self.fig.bbox)
        self.background = (background, self._canvas_size())
        if self.legends_as_pixels:
            self.legend_pixels = [self._legend_over_background(legend, renderer) for legend in self.legends]
        canvas.restore_region(background)
        self._draw_animated(renderer)
        self._legends_on_top(renderer)

    def _legends_on_top(self, renderer):
        """The legends over the animated artists: their pixels pasted, or (without that extra)
        drawn again."""
        if self.legends_as_pixels:
            for pixels in self.legend_pixels:
                self.fig.canvas.restore_region(pixels)
        else:
            for legend in self.legends:
                legend.draw(renderer)

    def _draw_animated(self, renderer):
        """Draw the animated artists over the background, in z-order."""
        self._drawing = True
        try:
            for artist in self.animated:
                artist.draw(renderer)
        finally:
            self._drawing = False

    def _draw_unless_background(self, artist, renderer):
        """``artist.draw`` of an animated artist that Matplotlib would draw into the background."""
        if self._drawing or self.fig.canvas.is_saving():
            type(artist).draw(artist, renderer)

    def _legend_over_background(self, legend, renderer):
        """Draw ``legend`` on the canvas and return its pixels; reuse them when neither the
        legend (place, texts) nor the background pixels under it changed since they were
        drawn, for then drawing it again would give the same pixels."""
        canvas = self.fig.canvas
        # The frame's edge is stroked on the legend's box, half outside it: keep that half
        # and its antialiasing too (without the margin the right edge was lost).
        edge = legend.get_frame().get_linewidth() * self.fig.dpi / 72.0
        box = legend.get_window_extent(renderer).padded(0.5 * edge + 1.0)
        state = (tuple(box.bounds), legend.get_visible(), tuple(t.get_text() for t in legend.get_texts()))
        pixels = np.asarray(canvas.buffer_rgba())
        height, width = pixels.shape[:2]
        x0, x1 = max(int(np.floor(box.x0)) - 2, 0), min(int(np.ceil(box.x1)) + 2, width)
        r0, r1 = max(height - int(np.ceil(box.y1)) - 2, 0), min(height - int(np.floor(box.y0)) + 2, height)
        under = pixels[r0:r1, x0:x1].copy()
        cached = self.legend_cache.get(legend)
        if cached is not None and cached[0] == state and np.array_equal(cached[1], under):
            canvas.restore_region(cached[2])
            return cached[2]
        legend.draw(renderer)
        drawn = canvas.copy_from_bbox(box)
        self.legend_cache[legend] = (state, under, drawn)
        return drawn
