"""railnb.limits: the table of limits, the dip in their quantities, and the verdicts."""

import re
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from railnb import _bandpass, limits
from railnb.limits import FRA_CHORDS, LIMITS

KMH = 1 / 3.6
IN = 0.0254


def dip(s, wavelength, sagitta):
    """The cosine dip (α/2)(1 − cos 2πs/λ) on 0 ≤ s ≤ λ, zero elsewhere, downwards positive."""
    s = np.asarray(s, dtype=float)
    inside = (s >= 0) & (s <= wavelength)
    return np.where(inside, sagitta / 2 * (1 - np.cos(2 * np.pi * s / wavelength)), 0.0)


# -- the table ---------------------------------------------------------------------------------


def test_every_row_has_value_unit_status_and_source():
    assert len(LIMITS) == len(set(LIMITS))
    for row in LIMITS:
        assert row.status in limits.STATUSES
        assert row.unit in ("m", "N", "m/s") and np.isfinite(row.value) and row.value > 0
        assert row.level and row.label.startswith(limits.status_label(row.status))
        assert row.source and row.read_in and row.printed and row.applies_to or row.speed_band is None


def _inches(printed):
    """'2 1/4 in' → 2.25, read from the rule's own print."""
    return float(sum(Fraction(part) for part in printed.removesuffix(" in").split()))


def test_fra_values_are_the_printed_inches_in_metres():
    fra = [r for r in LIMITS if r.rule.startswith("49 CFR") and r.unit == "m"]
    profile = [r for r in fra if "uniform profile" in r.quantity]
    assert len(profile) == 5 + 3 + 5 + 12 + 4
    # crosslevel on tangent (5 + 4); within 62 ft (5 + 4); short warp (213.63(b) 5, 213.331(a) 4, (b) 4 + 1)
    assert len(fra) - len(profile) == 9 + 9 + 14
    for row in fra:
        assert row.value == pytest.approx(_inches(row.printed) * IN, rel=1e-15)
        assert row.status == "verified"
        assert (row.chord in FRA_CHORDS.values()) if row in profile else (
            row.chord is None or row.chord in limits.FRA_BASES.values())
    speeds = [r for r in LIMITS if r.rule.startswith("49 CFR") and r.unit == "m/s"]
    assert len(speeds) == 2 * 5 + 4
    for row in speeds:
        assert row.value == pytest.approx(float(row.printed.removesuffix(" mph")) * 0.44704, rel=1e-15)


def test_fra_213_63_and_213_331_as_printed():
    # 49 CFR 213.63(a), 62-ft chord: 3, 2 3/4, 2 1/4, 2, 1 1/4 in for classes 1-5.
    for cls, inches in zip(range(1, 6), (3, 2.75, 2.25, 2, 1.25)):
        assert limits.fra_surface_limit(cls).value == pytest.approx(inches * IN)
    # 49 CFR 213.331(a): 31 / 62 / 124 ft for classes 6-9.
    table = {6: (1, 1, 1.75), 7: (1, 1, 1.5), 8: (0.75, 1, 1.25), 9: (0.5, 0.75, 1)}
    for cls, values in table.items():
        got = limits.fra_surface_limits(cls)
        assert list(got) == ["31 ft", "62 ft", "124 ft"]
        assert [round(v.value / IN, 4) for v in got.values()] == list(values)
    # (b): qualified cant deficiency above 5 in replaces the chords it lists.
    assert limits.fra_surface_limit(5, high_cant_deficiency=True).value == pytest.approx(1 * IN)
    assert limits.fra_surface_limit(4, FRA_CHORDS["31 ft"], high_cant_deficiency=True).value == pytest.approx(IN)
    b = limits.fra_surface_limits(6, high_cant_deficiency=True)
    assert b["124 ft"].value == pytest.approx(1.5 * IN) and b["31 ft"].value == pytest.approx(IN)


def test_fra_chords_are_feet():
    assert FRA_CHORDS["62 ft"] == pytest.approx(18.8976, abs=1e-12)
    assert FRA_CHORDS["31 ft"] * 2 == pytest.approx(FRA_CHORDS["62 ft"])
    assert FRA_CHORDS["124 ft"] == pytest.approx(2 * FRA_CHORDS["62 ft"])


