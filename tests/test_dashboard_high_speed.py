"""Notebook 04's dashboard, headless: Figure 2 is the track's acceleration, the wheel's beside it,
both forces against railnb's, the track from the layers, the paper's T_n as an extra mass."""


import numpy as np
import pytest

from railnb import defect, design, dynamics, track, units
from railnb.dashboards import _controls
from railnb.dashboards.high_speed import COMPUTED, PAPER, PAPER_924, HighSpeedDashboard, moving_masses
from railnb.presets import CASE_STUDY as CS


DASHBOARD = HighSpeedDashboard  # conftest's `d`: freshly built for each test


def physics(dash):
    """What the lines must show, from the sliders through railnb alone."""
    v = dash.values()
    ts = _controls.track_state(v, CS)
    extra = CS.paper_extra_mass if v["natural_period"] == PAPER else 0.0
    m_nsm, m_moving = ts.m_nsm, ts.m_track + extra
    M = m_nsm + m_moving
    V, lam = units.kmh_to_ms(v["speed"]), v["wavelength"]
    t = dash.live.get_xdata() * lam / V
    alpha, Q = units.mm_to_m(v["sagitta"]), units.kn_to_n(v["Q"])
    per_mm = (V, lam, 1e-3, ts.h_track, m_nsm, m_moving)
    at = (V, lam, alpha, ts.h_track, m_nsm, m_moving)
    return {
        "Tn": track.natural_period(ts.h_track, m_nsm, m_moving),
        "accel": M / m_nsm / units.G * dynamics.track_acceleration(t, *per_mm),
        "wheel": M / m_nsm / units.G * dynamics.wheel_acceleration(t, *per_mm),
        "load": 100 * dynamics.track_force_increment(t, *at) / Q,
        "contact": 100 * dynamics.contact_force_increment(t, *at) / Q,
        "F_max": dynamics.peak_track_force_increment(*at) / Q,
        "P_max": dynamics.peak_contact_force_increment(*at) / Q,
    }


