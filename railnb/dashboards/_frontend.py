"""The browser's side of a dashboard: its style sheet, the width its figure may take, downloads.

ipywidgets lays widgets out with CSS but tells the kernel nothing about the space they got,
and ipympl draws a figure at the size the kernel gives it. Two tiny front-end widgets
(`anywidget <https://anywidget.dev>`_: an ES module per widget, no build step, the same in
JupyterLab, Notebook 7 and Voilà) close that gap:

* :class:`FigureFit` sits in the figure's slot of a dashboard and reports the width, in CSS
  pixels, that the figure may use there (:attr:`FigureFit.width`); the dashboard resizes its
  figure to it (:meth:`railnb.dashboards._base.Dashboard.fit_figure`). It watches the slot with
  a ``ResizeObserver``, so the figure follows the window, JupyterLab's side bars, and where the
  flex layout puts the figure (beside the controls or below them). It also measures the widest
  control label of its dashboard and gives every label that width (the CSS variable
  ``--railnb-label``): the labels line up and none is cut, whatever their length.
* :class:`Download` hands bytes made in the kernel to the browser as a file download (a
  ``Blob`` and an ``<a download>`` clicked once), and shows a link to the last file in case
  the browser held an automatic download back.

:data:`STYLE` is the dashboards' style sheet (installed by :class:`FigureFit`): the controls
in as many columns as fit, each at least as wide as the widest label plus a usable slider; the
controls and read-out beside the figure when both fit, above it otherwise; read-out cells that
never wrap.
"""

from __future__ import annotations

import anywidget
import traitlets

__all__ = ["STYLE", "FigureFit", "Download"]

#: The dashboards' style sheet. Layout only: the classes are set by ``Dashboard.widget``.
STYLE = """
.railnb-dashboard {
  width: 100%;
  max-width: 100%;
  min-width: 0;
  box-sizing: border-box;
  /* one control: its label, a slider that can still be set, the read-out of its value */
  --railnb-control-min: calc(var(--railnb-label, 14em) + 8px + 9em + 12px
                             + var(--jp-widgets-inline-width-tiny, 72px) + 12px);
}
.railnb-dashboard .railnb-body,
.railnb-dashboard .railnb-panel {
  display: flex;
  flex-flow: row wrap;
  align-items: flex-start;
  gap: 6px 24px;
  min-width: 0;
  max-width: 100%;
}
.railnb-dashboard .railnb-body { width: 100%; }
/* the controls and the read-out: one control wide beside the figure, growing to fill, and
   never narrower than the read-out (its cells do not wrap) */
.railnb-dashboard .railnb-panel { flex: 1 1 var(--railnb-control-min); min-width: min-content; }
/* a slider's handle at the end of its track overhangs it: no scroll bar for that */
.railnb-dashboard .railnb-body,
.railnb-dashboard .railnb-panel,
.railnb-dashboard .railnb-controls { overflow: visible; }
.railnb-dashboard .railnb-controls {
  display: grid;
  grid-template-columns: repeat(auto-fill, minmax(min(100%, var(--railnb-control-min)), 1fr));
  column-gap: 16px;
  flex: 1 1 var(--railnb-control-min);
  min-width: 0;
  max-width: 100%;
}
.railnb-dashboard .railnb-controls > .widget-inline-hbox,
.railnb-dashboard .railnb-controls > .jupyter-widgets {
  width: auto;
  min-width: 0;
  max-width: 100%;
}
.railnb-dashboard .railnb-controls .widget-label {
  width: var(--railnb-label, auto) !important;
  flex: 0 0 auto;
  box-sizing: border-box;
  text-overflow: clip;
}
/* a row of toggle buttons: its label in the labels' column, the buttons wrapping beside it */
.railnb-dashboard .railnb-controls > .widget-toggle-buttons {
  display: flex;
  flex-flow: row nowrap;
  align-items: flex-start;
}
.railnb-dashboard .railnb-controls > .widget-toggle-buttons > .widget-label {
  display: block;
  text-align: right;
  margin-right: 8px;
  line-height: var(--jp-widgets-inline-height, 28px);
}
.railnb-dashboard .railnb-controls > .widget-toggle-buttons > div:not(.widget-label) {
  display: flex;
  flex-flow: row wrap;
  gap: 2px 4px;
  min-width: 0;
}
.railnb-dashboard .railnb-controls .widget-toggle-button { width: auto; padding: 0 8px; margin: 0; }
.railnb-dashboard .railnb-readout { flex: 0 0 auto; max-width: 100%; }
.railnb-dashboard .railnb-readout .widget-html-content { line-height: 1.5; }
.railnb-dashboard .railnb-readout td { white-space: nowrap; padding: 1px 1em 1px 0; }
.railnb-dashboard .railnb-message .widget-html-content { white-space: normal; }
/* the figure: beside the panel when at least its smallest width is left, below it otherwise */
.railnb-dashboard .railnb-figure {
  align-items: flex-start;
  overflow-x: auto;  /* a room narrower than the smallest figure scrolls it, never cuts it */
  overflow-y: hidden;
}
.railnb-dashboard .railnb-figure > .jupyter-matplotlib { flex: 0 0 auto; }
.railnb-dashboard .railnb-probe { width: 100%; height: 0; overflow: hidden; margin: 0; }
.railnb-dashboard .railnb-export { flex-wrap: wrap; align-items: center; gap: 4px 8px; }
.railnb-dashboard .railnb-export .widget-html-content { white-space: normal; }
"""

