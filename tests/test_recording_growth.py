"""railnb.recording.growth: screenings of one line compared over time — matching, growth, status, the forecast date.

Most tests build the screenings by hand (a table of defects as screen() writes it), so that every sagitta, peak and
utilisation is known and the arithmetic can be checked against an independent oracle; the network test and the
example screen real synthetic runs."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from railnb.recording import (REPEATABILITY, Alignment, Comparison, Screening, compare, compare_files, read_csv,
                              screen, synthetic)

V = 160 / 3.6
THRESHOLD = 0.002
YEAR = pd.Timedelta(days=365.25)


def dip(chainage, sagitta, *, wavelength=10.0, rail="both", peak=None, utilisation=None, governed_by="criterion X",
        allowable=0.025):
    """One row of a screening's defects: the peak of its searched signal 0.6 α unless given, its utilisation
    α over ``allowable``."""
    return {"chainage": chainage, "rail": rail, "wavelength": wavelength, "sagitta": sagitta,
            "wavelength_low": wavelength / 1.1, "wavelength_high": wavelength * 1.1,
            "peak": 0.6 * sagitta if peak is None else peak,
            "utilisation": sagitta / allowable if utilisation is None else utilisation, "governed_by": governed_by}


def screening(rows, length=3000.0, start=0.0, threshold=THRESHOLD, speed=V):
    """A Screening of a recording of [start, start + length) whose defects are ``rows``."""
    defects = pd.DataFrame(rows, columns=list(dip(0.0, 0.01)))
    edges = np.arange(np.floor(start / 200.0) * 200.0, start + length, 200.0)
    sections = pd.DataFrame([(s, s + 200.0, rail, 1e-3, int(min(s + 200.0, start + length) - max(s, start)) * 4)
                             for s in edges for rail in ("left", "right")],
                            columns=["start", "end", "rail", "std", "samples"])
    return Screening(defects, sections, {}, speed, threshold, "given", (), {})


DATES = ["2024-03-01", "2024-10-15", "2025-06-20", "2026-02-01"]


def years(dates=DATES):
    t = pd.to_datetime(pd.Series(dates))
    return ((t - t.iloc[0]) / YEAR).to_numpy()


def row_at(comparison, chainage):
    table = comparison.defects
    near = table[(table["chainage"] - chainage).abs() < 1.0]
    assert len(near) == 1, near
    return near.iloc[0]


def test_growth_and_its_standard_error_are_the_least_squares_line_through_the_dates():
    alphas = np.array([0.0100, 0.0126, 0.0134, 0.0163])
    c = compare([screening([dip(800.0, a)]) for a in alphas], DATES)
    assert isinstance(c, Comparison) and len(c.defects) == 1
    row = c.defects.iloc[0]
    fit = stats.linregress(years(), alphas)  # the independent oracle: slope and its standard error
    assert row["growth"] == pytest.approx(fit.slope, rel=1e-12)
    assert row["growth_std"] == pytest.approx(fit.stderr, rel=1e-12)
    assert row["status"] == "growing" and row["recordings"] == 4 and not row["ambiguous"]
    assert row["sagitta"] == alphas[-1]
    assert [row[f"sagitta_{d}"] for d in DATES] == list(alphas)
    # the forecast: α_allow = α / u of the latest verdict, reached at t + (α_allow − α)/g, ± u
    assert row["allowable_sagitta"] == pytest.approx(0.025) and row["governed_by"] == "criterion X"
    stt = np.sum((years() - years().mean()) ** 2)
    u = max(fit.stderr, REPEATABILITY / np.sqrt(stt))
    last = pd.Timestamp(DATES[-1])
    for column, rate in (("limit_date", fit.slope), ("limit_date_earliest", fit.slope + u),
                         ("limit_date_latest", fit.slope - u)):
        expected = last + (0.025 - alphas[-1]) / rate * YEAR
        assert abs(row[column] - expected) <= pd.Timedelta(days=1), column
    assert c.defects.attrs["units"]["growth"] == "m/year" and c.defects.attrs["units"]["sagitta_2024-03-01"] == "m"
    assert any("linear in time" in note for note in c.notes)
    assert any("taken as aligned" in note for note in c.notes)


def test_two_recordings_give_a_growth_but_no_standard_error():
    c = compare([screening([dip(800.0, 0.010)]), screening([dip(800.0, 0.014)])], DATES[:2])
    row = c.defects.iloc[0]
    assert row["growth"] == pytest.approx(0.004 / years()[1], rel=1e-12) and math.isnan(row["growth_std"])
    # u is σ_α/√S_tt alone: the date range is that of the repeatability
    u = REPEATABILITY / np.sqrt(years()[1] ** 2 / 2)
    expected = pd.Timestamp(DATES[1]) + (0.025 - 0.014) / (row["growth"] + u) * YEAR
    assert abs(row["limit_date_earliest"] - expected) <= pd.Timedelta(days=1)


def test_a_stable_dip_gets_no_date_but_the_earliest_its_uncertain_growth_allows():
    c = compare([screening([dip(800.0, a)]) for a in (0.0120, 0.0123, 0.0118, 0.0122)], DATES)
    row = c.defects.iloc[0]
    assert row["status"] == "stable" and pd.isna(row["limit_date"]) and pd.isna(row["limit_date_latest"])
    assert abs(row["growth"]) < 2 * REPEATABILITY  # no trend
    assert pd.notna(row["limit_date_earliest"]) and "growth not significant" in row["note"]
    assert "at +1 standard error it would reach its limit on" in row["note"]


def test_a_tamped_dip_is_maintained_and_its_growth_taken_after_the_drop():
    alphas = (0.014, 0.016, 0.006, 0.0085)
    c = compare([screening([dip(1200.0, a)]) for a in alphas], DATES)
    row = c.defects.iloc[0]
    t = years()
    assert row["status"] == "maintained" and row["recordings"] == 4
    assert row["growth"] == pytest.approx((0.0085 - 0.006) / (t[3] - t[2]), rel=1e-12)
    assert "dropped between 2024-10-15 and 2025-06-20" in row["note"] and pd.notna(row["limit_date"])
    # seen once since the drop: the growth it had before it
    once = compare([screening([dip(1200.0, a)]) for a in alphas[:3]], DATES[:3]).defects.iloc[0]
    assert once["status"] == "maintained"
    assert once["growth"] == pytest.approx(0.002 / t[1], rel=1e-12) and "as before it" in once["note"]
    # a small dip's fit that wavers (its signal under twice the threshold) is not taken for maintenance
    weak = compare([screening([dip(1200.0, a, peak=1.5 * THRESHOLD)]) for a in (0.006, 0.0061, 0.0035)],
                   DATES[:3]).defects.iloc[0]
    assert weak["status"] == "stable"


def test_a_dip_that_vanishes_was_maintained_unless_it_was_near_the_threshold():
    gone = compare([screening([dip(900.0, 0.015)]), screening([dip(900.0, 0.017)]), screening([]), screening([])],
                   DATES).defects.iloc[0]
    assert gone["status"] == "maintained" and math.isnan(gone["sagitta"]) and pd.isna(gone["limit_date"])
    assert "vanished between 2024-10-15 and 2025-06-20" in gone["note"] and "repaired?" in gone["note"]
    faint = dict(peak=1.2 * THRESHOLD)
    flicker = compare([screening([dip(900.0, 0.004, **faint)]), screening([]), screening([dip(900.0, 0.0042, **faint)]),
                       screening([dip(900.0, 0.0041, **faint)])], DATES).defects.iloc[0]
    assert flicker["status"] == "stable" and flicker["recordings"] == 3
    assert "not found on 2024-10-15 (near the threshold: not taken for a drop)" in flicker["note"]


def test_a_new_dip_is_one_absent_where_it_would_have_been_found():
    t = years()
    c = compare([screening([]), screening([]), screening([dip(2000.0, 0.012)]), screening([dip(2000.0, 0.015)])],
                DATES)
    row = c.defects.iloc[0]
    assert row["status"] == "new" and row["first_seen"] == pd.Timestamp(DATES[2])
    assert row["growth"] == pytest.approx(0.003 / (t[3] - t[2]), rel=1e-12) and math.isnan(row[f"sagitta_{DATES[0]}"])
    # seen once, in the latest recording: its growth lies between the bounds its absence sets, the faster taken
    once = compare([screening([]), screening([dip(2000.0, 0.012)])], DATES[:2]).defects.iloc[0]
    dt = t[1]
    fast, slow = 0.012 / dt, 0.012 * (1 - THRESHOLD / (0.6 * 0.012)) / dt
    assert once["status"] == "new" and once["growth"] == pytest.approx(fast, rel=1e-12)
    last = pd.Timestamp(DATES[1])
    assert abs(once["limit_date"] - (last + 0.013 / fast * YEAR)) <= pd.Timedelta(days=1)
    assert once["limit_date_earliest"] == once["limit_date"]
    assert abs(once["limit_date_latest"] - (last + 0.013 / slow * YEAR)) <= pd.Timedelta(days=1)
    assert "new since 2024-03-01 and seen once" in once["note"]
    # a faint one may have been just under the threshold: not new, no date, only the earliest
    faint = compare([screening([]), screening([dip(2000.0, 0.004, peak=1.3 * THRESHOLD)])], DATES[:2]).defects.iloc[0]
    assert faint["status"] == "stable" and pd.isna(faint["limit_date"]) and pd.notna(faint["limit_date_earliest"])
    assert "may have been just under the threshold" in faint["note"]
    # outside the earlier recording's coverage it is not absent, so not new
    shorter = screening([], length=1000.0)
    assert compare([shorter, screening([dip(2000.0, 0.012)])], DATES[:2]).defects.iloc[0]["status"] == "stable"


def test_a_dip_over_its_limit_is_dated_when_it_crossed_it():
    t = years()
    c = compare([screening([dip(500.0, a)]) for a in (0.020, 0.023, 0.027, 0.029)], DATES)
    row = c.defects.iloc[0]
    crossing = pd.Timestamp(DATES[1]) + (0.025 - 0.023) / (0.027 - 0.023) * (t[2] - t[1]) * YEAR
    assert abs(row["limit_date"] - crossing) <= pd.Timedelta(days=1)
    assert row["limit_date_earliest"] == row["limit_date"] == row["limit_date_latest"]
    assert "over its limit since" in row["note"]
    first = compare([screening([dip(500.0, a)]) for a in (0.026, 0.027)], DATES[:2]).defects.iloc[0]
    assert first["limit_date"] == pd.Timestamp(DATES[0]) and "over its limit when seen on 2024-03-01" in first["note"]


def test_the_maintenance_list_is_sorted_soonest_first():
    rows = [dip(300.0, 0.012, wavelength=8.0), dip(900.0, 0.020), dip(1500.0, 0.010, wavelength=15.0),
            dip(2100.0, 0.015, wavelength=6.0)]
    later = [dip(300.0, 0.014, wavelength=8.0), dip(900.0, 0.021), dip(1500.0, 0.0101, wavelength=15.0),
             dip(2100.0, 0.019, wavelength=6.0)]
    last = [dip(300.0, 0.016, wavelength=8.0), dip(900.0, 0.022), dip(1500.0, 0.0099, wavelength=15.0),
            dip(2100.0, 0.023, wavelength=6.0)]
    table = compare([screening(rows), screening(later), screening(last)], DATES[:3]).defects
    dated = table["limit_date"].dropna()
    assert dated.is_monotonic_increasing and table["limit_date"].isna().to_numpy()[len(dated):].all()
    assert list(table["chainage"].round(0)) == [2100.0, 900.0, 300.0, 1500.0]


def test_defects_match_by_rail_aligned_chainage_and_wavelength():
    """Within max(1 m, λ/4) on the reference's chainage, wavelengths within 1.5, rails equal or one 'both'."""
    offset = 7.5  # the second run's chainage is 7.5 m short: s_ref = s_other + 7.5
    shift = Alignment(offset, 0.97, np.array([1500.0]), np.array([offset]), np.array([0.97]),
                      np.array([[0.0, 3000.0]]), 20.0, None, 0.5, ("left", "right"), "D1")
    first = [dip(400.0, 0.010, wavelength=12.0), dip(1000.0, 0.010, wavelength=12.0, rail="left"),
             dip(1600.0, 0.010, wavelength=12.0, rail="left"), dip(2200.0, 0.010, wavelength=12.0),
             dip(2700.0, 0.010, wavelength=2.0)]
    second = [dip(400.0 - offset + 2.9, 0.011, wavelength=13.0),  # 2.9 m off: within λ/4 = 3 m
              dip(1000.0 - offset, 0.011, wavelength=12.0, rail="both"),  # left, then both: the same dip
              dip(1600.0 - offset, 0.011, wavelength=12.0, rail="right"),  # the other rail: another dip
              dip(2200.0 - offset, 0.011, wavelength=20.0),  # a wavelength 1.7 times longer: another dip
              dip(2701.2 - offset, 0.011, wavelength=2.0)]  # 1.2 m off a 2 m dip: beyond max(1 m, λ/4)
    c = compare([screening(first), screening(second, start=-offset)], DATES[:2], alignments=[None, shift])
    table = c.defects
    assert c.alignments == (None, shift)
    assert (table["recordings"] == 2).sum() == 2 and len(table) == 8
    assert row_at(c, 400.0 + 2.9 / 2)["recordings"] == 2
    assert row_at(c, 1000.0)["recordings"] == 2 and row_at(c, 1000.0)["rail"] == "both"
    assert set(table[(table["chainage"] - 1600.0).abs() < 1.0]["rail"]) == {"left", "right"}
    assert sorted(table[(table["chainage"] - 2200.0).abs() < 1.0]["wavelength"]) == [12.0, 20.0]
    assert len(table[(table["chainage"] - 2700.6).abs() < 1.0]) == 2


