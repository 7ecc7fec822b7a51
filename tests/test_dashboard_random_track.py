"""The random-track dashboard, driven headless: the plotted data is the physics' output, for the
track of its layer and mass sliders, the wheel load Q and the wavelength band it keeps."""

import numpy as np
import pytest
from scipy.integrate import quad

from railnb import design, dynamics, irregularity as ir, methods, units
from railnb.dashboards.random_track import (
    PROFILE_LENGTH,
    PROFILE_SEED,
    PROFILE_SPACING,
    SPEED_GRID_KMH,
    RandomTrackDashboard,
)
from railnb.presets import CASE_STUDY as CS, LAYER_NAMES

CASE_LAYERS = {name: units.n_per_m_to_kn_per_mm(x) for name, x in zip(LAYER_NAMES, CS.layers)}
LOW = "German low disturbance"


DASHBOARD = RandomTrackDashboard  # conftest's `dash`: built once for the module


def physics_track(v):
    """h_TRACK, m_NSM, m_TRACK of the slider values, by railnb.design (not the dashboard)."""
    trk = design.track_properties([v[name] * 1e6 for name in LAYER_NAMES], v["m_nsm"] * 1e3, m0=v["m0"])
    return trk.h_track, v["m_nsm"] * 1e3, trk.m_track


def _set(dash, **values):
    dash.set(**values)
    return dash.state()


def test_controls(dash):
    assert list(dash.controls)[0] == "speed"
    first = dash.controls["speed"]
    assert "km/h" in first.description and (first.min, first.max) == (20.0, 400.0)
    assert {"Q", "m_nsm", "m0", "lambda_min", "lambda_max", *LAYER_NAMES} <= set(dash.controls)
    assert not {"h_track", "m_track"} & set(dash.controls)  # one track: from the layers, not set directly
    assert "illustrative" in dash.controls["damping"].description


def test_defaults_come_from_the_preset(dash):
    s = _set(dash, **CASE_LAYERS, m_nsm=1.0, m0=CS.m0, Q=112.5, spectrum=LOW)
    assert s["h"] == pytest.approx(CS.h_track, rel=1e-9)
    assert s["m_track"] == pytest.approx(CS.m_track, rel=1e-9)
    assert s["Q"] == CS.Q
    assert s["band_wavelengths"] == pytest.approx(ir.SPECTRA[LOW].wavelength_band)
    # The default dip has the paper's n = T1/Tn = 2.5 at 300 km/h (to the slider step).
    assert s["wavelength"] / units.kmh_to_ms(300.0) / CS.natural_period == pytest.approx(2.5, rel=2e-3)


