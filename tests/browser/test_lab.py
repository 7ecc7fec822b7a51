"""Every notebook in JupyterLab, as a person uses it: Run All Cells from the Run menu, no cell
shows an error, the widgets render, and dragging a slider moves its readout and the figure;
the dashboard fits the notebook's width on a laptop's and a desktop's screen, file browser
open or closed; the export buttons download the files to the browser. And JupyterLab as
README's command starts it opens without asking about Jupyter's news.

One JupyterLab server serves the session (see conftest.py), and one JupyterLab page the
notebooks of a test process, one after the other, as a person works through them: File ▸ Open
from Path…, Run All Cells, the tests of it, then File ▸ Close and Shut Down Notebook…
(``benchmarks/lab.py``). Loading JupyterLab anew for each notebook cost about twice what
opening a notebook in it does; a notebook whose opening or closing fails gets the page
replaced, so that the next one starts afresh. Screenshots of each dashboard are saved under
``test-artifacts/``.
"""

from __future__ import annotations

import json
import shutil
import time
import urllib.request
from types import SimpleNamespace

import pytest

from benchmarks.lab import (
    close_notebook,
    jupyterlab_as_in_readme,
    open_from_path,
    open_lab,
    open_notebook,
    run_all_cells,
    show_file_browser,
)

from .conftest import (
    PAGE_SIZE,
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
    notebook_names,
    safe_name,
    save_failure,
    screenshot_dashboard,
    wait_figures_fitted,
)

# The notebook's kernel while nobody touches it: one status sample every 50 ms.
_KERNEL_STATUS_SAMPLES_JS = r"""
async (ms) => {
  const seen = [];
  for (let t = 0; t < ms; t += 50) {
    const ind = document.querySelector(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook-ExecutionIndicator");
    seen.push(ind ? ind.dataset.status : "none");
    await new Promise((r) => setTimeout(r, 50));
  }
  return seen;
}
"""


class LabPage:
    """One JupyterLab page that opens the notebooks one after the other (module docstring)."""

    def __init__(self, browser, server):
        self.browser, self.server = browser, server
        self.context = self.page = self.console = None

    def open(self, name: str):
        """``name`` opened in the page (JupyterLab loaded first if the page is new), at the
        size a new page has; (page, its console since)."""
        if self.page is None:
            self.context, self.page, self.console = new_page(self.browser)
            open_lab(self.page, self.server)
        self.console.clear()
        self.page.set_viewport_size({"width": PAGE_SIZE[0], "height": PAGE_SIZE[1]})
        open_from_path(self.page, name)
        return self.page, self.console

    def close_notebook(self):
        """Close the open notebook and shut its kernel down; a new page if that fails."""
        try:
            close_notebook(self.page)
        except Exception:
            self.discard()

    def discard(self):
        if self.context is not None:
            self.context.close()
        self.context = self.page = self.console = None


@pytest.fixture(scope="module")
def lab_page(browser, lab_server):
    pages = LabPage(browser, lab_server)
    yield pages
    pages.discard()


@pytest.fixture(scope="module", params=notebook_names())
def lab_notebook(request, lab_page, lab_server):
    """A notebook opened in JupyterLab and run once (Run All Cells), for all the tests of it."""
    name = request.param
    before = exported_on_server(lab_server.root)
    try:
        page, console = lab_page.open(name)
        run_all_cells(page)
    except BaseException:
        if lab_page.page is not None:
            artifact_path(f"failure-lab-{safe_name(name)}-run.txt").write_text("\n".join(lab_page.console))
            lab_page.page.screenshot(path=str(artifact_path(f"failure-lab-{safe_name(name)}-run.png")))
        lab_page.discard()
        raise
    notebook = page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook").first
    yield SimpleNamespace(name=name, page=page, console=console, notebook=notebook, server=lab_server,
                          files_before=before)
    lab_page.close_notebook()


@pytest.fixture
def opened(request, lab_notebook):
    yield lab_notebook
    save_failure(request, lab_notebook.page, lab_notebook.console)


def has_dashboard(opened) -> bool:
    """Whether the notebook shows a dashboard (then wait until it is there)."""
    if expects_sliders(opened.name):
        opened.notebook.locator(".widget-slider").first.wait_for(state="attached", timeout=60_000)
        return True
    return False


def test_notebook_in_jupyterlab(opened):
    page, notebook, name = opened.page, opened.notebook, opened.name
    assert_no_errors(page, f"{name} in JupyterLab")

    sliders = notebook.locator(".widget-slider")
    if expects_sliders(name):
        sliders.first.wait_for(state="attached", timeout=60_000)
    if sliders.count() == 0:
        # a notebook with no slider (the map, the landing page) is only checked for errors
        page.screenshot(path=str(artifact_path(f"lab-{safe_name(name)}.png")))
        return

    # the dashboard as it opens (the paper's case), then moved by mouse and keyboard
    dashboard_screenshot(notebook, artifact_path(f"lab-{safe_name(name)}.png"))
    exercise_dashboard(page, notebook, f"{name} in JupyterLab")
    assert_no_errors(page, f"{name} in JupyterLab, after moving a slider")


