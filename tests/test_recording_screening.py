"""railnb.recording.screening: every dip of a recording found, judged at the line speed, ranked."""

import numpy as np
import pandas as pd
import pytest

from railnb import assessment, limits, presets
from railnb.recording import Recording, read_csv, screen, screen_files, synthetic
from railnb.recording.screening import DEFECT_COLUMNS, SECTION_LENGTH, default_threshold

KMH = 1 / 3.6
V = 120 * KMH
DIPS = [(500.0, 8.0, 0.014, "left"), (1200.0, 15.0, 0.012, "both"), (2000.0, 5.0, 0.010, "right"),
        (2700.0, 20.0, 0.020, "left")]


@pytest.fixture(scope="module")
def line():
    return synthetic(3200.0, dips=DIPS, seed=11)


@pytest.fixture(scope="module")
def screened(line):
    return screen(line, V, track_class=4)


def test_every_dip_planted_is_found_judged_and_ranked(screened):
    table = screened.defects
    assert list(table.columns[:len(DEFECT_COLUMNS)]) != [] and set(DEFECT_COLUMNS) <= set(table.columns)
    for chainage, wavelength, sagitta, rail in DIPS:
        on_rail = table["rail"].isin([rail, "both"]) if rail != "both" else table["rail"] == "both"
        near = table[((table["chainage"] - chainage).abs() < 0.25 * wavelength) & on_rail]
        assert len(near) == 1, (chainage, near)  # (the other rail may have a short dip of its own there)
        row = near.iloc[0]
        assert row["rail"] == rail
        assert row["wavelength"] == pytest.approx(wavelength, rel=0.25)
        assert row["sagitta"] == pytest.approx(sagitta, rel=0.3)
    assert table["utilisation"].is_monotonic_decreasing  # the hotspot list: worst first
    # each row is the assessment of its fitted dip at the line speed: computed by assess where ``exact``, read off
    # the tables within 1 % elsewhere, and then sure to pass
    for index, row in table.iterrows():
        a = screened.assessment(index)
        rails = "both" if row["rail"] == "both" else "one"
        again = assessment.assess(row["wavelength_used"], row["sagitta_used"], V, track_class=4, rails=rails)
        assert a.utilisation == pytest.approx(again.utilisation, rel=1e-12)
        tolerance = 1e-9 if row["exact"] else 0.01
        assert row["utilisation"] == pytest.approx(a.utilisation, rel=tolerance)
        assert row["contact_force"] == pytest.approx(a.criterion(assessment.WHEEL_FORCE).value, rel=tolerance)
        assert row["allowable_sagitta"] == pytest.approx(a.governing.allowable_sagitta, rel=tolerance)
        assert row["acceptable"] == a.acceptable
        if row["exact"]:
            assert row["governed_by"] == a.governing.name
        else:
            assert a.acceptable and a.utilisation < 1 - 0.01
            searched = assessment.allowable_speed(row["wavelength_used"], row["sagitta_used"], track_class=4,
                                                  rails=rails, speed_range=(5 / 3.6, V))
            assert row["allowable_speed"] == pytest.approx(searched.speed) == pytest.approx(V)
            close = sorted(c.allowable_sagitta for c in a.criteria if np.isfinite(c.allowable_sagitta))
            if close[1] > 1.02 * close[0]:  # one criterion clearly governs
                assert row["governed_by"] == a.governing.name
        assert row["allowable_speed"] <= V * (1 + 1e-12)


def test_a_one_rail_dip_is_judged_as_crosslevel_too(screened):
    left = screened.defects[(screened.defects["chainage"] - 500.0).abs() < 2.0].iloc[0]
    assert left["governed_by"].endswith("crosslevel on tangent")
    both = screened.defects[(screened.defects["chainage"] - 1200.0).abs() < 4.0].iloc[0]
    assert "crosslevel" not in both["governed_by"]


def test_the_default_threshold_is_stated_and_finds_every_dip_from_half_its_utilisation(line, screened):
    threshold, why = default_threshold("raw", V, track_class=4)
    assert screened.threshold == threshold and screened.threshold_text == why and "0.5" in why
    # a dip of utilisation 0.55 at the band's worst wavelength is found; each dip found at
    # half its utilisation's signal or more
    lam = float(why.split("for a ")[1].split(" m dip")[0])
    a = assessment.assess(lam, 0.001, V, track_class=4, rails="one")
    alpha = 0.55 * a.governing.allowable_sagitta
    rec = synthetic(600.0, spectrum=None, dips=[(300.0, lam, alpha, "left")])
    found = screen(rec, V, track_class=4).defects
    assert len(found) == 1 and found["utilisation"].iloc[0] == pytest.approx(0.55, rel=0.05)
    given = screen(rec, V, track_class=4, threshold=1.0)
    assert given.defects.empty and given.threshold_text.startswith("given")


