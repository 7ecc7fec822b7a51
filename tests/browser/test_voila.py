"""The dashboards as an app (Voilà): no code shown, no errors, sliders that move the figures;
the dashboard fits the page on a laptop's and a desktop's screen; the export buttons download
the files to the browser of the person using the app, and write nothing on the server.

One Voilà server serves a copy of ``notebooks/`` in tree mode for the session (conftest.py);
Voilà runs a notebook on load (``/voila/render/<name>``), once for all the tests of it, these
included: notebook 09's slider release recomputes the beam model, its busy state shown and
cleared; notebook 10's verdict table follows a dragged slider and a drop-down. Screenshots of
each rendered dashboard are saved under ``test-artifacts/voila-<name>*.png``.
"""

from __future__ import annotations

import re
import time
from types import SimpleNamespace

import pytest

from .conftest import (
    NOTEBOOKS,
    VIEWPORTS,
    artifact_path,
    assert_no_errors,
    check_exported_files,
    dashboard_screenshot,
    download_exports,
    drag_handle,
    drag_slider,
    exercise_dashboard,
    expects_sliders,
    exported_on_server,
    layout_problems,
    new_page,
    notebook_code,
    notebook_names,
    safe_name,
    save_failure,
    screenshot_dashboard,
    wait_canvas_changed,
    wait_canvas_stable,
    wait_figures_fitted,
)

LOAD_TIMEOUT = 240_000  # ms: Voilà executes the whole notebook before the page has loaded
LANDING = "app.ipynb"

# Nothing of a code cell is on the page: no input area, prompt or editor inside a code cell.
_CODE_SHOWN_JS = r"""
() => [...document.querySelectorAll(
    ".jp-CodeCell .jp-InputArea, .jp-CodeCell .jp-InputPrompt, .jp-CodeCell .jp-Editor, .cm-editor, .CodeMirror")]
  .filter((el) => el.offsetParent !== null || el.getClientRects().length > 0)
  .map((el) => el.className)
"""


def _code_lines(name: str) -> list[str]:
    """Distinctive source lines of the notebook's code cells (to check none is on the page)."""
    lines = []
    for line in notebook_code(name).splitlines():
        line = line.strip()
        if len(line) >= 16 and not line.startswith(("#", "%")) and re.search(r"[=(]", line):
            lines.append(line)
    return lines[:20]


def open_dashboard(page, voila_server, name: str) -> None:
    page.goto(voila_server.url(f"/voila/render/{name}"), timeout=LOAD_TIMEOUT, wait_until="load")
    page.wait_for_selector(".jp-Cell, .jp-Notebook, body > *", timeout=60_000)


def assert_no_code(page, name: str) -> None:
    shown = page.evaluate(_CODE_SHOWN_JS)
    assert not shown, f"{name} in Voilà shows code cells' inputs: {shown[:5]}"
    text = page.inner_text("body")
    leaked = [line for line in _code_lines(name) if line in text]
    assert not leaked, f"{name} in Voilà shows source code: {leaked[:3]}"


@pytest.fixture(scope="module", params=notebook_names())
def voila_app(request, browser, voila_server):
    """A notebook rendered by Voilà (run once on load), at a laptop's screen, for all its tests."""
    name = request.param
    width, height = VIEWPORTS[0]
    context, page, console = new_page(browser, width, height)
    before = exported_on_server(voila_server.root)
    try:
        open_dashboard(page, voila_server, name)
        if expects_sliders(name):
            page.locator(".widget-slider").first.wait_for(state="visible", timeout=60_000)
    except BaseException:
        artifact_path(f"failure-voila-{safe_name(name)}-load.txt").write_text("\n".join(console))
        context.close()
        raise
    yield SimpleNamespace(name=name, page=page, console=console, body=page.locator("body"),
                          server=voila_server, files_before=before)
    context.close()


@pytest.fixture
def app(request, voila_app):
    yield voila_app
    save_failure(request, voila_app.page, voila_app.console)


