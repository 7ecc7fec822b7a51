"""The export row under a dashboard: its data and figure as downloads, and on request on the server.

The person clicking may sit at another machine (a dashboard served by Voilà), so a click
hands the file to *their* browser (:class:`._frontend.Download`); nothing is written on the
server unless they tick "also save on the server", and then only in a folder below the
notebook's (:func:`railnb.export.folder_below`). Whatever the row echoes — file names,
folders, error messages — is HTML-escaped.
"""

from __future__ import annotations

import html
from pathlib import Path

import ipywidgets as widgets

from .. import export
from ._frontend import Download

__all__ = ["export_row", "KINDS"]

#: The buttons, in order: what each exports.
KINDS = ("csv", "png", "svg")


def _size(n: int) -> str:
    return f"{n} B" if n < 1000 else f"{n / 1000:.1f} kB" if n < 1e6 else f"{n / 1e6:.1f} MB"


def export_row(dashboard, folder="exports", base=None):
    """A row of widgets: CSV / PNG / SVG buttons that download a dashboard's data and figure.

    Parameters
    ----------
    dashboard : railnb.dashboards._base.Dashboard
        What to export (:func:`railnb.export.dashboard_file`).
    folder : str, optional
        The folder offered for saving on the server, below ``base``. [-]
    base : str or path-like, optional
        The folder that saving on the server may not leave: by default the kernel's working
        folder when the row is made, which is the notebook's in JupyterLab and Voilà. [-]

    Returns
    -------
    ipywidgets.HBox
        The row, with attributes ``buttons`` (one per :data:`KINDS`), ``save`` (the
        check box, off), ``folder`` (the text box), ``status`` (the HTML line that reports
        each export or error) and ``download`` (the :class:`._frontend.Download`).
    """
    base = Path.cwd() if base is None else Path(base)
    download = Download()
    save = widgets.Checkbox(value=False, description="also save on the server, in", indent=False,
                            layout={"width": "auto"})
    where = widgets.Text(value=str(folder), disabled=True, layout={"width": "14em"},
                         tooltip="a folder below the notebook's")
    status = widgets.HTML()

    def toggle(change):
        where.disabled = not change["new"]

    save.observe(toggle, names="value")
    buttons = []
    for kind in KINDS:
        button = widgets.Button(description=kind.upper(), layout={"width": "auto"},
                                tooltip=f"download as {kind.upper()}")

        def click(_button, kind=kind):
            try:
                # A folder to save in is checked first: a refused one sends nothing either.
                target = export.folder_below(where.value, base) if save.value else None
                with dashboard.lock:  # savefig draws the figure
                    name, data, mime = export.dashboard_file(dashboard, kind)
                download.send_file(name, data, mime)
                said = f"{name} ({_size(len(data))}) sent to your browser"
                if target is not None:
                    target.mkdir(parents=True, exist_ok=True)
                    target = export.folder_below(where.value, base)  # no link made meanwhile
                    path = target / name
                    path.write_bytes(data)
                    shown = path.relative_to(Path(base).resolve()).as_posix()
                    said += f"; saved on the server as {shown}"
                status.value = html.escape(said)
            except (OSError, ValueError) as exc:
                status.value = f'<span style="color:#a00">{html.escape(str(exc))}</span>'

        button.on_click(click)
        buttons.append(button)
    row = widgets.HBox([*buttons, save, where, status, download])
    row.add_class("railnb-export")
    row.buttons, row.save, row.folder, row.status, row.download = buttons, save, where, status, download
    return row
