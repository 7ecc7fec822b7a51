"""Results out of railnb: tables as CSV with their units, figures as PNG or SVG.

A *table* is a dict ``{name: (unit, values)}`` of 1-D columns — the form that
:func:`railnb.shock_spectrum.residual_versus_table_1` and every dashboard's
``export_table()`` return. :func:`write_csv` writes it as

.. code-block:: text

    speed,wavelength,dQ_over_Q
    km/h,m,-
    50.0,1.0,0.012...
    ...

(first row the names, second the units, then the data; columns of different
lengths are padded with empty cells), and :func:`read_csv` reads it back into the
same dict, units included. Floats are written with ``repr``, so a round trip is
exact.

:func:`save_figure` saves a Matplotlib figure; :func:`export_dashboard` does all
three for a dashboard. :func:`csv_bytes`, :func:`figure_bytes` and :func:`dashboard_file`
make the same files in memory, for a download (the export buttons under a dashboard hand
them to the browser); :func:`folder_below` is the rule for a folder typed by someone who
may sit at another machine: relative, below the notebook's folder, and staying there.
"""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path, PurePath

import numpy as np

from ._validation import real_array

__all__ = [
    "write_csv",
    "read_csv",
    "csv_bytes",
    "grid_table",
    "save_figure",
    "figure_bytes",
    "dashboard_file",
    "export_dashboard",
    "folder_below",
    "MIME_TYPES",
]

FIGURE_FORMATS = ("png", "svg")
#: The media type of each kind of file, as a browser is told it.
MIME_TYPES = {"csv": "text/csv", "png": "image/png", "svg": "image/svg+xml"}


def _columns(table):
    if not isinstance(table, dict) or not table:
        raise ValueError(
            "table must be a non-empty dict {name: (unit, values)}; "
            f"got {type(table).__name__} {table!r:.80}"
        )
    out = {}
    for name, item in table.items():
        if not isinstance(name, str) or not name.strip():
            raise ValueError(f"table column names must be non-empty strings; got {name!r}")
        try:
            unit, values = item
        except (TypeError, ValueError):
            raise ValueError(
                f"table[{name!r}] must be a pair (unit, values), e.g. ('km/h', speeds); "
                f"got {type(item).__name__}"
            ) from None
        if not isinstance(unit, str):
            raise ValueError(f"table[{name!r}] unit must be a string such as 'm' or '-'; got {unit!r}")
        arr = real_array(name, values)
        if arr.ndim > 1:
            raise ValueError(
                f"table[{name!r}] values must be 1-D; got shape {arr.shape}. "
                "Flatten a map into columns with railnb.export.grid_table."
            )
        out[name] = (unit, np.atleast_1d(arr))
    return out


def write_csv(path, table):
    """Write a table as CSV: a row of names, a row of units, then the data.

    Parameters
    ----------
    path : str or path-like
        The file to write (parent folders are created). [-]
    table : dict
        ``{name: (unit, values)}`` with 1-D numeric ``values``; columns may differ
        in length (shorter ones are padded with empty cells). [-]

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "speeds.csv"
    >>> _ = write_csv(path, {"speed": ("km/h", [100.0, 300.0]), "n": ("-", [2.5])})
    >>> print(path.read_text())
    speed,n
    km/h,-
    100.0,2.5
    300.0,
    <BLANKLINE>
    >>> read_csv(path)["speed"]
    ('km/h', array([100., 300.]))
    """
    columns = _columns(table)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as f:
        _write_rows(f, columns)
    return path


def _write_rows(f, columns):
    rows = max(len(v) for _, v in columns.values())
    writer = csv.writer(f, lineterminator="\n")
    writer.writerow(list(columns))
    writer.writerow([unit for unit, _ in columns.values()])
    cells = [[repr(float(x)) for x in v] + [""] * (rows - len(v)) for _, v in columns.values()]
    writer.writerows(zip(*cells))


