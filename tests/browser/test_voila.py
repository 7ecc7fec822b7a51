"""The dashboards as an app (Voilà): no code shown, no errors, sliders that move the figures;
the dashboard fits the page on a laptop's and a desktop's screen; the export buttons download
the files to the browser of the person using the app, and write nothing on the server.

One Voilà server serves a copy of ``notebooks/`` in tree mode for the session (conftest.py);
Voilà runs a notebook on load (``/voila/render/<name>``), once for all the tests of it.
Screenshots of each rendered dashboard are saved under ``test-artifacts/voila-<name>*.png``.
"""

from __future__ import annotations

import re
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
