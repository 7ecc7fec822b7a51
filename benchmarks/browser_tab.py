"""One tab of the browser benchmark: a notebook open in JupyterLab, and how a step is timed.

:class:`Tab` opens a notebook in a browser context of its own with the page's probe
(``benchmarks/browser_probe.js``, installed before JupyterLab loads) and the kernel's
(:mod:`benchmarks.kernel_probe`, before Run All Cells), runs it, finds its sliders and their
figures, and times a key step (:meth:`Tab.key_step`) or a drag (:meth:`Tab.drag`):
:func:`sample` turns what the page logged into the step's time and its breakdown,
:func:`attach_kernel` adds what the kernel did meanwhile. :mod:`benchmarks.browser` says
what is measured and how "the figure stopped changing" is seen.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from . import lab

HERE = Path(__file__).resolve().parent
PROBE_JS = HERE / "browser_probe.js"
VIEWPORT = {"width": 1600, "height": 1000}  # as the browser tests

QUIET_MS = 150  # no frame for this long after a key step: the figure has stopped changing
# After a drag, frames come one kernel update apart (ipywidgets sends a slider's next value
# only when the kernel is done with the last one): wait for this long, or for
# DRAG_QUIET_STEPS of the slider's median key step if that is longer.
DRAG_QUIET_MS = 500
DRAG_QUIET_STEPS = 3
# Between two sliders, after the sliders are set back: no frame for this long, longer than
# the work a dashboard does on its own after the sliders rest (notebook 09 starts its beam
# model 0.4 s after the last change and draws the result when it is done): that frame must
# not land in the next slider's first key step.
RESTORE_QUIET_MS = 1200
TIMEOUT_MS = 3000  # no frame at all this long after the input: the step drew nothing
LIMIT_MS = 15000  # frames still coming after this long: give up on the step (busy)
DRAG_MOVES = 25
DRAG_HZ = 60.0

# Run code in the tab's kernel (JupyterLab started with expose_app_in_browser); its output.
_KERNEL_JS = r"""
async (code) => {
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  const out = [];
  const future = kernel.requestExecute({ code, store_history: false, allow_stdin: false });
  future.onIOPub = (msg) => {
    const type = msg.header.msg_type;
    if (type === "stream") out.push(msg.content.text);
    if (type === "error") out.push(`ERROR ${msg.content.ename}: ${msg.content.evalue}`);
  };
  await future.done;
  return out.join("");
}
"""
_SHUTDOWN_JS = "async () => { await window.jupyterapp.shell.currentWidget.sessionContext.shutdown(); }"
_ERRORS_JS = r"""() => document.querySelectorAll(
  ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.error']").length"""
_PANEL = ".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook"


def _sleep_until(deadline):
    """Sleep until ``time.perf_counter()`` reaches ``deadline``."""
    while (left := deadline - time.perf_counter()) > 0:
        time.sleep(min(left, 0.002))


class Tab:
    """One notebook open in JupyterLab in a browser context of its own, run, its kernel probed.

    On opening: the page's probe (``browser_probe.js``) is installed before JupyterLab
    loads, the kernel's (:mod:`benchmarks.kernel_probe`) before Run All Cells; then the
    figures are waited for and every slider's value kept, to be set back between sliders.
    """

    def __init__(self, browser, server, name, log_dir, env=None, tag=0):
        """Open ``name`` on ``server`` in ``browser``; its kernel's log goes to ``log_dir``
        (``tag`` tells two tabs of one notebook apart), ``env`` into the kernel's
        ``os.environ`` before the notebook runs."""
        self.name = name
        self.log_path = Path(log_dir) / f"{Path(name).name}.{tag}.kernel.json"
        self.context = browser.new_context(viewport=VIEWPORT, device_scale_factor=1)
        self.context.set_default_timeout(60_000)
        self.context.add_init_script(path=str(PROBE_JS))
        self.page = self.context.new_page()
        lab.open_notebook(self.page, server, name)
        out = self.kernel("from benchmarks import kernel_probe as _railnb_bench_probe\n"
                          f"_railnb_bench_probe.install({dict(env or {})!r})")
        if out.startswith("ERROR"):
            raise RuntimeError(f"{name}: the kernel probe did not install: {out}")
        lab.run_all_cells(self.page)
        self.errors = self.page.evaluate(_ERRORS_JS)
        self.page.locator(f"{_PANEL} .widget-slider").first.wait_for(state="attached", timeout=60_000)
        self.sliders = self.page.evaluate("root => __benchSliders(root)", _PANEL)
        self.figs = sorted({f for s in self.sliders for f in s["figs"]})
        self.quiet(500, 10_000)
        self.kernel("_railnb_bench_probe.snapshot()")
        self.hashes = {}

    def kernel(self, code):
        """Run ``code`` in the notebook's kernel (not in the notebook); its printed output."""
        return self.page.evaluate(_KERNEL_JS, code)

    def quiet(self, quiet_ms=300, limit_ms=5_000, need=False):
        """Wait until the tab's figures have drawn nothing for ``quiet_ms`` (with ``need``:
        after a first frame, or :data:`TIMEOUT_MS` without one)."""
        return self.page.evaluate("a => __benchQuiet(a)", {
            "figs": self.figs, "quiet": quiet_ms, "timeout": TIMEOUT_MS, "limit": limit_ms,
            "need": need})

    def handle(self, slider):
        """The slider's handle (a locator)."""
        return self.page.locator(f'[data-bench-slider="{slider["id"]}"] .noUi-handle').first

    def _settle(self, slider, start, before, quiet_ms=QUIET_MS):
        """Wait until the slider's figures stop changing after the input ``start``."""
        return self.page.evaluate("a => __benchSettle(a)", {
            "figs": slider["figs"], "from": start, "quiet": quiet_ms, "timeout": TIMEOUT_MS,
            "limit": LIMIT_MS, "before": before, "slider": slider["id"]})

    def _before(self, slider):
        """The hash of the slider's figures now (the last step's, else computed)."""
        key = tuple(slider["figs"])
        if key not in self.hashes:
            self.hashes[key] = self.page.evaluate("figs => __benchHash(figs)", slider["figs"])
        return self.hashes[key]

    def key_step(self, slider, key):
        """Press ``key`` on the (focused) handle; the step's sample (see :func:`sample`)."""
        before = self._before(slider)
        late = self.page.evaluate("__benchReset()")
        self.page.keyboard.press(key)
        result = self._settle(slider, "keydown", before)
        self.hashes[tuple(slider["figs"])] = result["hash"]
        return sample(result, "keydown", "keydown", late)

    def drag(self, slider, direction, quiet_ms):
        """Drag the handle by a third of the track (at least 40 px) towards ``direction``
        (+1 right, −1 left) in :data:`DRAG_MOVES` moves at :data:`DRAG_HZ`, release; the
        sample, the figure settled after ``quiet_ms`` without a frame."""
        handle = self.handle(slider)
        handle.hover()
        track = self.page.locator(f'[data-bench-slider="{slider["id"]}"] .noUi-target').first
        hb, tb = handle.bounding_box(), track.bounding_box()
        x, y = hb["x"] + hb["width"] / 2, hb["y"] + hb["height"] / 2
        dx = direction * max(40.0, tb["width"] / 3)
        before = self._before(slider)
        late = self.page.evaluate("__benchReset()")
        mouse = self.page.mouse
        mouse.down()
        start = time.perf_counter()
        for i in range(1, DRAG_MOVES + 1):
            _sleep_until(start + i / DRAG_HZ)
            mouse.move(x + dx * i / DRAG_MOVES, y)
        _sleep_until(start + (DRAG_MOVES + 1) / DRAG_HZ)
        mouse.up()
        result = self._settle(slider, "pointerdown", before, quiet_ms)
        self.hashes[tuple(slider["figs"])] = result["hash"]
        return sample(result, "pointerdown", "pointerup", late)

    def restore(self, quiet_ms):
        """Set every slider back to the notebook's value (in the kernel); wait for the figures
        to draw it and then stay still for ``quiet_ms``."""
        moved = int(self.kernel("print(_railnb_bench_probe.restore())") or 0)
        self.quiet(quiet_ms, LIMIT_MS, need=moved > 0)
        self.hashes.clear()

    def close(self):
        """The kernel's log; then shut the kernel down and close the context."""
        log = []
        try:
            self.kernel(f"_railnb_bench_probe.dump({str(self.log_path)!r})")
            log = json.loads(self.log_path.read_text())
            self.page.evaluate(_SHUTDOWN_JS)
        finally:
            self.context.close()
        return log


def direction(slider, value):
    """+1 (right) or −1 (left): towards the end of the track farther from ``value``."""
    low, high = slider["min"], slider["max"]
    return 1 if value - low <= high - value else -1


def at_end(slider, value):
    """Whether ``value`` sits at either end of the slider's track."""
    tol = 1e-9 * max(abs(slider["max"] - slider["min"]), 1e-300)
    return value is not None and min(abs(value - slider["min"]), abs(value - slider["max"])) <= tol


def sample(result, start, mark, late):
    """One step from the page's logs: its time [s] (``mark`` — keydown, pointerup — to the
    last frame; a drag's frames that all came before the release: 0), and its breakdown.

    The breakdown (ms, page clock; ``window`` on the wall clock, for the kernel's log): the
    first WebSocket message sent after the input, the last PNG received and its bytes, the
    time from it to the last frame, ipympl's ``toDataURL`` time, frames drawn.
    """
    times = {e[1]: e[0] for e in reversed(result["inputs"])}  # first of each kind
    t0, t_mark = times.get(start), times.get(mark)
    frames = result["frames"]
    out = {"time_s": None, "frames": len(frames), "late_frames": late, "busy": result["busy"],
           "changed": result["changed"], "value": result["value"]}
    if t0 is None or t_mark is None or not frames:
        return out
    last = frames[-1]
    out["time_s"] = max(0.0, last - t_mark) / 1e3
    pngs = [p for p in result["pngs"] if t0 <= p[0] <= last]
    sends = [s[0] for s in result["sends"] if s[0] >= t0]
    out.update(
        input_ms=t_mark - t0,  # a drag: from pointerdown to the release (25 moves at 60 Hz: 433 ms)
        frames_after_release=sum(f > t_mark for f in frames),
        sent_ms=(sends[0] - t0) if sends else None,
        png_bytes=int(sum(p[1] for p in pngs)),
        after_png_ms=(last - pngs[-1][0]) if pngs else None,
        to_data_url_ms=float(sum(e[1] for e in result["encodes"] if t0 <= e[0] <= last)),
        window=[result["origin"] + t0, result["origin"] + last, result["origin"] + t_mark],
    )
    return out


def attach_kernel(samples, log):
    """Add to each sample what the kernel did in its span (wall clock): the time it spent
    handling comm messages, of which encoding PNGs, both also as CPU time (the handling
    thread's; for the messages also the whole process's), and the slider
    updates and ipympl draw requests it handled."""
    events = [(e[0], 1e3 * e[1], 1e3 * e[2], e[3], *(1e3 * x for x in e[4:])) for e in log]
    for s in samples:
        if "window" not in s:
            continue
        a, b = s["window"][0], s["window"][1]
        inside = [e for e in events if a <= e[1] <= b]
        comm = [e for e in inside if e[0] == "comm"]
        png = [e for e in inside if e[0] == "png"]
        s["kernel_ms"] = float(sum(e[2] - e[1] for e in comm))
        s["kernel_cpu_ms"] = float(sum(e[4] for e in comm))
        s["kernel_process_cpu_ms"] = float(sum(e[5] for e in comm))  # all its threads
        s["png_encode_ms"] = float(sum(e[2] - e[1] for e in png))
        s["png_cpu_ms"] = float(sum(e[4] for e in png))
        s["updates"] = sum(e[3].startswith("update:") for e in comm)
        s["draw_requests"] = sum(e[3] == "custom:draw" for e in comm)
        # The first slider update reached the kernel this long after the input.
        firsts = [e[1] for e in comm if e[3].startswith("update:")]
        s["to_kernel_ms"] = (firsts[0] - a) if firsts else None


def drag_quiet_ms(samples):
    """How long a drag's figure must stay still [ms]: :data:`DRAG_QUIET_MS`, or
    :data:`DRAG_QUIET_STEPS` median key steps (of ``samples``) if that is longer."""
    times = [s["time_s"] for s in samples if s["time_s"] is not None]
    return max(DRAG_QUIET_MS, DRAG_QUIET_STEPS * 1e3 * float(np.median(times)) if times else 0.0)


def key_steps(tab, slider, steps):
    """``steps`` key steps of one slider, walking from where its handle is towards the far
    end of the track and turning at an end; raw samples, each marked whether the slider's
    value moved (a key that moved nothing is no step: it is not timed)."""
    handle = tab.handle(slider)
    handle.hover()
    handle.focus()
    value = tab.page.evaluate("id => __benchValue(id)", slider["id"])
    sign = direction(slider, value)
    out = []
    for _ in range(steps):
        s = tab.key_step(slider, "ArrowRight" if sign > 0 else "ArrowLeft")
        s["moved"] = s["value"] is not None and value is not None and not np.isclose(
            s["value"], value, rtol=0.0, atol=1e-9 * abs(slider["max"] - slider["min"]))
        out.append(s)
        value = s["value"] if s["value"] is not None else value
        if at_end(slider, value) or not s["moved"]:  # walk back
            sign = -sign
    return out