@pytest.mark.parametrize("bad", [0, 10, -1, "3", 3.0, True, None])
def test_unknown_track_class_names_what_was_received_and_accepted(bad):
    with pytest.raises(ValueError, match=r"track_class must be an FRA track class, one of 1, 2, 3, 4, 5 "
                                         r"\(49 CFR 213.63\) or 6, 7, 8, 9 \(49 CFR 213.331\); got " +
                                         re.escape(repr(bad))):
        limits.fra_surface_limit(bad)


def test_chord_a_class_has_no_limit_for():
    with pytest.raises(ValueError, match=r"chord \[m\]: FRA class 3 has a surface limit for the chord\(s\) "
                                         r"62 ft \(18.8976 m\); got 37.7952"):
        limits.fra_surface_limit(3, FRA_CHORDS["124 ft"])
    with pytest.raises(ValueError, match=r"chord \[m\] must be a finite number"):
        limits.fra_surface_limit(3, -1.0)


def test_en13848_d1_limit_by_speed_band_with_status():
    edges = np.array([0, 80, 80.001, 120, 120.001, 160, 160.001, 230, 230.001, 300]) * KMH
    got = limits.en13848_d1_limit(edges)
    np.testing.assert_allclose(got.value * 1e3, [28, 28, 26, 26, 23, 23, 20, 20, 16, 16])
    assert got.status == "unsourced" and "check against the standard" in got.label
    assert "V ≤ 80 km/h" in got.applies_to and "230 < V ≤ 300 km/h" in got.applies_to
    one = limits.en13848_d1_limit(160 * KMH)
    assert isinstance(one.value, float) and float(one) == 0.023 and one.applies_to == "band D1, 120 < V ≤ 160 km/h, immediate action limit"


@pytest.mark.parametrize("speed, match", [
    (300.5 * KMH, r"speed \[m/s\] must be a finite number in \[0, 83.3333\]; got 83.47.*EN 13848-5 gives "
                  r"values for 0 <= V <= 300 km/h"),
    (-1.0, r"speed \[m/s\].*got -1.0"),
    (np.nan, r"speed \[m/s\].*got nan"),
])
def test_en13848_out_of_range_speed(speed, match):
    with pytest.raises(ValueError, match=match):
        limits.en13848_d1_limit(speed)


def test_wheel_force_limit_is_90kN_plus_q0_capped_by_speed():
    V = np.array([100, 160, 170, 200, 220, 250, 280, 300, 320, 400]) * KMH
    caps = np.array([200, 200, 190, 190, 180, 180, 170, 170, 160, 160]) * 1e3
    np.testing.assert_allclose(limits.wheel_force_limit(V, 150e3).value, caps)  # 240 kN > every cap
    np.testing.assert_allclose(limits.wheel_force_limit(V, 50e3).value, 140e3)  # 140 kN < every cap
    grid = limits.wheel_force_limit(V[:, None], np.array([50e3, 85e3, 110.3e3])[None, :])
    assert grid.value.shape == (10, 3)
    np.testing.assert_allclose(grid.value, np.minimum(90e3 + np.array([50e3, 85e3, 110.3e3]), caps[:, None]))
    lim = limits.wheel_force_limit(0.0, 0.0)
    assert lim.value == 90e3 and lim.status == "unsourced" and lim.unit == "N"
    with pytest.raises(ValueError, match=r"static_load \[N\]"):
        limits.wheel_force_limit(10.0, -1.0)


def test_bane_nor_joint_dip_tolerance():
    V = np.array([30, 40, 41, 80, 81, 120, 121, 160, 200, 300]) * KMH
    np.testing.assert_allclose(limits.bane_nor_joint_dip_limit(V).value * 1e3,
                               [2.0, 2.0, 1.2, 1.2, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5])
    assert limits.bane_nor_joint_dip_limit(V).status == "verified"


def test_limits_table_lists_rules_and_rejects_unknown():
    assert {r["rule"] for r in limits.limits_table()} == {
        "49 CFR 213.63", "49 CFR 213.331", "49 CFR 213.9", "49 CFR 213.307", "EN 13848-5", "EN 14363", "Bane NOR"}
    with pytest.raises(ValueError, match=r"rule must be one of .*'Bane NOR'.*got 'GMRT2141'"):
        limits.limits_table("GMRT2141")


# -- chord mid-ordinate ----------------------------------------------------------------------------


