"""JupyterLab and Voilà in headless Chromium, isolated and offline: how the browser tests
(``tests/browser/``) and the browser benchmark (:mod:`benchmarks.browser`) start them.

Debian's Chromium (``/usr/bin/chromium``) is driven by the ``playwright`` Python package; its
own browser download (``playwright install``) is never used. Chromium resolves no name but
127.0.0.1 (:data:`CHROMIUM_ARGS`), so every request it makes stays on this machine.

A server serves a folder of notebooks, listens on 127.0.0.1 at a free port with a random
token, and gets its own temporary Jupyter config, data, runtime and workspace folders, so
that a developer's settings do not leak in; it runs this venv's Python (and its railnb).
In JupyterLab, :func:`open_notebook` and :func:`run_all_cells` do what a person does: open
a notebook, wait for its kernel, and Run ▸ Run All Cells from the menu bar.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "CHROMIUM",
    "CHROMIUM_ARGS",
    "chromium_problem",
    "launch_chromium",
    "Server",
    "jupyterlab",
    "jupyterlab_as_in_readme",
    "voila",
    "notebook_code",
    "builds_widgets",
    "open_notebook",
    "open_lab",
    "open_from_path",
    "close_notebook",
    "run_all_cells",
]

CHROMIUM = Path("/usr/bin/chromium")

# Every request the browser makes stays on this machine: names other than 127.0.0.1 do not resolve.
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
]

SERVER_START_TIMEOUT = 90  # s, first start imports a lot on a 2-core machine
KERNEL_TIMEOUT = 120_000  # ms: kernel start on a busy 2-core machine
RUN_TIMEOUT = 240_000  # ms: Run All Cells of one notebook


# --------------------------------------------------------------------------------------------
# Chromium
# --------------------------------------------------------------------------------------------


def chromium_problem() -> str | None:
    """Why the browser cannot run here (no Chromium, no playwright), or None if it can."""
    if not (CHROMIUM.is_file() and os.access(CHROMIUM, os.X_OK)):
        return f"{CHROMIUM} not found"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError as exc:  # pragma: no cover - environment.txt pins playwright
        return f"the playwright package is not importable ({exc})"
    return None


def launch_chromium(playwright):
    """Headless Debian Chromium with :data:`CHROMIUM_ARGS`, from a ``sync_playwright()``.

    ``launch()`` gives every run a fresh, empty user-data-dir of its own (removed on close).
    """
    return playwright.chromium.launch(
        executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_ARGS, timeout=60_000
    )


# --------------------------------------------------------------------------------------------
# Servers
# --------------------------------------------------------------------------------------------


def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class Server:
    """A running Jupyter server: where it listens, its token, the folder it serves, its log."""

    name: str
    base_url: str
    token: str
    root: Path
    log: Path
    proc: subprocess.Popen

    def url(self, path: str, **query: str) -> str:
        """``path`` on this server with ``query`` and the token (a key with value "" is bare)."""
        q = dict(query)
        q["token"] = self.token
        sep = "&" if "?" in path else "?"
        return f"{self.base_url}{path}{sep}" + "&".join(f"{k}={v}" if v != "" else k for k, v in q.items())

    def log_tail(self, n: int = 60) -> str:
        """The last ``n`` lines of the server's log."""
        try:
            return "\n".join(self.log.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return "(no log)"


def isolated_env(home: Path, extra: dict[str, str] | None = None) -> dict[str, str]:
    """The server's environment: Jupyter, IPython and Matplotlib folders of its own under
    ``home``, this venv's Python first on PATH, then ``extra``."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("JUPYTER", "JPY_", "IPYTHON"))}
    for sub in ("config", "data", "runtime", "ipython", "mpl"):
        (home / sub).mkdir(parents=True, exist_ok=True)
    env.update(
        JUPYTER_CONFIG_DIR=str(home / "config"),
        JUPYTER_DATA_DIR=str(home / "data"),
        JUPYTER_RUNTIME_DIR=str(home / "runtime"),
        JUPYTER_PLATFORM_DIRS="1",
        IPYTHONDIR=str(home / "ipython"),
        MPLCONFIGDIR=str(home / "mpl"),
        # the kernel runs this venv's python (and its editable railnb)
        PATH=os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")]),
    )
    for var in ("MPLBACKEND", "PYTHONWARNINGS"):  # the kernel behaves as it does for a user
        env.pop(var, None)
    env.update(extra or {})
    return env


def lab_settings(settings: Path) -> None:
    """JupyterLab user settings: every cell in the DOM, no news pop-ups."""

    def put(plugin: str, data: dict) -> None:
        """Write one plugin's settings file."""
        pkg, name = plugin.split(":")
        path = settings / pkg / f"{name}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data))

    # windowing would drop cells outside the viewport from the DOM and hide their errors
    put("@jupyterlab/notebook-extension:tracker", {"windowingMode": "none"})
    put("@jupyterlab/apputils-extension:notification", {"fetchNews": "false", "checkForUpdates": False})


def wait_ready(server: Server, path: str, timeout: float = SERVER_START_TIMEOUT) -> None:
    """Poll ``path`` until the server answers 200; raise with its log if it exits or times out."""
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        if server.proc.poll() is not None:
            raise RuntimeError(
                f"{server.name} exited with {server.proc.returncode} before it was ready:\n{server.log_tail()}"
            )
        req = urllib.request.Request(
            f"{server.base_url}{path}", headers={"Authorization": f"token {server.token}"}
        )
        try:
            with urllib.request.urlopen(req, timeout=5) as resp:
                if resp.status == 200:
                    return
        except (urllib.error.URLError, OSError) as exc:
            last = exc
        time.sleep(0.25)
    raise RuntimeError(f"{server.name} not ready after {timeout}s ({last}):\n{server.log_tail()}")


def stop(proc: subprocess.Popen) -> None:
    """End a server started by :func:`start`: SIGTERM, then SIGKILL to its process group
    (the server and its kernels) if it has not exited after 20 s."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            # the server is the leader of its own process group: end it and its kernels
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait(timeout=10)


@contextmanager
def serving(name, cmd, home, root, port, token, ready_path, env=None):
    """Start ``cmd`` in ``root`` (its own session, log in ``home``), wait until it is ready,
    yield it as a :class:`Server`; stopped on exit."""
    log = home / f"{name}.log"
    with open(log, "wb") as fh:
        proc = subprocess.Popen(
            cmd,
            cwd=root,
            env=isolated_env(home, env),
            stdin=subprocess.DEVNULL,
            stdout=fh,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    server = Server(name, f"http://127.0.0.1:{port}", token, root, log, proc)
    try:
        wait_ready(server, ready_path)
        yield server
    finally:
        stop(proc)


def _root_flag() -> list[str]:
    """``--allow-root`` when running as root (Jupyter refuses otherwise)."""
    return ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []


@contextmanager
def jupyterlab(root: Path, home: Path, *, extra_args=(), env=None):
    """A JupyterLab server on the notebooks in ``root``, its settings and logs in ``home``;
    stopped on exit. ``extra_args`` go on its command line, ``env`` into its environment."""
    settings, workspaces = home / "settings", home / "workspaces"
    lab_settings(settings)
    workspaces.mkdir(exist_ok=True)
    port, token = free_port(), secrets.token_hex(24)
    cmd = [
        sys.executable, "-m", "jupyterlab",
        "--no-browser",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}",
        f"--LabApp.user_settings_dir={settings}",
        f"--LabApp.workspaces_dir={workspaces}",
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        "--ServerApp.terminals_enabled=False",
        *_root_flag(),
        *extra_args,
    ]  # fmt: skip
    with serving("jupyterlab", cmd, home, root, port, token, "/api/status", env) as server:
        yield server


@contextmanager
def jupyterlab_as_in_readme(root: Path, home: Path, notebook: str = "notebooks/00_map.ipynb"):
    """JupyterLab as README's command starts it, ``jupyter lab notebooks/00_map.ipynb`` in
    ``root`` (a copy of the repository's root): no settings of its own, only what the
    environment holds (railnb's defaults among them, jupyter-config/), and the folders of
    :func:`isolated_env`, so that a developer's own settings do not leak in. Only what a
    server needs to be driven is added: no browser, 127.0.0.1, a free port and a token."""
    port, token = free_port(), secrets.token_hex(24)
    cmd = [
        sys.executable, "-m", "jupyterlab", notebook,
        "--no-browser",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
        *_root_flag(),
    ]  # fmt: skip
    with serving("jupyterlab-as-in-readme", cmd, home, root, port, token, "/api/status") as server:
        yield server


@contextmanager
def voila(root: Path, home: Path, *, env=None):
    """A Voilà server in tree mode on the notebooks in ``root``, its logs in ``home``;
    stopped on exit."""
    port, token = free_port(), secrets.token_hex(24)
    cmd = [
        sys.executable, "-m", "voila", str(root),
        "--no-browser",
        "--Voila.ip=127.0.0.1",
        f"--Voila.port={port}",
        "--Voila.port_retries=0",
        f"--Voila.token={token}",
        "--VoilaConfiguration.show_tracebacks=True",
    ]  # fmt: skip
    with serving("voila", cmd, home, root, port, token, "/voila/api/contents", env) as server:
        yield server


# --------------------------------------------------------------------------------------------
# A notebook in JupyterLab, as a person uses it
# --------------------------------------------------------------------------------------------

# The notebook's kernel is connected and idle: the toolbar names a kernel, the status bar says
# "<kernel> | Idle" (the execution indicator alone already says idle before a kernel exists).
_KERNEL_IDLE_JS = r"""
() => {
  const ind = document.querySelector(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook-ExecutionIndicator");
  const name = document.querySelector(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Toolbar-kernelName");
  const status = [...document.querySelectorAll(".jp-StatusBar-Item")].some(
    (e) => /\|\s*Idle\s*$/.test(e.textContent || ""));
  return !!ind && ind.dataset.status === "idle" && !!name
    && (name.getAttribute("aria-label") || name.textContent || "").trim() !== "No Kernel" && status;
}
"""

# Blank every input prompt, so that a prompt with a number afterwards was set by this run
# (a notebook stored with outputs already shows numbers).
_BLANK_PROMPTS_JS = r"""
() => { for (const p of document.querySelectorAll(".jp-Notebook .jp-CodeCell .jp-InputPrompt")) p.textContent = ""; }
"""

# Run All has finished: kernel idle, no "[*]", and every non-empty code cell shows "[n]" (or an
# error stopped the run, after which JupyterLab leaves the remaining prompts empty).
_RUN_DONE_JS = r"""
(hasError) => {
  const ind = document.querySelector(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook-ExecutionIndicator");
  if (!ind || ind.dataset.status !== "idle") return false;
  let pending = 0;
  for (const cell of document.querySelectorAll(".jp-Notebook .jp-CodeCell")) {
    const prompt = cell.querySelector(".jp-InputPrompt");
    const text = prompt ? prompt.textContent : "";
    if (text.includes("*")) return false;
    const source = (cell.querySelector(".cm-content") || {}).textContent || "";
    if (source.trim() && !/\[\d+\]/.test(text)) pending += 1;
  }
  if (pending === 0) return true;
  return !!document.querySelector(
    ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr'], " +
    ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.error']");
}
"""


# A code cell that builds a dashboard or a slider: the browser must then show a slider.
_WIDGET_SOURCE = re.compile(r"Dashboard\(|Slider\(|\binteract(ive)?\(")


def notebook_code(path: Path) -> str:
    """The source of every code cell of the notebook at ``path``, joined."""
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    return "\n".join(
        "".join(c["source"]) if isinstance(c["source"], list) else c["source"]
        for c in nb.get("cells", [])
        if c.get("cell_type") == "code"
    )


def builds_widgets(path: Path) -> bool:
    """Whether the notebook at ``path`` builds a dashboard or a slider (read from its code)."""
    return bool(_WIDGET_SOURCE.search(notebook_code(path)))


def open_notebook(page, server: Server, name: str) -> None:
    """Open ``name`` in JupyterLab, wait for its kernel to be idle, fold the file browser away
    (a click on its open tab, as one does to give a dashboard room)."""
    page.goto(server.url(f"/lab/tree/{name}", reset=""), wait_until="domcontentloaded")
    _ready(page)


def _ready(page) -> None:
    """The notebook just opened is shown, its kernel idle; the file browser folded away."""
    page.wait_for_selector(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook", timeout=KERNEL_TIMEOUT)
    page.wait_for_function(_KERNEL_IDLE_JS, timeout=KERNEL_TIMEOUT, polling=200)
    show_file_browser(page, False)


def open_lab(page, server: Server) -> None:
    """Open JupyterLab itself (no document), its layout reset; wait until its menus are there."""
    page.goto(server.url("/lab", reset=""), wait_until="domcontentloaded")
    _menu_bar_item(page, "File").wait_for(timeout=KERNEL_TIMEOUT)


def _menu_bar_item(page, menu: str):
    return page.locator(".lm-MenuBar-item", has=page.locator(".lm-MenuBar-itemLabel", has_text=menu)).first


def _menu(page, menu: str, item: str) -> None:
    """Click ``menu`` ▸ ``item`` in the menu bar, as a person would."""
    _menu_bar_item(page, menu).click()
    page.locator(".lm-Menu .lm-Menu-item", has=page.locator(f".lm-Menu-itemLabel:text-is('{item}')")).first.click()


def open_from_path(page, name: str) -> None:
    """In an open JupyterLab, File ▸ Open from Path… ``name``; wait for its kernel to be idle
    and fold the file browser away, as :func:`open_notebook` leaves it."""
    _menu(page, "File", "Open from Path…")
    dialog = page.locator(".jp-Dialog").first
    dialog.locator("input").first.fill(name)
    dialog.locator(".jp-Dialog-footer .jp-mod-accept").first.click()
    _ready(page)


def close_notebook(page) -> None:
    """File ▸ Close and Shut Down Notebook, each question it asks accepted (save, shut down);
    wait until no notebook is open."""
    _menu(page, "File", "Close and Shut Down Notebook…")
    deadline = time.monotonic() + 60
    while page.locator(".jp-NotebookPanel").count() and time.monotonic() < deadline:
        accept = page.locator(".jp-Dialog .jp-Dialog-footer .jp-mod-accept")
        if accept.count():
            accept.first.click()
        page.wait_for_timeout(100)
    if page.locator(".jp-NotebookPanel").count():
        raise TimeoutError("a notebook is still open 60 s after Close and Shut Down Notebook")


def show_file_browser(page, shown: bool) -> None:
    """Open or fold JupyterLab's file browser (the left side bar), by a click on its tab."""
    tab = page.locator(".jp-SideBar.jp-mod-left .lm-TabBar-tab[data-id='filebrowser']").first
    if ("lm-mod-current" in (tab.get_attribute("class") or "").split()) != shown:
        tab.click()
        page.wait_for_function(
            "shown => !!document.querySelector('#filebrowser:not(.lm-mod-hidden)') === shown",
            arg=shown, timeout=10_000)


def run_all_cells(page) -> None:
    """Run ▸ Run All Cells, through the menu bar, as a person would; wait until it is done."""
    page.evaluate(_BLANK_PROMPTS_JS)
    _menu(page, "Run", "Run All Cells")
    page.wait_for_function(_RUN_DONE_JS, timeout=RUN_TIMEOUT, polling=250)
    dialog = page.locator(".jp-Dialog")
    assert dialog.count() == 0, "a dialog is open after Run All Cells: " + dialog.first.inner_text()
