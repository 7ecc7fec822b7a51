"""The shipped growth runs (four recordings of one 6 km line over two years): what scripts/recordings.py writes, and
what a comparison of their screenings recovers of the dips planted in them."""

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("pandas")

from railnb import assessment, recording  # noqa: E402
from railnb.recording import shipped as answer_key  # noqa: E402
from scripts import recordings  # noqa: E402  (what wrote the shipped files)


LINE_SPEED = 160.0 / 3.6
LINE_CLASS = 6
RUNS = range(len(answer_key.GROWTH_DATES))
#: The growth recovered within this of the planted one [m/year]: the runs' fitted sagittas scatter by about
#: ±0.5 mm (REPEATABILITY), which over two runs 0.63 years apart is ±1.1 mm/year; the test also asks 2u.
GROWTH_TOLERANCE = 1.0e-3


def _read(path):
    return recording.read_csv(path, chainage=("km", "m"), left="left level", right="right level")


@pytest.fixture(scope="module")
def shipped():
    return [_read(recordings.growth_file(k)) for k in RUNS]


@pytest.fixture(scope="module")
def compared(shipped):
    screenings = [recording.screen(r, LINE_SPEED, track_class=LINE_CLASS) for r in shipped]
    return recording.compare(screenings, answer_key.GROWTH_DATES, recordings=shipped, max_offset=20.0, window=500.0)


def test_the_shipped_files_are_what_the_script_writes(tmp_path, shipped):
    again = [_read(p) for p in recordings.write_growth(tmp_path)]
    for k in RUNS:
        assert again[k].step == shipped[k].step == answer_key.GROWTH_STEP
        np.testing.assert_array_equal(again[k].chainage, shipped[k].chainage)
        for rail in ("left", "right"):  # the file holds the level to 1 µm
            np.testing.assert_allclose(again[k].level(rail), shipped[k].level(rail), rtol=0, atol=1e-9)
        assert recordings.growth_file(k).stat().st_size < 0.5e6


def test_each_file_reads_as_the_run_it_was_made_from(shipped):
    for k in RUNS:
        run = answer_key.growth_run(k)
        assert any("revers" in note for note in shipped[k].notes)
        for rail in ("left", "right"):
            np.testing.assert_allclose(shipped[k].level(rail), run.level(rail), rtol=0, atol=0.6e-6)


def _error(k, x):
    """The k-th run's location error e(x) [m] (its file shows true chainage x at x + e)."""
    drift = answer_key.GROWTH_DRIFTS[k]
    if drift is None:
        return np.zeros_like(x)
    table = np.asarray(drift, dtype=float)
    if table.shape == (2,):
        return table[0] + table[1] * x
    return np.interp(x, table[:, 0], table[:, 1])


def test_the_runs_are_aligned_onto_the_first_as_their_drift_says(compared):
    assert compared.alignments[0] is None
    for k in RUNS[1:]:
        a = compared.alignments[k]
        assert a.correlation > 0.8  # each run's own noise, and dips that grew, were tamped, appeared
        np.testing.assert_allclose(a.offsets, -_error(k, a.chainage), rtol=0, atol=0.1)


def _planted_rows(compared):
    table = compared.defects
    out = {}
    for d in answer_key.GROWTH_DIPS:
        near = table[(table["chainage"] - d.chainage).abs() < max(1.0, d.wavelength / 4)]
        assert len(near) == 1, (d, near)
        out[d] = near.iloc[0]
    return out


def test_the_known_growth_rates_and_statuses_come_back(compared):
    t = np.array([answer_key.growth_years(date) for date in answer_key.GROWTH_DATES])
    for d, row in _planted_rows(compared).items():
        if d.appears is not None:
            assert row["status"] == "new" and row["recordings"] == 2, d
            since = t[t >= d.appears]
        elif d.tamped is not None:
            assert row["status"] == "maintained" and row["recordings"] == 4, d
            assert "dropped between 2025-08-19 and 2026-03-24" in row["note"]
            since = t[t >= d.tamped]
        else:
            assert row["status"] == ("growing" if d.growth > 0 else "stable") and row["recordings"] == 4, d
            since = t
        stt = np.sum((since - since.mean()) ** 2)
        u = max(np.nan_to_num(row["growth_std"]), recording.REPEATABILITY / np.sqrt(stt))
        assert abs(row["growth"] - d.growth) <= min(GROWTH_TOLERANCE, 2 * u), (d, row["growth"])
        assert row["rail"] == d.rail


def test_the_maintenance_list_puts_the_fast_dips_first(compared):
    rows = _planted_rows(compared)
    last = pd.Timestamp(answer_key.GROWTH_DATES[-1])
    horizon = last + pd.Timedelta(days=2 * 365.25)
    for d, row in rows.items():
        rails = "both" if d.rail == "both" else "one"
        # α/u of the latest verdict is the allowable sagitta at the fitted wavelength (the tables within 1 %)
        fitted = assessment.assess(row["wavelength"], row["sagitta"], LINE_SPEED, track_class=LINE_CLASS, rails=rails)
        assert row["allowable_sagitta"] == pytest.approx(fitted.governing.allowable_sagitta, rel=0.01)
        assert row["governed_by"] == fitted.governing.name
        allowed = assessment.assess(d.wavelength, 0.01, LINE_SPEED, track_class=LINE_CLASS,
                                    rails=rails).governing.allowable_sagitta
        true_years = (allowed - d.sagitta_at(0.0)) / d.growth if d.growth > 0 else np.inf
        if d.tamped is None and d.appears is None and true_years <= answer_key.growth_years(str(horizon.date())):
            assert row["limit_date"] <= horizon, d  # the dips that reach their limit within two years
        if d.growth == 0:
            assert pd.isna(row["limit_date"]), d
    over = rows[next(d for d in answer_key.GROWTH_DIPS if d.chainage == 1800.0)]
    assert over["limit_date"] < last and "over its limit since" in over["note"]
    table = compared.defects
    first = table["chainage"].head(6).to_numpy()
    planted = np.array([d.chainage for d in answer_key.GROWTH_DIPS])
    assert all(np.min(np.abs(planted - c)) < 1.0 for c in first)  # the list starts with planted dips
    assert table["limit_date"].dropna().is_monotonic_increasing