def sliding_chord(wavelength, sagitta, chord):
    """Mid-ordinates of a chord slid along the sampled dip, ends on samples.

    The step h = L/2k resolves both the chord (k ≥ 2000) and the dip (h ≤ λ/4000).
    """
    k = max(2000, int(np.ceil(chord / 2 / (wavelength / 4000))))
    h = chord / (2 * k)
    s = np.arange(-chord, wavelength + chord + h, h)
    eta = dip(s, wavelength, sagitta)
    m = eta[k:-k] - 0.5 * (eta[:-2 * k] + eta[2 * k:])
    return s[k:-k], m


@settings(max_examples=60, deadline=None)
@given(wavelength=st.floats(0.3, 300.0), chord=st.floats(0.5, 40.0))
def test_chord_midordinate_equals_a_chord_slid_over_the_sampled_dip(wavelength, chord):
    alpha = 0.01
    s, m = sliding_chord(wavelength, alpha, chord)
    closed = limits.chord_midordinate(wavelength, alpha, chord)
    # the grid step is L/4000 and may miss the exact centre by half a step
    assert np.max(np.abs(m)) == pytest.approx(closed, rel=2e-5, abs=1e-12)
    assert m[np.argmax(np.abs(m))] > 0  # downwards: the rail below the chord
    centred = m[np.argmin(np.abs(s - wavelength / 2))]  # the chord centred on the dip reaches it
    assert centred == pytest.approx(closed, rel=2e-5, abs=1e-12)
    assert np.min(m) >= -alpha / 2 - 1e-15  # an upward mid-ordinate never exceeds α/2


def test_chord_midordinate_limits_and_branches():
    L = FRA_CHORDS["62 ft"]
    lam = np.array([1.0, L / 2, L, L * (1 + 1e-12), 2 * L, 1000 * L])
    f = limits.chord_midordinate(lam, 1.0, L)
    np.testing.assert_allclose(f[:4], 1.0, rtol=1e-12)  # λ ≤ L: the whole sagitta; continuous at λ = L
    assert f[4] == pytest.approx(0.5)  # (1 − cos π/2)/2
    assert f[5] == pytest.approx(0.25 * (np.pi / 1000) ** 2, rel=1e-6)  # long dips: (π L/λ)²/4
    assert np.all(np.diff(f[3:]) < 0)
    grid = limits.chord_midordinate(np.array([5.0, 30.0])[:, None], np.array([0.001, 0.01]), np.array([[1.0], [9.0]]))
    assert grid.shape == (2, 2)
    with pytest.raises(ValueError, match=r"wavelength \[m\] must be a finite number in \(0, inf\); got 0.0"):
        limits.chord_midordinate(0.0, 0.01)
    with pytest.raises(ValueError, match=r"sagitta \[m\].*got -0.01"):
        limits.chord_midordinate(10.0, -0.01)


def test_chord_allowable_sagitta_is_the_inverse():
    lam = np.geomspace(0.5, 300, 50)
    for cls in (1, 4, 5):
        lim = limits.fra_surface_limit(cls)
        a = limits.chord_allowable_sagitta(lam, lim)
        np.testing.assert_allclose(limits.chord_midordinate(lam, a), lim.value, rtol=1e-12)


def test_fra_allowable_sagitta_meets_every_chord_and_touches_one():
    lam = np.geomspace(1.0, 300, 80)
    for cls in (2, 6, 9):
        allowed = limits.fra_allowable_sagitta(lam, cls)
        assert allowed.status == "verified"
        ratios = np.array([limits.chord_midordinate(lam, allowed.value, FRA_CHORDS[name]) / lim.value
                           for name, lim in limits.fra_surface_limits(cls).items()])
        assert np.all(ratios <= 1 + 1e-12)
        np.testing.assert_allclose(ratios.max(axis=0), 1.0, rtol=1e-12)


# -- the band-pass: what a recording car reports ----------------------------------------------------


def sampled_band(wavelength, sagitta, short, long, order, dx=0.01, pad=900.0):
    """The sampled dip in a long zero record, filtered forward and backward (scipy)."""
    s = np.arange(-pad, wavelength + pad, dx)
    eta = dip(s, wavelength, sagitta)
    sos = np.vstack([signal.butter(order, 1 / long, "highpass", fs=1 / dx, output="sos"),
                     signal.butter(order, 1 / short, "lowpass", fs=1 / dx, output="sos")])
    return s, signal.sosfiltfilt(sos, eta, padtype=None)


