"""Write the synthetic recordings the notebooks read (seeded: the same files every time).

    python -m scripts.recordings          # notebooks/data/line_20km.csv and its dips (notebook 11) and
                                          # notebooks/data/growth_<date>.csv (four runs of one line, notebook 12)

What is planted in them, and how each is drawn, is :mod:`railnb.recording.shipped` (the answer
key the notebooks and tests read); this script only writes them the way a recording car's export
looks (railnb/recording/records.py reads each shape): ``;`` as the separator with decimal commas,
a row of units under the header, the chainage as km and metres in two columns, decreasing along
the file (the car ran towards the line's start), and a flags column.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from railnb.recording.shipped import (
    GROWTH_DATES,
    GROWTH_DIPS,
    LINE_DIPS,
    growth_run,
    line_20km,
)

ROOT = Path(__file__).resolve().parents[1]
LINE_FILE = ROOT / "notebooks" / "data" / "line_20km.csv"
#: The dips planted in it, one row each: the answer key a screening is checked against.
LINE_DIPS_FILE = ROOT / "notebooks" / "data" / "line_20km_dips.csv"


def growth_file(k, folder=LINE_FILE.parent):
    """Where the k-th growth run is written: ``growth_<date>.csv``."""
    return Path(folder) / f"growth_{GROWTH_DATES[k]}.csv"


def _number(values, decimals):
    """Numbers with a decimal comma, as a European export writes them."""
    return np.char.replace(np.char.mod(f"%.{decimals}f", values), ".", ",")


def write_line(path=LINE_FILE):
    """Write the 20 km line as a recording car's export (module docstring). Returns the path."""
    return _write_export(line_20km(), path)


def write_growth(folder=LINE_FILE.parent):
    """Write the four growth runs as recording cars' exports (module docstring). Returns their paths."""
    return [_write_export(growth_run(k), growth_file(k, folder)) for k in range(len(GROWTH_DATES))]


def _write_export(rec, path):
    """Write ``rec`` as the export of the module docstring: ';', decimal commas, a units row, km and m,
    decreasing chainage, a flags column. Returns the path."""
    order = np.arange(rec.chainage.size)[::-1]  # decreasing chainage
    chainage = rec.chainage[order]
    km = np.floor(chainage / 1000.0).astype(int)
    metres = chainage - 1000.0 * km
    flags = np.where(np.arange(chainage.size) % 4000 == 0, "K", "")  # a kilometre-post mark now and then
    columns = [km.astype(str), _number(metres, 2), _number(rec.left[order] * 1e3, 3),
               _number(rec.right[order] * 1e3, 3), flags]
    lines = ["km;m;left level;right level;flags", "km;m;mm;mm;-"]
    lines += [";".join(row) for row in zip(*columns)]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_line_dips(path=LINE_DIPS_FILE):
    """Write :data:`LINE_DIPS` as CSV with a row of units (railnb.export's layout). Returns the path."""
    from railnb import export

    centre, wavelength, sagitta, rails = zip(*LINE_DIPS)
    path = export.write_csv(path, {"chainage": ("m", centre), "wavelength": ("m", wavelength),
                                   "sagitta": ("m", sagitta)})
    lines = path.read_text(encoding="utf-8").splitlines()  # the rail, a word: a column of its own
    lines = [f"{lines[0]},rail", f"{lines[1]},", *(f"{row},{r}" for row, r in zip(lines[2:], rails))]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.parse_args(argv)
    path = write_line()
    print(f"{path.relative_to(ROOT)}: {path.stat().st_size / 1e6:.2f} MB, {len(LINE_DIPS)} dips")
    print(f"{write_line_dips().relative_to(ROOT)}: the dips planted")
    for path in write_growth():
        print(f"{path.relative_to(ROOT)}: {path.stat().st_size / 1e6:.2f} MB, {len(GROWTH_DIPS)} dips over the runs")


if __name__ == "__main__":
    main()
