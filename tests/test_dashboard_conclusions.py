"""Notebook 05's dashboard, headless: three tracks that differ in their bed layers, both forces and
the track's acceleration against speed, each line railnb's physics."""


import numpy as np
import pytest

from railnb import defect, design, dynamics, track, units
from railnb.dashboards import _controls
from railnb.dashboards.conclusions import (
    BED_LAYERS,
    CONTACT_SPEEDS_KMH,
    SPEEDS_KMH,
    VARIANTS,
    ConclusionsDashboard,
    variant_values,
)
from railnb.presets import CASE_STUDY as CS, LAYER_NAMES


DASHBOARD = ConclusionsDashboard  # conftest's `d`: freshly built for each test


def test_the_softer_and_stiffer_tracks_change_the_bed_layers_and_m_track_follows(d):
    """Ballast and subgrade ÷f_bed and ×f_bed, pad and sleeper as set; h_TRACK and m_TRACK by Eq. (3), (8)."""
    d.set(bed_factor=3.0, rail_pad=400.0, m0=300.0)
    v = d.values()
    tracks = d.tracks()
    for name, ts in zip(VARIANTS, tracks):
        layers = variant_values(v, name)
        scale = {"softer": 1 / 3.0, "as set": 1.0, "stiffer": 3.0}[name]
        for layer in LAYER_NAMES:
            assert layers[layer] == pytest.approx(v[layer] * (scale if layer in BED_LAYERS else 1.0), rel=1e-15)
        p = design.track_properties([units.kn_per_mm_to_n_per_m(layers[k]) for k in LAYER_NAMES],
                                    units.tonne_to_kg(v["m_nsm"]), m0=300.0)
        assert ts.h_track == pytest.approx(p.h_track, rel=1e-12)
        assert ts.m_track == pytest.approx(p.m_track, rel=1e-12)
        assert ts.natural_period == pytest.approx(p.natural_period, rel=1e-12)
    soft, mid, stiff = tracks
    assert soft.h_track < mid.h_track < stiff.h_track
    assert soft.m_track > mid.m_track > stiff.m_track  # m_TRACK ∝ ρ^(-1/4): not a fixed mass
    assert soft.natural_period > mid.natural_period > stiff.natural_period
    assert mid == _controls.track_state(v, CS)


def test_every_line_is_railnbs_physics(d):
    d.set(wavelength=3.0, sagitta=2.0, m_nsm=1.4, Q=95.0, bed_factor=2.5, subgrade=80.0)
    v = d.values()
    lam, alpha, Q = 3.0, 2e-3, 95e3
    V, Vc = units.kmh_to_ms(SPEEDS_KMH), units.kmh_to_ms(CONTACT_SPEEDS_KMH)
    for ts, line, contact, acc in zip(d.tracks(), d.lines, d.contact_lines, d.acc_lines):
        args = (lam, alpha, ts.h_track, ts.m_nsm, ts.m_track)
        np.testing.assert_allclose(line.get_xdata(), SPEEDS_KMH)
        np.testing.assert_allclose(line.get_ydata(), 100 * dynamics.peak_track_force_increment(V, *args) / Q,
                                   rtol=1e-12)
        np.testing.assert_allclose(contact.get_xdata(), CONTACT_SPEEDS_KMH)
        np.testing.assert_allclose(contact.get_ydata(), 100 * dynamics.peak_contact_force_increment(Vc, *args) / Q,
                                   rtol=1e-12)
        n = dynamics.frequency_ratio(V, lam, ts.natural_period)
        expected = alpha * ts.mass_ratio * (2 * np.pi * V / lam) ** 2 * defect.peak_acceleration_factor(n)[0]
        np.testing.assert_allclose(acc.get_ydata(), expected / units.G, rtol=1e-12)
    # The markers and the read-out: exactly at the slider's speed, not the nearest grid point.
    d.set(speed=233.0)
    here = d.at_speed()
    V = units.kmh_to_ms(233.0)
    for ts, marker, h in zip(d.tracks(), d.markers, here):
        F = dynamics.peak_track_force_increment(V, lam, alpha, ts.h_track, ts.m_nsm, ts.m_track)
        P = dynamics.peak_contact_force_increment(V, lam, alpha, ts.h_track, ts.m_nsm, ts.m_track)
        assert h["contact"] == pytest.approx(100 * P / Q, rel=1e-12)
        assert h["z"] == pytest.approx(dynamics.peak_track_deflection(V, lam, alpha, ts.h_track, ts.m_nsm, ts.m_track),
                                       rel=1e-12)
        assert marker.get_xdata()[0] == 233.0
        assert marker.get_ydata()[0] == pytest.approx(100 * F / Q, rel=1e-12)
        assert h["resonance"] == pytest.approx(units.ms_to_kmh(design.resonance_speed(lam, ts.h_track, ts.m_nsm,
                                                                                     ts.m_track)), rel=1e-12)
    text = d.readout_rows()
    assert text["force into the track F_max/Q"] == " | ".join(f"{h['load']:.3g}" for h in here) + "\u2009%"
    assert text["contact force P_max/Q"] == " | ".join(f"{h['contact']:.3g}" for h in here) + "\u2009%"
    assert text["h_TRACK (Eq. 8)"].startswith(" | ".join(f"{units.n_per_m_to_kn_per_mm(t.h_track):.3g}"
                                                         for t in d.tracks()))


