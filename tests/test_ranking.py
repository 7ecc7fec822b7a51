"""railnb.ranking: many dips judged off tables, against railnb.assessment.assess dip by dip; the tables it reads."""

import numpy as np
import pytest

from railnb import assessment, defect, design, export, limits, presets, ranking, shock_spectrum, track

KMH = 1 / 3.6


def _dips(count, seed):
    """Dips over the range a screening sees, every one in the paper's model's domain at its speed."""
    rng = np.random.default_rng(seed)
    lam = np.exp(rng.uniform(np.log(2.0), np.log(60.0), count))
    alpha = rng.uniform(0.002, 0.04, count)
    speed = rng.uniform(40.0, 300.0, count) * KMH
    rails = rng.choice(["both", "one"], count)
    return lam, alpha, speed, rails


@pytest.mark.parametrize("zeta, curve, track_class, reading", [
    (0.0, None, 6, "strictest"),
    (0.1, design.ILLUSTRATIVE_CURVE, 4, "strictest"),
    (0.2, None, None, "filtered"),
    (0.0, None, 9, "unfiltered"),
])
def test_the_tables_give_assess_verdicts(zeta, curve, track_class, reading):
    lam, alpha, speed, rails = _dips(40, seed=int(10 * zeta) + (track_class or 0))
    checked = 0
    for V in np.unique(np.round(speed / KMH, -1)) * KMH:  # a few line speeds, every dip at each
        r = ranking.Ranking(lam, rails, track_class=track_class, curve=curve, damping_ratio=zeta,
                            force_reading=reading)
        j = r.judge(alpha, V)
        for i in np.flatnonzero(j.model == "paper")[:6]:
            a = assessment.assess(lam[i], alpha[i], V, track_class=track_class, rails=rails[i], curve=curve,
                                  damping_ratio=zeta, force_reading=reading)
            assert a.model == "paper"
            assert j.utilisation[i] == pytest.approx(a.utilisation, rel=0.01)
            assert j.contact_force[i] == pytest.approx(a.criterion(assessment.WHEEL_FORCE).value, rel=0.01)
            if j.sure[i]:
                assert bool(j.acceptable[i]) == a.acceptable
            close = sorted(c.allowable_sagitta for c in a.criteria if np.isfinite(c.allowable_sagitta))
            if len(close) < 2 or close[1] > 1.02 * close[0]:
                assert j.governed_by[i] == a.governing.name
            checked += 1
    assert checked >= 30


def test_below_n_2_the_verdict_is_the_beam_models_and_provisional():
    r = ranking.Ranking([1.0, 20.0], track_class=9)
    j = r.judge([0.002, 0.002], 300 * KMH)
    assert list(j.model) == ["beam", "paper"] and not j.sure[0] and j.sure[1]
    assert j.frequency_ratio[0] < assessment.PAPER_MODEL_FROM_N <= j.frequency_ratio[1]
    # the paper's increment raised by the map's lowest ratio: more load than the paper's model alone
    paper = assessment.assess(1.0, 0.002, 300 * KMH, track_class=9, model="paper")
    assert j.contact_force[0] > paper.criterion(assessment.WHEEL_FORCE).value


def test_the_low_passed_grid_is_within_0_4_percent_from_n_2():
    c = presets.CASE_STUDY
    ratio = c.m_nsm / (c.m_nsm + c.m_track)
    cutoff = shock_spectrum.LOWPASS_CUTOFF * float(track.natural_period(c.h_track, c.m_nsm, c.m_track))
    n = np.exp(np.random.default_rng(3).uniform(np.log(2.0), np.log(defect.N_MAX), 24))
    for zeta in (0.0, 0.2):
        tabled = ranking._filtered_top(n, zeta, ratio, cutoff)
        exact = shock_spectrum.lowpassed_force_extremes(n, zeta, ratio, cutoff)[0]
        np.testing.assert_allclose(tabled, exact, rtol=0.004)


def test_a_dip_that_surely_passes_below_the_line_speed_is_allowed_it():
    r = ranking.Ranking([6.0, 15.0, 40.0], track_class=6)
    alpha = np.array([0.004, 0.008, 0.012])
    V = 160 * KMH
    calm = r.surely_pass_below(alpha, V, 5 * KMH)
    assert calm.any()
    for i in np.flatnonzero(calm):
        allowed = assessment.allowable_speed(r.wavelengths[i], alpha[i], track_class=6, speed_range=(5 * KMH, V))
        assert allowed.speed == pytest.approx(V)
    # a dip at its force limit does not surely pass
    lam = 6.0
    at_limit = assessment.assess(lam, 0.01, V).criterion(assessment.WHEEL_FORCE).allowable_sagitta
    assert not ranking.Ranking([lam]).surely_pass_below([at_limit], V, 5 * KMH)[0]


def test_bad_input_is_refused_with_the_parameter_named():
    with pytest.raises(ValueError, match=r"wavelengths \[m\].*0.5–500 m"):
        ranking.Ranking([0.2])
    with pytest.raises(ValueError, match="rails"):
        ranking.Ranking([5.0], rails="neither")
    with pytest.raises(ValueError, match=r"sagittas \[m\]"):
        ranking.Ranking([5.0]).judge([-0.001], 30.0)
    with pytest.raises(ValueError, match=r"speed \[m/s\]"):
        ranking.Ranking([5.0]).judge([0.001], 400 * KMH)


def test_the_shipped_d1_table_is_what_band_readings_give():
    t = export.read_csv(limits.D1_TABLE_FILE)
    lam, factor = t["wavelength"][1], t["d1_per_sagitta"][1]
    np.testing.assert_allclose(lam, limits.d1_table_wavelengths(), rtol=1e-14)
    pick = np.random.default_rng(0).choice(lam.size, 4, replace=False)  # the file cannot go stale unnoticed
    np.testing.assert_allclose(factor[pick], limits.band_readings(lam[pick]).max(axis=0), rtol=1e-12)
    mid = np.sqrt(lam[pick] * lam[pick + 1])  # between rows: within 2e-4
    np.testing.assert_allclose(limits.tabled_d1_factor(mid), limits.band_readings(mid).max(axis=0), rtol=2e-4)
    with pytest.raises(ValueError, match=r"wavelength \[m\]"):
        limits.tabled_d1_factor(0.1)
