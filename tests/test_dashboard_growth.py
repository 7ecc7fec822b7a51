"""The growth dashboard (notebook 12): each defect's forecast date coloured on the line, its history, the speed."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

pytest.importorskip("pandas")

from railnb.recording import shipped  # noqa: E402
from railnb import recording, units  # noqa: E402
from railnb.dashboards import growth as dash  # noqa: E402
from scripts import recordings  # noqa: E402  (what wrote the shipped files)


@pytest.fixture(scope="module")
def line():
    runs = [recording.read_csv(recordings.growth_file(k), chainage=("km", "m"), left="left level",
                               right="right level") for k in range(len(shipped.GROWTH_DATES))]
    screenings = [recording.screen(r, units.kmh_to_ms(160.0)) for r in runs]
    comparison = recording.compare(screenings, shipped.GROWTH_DATES, recordings=runs, max_offset=20.0, window=500.0)
    return comparison, screenings, runs


@pytest.fixture
def board(line):
    d = dash.GrowthDashboard(*line)
    yield d
    plt.close(d.fig)


def test_the_dots_are_coloured_by_the_years_to_each_limit(board, line):
    comparison = line[0]
    years = (comparison.defects["limit_date"] - board.latest).dt.days.to_numpy(float) / 365.25
    colours = board.dots.get_facecolors()
    dated = ~np.isnan(years)
    expected = board.cmap(board.norm(np.clip(years[dated], *dash.YEARS_RANGE)))
    np.testing.assert_allclose(colours[dated, :3], expected[:, :3])
    assert np.allclose(colours[~dated, :3], 0.75)  # grey: no date forecast


def test_a_slower_line_buys_time_and_each_speed_is_the_comparison_there(board, line):
    comparison, screenings, runs = line
    label = comparison.defects.index[0]
    board.set(defect=label)
    at160 = board.current.at[label, "limit_date"]
    board.set(speed=120)
    at120 = board.current.at[label, "limit_date"]
    assert at120 > at160  # EN 13848-5's band below 120 km/h allows a deeper dip
    again = recording.compare([s.at(units.kmh_to_ms(120.0)) for s in screenings], comparison.dates,
                              alignments=list(comparison.alignments), recordings=runs)
    row = again.defects[(again.defects["chainage"] - comparison.defects.at[label, "chainage"]).abs() < 1e-6].iloc[0]
    assert row["limit_date"] == at120 and row["allowable_sagitta"] == board.current.at[label, "allowable_sagitta"]
    assert f"{at120:%Y-%m-%d}" in board.readout_rows()["limit date"]
    board.set(speed=200)
    assert board.current.at[label, "limit_date"] < at160
    assert "screen again at this speed" in board.message.value  # a faster line than searched for


def test_the_chosen_defects_history_and_forecast(board, line):
    comparison = line[0]
    label = comparison.defects.index[(comparison.defects["status"] == "maintained").to_numpy().argmax()]
    board.set(defect=label, speed=160)
    row = board.current.loc[label]
    t, a = board.points.get_data()
    seen = [c for c in comparison.defects.columns if c.startswith("sagitta_") and pd.notna(row[c])]
    assert len(t) == len(seen) and np.allclose(a, [row[c] * 1e3 for c in seen])
    (t0, t1), (a0, a1) = board.forecast.get_data()
    assert a0 == pytest.approx(a[-1]) and a1 == pytest.approx(row["allowable_sagitta"] * 1e3)
    assert pd.Timestamp(t1) == row["limit_date"] and "maintained" in board.time_title.get_text()


def test_a_click_chooses_a_defect_and_the_list_downloads(board, line, monkeypatch):
    board.fig.canvas.draw()
    i = 3
    x, y = board.ax_line.transData.transform((board.km[i], board.depth[i]))

    class Event:
        inaxes, button, canvas = board.ax_line, 1, board.fig.canvas
        xdata, ydata = board.km[i], board.depth[i]

    Event.x, Event.y = x + 2, y + 2
    board.on_click(Event)
    assert board.values()["defect"] == line[0].defects.index[i]
    sent = []
    monkeypatch.setattr(board.download, "send_file", lambda name, data, mime: sent.append((name, data, mime)))
    board.set(speed=140)
    board._on_csv(None)
    name, data, mime = sent[0]
    lines = data.decode().splitlines()
    assert name == "maintenance_140kmh.csv" and mime == "text/csv"
    assert lines[0].startswith("chainage,rail,wavelength") and lines[1].startswith("m,,m,m")
    assert len(lines) == 2 + len(line[0].defects)


def test_bad_input_is_refused(line):
    comparison, screenings, runs = line
    with pytest.raises(ValueError, match="comparison must be"):
        dash.GrowthDashboard(screenings[0], screenings)
    with pytest.raises(ValueError, match="screenings must be the 4"):
        dash.GrowthDashboard(comparison, screenings[:2])
