"""The frames a dashboard's ipympl canvas sends to the browser (railnb.dashboards._frames).

A dashboard under ipympl encodes its frames faster than Matplotlib does, with a method that
reads the canvas's private frame state; where that state is missing (or
``RAILNB_PLAIN_FRAMES`` is set) it keeps Matplotlib's method. Either way the browser must see
the figure exactly: these tests replay what ipympl's front end does with each frame (a full
frame replaces the picture, a diff frame's opaque pixels are laid over it) and compare the
picture with the canvas's pixels after every draw, blit and resize.
"""

import zlib
from io import BytesIO

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.backends.backend_webagg_core import FigureCanvasWebAggCore
from PIL import Image

from railnb.dashboards import _frames

IPYMPL = "module://ipympl.backend_nbagg"
# ipympl's own toolbar passes traitlets an argument it does not take (ipympl 0.9–0.10): its
# warning, not railnb's, on every ipympl figure.
pytestmark = pytest.mark.filterwarnings(
    r"ignore:Passing unrecognized arguments to super\(Toolbar\):DeprecationWarning")


@pytest.fixture
def ipympl_backend():
    """pyplot on ipympl's backend for one test (no kernel: its comms go nowhere), then back."""
    old = matplotlib.get_backend()
    plt.switch_backend(IPYMPL)
    try:
        yield
    finally:
        plt.switch_backend(old)


class Screen:
    """The picture ipympl's front end shows, from the frames the canvas sends it."""

    def __init__(self, canvas):
        self.canvas = canvas
        self.pixels = None
        self.modes = []
        canvas.syncing_data_url = False  # as once the front end is there
        canvas.send_binary = self.receive  # the frame, instead of the comm

    def receive(self, png):
        frame = np.asarray(Image.open(BytesIO(png)).convert("RGBA"))
        mode = self.canvas._current_image_mode
        self.modes.append(mode)
        if mode == "full" or self.pixels is None or self.pixels.shape != frame.shape:
            self.pixels = frame.copy()
        else:  # drawImage of the diff: its transparent pixels leave the picture as it was
            opaque = frame[:, :, 3] > 0
            self.pixels[opaque] = frame[opaque]

    def shows_the_figure(self):
        return np.array_equal(self.pixels, np.asarray(self.canvas.get_renderer().buffer_rgba()))


def _drive(dashboard):
    """A full draw, slider steps (blits, axes redrawn), a resize and its draw: after each,
    whether the screen shows the figure, and the frames' modes."""
    canvas = dashboard.fig.canvas
    screen = Screen(canvas)
    canvas.draw()  # the front end's first request
    seen = [screen.shows_the_figure()]
    for name, control in list(dashboard.controls.items())[:4]:
        if getattr(control, "step", None) is None:
            continue
        for sign in (1, 1, -1):
            control.value = min(max(control.value + sign * 5 * control.step, control.min), control.max)
            seen.append(screen.shows_the_figure())
    dashboard.set(**{next(iter(dashboard.controls)): next(iter(dashboard.controls.values())).max})
    seen.append(screen.shows_the_figure())
    width, _ = dashboard._css_size()
    dashboard.fit_figure(width * 0.7)  # asks the front end for a draw (draw_idle)
    canvas.draw()  # which it sends
    seen.append(screen.shows_the_figure())
    dashboard.set(**{next(iter(dashboard.controls)): next(iter(dashboard.controls.values())).min})
    seen.append(screen.shows_the_figure())
    return seen, screen.modes


def _dashboards():
    from railnb.dashboards.design_map import DesignMapDashboard
    from railnb.dashboards.passage import PassageDashboard

    return {"passage": PassageDashboard, "design_map": lambda: DesignMapDashboard(cells=60)}


@pytest.mark.parametrize("name", ["passage", "design_map"])
def test_the_faster_frames_show_exactly_the_figure(ipympl_backend, name):
    d = _dashboards()[name]()
    assert _frames.installed(d.fig.canvas)
    seen, modes = _drive(d)
    assert all(seen), seen
    # diff frames after the first and after the resize: the steps did not all go out in full
    assert modes[0] == "full" and modes.count("diff") >= len(modes) - 3, modes
    plt.close(d.fig)


def test_a_canvas_without_the_frame_state_keeps_matplotlibs_frames(ipympl_backend, monkeypatch):
    """A Matplotlib without one of the private attributes: the guard leaves the canvas its own
    method, and the browser still sees the figure, pixel for pixel."""
    monkeypatch.setattr(_frames, "NEEDS", _frames.NEEDS + ("_no_such_attribute",))
    d = _dashboards()["passage"]()
    canvas = d.fig.canvas
    assert not _frames.installed(canvas)
    assert type(canvas).get_diff_image is FigureCanvasWebAggCore.get_diff_image
    assert canvas.get_diff_image.__func__ is FigureCanvasWebAggCore.get_diff_image
    seen, _ = _drive(d)
    assert all(seen), seen
    plt.close(d.fig)


def test_railnb_plain_frames_keeps_matplotlibs_frames(ipympl_backend, monkeypatch):
    monkeypatch.setenv("RAILNB_PLAIN_FRAMES", "1")
    d = _dashboards()["design_map"]()
    assert not _frames.installed(d.fig.canvas)
    plt.close(d.fig)