def test_an_ambiguous_match_is_reported_never_chosen():
    first = [dip(1000.0, 0.010, wavelength=12.0)]
    second = [dip(998.5, 0.011, wavelength=12.0), dip(1001.5, 0.012, wavelength=11.0)]
    table = compare([screening(first), screening(second)], DATES[:2]).defects
    assert len(table) == 3 and table["ambiguous"].all() and (table["recordings"] == 1).all()
    assert all("ambiguous on 2024-10-15: defects at 998.5 m, 1001.5 m and rows at 1000.0 m" in n for n in table["note"])
    assert set(table["status"]) == {"stable"}  # no growth guessed from a match not made


def test_recordings_are_aligned_and_cover_exactly_what_they_hold():
    """Given the recordings, compare aligns them (align) and knows where each one ends."""
    runs = [synthetic(1500.0, 0.5, seed=12), synthetic(1500.0, 0.5, seed=12, drift=(4.0, 0.0))]
    table = pd.DataFrame([dip(700.0, 0.012)])
    moved = pd.DataFrame([dip(704.0, 0.015)])
    s = [screening(table.to_dict("records"), 1500.0), screening(moved.to_dict("records"), 1500.0)]
    c = compare(s, DATES[:2], recordings=runs, max_offset=10.0)
    assert c.alignments[1].offset == pytest.approx(-4.0, abs=0.01)
    assert len(c.defects) == 1 and c.defects.iloc[0]["chainage"] == pytest.approx(700.0, abs=0.01)
    assert not any("taken as aligned" in note for note in c.notes)


