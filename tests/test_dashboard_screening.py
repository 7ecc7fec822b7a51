"""The screening dashboard (notebook 11): the line, its hotspots re-ranked at the line speed, one defect's verdict."""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

pytest.importorskip("pandas")

from railnb import assessment, ranking  # noqa: E402
from railnb.dashboards import screening as dash  # noqa: E402
from railnb.recording import read_csv, screen, synthetic  # noqa: E402

LINE = Path(__file__).resolve().parents[1] / "notebooks" / "data" / "line_20km.csv"
KMH = 1 / 3.6


@pytest.fixture(scope="module")
def line():
    rec = read_csv(LINE, chainage=("km", "m"), left="left level", right="right level")
    return rec, screen(rec, 160 * KMH, track_class=6)


@pytest.fixture
def board(line):
    rec, s = line
    d = dash.ScreeningDashboard(s, rec, background=False)
    yield d
    plt.close(d.fig)


def test_the_dots_are_the_defects_coloured_by_their_utilisation_at_the_line_speed(board):
    for speed in (160, 120, 200):
        board.set(speed=speed)
        j = board.ranking.judge(board.alpha, speed * KMH)
        expected = board.cmap(board.norm(np.minimum(j.utilisation, dash.UTILISATION_RANGE[1])))
        np.testing.assert_allclose(board.dots.get_facecolors()[:, :3], expected[:, :3])
        assert np.allclose(board.dots.get_offsets()[:, 0], board.table["chainage"] / 1000)
    # the tables' utilisations are the screening's own at its speed (within the tables' 1 %)
    board.set(speed=160)
    np.testing.assert_allclose(board.current.utilisation, board.table["utilisation"], rtol=0.01)


def test_the_slider_re_ranks_every_defect_without_a_fit(board):
    board.set(speed=160)
    first = board.hotspots.value
    board.set(speed=80)
    assert board.hotspots.value != first
    j = board.current
    worst = board.table.iloc[int(np.argmax(j.utilisation))]
    assert f"{worst['chainage'] / 1000:.3f}" in board.hotspots.value.split("</tr>")[1]  # the first row is the worst
    # above FRA class 6's 110 mph every dip fails on the class's speed, and the read-out says why
    board.set(speed=200)
    assert not board.current.acceptable.any()
    assert "above FRA class 6's 177 km/h" in board.readout_rows()["not acceptable at this speed"]


def test_the_chosen_defect_has_its_fit_force_and_verdict(board, line):
    rec, s = line
    label = board.table.index[3]
    board.set(defect=label, speed=160)
    row = board.table.loc[label]
    a = s.assessment(label)
    assert board.assessment.utilisation == pytest.approx(a.utilisation, rel=1e-12)
    assert a.governing.name.split(":")[0] in board.verdicts.value
    x, y = board.fitted_line.get_data()
    assert np.max(y) == pytest.approx(row["sagitta"] * 1e3, rel=1e-3)  # raw: the fitted dip itself
    assert x[0] < row["chainage"] < x[-1]
    # the passage's largest contact force is the verdict's unfiltered peak (the paper's model)
    force = board.force_line.get_data()[1].max() * 1e3
    assert force == pytest.approx(a.value("largest contact force increment") + board.ranking.wheel.outer, rel=2e-3)


def test_a_click_on_a_dot_chooses_its_defect(board):
    board.fig.canvas.draw()
    i = 7
    x, y = board.ax_line.transData.transform((board.km[i], board.peak[i] * 1e3))

    class Event:
        inaxes, button, canvas = board.ax_line, 1, board.fig.canvas
        xdata, ydata = board.km[i], board.peak[i] * 1e3

    Event.x, Event.y = x + 3, y - 2
    board.on_click(Event)
    assert board.values()["defect"] == board.table.index[i]


