"""Notebook 02's dashboard: the track from the layers, Eq. (6)'s parts, and the transient's own phase ψ."""


import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import design, motion, units
from railnb.dashboards import _controls
from railnb.dashboards.equation_of_motion import EquationOfMotionDashboard
from railnb.presets import CASE_STUDY as CS, LAYER_NAMES


@pytest.fixture
def eom():
    d = EquationOfMotionDashboard()
    yield d
    plt.close(d.fig)



def test_the_track_comes_from_the_layers_and_masses(eom):
    eom.set(ballast=200.0, rail_pad=100.0, m0=400.0, m_nsm=1.8)
    v = eom.values()
    p = design.track_properties([units.kn_per_mm_to_n_per_m(v[k]) for k in LAYER_NAMES], 1800.0, m0=400.0)
    V, lam, a, zeta, h, m_nsm, m_track = eom.args()
    assert h == pytest.approx(float(p.h_track), rel=1e-12)
    assert m_track == pytest.approx(float(p.m_track), rel=1e-12)
    assert m_nsm == 1800.0 and a == units.mm_to_m(v["sagitta"]) / 2
    rows = eom.readout_rows()
    assert rows["h_TRACK | m_TRACK (Eq. 8)"] == (
        f"{_controls.fmt(units.n_per_m_to_kn_per_mm(p.h_track), 'kN/mm')} | {_controls.fmt(units.kg_to_tonne(p.m_track), 't')}")
    assert rows["T_n = 2π√(M/h_TRACK)"] == _controls.fmt(1e3 * p.natural_period, "ms")


def test_defaults_are_the_case_study_at_n_25(eom):
    V, lam, a, zeta, h, m_nsm, m_track = eom.args()
    assert h == pytest.approx(CS.h_track, rel=1e-9) and m_track == pytest.approx(CS.m_track, rel=1e-9)
    assert lam / V / CS.natural_period == pytest.approx(2.5, abs=1e-3)


def test_the_transient_line_is_eq6_with_its_own_phase_psi(eom):
    """The dotted line is A·e^(−ζω_n t)·sin(ω_d t − ψ) with ψ from transient_constants — not the
    steady state's φ, which Eq. (6) prints there (the erratum)."""
    for setting in ({}, {"damping_ratio": 0.2, "speed": 150.0}, {"wavelength": 1.5, "damping_ratio": 0.01}):
        eom.set(**setting)
        V, lam, a, zeta, h, m_nsm, m_track = eom.args()
        M = m_nsm + m_track
        wn = np.sqrt(h / M)
        n = lam / V * wn / (2 * np.pi)
        A, psi = motion.transient_constants(n, zeta, m_nsm / M)
        phi = motion.phase(n, zeta)
        x, shown = eom.transient.get_data()
        t = x * lam / V
        formula = units.m_to_mm(a * A * np.exp(-zeta * wn * t) * np.sin(wn * np.sqrt(1 - zeta**2) * t - psi))
        np.testing.assert_allclose(shown, formula, rtol=1e-9, atol=1e-12 * np.max(np.abs(formula)))
        printed = units.m_to_mm(a * A * np.exp(-zeta * wn * t) * np.sin(wn * np.sqrt(1 - zeta**2) * t - phi))
        assert np.max(np.abs(printed - shown)) > 0.1 * np.max(np.abs(shown))  # φ would not start at rest
        np.testing.assert_allclose(eom.steady.get_ydata(),
                                   units.m_to_mm(motion.steady_state(t, V, lam, a, zeta, h, m_nsm, m_track)),
                                   rtol=1e-12, atol=1e-15)
        rows = eom.readout_rows()
        assert rows["transient A (from rest)"] == _controls.fmt(units.m_to_mm(a) * A, "mm")
        assert rows["phase φ steady | ψ transient"] == (
            f"{_controls.fmt(np.degrees(phi), '°', 4)} | {_controls.fmt(np.degrees(psi), '°', 4)}")
        B = motion.magnification(n, zeta, m_nsm / M)
        assert rows["steady state a·|B|  (B)"] == (
            f"{_controls.fmt(units.m_to_mm(a) * abs(B), 'mm')}  ({_controls.fmt(B, '', 4)})")
        assert rows["transient left after 1 period"] == _controls.fmt(
            100 * np.exp(-2 * np.pi * zeta * n), "%", 3)


def test_stiffer_ballast_raises_h_and_n(eom):
    before = eom.args()
    eom.set(ballast=300.0)
    after = eom.args()
    assert after[4] > before[4] and after[6] < before[6]  # h up, m_TRACK down (Eq. 8)
    n = [lam / V * np.sqrt(h / (m + mt)) / (2 * np.pi) for V, lam, _, _, h, m, mt in (before, after)]
    assert n[1] > n[0]
    assert eom.readout_rows()["n = T₁/T_n = ω_n/ω"] == _controls.fmt(n[1], "", 4)


def test_labels_say_which_deflection(eom):
    assert "track deflection z" in eom.ax.get_ylabel()
    labels = [line.get_label() for line in eom.ax.get_lines()]
    assert any("ψ" in label for label in labels) and any("φ" in label for label in labels)
    assert "track_deflection_z" in eom.export_table()
