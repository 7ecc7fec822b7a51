"""railnb.recording.records: a recording car's file read into railnb's conventions.

Every awkward export shape of issue 25 is a small file written here, in that shape.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railnb import _bandpass
from railnb.recording import LEVEL_UNITS, Measurement, Recording, measurement, read_csv

STEP = 0.25


def profile(n=400, step=STEP, start=1000.0):
    """A chainage and two rails' levels in mm with three decimals, as a file would hold them."""
    x = start + np.arange(n) * step
    left = np.round(3.0 * np.sin(2 * np.pi * x / 17.0), 3)
    right = np.round(-2.0 * np.cos(2 * np.pi * x / 11.0), 3)
    return x, left, right


def write(path, header, rows, sep=",", decimal=".", encoding="utf-8", preamble=(), units=None):
    lines = list(preamble) + [sep.join(header)]
    if units is not None:
        lines.append(sep.join(units))
    for row in rows:
        cells = [("" if v is None else (f"{v:.6f}".rstrip("0").rstrip(".") if isinstance(v, float) else str(v)))
                 for v in row]
        if decimal == ",":
            cells = [c.replace(".", ",") for c in cells]
        lines.append(sep.join(cells))
    path.write_bytes(("\n".join(lines) + "\n").encode(encoding))
    return path


# -- from arrays -----------------------------------------------------------------------------------


def test_from_arrays_holds_the_signal_read_only_and_in_metres():
    x, left, right = profile()
    rec = Recording.from_arrays(x, left * 1e-3, right * 1e-3)
    assert rec.step == STEP and rec.rails == ("left", "right") and len(rec) == 400
    assert rec.segments == ((0, 400),) and rec.notes == () and rec.source == "arrays"
    assert rec.measured == Measurement("raw", "raw") and rec.length == pytest.approx(399 * STEP)
    np.testing.assert_array_equal(rec.left, left * 1e-3)
    with pytest.raises(ValueError, match="read-only"):
        rec.left[0] = 1.0
    with pytest.raises(AttributeError, match="read-only"):
        rec.step = 1.0
    assert "400 samples at 0.25 m" in repr(rec)
    frame = rec.to_frame()
    assert list(frame.columns) == ["chainage", "left", "right"] and frame.attrs["units"]["left"] == "m"


def test_one_rail_and_its_level():
    x, left, _ = profile()
    rec = Recording.from_arrays(x, right=left)
    assert rec.rails == ("right",) and rec.left is None
    np.testing.assert_array_equal(rec.level("right"), left)
    with pytest.raises(ValueError, match=r"rail must be one of the rails recorded, \('right',\); got 'left'"):
        rec.level("left")
    with pytest.raises(ValueError, match="needs a rail"):
        Recording.from_arrays(x)
    with pytest.raises(ValueError, match=r"right must have chainage's shape \(400,\); got \(3,\)"):
        Recording.from_arrays(x, left, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"left \[m\] must be finite .* got inf \(element 5\)"):
        Recording.from_arrays(x, np.where(np.arange(400) == 5, np.inf, 0.0))


def test_nan_is_a_gap_and_splits_the_signal():
    x, left, right = profile()
    left = left.copy()
    left[100:104] = np.nan
    rec = Recording.from_arrays(x, left, right)
    assert rec.segments == ((0, 100), (100, 396))
    assert len(rec) == 396 and not np.isnan(rec.left).any()
    assert any("4 rows with an empty left level" in n and "element 100" in n for n in rec.notes)


def test_decreasing_chainage_is_reversed_and_said():
    x, left, right = profile()
    rec = Recording.from_arrays(x[::-1], left[::-1], right[::-1])
    np.testing.assert_array_equal(rec.chainage, x)
    np.testing.assert_array_equal(rec.left, left)
    np.testing.assert_array_equal(rec.right, right)
    assert any("chainage decreasing in the file" in n and "reversed" in n for n in rec.notes)


def test_a_gap_of_missing_samples_is_a_whole_number_of_steps():
    x, left, right = profile()
    keep = np.ones(400, dtype=bool)
    keep[200:237] = False  # 37 samples missing: the chainage jumps by 38 steps, on the grid
    rec = Recording.from_arrays(x[keep] + np.where(np.arange(keep.sum()) >= 200, 0.004 * STEP, 0.0),
                                left[keep], right[keep])
    assert rec.segments == ((0, 200), (200, 363))
    assert any("1 gap of missing samples (37 samples, 9.25 m)" in n for n in rec.notes)


def test_a_rounded_grid_keeps_its_step_across_a_long_gap():
    # Network Rail's 0.21 yd grid (0.192024 m) written to the millimetre, 5000 samples missing
    i = np.concatenate([np.arange(500), np.arange(5500, 6000)])
    x = np.round(i * 0.192024, 3)
    rec = Recording.from_arrays(x, left=np.zeros(x.size))
    assert rec.step == pytest.approx(0.192024, rel=1e-5)
    assert rec.segments == ((0, 500), (500, 1000))


