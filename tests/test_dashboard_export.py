"""The export row under a dashboard: a click sends the file to the browser; the server is
written only below the notebook's folder, when asked; everything echoed is escaped."""

import html

import matplotlib.pyplot as plt
import pytest

from railnb import export
from railnb.dashboards._export import KINDS, export_row


@pytest.fixture
def row(tmp_path, monkeypatch, tiny_dashboard):
    """The row of a tiny dashboard whose notebook folder is ``tmp_path / "notebook"``; what it
    sends to the browser is recorded in ``row.sent``."""
    base = tmp_path / "notebook"
    base.mkdir()
    monkeypatch.chdir(base)
    d = tiny_dashboard().set(a=1.7)
    r = export_row(d)
    sent = []
    monkeypatch.setattr(r.download, "send_file", lambda name, data, mime: sent.append((name, data, mime)))
    r.sent, r.base, r.dashboard = sent, base, d
    yield r
    plt.close(d.fig)


def _files(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*"))


def test_the_row_is_in_the_dashboards_widget(tiny_dashboard):
    d = tiny_dashboard()
    r = d.widget.children[-1]
    assert [b.description for b in r.buttons] == ["CSV", "PNG", "SVG"] == [k.upper() for k in KINDS]
    assert r.download in r.children  # displayed, so that its browser side exists
    plt.close(d.fig)


def test_a_click_sends_the_file_to_the_browser_and_writes_nothing(row, tmp_path):
    for button in row.buttons:
        button.click()
    assert [(name, mime) for name, _, mime in row.sent] == [
        ("tiny.csv", "text/csv"), ("tiny.png", "image/png"), ("tiny.svg", "image/svg+xml")]
    name, data, _ = row.sent[0]
    assert data == export.csv_bytes(row.dashboard.export_table())
    assert data.decode().splitlines()[:3] == ["x,y", "m,m", "0.0,0.0"]
    assert row.sent[1][1][:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in row.sent[2][1][:400]
    assert "sent to your browser" in row.status.value and "saved" not in row.status.value
    assert _files(tmp_path) == ["notebook"]  # nothing written on the server


def test_the_folder_box_is_used_only_when_saving_is_ticked(row):
    assert row.save.value is False and row.folder.disabled
    row.save.value = True
    assert not row.folder.disabled
    row.save.value = False
    assert row.folder.disabled


def test_saving_writes_below_the_notebooks_folder(row):
    row.save.value = True
    row.folder.value = "exports/today"
    row.buttons[0].click()
    assert _files(row.base) == ["exports", "exports/today", "exports/today/tiny.csv"]
    assert (row.base / "exports/today/tiny.csv").read_bytes() == row.sent[0][1]
    assert "saved on the server as exports/today/tiny.csv" in row.status.value


@pytest.mark.parametrize("folder", ["/tmp/railnb-absolute", "../outside", "a/../../outside", "link/sub"])
def test_saving_elsewhere_is_refused_and_nothing_is_written(row, tmp_path, folder):
    (tmp_path / "elsewhere").mkdir()
    (row.base / "link").symlink_to(tmp_path / "elsewhere", target_is_directory=True)
    row.save.value = True
    row.folder.value = folder
    row.buttons[0].click()
    assert html.escape("relative path below the notebook's folder") in row.status.value
    assert row.sent == []  # an export that fails sends nothing either
    assert _files(tmp_path / "elsewhere") == []
    assert not (tmp_path / "outside").exists() and not (tmp_path / "railnb-absolute").exists()
    assert _files(row.base) == ["link"]


def test_what_the_row_echoes_is_escaped(row):
    row.save.value = True
    row.folder.value = "<img src=x onerror=alert(1)>/../.."
    row.buttons[0].click()
    assert "<img" not in row.status.value
    assert "&lt;img src=x onerror=alert(1)&gt;" in row.status.value
    row.folder.value = "<b>bold</b> & co"  # a legal folder name, shown escaped
    row.buttons[0].click()
    assert "<b>" not in row.status.value and "&lt;b&gt;bold&lt;/b&gt; &amp; co" in row.status.value
    assert (row.base / "<b>bold</b> & co" / "tiny.csv").is_file()
