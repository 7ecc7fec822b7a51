"""Notebook 03's dashboard: Figure 1 is the track deflection; the wheel's displacement on request."""


import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import defect, design, dynamics, units
from railnb.dashboards import _controls
from railnb.dashboards.isolated_defect import TRACK_ONLY, WITH_WHEEL, IsolatedDefectDashboard
from railnb.presets import LAYER_NAMES


@pytest.fixture
def fig1():
    d = IsolatedDefectDashboard()
    yield d
    plt.close(d.fig)



def test_readout_in_mm_is_the_physics(fig1):
    fig1.set(speed=250.0, wavelength=3.0, sagitta=2.0, subgrade=40.0, m_nsm=1.3, m0=350.0)
    v = fig1.values()
    p = design.track_properties([units.kn_per_mm_to_n_per_m(v[k]) for k in LAYER_NAMES], 1300.0, m0=350.0)
    V = units.kmh_to_ms(250.0)
    h, m, mt = float(p.h_track), 1300.0, float(p.m_track)
    rows = fig1.readout_rows()
    z_max = dynamics.peak_track_deflection(V, 3.0, 2e-3, h, m, mt)
    assert rows["track z_max = α·(m_NSM/M)·max y"] == _controls.fmt(units.m_to_mm(z_max), "mm")
    z_end = dynamics.track_deflection(3.0 / V, V, 3.0, 2e-3, h, m, mt)
    assert rows["y(μ = 1)  |  track z(μ = 1)"].endswith(f"{units.m_to_mm(z_end):.4g}\u2009mm")
    mu = np.linspace(0.0, 1.0, 401)
    wheel = units.m_to_mm(dynamics.wheel_displacement(mu * 3.0 / V, V, 3.0, 2e-3, h, m, mt))
    k = int(np.argmax(wheel))
    assert rows["wheel z + η, largest"] == _controls.fmt(wheel[k], "mm") + f" at μ = {mu[k]:.3f}"
    v_star = design.resonance_speed(3.0, h, m, mt)
    assert rows["defect resonance speed V*"] == _controls.fmt(units.ms_to_kmh(v_star), "km/h", 4)
    T1, Tn = 3.0 / V, float(p.natural_period)
    assert rows["f₁ = V/λ  |  f_n = 1/T_n"] == f"{_controls.fmt(1 / T1, 'Hz', 3)}  |  {_controls.fmt(1 / Tn, 'Hz', 3)}"
    np.testing.assert_allclose(fig1.live.get_ydata(), defect.response(mu, T1 / Tn), rtol=1e-12, atol=1e-15)


def test_wheel_curve_on_request_is_the_wheel_displacement(fig1):
    assert fig1.controls["curves"].value == TRACK_ONLY
    assert len(fig1.wheel.get_xdata()) == 0 and not fig1.wheel_label.get_visible()
    assert fig1.ax.get_ylim() == (-1.6, 1.6)  # Figure 1's frame
    fig1.set(curves=WITH_WHEEL, wavelength=1.45)
    s = fig1.state()
    ts = s["track"]
    x, shown = fig1.wheel.get_data()
    expected = dynamics.wheel_displacement(x * s["T1"], s["V"], 1.45, s["alpha"], ts.h_track, ts.m_nsm, ts.m_track)
    np.testing.assert_allclose(shown, expected / (s["alpha"] * ts.mass_ratio), rtol=1e-12)
    # its difference from y is the dip, (M/m_NSM)·η/α
    dip = 0.5 * (1 - np.cos(2 * np.pi * x)) / ts.mass_ratio
    np.testing.assert_allclose(shown - fig1.live.get_ydata(), dip, rtol=1e-9, atol=1e-12)
    assert fig1.wheel_label.get_visible()
    low, high = fig1.ax.get_ylim()
    assert low <= np.min(shown) and high >= np.max(shown)
    fig1.set(curves=TRACK_ONLY)
    assert len(fig1.wheel.get_xdata()) == 0 and fig1.ax.get_ylim() == (-1.6, 1.6)


def test_worst_wavelength_on_the_slider_grid(fig1):
    """Notebook 03's prompt: at 300 km/h the grid's 1.45 m is the nearest to λ* = n*·V·T_n."""
    ts = fig1.state()["track"]
    lam_star = design.worst_wavelength(units.kmh_to_ms(300.0), ts.h_track, ts.m_nsm, ts.m_track)
    control = fig1.controls["wavelength"]
    grid = control.min + control.step * np.round((np.array([1.40, 1.45]) - control.min) / control.step)
    peaks = []
    for lam in grid:
        fig1.set(wavelength=float(lam))
        peaks.append(fig1.state()["peak"])
    assert abs(grid[1] - lam_star) < abs(grid[0] - lam_star)
    assert peaks[1] > peaks[0]


def test_labels_say_track_deflection(fig1):
    assert "track deflection" in fig1.ax.get_ylabel()
    assert "wheel_displacement" in fig1.export_table()