@pytest.mark.parametrize("change, message", [
    (lambda x: np.where(np.arange(x.size) >= 150, x + 0.02 * STEP, x),
     r"got a step of 0\.255 m \(\+2 % of h\) between element 149 and element 150"),
    (lambda x: np.where(np.arange(x.size) >= 150, x - STEP, x),
     r"got repeated chainage 1037\.25 m between element 149 and element 150"),
    (lambda x: np.where(np.arange(x.size) >= 150, x + 10.1, x),
     r"got a jump of 10\.35 m = 41\.4 steps, not a whole number"),
    (lambda x: np.where(np.arange(x.size) >= 150, x - 5.0, x), r"got chainage going back by 4\.75 m"),
])
def test_steps_off_the_grid_are_refused_with_the_rows(change, message):
    x, left, _ = profile()
    with pytest.raises(ValueError, match=message) as err:
        Recording.from_arrays(change(x), left)
    text = str(err.value)
    assert "chainage column 'chainage'" in text and "[0.2475, 0.2525] m" in text and "Resample" in text


# -- what was measured -------------------------------------------------------------------------------


def test_measurement_names_what_the_recording_system_gives():
    assert measurement("raw").kind == "raw"
    d1 = measurement("D1")
    assert (d1.kind, d1.band, d1.reading) == ("band", (3.0, 25.0), _bandpass.Reading())
    causal = measurement(("D2", _bandpass.Reading(2, "-3 dB", "causal")))
    assert causal.band == (25.0, 70.0) and causal.reading.phase == "causal" and "causal" in causal.label
    chord = measurement(("chord", 18.8976))
    assert chord.chord == 18.8976 and measurement(chord) is chord
    for bad in ("D3", ("chord",), ("D1", (4, "-6 dB", "zero", 1)), 3.0, ("band", 1.0)):
        with pytest.raises(ValueError):
            measurement(bad)
    with pytest.raises(ValueError, match=r"chord length L \[m\] must be a finite number in \(0, inf\); got -1"):
        measurement(("chord", -1.0))
    with pytest.raises(ValueError, match=r'measured must be "raw".*got \(\'chord\', \'62 ft\'\)'):
        measurement(("chord", "62 ft"))


# -- files ------------------------------------------------------------------------------------------


def test_a_units_row_under_the_header_is_skipped_and_flags_are_not_read(tmp_path):
    x, left, right = profile()
    rows = [(xi, li, "OK" if i % 7 else "CURVE", ri, i) for i, (xi, li, ri) in enumerate(zip(x, left, right))]
    path = write(tmp_path / "units.csv", ["Chainage", "Left", "Flags", "Right", "Event"], rows,
                 units=["m", "mm", "-", "mm", "-"])
    rec = read_csv(path, chainage="Chainage", left="Left", right="Right")
    np.testing.assert_allclose(rec.chainage, x)
    np.testing.assert_allclose(rec.left, left * 1e-3)
    np.testing.assert_allclose(rec.right, right * 1e-3)
    assert rec.notes == (("separator ',', decimal '.'; 1 units row under the header skipped (line 2); "
                          "columns not read: Flags, Event"),)
    assert rec.source == str(path)


@pytest.mark.parametrize("sep", [";", "\t"])
def test_semicolons_or_tabs_with_decimal_commas(tmp_path, sep):
    x, left, right = profile()
    path = write(tmp_path / "comma.txt", ["km", "left level", "right level"], zip(x, left, right), sep=sep,
                 decimal=",")
    rec = read_csv(path, chainage="km", left="left level", right="right level")
    np.testing.assert_allclose(rec.left, left * 1e-3)
    np.testing.assert_allclose(rec.chainage, x)
    assert f"separator {sep!r}, decimal ','" in rec.notes[0]