@pytest.mark.parametrize("name, control", [("passage", "speed"), ("design_map", "sagitta")])
def test_the_same_frames_as_matplotlibs(ipympl_backend, name, control):
    """Frame by frame, from the same state, both methods choose the same mode and encode the
    same pixels (PNG is lossless: only the compression differs), in at most twice the bytes:
    lines over transparent pixels (06) and an image that changes (07's design map)."""
    d = _dashboards()[name]()
    canvas = d.fig.canvas
    canvas.syncing_data_url = False
    canvas.send_binary = lambda png: None
    canvas.draw()
    control = d.controls[control]
    size = {"matplotlib": 0, "railnb": 0}
    for k, state in enumerate(("full", "diff", "diff")):
        if k:
            control.value = control.value + 3 * control.step
        canvas._force_full = state == "full"
        frames = {}
        last = canvas._last_buff.copy()
        for method in ("matplotlib", "railnb"):
            canvas._last_buff, canvas._png_is_old = last.copy(), True
            canvas._force_full = state == "full"
            png = (FigureCanvasWebAggCore.get_diff_image(canvas) if method == "matplotlib"
                   else _frames.diff_image(canvas))
            frames[method] = (canvas._current_image_mode, np.asarray(Image.open(BytesIO(png))))
            size[method] += len(png)
            assert canvas._png_is_old is False and canvas._force_full is False
            assert _frames.diff_image(canvas) is None  # nothing new drawn: no frame
        assert frames["matplotlib"][0] == frames["railnb"][0] == state
        assert np.array_equal(frames["matplotlib"][1], frames["railnb"][1])
    # at most twice the bytes: the coarse map here (60 cells, blocky) is the worst case seen,
    # 1.46× on the pins and 1.55× on the floors (Pillow's filters and level 6 find its repeats)
    assert size["railnb"] <= 2.0 * size["matplotlib"], size
    plt.close(d.fig)


@pytest.mark.parametrize("shape", [(1, 1), (3, 7), (450, 800)])
def test_png_holds_the_pixels_exactly(shape):
    """railnb's PNG writer, decoded by Pillow: the same pixels, any size, any value (random
    noise, runs of one colour, transparent runs as in a diff frame)."""
    rng = np.random.default_rng(sum(shape))
    rgba = rng.integers(0, 256, (*shape, 4), dtype=np.uint8)
    rgba[: shape[0] // 2, : shape[1] // 3] = (255, 255, 255, 255)
    rgba[shape[0] // 2:, shape[1] // 3:] = 0
    smooth = np.add.outer(np.arange(shape[0]), np.arange(shape[1])).astype(np.uint8)
    image = np.dstack([smooth, smooth // 2, 255 - smooth, np.full_like(smooth, 255)])
    for picture in (rgba, image):  # noise with runs of one value, a smooth image
        decoded = Image.open(BytesIO(_frames.png(picture)))
        assert decoded.mode == "RGBA" and decoded.size == shape[::-1]
        assert np.array_equal(np.asarray(decoded), picture)


def _idat(png):
    """The decompressed IDAT of a PNG with one IDAT chunk (zlib checks its Adler-32)."""
    at = png.index(b"IDAT")
    length = int.from_bytes(png[at - 4:at], "big")
    return zlib.decompress(png[at + 4:at + 4 + length])


@pytest.mark.parametrize("shape", [(1, 1), (2, 3), (40, 9), (450, 800), (1500, 1200)])
def test_png_lays_transparent_rows_as_made_once_blocks_exactly(shape):
    """A diff frame: bands of wholly transparent rows (first, last, between, one row, longer
    than a 64 KiB piece) around rows with something in them, and an empty frame. The stream
    is one valid zlib stream (its checksum too) of exactly the unfiltered rows."""
    rng = np.random.default_rng(shape[0])
    frames = [np.zeros((*shape, 4), np.uint8)]
    diff = np.zeros((*shape, 4), np.uint8)
    for row in sorted(set(rng.integers(0, shape[0], max(1, shape[0] // 7)).tolist())):
        diff[row:row + int(rng.integers(1, 4)), rng.integers(0, shape[1])] = rng.integers(1, 256, 4)
    frames.append(diff)
    if shape[0] > 2:
        band = np.zeros((*shape, 4), np.uint8)
        band[1:-1:2] = (31, 119, 180, 255)  # every other row, first and last transparent
        frames.append(band)
    for picture in frames:
        encoded = _frames.png(picture)
        rows = np.zeros((shape[0], 1 + 4 * shape[1]), np.uint8)
        rows[:, 1:] = picture.reshape(shape[0], -1)
        assert _idat(encoded) == rows.tobytes()
        assert np.array_equal(np.asarray(Image.open(BytesIO(encoded)).convert("RGBA")), picture)


@pytest.mark.parametrize("bad", [np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 4), np.float64),
                                 np.zeros((0, 4, 4), np.uint8), np.zeros((4, 4), np.uint8)])
def test_png_refuses_what_is_not_rgba_bytes(bad):
    with pytest.raises(ValueError, match="rgba must be"):
        _frames.png(bad)
