"""Real-browser tests: a JupyterLab and a Voilà server per test process (each pytest-xdist worker
that runs browser tests starts its own), driven by headless Chromium.

Debian's Chromium (``/usr/bin/chromium``) is driven by the ``playwright`` Python package; its own
browser download (``playwright install``) is never used.  Outside CI a machine without Chromium
skips these tests; with ``CI=true`` a missing Chromium (or playwright) is a failure.

Both servers serve a temporary copy of ``notebooks/`` (the browser autosaves), listen on
127.0.0.1 at a free port with a random token, and get their own temporary Jupyter config,
data, runtime and workspace folders, so a developer's settings do not leak in; they and the
browser are started by ``benchmarks/lab.py``, which the browser benchmark shares.
"""

from __future__ import annotations

import os
import re
import shutil
import time
from pathlib import Path

import pytest

from benchmarks import lab

REPO = Path(__file__).resolve().parents[2]
# RAILNB_BROWSER_NOTEBOOKS points the tests at another folder of notebooks (for trying them out).
NOTEBOOKS = Path(os.environ.get("RAILNB_BROWSER_NOTEBOOKS") or REPO / "notebooks").resolve()
ARTIFACTS = REPO / "test-artifacts"
IN_CI = os.environ.get("CI", "").strip().lower() == "true"


def notebook_names() -> list[str]:
    """The notebooks to test, read at collection time: whatever ``notebooks/*.ipynb`` holds now."""
    return sorted(p.name for p in NOTEBOOKS.glob("*.ipynb"))


def artifact_path(name: str) -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS / name


