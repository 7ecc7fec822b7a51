"""railnb.export: CSV with units round-trips; figures and dashboards as files, on disk or in
memory; a typed folder stays below the notebook's."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from railnb import export, shock_spectrum


def test_csv_round_trip_keeps_names_units_and_values(tmp_path):
    table = {
        "speed": ("km/h", np.linspace(50, 400, 11)),
        "n": ("-", 1 / 3 + np.arange(11.0)),
        "dQ/Q": ("%", np.array([np.pi, -0.0, 1e-300, 1.5e300, 0.1])),  # shorter column
    }
    path = export.write_csv(tmp_path / "sub" / "t.csv", table)
    lines = path.read_text().splitlines()
    assert lines[0] == "speed,n,dQ/Q"
    assert lines[1] == "km/h,-,%"
    assert len(lines) == 2 + 11
    back = export.read_csv(path)
    assert list(back) == list(table)
    for name, (unit, values) in table.items():
        assert back[name][0] == unit
        np.testing.assert_array_equal(back[name][1], values)  # repr: exact


@settings(max_examples=30, deadline=None)
@given(
    values=hnp.arrays(float, st.integers(0, 40), elements=st.floats(allow_nan=False, allow_infinity=False)),
    unit=st.sampled_from(["m", "kN/mm", "t", "-", "km/h", "m/s²", "N, per mm"]),
)
def test_csv_round_trip_property(tmp_path_factory, values, unit):
    path = tmp_path_factory.mktemp("csv") / "x.csv"
    export.write_csv(path, {"x": (unit, values), "ref": ("-", [1.0])})
    back = export.read_csv(path)
    assert back["x"][0] == unit
    np.testing.assert_array_equal(back["x"][1], values)


def test_a_library_table_exports(tmp_path):
    table = shock_spectrum.residual_versus_table_1()
    back = export.read_csv(export.write_csv(tmp_path / "table1.csv", table))
    assert back["excess_percent"][0] == "%"
    np.testing.assert_array_equal(back["residual"][1], table["residual"][1])


def test_grid_table_is_long_format():
    z = np.arange(6.0).reshape(2, 3)
    t = export.grid_table("V", "km/h", [1, 2, 3], "L", "m", [10, 20], "r", "-", z)
    assert t["r"] == ("-", pytest.approx(np.arange(6.0)))
    assert t["V"][1][4] == 2 and t["L"][1][4] == 20 and t["r"][1][4] == z[1, 1]
    with pytest.raises(ValueError, match=r"shape \(len\(L\), len\(V\)\)"):
        export.grid_table("V", "km/h", [1, 2], "L", "m", [10, 20], "r", "-", z)


@pytest.mark.parametrize(
    "table, match",
    [
        ({}, "non-empty dict"),
        ([1, 2], "non-empty dict"),
        ({"x": [1.0, 2.0, 3.0]}, r"pair \(unit, values\)"),
        ({"x": (3, [1.0])}, "unit must be a string"),
        ({"x": ("m", np.zeros((2, 2)))}, "must be 1-D"),
        ({"": ("m", [1.0])}, "non-empty strings"),
    ],
)
def test_bad_tables_are_refused(tmp_path, table, match):
    with pytest.raises(ValueError, match=match):
        export.write_csv(tmp_path / "bad.csv", table)


def test_read_csv_refuses_a_file_without_units(tmp_path):
    path = tmp_path / "plain.csv"
    path.write_text("a,b\n1.0\n")
    with pytest.raises(ValueError, match="row of units"):
        export.read_csv(path)
    path.write_text("a\nm\nhello\n")
    with pytest.raises(ValueError, match="not a number"):
        export.read_csv(path)


def test_save_figure_png_and_svg(tmp_path):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    png = export.save_figure(fig, tmp_path / "f.png")
    svg = export.save_figure(fig, tmp_path / "f.SVG")
    plt.close(fig)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in svg.read_bytes()[:400]
    with pytest.raises(ValueError, match=r"\.png or \.svg"):
        export.save_figure(fig, tmp_path / "f.pdf")


def test_export_dashboard_writes_the_plotted_data(tmp_path, tiny_dashboard):
    d = tiny_dashboard().set(a=1.7)
    paths = export.export_dashboard(d, tmp_path)
    assert [p.name for p in paths] == ["tiny.csv", "tiny.png", "tiny.svg"]
    np.testing.assert_array_equal(export.read_csv(paths[0])["y"][1], [0.0, 1.7])
    with pytest.raises(ValueError, match="kinds"):
        export.export_dashboard(d, tmp_path, ("pdf",))


def test_dashboards_without_a_table_keep_their_layout(tiny_dashboard):
    class Plain(tiny_dashboard):
        def export_table(self):
            return {}

    d = Plain()
    assert len(d.widget.children) == 2  # message, body: no export row


def test_in_memory_files_equal_the_files_on_disk(tmp_path, tiny_dashboard):
    d = tiny_dashboard().set(a=1.3)
    csv_path, png_path, svg_path = export.export_dashboard(d, tmp_path)
    assert export.csv_bytes(d.export_table()) == csv_path.read_bytes()
    name, data, mime = export.dashboard_file(d, "csv")
    assert (name, data, mime) == ("tiny.csv", csv_path.read_bytes(), "text/csv")
    name, data, mime = export.dashboard_file(d, "png")
    assert name == "tiny.png" and mime == "image/png" and data[:8] == b"\x89PNG\r\n\x1a\n"
    assert png_path.read_bytes()[:8] == data[:8]
    name, data, mime = export.dashboard_file(d, "svg")
    assert name == "tiny.svg" and mime == "image/svg+xml" and b"<svg" in data[:400]
    with pytest.raises(ValueError, match="kinds"):
        export.dashboard_file(d, "pdf")
    with pytest.raises(ValueError, match="'png' or 'svg'"):
        export.figure_bytes(d.fig, "jpg")


@pytest.mark.parametrize("folder, expected", [
    ("exports", "exports"),
    ("exports/2026/run 1", "exports/2026/run 1"),
    ("", "."),
    (".", "."),
    ("./a/./b", "a/b"),
    ("~", "~"),  # a folder named ~ below the notebook's: no expansion
])
def test_folder_below_accepts_relative_folders(tmp_path, folder, expected):
    assert export.folder_below(folder, tmp_path) == (tmp_path / expected).resolve()
    assert list(tmp_path.iterdir()) == []  # nothing is created


@pytest.mark.parametrize("folder, match", [
    ("/tmp/elsewhere", "not an absolute path"),
    ("/", "not an absolute path"),
    ("\\\\server\\share", "not an absolute path"),
    ("..", "without '..'"),
    ("../sibling", "without '..'"),
    ("a/../../escape", "without '..'"),
    ("a/..", "without '..'"),
    ("a\\..\\..\\b", "without '..'"),
    ("bad\0name", "NUL"),
])
def test_folder_below_refuses_paths_that_could_leave(tmp_path, folder, match):
    with pytest.raises(ValueError, match=match) as info:
        export.folder_below(folder, tmp_path)
    assert "relative path below the notebook's folder" in str(info.value)
    assert repr(folder) in str(info.value)  # the value received, as typed


def test_folder_below_refuses_a_link_that_leads_out(tmp_path):
    base, outside = tmp_path / "notebooks", tmp_path / "outside"
    base.mkdir()
    outside.mkdir()
    (base / "out").symlink_to(outside, target_is_directory=True)
    (base / "in").symlink_to(base / "real", target_is_directory=True)
    (base / "real").mkdir()
    for folder in ("out", "out/deeper"):
        with pytest.raises(ValueError, match="link leads out"):
            export.folder_below(folder, base)
    assert export.folder_below("in/x", base) == (base / "real" / "x").resolve()
    with pytest.raises(FileNotFoundError):
        export.folder_below("x", tmp_path / "missing")  # the base must exist
