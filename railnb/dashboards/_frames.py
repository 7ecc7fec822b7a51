"""The frames ipympl sends to the browser: the same pictures, encoded with less CPU.

After every draw or blit, ipympl (through Matplotlib's WebAgg core, whose
``get_diff_image`` it inherits) sends the browser a PNG of the whole canvas: in *diff* mode
the pixels that changed since the last frame, every other pixel transparent, in *full* mode
all of them (after a resize, or when a pixel is not opaque). Matplotlib encodes that PNG
with Pillow's defaults, zlib level 6; at zlib level 1 with the run-length strategy
(``compress_level=1, compress_type=Z_RLE``) the same frame costs less CPU at about the same
size (mostly transparent pixels compress well either way). The browser benchmark measures the
saving where a person feels it, as shipped against ``RAILNB_PLAIN_FRAMES=1``
(``python -m benchmarks.run --only browser browser:plain-frames``;
``benchmarks/results/browser/plain_frames.md``): the PNG of a key step took 1.64× less CPU
(median over 106 sliders; notebook 06's 18 ms against 28), a key step 7 ms less kernel CPU
and 8 ms less by the wall clock (medians), ≥ 10 ms by the wall clock on 47 sliders.

:func:`install` gives one canvas a ``get_diff_image`` that decides the mode and picks the
pixels exactly as Matplotlib's does (3.8 to 3.11 share it line for line) and only encodes
them faster. That needs three private attributes of the canvas (:data:`NEEDS`: its frame
state, beside its public ``set_image_mode``), so it is
installed only on a canvas that has them all, and never when the environment variable
``RAILNB_PLAIN_FRAMES`` is set; otherwise the canvas keeps Matplotlib's own method. The
tests decode both methods' frames over the same draws and blits and require the same pixels.
"""

from __future__ import annotations

import os
import zlib
from io import BytesIO

import numpy as np
from PIL import Image

__all__ = ["NEEDS", "ENCODING", "install", "installed", "diff_image"]

#: What :func:`diff_image` needs of the canvas: Matplotlib's WebAgg canvas keeps its frame state
#: in the three private ones.
NEEDS = ("_png_is_old", "_force_full", "_last_buff", "set_image_mode")
#: Pillow's PNG options for a frame: fast zlib, run-length matching (long runs of one colour
#: or of transparent pixels are what a figure's frames hold).
ENCODING = {"compress_level": 1, "compress_type": zlib.Z_RLE}
_ENV = "RAILNB_PLAIN_FRAMES"


def install(canvas) -> bool:
    """Give ``canvas`` the faster :func:`diff_image`, if it has what that needs and
    ``RAILNB_PLAIN_FRAMES`` is not set; whether it did."""
    if os.environ.get(_ENV) or not all(hasattr(canvas, name) for name in (*NEEDS, "get_renderer")):
        return False

    def get_diff_image():
        return diff_image(canvas)  # looked up at each call: a probe may wrap it

    get_diff_image.railnb_frames = True
    canvas.get_diff_image = get_diff_image
    return True


def installed(canvas) -> bool:
    """Whether ``canvas`` encodes its frames with :func:`diff_image`."""
    return getattr(getattr(canvas, "get_diff_image", None), "railnb_frames", False)


def diff_image(canvas):
    """The PNG of what changed on ``canvas`` since its last frame (None if nothing was drawn
    since): Matplotlib's ``FigureCanvasWebAggCore.get_diff_image``, encoded with
    :data:`ENCODING`."""
    if not canvas._png_is_old:
        return None
    pixels = np.asarray(canvas.get_renderer().buffer_rgba())
    buff = pixels.view(np.uint32).squeeze(2)  # one uint32 per pixel: one comparison each
    if (canvas._force_full or buff.shape != canvas._last_buff.shape
            or (pixels[:, :, 3] != 255).any()):  # a transparent pixel can't be laid over the last
        canvas.set_image_mode("full")
        output = buff
    else:
        canvas.set_image_mode("diff")
        output = np.where(buff != canvas._last_buff, buff, 0)
    canvas._last_buff = buff.copy()
    canvas._force_full = False
    canvas._png_is_old = False
    data = output.view(dtype=np.uint8).reshape((*output.shape, 4))
    with BytesIO() as png:
        Image.fromarray(data).save(png, format="png", **ENCODING)
        return png.getvalue()
