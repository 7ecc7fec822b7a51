"""The browser benchmark's timing machinery (``benchmarks/browser_tab.py``), on its baseline figure.

Not the benchmark (that is ``python -m benchmarks.run --only browser``, minutes long): a
few key steps and one drag on the plain ipympl figure, to check that a step is timed from
its input to a frame, that the figure's change is seen, that a key that moves nothing is
seen as no frame, and that the kernel's log lines up with the page's. No speed is asserted.
"""

from __future__ import annotations

import math
import shutil

import pytest

from benchmarks import browser as bench
from benchmarks import browser_tab as timing
from benchmarks import lab


@pytest.fixture(scope="module")
def baseline_tab(browser, tmp_path_factory):
    """The baseline notebook open in a JupyterLab of its own, started as the benchmark starts it."""
    root, home = tmp_path_factory.mktemp("bench-root"), tmp_path_factory.mktemp("bench-home")
    shutil.copy(bench.BASELINE, root / bench.BASELINE.name)
    with lab.jupyterlab(root, home, extra_args=bench.LAB_ARGS, env=bench.kernel_env()) as server:
        tab = timing.Tab(browser, server, bench.BASELINE.name, home)
        samples = {}
        try:
            slider = tab.sliders[0]
            tab.handle(slider).focus()
            samples["keys"] = [tab.key_step(slider, "ArrowRight") for _ in range(3)]
            samples["idle"] = tab.key_step(slider, "Shift")  # moves nothing
            samples["drag"] = tab.drag(slider, +1, timing.DRAG_QUIET_MS)
        finally:
            log = tab.close()
        timing.attach_kernel(samples["keys"] + [samples["drag"]], log)
        yield tab, samples


def test_finds_the_slider_and_its_figure(baseline_tab):
    tab, _ = baseline_tab
    assert len(tab.sliders) == 1
    slider = tab.sliders[0]
    assert slider["figs"] and slider["label"].startswith("frequency")
    assert (slider["min"], slider["max"], slider["value"]) == (0.5, 5.0, 1.0)
    assert tab.errors == 0


def test_a_key_step_is_timed_to_the_frame_that_changed_the_figure(baseline_tab):
    _, samples = baseline_tab
    values = [s["value"] for s in samples["keys"]]
    assert values == pytest.approx([1.01, 1.02, 1.03])  # one step of 0.01 per key
    for s in samples["keys"]:
        assert s["changed"] and s["frames"] == 1 and s["late_frames"] == 0 and not s["busy"]
        assert 0.0 < s["time_s"] < 30.0 and math.isfinite(s["time_s"])
        # the frame came after the PNG that carried it, which came after the message sent
        assert 0.0 <= s["sent_ms"] < 1e3 * s["time_s"]
        assert 0.0 <= s["after_png_ms"] < 1e3 * s["time_s"] and s["png_bytes"] > 0
        # the kernel: one slider update, then ipympl's draw request (draw_idle), on the
        # page's clock inside the step
        assert s["updates"] == 1 and s["draw_requests"] == 1
        assert 0.0 < s["kernel_ms"] < 1e3 * s["time_s"] and 0.0 < s["png_encode_ms"] <= s["kernel_ms"]
        assert 0.0 < s["kernel_cpu_ms"] and 0.0 < s["png_cpu_ms"] <= s["kernel_cpu_ms"]
        assert 0.0 <= s["to_kernel_ms"] < 1e3 * s["time_s"]


def test_a_key_that_moves_nothing_draws_no_frame(baseline_tab):
    _, samples = baseline_tab
    s = samples["idle"]
    assert s["time_s"] is None and s["frames"] == 0 and not s["changed"]
    assert s["value"] == pytest.approx(1.03)


def test_a_drag_is_timed_from_the_release(baseline_tab):
    _, samples = baseline_tab
    s = samples["drag"]
    assert s["changed"] and s["value"] > 1.03 and s["late_frames"] == 0
    assert s["time_s"] is not None and 0.0 <= s["time_s"] < 30.0
    # 25 moves at 60 Hz at most: at least 25/60 s from press to release
    assert s["input_ms"] >= 1e3 * timing.DRAG_MOVES / timing.DRAG_HZ
    assert s["updates"] >= 1 and s["frames"] >= 1