def csv_bytes(table) -> bytes:
    """The CSV that :func:`write_csv` writes, as UTF-8 bytes in memory (for a download).

    Parameters
    ----------
    table : dict
        ``{name: (unit, values)}``, as for :func:`write_csv`. [-]

    Returns
    -------
    bytes
        The file's content.

    Examples
    --------
    >>> csv_bytes({"speed": ("km/h", [100.0, 300.0])}).decode().splitlines()
    ['speed', 'km/h', '100.0', '300.0']
    """
    f = io.StringIO(newline="")
    _write_rows(f, _columns(table))
    return f.getvalue().encode("utf-8")


def read_csv(path):
    """Read a CSV written by :func:`write_csv` back into ``{name: (unit, array)}``.

    Parameters
    ----------
    path : str or path-like
        The file. [-]

    Returns
    -------
    dict
        ``{name: (unit, ndarray)}``; a column's trailing empty cells are dropped.

    Raises
    ------
    ValueError
        If the file lacks the names and units rows, or a cell is not a number.
    """
    path = Path(path)
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2 or len(rows[0]) != len(rows[1]):
        raise ValueError(
            f"{path} must start with a row of names and a row of units of the same length "
            "(as railnb.export.write_csv writes it)."
        )
    names, units = rows[0], rows[1]
    out = {}
    for j, (name, unit) in enumerate(zip(names, units)):
        cells = [row[j] if j < len(row) else "" for row in rows[2:]]
        while cells and cells[-1] == "":
            cells.pop()
        try:
            out[name] = (unit, np.array([float(c) for c in cells], dtype=float))
        except ValueError:
            raise ValueError(f"{path}: column {name!r} holds a cell that is not a number") from None
    return out


def grid_table(x_name, x_unit, x, y_name, y_unit, y, z_name, z_unit, z):
    """Flatten a map z(x, y) into three columns (long format) for :func:`write_csv`.

    Parameters
    ----------
    x, y : array_like
        1-D axes, z has shape (len(y), len(x)) as :func:`matplotlib.pyplot.imshow`
        draws it. [as ``x_unit``, ``y_unit``]
    z : array_like
        The map. [as ``z_unit``]
    x_name, y_name, z_name, x_unit, y_unit, z_unit : str
        Column names and units.

    Returns
    -------
    dict
        ``{x_name: (x_unit, X), y_name: (y_unit, Y), z_name: (z_unit, Z)}``, one row per cell.

    Examples
    --------
    >>> t = grid_table("V", "km/h", [1, 2, 3], "L", "m", [10, 20], "r", "-", np.zeros((2, 3)))
    >>> t["V"][1], t["L"][1]
    (array([1., 2., 3., 1., 2., 3.]), array([10., 10., 10., 20., 20., 20.]))
    """
    x, y, z = real_array(x_name, x), real_array(y_name, y), real_array(z_name, z)
    if z.shape != (y.size, x.size):
        raise ValueError(
            f"{z_name} must have shape (len({y_name}), len({x_name})) = {(y.size, x.size)}; "
            f"got {z.shape}"
        )
    X, Y = np.meshgrid(x, y)
    return {x_name: (x_unit, X.ravel()), y_name: (y_unit, Y.ravel()), z_name: (z_unit, z.ravel())}


def _figure_kind(kind):
    kind = str(kind).lower().lstrip(".")
    if kind not in FIGURE_FORMATS:
        raise ValueError(f"a figure is saved as 'png' or 'svg'; got {kind!r}")
    return kind


def figure_bytes(fig, kind, dpi=150) -> bytes:
    """A Matplotlib figure as PNG or SVG bytes in memory, as :func:`save_figure` saves it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    kind : {"png", "svg"}
        The format. [-]
    dpi : float, optional
        Resolution of a PNG. [dots/inch]

    Returns
    -------
    bytes
        The file's content.
    """
    buffer = io.BytesIO()
    fig.savefig(buffer, format=_figure_kind(kind), dpi=dpi, bbox_inches="tight")
    return buffer.getvalue()