def test_the_force_into_the_track_peaks_at_the_defect_resonance_speed_the_contact_force_does_not(d):
    """λ = 1.5 m puts V* on the slider (315 km/h on the case-study track): F_max peaks there, on
    each track. The contact force has no worst speed: on the softer track (V* = 243 km/h) it
    falls from below V* to a dip past it, then grows again to the end of the range."""
    d.set(wavelength=1.5)
    step = SPEEDS_KMH[1] - SPEEDS_KMH[0]
    for c in d.curves():
        ts = c["track"]
        v_star = units.ms_to_kmh(design.resonance_speed(1.5, ts.h_track, ts.m_nsm, ts.m_track))
        if SPEEDS_KMH[0] < v_star < SPEEDS_KMH[-1]:
            assert abs(SPEEDS_KMH[np.argmax(c["load"])] - v_star) <= step
    soft = d.curves()[VARIANTS.index("softer")]
    ts = soft["track"]
    v_star = units.ms_to_kmh(design.resonance_speed(1.5, ts.h_track, ts.m_nsm, ts.m_track))
    contact = soft["contact"]
    top, low = int(np.argmax(contact)), int(np.argmin(contact[CONTACT_SPEEDS_KMH > v_star]))
    low += int(np.sum(CONTACT_SPEEDS_KMH <= v_star))
    assert CONTACT_SPEEDS_KMH[top] < v_star < CONTACT_SPEEDS_KMH[low] < CONTACT_SPEEDS_KMH[-1]
    assert np.all(np.diff(contact[low:]) > 0)  # past its dip it only grows


def test_claim_3_holds_at_the_papers_n_and_turns_for_short_fast_dips(d):
    """At the defaults (n ≈ 2.5 on the track as set) the stiffer track takes the smaller increment,
    both forces and the supplementary sagitta; over a 1.5 m dip at 300 km/h (n ≈ 0.7) the force
    into the track is larger on the stiffer track."""
    z = [h["z"] for h in d.at_speed()]
    F = [h["load"] for h in d.at_speed()]
    P = [h["contact"] for h in d.at_speed()]
    assert z[0] > z[1] > z[2] and F[0] > F[1] > F[2] and P[0] > P[1] > P[2]
    d.set(wavelength=1.5)
    F = [h["load"] for h in d.at_speed()]
    assert F[0] < F[1] < F[2]


def test_more_unsprung_mass_raises_every_curve_at_the_defaults_not_everywhere(d):
    """At λ = 5.35 m every curve rises from m_NSM = 1 t to 2 t; over a 1.5 m dip the force into the
    track of the softer track falls with more mass above about 290 km/h (n below 0.6)."""
    def curves(**values):
        d.set(**values)
        return [dict(c) for c in d.curves()]

    one, two = curves(m_nsm=1.0), curves(m_nsm=2.0)
    for a, b in zip(one, two):
        for key in ("load", "contact", "accel"):
            assert np.all(b[key] > a[key]), key
    one, two = curves(wavelength=1.5, m_nsm=1.0), curves(m_nsm=2.0)
    soft = VARIANTS.index("softer")
    falls = two[soft]["load"] < one[soft]["load"]
    assert falls.any() and not falls[SPEEDS_KMH < 280.0].any()
    assert np.all(one[soft]["n"][falls] < 0.6)


def test_track_acceleration_grows_about_like_v_squared_and_the_guide_is_v_squared(d):
    d.set(wavelength=20.0)
    acc = d.curves()[1]["accel"]
    slope = np.log(acc[-1] / acc[0]) / np.log(SPEEDS_KMH[-1] / SPEEDS_KMH[0])
    assert 1.9 < slope < 2.3
    guide = d.guide.get_ydata()
    np.testing.assert_allclose(guide / guide[-1], (SPEEDS_KMH / SPEEDS_KMH[-1]) ** 2, rtol=1e-12)
    assert guide[-1] == acc[-1]


def test_the_speed_moves_only_the_markers(d):
    lines = [line.get_ydata().copy() for line in d.lines + d.contact_lines + d.acc_lines]
    d.set(speed=120.0)
    for before, line in zip(lines, d.lines + d.contact_lines + d.acc_lines):
        np.testing.assert_array_equal(line.get_ydata(), before)
    assert d.vline.get_xdata()[0] == 120.0


def test_export_names_both_forces(d):
    table = d.export_table()
    for name in VARIANTS:
        key = name.replace(" ", "_")
        assert f"track_force_over_Q_{key}" in table and f"contact_force_over_Q_{key}" in table
        assert f"track_accel_max_{key}" in table
    assert len(table["contact_speed"][1]) == len(table["contact_force_over_Q_as_set"][1])


def test_natural_period_is_from_the_layers_and_masses(d):
    ts = d.tracks()[1]
    assert ts.natural_period == pytest.approx(track.natural_period(ts.h_track, ts.m_nsm, ts.m_track), rel=1e-12)
    assert ts.h_track == pytest.approx(CS.h_track, rel=1e-9) and ts.m_track == pytest.approx(CS.m_track, rel=1e-9)


def test_labels_say_which_force_and_which_acceleration(d):
    left = [t.get_text() for t in d.ax.get_legend().get_texts()]
    assert left == ["softer bed (÷f_bed)", "as set", "stiffer bed (×f_bed)", "into the track F", "wheel–rail contact P"]
    assert "track's acceleration" in d.ax_a.get_ylabel() and "% of Q" in d.ax.get_ylabel()
    assert [line.get_linestyle() for line in d.contact_lines] == ["--"] * 3
    text = d.readout_rows()
    for label in ("h_TRACK (Eq. 8)", "m_TRACK (Eq. 8)", "T_n", "force into the track F_max/Q",
                  "contact force P_max/Q", "track |z''|max", "wheel |z''+η''|max"):
        assert label in text, label