@pytest.mark.parametrize("band", ["D1", "D2"])
@pytest.mark.parametrize("wavelength", [0.8, 3.0, 10.0, 24.0, 40.0, 90.0, 200.0])
def test_filtered_dip_equals_sosfiltfilt_of_the_sampled_dip(band, wavelength):
    short, long = limits.BANDS[band]
    dx = 0.01 if band == "D1" else 0.05
    s, y = sampled_band(wavelength, 0.01, short, long, 4, dx=dx)
    closed = limits.filtered_dip(s, wavelength, 0.01, band)
    scale = np.max(np.abs(y))
    # a digital Butterworth (bilinear, prewarped) against the continuous one: close, not equal
    assert np.max(np.abs(closed - y)) < 2e-4 * scale + 1e-12
    assert limits.band_mean_to_peak(wavelength, 0.01, band) == pytest.approx(scale, rel=2e-4)


@pytest.mark.parametrize("order", [1, 2, 4])
def test_closed_form_equals_fft_with_the_same_response(order):
    """The same continuous H applied by FFT to the sampled dip (2 cm step, 1.3 km record):
    agreement to the sampling error of the reference (a few 1e-9 per unit sagitta)."""
    dx, n = 0.02, 2 ** 16
    s = (np.arange(n) - n // 2) * dx
    for wavelength in (2.0, 12.0, 35.0):
        eta = dip(s, wavelength, 1.0)
        k = np.fft.rfftfreq(n, dx)
        y = np.fft.irfft(np.fft.rfft(eta) * _bandpass.response(k, 3.0, 25.0, order), n)
        closed = limits.filtered_dip(s, wavelength, 1.0, "D1", order)
        assert np.max(np.abs(closed - y)) < 2e-8


def test_band_mean_to_peak_is_the_largest_magnitude_anywhere():
    lam = np.array([0.5, 5.0, 20.0, 28.0, 30.0, 60.0, 150.0])
    peak = limits.d1_mean_to_peak(lam, 1.0)
    for L, p in zip(lam, peak):
        x = np.linspace(-100, L + 100, 40001)
        dense = np.max(np.abs(limits.filtered_dip(x, L, 1.0)))
        assert dense <= p * (1 + 1e-12) and p - dense < 1e-6 * p
    np.testing.assert_allclose(limits.d1_mean_to_peak(lam, 0.004), 0.004 * peak, rtol=1e-12)  # linear


def test_the_peak_moves_from_the_middle_to_the_flanks_where_the_docstring_says():
    lam = np.array([28.5, 29.0, 81.0, 82.0])
    _, signed_d1, u_d1 = _bandpass.peak(lam[:2], 3.0, 25.0, 4)
    _, signed_d2, u_d2 = _bandpass.peak(lam[2:], 25.0, 70.0, 4)
    assert signed_d1[0] > 0 > signed_d1[1] and u_d1[0] < 1e-6 < u_d1[1]
    assert signed_d2[0] > 0 > signed_d2[1] and u_d2[0] < 1e-6 < u_d2[1]


def test_the_band_hides_what_it_does_not_pass():
    d1 = limits.d1_mean_to_peak(np.array([0.2, 5.0, 300.0]), 1.0)
    assert d1[0] < 0.1 and d1[2] < 0.001 < 0.7 < d1[1] < 1.0
    d2 = limits.d2_mean_to_peak(np.array([5.0, 50.0, 400.0]), 1.0)
    assert d2[1] > 2.5 * d2[0] and d2[1] > 100 * d2[2]


def test_order_and_band_are_checked():
    assert limits.d1_mean_to_peak(10.0, 1.0, order=2) != pytest.approx(limits.d1_mean_to_peak(10.0, 1.0, order=6),
                                                                       rel=1e-3)
    for bad in (0, 9, 2.0, True):
        with pytest.raises(ValueError, match=r"order \[-\] must be an integer in \[1, 8\]; got " + re.escape(repr(bad))):
            limits.d1_mean_to_peak(10.0, 1.0, order=bad)
    with pytest.raises(ValueError, match=r"band must be one of \['D1', 'D2', 'D3'\].*got 'D4'"):
        limits.band_mean_to_peak(10.0, 1.0, "D4")
    with pytest.raises(ValueError, match=r"band \[m\] must satisfy 0 < shortest < longest"):
        limits.band_mean_to_peak(10.0, 1.0, (25.0, 3.0))
    with pytest.raises(ValueError, match=r"wavelength \[m\] must be a finite number in \(0, 500\]; got 600.0"):
        limits.d1_mean_to_peak(600.0, 1.0)
    # a custom short band where the grid formula would overflow takes the cell-by-cell path
    custom = limits.band_mean_to_peak(40.0, 1.0, (0.05, 0.5))
    x = np.linspace(-2, 42, 88001)
    dense = np.max(np.abs(limits.filtered_dip(x, 40.0, 1.0, (0.05, 0.5))))
    assert dense <= custom < dense * (1 + 1e-4)


def test_en13848_allowable_sagitta_is_the_inverse():
    lam = np.geomspace(1.0, 200.0, 40)
    V = np.array([60.0, 250.0])[:, None] * KMH
    allowed = limits.en13848_allowable_sagitta(lam, V, convention="railnb")
    assert allowed.value.shape == (2, 40) and allowed.status == "unsourced"
    np.testing.assert_allclose(limits.d1_mean_to_peak(lam, allowed.value), limits.en13848_d1_limit(V).value *
                               np.ones((1, 40)), rtol=1e-10)
    # the default, the strictest reading: its D1 at that sagitta is the limit, every other reading's below it
    strict = limits.en13848_allowable_sagitta(lam[::8], V, convention="strictest")
    np.testing.assert_allclose(limits.d1_mean_to_peak(lam[::8], strict.value, convention="strictest"),
                               limits.en13848_d1_limit(V).value * np.ones((1, 5)), rtol=1e-10)
    assert np.all(strict.value <= allowed.value[:, ::8] * (1 + 1e-12)) and "strictest" in strict.reading


def test_bane_nor_allowable_sagitta():
    allowed = limits.bane_nor_allowable_sagitta(np.array([0.5, 1.0, 3.0]), 200 * KMH)
    np.testing.assert_allclose(limits.chord_midordinate(np.array([0.5, 1.0, 3.0]), allowed.value, 1.0), 0.5e-3)


# -- verdicts ------------------------------------------------------------------------------------


def test_compare_margin_and_verdict():
    lim = limits.en13848_d1_limit(200 * KMH)
    ok = limits.compare("D1", "D1 mean-to-peak", 0.015, lim)
    bad = limits.compare("D1", "D1 mean-to-peak", 0.025, lim)
    assert ok.margin == pytest.approx(0.005) and ok.passes is True and ok.status == "unsourced"
    assert ok.level == limits.LEVELS["EN 13848-5"] and "check against the standard" in ok.label
    assert bad.margin == pytest.approx(-0.005) and bad.passes is False
    many = limits.compare("D1", "D1", np.array([0.01, 0.03]), lim)
    assert list(many.passes) == [True, False]


def test_geometry_checks_flip_at_the_allowable_sagitta():
    lam, V = 12.0, 160 * KMH
    allowed = min(float(limits.en13848_allowable_sagitta(lam, V)), float(limits.fra_allowable_sagitta(lam, 6)),
                  float(limits.bane_nor_allowable_sagitta(lam, V)))
    below = limits.geometry_checks(lam, 0.999 * allowed, V, track_class=6, insulated_joint=True)
    above = limits.geometry_checks(lam, 1.001 * allowed, V, track_class=6, insulated_joint=True)
    assert all(c.passes for c in below) and not all(c.passes for c in above)
    assert len(below) == 2 + 3  # D1, Bane NOR, FRA 31/62/124 ft
    for c in below:
        assert c.status in limits.STATUSES and c.source and c.unit == "m" and c.level
        assert c.margin == pytest.approx(c.limit - c.value)
        # each criterion's own allowable sagitta: where its value meets its limit
        assert c.value / (0.999 * allowed) * c.allowable_sagitta == pytest.approx(c.limit, rel=1e-9)
    assert min(c.allowable_sagitta for c in below) == pytest.approx(allowed, rel=1e-9)
    # Bane NOR's joint tolerance applies at a joint only, as in assess (one rule)
    assert limits.BANE_NOR_CRITERION not in [c.name for c in limits.geometry_checks(lam, 0.001, V, track_class=6)]


def test_no_limit_leaves_without_its_status():
    results = [
        limits.fra_surface_limit(3), *limits.fra_surface_limits(8).values(), limits.en13848_d1_limit(30.0),
        limits.wheel_force_limit(30.0, 1e5), limits.bane_nor_joint_dip_limit(30.0),
        limits.fra_allowable_sagitta(10.0, 3), limits.en13848_allowable_sagitta(10.0, 30.0),
        limits.bane_nor_allowable_sagitta(10.0, 30.0),
    ]
    for r in results:
        assert isinstance(r, limits.LimitValue) and r.status in limits.STATUSES and r.source and r.rows
        assert all(row.status == "verified" for row in r.rows) == (r.status == "verified")


def test_status_labels():
    assert limits.status_label("verified") == "verified"
    assert "check against the standard" in limits.status_label("secondary")
    assert "not a standard" in limits.status_label("model")
    assert "check against the standard" in limits.status_label("unsourced")
    assert "not a standard's" in limits.status_label("illustrative")
    with pytest.raises(ValueError, match=r"status must be one of \('verified', 'secondary', 'unsourced', "
                                         r"'illustrative', 'model'\); got 'x'"):
        limits.status_label("x")


# -- readings of the band-pass's definition (railnb._bandpass.Reading) --------------------------


@pytest.mark.parametrize("wavelength", [1.0, 3.0, 10.0, 24.0, 40.0])
def test_sampled_zero_phase_reading_equals_the_closed_form(wavelength):
    # the −6 dB zero-phase reading is the closed form's filter: the sampled dip through scipy's
    # digital twin gives the same peak
    reading = _bandpass.Reading(4, "-6 dB", "zero")
    closed = float(limits.band_mean_to_peak(wavelength, 1.0, "D1"))
    assert _bandpass.sampled_peak(wavelength, 3.0, 25.0, reading) == pytest.approx(closed, rel=2e-4)


@pytest.mark.parametrize("edge", _bandpass.EDGES)
@pytest.mark.parametrize("phase", _bandpass.PHASES)
@pytest.mark.parametrize("order", [2, 5, 8])
def test_a_reading_puts_the_band_edges_at_its_level(order, edge, phase):
    # the filter's magnitude at the edge wavelengths: 1/2 (−6 dB) or 1/√2 (−3 dB), read off
    # the digital filters themselves at a fine step
    reading = _bandpass.Reading(order, edge, phase)
    short_c, long_c = _bandpass.cutoffs(3.0, 25.0, reading)
    dx = 0.01
    sos = np.vstack([signal.butter(order, 1 / long_c, "highpass", fs=1 / dx, output="sos"),
                     signal.butter(order, 1 / short_c, "lowpass", fs=1 / dx, output="sos")])
    _, h = signal.sosfreqz(sos, worN=[1 / 25.0, 1 / 3.0], fs=1 / dx)
    level = np.abs(h) ** (2 if phase == "zero" else 1)
    target = 0.5 if edge == "-6 dB" else 2 ** -0.5
    # each edge also feels the other edge's filter a little (3 m against 25 m: below 1e-3 at order 2)
    assert level == pytest.approx([target, target], rel=3e-3)


def test_sampled_peak_converges_in_its_sampling():
    for reading in (_bandpass.Reading(2, "-3 dB", "causal"), _bandpass.Reading(8, "-6 dB", "causal"),
                    _bandpass.Reading(5, "-3 dB", "zero")):
        for wavelength in (1.0, 7.0, 20.0, 60.0):
            fine = _bandpass.sampled_peak(wavelength, 3.0, 25.0, reading, points=1000)
            assert _bandpass.sampled_peak(wavelength, 3.0, 25.0, reading) == pytest.approx(fine, rel=2e-4)


def test_a_reading_is_checked():
    with pytest.raises(ValueError, match="reading.order"):
        _bandpass.check_reading(_bandpass.Reading(9, "-6 dB", "zero"))
    with pytest.raises(ValueError, match="reading.edge"):
        _bandpass.check_reading(_bandpass.Reading(4, "-4 dB", "zero"))
    with pytest.raises(ValueError, match="reading.phase"):
        _bandpass.check_reading(_bandpass.Reading(4, "-6 dB", "backward"))
    with pytest.raises(ValueError, match="Reading"):
        _bandpass.check_reading((4, "-6 dB", "zero", 1))
    with pytest.raises(ValueError, match=r"step \[m\] must be below"):
        _bandpass.sampled(np.zeros(10), 2.0, 3.0, 25.0, _bandpass.Reading())


# -- FRA as its text reads: a dip in one rail, the curve's cant deficiency, class speeds ---------------


def sliding_pair(wavelength, sagitta, base, dx=0.002):
    """The largest crosslevel difference between two points less than ``base`` apart, by brute
    force: every pair on a fine grid of the dip in one rail (the other rail straight)."""
    s = np.arange(-base - 1.0, wavelength + base + 1.0, dx)
    eta = dip(s, wavelength, sagitta)
    steps = int(np.floor(base / dx - 1e-9))  # "less than base apart"
    lags = sorted({*range(1, steps + 1, max(1, steps // 400)), steps})
    return max(np.max(np.abs(eta[k:] - eta[:eta.size - k])) for k in lags)


@settings(max_examples=25, deadline=None)
@given(wavelength=st.floats(1.0, 150.0), base=st.floats(2.0, 20.0))
def test_crosslevel_difference_equals_two_points_slid_over_the_sampled_dip(wavelength, base):
    brute = sliding_pair(wavelength, 0.01, base, dx=min(0.01, wavelength / 2000, base / 2000))
    assert limits.crosslevel_difference(wavelength, 0.01, base) == pytest.approx(brute, rel=2e-3, abs=1e-7)


def test_a_dip_in_one_rail_is_a_crosslevel_error():
    # the case: a 40 m dip on class 4 passes the profile up to 111 mm, crosslevel allows 1 1/4 in
    both = limits.fra_allowable_sagitta(40.0, 4)
    one = limits.fra_allowable_sagitta(40.0, 4, rails="one")
    assert round(float(both.value) * 1e3, 1) == 111.2 and float(one.value) == pytest.approx(1.25 * IN)
    checks = limits.geometry_checks(40.0, 0.046, 60 * KMH, track_class=4, rails="one")
    failing = [c.name for c in checks if not c.passes]
    assert failing == ["49 CFR 213.63 class 4, crosslevel on tangent", "49 CFR 213.63 class 4, crosslevel difference, 62 ft"]
    assert all(c.passes for c in limits.geometry_checks(40.0, 0.046, 60 * KMH, track_class=4))  # both rails
    # in a curve the tangent row gives way; the difference within 62 ft stays
    curved = limits.fra_limits(4, rails="one", curved=True)
    assert list(curved) == ["62 ft chord", "crosslevel difference, 62 ft"]
    # classes 6-9: the short warp within 10 ft on curved track (213.331(a))
    assert list(limits.fra_limits(7, rails="one", curved=True)) == [
        "31 ft chord", "62 ft chord", "124 ft chord", "crosslevel difference, 62 ft", "short warp, 10 ft"]
    assert limits.fra_limits(7, rails="one", curved=True)["short warp, 10 ft"].value == pytest.approx(1.125 * IN)
    with pytest.raises(ValueError, match=r"rails must be one of \('both', 'one'\).*got 'left'"):
        limits.fra_limits(4, rails="left")


def test_a_cant_deficiency_above_5_in_applies_the_tables_b():
    curve = {"cant_deficiency": 0.15, "h_cg": 1.8, "gauge": 1.5}  # 5.9 in
    at_5 = {c.name: c for c in limits.geometry_checks(10.0, 0.01, 100 * KMH, track_class=5, curve=curve)}
    assert at_5["49 CFR 213.63 class 5, 62 ft chord"].limit == pytest.approx(1.0 * IN)  # not 1 1/4 in
    assert at_5["49 CFR 213.63 class 5, 31 ft chord"].limit == pytest.approx(1.0 * IN)
    below = {c.name: c for c in limits.geometry_checks(10.0, 0.01, 100 * KMH, track_class=5,
                                                       curve={**curve, "cant_deficiency": 0.12})}
    assert below["49 CFR 213.63 class 5, 62 ft chord"].limit == pytest.approx(1.25 * IN)
    # a one-rail dip there: 213.63(b)'s short warp within 10 ft, 1 1/2 in
    one = limits.fra_limits(5, rails="one", curved=True, cant_deficiency=0.15)
    assert one["short warp, 10 ft"].value == pytest.approx(1.5 * IN)
    # class 8 above 7 in: the short warp of 213.331(b)'s footnote, 3/4 in
    assert limits.fra_limits(8, rails="one", curved=True, cant_deficiency=0.19)["short warp, 10 ft"].value == \
        pytest.approx(0.75 * IN)
    assert limits.fra_limits(8, rails="one", curved=True, cant_deficiency=0.15)["short warp, 10 ft"].value == \
        pytest.approx(1.0 * IN)


def test_fra_class_speeds_as_printed():
    freight = [limits.fra_class_speed(c, "freight").value / 0.44704 for c in range(1, 10)]
    passenger = [limits.fra_class_speed(c, "passenger").value / 0.44704 for c in range(1, 10)]
    assert np.allclose(freight, [10, 25, 40, 60, 80, 110, 125, 160, 220])
    assert np.allclose(passenger, [15, 30, 60, 80, 90, 110, 125, 160, 220])
    assert limits.fra_class_speed(5).status == "verified" and "213.9" in limits.fra_class_speed(5).source
    with pytest.raises(ValueError, match=r"traffic must be one of \('passenger', 'freight'\).*got 'mixed'"):
        limits.fra_class_speed(4, "mixed")


# -- EN 13848-5 D1: the strictest of the plausible readings ------------------------------------------


def test_the_plausible_readings_and_the_strictest():
    assert len(limits.PLAUSIBLE_READINGS) == 28 and limits.RAILNB_READING in limits.PLAUSIBLE_READINGS
    lam = np.array([2.0, 5.0, 20.0, 25.0])
    table = limits.band_readings(lam)
    assert table.shape == (28, 4)
    strict = limits.strictest_band_value(lam, 0.01)
    np.testing.assert_allclose(strict.value, 0.01 * table.max(axis=0))
    np.testing.assert_allclose(strict.lowest, 0.01 * table.min(axis=0))
    np.testing.assert_allclose(strict.railnb, limits.d1_mean_to_peak(lam, 0.01), rtol=2e-5)
    # at 20-25 m the readings part by tens of per cent: railnb's reading is not the strictest
    assert np.all(strict.value[2:] > 1.25 * strict.railnb[2:])
    # each reading's value is the sampled dip through that reading's filter
    for reading in (limits.PLAUSIBLE_READINGS[0], limits.PLAUSIBLE_READINGS[-1], _bandpass.Reading(3, "-3 dB", "zero")):
        assert limits.band_mean_to_peak(20.0, 1.0, reading=reading) == pytest.approx(
            _bandpass.sampled_peak(20.0, 3.0, 25.0, reading), rel=2e-4)
    one = limits.strictest_band_value(25.0, 0.01)
    assert one.reading in limits.PLAUSIBLE_READINGS and "railnb's reading of the filter" in one.text
    with pytest.raises(ValueError, match=r"convention must be 'strictest'.*got 'loose'"):
        limits.d1_mean_to_peak(10.0, 0.01, convention="loose")
    with pytest.raises(ValueError, match=r"readings must hold at least one"):
        limits.band_readings(10.0, readings=())


def test_the_verdict_takes_the_strictest_reading_and_says_so():
    (d1,) = [c for c in limits.geometry_checks(22.0, 0.01, 250 * KMH) if c.name == limits.D1_CRITERION]
    assert d1.value == pytest.approx(float(limits.strictest_band_value(22.0, 0.01).value))
    assert d1.value > 1.2 * float(limits.d1_mean_to_peak(22.0, 0.01))
    assert "strictest of 28" in d1.reading and "railnb's reading of the filter" in d1.label
    (own,) = [c for c in limits.geometry_checks(22.0, 0.01, 250 * KMH, convention="railnb")
              if c.name == limits.D1_CRITERION]
    assert own.value == pytest.approx(float(limits.d1_mean_to_peak(22.0, 0.01)))


def test_all_readings_at_once_are_each_reading_of_the_sampled_dip():
    # the frequency-domain batch (railnb._bandpass.reading_peaks) against the dip filtered sample by sample
    for wavelength in (1.0, 4.0, 24.0, 55.0):
        batch = limits.band_readings(wavelength)
        for reading, value in zip(limits.PLAUSIBLE_READINGS[::5], batch[::5]):
            assert value == pytest.approx(_bandpass.sampled_peak(wavelength, 3.0, 25.0, reading, points=400), rel=3e-5)
    own = limits.PLAUSIBLE_READINGS.index(limits.RAILNB_READING)
    lam = np.geomspace(1.0, 70.0, 12)
    np.testing.assert_allclose(limits.band_readings(lam)[own], limits.d1_mean_to_peak(lam, 1.0), rtol=2e-5)


def test_only_the_readings_with_their_edges_at_minus_3_db_are_ever_the_strictest():
    # over 0.5-300 m, in D1 and D2: what the strictest reading is made of (the −6 dB readings
    # give the spread's lower end)
    lam = np.geomspace(0.5, 300.0, 200)
    minus3 = [i for i, r in enumerate(limits.PLAUSIBLE_READINGS) if r.edge == "-3 dB"]
    for band in ("D1", "D2"):
        table = limits.band_readings(lam, band)
        np.testing.assert_array_equal(table[minus3].max(axis=0), table.max(axis=0))
