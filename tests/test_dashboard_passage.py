"""The passage dashboard, headless: what it plots is what railnb.defect, railnb.shock_spectrum and
railnb.design compute, for the track and the wheel of its sliders."""

import numpy as np
import pytest

from railnb import defect, design, export, shock_spectrum, units
from railnb.dashboards.passage import (
    DEFAULT_DAMPING,
    FORCE_MU,
    FORCE_ON,
    PASSAGE_MU,
    SPECTRUM_N,
    PassageDashboard,
)
from railnb.presets import CASE_STUDY, LAYER_NAMES


DASHBOARD = PassageDashboard  # conftest's `dash`: built once for the module


CASE_LAYERS = {name: units.n_per_m_to_kn_per_mm(x) for name, x in zip(LAYER_NAMES, CASE_STUDY.layers)}
CASE = dict(CASE_LAYERS, m_nsm=1.0, m0=CASE_STUDY.m0, Q=112.5, sagitta=1.0)


def physics(v):
    """The track of the slider values by railnb.design, independently of the dashboard."""
    layers = [v[name] * 1e6 for name in LAYER_NAMES]  # kN/mm → N/m
    trk = design.track_properties(layers, v["m_nsm"] * 1e3, m0=v["m0"])
    V = v["speed"] / 3.6
    n = v["wavelength"] / V / trk.natural_period
    m = v["m_nsm"] * 1e3
    r = m / (m + trk.m_track)
    return trk, V, n, r, v["sagitta"] * 1e-3 * trk.h_track * r


def test_controls_track_and_wheel(dash):
    first = next(iter(dash.controls.values()))
    assert "km/h" in first.description
    assert {"Q", "m_nsm", "m0", *LAYER_NAMES} <= set(dash.controls)
    damping = dash.controls["damping"]
    assert (damping.min, damping.max, damping.value) == (0.0, 0.5, DEFAULT_DAMPING)
    assert "illustrative" in damping.description


def test_case_study_preset(dash):
    dash.set(**CASE, speed=300.0, wavelength=5.35, damping=0.05)
    s = dash.state()
    assert s["Tn"] == pytest.approx(CASE_STUDY.natural_period, rel=1e-6)
    assert s["track"].h_track == pytest.approx(CASE_STUDY.h_track, rel=1e-9)
    assert "h_TRACK" in dash.readout.value and "m_TRACK" in dash.readout.value and "T_n" in dash.readout.value


SETTINGS = [
    dict(speed=300.0, wavelength=5.35, damping=0.05),
    dict(speed=160.0, wavelength=3.0, damping=0.0, sagitta=2.5, ballast=150.0),
    dict(speed=250.0, wavelength=1.2, damping=0.3, m_nsm=1.6, m0=400.0, Q=80.0),
    dict(speed=80.0, wavelength=1.0, damping=0.5, subgrade=20.0, rail_pad=100.0),
]


@pytest.mark.parametrize("values", SETTINGS)
def test_plotted_curves_are_the_physics(dash, values):
    dash.set(**CASE)
    dash.set(**values)
    v = dash.values()  # the sliders may round to their step
    trk, V, n, r, F0 = physics(v)
    zeta = v["damping"]
    np.testing.assert_allclose(dash.line.get_ydata(), defect.passage(PASSAGE_MU, n, zeta), rtol=1e-9, atol=1e-12)
    on = PASSAGE_MU <= 1.0
    np.testing.assert_allclose(dash.eq10.get_ydata(), defect.response(PASSAGE_MU[on], n), rtol=1e-9, atol=1e-12)
    # The forces, in kN: zero before the dip, then F₀ times the normalised forces.
    before, mu = ~FORCE_ON, FORCE_MU[FORCE_ON]
    F, P = dash.track_line.get_ydata(), dash.contact_line.get_ydata()
    assert np.all(F[before] == 0) and np.all(P[before] == 0)
    np.testing.assert_allclose(F[~before], F0 * defect.track_force(mu, n, zeta) / 1e3, rtol=1e-9, atol=1e-9 * F0)
    expected = F0 * defect.contact_force(mu, n, r, zeta) / 1e3
    second_one = np.flatnonzero(FORCE_MU == 1.0)[1]
    expected[second_one - before.sum()] = F0 * r * defect.track_force(1.0, n, zeta) / 1e3  # just after the dip
    np.testing.assert_allclose(P[~before], expected, rtol=1e-9, atol=1e-9 * F0)
    assert dash.lift_line.get_ydata()[0] == pytest.approx(-v["Q"])
    # The deflection's spectrum, and the contact force's for this ζ and mass ratio.
    spec = shock_spectrum.shock_spectrum(SPECTRUM_N, zeta)
    np.testing.assert_allclose(dash.live_overall.get_ydata(), spec.overall_max)
    np.testing.assert_allclose(dash.live_primary.get_ydata(), spec.primary_max)
    np.testing.assert_allclose(dash.live_residual.get_ydata(), spec.residual_max)
    np.testing.assert_allclose(dash.live_overall_min.get_ydata(), spec.overall_min)
    cspec = shock_spectrum.force_spectrum(SPECTRUM_N, zeta, r)
    np.testing.assert_allclose(dash.contact_overall.get_ydata(), cspec.overall_max, rtol=1e-9)
    np.testing.assert_allclose(dash.contact_overall_min.get_ydata(), cspec.overall_min, rtol=1e-9)
    np.testing.assert_allclose(dash.contact_primary.get_ydata(), cspec.primary_max, rtol=1e-9)
    np.testing.assert_allclose(dash.contact_residual.get_ydata(), cspec.residual_max, rtol=1e-9)
    assert dash.contact_lift.get_ydata()[0] == pytest.approx(-v["Q"] * 1e3 / F0)
    p = shock_spectrum.primary_peaks(n, zeta)
    res = shock_spectrum.residual_peaks(n, zeta)
    assert dash.primary.get_xdata()[0] == pytest.approx(p.mu_max)
    assert dash.primary.get_ydata()[0] == pytest.approx(p.max)
    assert dash.residual.get_ydata()[0] == pytest.approx(res.max)
    assert dash.n_line.get_xdata()[0] == pytest.approx(min(max(n, 0.1), 10.0))
    assert dash.contact_n_line.get_xdata()[0] == dash.n_line.get_xdata()[0]
    lift = design.contact_loss_sagitta(V, v["wavelength"], v["Q"] * 1e3, trk.h_track, v["m_nsm"] * 1e3, trk.m_track, zeta)
    assert dash.state()["lift_sagitta"] == pytest.approx(lift, rel=1e-12)