@pytest.mark.parametrize("mode", [COMPUTED, PAPER])
def test_every_line_is_railnbs_physics(d, mode):
    """Figure 2's live curve is the track's z'' (Eq. 13), the dashed one the wheel's z'' + η'',
    the right panel F = h·z and P, all through the layers, m₀, m_NSM and Q of the sliders."""
    d.set(natural_period=mode, speed=250.0, wavelength=8.0, sagitta=2.0, ballast=60.0, m_nsm=1.5,
          m0=300.0, Q=90.0)
    p = physics(d)
    np.testing.assert_allclose(d.live.get_ydata(), p["accel"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d.wheel.get_ydata(), p["wheel"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d.load.get_ydata(), p["load"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d.contact.get_ydata(), p["contact"], rtol=1e-12, atol=1e-12)
    # Figure 2's family at the T_n in use.
    for k, line in zip(defect.TABLE_1, d.family):
        expected = -(2 * np.pi / (k[0] * p["Tn"])) ** 2 / units.G * 1e-3 * defect.acceleration_factor(
            line.get_xdata(), k[0])
        np.testing.assert_allclose(line.get_ydata(), expected, rtol=1e-12)
    text = d.readout_rows()
    assert f"{1e3 * p['Tn']:.4g}" in text["T_n"]
    assert text["force into the track F_max/Q"].startswith(f"{100 * p['F_max']:.3g}")
    assert text["contact force P_max/Q"].startswith(f"{100 * p['P_max']:.3g}")
    # The contact force is the wheel's inertia: P = −m_NSM (z'' + η'').
    v = d.values()
    m_nsm = units.tonne_to_kg(v["m_nsm"])
    wheel = d.wheel.get_ydata() * units.G * m_nsm / d.state()["M"] * v["sagitta"]  # m/s² for α set
    np.testing.assert_allclose(d.contact.get_ydata(), -100 * m_nsm * wheel / units.kn_to_n(v["Q"]),
                               rtol=1e-9, atol=1e-9)


def test_the_papers_period_is_an_extra_mass_that_follows_the_track(d):
    """T_n = 0.0307 s at the case study; elsewhere the extra mass stays, T_n follows h and the
    masses, and the mass ratio takes the extra mass in."""
    d.set(natural_period=PAPER)
    s = d.state()
    assert s["Tn"] == pytest.approx(CS.natural_period_paper, rel=1e-9)
    assert s["m_moving"] - s["track"].m_track == pytest.approx(CS.paper_extra_mass, rel=1e-12)
    assert s["ratio"] == pytest.approx(CS.m_nsm / (CS.moving_mass + CS.paper_extra_mass), rel=1e-9)
    d.set(ballast=200.0, m_nsm=1.6, m0=400.0)
    s = d.state()
    ts = s["track"]
    assert s["m_moving"] - ts.m_track == pytest.approx(CS.paper_extra_mass, rel=1e-12)
    assert s["Tn"] == pytest.approx(track.natural_period(ts.h_track, ts.m_nsm, ts.m_track + CS.paper_extra_mass),
                                    rel=1e-12)
    assert abs(s["Tn"] - CS.natural_period_paper) > 1e-3  # not 0.0307 s whatever the track
    assert s["ratio"] == pytest.approx(ts.m_nsm / (ts.m_nsm + ts.m_track + CS.paper_extra_mass), rel=1e-12)


def test_doubling_h_in_the_papers_mode_moves_n_instead_of_doubling_the_force():
    """With T_n fixed at 0.0307 s whatever the track (the reading the extra mass replaces),
    doubling h_TRACK at the same V and λ kept n and doubled F/Q. With the extra mass, T_n
    falls by √2, n rises by √2 and F/Q follows Table 1 (here it falls, n > n*); only at the
    same n (a √2 faster crossing) does F/Q double, as for any linear track."""
    sliders = {**_controls.layer_sliders(), **_controls.mass_sliders()}
    ts = _controls.track_state({name: control.value for name, control in sliders.items()})
    m_nsm, m_moving = moving_masses(ts, True)
    V, lam, alpha = units.kmh_to_ms(300.0), 5.35, 1e-3
    F1 = dynamics.peak_track_force_increment(V, lam, alpha, ts.h_track, m_nsm, m_moving)
    F2 = dynamics.peak_track_force_increment(V, lam, alpha, 2 * ts.h_track, m_nsm, m_moving)
    n1 = lam / V / track.natural_period(ts.h_track, m_nsm, m_moving)
    n2 = lam / V / track.natural_period(2 * ts.h_track, m_nsm, m_moving)
    assert n1 == pytest.approx(2.5 * CS.natural_period / CS.natural_period_paper, rel=2e-3)  # ≈ 2.09
    assert n2 == pytest.approx(np.sqrt(2) * n1, rel=1e-12)
    ratio = F2 / F1
    assert ratio == pytest.approx(2 * defect.peak_response(n2)[0] / defect.peak_response(n1)[0], rel=1e-12)
    assert ratio < 1.0  # the force into the track falls: n moves away from n*
    # the same n, √2 faster: the force doubles (F = α m_NSM ω_n² ŷ(n), ω_n² ∝ h)
    F2_same_n = dynamics.peak_track_force_increment(np.sqrt(2) * V, lam, alpha, 2 * ts.h_track, m_nsm, m_moving)
    assert F2_same_n / F1 == pytest.approx(2.0, rel=1e-12)


def test_doubling_the_stiffness_through_the_layers_moves_the_papers_period(d):
    """Through the sliders: all four layers × 2^(4/3) double ρ^(3/4), i.e. h_TRACK (Eq. 8); in the
    paper's mode T_n falls and n rises, so F/Q does not double."""
    d.set(natural_period=PAPER)
    before = d.state()
    factor = 2 ** (4 / 3)
    d.set(**{name: d.controls[name].value * factor for name in ("rail_pad", "sleeper", "ballast", "subgrade")})
    after = d.state()
    h_ratio = after["track"].h_track / before["track"].h_track
    assert h_ratio == pytest.approx(2.0, rel=0.01)  # the sliders' grid rounds the layers a little
    assert after["Tn"] == pytest.approx(
        track.natural_period(after["track"].h_track, after["m_nsm"], after["track"].m_track + CS.paper_extra_mass))
    assert after["n"] / before["n"] == pytest.approx(before["Tn"] / after["Tn"], rel=1e-12)
    assert after["n"] > 1.3 * before["n"]
    assert after["F_max"] / before["F_max"] < 1.0


def test_defaults_reproduce_the_case_study_as_printed_and_consistently(d):
    """0.133 mm (the paper's, the exact 0.1335 with λ rounded to 5.35 m), 22 % of the printed
    0.606 mm (the paper: 21.9 % with 0.133 rounded first), 10.1 % of the consistent Q/h_TRACK,
    the force into the track 9.29 % (the paper's conclusion: 9.24 %) and the contact force 7.6 %."""
    s = d.state()
    assert s["n"] == pytest.approx(2.5, abs=1e-3)
    assert s["track"].h_track == pytest.approx(CS.h_track, rel=1e-9)  # the layers give the paper's h_TRACK
    text = d.readout_rows()
    z = units.m_to_mm(abs(s["z_end"]))
    assert z == pytest.approx(0.133, abs=1e-3)  # paper, Section 5
    assert text["|z(μ = 1)| = α·(m_NSM/M)·|y(1, n)|"].startswith(f"{z:.4g}")
    assert 100 * z / 0.606 == pytest.approx(21.9, abs=0.2)  # paper: 21.9 %
    assert text["÷ the paper's z_static 0.606 mm"].startswith(f"{100 * z / units.m_to_mm(CS.z_static_paper):.4g}")
    assert text["÷ z_static = Q/h_TRACK"].startswith(f"{100 * z / units.m_to_mm(CS.z_static):.4g}")
    assert 100 * s["F_max"] / s["Q"] == pytest.approx(PAPER_924, abs=0.1)  # 9.29 % against 9.24 %
    expected_P = design.force_ratio(s["V"], 5.35, 1e-3, CS.Q, CS.h_track, CS.m_nsm, CS.m_track)
    assert s["P_max"] / s["Q"] == pytest.approx(expected_P, rel=1e-9)
    assert s["P_max"] < s["F_max"]


def test_wheel_load_scales_the_percentages_only(d):
    """Q is a control: the force increments do not depend on it (linear model), their share of Q
    does, and so does the sagitta at which the wheel lifts off."""
    before = d.state()
    d.set(Q=200.0)
    after = d.state()
    k = 200.0 / 112.5
    np.testing.assert_allclose(after["load"], before["load"] / k, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(after["contact"], before["contact"] / k, rtol=1e-12, atol=1e-15)
    assert after["F_max"] == pytest.approx(before["F_max"], rel=1e-12)
    assert after["lift"] == pytest.approx(k * before["lift"], rel=1e-9)


def test_the_sagitta_doubles_both_forces(d):
    """The model is linear in α: the forces double, Figure 2 (per mm of sagitta) stays."""
    before, live = d.state(), d.live.get_ydata().copy()
    d.set(sagitta=2 * d.controls["sagitta"].value)
    after = d.state()
    np.testing.assert_allclose(after["load"], 2 * before["load"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(after["contact"], 2 * before["contact"], rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(d.live.get_ydata(), live)
    assert after["lift"] == pytest.approx(before["lift"], rel=1e-12)


def test_lift_off_is_where_the_contact_force_reaches_minus_q(d):
    """The warning tests the contact force against −Q (on the dip or after it), not the
    positive peak against Q."""
    d.set(speed=300.0, wavelength=1.5)
    lift = d.state()["lift"]
    assert lift == pytest.approx(design.contact_loss_sagitta(units.kmh_to_ms(300.0), 1.5, CS.Q, CS.h_track,
                                                             CS.m_nsm, CS.m_track), rel=1e-6)
    d.set(sagitta=np.floor(units.m_to_mm(lift) * 10) / 10)  # just below
    assert "lifts off" not in d.message.value
    d.set(sagitta=np.ceil(units.m_to_mm(lift) * 10) / 10)  # just above
    assert "lifts off" in d.message.value


def test_accelerations_in_the_readout_are_the_exact_peaks(d):
    d.set(speed=280.0, wavelength=3.0, sagitta=1.5)
    s = d.state()
    # the exact peaks bound the curves sampled on 401 points, and are close to them
    track_peak = np.max(np.abs(d.live.get_ydata())) * s["ratio"] * 1.5 * units.G
    wheel_peak = np.max(np.abs(d.wheel.get_ydata())) * s["ratio"] * 1.5 * units.G
    assert track_peak <= s["accel_max"] * (1 + 1e-12) and track_peak > 0.99 * s["accel_max"]
    assert wheel_peak <= s["wheel_accel_max"] * (1 + 1e-12) and wheel_peak > 0.99 * s["wheel_accel_max"]
    text = d.readout_rows()["max |z''| track  |  |z''+η''| wheel"]
    assert text.startswith(f"{s['accel_max'] / units.G:.3g}")


def test_export_names_the_quantities(d):
    table = d.export_table()
    assert {"track_accel_live", "wheel_accel_live", "track_force_over_Q", "contact_force_over_Q"} <= set(table)
    np.testing.assert_array_equal(table["contact_force_over_Q"][1], d.contact.get_ydata())


def test_labels_say_which_acceleration_and_which_force(d):
    """Figure 2 is the track deflection's acceleration; the wheel's and both forces are named."""
    assert "track deflection" in d.ax.get_title()
    left = [t.get_text() for t in d.ax.get_legend().get_texts()]
    assert "track z'', live n" in left and "wheel z''+η'', live n" in left
    right = [t.get_text() for t in d.ax_q.get_legend().get_texts()]
    assert right == ["into the track F = h·z", "wheel–rail contact P"]
    assert "Q" in d.ax_q.get_ylabel()
    text = d.readout_rows()
    assert {"h_TRACK (Eq. 8, from the layers)", "m_TRACK (Eq. 8)", "T_n", "force into the track F_max/Q",
            "contact force P_max/Q"} <= set(text)
    d.set(natural_period=PAPER)
    assert f"{CS.paper_extra_mass:.0f} kg" in d.readout_rows()["T_n"]
    assert "extra" in d.readout_rows()["m_TRACK (Eq. 8)"]
