"""Notebook 01's dashboard: every control against the physics functions, labels by the glossary."""


import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import design, loads, track, units
from railnb.dashboards import _controls
from railnb.dashboards.static_load import StaticLoadDashboard
from railnb.presets import CASE_STUDY as CS, LAYER_NAMES


@pytest.fixture
def static():
    d = StaticLoadDashboard()
    yield d
    plt.close(d.fig)



def test_one_track_one_vehicle_from_layers_and_masses(static):
    """h_TRACK, m_TRACK and T_n come from the layer and mass sliders, as in notebooks 02–03."""
    static.set(ballast=40.0, subgrade=120.0, m0=300.0, m_nsm=1.6, J=2345.0, spacing=0.65, E=200.0)
    v = static.values()
    layers = [units.kn_per_mm_to_n_per_m(v[k]) for k in LAYER_NAMES]
    p = design.track_properties(layers, 1600.0, m0=300.0, E=200e9, J=2345e-8, spacing=0.65)
    s = static.state()
    assert s["h"] == pytest.approx(float(p.h_track), rel=1e-12)
    assert s["m_track"] == pytest.approx(float(p.m_track), rel=1e-12)
    assert s["Tn"] == pytest.approx(float(p.natural_period), rel=1e-12)
    assert s["A"] == pytest.approx(float(p.reaction_ratio), rel=1e-12)
    rows = static.readout_rows()
    assert rows["h_TRACK (Eq. 8)"] == _controls.fmt(units.n_per_m_to_kn_per_mm(p.h_track), "kN/mm")
    assert rows["m_TRACK (Eq. 8)"] == _controls.fmt(units.kg_to_tonne(p.m_track), "t")
    assert rows["T_n = 2π√(M/h_TRACK)"] == _controls.fmt(1e3 * p.natural_period, "ms")
    assert static.state()["z_static"] == pytest.approx(units.kn_to_n(v["Q"]) / p.h_track, rel=1e-12)


def test_unsprung_mass_changes_only_the_natural_period(static):
    before = static.state()
    static.set(m_nsm=2.5)
    after = static.state()
    assert after["Tn"] == pytest.approx(float(track.natural_period(before["h"], 2500.0, before["m_track"])))
    assert after["Tn"] > before["Tn"]
    for key in ("rho", "A", "z_static", "h", "m_track", "Q_I"):
        assert after[key] == before[key]


def test_curve_defaults_are_the_illustrative_curve_and_q_i_is_the_formula(static):
    curve = design.ILLUSTRATIVE_CURVE
    v = static.values()
    assert units.mm_to_m(v["cant_deficiency"]) == pytest.approx(curve["cant_deficiency"])
    assert v["h_cg"] == curve["h_cg"] and v["gauge"] == curve["gauge"]
    static.set(cant_deficiency=200.0, h_cg=2.0, gauge=1.5, Q=100.0)
    s = static.state()
    assert s["Q_I"] == pytest.approx(float(loads.semi_static_load(100e3, 0.2, 2.0, 1.5)), rel=1e-12)
    assert static.readout_rows()["Q_I = (2 I h_CG/e²)·Q"] == _controls.fmt(
        units.n_to_kn(s["Q_I"]), f"kN ({100 * s['Q_I'] / s['Q']:.1f} % of Q)")
    assert "35.6 % of Q" in static.readout.value  # notebook 01's worked answer
    assert not static.message.value
    static.set(h_cg=2.5, gauge=0.9)  # 123 % of Q: the inner wheel would lift
    assert "Q_I exceeds the static wheel load" in static.message.value


def test_wheel_load_scales_the_line_and_the_reactions(static):
    static.set(Q=60.0)
    x, w1 = (np.array(a) for a in static.line.get_data())
    r1 = np.array(static.tops.get_data()[1])
    static.set(Q=120.0)
    np.testing.assert_allclose(static.line.get_ydata(), 2 * w1, rtol=1e-12)
    np.testing.assert_allclose(static.tops.get_data()[1], 2 * r1, rtol=1e-12)


def test_labels_follow_the_glossary(static):
    assert "w(x)" in static.ax_y.get_ylabel()
    assert "ρ·w(kℓ)" in static.ax_r.get_ylabel()
    assert "cant deficiency I" in static.controls["cant_deficiency"].description
    text = static.readout.value
    assert "Q_I" in text and "Q_α" not in text and "α" not in text
    assert set(static.export_table()) == {"x", "rail_deflection_w", "x_sleeper", "sleeper_reaction"}


def test_export_columns_are_the_plotted_data(static):
    static.set(subgrade=30.0, Q=150.0)
    table = static.export_table()
    np.testing.assert_array_equal(table["rail_deflection_w"][1], static.line.get_ydata())
    np.testing.assert_array_equal(table["sleeper_reaction"][1], static.tops.get_data()[1])
    np.testing.assert_array_equal(table["x_sleeper"][1], static.tops.get_data()[0])