def test_bad_input_names_what_it_got():
    one = screening([dip(800.0, 0.01)])
    with pytest.raises(ValueError, match=r"at least two screenings of one line to compare; got 1"):
        compare([one], DATES[:1])
    with pytest.raises(ValueError, match=r"screenings\[1\] must be a railnb.recording.Screening .*got DataFrame"):
        compare([one, one.defects], DATES[:2])
    with pytest.raises(ValueError, match=r"dates must hold one date per screening \(2\); got 3"):
        compare([one, one], DATES[:3])
    with pytest.raises(ValueError, match=r"dates\[1\] must be a date .*got 'soon'"):
        compare([one, one], ["2024-01-01", "soon"])
    with pytest.raises(ValueError, match=r"dates must differ: one recording per date"):
        compare([one, one], ["2024-01-01", "2024-01-01"])
    with pytest.raises(ValueError, match=r"repeatability \[m\] must be a finite number in \(0, inf\); got -0.001"):
        compare([one, one], DATES[:2], repeatability=-1e-3)
    shift = Alignment(1.0, 0.9, np.array([0.0]), np.array([1.0]), np.array([0.9]), np.array([[0.0, 1.0]]), 5.0, None,
                      0.5, ("left",), "D1")
    with pytest.raises(ValueError, match=r"alignments\[0\] must be None: the first screening is the reference"):
        compare([one, one], DATES[:2], alignments=[shift, None])
    with pytest.raises(ValueError, match=r"alignments must hold one railnb.recording.Alignment or None per screening"):
        compare([one, one], DATES[:2], alignments=[None])
    with pytest.raises(ValueError, match=r"recordings must hold one railnb.recording.Recording per screening \(2\)"):
        compare([one, one], DATES[:2], recordings=[synthetic(100.0)])


