"""Notebook 09 in the browser (Voilà): a slider release recomputes the beam model, and the busy
state shows while it computes and clears when the new result is drawn.

The generic tests (test_lab.py, test_voila.py) already run the notebook and drag its first slider;
this one watches the dashboard's status line (``.railnb-beam-status``) through the whole cycle, as a
user sees it: up to date → waiting / computing → up to date, with the beam model's numbers in the
read-out changed and the figure redrawn.
"""

from __future__ import annotations

import re

import pytest

from .conftest import NOTEBOOKS, assert_no_errors, drag_slider, wait_canvas_changed, wait_canvas_stable

NAME = "09_where_the_model_holds.ipynb"
LOAD_TIMEOUT = 300_000  # ms: Voilà runs the whole notebook (beam-model runs included) before it shows
RESULT_TIMEOUT = 120_000  # ms: the release delay, the two worker runs (their first start imports railnb)

_STATUS = ".railnb-beam-status"
_STATUS_TEXT_JS = f"() => (document.querySelector('{_STATUS}') || {{}}).innerText || ''"
# Record every text the status line shows from now on (ipywidgets rewrites its content).
_WATCH_JS = f"""
() => {{
  const el = document.querySelector('{_STATUS}');
  window.__railnbBeam = [el.innerText];
  new MutationObserver(() => window.__railnbBeam.push(el.innerText))
    .observe(el, {{subtree: true, childList: true, characterData: true}});
}}
"""


def _ratio(text: str) -> str | None:
    match = re.search(r"ratio paper/beam\s*([0-9.]+)", text)
    return match.group(1) if match else None


@pytest.mark.skipif(not (NOTEBOOKS / NAME).exists(), reason=f"no notebooks/{NAME}")
def test_release_recomputes_the_beam_model_and_the_busy_state_clears(page, voila_server):
    page.goto(voila_server.url(f"/voila/render/{NAME}"), timeout=LOAD_TIMEOUT, wait_until="load")
    page.locator(_STATUS).first.wait_for(state="visible", timeout=60_000)
    page.wait_for_function(f"() => ({_STATUS_TEXT_JS})().includes('up to date')", timeout=60_000)
    assert_no_errors(page, f"{NAME} in Voilà")

    body = page.locator("body")
    canvas = body.locator(".jupyter-matplotlib-figure canvas").first
    canvas.wait_for(state="visible", timeout=60_000)
    before_img = wait_canvas_stable(canvas)
    readout = body.locator(".widget-html", has_text="ratio paper/beam").first
    ratio_before = _ratio(readout.inner_text())
    assert ratio_before, "the read-out shows no ratio of the paper's model to the beam model"

    page.evaluate(_WATCH_JS)
    slider = body.locator(".widget-slider", has_text="speed V [km/h]").first
    r0, r1 = drag_slider(page, slider)
    assert r1 != r0, f"dragging the speed slider left its readout at {r0!r}"
    # The paper's curve follows at once; the beam model waits for the release, then computes.
    assert wait_canvas_changed(canvas, before_img) is not None, "the figure did not follow the drag"
    page.wait_for_function("() => window.__railnbBeam.some((t) => /computing/.test(t))", timeout=RESULT_TIMEOUT)
    page.wait_for_function(f"() => ({_STATUS_TEXT_JS})().includes('up to date')", timeout=RESULT_TIMEOUT)
    seen = page.evaluate("window.__railnbBeam")
    busy = [t for t in seen if re.search(r"waiting|computing", t)]
    assert busy, f"the status line never showed the busy state: {seen}"
    assert seen.index(busy[0]) < len(seen) - 1 and "up to date" in seen[-1], seen

    # the beam model's numbers are those of the new speed: the ratio was recomputed
    page.wait_for_function(
        "(old) => { const el = [...document.querySelectorAll('.widget-html')].find("
        "(e) => e.innerText.includes('ratio paper/beam')); "
        "if (!el) return false; const m = el.innerText.match(/ratio paper\\/beam\\s*([0-9.]+)/); "
        "return !!m && m[1] !== old; }", arg=ratio_before, timeout=30_000)
    assert_no_errors(page, f"{NAME} in Voilà, after a slider release")