def test_dashboard_fits_the_screen_in_jupyterlab(opened):
    """At 1366 x 768 and 1920 x 1080, file browser open and closed: nothing wider than its
    output, no horizontal scrolling, no label or read-out cut or wrapped, the figure as wide
    as its room; the kernel idle while nobody touches the dashboard. Screenshots of each.
    A notebook without a dashboard is held to the same: no output wider than the notebook."""
    has_dashboard(opened)
    page, name = opened.page, opened.name
    found = {}
    for width, height in VIEWPORTS:
        page.set_viewport_size({"width": width, "height": height})
        for shown in (True, False):
            show_file_browser(page, shown)
            where = f"{width}x{height}, file browser {'open' if shown else 'closed'}"
            wait_figures_fitted(page)
            problems = layout_problems(page)
            if problems:
                found[where] = problems
            screenshot_dashboard(page, artifact_path(
                f"lab-{safe_name(name)}-{width}x{height}-files-{'open' if shown else 'closed'}.png"))
    assert not found, f"{name} in JupyterLab does not fit:\n" + "\n".join(
        f"  {where}: " + "\n    ".join(problems) for where, problems in found.items())
    # A dashboard at rest costs nothing: no draw after draw (the kernel was once never idle).
    time.sleep(1.0)
    statuses = page.evaluate(_KERNEL_STATUS_SAMPLES_JS, 2000)
    assert set(statuses) == {"idle"}, f"{name}: the kernel is busy while nobody touches the dashboard: {statuses}"


def test_export_downloads_in_jupyterlab(opened):
    """CSV, PNG and SVG reach the browser as downloads; nothing is written on the server."""
    if not has_dashboard(opened):
        assert opened.notebook.locator(".railnb-export").count() == 0
        return
    files = download_exports(opened.page, opened.notebook)
    check_exported_files(files, f"{opened.name} in JupyterLab")
    assert "sent to your browser" in opened.notebook.locator(".railnb-export").first.inner_text()
    assert exported_on_server(opened.server.root) == opened.files_before


# What JupyterLab notifies: the toasts on the page (a prompt such as "Would you like to get
# notified about official Jupyter news?") and the count of the status bar's notification centre.
_NOTIFICATIONS_JS = r"""
() => ({
  toasts: [...document.querySelectorAll(".Toastify__toast")].map((t) => (t.innerText || "").trim()),
  count: ((document.querySelector(".jp-Notification-Status-Text") || {}).textContent || "").trim(),
})
"""

_NOTIFICATION_SETTINGS = "/lab/api/settings/@jupyterlab/apputils-extension:notification"


@pytest.fixture
def readme_lab(request, browser, tmp_path_factory, notebook_copy):
    """JupyterLab as README's command starts it (a copy of the repository's notebooks/ in a
    folder of its own), and a fresh page."""
    root, home = tmp_path_factory.mktemp("readme-root"), tmp_path_factory.mktemp("readme-home")
    shutil.copytree(notebook_copy, root / "notebooks")
    with jupyterlab_as_in_readme(root, home) as server:
        context, page, console = new_page(browser)
        yield server, page
        save_failure(request, page, console)
        context.close()


def test_jupyterlab_opens_without_asking_about_news(readme_lab):
    """README's ``jupyter lab notebooks/00_map.ipynb``, run where ``pip install -r environment.txt``
    installed railnb's JupyterLab defaults (jupyter-config/): the map opens, and JupyterLab asks
    nothing, about Jupyter's news or a newer version. Then the check is shown to see such a
    prompt: with the user's setting set to ask again, the prompt is there."""
    server, page = readme_lab
    open_notebook(page, server, "00_map.ipynb")  # `jupyter lab <file>` serves the file's folder
    time.sleep(2.0)  # the prompt comes once the app is restored: by now it would be there
    shown = page.evaluate(_NOTIFICATIONS_JS)
    settings = _get_json(server, _NOTIFICATION_SETTINGS)
    defaults = {k: v.get("default") for k, v in settings["schema"]["properties"].items()}
    assert not shown["toasts"] and shown["count"] == "0", (
        f"JupyterLab notifies on opening: {shown}; its notification defaults {defaults}, the user's "
        f"{settings['settings']}. Is jupyter-config/ installed here (pip install -r environment.txt)?")
    # the defaults are railnb's (jupyter-config/), no user's setting made them
    assert (defaults["fetchNews"], defaults["checkForUpdates"], settings["settings"]) == ("false", False, {})
    # and code cells wrap their long lines: a notebook never scrolls sideways on a laptop
    tracker = _get_json(server, "/lab/api/settings/@jupyterlab/notebook-extension:tracker")
    assert tracker["schema"]["properties"]["codeCellConfig"]["default"]["lineWrap"] is True, tracker["schema"][
        "properties"]["codeCellConfig"]

    _put_json(server, _NOTIFICATION_SETTINGS, {"raw": json.dumps({"fetchNews": "none"})})
    page.reload(wait_until="domcontentloaded")
    page.locator(".Toastify__toast", has_text="Jupyter news").first.wait_for(timeout=60_000)


def _get_json(server, path):
    req = urllib.request.Request(server.url(path))
    with urllib.request.urlopen(req, timeout=30) as resp:
        return json.loads(resp.read())


def _put_json(server, path, data):
    req = urllib.request.Request(server.url(path), data=json.dumps(data).encode(), method="PUT",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=30) as resp:
        assert resp.status in (200, 204), resp.status