def test_a_chinese_export_in_gbk_with_km_and_metres_decreasing(tmp_path):
    # 里程 (km) and Meters in two columns, flags and events, 左/右高程 (left/right level) in mm, the run
    # against the kilometres: the chainage decreases along the file
    x, left, right = profile(start=12_950.0)
    rows = [(int(xi // 1000), round(xi % 1000, 2), "0", "" if i % 50 else "桥", li, ri)
            for i, (xi, li, ri) in enumerate(zip(x, left, right))][::-1]
    path = write(tmp_path / "gbk.csv", ["里程", "Meters", "Flags", "Event", "左高程(mm)", "右高程(mm)"], rows,
                 encoding="gbk")
    with pytest.raises(ValueError, match="the file is not utf-8.*encoding='gbk'"):
        read_csv(path, chainage=("里程", "Meters"), left="左高程(mm)", right="右高程(mm)")
    rec = read_csv(path, chainage=("里程", "Meters"), left="左高程(mm)", right="右高程(mm)", encoding="gbk")
    np.testing.assert_allclose(rec.chainage, x)
    np.testing.assert_allclose(rec.left, left * 1e-3)
    np.testing.assert_allclose(rec.right, right * 1e-3)
    assert rec.segments == ((0, 400),)
    assert "columns not read: Flags, Event" in rec.notes[0]
    assert any("chainage decreasing in the file ('里程' (km) + 'Meters' (m)): reversed" in n for n in rec.notes)
    with pytest.raises(ValueError, match=r"'左高程\(mm\)' \(left level\) is in 'mm' by the file's units row "
                                         r"or its name, but level_unit is 'm': pass level_unit='mm'"):
        read_csv(path, chainage=("里程", "Meters"), left="左高程(mm)", encoding="gbk", level_unit="m")


def test_a_latin_1_header_and_lines_above_it(tmp_path):
    x, left, _ = profile()
    path = write(tmp_path / "latin.csv", ["Kilomètre", "Höhe links"], zip(x, left), sep=";", decimal=",",
                 encoding="latin-1", preamble=["Strecke 4711; Messfahrt 3", "Datum; 2026-12-01"])
    rec = read_csv(path, chainage="Kilomètre", left="Höhe links", encoding="latin-1")
    np.testing.assert_allclose(rec.left, left * 1e-3)
    assert "2 lines above the header skipped" in rec.notes[0]


def test_a_byte_order_mark_is_skipped(tmp_path):
    x, left, _ = profile()
    path = tmp_path / "bom.csv"
    write(path, ["s", "z"], zip(x, left))
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    np.testing.assert_allclose(read_csv(path, chainage="s", left="z").left, left * 1e-3)


def test_gaps_in_a_file_split_the_signal(tmp_path):
    x, left, right = profile()
    rows = [[xi, li, ri] for xi, li, ri in zip(x, left, right)]
    rows[100][0] = None  # an empty chainage
    rows[250][2] = None  # an empty right level
    rows[251][1] = None  # an empty left level
    rows = rows[:300] + [[]] + rows[300:320] + rows[330:]  # a blank line, and ten rows missing
    path = write(tmp_path / "gaps.csv", ["s", "L", "R"], rows)
    rec = read_csv(path, chainage="s", left="L", right="R")
    assert rec.segments == ((0, 100), (100, 249), (249, 297), (297, 317), (317, 387))
    notes = " | ".join(rec.notes)
    # the blank line is a row of empty cells
    assert "2 rows with an empty chainage ('s'), the first at row 101 (line 102 of the file)" in notes
    assert "1 row with an empty right level ('R'), the first at row 251 (line 252 of the file)" in notes
    assert "1 row with an empty left level ('L'), the first at row 252" in notes
    assert "1 gap of missing samples (10 samples, 2.5 m), the first from 1079.75 to 1082.5 m" in notes


def test_sign_and_units(tmp_path):
    x, left, right = profile()
    path = write(tmp_path / "up.csv", ["s", "L", "R"], zip(x, left, right))
    down = read_csv(path, chainage="s", left="L", right="R")
    up = read_csv(path, chainage="s", left="L", right="R", sign=-1)
    np.testing.assert_array_equal(up.left, -down.left)
    inches = read_csv(path, chainage="s", left="L", level_unit="in")
    np.testing.assert_allclose(inches.left, left * 0.0254)
    assert LEVEL_UNITS["ft"] == pytest.approx(0.3048)
    chord = read_csv(path, chainage="s", left="L", measured=("chord", 18.8976))
    assert chord.measured.chord == 18.8976
    for bad in (0, 2, True, "down"):
        with pytest.raises(ValueError, match=r"sign \[-\] must be \+1"):
            read_csv(path, chainage="s", left="L", sign=bad)
    with pytest.raises(ValueError, match=r"level_unit must be one of \['cm', 'ft', 'in', 'm', 'mm'\]; got 'µm'"):
        read_csv(path, chainage="s", left="L", level_unit="µm")


def test_units_rows_that_contradict_the_call(tmp_path):
    x, left, _ = profile()
    path = write(tmp_path / "in.csv", ["s", "L"], zip(x, left), units=["km", "in"])
    with pytest.raises(ValueError, match="column 'L' \\(left level\\) is in 'in'.*pass level_unit='in'"):
        read_csv(path, chainage="s", left="L")
    with pytest.raises(ValueError, match=r"chainage column 's' is in 'km'.*chainage=\('s', None\) reads a column "
                                         r"in km alone"):
        read_csv(path, chainage="s", left="L", level_unit="in")
    rec = read_csv(path, chainage=("s", None), left="L", level_unit="in")
    np.testing.assert_allclose(rec.chainage, 1000.0 * x)


def test_a_level_that_is_not_a_number_is_named_with_its_row(tmp_path):
    x, left, right = profile()
    rows = [[xi, li, ri] for xi, li, ri in zip(x, left, right)]
    rows[123][2] = "ERR"
    path = write(tmp_path / "bad.csv", ["s", "L", "R"], rows, sep=";", decimal=",", units=["m", "mm", "mm"])
    with pytest.raises(ValueError, match=r"column 'R' \(right level\) \[mm\] must hold numbers \(any finite value; "
                                         r"an empty cell is a gap\); row 124 \(line 126 of the file\) holds 'ERR'"):
        read_csv(path, chainage="s", left="L", right="R")


def test_a_repeated_chainage_in_a_file_names_its_lines(tmp_path):
    x, left, _ = profile()
    x = x.copy()
    x[51] = x[50]
    path = write(tmp_path / "twice.csv", ["s", "L"], zip(x, left))
    with pytest.raises(ValueError, match=r"chainage column 's': .* got repeated chainage 1012\.5 m between row 51 "
                                         r"\(line 52 of the file\) and row 52 \(line 53 of the file\)"):
        read_csv(path, chainage="s", left="L")


def test_columns_not_in_the_header_are_named(tmp_path):
    x, left, _ = profile()
    path = write(tmp_path / "names.csv", ["s", "L"], zip(x, left))
    with pytest.raises(ValueError, match=r"column 'left' is not in the file's header; .* names \['s', 'L'\]"):
        read_csv(path, chainage="s", left="left")
    with pytest.raises(ValueError, match="needs a level column"):
        read_csv(path, chainage="s")
    with pytest.raises(ValueError, match=r"chainage must be a column name"):
        read_csv(path, chainage=3, left="L")
    with pytest.raises(ValueError, match="encoding must be a Python codec name"):
        read_csv(path, chainage="s", left="L", encoding="no-such-codec")


@settings(max_examples=25, deadline=None)
@given(sep=st.sampled_from([",", ";", "\t", "|"]), comma=st.booleans(), units=st.booleans(),
       reverse=st.booleans(), km=st.booleans(), step=st.sampled_from([0.1, 0.25, 0.3048, 0.5]),
       n=st.integers(2, 300), sign=st.sampled_from([1, -1]))
def test_any_awkward_shape_reads_back_what_was_written(tmp_path_factory, sep, comma, units, reverse, km, step, n,
                                                       sign):
    path = tmp_path_factory.mktemp("shape") / "rec.txt"
    x, left, right = profile(n=n, step=step, start=3_450.0)
    decimal = "," if comma and sep != "," else "."
    chainage = [(int(xi // 1000), round(xi % 1000, 4)) if km else (round(xi, 4),) for xi in x]
    rows = [(*c, "flag", li * sign, ri * sign) for c, li, ri in zip(chainage, left, right)]
    header = (["km", "m"] if km else ["s"]) + ["flag", "L", "R"]
    write(path, header, rows[::-1] if reverse else rows, sep=sep, decimal=decimal,
          units=(["km", "m"] if km else ["m"]) + ["-", "mm", "mm"] if units else None)
    rec = read_csv(path, chainage=("km", "m") if km else "s", left="L", right="R", sign=sign)
    np.testing.assert_allclose(rec.chainage, x, atol=1e-6)
    np.testing.assert_allclose(rec.left, left * 1e-3, atol=1e-12)
    np.testing.assert_allclose(rec.right, right * 1e-3, atol=1e-12)
    assert rec.step == pytest.approx(step, rel=1e-6) and rec.segments == ((0, n),)
    assert f"separator {sep!r}, decimal {decimal!r}" in rec.notes[0]


def test_a_part_of_a_recording_keeps_its_segments_and_says_where_it_was_cut():
    x, left, right = profile()
    left = left.copy()
    left[100:104] = np.nan
    rec = Recording.from_arrays(x, left, right, measured="D1")
    part = rec.between(1020.0, 1050.0)  # the file's rows 80-199, rows 100-103 a gap inside
    assert part.chainage[0] == 1020.0 and part.chainage[-1] == 1049.75 and len(part) == 116
    assert part.segments == ((0, 20), (20, 116)) and part.measured == rec.measured and part.step == STEP
    assert part.notes[-1] == "cut to chainage [1020, 1050) m"
    np.testing.assert_array_equal(part.right, rec.right[80:196])
    with pytest.raises(ValueError, match="no sample of this recording"):
        rec.between(0.0, 10.0)
    with pytest.raises(ValueError, match=r"end \[m\] must be a finite number in \(1020, inf\)"):
        rec.between(1020.0, 1000.0)