def test_the_overview_is_decimated_until_zoomed_in_and_keeps_every_peak(board, line):
    rec, _ = line
    board.view()
    assert not board.overview_exact
    xs, ys = board.lines["left"].get_data()
    assert xs.size <= 2 * dash.OVERVIEW_BINS + 2
    assert np.nanmax(ys) == pytest.approx(np.nanmax(board.searched["left"]) * 1e3)
    assert np.nanmin(ys) == pytest.approx(np.nanmin(board.searched["left"]) * 1e3)
    board.view(12.0, 12.2)
    assert board.overview_exact and "every sample" in board.view_text.get_text()
    xs, _ = board.lines["left"].get_data()
    assert np.all(np.diff(xs) > 0) and xs.size < dash.EXACT_FROM
    with pytest.raises(ValueError, match=r"end_km \[km\]"):
        board.view(5.0, 4.0)


def test_the_hotspot_list_and_the_line_note_download(board, monkeypatch):
    sent = []
    monkeypatch.setattr(board.download, "send_file", lambda name, data, mime: sent.append((name, data, mime)))
    board.set(speed=140)
    board._on_csv(None)
    board._on_note(None)
    (csv_name, csv, csv_mime), (note_name, note, note_mime) = sent
    assert csv_name == "hotspots_140kmh.csv" and csv_mime == "text/csv"
    lines = csv.decode().splitlines()
    assert lines[0].startswith("chainage,rail,wavelength") and lines[1].startswith("m,,m")
    assert len(lines) == 2 + len(board.table)
    assert note_mime == "text/html" and b"Hotspot list" in note and b"at the line speed <b>140 km/h" in note


def test_a_faster_line_than_screened_warns_that_the_threshold_may_miss_dips():
    rec = synthetic(1500.0, spectrum=None, dips=[(500.0, 10.0, 0.020, "both"), (1000.0, 6.0, 0.015, "left")])
    s = screen(rec, 80 * KMH)
    d = dash.ScreeningDashboard(s, rec, background=False)
    try:
        assert d.message.value == ""
        d.set(speed=250)
        assert "screen again at this speed" in d.message.value
    finally:
        plt.close(d.fig)


@pytest.fixture(scope="module")
def short_dip():
    rec = synthetic(800.0, spectrum=None, dips=[(400.0, 2.6, 0.004, "both")])
    return rec, screen(rec, 190 * KMH, threshold=5e-4)  # n = 1.9: the beam model, for the last 8 km/h only


def test_a_dip_where_the_paper_model_does_not_hold_is_provisional(short_dip):
    rec, s = short_dip
    d = dash.ScreeningDashboard(s, rec, background=False)
    try:
        assert d.current.frequency_ratio[0] < assessment.PAPER_MODEL_FROM_N and not d.current.sure[0]
        assert d.provisional and "provisional" in d.verdicts.value and "*" in d.hotspots.value
        assert d.assessment.model == "paper" and d.verdict_state == "stale"
    finally:
        plt.close(d.fig)


@pytest.mark.slow
def test_the_beam_models_verdict_replaces_the_provisional_one(short_dip):
    rec, s = short_dip  # the beam model's allowable sagitta is root-found on its runs: 10-20 s
    d = dash.ScreeningDashboard(s, rec, background=False)
    try:
        verdict = d.compute_verdict()
        assert verdict.assessment.model == "beam" and not d.provisional and d.verdict_state == "current"
        assert verdict.speed.speed <= 190 * KMH * (1 + 1e-12)
        assert "provisional" not in d.verdicts.value
    finally:
        plt.close(d.fig)


def test_bad_input_is_refused_with_what_was_received(line):
    rec, s = line
    with pytest.raises(ValueError, match="screening must be"):
        dash.ScreeningDashboard(rec, rec)
    with pytest.raises(ValueError, match="recording must be"):
        dash.ScreeningDashboard(s, s)
    empty = screen(rec, 160 * KMH, threshold=1.0, short_waves=False)
    with pytest.raises(ValueError, match="no defect was judged"):
        dash.ScreeningDashboard(empty, rec)


def test_the_ranking_band_is_the_tables_own():
    assert ranking.BAND == assessment._TABLE_BAND
