"""Write the synthetic recordings the notebooks read (seeded: the same files every time).

    python -m scripts.recordings          # notebooks/data/line_20km.csv and its dips (notebook 11)

The 20 km line is a raw recording of both rails at 0.5 m (FRA 213.333 asks at most 2 ft), a
random background of the German "low disturbance" spectrum (railnb.irregularity) and 24
cosine dips at known places, wavelengths, sagittas and rails (:data:`LINE_DIPS`). It is written
the way a recording car's export looks (railnb/recording/records.py reads each shape): ``;`` as
the separator with decimal commas, a row of units under the header, the chainage as km and
metres in two columns, decreasing along the file (the car ran towards the line's start), and a
flags column. No public recording comes with a licence to ship: this one is railnb's own.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from railnb.recording import synthetic

ROOT = Path(__file__).resolve().parents[1]
LINE_FILE = ROOT / "notebooks" / "data" / "line_20km.csv"
#: The dips planted in it, one row each: the answer key a screening is checked against.
LINE_DIPS_FILE = ROOT / "notebooks" / "data" / "line_20km_dips.csv"
LINE_LENGTH, LINE_STEP, LINE_SEED = 20_000.0, 0.5, 25
LINE_SPECTRUM = "German low disturbance"

#: (chainage of the centre [m], wavelength [m], sagitta [m], rail) of the 20 km line's dips.
LINE_DIPS = (
    (640.0, 12.0, 0.009, "both"), (1_450.0, 6.0, 0.011, "left"), (2_310.0, 2.2, 0.004, "right"),
    (3_120.0, 18.0, 0.016, "both"), (3_900.0, 9.0, 0.007, "right"), (4_700.0, 4.0, 0.012, "left"),
    (5_520.0, 25.0, 0.022, "both"), (6_380.0, 3.0, 0.006, "both"), (7_150.0, 14.0, 0.013, "left"),
    (7_960.0, 7.5, 0.018, "both"), (8_800.0, 1.8, 0.003, "left"), (9_630.0, 11.0, 0.010, "right"),
    (10_410.0, 20.0, 0.012, "left"), (11_260.0, 5.0, 0.015, "both"), (12_090.0, 16.0, 0.025, "both"),
    (12_940.0, 8.0, 0.008, "left"), (13_700.0, 30.0, 0.030, "both"), (14_560.0, 3.5, 0.009, "right"),
    (15_330.0, 10.0, 0.020, "left"), (16_200.0, 6.5, 0.006, "both"), (17_050.0, 22.0, 0.014, "right"),
    (17_880.0, 2.6, 0.007, "both"), (18_700.0, 13.0, 0.017, "both"), (19_480.0, 9.5, 0.011, "left"),
)


def line_20km():
    """The 20 km line as a :class:`railnb.recording.Recording` (chainage increasing)."""
    return synthetic(LINE_LENGTH, LINE_STEP, spectrum=LINE_SPECTRUM, dips=LINE_DIPS, seed=LINE_SEED)


def _number(values, decimals):
    """Numbers with a decimal comma, as a European export writes them."""
    return np.char.replace(np.char.mod(f"%.{decimals}f", values), ".", ",")


def write_line(path=LINE_FILE):
    """Write the 20 km line as a recording car's export (module docstring). Returns the path."""
    rec = line_20km()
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


if __name__ == "__main__":
    main()