def test_a_wavelength_the_system_cannot_resolve_is_judged_at_its_worst():
    # a 2 m dip in a D1 recording: below the band's short edge, λ is not resolved (at 40 km/h every
    # candidate is in the paper's model's domain)
    slow = 40 * KMH
    rec = synthetic(800.0, spectrum=None, dips=[(400.0, 2.0, 0.012, "left")], measured="D1")
    s = screen(rec, slow, threshold=5e-4)
    row = s.defects.iloc[0]
    assert not row["identifiable"] and "most unfavourable" in row["note"]
    candidates = np.asarray(row["consistent"])
    # the one used is the worst of the consistent ones
    worst = max(assessment.assess(lam, alpha, slow, rails="one").utilisation for lam, alpha in candidates.T)
    assert row["utilisation"] == pytest.approx(worst, rel=1e-9 if row["exact"] else 0.01)
    assert s.assessment(s.defects.index[0]).utilisation == pytest.approx(worst, rel=1e-9)


def test_chunks_give_the_same_defects_as_one_piece(line, screened):
    chunked = screen(line, V, track_class=4, chunk_length=800.0)
    cols = ["chainage", "rail", "wavelength", "sagitta", "utilisation"]
    pd.testing.assert_frame_equal(chunked.defects[cols].reset_index(drop=True),
                                  screened.defects[cols].reset_index(drop=True), rtol=1e-9)
    with pytest.raises(ValueError, match=r"chunk_length \[m\] must be .*twice its overlap"):
        screen(line, V, chunk_length=100.0)


def test_sections_are_200_m_of_the_band_passed_level_aligned_to_the_chainage(line, screened):
    sections = screened.sections
    assert set(sections["rail"]) == {"left", "right"} and np.all(sections["start"] % SECTION_LENGTH == 0)
    assert np.all(sections["end"] - sections["start"] == SECTION_LENGTH)
    from railnb.recording import searched_signal

    signal = searched_signal(line)["left"]
    first = sections[(sections["rail"] == "left")].iloc[0]
    inside = (line.chainage >= first["start"]) & (line.chainage < first["end"])
    assert first["std"] == pytest.approx(np.nanstd(signal[inside]), rel=1e-12)
    assert "EN 13848-6" in sections.attrs["status"] and sections.attrs["units"]["std"] == "m"


def test_the_hotspot_list_downloads_as_csv_with_a_row_of_units(screened, tmp_path):
    path = screened.to_csv(tmp_path / "out" / "hotspots.csv")
    back = pd.read_csv(path)
    assert list(back.columns) == list(DEFECT_COLUMNS)
    assert list(back.iloc[0].fillna("")) == list(DEFECT_COLUMNS.values())  # the units row
    assert len(back) == 1 + len(screened.defects)
    np.testing.assert_allclose(back["utilisation"].iloc[1:].astype(float), screened.defects["utilisation"])


def _write(rec, path):
    frame = pd.DataFrame({"km": rec.chainage / 1e3, "left": rec.left * 1e3, "right": rec.right * 1e3})
    frame.to_csv(path, index=False)
    return path


def test_many_files_give_the_table_of_each_file_with_its_name(tmp_path):
    recs = [synthetic(1200.0, dips=[(600.0, 8.0, a, "left")], seed=s) for s, a in ((1, 0.012), (2, 0.016))]
    paths = [_write(r, tmp_path / f"line{i}.csv") for i, r in enumerate(recs)]
    read = {"chainage": ("km", None), "left": "left", "right": "right"}
    serial, sections = screen_files(paths, V, read=read, max_workers=1, track_class=4)
    local, _ = screen_files(paths, V, read=read, max_workers=2, track_class=4)
    pd.testing.assert_frame_equal(serial.drop(columns=["consistent"]), local.drop(columns=["consistent"]))
    assert set(serial["file"]) == {str(p) for p in paths} and serial["utilisation"].is_monotonic_decreasing
    one = screen(read_csv(paths[1], **read), V, track_class=4).defects
    mine = serial[serial["file"] == str(paths[1])]
    np.testing.assert_allclose(mine["utilisation"], one["utilisation"])
    assert set(sections["file"]) == {str(p) for p in paths}
    with pytest.raises(ValueError, match=r"read must be a dict .*'chainage'"):
        screen_files(paths, V)


