"""Notebook 10 in the browser (Voilà): a slider dragged by the mouse turns the verdict table.

The general tests (test_lab.py, test_voila.py) run every notebook, this one included, and drag its
first slider; here the defect's sagitta is dragged to the end of its range, past the allowable
sagitta, and the verdict table under the figure must follow: a criterion turns from pass to fail.
Then a drop-down (the vehicle) is changed, and the table follows again.
"""

from __future__ import annotations

import time

from .conftest import artifact_path, assert_no_errors, readout_text

NAME = "10_is_this_defect_acceptable.ipynb"
LOAD_TIMEOUT = 240_000  # ms: Voilà runs the whole notebook before the page has loaded


_LIVE_TABLE_JS = r"""
() => {
  const table = document.querySelector(".railnb-verdicts-live table.railnb-verdicts");
  return table ? table.innerText : null;
}
"""


def live_table(page):
    """The text of the dashboard's verdict table (None while the widget is being rendered again)."""
    return page.evaluate(_LIVE_TABLE_JS)


def wait_table_change(page, before: str, timeout: float = 90.0):
    """Poll until the live verdict table shows something else than ``before`` (the kernel computes,
    then the browser renders the widget's new value)."""
    deadline = time.monotonic() + timeout
    text = live_table(page)
    while (text is None or text == before) and time.monotonic() < deadline:
        time.sleep(0.25)
        text = live_table(page)
    return text


def test_a_slider_move_updates_the_verdict_table(page, voila_server):
    page.goto(voila_server.url(f"/voila/render/{NAME}"), timeout=LOAD_TIMEOUT, wait_until="load")
    live = page.locator(".railnb-verdicts-live").first  # the dashboard's table, not the worked number's
    table = live.locator("table.railnb-verdicts").first
    table.wait_for(state="visible", timeout=120_000)
    assert_no_errors(page, f"{NAME} in Voilà")
    before = live_table(page)
    assert "EN 14363" in before and "fail" not in before, before

    # drag the sagitta's handle to the right end of its track (50 mm, beyond the allowable)
    slider = page.locator(".widget-slider").filter(has_text="defect sagitta").first
    handle = slider.locator(".noUi-handle").first
    track = slider.locator(".noUi-target, .slider").first
    handle.hover()
    start = readout_text(slider)
    hb, tb = handle.bounding_box(), track.bounding_box()
    x, y = hb["x"] + hb["width"] / 2, hb["y"] + hb["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(tb["x"] + tb["width"] + 20, y, steps=12)
    page.mouse.up()
    assert readout_text(slider) != start, "the sagitta slider did not move"

    after = wait_table_change(page, before)
    assert after != before, "the verdict table did not follow the slider"
    assert "fail" in after, after
    assert "not acceptable" in live.inner_text()
    live.screenshot(path=str(artifact_path("voila-acceptability-verdicts-after-drag.png")))  # the table in it is new

    # a drop-down: another vehicle, another verdict
    vehicle = page.locator(".widget-dropdown").filter(has_text="vehicle").first.locator("select")
    vehicle.select_option(label="tram")
    again = wait_table_change(page, after)
    assert again != after, "the verdict table did not follow the vehicle drop-down"
    assert_no_errors(page, f"{NAME} in Voilà, after the moves")