def test_profile_and_force_lines_are_the_physics(dash):
    s = _set(dash, speed=240.0, spectrum="FRA class 5", ballast=120.0, m_nsm=1.2, m0=300.0,
             damping=0.15, lambda_min=2.0, lambda_max=150.0)
    h, m, mt = physics_track(dash.values())
    band = (2 * np.pi / 150.0, 2 * np.pi / 2.0)
    assert s["band"] == pytest.approx(band, rel=1e-12)
    p = ir.random_profile(ir.SPECTRA["FRA class 5"], PROFILE_LENGTH, PROFILE_SPACING, seed=PROFILE_SEED, band=band)
    w = dash.profile_line.get_ydata().size
    np.testing.assert_allclose(dash.profile_line.get_ydata(), p.eta[:w] * 1e3, rtol=1e-12)
    args = (p.eta, PROFILE_SPACING, 240 / 3.6, h, m, mt, 0.15)
    np.testing.assert_allclose(dash.load_line.get_ydata(), ir.force_increment(*args)[:w] / 1e3, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(dash.contact_load_line.get_ydata(),
                               ir.force_increment(*args, force="contact")[:w] / 1e3, rtol=1e-9, atol=1e-12)
    assert s["h"] == pytest.approx(h, rel=1e-12) and s["damping_ratio"] == 0.15


def test_histograms_and_design_values(dash):
    _set(dash, speed=180.0, spectrum="German high disturbance", coverage=2, damping=0.1, **CASE_LAYERS,
         m_nsm=1.0, m0=CS.m0, lambda_min=0.5, lambda_max=80.0)
    sp = ir.SPECTRA["German high disturbance"]
    sigma = ir.load_std(sp, 180 / 3.6, CS.h_track, 1000.0, CS.m_track, 0.1)
    sigma_p = ir.load_std(sp, 180 / 3.6, CS.h_track, 1000.0, CS.m_track, 0.1, force="contact")
    for (k, sign), line in dash.sigma_lines.items():  # the histogram is in units of σ
        assert line.get_xdata()[0] == sign * k
    assert dash.load_bands[1].get_ydata()[0] == pytest.approx(2 * sigma / 1e3, rel=1e-9)
    assert dash.contact_bands[1].get_ydata()[0] == pytest.approx(2 * sigma_p / 1e3, rel=1e-9)
    r = dash.compute()
    for hist, force, s in ((dash.hist, r["load"], sigma), (dash.contact_hist, r["contact_load"], sigma_p)):
        data = hist.get_data()
        expected, _ = np.histogram(force / s, bins=data.edges, density=True)
        np.testing.assert_allclose(data.values, expected, rtol=1e-9)
        # The time domain's spread is the frequency-domain σ within 3 %.
        assert np.std(force) == pytest.approx(s, rel=0.03)
    u, g = dash.gauss.get_data()
    np.testing.assert_allclose(g, np.exp(-u**2 / 2) / np.sqrt(2 * np.pi), rtol=1e-15)


def test_band_curves_are_sigma_over_the_band(dash):
    """The band panel's curves are σ over [λ, λ_max] for every short end λ: at the slider's
    λ_min they are load_std over the band kept, and every point equals a quadrature."""
    s = _set(dash, speed=250.0, spectrum=LOW, damping=0.05, **CASE_LAYERS, m_nsm=1.0, m0=CS.m0,
             lambda_min=1.0, lambda_max=40.0)
    sp = ir.SPECTRA[LOW]
    track = (CS.h_track, 1000.0, CS.m_track, 0.05)
    lam, F, P = dash.band_track.get_xdata(), dash.band_track.get_ydata(), dash.band_contact.get_ydata()
    assert lam.max() == pytest.approx(40.0) and lam.min() == pytest.approx(sp.wavelength_band[0])
    for force, curve in (("track", F), ("contact", P)):
        at_min = np.interp(1.0, lam[::-1], curve[::-1]) * 1e3
        assert at_min == pytest.approx(ir.load_std(sp, 250 / 3.6, *track, band=s["band"], force=force), rel=2e-3)
        j = 500
        f = lambda w: ir.load_density(w, sp, 250 / 3.6, *track, force)
        V, w_n = 250 / 3.6, np.sqrt(CS.h_track / CS.moving_mass)
        var, _ = quad(f, 2 * np.pi / 40.0, 2 * np.pi / lam[j], points=[w_n / V], limit=500, epsrel=1e-10)
        assert curve[j] * 1e3 == pytest.approx(np.sqrt(var), rel=1e-4)
    x0 = dash.band_short_shade.get_x()
    assert x0 == pytest.approx(sp.wavelength_band[0]) and x0 + dash.band_short_shade.get_width() == pytest.approx(1.0)
    assert dash.band_long_shade.get_x() == pytest.approx(40.0)
    assert dash.band_resonance.get_xdata()[0] == pytest.approx(250 / 3.6 * CS.natural_period, rel=1e-9)
    assert "1–40 m" in dash.readout.value


def test_band_changes_sigma(dash):
    """σ depends on the band: cutting it above the resonance wavelength V·T_n takes most of it,
    and the dashboard says the band leaves the resonance out."""
    _set(dash, speed=300.0, spectrum=LOW, damping=0.1, **CASE_LAYERS, m_nsm=1.0, m0=CS.m0,
         lambda_min=0.5, lambda_max=80.0)
    full = dash.compute()["sigma"]
    _set(dash, lambda_min=3.0)
    cut = dash.compute()["sigma"]
    assert cut < 0.4 * full
    assert "leaves out λ = V·T_n" in dash.message.value
    _set(dash, lambda_min=0.5)
    assert "leaves out" not in dash.message.value


def test_band_sliders_follow_the_spectrum(dash):
    _set(dash, spectrum=LOW, lambda_min=0.6, lambda_max=70.0)
    s = _set(dash, spectrum="FRA class 4")
    lo, hi = ir.SPECTRA["FRA class 4"].wavelength_band
    assert dash.controls["lambda_min"].min == pytest.approx(lo) and dash.controls["lambda_max"].max == pytest.approx(hi)
    assert s["band_wavelengths"] == pytest.approx((lo, hi))  # a new spectrum starts on its whole band
    c = dash.controls["lambda_max"]
    assert (c.value - c.min) / c.step == pytest.approx(round((c.value - c.min) / c.step), abs=1e-6)  # on the grid
    s = _set(dash, spectrum=LOW)
    assert dash.controls["lambda_min"].min == 0.5 and dash.controls["lambda_max"].max == pytest.approx(80.0)
    assert s["band_wavelengths"] == pytest.approx((0.5, 80.0))
    s = _set(dash, spectrum="FRA class 2", lambda_max=100.0)  # a band given with the spectrum is kept
    assert s["band_wavelengths"][1] == pytest.approx(100.0)


def test_speed_sweeps_are_the_methods(dash):
    s = _set(dash, speed=150.0, spectrum=LOW, sagitta=2.0, wavelength=8.0, ballast=60.0, m_nsm=0.9, m0=250.0,
             damping=0.2, quality="good", coverage=3, Q=90.0, lambda_min=0.5, lambda_max=80.0)
    h, m, mt = physics_track(dash.values())
    V = SPEED_GRID_KMH / 3.6
    np.testing.assert_allclose(dash.sweep_defect.get_ydata(),
                               dynamics.peak_track_force_increment(V, 8.0, 2e-3, h, m, mt) / 1e3, rtol=1e-9)
    np.testing.assert_allclose(dash.sweep_defect_contact.get_ydata(),
                               dynamics.peak_contact_force_increment(V, 8.0, 2e-3, h, m, mt) / 1e3, rtol=1e-9)
    for line, force in ((dash.sweep_random, "track"), (dash.sweep_random_contact, "contact")):
        np.testing.assert_allclose(line.get_ydata(),
                                   3 * ir.load_std(ir.SPECTRA[LOW], V, h, m, mt, 0.2, force=force) / 1e3, rtol=1e-9)
    valid = SPEED_GRID_KMH <= 200.0
    np.testing.assert_allclose(dash.sweep_eisenmann.get_ydata()[valid],
                               (methods.eisenmann_load(90e3, V[valid], "good", 3) - 90e3) / 1e3, rtol=1e-12)
    assert np.all(np.isnan(dash.sweep_eisenmann.get_ydata()[~valid]))
    gamma = 2 * 0.2 * np.sqrt(h * (m + mt))
    np.testing.assert_allclose(
        dash.sweep_p2.get_ydata(),
        (methods.jenkins_p2(90e3, methods.equivalent_dip_angle(2e-3, 8.0), V, m, mt, h, gamma) - 90e3) / 1e3,
        rtol=1e-9)
    x, y = dash.speed_points.get_data()
    assert np.all(np.asarray(x) == 150.0)
    assert y[0] == pytest.approx(dynamics.peak_track_force_increment(150 / 3.6, 8.0, 2e-3, h, m, mt) / 1e3)
    assert s["q"] == 0.2 and s["Q"] == 90e3


def test_speed_change_does_not_redo_the_sweep(dash):
    _set(dash, speed=120.0)
    before = dash._sweep
    _set(dash, speed=300.0)
    assert dash._sweep is before
    _set(dash, ballast=95.0)
    assert dash._sweep is not before


def test_readout_and_warnings(dash):
    _set(dash, **CASE_LAYERS, m_nsm=1.0, m0=CS.m0, speed=300.0, wavelength=40.0, lambda_min=0.5, lambda_max=80.0)
    for label in ("σ_F, frequency / time domain", "σ_P, frequency / time domain", "h_TRACK, m_TRACK, T_n",
                  "Eisenmann", "(wheel load)", "(into the track)"):
        assert label in dash.readout.value
    assert "extrapolated" in dash.message.value
    assert "dip-angle mapping" in dash.message.value
    _set(dash, speed=150.0, wavelength=CS.natural_period * 150 / 3.6)  # n = 1
    assert dash.message.value == ""


def test_no_control_is_decorative():
    d = RandomTrackDashboard()

    def snapshot():
        return [np.array(line.get_ydata(), dtype=float).copy() for ax in d.fig.axes for line in ax.get_lines()]

    for name, control in d.controls.items():
        before, text = snapshot(), d.readout.value
        original = control.value
        if hasattr(control, "options"):
            new = [o for o in control.options if o != original][0]
        else:
            new = control.min + 0.37 * (control.max - control.min)
        d.set(**{name: new})
        after = snapshot()
        changed = any(a.shape != b.shape or not np.allclose(a, b, equal_nan=True) for a, b in zip(before, after))
        assert changed, f"control {name!r} changes no line"
        d.set(**{name: original})


def test_set_updates_once_and_times_it(dash):
    n = len(dash.timings)
    dash.set(speed=210.0, sagitta=1.5, damping=0.12)
    assert len(dash.timings) == n + 1


def test_widget_builds_and_exports(dash):
    assert dash.widget is not None
    table = dash.export_table()
    unit, speeds = table["speed"]
    assert unit == "km/h" and np.array_equal(speeds, SPEED_GRID_KMH)
    np.testing.assert_array_equal(table["jenkins_P2_minus_P0"][1], dash.sweep_p2.get_ydata())
    np.testing.assert_array_equal(table["sigma_P_over_band"][1], dash.band_contact.get_ydata())


def test_low_speed_warns_that_the_time_domain_falls_short(dash):
    """At 20 km/h a sample of the 5 cm profile passes only 2.9 times per natural period: the
    simulated σ falls well short of the spectral one, and the dashboard says why."""
    s = _set(dash, speed=20.0, spectrum=LOW, **CASE_LAYERS, m_nsm=1.0, m0=CS.m0, damping=0.1,
             lambda_min=0.5, lambda_max=80.0)
    r = dash.compute()
    assert np.std(r["load"]) < 0.8 * r["sigma"]
    assert "off the spectral one" in dash.message.value and "2.9 times per natural period" in dash.message.value
    _set(dash, speed=300.0)
    assert "off the spectral one" not in dash.message.value
    assert s["speed"] == pytest.approx(20 / 3.6)
