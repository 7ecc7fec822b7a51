"""The frames ipympl sends to the browser: the same pictures, encoded with less CPU.

After every draw or blit, ipympl (through Matplotlib's WebAgg core, whose
``get_diff_image`` it inherits) sends the browser a PNG of the whole canvas: in *diff* mode
the pixels that changed since the last frame, every other pixel transparent, in *full* mode
all of them (after a resize, or when a pixel is not opaque). Matplotlib encodes that PNG
with Pillow's defaults: zlib level 6, and for every row the best of PNG's five filters,
found by trying them all (Pillow's adaptive filtering). :func:`png` writes the same pixels
unfiltered, at zlib level 1: a frame's rows are mostly runs of one value (transparent pixels,
a line's colour), which need no filter. The browser benchmark measures both where a person
feels them, every slider of the ten notebooks as shipped against ``RAILNB_PLAIN_FRAMES=1``
(``python -m benchmarks.run --only browser browser:plain-frames``;
``benchmarks/results/browser/plain_frames.md``, at bb20f28): the PNG of a key step took 3.1×
less CPU (median of the sliders' ratios; their medians 6.2 ms against 21.5) for frames 1.33×
as large (median ratio), and a key step 14.9 ms less kernel CPU and 11.3 ms less by the wall
clock (medians), ≥ 10 ms by the wall clock on 58 of 106 sliders.

:func:`install` gives one canvas a ``get_diff_image`` that decides the mode and picks the
pixels exactly as Matplotlib's does (3.8 to 3.11 share it line for line) and only encodes
them faster. That needs three private attributes of the canvas (:data:`NEEDS`: its frame
state, beside its public ``set_image_mode``), so it is
installed only on a canvas that has them all, and never when the environment variable
``RAILNB_PLAIN_FRAMES`` is set; otherwise the canvas keeps Matplotlib's own method. The
tests decode both methods' frames over the same draws and blits and require the same pixels.

Upstream: the change belongs in Matplotlib's ``get_diff_image``, and this module would then
go. The offer to Matplotlib is written (``docs/upstream/matplotlib-webagg-frames.md``) but not
yet filed: this project's machine cannot reach GitHub.
"""

from __future__ import annotations

import functools
import os
import struct
import zlib

import numpy as np

__all__ = ["NEEDS", "install", "installed", "diff_image", "png"]

#: What :func:`diff_image` needs of the canvas: Matplotlib's WebAgg canvas keeps its frame state
#: in the three private ones.
NEEDS = ("_png_is_old", "_force_full", "_last_buff", "set_image_mode")
#: zlib's compression level for a frame: its fastest. [-]
LEVEL = 1
_SIGNATURE = b"\x89PNG\r\n\x1a\n"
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
    return png(output.view(dtype=np.uint8).reshape((*output.shape, 4)))


def png(rgba) -> bytes:
    """A PNG of ``rgba`` (height × width × 4, uint8): 8-bit RGBA, no row filtered,
    compressed by zlib at :data:`LEVEL`.

    A diff frame is mostly rows that are wholly transparent (57–71 % of the rows of a blit in
    notebooks 01, 06, 08 and 09). Those runs are not handed to zlib: the deflate blocks of a
    run of zero bytes are the same wherever it sits, so they are made once per length
    (:func:`_zero_blocks`) and laid between the compressed runs of other rows. Each run is
    compressed on its own and ends byte-aligned (a sync flush), so the pieces join into one
    zlib stream; its Adler-32 checksum is carried across them (a zero byte adds the sum so
    far to the second half). Same pixels, about the same bytes; on a key step's frame of
    those notebooks, in one process against the writer that compressed every row, 1.6–2.3×
    less CPU (1.5–3.6 ms); on notebook 07's, whose map changes most rows, the same.
    """
    rgba = np.asarray(rgba)
    if rgba.dtype != np.uint8 or rgba.ndim != 3 or rgba.shape[2] != 4 or 0 in rgba.shape[:2]:
        raise ValueError(f"rgba must be a non-empty height × width × 4 array of uint8; got "
                         f"{rgba.dtype} of shape {rgba.shape}")
    height, width, _ = rgba.shape
    stride = 1 + 4 * width  # a row: its filter type (0, none), then its pixels
    empty = ~np.ascontiguousarray(rgba).view(np.uint32).reshape(height, width).any(axis=1)
    bounds = [0, *(np.flatnonzero(empty[1:] != empty[:-1]) + 1).tolist(), height]
    pieces = [b"\x78\x01"]  # zlib header: deflate, 32 KiB window, fastest
    low, high = 1, 0  # Adler-32 so far: the sum of the bytes + 1, and the sum of those sums
    for start, end in zip(bounds[:-1], bounds[1:]):
        if empty[start]:
            length = (end - start) * stride
            pieces.append(_zero_blocks(length))
            high = (high + length * low) % _ADLER
            continue
        rows = np.zeros((end - start, stride), np.uint8)
        rows[:, 1:] = rgba[start:end].reshape(end - start, 4 * width)
        raw = memoryview(rows).cast("B")
        deflate = zlib.compressobj(LEVEL, zlib.DEFLATED, -15)
        pieces.append(deflate.compress(raw) + deflate.flush(zlib.Z_SYNC_FLUSH))
        checksum = zlib.adler32(raw, (high << 16) | low)
        low, high = checksum & 0xFFFF, checksum >> 16
    pieces += [b"\x03\x00", struct.pack(">I", (high << 16) | low)]  # the last block, empty
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8 bits, RGBA, no interlace
    return (_SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", b"".join(pieces))
            + _chunk(b"IEND", b""))


_ADLER = 65521  # Adler-32's modulus
_ZERO_PIECE = 1 << 16  # zero runs are laid as pieces of this many bytes, and the rest


@functools.lru_cache(maxsize=64)
def _zero_piece(length: int) -> bytes:
    """Deflate blocks (not the last, ending byte-aligned) of ``length`` zero bytes."""
    deflate = zlib.compressobj(LEVEL, zlib.DEFLATED, -15)
    return deflate.compress(bytes(length)) + deflate.flush(zlib.Z_SYNC_FLUSH)


def _zero_blocks(length: int) -> bytes:
    """Deflate blocks of ``length`` zero bytes: :data:`_ZERO_PIECE`-byte pieces and the rest,
    each made once."""
    full, rest = divmod(length, _ZERO_PIECE)
    return _zero_piece(_ZERO_PIECE) * full + (_zero_piece(rest) if rest else b"")


def _chunk(kind: bytes, body: bytes) -> bytes:
    """One PNG chunk: length, type, data, CRC of type and data."""
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(body, zlib.crc32(kind)))