def test_contact_force_jumps_where_the_curvature_does(dash):
    """P jumps by (m_TRACK/M)·F₀/(2n²) at the entry and at the end of the dip; F does not."""
    dash.set(**CASE)
    dash.set(speed=300.0, wavelength=1.5, damping=0.0)
    trk, V, n, r, F0 = physics(dash.values())
    jump = (1 - r) / (2 * n * n) * F0 / 1e3
    P, F = dash.contact_line.get_ydata(), dash.track_line.get_ydata()
    zero, one = np.flatnonzero(FORCE_MU == 0.0), np.flatnonzero(FORCE_MU == 1.0)
    assert zero.size == 2 and one.size == 2
    assert P[zero[0]] == 0.0 and P[zero[1]] == pytest.approx(-jump, rel=1e-9)
    assert P[one[1]] - P[one[0]] == pytest.approx(jump, rel=1e-9)
    assert F[zero[1]] == 0.0 and F[one[1]] == pytest.approx(F[one[0]], rel=1e-12)


def test_lift_off_warning_follows_the_contact_force(dash):
    dash.set(**CASE)
    dash.set(speed=300.0, wavelength=1.5, damping=0.0)
    lift = dash.state()["lift_sagitta"]
    assert 1.0e-3 < lift < 2.0e-3
    assert "lifts off" not in dash.message.value
    dash.set(sagitta=2.0)
    assert "lifts off" in dash.message.value
    # A lighter wheel load lifts off at a shallower dip: Q is a control that matters.
    dash.set(sagitta=1.0, Q=60.0)
    assert dash.state()["lift_sagitta"] == pytest.approx(lift * 60.0 / 112.5, rel=1e-9)
    assert "lifts off" in dash.message.value and "0.9 mm" in dash.message.value
    dash.set(**CASE)


def test_undamped_passage_reproduces_eq10_on_the_defect(dash):
    dash.set(**CASE)
    dash.set(damping=0.0, speed=300.0, wavelength=5.35)
    on = PASSAGE_MU <= 1.0
    np.testing.assert_allclose(dash.line.get_ydata()[on], dash.eq10.get_ydata(), atol=1e-12)
    assert "Table 1 peak" in dash.readout.value


def test_no_control_is_decorative():
    d = PassageDashboard()

    def snapshot():
        return [np.array(line.get_ydata(), dtype=float).copy() for ax in d.fig.axes for line in ax.get_lines()]

    for name, control in d.controls.items():
        before, text = snapshot(), d.readout.value
        original = control.value
        d.set(**{name: control.min + 0.37 * (control.max - control.min)})
        changed = any(not np.allclose(a, b, equal_nan=True) for a, b in zip(before, snapshot()))
        assert changed, f"control {name!r} changes no line"
        d.set(**{name: original})


def test_export_table_round_trips(dash, tmp_path):
    dash.set(damping=0.2)
    back = export.read_csv(export.write_csv(tmp_path / "p.csv", dash.export_table()))
    np.testing.assert_array_equal(back["y_passage"][1], dash.line.get_ydata())
    np.testing.assert_array_equal(back["y_overall_max"][1], dash.live_overall.get_ydata())
    np.testing.assert_allclose(back["contact_force_P"][1], dash.contact_line.get_ydata() * 1e3, rtol=1e-15)
    np.testing.assert_allclose(back["force_into_track_F"][1], dash.track_line.get_ydata() * 1e3, rtol=1e-15)
    np.testing.assert_array_equal(back["contact_overall_min_over_F0"][1], dash.contact_overall_min.get_ydata())
    assert back["mu"][0] == "-" and back["contact_force_P"][0] == "N"


def test_update_and_draw_time_is_measured(dash):
    dash.timings.clear()
    for zeta in (0.0, 0.1, 0.2, 0.4):
        dash.set(damping=zeta)
    for speed in (120.0, 200.0, 350.0):
        dash.set(speed=speed)
    assert len(dash.timings) == 7
    print(f"\npassage update+draw [ms]: {[round(1e3 * t, 1) for t in dash.timings]}")