def test_dashboard_in_voila(app):
    page, body, name = app.page, app.body, app.name
    assert_no_errors(page, f"{name} in Voilà")
    assert_no_code(page, name)

    if body.locator(".widget-slider").count() == 0:
        page.screenshot(path=str(artifact_path(f"voila-{safe_name(name)}.png")), full_page=True)
        return
    # the dashboard as it opens (the paper's case), then moved by mouse and keyboard
    dashboard_screenshot(body, artifact_path(f"voila-{safe_name(name)}.png"))
    exercise_dashboard(page, body, f"{name} in Voilà")
    assert_no_errors(page, f"{name} in Voilà, after moving a slider")


def test_dashboard_fits_the_screen_in_voila(app):
    """At 1366 x 768 and 1920 x 1080: nothing wider than its output, no horizontal scrolling,
    no label or read-out cut or wrapped, the figure as wide as its room. Screenshots of each."""
    page, name = app.page, app.name
    found = {}
    for width, height in VIEWPORTS:
        page.set_viewport_size({"width": width, "height": height})
        wait_figures_fitted(page)
        problems = layout_problems(page)
        if problems:
            found[f"{width}x{height}"] = problems
        screenshot_dashboard(page, artifact_path(f"voila-{safe_name(name)}-{width}x{height}.png"))
    page.set_viewport_size({"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
    assert not found, f"{name} in Voilà does not fit:\n" + "\n".join(
        f"  {where}: " + "\n    ".join(problems) for where, problems in found.items())


def test_export_downloads_in_voila(app):
    """The person using the app gets CSV, PNG and SVG as downloads; the server keeps nothing."""
    if not expects_sliders(app.name):
        assert app.body.locator(".railnb-export").count() == 0
        return
    files = download_exports(app.page, app.body)
    check_exported_files(files, f"{app.name} in Voilà")
    assert "sent to your browser" in app.body.locator(".railnb-export").first.inner_text()
    assert exported_on_server(app.server.root) == app.files_before


def section_notebooks() -> list[str]:
    return sorted(n for n in notebook_names() if n != LANDING and re.match(r"\d", n))


@pytest.mark.skipif(not (NOTEBOOKS / LANDING).exists(), reason=f"no notebooks/{LANDING}")
def test_landing_page_links_every_section(page, voila_server):
    open_dashboard(page, voila_server, LANDING)
    sections = section_notebooks()
    # the list of sections is the output of a cell, rendered once the page has loaded
    page.wait_for_function(
        "n => document.querySelectorAll(\"a[href$='.ipynb']\").length >= n", arg=len(sections), timeout=60_000
    )
    assert_no_errors(page, f"{LANDING} in Voilà")
    assert_no_code(page, LANDING)
    hrefs = page.eval_on_selector_all("a[href]", "els => els.map((a) => a.getAttribute('href'))")
    targets = {h.split("?")[0].split("#")[0].rsplit("/", 1)[-1] for h in hrefs}
    missing = [n for n in sections if n not in targets]
    assert not missing, f"{LANDING} does not link {missing} (links: {sorted(targets)})"
    page.screenshot(path=str(artifact_path("voila-app-landing.png")), full_page=True)
    if not sections:
        return

    # follow the first section's link (it opens in a new tab): Voilà renders it as an app
    first = sections[0]
    link = page.locator(f"a[href$='{first}']").first
    if link.get_attribute("target") == "_blank":
        with page.expect_popup(timeout=30_000) as popup:
            link.click()
        target = popup.value
    else:
        link.click()
        target = page
    target.wait_for_url(re.compile(rf"/voila/render/{re.escape(first)}"), timeout=60_000)
    target.wait_for_load_state("load", timeout=LOAD_TIMEOUT)
    if expects_sliders(first):
        target.locator(".widget-slider").first.wait_for(state="visible", timeout=60_000)
    else:
        target.locator(".jp-Cell").first.wait_for(state="attached", timeout=60_000)
    assert_no_errors(target, f"{first} in Voilà, opened from {LANDING}")


# --------------------------------------------------------------------------------------------
# Notebook 09: a slider release recomputes the beam model; the busy state shows, then clears
# --------------------------------------------------------------------------------------------

LADDER = "09_where_the_model_holds.ipynb"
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


@pytest.mark.skipif(not (NOTEBOOKS / LADDER).exists(), reason=f"no notebooks/{LADDER}")
@pytest.mark.parametrize("voila_app", [LADDER], indirect=True)
def test_release_recomputes_the_beam_model_and_the_busy_state_clears(app):
    """The status line (``.railnb-beam-status``) through the whole cycle, as a user sees it:
    up to date → waiting / computing → up to date, the beam model's numbers in the read-out
    changed and the figure redrawn. (The page may have been used by the tests above.)"""
    page, body = app.page, app.body
    page.locator(_STATUS).first.wait_for(state="visible", timeout=60_000)
    page.wait_for_function(f"() => ({_STATUS_TEXT_JS})().includes('up to date')", timeout=RESULT_TIMEOUT)
    assert_no_errors(page, f"{LADDER} in Voilà")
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
    assert_no_errors(page, f"{LADDER} in Voilà, after a slider release")


# --------------------------------------------------------------------------------------------
# Notebook 10: the verdict table follows a dragged slider and a drop-down
# --------------------------------------------------------------------------------------------

ACCEPTABILITY = "10_is_this_defect_acceptable.ipynb"
_LIVE_TABLE_JS = r"""
() => {
  const table = document.querySelector(".railnb-verdicts-live table.railnb-verdicts");
  return table ? table.innerText : null;
}
"""


def live_table(page):
    """The text of the dashboard's verdict table (None while the widget is being rendered again)."""
    return page.evaluate(_LIVE_TABLE_JS)


def wait_table(page, done, timeout: float = 90.0):
    """Poll until the live verdict table's text satisfies ``done`` (the kernel computes, then
    the browser renders the widget's new value); the last text seen."""
    deadline = time.monotonic() + timeout
    text = live_table(page)
    while (text is None or not done(text)) and time.monotonic() < deadline:
        time.sleep(0.25)
        text = live_table(page)
    return text


def drag_to_end(page, slider, end: str) -> str:
    """Drag the slider's handle past the ``end`` ("left" or "right") of its track; its read-out
    after."""
    return drag_handle(page, slider, lambda x, tb: tb["x"] - 20 if end == "left" else tb["x"] + tb["width"] + 20)[1]


@pytest.mark.skipif(not (NOTEBOOKS / ACCEPTABILITY).exists(), reason=f"no notebooks/{ACCEPTABILITY}")
@pytest.mark.parametrize("voila_app", [ACCEPTABILITY], indirect=True)
def test_a_slider_move_updates_the_verdict_table(app):
    """The defect's sagitta dragged to the start of its range passes every criterion; dragged
    to the end, past the allowable sagitta, a criterion fails, and the table under the figure
    follows each time. Then another vehicle from the drop-down: the table follows again.
    (The tests above may have moved the first slider: the start is set here.)"""
    page = app.page
    live = page.locator(".railnb-verdicts-live").first  # the dashboard's table, not the worked number's
    live.locator("table.railnb-verdicts").first.wait_for(state="visible", timeout=120_000)
    assert_no_errors(page, f"{ACCEPTABILITY} in Voilà")
    slider = page.locator(".widget-slider").filter(has_text="defect sagitta").first

    start = drag_to_end(page, slider, "left")
    small = wait_table(page, lambda t: "EN 14363" in t and "fail" not in t)
    assert "EN 14363" in small and "fail" not in small, f"sagitta {start}: {small}"

    end = drag_to_end(page, slider, "right")
    assert end != start, "the sagitta slider did not move"
    large = wait_table(page, lambda t: "fail" in t)
    assert "fail" in large, f"sagitta {end}: the verdict table did not follow the slider: {large}"
    assert "not acceptable" in live.inner_text()
    live.screenshot(path=str(artifact_path("voila-acceptability-verdicts-after-drag.png")))  # the table in it is new

    # a drop-down: another vehicle, another verdict
    vehicle = page.locator(".widget-dropdown").filter(has_text="vehicle").first.locator("select")
    vehicle.select_option(label="tram")
    again = wait_table(page, lambda t: t != large)
    assert again != large, "the verdict table did not follow the vehicle drop-down"
    assert_no_errors(page, f"{ACCEPTABILITY} in Voilà, after the moves")