def _write(rec, path):
    frame = pd.DataFrame({"km": rec.chainage / 1e3, "left": rec.left * 1e3, "right": rec.right * 1e3})
    frame.to_csv(path, index=False, float_format="%.6f")
    return path


@pytest.fixture(scope="module")
def network(tmp_path_factory):
    """Two lines, two runs each, 1.2 km: a dip that grows on each, the second run a few metres off."""
    folder = tmp_path_factory.mktemp("network")
    lines = {}
    for name, seed in (("north", 31), ("south", 32)):
        items = []
        for k, (date, drift) in enumerate(((DATES[0], None), (DATES[2], (2.5, 0.0)))):
            rec = synthetic(1200.0, 0.5, seed=seed, dips=[(600.0, 10.0, 0.012 + 0.004 * k, "both")], drift=drift)
            items.append((date, _write(rec, folder / f"{name}_{k}.csv")))
        lines[name] = items
    return lines


READ = {"chainage": ("km", None), "left": "left", "right": "right"}


def test_a_network_gives_the_table_of_each_line_with_its_name(network):
    serial, comparisons = compare_files(network, V, read=READ, max_workers=1, track_class=6, max_offset=10.0)
    assert set(serial["line"]) == {"north", "south"} and set(comparisons) == {"north", "south"}
    assert serial["limit_date"].dropna().is_monotonic_increasing
    for name, items in network.items():
        runs = [read_csv(p, **READ) for _, p in items]
        one = compare([screen(r, V, track_class=6) for r in runs], [d for d, _ in items], recordings=runs,
                      max_offset=10.0)
        mine = serial[serial["line"] == name].drop(columns="line").dropna(axis=1, how="all").reset_index(drop=True)
        pd.testing.assert_frame_equal(mine, one.defects.dropna(axis=1, how="all"), check_like=True)
        assert comparisons[name].alignments[1].offset == pytest.approx(-2.5, abs=0.05)
    grown = serial[(serial["chainage"] - 600.0).abs() < 1.0]
    assert len(grown) == 2 and set(grown["status"]) == {"growing"}
    local, _ = compare_files(network, V, read=READ, max_workers=2, track_class=6, max_offset=10.0)
    pd.testing.assert_frame_equal(serial, local)
    with pytest.raises(ValueError, match=r"read must be a dict .*'chainage'"):
        compare_files(network, V)
    with pytest.raises(ValueError, match=r"lines\['x'\] must hold at least two \(date, path\) pairs"):
        compare_files({"x": network["north"][:1]}, V, read=READ)


def test_a_network_on_a_dask_cluster_gives_the_same_table(network):
    distributed = pytest.importorskip("dask.distributed")
    serial, _ = compare_files(network, V, read=READ, max_workers=1, track_class=6, max_offset=10.0)
    # a free port for the scheduler's HTTP server: with None it still binds 8787, which another session may hold
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as client:
        on_dask, comparisons = compare_files(network, V, read=READ, client=client, track_class=6, max_offset=10.0)
    pd.testing.assert_frame_equal(serial, on_dask)
    assert isinstance(comparisons["south"], Comparison)