_FIT_ESM = r"""
// The widest label of the dashboard's controls [px], as text, plus the label's padding.
function widestLabel(root) {
  let widest = 0;
  for (const label of root.querySelectorAll(".railnb-controls .widget-label")) {
    if (!label.textContent.trim()) continue;
    const range = document.createRange();
    range.selectNodeContents(label);
    const style = getComputedStyle(label);
    const pad = parseFloat(style.paddingLeft) + parseFloat(style.paddingRight);
    widest = Math.max(widest, range.getBoundingClientRect().width + pad);
  }
  return Math.ceil(widest) + 1;
}

function render({ model, el }) {
  // The probe is as wide as the figure's slot (CSS: width 100%); it is in the page only
  // once rendered, so the slot and the dashboard are looked up when it is measured.
  el.classList.add("railnb-probe");
  let timer = null;
  const measure = () => {
    timer = null;
    const slot = el.closest(".railnb-figure") || el.parentElement;
    if (!slot || !el.isConnected) return;
    const root = el.closest(".railnb-dashboard");
    if (root) {
      const label = widestLabel(root);
      if (label > 1) root.style.setProperty("--railnb-label", label + "px");
    }
    // What the figure's frame (ipympl's margins around the canvas) takes beside the canvas.
    const frame = slot.querySelector(".jupyter-matplotlib");
    const canvas = frame && frame.querySelector(".jupyter-matplotlib-canvas-div");
    const chrome = frame && canvas ? Math.max(0, frame.offsetWidth - canvas.offsetWidth) : 0;
    const preferred = model.get("preferred");
    if (preferred > 0) slot.style.maxWidth = preferred + chrome + "px";
    const width = Math.floor(slot.clientWidth - chrome);
    if (width > 0 && width !== model.get("width")) {
      model.set("width", width);
      model.save_changes();
    }
    slot.dataset.reported = String(model.get("width"));
  };
  // What the kernel has fitted the figure to, on the slot for whoever waits for it (the tests).
  const fitted = () => {
    const slot = el.closest(".railnb-figure");
    if (slot) {
      slot.dataset.fitted = String(model.get("fitted"));
      slot.dataset.slack = String(model.get("slack"));
    }
  };
  const schedule = () => {
    if (timer === null) timer = setTimeout(measure, 100);
  };
  const observer = new ResizeObserver(schedule);
  observer.observe(el);
  if (document.fonts && document.fonts.ready) document.fonts.ready.then(schedule);
  model.on("change:preferred", schedule);
  model.on("change:fitted", fitted);
  fitted();
  return () => {
    observer.disconnect();
    model.off("change:preferred", schedule);
    model.off("change:fitted", fitted);
    if (timer !== null) clearTimeout(timer);
  };
}

export default { render };
"""


class FigureFit(anywidget.AnyWidget):
    """Reports the width a dashboard's figure may take in the browser; installs :data:`STYLE`.

    Put it in the figure's slot (a box with the class ``railnb-figure``, beside the canvas)
    inside the dashboard's box (class ``railnb-dashboard``).
    """

    _esm = _FIT_ESM
    _css = STYLE
    #: The width the canvas may take in its slot, measured by the browser; 0 before. [CSS px]
    width = traitlets.Int(0).tag(sync=True)
    #: The figure's width as designed: the slot grows no wider than this (plus ipympl's
    #: margins), the rest of the row goes to the controls. [CSS px]
    preferred = traitlets.Int(0).tag(sync=True)
    #: The last :attr:`width` the kernel has fitted the figure to. [CSS px]
    fitted = traitlets.Int(0).tag(sync=True)
    #: The figure's margin to its room (``Dashboard.SLACK``). [CSS px]
    slack = traitlets.Int(0).tag(sync=True)


_DOWNLOAD_ESM = r"""
function blobOf(msg, buffers) {
  return new Blob(buffers, { type: msg.mime || "application/octet-stream" });
}

// Once per model: click a hidden link to the file, so that the browser downloads it.
function initialize({ model }) {
  const onMessage = (msg, buffers) => {
    if (!msg || msg.type !== "download") return;
    const url = URL.createObjectURL(blobOf(msg, buffers));
    const link = document.createElement("a");
    link.href = url;
    link.download = msg.name;
    link.style.display = "none";
    document.body.appendChild(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60000);
  };
  model.on("msg:custom", onMessage);
  return () => model.off("msg:custom", onMessage);
}

// Each view: a link to the last file, should the browser have held the download back.
function render({ model, el }) {
  el.classList.add("railnb-download");
  let url = null;
  const onMessage = (msg, buffers) => {
    if (!msg || msg.type !== "download") return;
    if (url) URL.revokeObjectURL(url);
    url = URL.createObjectURL(blobOf(msg, buffers));
    const link = document.createElement("a");
    link.href = url;
    link.download = msg.name;
    link.textContent = msg.name;
    link.title = "download " + msg.name + " again";
    el.replaceChildren(link);
  };
  model.on("msg:custom", onMessage);
  return () => {
    model.off("msg:custom", onMessage);
    if (url) URL.revokeObjectURL(url);
  };
}

export default { initialize, render };
"""


class Download(anywidget.AnyWidget):
    """Sends files made in the kernel to the browser, which downloads them.

    Displayed, it shows a link to the last file sent (for a browser that asks before an
    automatic download); :meth:`send_file` works once the widget's model exists in the
    browser, displayed or not.
    """

    _esm = _DOWNLOAD_ESM

    def send_file(self, name: str, data: bytes, mime: str = "application/octet-stream") -> None:
        """Hand ``data`` to the browser as a file called ``name`` (a download)."""
        self.send({"type": "download", "name": str(name), "mime": str(mime)}, [bytes(data)])