def safe_name(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_")


# --------------------------------------------------------------------------------------------
# Chromium and the servers, started as benchmarks/lab.py starts them (the browser benchmark too)
# --------------------------------------------------------------------------------------------


def _unavailable(reason: str):
    if IN_CI:
        pytest.fail(f"CI=true but {reason}: the browser tests must run in CI", pytrace=False)
    pytest.skip(f"{reason}; browser tests skipped (install Debian's chromium: apt-get install -y chromium)")


# Package scope, not session: Playwright's sync API keeps an event loop running in this
# thread while it is started, and the tests after these (asyncio.run) need none running.
@pytest.fixture(scope="package")
def playwright_instance():
    problem = lab.chromium_problem()
    if problem:
        _unavailable(problem)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        yield p


@pytest.fixture(scope="package")
def browser(playwright_instance):
    b = lab.launch_chromium(playwright_instance)
    yield b
    b.close()


@pytest.fixture(scope="package")
def notebook_copy(tmp_path_factory) -> Path:
    """A throwaway copy of notebooks/ (plus anything beside the notebooks they read)."""
    root = tmp_path_factory.mktemp("notebooks")
    shutil.copytree(
        NOTEBOOKS, root, dirs_exist_ok=True, ignore=shutil.ignore_patterns(".ipynb_checkpoints")
    )
    return root


@pytest.fixture(scope="package")
def lab_server(playwright_instance, tmp_path_factory, notebook_copy):
    home = tmp_path_factory.mktemp("lab-home")
    root = tmp_path_factory.mktemp("lab-root")
    shutil.copytree(notebook_copy, root, dirs_exist_ok=True)
    with lab.jupyterlab(root, home) as server:
        yield server


@pytest.fixture(scope="package")
def voila_server(playwright_instance, tmp_path_factory, notebook_copy):
    home = tmp_path_factory.mktemp("voila-home")
    root = tmp_path_factory.mktemp("voila-root")
    shutil.copytree(notebook_copy, root, dirs_exist_ok=True)
    with lab.voila(root, home) as server:
        yield server


# --------------------------------------------------------------------------------------------
# Pages, with a screenshot and the page's text saved when a test fails
# --------------------------------------------------------------------------------------------


@pytest.hookimpl(wrapper=True, tryfirst=True)
def pytest_runtest_makereport(item, call):
    rep = yield
    setattr(item, f"rep_{rep.when}", rep)
    return rep


#: The size of a new page. [CSS px]
PAGE_SIZE = (1600, 1000)


def new_page(browser, width: int = PAGE_SIZE[0], height: int = PAGE_SIZE[1]):
    """A fresh browser context and page (downloads accepted), and the list its console fills."""
    context = browser.new_context(viewport={"width": width, "height": height}, device_scale_factor=1,
                                  accept_downloads=True)
    context.set_default_timeout(30_000)
    pg = context.new_page()
    console: list[str] = []
    pg.on("console", lambda m: console.append(f"[{m.type}] {m.text}"))
    pg.on("pageerror", lambda e: console.append(f"[pageerror] {e}"))
    return context, pg, console


def save_failure(request, pg, console: list[str]) -> None:
    """If the test of ``request`` failed: a screenshot of the page and its text and console."""
    rep = getattr(request.node, "rep_call", None)
    if rep is not None and not rep.failed:
        return
    stem = "failure-" + safe_name(request.node.nodeid.split("::", 1)[-1])
    try:
        pg.screenshot(path=str(artifact_path(stem + ".png")), full_page=True)
    except Exception as exc:  # the page may be gone
        console.append(f"(screenshot failed: {exc})")
    try:
        text = pg.inner_text("body", timeout=5_000)
    except Exception as exc:
        text = f"(page text unavailable: {exc})"
    artifact_path(stem + ".txt").write_text(
        f"url: {pg.url}\n\n--- page text ---\n{text}\n\n--- console ---\n" + "\n".join(console)
    )


@pytest.fixture
def page(request, browser):
    context, pg, console = new_page(browser)
    yield pg
    save_failure(request, pg, console)
    context.close()


# --------------------------------------------------------------------------------------------
# What the Lab and the Voilà tests share: reading a notebook, errors, sliders, canvases
# --------------------------------------------------------------------------------------------

def notebook_code(name: str) -> str:
    return lab.notebook_code(NOTEBOOKS / name)


def expects_sliders(name: str) -> bool:
    """Whether the notebook builds a dashboard or a slider: the browser must then show a slider."""
    return lab.builds_widgets(NOTEBOOKS / name)


# Error outputs, in JupyterLab 4 (an error is rendered as application/vnd.jupyter.stderr) and
# in Voilà; a stderr output counts only if it holds a traceback or an exception line (warnings
# don't), and a widget that failed to render shows "Error displaying widget".
_FIND_ERRORS_JS = r"""
() => {
  const sel = [
    ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']",
    ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.error']",
    ".jp-RenderedText[data-mime-type='application/vnd.jupyter.error']",
  ].join(", ");
  const bad = /Traceback \(most recent call last\)|^\s*\w*(Error|Exception)\b.*:|^Exception ignored/m;
  const found = [];
  for (const el of document.querySelectorAll(sel)) {
    const t = el.innerText || el.textContent || "";
    if (el.dataset.mimeType === "application/vnd.jupyter.error" || bad.test(t)) found.push(t.slice(0, 3000));
  }
  for (const el of document.querySelectorAll(".jp-OutputArea-output, .jp-RenderedText")) {
    const t = el.textContent || "";
    if (/Error displaying widget|Failed to load model class|A Jupyter widget could not be displayed/.test(t))
      found.push(t.slice(0, 1000));
  }
  return [...new Set(found)];
}
"""


def error_outputs(page) -> list[str]:
    return page.evaluate(_FIND_ERRORS_JS)


def assert_no_errors(page, where: str) -> None:
    errors = error_outputs(page)
    assert not errors, f"{where}: {len(errors)} error output(s):\n\n" + "\n-----\n".join(errors)


def canvas_bytes(canvas) -> bytes:
    """A PNG of the canvas as shown (for a picture to keep; to compare, :func:`canvas_pixels`)."""
    return canvas.screenshot(animations="disabled", caret="hide", timeout=30_000)


# The pixels of a canvas as ipympl drew them, in a few bytes: its size and two 32-bit hashes of
# its RGBA words (FNV-1a and a multiplicative one). Read back in the page, several times faster
# than a screenshot through Playwright (benchmarks/results/suite.md says how much); Chromium then
# notes in the console that a canvas read often is faster with its willReadFrequently attribute.
_CANVAS_PIXELS_JS = r"""
(canvas) => {
  const d = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
  const u = new Uint32Array(d.buffer, d.byteOffset, d.byteLength >> 2);
  let a = 0x811c9dc5, b = 0x01000193;
  for (let i = 0; i < u.length; i++) {
    a = Math.imul(a ^ u[i], 16777619);
    b = Math.imul(b + u[i], 2654435761) ^ (b >>> 13);
  }
  return `${canvas.width}x${canvas.height}:${(a >>> 0).toString(16)}:${(b >>> 0).toString(16)}`;
}
"""


def canvas_pixels(canvas) -> str:
    """What the canvas shows, as a short fingerprint of its pixels: equal pixels, equal strings."""
    return canvas.evaluate(_CANVAS_PIXELS_JS, timeout=30_000)


def wait_canvas_stable(canvas, timeout: float = 20.0) -> str:
    """The canvas's :func:`canvas_pixels` once two taken 0.3 s apart agree (ipympl draws
    asynchronously)."""
    deadline = time.monotonic() + timeout
    shot = canvas_pixels(canvas)
    while time.monotonic() < deadline:
        time.sleep(0.3)
        again = canvas_pixels(canvas)
        if again == shot:
            return shot
        shot = again
    return shot


def wait_canvas_changed(canvas, before: str, timeout: float = 30.0) -> str | None:
    """Poll until the canvas's pixels differ from ``before`` (the kernel redraws after the slider)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        shot = canvas_pixels(canvas)
        if shot != before:
            return shot
        time.sleep(0.25)
    return None


def readout_text(slider) -> str:
    return slider.locator(".widget-readout").first.evaluate(
        "el => (el.value !== undefined && el.tagName === 'INPUT') ? el.value : el.textContent"
    ).strip()


def drag_handle(page, slider, to) -> tuple[str, str]:
    """Press the slider's first handle, move the mouse to the x that ``to(x, track_box)`` gives
    (x: the handle's centre) in 12 small steps, as a hand would, and release; (read-out before,
    after)."""
    handle = slider.locator(".noUi-handle").first
    track = slider.locator(".noUi-target, .slider").first
    # hover() scrolls the handle to where the pointer really hits it (in JupyterLab a wide
    # output scrolls sideways and the prompt column can cover a handle that is "in view")
    handle.hover()
    before = readout_text(slider)
    hb, tb = handle.bounding_box(), track.bounding_box()
    assert hb and tb, "slider handle or track has no box (not visible?)"
    x, y = hb["x"] + hb["width"] / 2, hb["y"] + hb["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(to(x, tb), y, steps=12)
    page.mouse.up()
    return before, readout_text(slider)


def drag_slider(page, slider) -> tuple[str, str]:
    """Drag the slider's first handle with the mouse by a real distance; (readout before, after).

    The handle moves towards the far side of the track (right if it sits in the left half),
    by a third of the track's width.
    """
    def a_third_across(x, tb):
        direction = 1 if x < tb["x"] + tb["width"] / 2 else -1
        return x + direction * max(40.0, tb["width"] / 3)

    return drag_handle(page, slider, a_third_across)


def keyboard_slider(page, slider, presses: int = 3) -> tuple[str, str]:
    """Focus the handle and press arrow keys; (readout before, after)."""
    handle = slider.locator(".noUi-handle").first
    handle.hover()
    before = readout_text(slider)
    handle.focus()
    hb, tb = handle.bounding_box(), slider.locator(".noUi-target, .slider").first.bounding_box()
    # away from the end the handle is nearer to, so the keys have room to move it
    key = "ArrowRight" if hb["x"] + hb["width"] / 2 < tb["x"] + tb["width"] / 2 else "ArrowLeft"
    after = before
    for _ in range(presses * 4):  # a step finer than the read-out's format needs more presses
        page.keyboard.press(key)
        after = readout_text(slider)
        if after != before:
            for _ in range(presses - 1):
                page.keyboard.press(key)
            after = readout_text(slider)
            break
    return before, after


def dashboard_screenshot(container, path: Path) -> None:
    """A picture of the dashboard: the output area that holds the first figure (with, in these
    notebooks, its sliders and read-outs), scrolled back to its left edge, once it has drawn."""
    canvas = container.locator(".jupyter-matplotlib-figure canvas").first
    canvas.wait_for(state="visible", timeout=60_000)
    wait_canvas_stable(canvas)
    output = canvas.locator(
        "xpath=ancestor::div[contains(concat(' ', @class, ' '), ' jp-Cell-outputArea ')][1]"
    )
    target = output if output.count() else canvas
    target.evaluate("el => { for (let e = el; e; e = e.parentElement) e.scrollLeft = 0; }")
    target.screenshot(path=str(path), animations="disabled", caret="hide")


def exercise_dashboard(page, container, label: str) -> dict:
    """Drag the first slider (mouse) and check its readout and the first canvas change; then
    move it with the keyboard. ``container`` is the locator that holds the rendered outputs."""
    slider = container.locator(".widget-slider").first
    canvas = container.locator(".jupyter-matplotlib-figure canvas").first
    canvas.wait_for(state="visible", timeout=60_000)
    before_img = wait_canvas_stable(canvas)
    r0, r1 = drag_slider(page, slider)
    assert r1 != r0, f"{label}: dragging the first slider left its readout at {r0!r}"
    after_img = wait_canvas_changed(canvas, before_img)
    assert after_img is not None, (
        f"{label}: the first ipympl canvas did not change after the slider moved {r0!r} -> {r1!r}"
    )
    # The frame after the drag is blitted (only the moving artists redrawn): keep it to look at.
    wait_canvas_stable(canvas)
    artifact_path(f"{safe_name(label)}-after-drag.png").write_bytes(canvas_bytes(canvas))
    k0, k1 = keyboard_slider(page, slider)
    assert k1 != k0, f"{label}: arrow keys on the focused slider handle left its readout at {k0!r}"
    return {"drag": (r0, r1), "keys": (k0, k1)}


# --------------------------------------------------------------------------------------------
# A laptop screen: the dashboards fit their output's width; the export buttons download
# --------------------------------------------------------------------------------------------

#: The screens the layout is checked on: a laptop's and a desktop's. [CSS px]
VIEWPORTS = [(1366, 768), (1920, 1080)]

# Every dashboard's figure fitted to its room: the browser has reported the room the slot has
# now (FigureFit, as its probe measures it), the kernel has fitted the figure to it, and the
# canvas shows an image of that size.
_FIGURES_FITTED_JS = r"""
() => [...document.querySelectorAll(".railnb-figure")].filter((slot) => slot.offsetParent).every((slot) => {
  const frame = slot.querySelector(".jupyter-matplotlib");
  const div = frame && frame.querySelector(".jupyter-matplotlib-canvas-div");
  const canvas = div && div.querySelector("canvas");
  if (!canvas) return false;
  const room = Math.floor(slot.clientWidth - Math.max(0, frame.offsetWidth - div.offsetWidth));
  return slot.dataset.reported === String(room) && slot.dataset.fitted === slot.dataset.reported
    && Math.abs(canvas.width / window.devicePixelRatio - div.offsetWidth) <= 1.5;
})
"""

# What does not fit: a page or notebook that scrolls sideways, an output wider than its cell,
# anything reaching out of its output, an element of a widget output that cuts its content (its
# overflow hidden, clipped or scrolled, and its scrollWidth beyond its clientWidth: a slider
# label, a slider's read-out, a warning), a read-out cell (a table in an HTML widget) on two
# lines, a control or read-out reaching past the controls' column or under the figure. Slider internals (noUi-*: the handle overhangs its origin by design) and
# canvases (sized by ipympl, checked against the output) are left out of the content check.
_LAYOUT_PROBLEMS_JS = r"""
() => {
  const problems = [];
  const name = (el) => ((el.className && el.className.toString()) || el.tagName).trim().slice(0, 70);
  const text = (el) => (el.textContent || "").trim().replace(/\s+/g, " ").slice(0, 50);
  const scrollers = [document.scrollingElement, ...document.querySelectorAll(
    ".jp-NotebookPanel:not(.lm-mod-hidden) .jp-WindowedPanel-outer, .jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook")];
  for (const el of scrollers) {
    if (el && el.scrollWidth > el.clientWidth + 1)
      problems.push(`scrolls sideways: ${name(el)} (${el.scrollWidth} > ${el.clientWidth} px)`);
  }
  for (const area of document.querySelectorAll(".jp-OutputArea-output")) {
    if (!area.offsetParent) continue;
    const box = area.getBoundingClientRect();
    const cell = (area.closest(".jp-Cell") || document.body).getBoundingClientRect();
    if (box.right > cell.right + 1)
      problems.push(`an output is ${Math.round(box.right - cell.right)} px wider than its cell`);
    if (area.scrollWidth > area.clientWidth + 1)
      problems.push(`an output scrolls sideways (${area.scrollWidth} > ${area.clientWidth} px): ${text(area)}`);
    for (const el of area.querySelectorAll("*")) {
      const r = el.getBoundingClientRect();
      if (!r.width || !r.height) continue;
      if (r.right > box.right + 1 || r.left < box.left - 1)
        problems.push(`${name(el)} reaches ${Math.round(Math.max(r.right - box.right, box.left - r.left))} px out of its output: ${text(el)}`);
    }
  }
  // in the widgets' outputs (the dashboards): no content cut, no read-out cell wrapped
  for (const area of document.querySelectorAll(".jp-OutputArea-output")) {
    if (!area.offsetParent || !area.querySelector(".jupyter-widgets")) continue;
    for (const el of area.querySelectorAll("*")) {
      if (!el.clientWidth || el.tagName === "CANVAS" || /noUi-/.test(name(el))) continue;
      if (getComputedStyle(el).overflowX === "visible") continue;  // shown, not cut (see above)
      if (el.scrollWidth > el.clientWidth + 1) {
        const what = el.classList.contains("widget-label") ? "a label is cut" : "cut";
        problems.push(`${what}: ${name(el)} (${el.scrollWidth} > ${el.clientWidth} px): ${text(el)}`);
      }
    }
    // the figure follows its room: it fits, and leaves no more than twice its slack free
    for (const slot of area.querySelectorAll(".railnb-figure")) {
      const frame = slot.querySelector(".jupyter-matplotlib");
      const div = frame && frame.querySelector(".jupyter-matplotlib-canvas-div");
      if (!div) continue;
      const chrome = frame.offsetWidth - div.offsetWidth;
      const preferred = parseFloat(slot.style.maxWidth) - chrome, room = slot.clientWidth - chrome;
      const slack = parseFloat(slot.dataset.slack || "0");
      if (div.offsetWidth > room + 1) problems.push(`the figure is ${Math.round(div.offsetWidth - room)} px wider than its room`);
      if (div.offsetWidth < Math.min(preferred, room) - 2 * slack - 1)
        problems.push(`the figure (${div.offsetWidth} px) does not follow its room (${room} px, designed ${preferred} px)`);
    }
    // the controls and read-out never run under the figure
    for (const body of area.querySelectorAll(".railnb-body")) {
      const panel = body.querySelector(".railnb-panel"), slot = body.querySelector(".railnb-figure");
      if (!panel || !slot) continue;
      const a = panel.getBoundingClientRect(), b = slot.getBoundingClientRect();
      const overlap = Math.min(a.right, b.right) - Math.max(a.left, b.left);
      if (overlap > 1 && Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 1)
        problems.push(`the controls and the figure overlap by ${Math.round(overlap)} px`);
      for (const el of panel.querySelectorAll(".widget-html-content > table, .railnb-controls > *")) {
        const r = el.getBoundingClientRect();
        if (r.right > a.right + 1) problems.push(`${name(el)} reaches ${Math.round(r.right - a.right)} px past the controls: ${text(el)}`);
      }
    }
    for (const td of area.querySelectorAll(".widget-html td")) {
      const range = document.createRange();
      range.selectNodeContents(td);
      const lines = new Set([...range.getClientRects()].map((r) => Math.round(r.top)));
      if (lines.size > 1) problems.push(`a read-out cell wraps onto ${lines.size} lines: ${text(td)}`);
    }
  }
  return [...new Set(problems)].slice(0, 15);
}
"""


def wait_figures_fitted(page, timeout: float = 30.0) -> None:
    """Wait until every dashboard's figure has been resized to its room and drawn again."""
    page.wait_for_function(_FIGURES_FITTED_JS, timeout=timeout * 1000, polling=100)
    for canvas in page.locator(".railnb-figure .jupyter-matplotlib-canvas-div canvas:first-child").all():
        wait_canvas_stable(canvas, timeout=10.0)


def layout_problems(page) -> list[str]:
    return page.evaluate(_LAYOUT_PROBLEMS_JS)


def screenshot_dashboard(page, path: Path) -> None:
    """The viewport with the first dashboard scrolled to its top, as a person sees it."""
    page.evaluate(
        "() => { const d = document.querySelector('.railnb-dashboard');"
        " if (d) d.scrollIntoView({block: 'start'}); }"
    )
    page.screenshot(path=str(path), animations="disabled", caret="hide")


EXPORT_KINDS = ("csv", "png", "svg")


def download_exports(page, container) -> dict[str, tuple[str, bytes]]:
    """Click the dashboard's CSV, PNG and SVG buttons; {kind: (file name, bytes)} downloaded."""
    row = container.locator(".railnb-export").first
    row.scroll_into_view_if_needed()
    files = {}
    for kind in EXPORT_KINDS:
        button = row.get_by_role("button", name=kind.upper(), exact=True)
        with page.expect_download(timeout=90_000) as info:
            button.click()
        download = info.value
        assert download.failure() is None, f"{kind}: the download failed: {download.failure()}"
        files[kind] = (download.suggested_filename, Path(download.path()).read_bytes())
    return files


def check_exported_files(files: dict[str, tuple[str, bytes]], label: str) -> None:
    """The downloads are a CSV of names, units and numbers, a PNG and an SVG."""
    for kind, (filename, _) in files.items():
        assert filename.endswith(f".{kind}"), f"{label}: the {kind} download is called {filename!r}"
    rows = files["csv"][1].decode("utf-8").splitlines()
    assert len(rows) > 2, f"{label}: the CSV has {len(rows)} lines"
    names, units = rows[0].split(","), rows[1].split(",")
    assert len(names) == len(units) and all(names), f"{label}: CSV header {rows[:2]}"
    for row in rows[2:5]:
        cells = row.split(",")
        assert len(cells) == len(names), f"{label}: CSV row {row!r}"
        for cell in cells:
            if cell:
                float(cell)  # a number (or an empty cell of a shorter column)
    assert files["png"][1][:8] == b"\x89PNG\r\n\x1a\n", f"{label}: the PNG download is not a PNG"
    svg = files["svg"][1]
    assert b"<svg" in svg[:2000] and svg.rstrip().endswith(b"</svg>"), f"{label}: not an SVG"


def exported_on_server(root: Path) -> list[str]:
    """Files an export could have written below a server's folder (there should be none)."""
    return sorted(str(p.relative_to(root)) for p in root.rglob("*")
                  if p.suffix.lower() in (".csv", ".png", ".svg") or p.name == "exports")
