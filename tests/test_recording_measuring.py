"""railnb.recording.measuring: the measuring system's operators, the fit of a dip in the measured domain,
and the search for every isolated dip of a recording."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railnb import _bandpass, limits
from railnb.recording import (Recording, find_defects, fit_dip, measure, measured_dip, measurement, measuring,
                              searched_signal, synthetic, wavelength_bounds)

CHORD_62FT = ("chord", limits.FRA_CHORDS["62 ft"])  # 18.8976 m
CAUSAL = ("D1", _bandpass.Reading(2, "-3 dB", "causal"))


def dip(x, centre, wavelength, sagitta):
    u = x - centre
    return np.where(np.abs(u) < wavelength / 2, 0.5 * sagitta * (1 + np.cos(2 * np.pi * u / wavelength)), 0.0)


# -- the operators on a cosine dip ------------------------------------------------------------------


def test_the_raw_dip_is_the_papers_cosine():
    u = np.linspace(-6.0, 6.0, 97)
    np.testing.assert_allclose(measured_dip(u, 10.0, 0.01), dip(u, 0.0, 10.0, 0.01), atol=1e-18)
    assert measured_dip(0.0, 10.0, 0.01) == pytest.approx(0.01)


@settings(max_examples=60, deadline=None)
@given(wavelength=st.floats(0.5, 120.0), chord=st.floats(1.0, 40.0))
def test_the_chord_signal_peaks_at_limits_chord_midordinate(wavelength, chord):
    # m(x) = η(x) − [η(x − L/2) + η(x + L/2)]/2, largest at the centre: the closed form of limits
    u = np.linspace(-wavelength / 2 - chord, wavelength / 2 + chord, 4001)
    m = measured_dip(u, wavelength, 1.0, ("chord", chord))
    assert measured_dip(0.0, wavelength, 1.0, ("chord", chord)) == pytest.approx(
        limits.chord_midordinate(wavelength, 1.0, chord), rel=1e-12)
    assert np.abs(m).max() <= limits.chord_midordinate(wavelength, 1.0, chord) * (1 + 1e-12)


@pytest.mark.parametrize("wavelength", [1.0, 5.0, 10.0, 24.0, 40.0])
def test_the_band_passed_dip_is_the_closed_form_of_limits(wavelength):
    u = np.linspace(-60.0, 60.0, 241)
    np.testing.assert_allclose(measured_dip(u, wavelength, 0.01, "D1"),
                               limits.filtered_dip(u + wavelength / 2, wavelength, 0.01, "D1"), atol=1e-15)
    peak = np.abs(measured_dip(np.linspace(-80, 80, 64001), wavelength, 1.0, "D1")).max()
    assert peak == pytest.approx(limits.band_mean_to_peak(wavelength, 1.0, "D1"), rel=1e-6)


@pytest.mark.parametrize("reading", [_bandpass.Reading(4, "-3 dB", "zero"), _bandpass.Reading(2, "-6 dB", "causal"),
                                     _bandpass.Reading(6, "-3 dB", "causal")])
@pytest.mark.parametrize("wavelength", [2.0, 8.0, 20.0])
def test_every_reading_of_the_band_against_the_digital_filter_of_a_fine_sampling(reading, wavelength):
    # closed form at the reading's cut-offs (zero phase) or the sampled filter (causal), against
    # _bandpass.sampled on a dip sampled at 1 cm; and its peak against _bandpass.sampled_peak
    step = 0.01
    x = np.arange(-160.0, 160.0, step)
    reference = _bandpass.sampled(dip(x, 0.0, wavelength, 1.0), step, 3.0, 25.0, reading, pad=0.0)
    ours = measured_dip(x, wavelength, 1.0, ("D1", reading))
    assert np.abs(ours - reference).max() <= 2e-3 * np.abs(reference).max()
    assert np.abs(ours).max() == pytest.approx(_bandpass.sampled_peak(wavelength, 3.0, 25.0, reading), rel=2e-3)


# -- the operators on a sampled signal --------------------------------------------------------------


def test_measure_on_samples_is_the_operator_on_the_dip():
    step = 0.25
    x = np.arange(-100.0, 100.0, step)
    eta = dip(x, 0.3, 7.0, 0.01)
    # the sampled filters against the continuous dip: bilinear twins agree to 3e-3 of the peak in zero
    # phase, to 1e-2 causal (its phase warps more at 1/28 of the short edge's wavelength per step)
    for measured, tolerance in (("raw", 0.0), (CHORD_62FT, 5e-4), ("D1", 3e-3), (CAUSAL, 1e-2)):
        got = measure(eta, step, measured)
        want = measured_dip(x - 0.3, 7.0, 0.01, measured)
        assert np.abs(got - want).max() <= tolerance * 0.01, measured
    np.testing.assert_array_equal(measure(eta, step, "D1"), _bandpass.sampled(eta, step, 3.0, 25.0,
                                                                              _bandpass.Reading()))


@pytest.mark.parametrize("measured", ["D1", "D2", CHORD_62FT, CAUSAL])
def test_no_operator_reaches_across_a_gap(measured):
    rng = np.random.default_rng(5)
    eta = rng.normal(0.0, 1e-3, 3000)
    segments = ((0, 1000), (1000, 1003), (1003, 3000))
    before = measure(eta, 0.25, measured, segments)
    eta[1000:] += dip(np.arange(2000) * 0.25, 10.0, 12.0, 0.05)  # a deep dip right after the gap
    after = measure(eta, 0.25, measured, segments)
    np.testing.assert_array_equal(after[:1000], before[:1000])
    np.testing.assert_array_equal(measure(eta[:1000], 0.25, measured), before[:1000])


def test_measure_refuses_what_it_cannot_do():
    with pytest.raises(ValueError, match=r"step \[m\] must be a finite number in \(0, inf\); got 0.0"):
        measure(np.zeros(10), 0.0, "D1")
    with pytest.raises(ValueError, match=r"step \[m\] must be below 1\.5"):
        measure(np.zeros(10), 2.0, "D1")
    with pytest.raises(ValueError, match=r"segments must be index ranges 0 <= start < stop <= 10; got \(5, 12\)"):
        measure(np.zeros(10), 0.25, "raw", [(0, 5), (5, 12)])
    with pytest.raises(ValueError, match="values must be 1-D"):
        measure(np.zeros((2, 5)), 0.25, "raw")
    with pytest.raises(ValueError, match=r"values \[m\] must be a finite number"):
        measure([0.0, np.nan], 0.25, "raw")
    with pytest.raises(ValueError, match=r"wavelength \[m\] must be a finite number in \(0, 500\]"):
        measured_dip(0.0, 600.0, 0.01, "D1")


def test_the_searched_signal_and_the_default_bounds():
    rec = synthetic(600.0, spectrum=None, dips=[(300.0, 10.0, 0.01, "left")])
    np.testing.assert_array_equal(searched_signal(rec)["left"], measure(rec.left, rec.step, "D1"))
    chord = synthetic(600.0, spectrum=None, dips=[(300.0, 10.0, 0.01, "left")], measured=CHORD_62FT)
    assert searched_signal(chord)["left"] is chord.left
    assert wavelength_bounds("raw", 0.5) == (2.0, 60.0)
    assert wavelength_bounds("D2", 0.25) == pytest.approx((25 / 3, 168.0))


# -- the fit of one dip -----------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(measured=st.sampled_from(["raw", "D1", CHORD_62FT, CAUSAL]), wavelength=st.floats(4.0, 24.0),
       sagitta=st.floats(0.002, 0.03), offset=st.floats(0.0, 0.25))
def test_a_dip_on_a_clean_line_comes_back(measured, wavelength, sagitta, offset):
    # every operator, a centre between samples: centre to 1 cm, λ and α to 0.2 % (to 0.5 % and 1 % for the
    # band's sampled filters, whose twins differ from the closed form the fit uses by up to 3e-3 and 1e-2)
    rec = synthetic(400.0, spectrum=None, dips=[(200.0 + offset, wavelength, sagitta, "right")], measured=measured)
    f = fit_dip(rec, "right", 201.0, within=3.0)
    tolerance = {"raw": 2e-3, "chord": 2e-3, "D1": 5e-3}[rec.measured.name] * (2 if measured == CAUSAL else 1)
    assert f.centre == pytest.approx(200.0 + offset, abs=0.01 if measured != CAUSAL else 0.03)
    assert f.wavelength == pytest.approx(wavelength, rel=tolerance)
    assert f.sagitta == pytest.approx(sagitta, rel=tolerance)
    assert f.residual <= tolerance * sagitta
    assert f.identifiable and f.note == ""
    assert f.wavelength_range[0] <= wavelength <= f.wavelength_range[1]


def test_a_dip_below_the_band_is_not_identifiable_and_its_range_holds_the_truth():
    # 1.6 m in D1: the band shows the filter's kernel times α λ/2; the sagitta of each λ follows that area
    rec = synthetic(400.0, spectrum=None, dips=[(200.0, 1.6, 0.02, "left")], measured="D1")
    f = fit_dip(rec, "left", 200.0)
    assert not f.identifiable and "D1 shows dips from" in f.note and "outside band D1" in f.note
    low, high = f.wavelength_range
    assert low < 1.6 < high and high / low > 1.5
    lam, alpha = f.consistent
    np.testing.assert_allclose(alpha * lam, 0.02 * 1.6, rtol=0.15)  # the dip's area, not its depth


@pytest.mark.parametrize("spectrum", [None, "German low disturbance"])
def test_a_dip_longer_than_the_band_is_not_identifiable_and_its_range_holds_the_truth(spectrum):
    rec = synthetic(600.0, spectrum=spectrum, dips=[(300.0, 35.0, 0.03, "left")], measured="D1", seed=4)
    f = fit_dip(rec, "left", 300.0, within=3.0)
    assert not f.identifiable and "outside band D1 (3–25 m)" in f.note
    assert f.wavelength_range[0] <= 35.0 <= f.wavelength_range[1]
    lam, alpha = f.consistent
    k = np.argmin(np.abs(np.log(lam / 35.0)))
    assert alpha[k] == pytest.approx(0.03, rel=0.02 if spectrum is None else 0.5)


@pytest.mark.parametrize("wavelength", [limits.FRA_CHORDS["62 ft"] / 2, limits.FRA_CHORDS["62 ft"] / 4])
def test_a_dip_at_a_chords_zero_is_still_resolved(wavelength):
    # the chord's transfer function 1 − cos(πL/λ) vanishes at λ = L/2 and L/4 for a sinusoid, but the chord
    # centred on an isolated dip reads α for every λ ≤ L, and the dip with its two half-depth copies L/2 away
    # gives λ: railnb reports what it finds, identifiable (for a sinusoid λ would be lost there)
    rec = synthetic(400.0, spectrum=None, dips=[(200.0, wavelength, 0.012, "left")], measured=CHORD_62FT)
    f = fit_dip(rec, "left", 200.0)
    assert f.identifiable
    assert f.wavelength == pytest.approx(wavelength, rel=2e-3) and f.sagitta == pytest.approx(0.012, rel=2e-3)
    lowest, highest = measuring._resolution(rec.measured, rec.step, *wavelength_bounds(rec.measured, rec.step))
    assert (highest / lowest).max() < measuring.RESOLVED  # and so does every λ of the grid


def test_what_each_operator_resolves():
    step = 0.25
    for measured, unresolved in (("raw", []), (CHORD_62FT, []), ("D1", [1.0, 1.5, 2.0])):
        m = measurement(measured)
        bounds = wavelength_bounds(m, step)
        lam = measuring._bank(m, step, *bounds).wavelengths
        lowest, highest = measuring._resolution(m, step, *bounds)
        ratio = highest / lowest
        for value in unresolved:
            assert ratio[np.argmin(np.abs(lam - value))] > measuring.RESOLVED, (measured, value)
        inside = (lam >= 4.0) & (lam <= 50.0)
        assert (ratio[inside] <= measuring.RESOLVED).all(), measured


@pytest.mark.parametrize("measured, scatter", [("raw", 0.15), ("D1", 0.2), (CHORD_62FT, 0.2)])
def test_on_a_random_background_the_consistent_range_holds_the_truth(measured, scatter):
    # German low disturbance (σ 2.1 mm raw, 0.9 mm in D1, 2.2 mm under the 62-ft chord), 20 mm dips of
    # 6-20 m: the fit scatters by up to `scatter`, the λ consistent with the data hold the truth
    cases = [(6.0, 0.02), (12.0, 0.02), (20.0, 0.02)]
    held, fits = 0, 0
    for seed in range(6):
        for wavelength, sagitta in cases:
            rec = synthetic(500.0, dips=[(250.3, wavelength, sagitta, "left")], measured=measured, seed=seed)
            f = fit_dip(rec, "left", 250.3, within=2.0)
            fits += 1
            held += f.wavelength_range[0] <= wavelength <= f.wavelength_range[1]
            assert f.centre == pytest.approx(250.3, abs=1.0)
            assert f.wavelength == pytest.approx(wavelength, rel=2 * scatter)
            assert f.sagitta == pytest.approx(sagitta, rel=2 * scatter)
    assert held >= 0.9 * fits


# -- finding every dip --------------------------------------------------------------------------------

DIPS = [(400.0, 6.0, 0.015, "left"), (1100.0, 12.0, 0.02, "right"), (1800.0, 9.0, 0.018, "both"),
        (2600.0, 20.0, 0.025, "left"), (3300.0, 4.0, 0.012, "both"), (4100.0, 15.0, 0.022, "right")]


@pytest.mark.parametrize("measured, threshold", [("raw", 0.004), ("D1", 0.004), (CHORD_62FT, 0.009)])
@pytest.mark.parametrize("spectrum", [None, "German low disturbance"])
def test_every_dip_is_found_once_fitted_and_both_rails_merged(measured, threshold, spectrum):
    rec = synthetic(4500.0, dips=DIPS, measured=measured, spectrum=spectrum, seed=11)
    table = find_defects(rec, threshold)
    assert len(table) == len(DIPS), table[["chainage", "rail", "wavelength", "sagitta"]]
    clean = spectrum is None
    for (centre, wavelength, sagitta, rail), row in zip(DIPS, table.itertuples()):
        assert row.rail == rail
        assert row.chainage == pytest.approx(centre, abs=0.01 if clean else 1.0)
        assert row.wavelength == pytest.approx(wavelength, rel=5e-3 if clean else 0.3)
        assert row.sagitta == pytest.approx(sagitta, rel=5e-3 if clean else 0.3)
        assert row.wavelength_low <= wavelength * (1 + 1e-9) and row.wavelength_high >= wavelength * (1 - 1e-9)
    if clean:  # every λ here inside D1 and resolved by each operator
        assert table["identifiable"].all()
    assert table.attrs["units"]["sagitta"] == "m" and table.attrs["threshold"] == threshold


def test_a_dip_and_its_side_lobes_are_one_defect():
    rec = synthetic(1000.0, spectrum=None, dips=[(500.0, 8.0, 0.03, "left")], measured="D1")
    b = rec.left
    lobes = b < -0.1 * b.max()
    assert lobes.any()  # the band's lobes of the other sign, and its ringing, reach 10 % of the peak
    table = find_defects(rec, 0.05 * b.max())
    assert len(table) == 1 and table["chainage"].iloc[0] == pytest.approx(500.0, abs=1e-3)


def test_a_hump_is_not_a_dip():
    rec = Recording.from_arrays(np.arange(4000) * 0.25, left=-dip(np.arange(4000) * 0.25, 500.0, 10.0, 0.02))
    table = find_defects(rec, 0.004)
    assert table.empty and table.attrs["humps_left_out"] == 1


def test_a_dip_next_to_a_gap_is_fitted_from_its_own_segment():
    rec = synthetic(1200.0, dips=[(500.0, 10.0, 0.02, "left"), (560.0, 10.0, 0.02, "left")], seed=2)
    keep = (rec.chainage < 506.0) | (rec.chainage >= 556.0)  # 50 m of samples missing right after the dip
    gapped = Recording.from_arrays(rec.chainage[keep], rec.left[keep], rec.right[keep])
    assert len(gapped.segments) == 2
    whole = find_defects(rec, 0.004)
    table = find_defects(gapped, 0.004)
    near = table[(table["chainage"] > 490) & (table["chainage"] < 510)]
    assert len(near) == 1
    assert near["sagitta"].iloc[0] == pytest.approx(0.02, rel=0.3)
    assert near["segment"].iloc[0] == 0
    # the band-passed level before the gap does not see the samples after it
    after = gapped.left.copy()
    after[gapped.segments[1][0]:] += 0.05
    changed = Recording.from_arrays(gapped.chainage, after, gapped.right)
    a, b = gapped.segments[0]
    np.testing.assert_array_equal(searched_signal(changed)["left"][a:b], searched_signal(gapped)["left"][a:b])
    assert len(whole) >= 2


def test_find_defects_refuses_what_it_cannot_do():
    rec = synthetic(400.0, spectrum=None, dips=[(200.0, 10.0, 0.01, "left")])
    with pytest.raises(ValueError, match=r"threshold \[m\] must be a finite number in \(0, inf\); got 0.0"):
        find_defects(rec, 0.0)
    with pytest.raises(ValueError, match=r"both_within \[-\] must be a finite number in \[0, 1\]"):
        find_defects(rec, 0.001, both_within=2.0)
    with pytest.raises(ValueError, match="rail must be one of the rails recorded"):
        find_defects(rec, 0.001, rails=["middle"])
    with pytest.raises(ValueError, match=r"wavelengths\[0\] \[m\] must be a finite number in \(0.5, inf\)"):
        find_defects(rec, 0.001, wavelengths=(0.4, 30.0))
    with pytest.raises(ValueError, match="rec must be a railnb.recording.Recording"):
        find_defects({"left": []}, 0.001)
    with pytest.raises(ValueError, match=r"near \[m\] must be a finite number in \[0, 399.75\]"):
        fit_dip(rec, "left", 500.0)


@pytest.mark.parametrize("spectrum", [None, "German low disturbance"])
def test_two_dips_closer_than_the_join_are_two_defects(spectrum):
    # 28 m apart, their D1 marks are one group (the join is D1's 25 m long edge): one dip is fitted, taken out
    # of the signal, and the other fitted from what is left
    dips = [(500.0, 12.0, 0.02, "left"), (528.0, 6.0, 0.02, "left")]
    rec = synthetic(1000.0, dips=dips, spectrum=spectrum, seed=3)
    table = find_defects(rec, 0.004)
    assert len(table) == 2
    clean = spectrum is None
    for (centre, wavelength, sagitta, _), row in zip(dips, table.itertuples()):
        assert row.chainage == pytest.approx(centre, abs=0.01 if clean else 1.0)
        assert row.wavelength == pytest.approx(wavelength, rel=5e-3 if clean else 0.3)
        assert row.sagitta == pytest.approx(sagitta, rel=5e-3 if clean else 0.3)


def test_a_fitted_dip_is_shown_beside_its_data_in_the_measured_domain():
    from railnb.recording import dip_view

    # raw, with a slope under the dip: the fit's level and slope come off the data, not the dip
    x = np.arange(4000) * 0.25
    rec = Recording.from_arrays(x, left=dip(x, 500.0, 12.0, 0.008) + 1e-4 * (x - 500.0) + 0.003)
    v = dip_view(rec, "left", 500.0, 12.0, 0.008)
    assert v.residual < 1e-9 and v.fitted.max() == pytest.approx(0.008)
    assert v.chainage[0] == pytest.approx(500.0 - 6.0 - 12.0, abs=0.25) and v.fitted_over.sum() < v.chainage.size
    # in D1 the dip is shown through the band (with its side lobes), and no baseline is taken
    d1 = synthetic(1000.0, spectrum=None, dips=[(500.0, 12.0, 0.008, "left")], measured="D1")
    w = dip_view(d1, "left", 500.0, 12.0, 0.008)
    assert w.fitted.min() < 0 < w.fitted.max() < 0.008 and w.residual < 1e-4 * 0.008
    with pytest.raises(ValueError, match=r"centre \[m\]"):
        dip_view(rec, "left", 2000.0, 12.0, 0.008)
