"""What the browser benchmark records inside a notebook's kernel (imported there, not here).

:mod:`benchmarks.browser` runs ``from benchmarks import kernel_probe; kernel_probe.install()``
in the kernel before Run All Cells. From then on the kernel logs, in wall-clock time (the
browser's ``performance.timeOrigin + performance.now()`` is on the same clock):

* every comm message it handles — a slider's new value, ipympl's "draw" request — with
  its start and end (everything the kernel does for it: the dashboard's update, its
  redraw, the PNG) and the CPU time it took (on a busy machine the wall time also holds
  the time the kernel waited for a core);
* every PNG that ipympl encodes (``get_diff_image``, or railnb's faster encoder of the same
  frames, :mod:`railnb.dashboards._frames`): start, end, bytes, CPU time.

Wrapping costs a few microseconds per message. ``install(env)`` also sets environment
variables first, for a variant of the notebook (``RAILNB_PLAIN_FRAMES=1``). :func:`snapshot` keeps every slider's value
after the notebook has run, :func:`restore` sets them back (between two sliders'
measurements, so that each is measured with the others at the notebook's values), and
:func:`dump` writes the log as JSON.
"""

from __future__ import annotations

import json
import os
import time

__all__ = ["install", "snapshot", "restore", "dump"]

LOG: list[tuple] = []
_SAVED: list[tuple] = []
_INSTALLED = False


def _label(msg) -> str:
    """What a comm message is: ``update:value`` (a widget's state), ``custom:draw`` (ipympl)."""
    data = msg.get("content", {}).get("data", {}) or {}
    method = data.get("method", "?")
    if method == "update":
        return "update:" + ",".join(sorted(data.get("state", {})))
    if method == "custom":
        content = data.get("content", {}) or {}
        return "custom:" + str(content.get("type", content.get("event", "?")))
    return method


def install(env=None) -> None:
    """Wrap the kernel's comm dispatch and ipympl's PNG encoder to log their times (once);
    put ``env`` ({name: value}) into ``os.environ`` first (before the notebook imports
    railnb: a variant of it, e.g. ``RAILNB_PLAIN_FRAMES=1``)."""
    global _INSTALLED
    os.environ.update(env or {})
    if _INSTALLED:
        return
    import ipympl.backend_nbagg as nbagg
    from comm.base_comm import BaseComm

    handle = BaseComm.handle_msg
    encode = nbagg.Canvas.get_diff_image

    def handle_msg(self, msg):
        """The comm's own handler, timed (wall clock; the CPU time of this thread and of the
        whole kernel process)."""
        start, cpu, process = time.time(), time.thread_time(), time.process_time()
        try:
            return handle(self, msg)
        finally:
            # the process's CPU time too: a library's worker threads (a BLAS spinning after
            # a call) take a core from the browser without showing in this thread's
            LOG.append(("comm", start, time.time(), _label(msg), time.thread_time() - cpu,
                        time.process_time() - process))

    def timed(encode):
        def get_diff_image(canvas):
            """The PNG of the canvas (or of what changed), timed, its size logged."""
            start, cpu = time.time(), time.thread_time()
            png = encode(canvas)
            LOG.append(("png", start, time.time(), len(png) if png else 0, time.thread_time() - cpu))
            return png

        return get_diff_image

    BaseComm.handle_msg = handle_msg
    nbagg.Canvas.get_diff_image = timed(encode)  # Matplotlib's encoder, as ipympl inherits it
    try:  # and railnb's, which a dashboard's canvas calls instead (unless RAILNB_PLAIN_FRAMES)
        from railnb.dashboards import _frames
    except ImportError:  # a railnb without it
        pass
    else:
        _frames.diff_image = timed(_frames.diff_image)
    _INSTALLED = True


def _sliders():
    """Every live slider widget of the kernel."""
    import ipywidgets
    from ipywidgets.widgets.widget import _instances

    kinds = (ipywidgets.FloatSlider, ipywidgets.IntSlider, ipywidgets.FloatLogSlider)
    return [w for w in list(_instances.values()) if isinstance(w, kinds)]


def snapshot() -> int:
    """Keep every slider's current value (the notebook's own); the number of sliders."""
    _SAVED[:] = [(w, w.value) for w in _sliders()]
    return len(_SAVED)


def restore() -> int:
    """Set every slider back to its value at :func:`snapshot`; the number that moved."""
    moved = 0
    for widget, value in _SAVED:
        if widget.value != value:
            widget.value = value
            moved += 1
    return moved


def dump(path: str) -> None:
    """Write the log to ``path`` as JSON and empty it."""
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(LOG, fh)
    LOG.clear()