def test_many_files_on_a_dask_cluster_give_the_same_table(tmp_path):
    distributed = pytest.importorskip("distributed")
    recs = [synthetic(1000.0, dips=[(500.0, 9.0, a, "left")], seed=s) for s, a in ((3, 0.012), (4, 0.015))]
    paths = [_write(r, tmp_path / f"l{i}.csv") for i, r in enumerate(recs)]
    read = {"chainage": ("km", None), "left": "left", "right": "right"}
    serial, _ = screen_files(paths, V, read=read, max_workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        on_dask, _ = screen_files(paths, V, read=read, client=client)
    pd.testing.assert_frame_equal(serial.drop(columns=["consistent"]), on_dask.drop(columns=["consistent"]))


def test_bad_input_names_what_it_got():
    rec = synthetic(500.0, spectrum=None)
    with pytest.raises(ValueError, match=r"rec must be a railnb.recording.Recording; got dict"):
        screen({}, V)
    with pytest.raises(ValueError, match=r"speed \[m/s\] must be .*got 100.0.*300 km/h"):
        screen(rec, 100.0)
    with pytest.raises(ValueError, match=r"threshold \[m\] must be .*got -1.0"):
        screen(rec, V, threshold=-1.0)
    with pytest.raises(ValueError, match=r"track_class must be an FRA track class"):
        screen(rec, V, track_class=12)
    with pytest.raises(ValueError, match=r"report_from \[-\] must be .*\(0, 1\]; got 1.5"):
        default_threshold("raw", V, report_from=1.5)


def test_a_failing_dip_and_one_near_its_limit_are_judged_by_assess():
    """The tables decide only what they cannot turn: a fail (its speed restriction is a decision), and a dip
    within the band of its limit, get assess's verdict and allowable speed."""
    from railnb import ranking

    lam, speed = 12.0, 160 / 3.6
    allowed = assessment.assess(lam, 0.01, speed, track_class=6).governing.allowable_sagitta
    rec = synthetic(2000.0, spectrum=None, dips=[(500.0, lam, 1.6 * allowed, "both"), (1000.0, lam, allowed, "both"),
                                                  (1500.0, lam, 0.5 * allowed, "both")])
    table = screen(rec, speed, track_class=6).defects.set_index("chainage").sort_index()
    assert list(table["exact"]) == [True, True, False]
    assert not table["acceptable"].iloc[0] and table["allowable_speed"].iloc[0] < speed
    assert abs(table["utilisation"].iloc[1] - 1.0) <= ranking.BAND


def test_the_same_defects_judge_again_at_another_speed(screened):
    again = screened.at(V)
    pd.testing.assert_frame_equal(again.defects.drop(columns=["consistent"]),
                                  screened.defects.drop(columns=["consistent"]))
    faster = screened.at(250 * KMH)
    assert faster.speed == pytest.approx(250 * KMH) and len(faster.defects) == len(screened.defects)
    assert set(faster.defects.index) == set(screened.defects.index)  # no search, no fit: the same rows
    # the class's speed (80 mph for class 4 passengers) fails at 250 km/h: every dip is unacceptable there
    assert not faster.defects["acceptable"].any()
    assert any("screen again at this speed" in n for n in faster.notes)
    assert any(n.endswith("250 km/h.") for n in faster.notes) and not any(n.endswith(f"{V / KMH:.0f} km/h.")
                                                                          for n in faster.notes)
    assert screened.csv_text().splitlines()[1].startswith("m,,m,m")


def test_dips_shorter_than_the_band_are_searched_in_a_short_chord():
    """D1 barely shows a dip under 3 m: the short-wave search finds it, and a long dip's flanks in the short chord
    are not taken for dips of their own."""
    dips = [(300.0, 2.2, 0.004, "right"), (700.0, 12.0, 0.02, "both")]
    rec = synthetic(1000.0, 0.5, spectrum=None, dips=dips)
    s = screen(rec, 160 * KMH, track_class=6)
    table = s.defects.sort_values("chainage")
    assert table["chainage"].round(0).tolist() == [300.0, 700.0]
    short = table.iloc[0]
    assert short["rail"] == "right" and short["wavelength"] == pytest.approx(2.2, rel=0.02)
    assert "short-wave search" in short["note"] and s.short_threshold is not None
    assert limits.d1_mean_to_peak(2.2, 0.004) < s.threshold  # D1 alone would have missed it
    d1_only = screen(rec, 160 * KMH, track_class=6, short_waves=False)
    assert d1_only.defects["chainage"].round(0).tolist() == [700.0] and d1_only.short_threshold is None
    # the background's short waves set a floor under the short search's threshold, and the notes say what may hide
    noisy = screen(synthetic(2000.0, 0.25, seed=3), 120 * KMH)
    assert "may hide there" in noisy.short_threshold_text and noisy.short_threshold > 1e-3


def test_where_the_paper_model_does_not_hold_a_verdict_is_provisional_unless_asked():
    rec = synthetic(600.0, 0.25, spectrum=None, dips=[(300.0, 1.5, 0.0015, "both")])
    s = screen(rec, 160 * KMH)
    row = s.defects.iloc[0]
    assert row["model"] == "beam (provisional)" and not row["exact"] and "provisional" in row["note"]
    assert any("beam_verdicts=True" in n for n in s.notes)