def save_figure(fig, path, dpi=150):
    """Save a Matplotlib figure as PNG or SVG, chosen by the file's extension.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or path-like
        Ends in ``.png`` or ``.svg``; parent folders are created. [-]
    dpi : float, optional
        Resolution of a PNG. [dots/inch]

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path)
    kind = path.suffix.lower().lstrip(".")
    if kind not in FIGURE_FORMATS:
        raise ValueError(f"path must end in .png or .svg; got {str(path)!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(figure_bytes(fig, kind, dpi))
    return path


def _stem(dashboard):
    return getattr(dashboard, "export_name", "") or type(dashboard).__name__.lower()


def _check_kinds(kinds):
    unknown = set(kinds) - set(MIME_TYPES)
    if unknown:
        raise ValueError(f"kinds must be among 'csv', 'png', 'svg'; got {sorted(unknown)}")


def dashboard_file(dashboard, kind):
    """One export of a dashboard, in memory: its plotted data (CSV) or its figure (PNG, SVG).

    Parameters
    ----------
    dashboard : railnb.dashboards._base.Dashboard
        A dashboard; its ``export_table()`` gives the CSV's columns.
    kind : {"csv", "png", "svg"}
        What to make. [-]

    Returns
    -------
    name : str
        The file's name, after the dashboard's class (``passagedashboard.csv`` …).
    data : bytes
        The file's content.
    mime : str
        Its media type (:data:`MIME_TYPES`).
    """
    _check_kinds([kind])
    if kind == "csv":
        data = csv_bytes(dashboard.export_table())
    else:
        data = figure_bytes(dashboard.fig, kind)
    return f"{_stem(dashboard)}.{kind}", data, MIME_TYPES[kind]


def folder_below(folder, base):
    """The folder that ``folder`` names below ``base``, refused if it could lead elsewhere.

    For a folder typed into a dashboard, possibly by someone at another machine (Voilà):
    it must be a relative path without ``..``, and once every link in it is followed it
    must still lie below ``base`` (the notebook's folder). ``""`` or ``"."`` is ``base``
    itself. Nothing is created.

    Parameters
    ----------
    folder : str or path-like
        The folder as typed. [-]
    base : str or path-like
        The folder it must stay below; it must exist. [-]

    Returns
    -------
    pathlib.Path
        ``base / folder``, links followed (absolute).

    Raises
    ------
    ValueError
        If ``folder`` is absolute, holds ``..`` or a NUL, or leads out of ``base``
        through a link; the message says which.

    Examples
    --------
    >>> import tempfile
    >>> base = Path(tempfile.mkdtemp())
    >>> folder_below("exports/today", base) == base.resolve() / "exports" / "today"
    True
    >>> folder_below("../elsewhere", base)
    Traceback (most recent call last):
    ...
    ValueError: folder must be a relative path below the notebook's folder, without '..'; got '../elsewhere'
    """
    text = os.fspath(folder)
    rule = "folder must be a relative path below the notebook's folder"
    if "\0" in text:
        raise ValueError(f"{rule}; got {text!r}, which holds a NUL character")
    pure = PurePath(text)
    if pure.anchor or text.startswith(("/", "\\")):
        raise ValueError(f"{rule}, not an absolute path; got {text!r}")
    if ".." in pure.parts or ".." in text.replace("\\", "/").split("/"):
        raise ValueError(f"{rule}, without '..'; got {text!r}")
    root = Path(base).resolve(strict=True)
    target = (root / pure).resolve()
    if target != root and root not in target.parents:
        raise ValueError(f"{rule}; got {text!r}, which a link leads out of it")
    return target


def export_dashboard(dashboard, folder, kinds=("csv", "png", "svg")):
    """Write a dashboard's plotted data (CSV) and figure (PNG, SVG) into a folder.

    Parameters
    ----------
    dashboard : railnb.dashboards._base.Dashboard
        A dashboard; its ``export_table()`` gives the CSV's columns.
    folder : str or path-like
        Where to write; created if missing. [-]
    kinds : sequence of {"csv", "png", "svg"}
        What to write.

    Returns
    -------
    list of pathlib.Path
        The files written, named after the dashboard's class (``passagedashboard.csv`` …).
    """
    _check_kinds(kinds)
    folder = Path(folder)
    written = []
    for kind in kinds:
        name, data, _ = dashboard_file(dashboard, kind)
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / name
        path.write_bytes(data)
        written.append(path)
    return written
