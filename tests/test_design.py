"""railnb.design: defect resonance speed, worst wavelength, fast peak table, total loads, lift-off."""

import numpy as np
import pytest

from railnb import defect, design, dynamics, loads, track
from railnb.presets import CASE_STUDY as C

CASE = (C.h_track, C.m_nsm, C.m_track)
# A second, softer and heavier track so nothing depends on the case study's numbers.
OTHER = (40e6, 1500.0, 300.0)


def test_worst_frequency_ratio_against_a_dense_grid():
    n = np.linspace(0.55, 0.8, 25001)
    peak, _ = defect.peak_response(n)
    n_star, top = design.worst_frequency_ratio()
    assert n_star == pytest.approx(n[np.argmax(peak)], abs=2e-5)
    assert top >= peak.max() - 1e-14
    # PHYSICS.md: global maximum near n ≈ 0.668, value ≈ 1.471 (printed 1.465 at n = 2/3).
    assert n_star == pytest.approx(0.668, abs=1e-3)
    assert top == pytest.approx(1.4708, abs=1e-4)


@pytest.mark.parametrize("wavelength", [0.8, 1.5, 12.0])
@pytest.mark.parametrize("trk", [CASE, OTHER])
def test_resonance_speed_against_brute_force_search(wavelength, trk):
    v_star = design.resonance_speed(wavelength, *trk)
    # Brute force on the exact dynamics.peak_track_force_increment, ±40 % around, 4001 speeds.
    speeds = v_star * np.linspace(0.6, 1.4, 4001)
    dq = dynamics.peak_track_force_increment(speeds, wavelength, 1e-3, *trk)
    best = speeds[np.argmax(dq)]
    assert v_star == pytest.approx(best, abs=2 * (speeds[1] - speeds[0]))
    assert dynamics.peak_track_force_increment(v_star, wavelength, 1e-3, *trk) >= dq.max() * (1 - 1e-12)
    # And over a coarse sweep of all speeds 5–2000 m/s the maximum is still there.
    coarse = np.geomspace(5.0, 2000.0, 3001)
    assert dynamics.peak_track_force_increment(coarse, wavelength, 1e-3, *trk).max() <= (
        dynamics.peak_track_force_increment(v_star, wavelength, 1e-3, *trk) * (1 + 1e-12)
    )


@pytest.mark.parametrize("speed_kmh", [80.0, 300.0])
def test_worst_wavelength_against_brute_force_and_inverse_of_resonance_speed(speed_kmh):
    speed = speed_kmh / 3.6
    lam = design.worst_wavelength(speed, *OTHER)
    lams = lam * np.linspace(0.5, 1.5, 4001)
    dq = dynamics.peak_track_force_increment(speed, lams, 1e-3, *OTHER)
    assert lam == pytest.approx(lams[np.argmax(dq)], abs=2 * (lams[1] - lams[0]))
    assert design.resonance_speed(lam, *OTHER) == pytest.approx(speed, rel=1e-14)


def test_resonance_speed_case_study_values():
    # T_n = 0.0257 s (PHYSICS.md); V* = λ/(n* T_n).
    n_star, _ = design.worst_frequency_ratio()
    assert design.resonance_speed(1.5, *CASE) == pytest.approx(1.5 / (n_star * C.natural_period))
    assert design.resonance_speed([1.0, 2.0], *CASE).shape == (2,)


# --- the fast table ----------------------------------------------------------------------------


def test_fast_peak_error_measured_against_exact():
    rng = np.random.default_rng(7)
    n = np.r_[rng.uniform(0, 64, 6000), rng.uniform(0, 3, 3000), 1.0, 1 - 1e-12, 2 / 3, 0.0, 64.0]
    exact, _ = defect.peak_response(n)
    err = np.abs(design.fast_peak_response(n) - exact)
    assert err.max() < 1e-5  # measured 7.8e-6
    big = np.r_[rng.uniform(64, 1000, 80), 64.5, 65.0, 999.5, 1000.0]
    exact_big, _ = defect.peak_response(big)
    assert np.abs(design.fast_peak_response(big) - exact_big).max() < 2e-7  # measured 1.4e-7


def test_fast_and_exact_load_ratio_agree_on_a_map():
    V = np.linspace(50, 400, 40)[:, None] / 3.6
    lam = np.linspace(1, 60, 30)[None, :]
    args = (V, lam, 1e-3, C.Q, *CASE)
    fast = design.force_ratio(*args, "track", fast=True)
    exact = design.force_ratio(*args, "track")
    scale = 1e-3 * C.h_track * C.mass_ratio / C.Q
    assert np.abs(fast - exact).max() < 1e-5 * scale


# --- loads -------------------------------------------------------------------------------------


@pytest.mark.parametrize("trk", [CASE, OTHER])
def test_force_per_sagitta_is_dynamics_peak_per_metre_for_each_force(trk):
    V = np.array([100.0, 250.0, 350.0]) / 3.6
    np.testing.assert_allclose(
        design.force_per_sagitta(V, 1.5, *trk, "track") * 2e-3,
        dynamics.peak_track_force_increment(V, 1.5, 2e-3, *trk),
        rtol=1e-13,
    )
    np.testing.assert_allclose(
        design.force_per_sagitta(V, 1.5, *trk) * 2e-3,  # the contact force is the default
        dynamics.peak_contact_force_increment(V, 1.5, 2e-3, *trk),
        rtol=1e-13,
    )


def test_contact_force_on_the_defect_against_a_dense_sampling():
    """P_max = max over the defect of h z + m_TRACK z'', sampled densely (dynamics)."""
    for V_kmh, lam in [(300.0, 1.5), (120.0, 8.0), (380.0, 0.9)]:
        V = V_kmh / 3.6
        t = np.linspace(0.0, lam / V, 200001)
        P = dynamics.contact_force_increment(t, V, lam, 1e-3, *CASE)
        got = design.force_per_sagitta(V, lam, *CASE) * 1e-3
        assert got == pytest.approx(P.max(), rel=1e-8)


def test_the_contact_force_has_no_worst_speed_the_track_force_has():
    """The force into the track peaks at the defect resonance speed and falls beyond; the
    contact force keeps growing with speed (module docstring)."""
    lam = 1.5
    v_star = design.resonance_speed(lam, *CASE)
    V = np.array([1.0, 3.0, 6.0, 12.0]) * v_star
    track = design.force_per_sagitta(V, lam, *CASE, "track")
    contact = design.force_per_sagitta(V, lam, *CASE)
    assert np.all(np.diff(track) < 0)  # past V* the force into the track only falls
    assert contact[1] > contact[0] * 3  # the contact force comes back far higher
    assert contact[3] / contact[2] == pytest.approx(4.0, rel=0.1)  # and grows like V²


def test_force_ratio_case_study_near_conclusion():
    # Conclusion: 9.24 %; with the exact peak at n = 2.5 and α = 1 mm, 9.3 % (PHYSICS.md: 9.3–9.6).
    V = 10.0 / (2.5 * C.natural_period)
    r = design.force_ratio(V, 10.0, 1e-3, C.Q, *CASE, "track")
    assert 0.092 < r < 0.096
    assert design.force_ratio(V, 10.0, 1e-3, C.Q, *CASE) < r  # the contact force: 7.6 %


def test_total_load_parts():
    """The dynamic part is the largest increment over the whole passage — the dip and the ringing
    after it, sampled densely here with railnb.defect (an independent search) — never less than
    the peak on the dip alone (railnb.dynamics), and 28 % above it for the contact force at
    300 km/h over 1.5 m (notebook 07: one definition with notebook 10's)."""
    V = np.linspace(50, 400, 8) / 3.6
    t = design.total_wheel_load(V, 1.5, 2e-3, C.Q, *CASE, cant_deficiency=0.08, force="track")
    assert t.force == "track"
    np.testing.assert_array_equal(t.static, C.Q)
    assert t.semi_static[0] == pytest.approx(loads.semi_static_load(C.Q, 0.08, 1.8, 1.5))
    np.testing.assert_allclose(t.total, t.static + t.semi_static + t.dynamic)
    contact = design.total_wheel_load(V, 1.5, 2e-3, C.Q, *CASE, cant_deficiency=0.08)
    assert contact.force == "contact"
    M = C.m_nsm + C.m_track
    mu = np.linspace(0.0, 8.0, 400001)
    for i, v in enumerate(V):
        n = 1.5 / (v * C.natural_period)
        F0 = 2e-3 * C.h_track * C.m_nsm / M
        assert t.dynamic[i] == pytest.approx(F0 * defect.track_force(mu, n, 0.0).max(), rel=1e-6)
        assert contact.dynamic[i] == pytest.approx(F0 * defect.contact_force(mu, n, C.m_nsm / M, 0.0).max(), rel=1e-6)
    on_dip = dynamics.peak_track_force_increment(V, 1.5, 2e-3, *CASE)
    assert np.all(t.dynamic >= on_dip * (1 - 1e-9))
    assert np.all(contact.dynamic >= dynamics.peak_contact_force_increment(V, 1.5, 2e-3, *CASE) * (1 - 1e-9))
    at_300 = (300 / 3.6, 1.5, 1e-3, C.Q, *CASE)
    dip_only = dynamics.peak_contact_force_increment(300 / 3.6, 1.5, 1e-3, *CASE)
    assert round(1 - dip_only / design.total_wheel_load(*at_300).dynamic, 2) == 0.28
    # damped, the passage's largest is smaller; straight track: no semi-static part
    assert design.total_wheel_load(*at_300, damping_ratio=0.1).dynamic < design.total_wheel_load(*at_300).dynamic
    assert design.total_wheel_load(80.0, 1.5, 1e-3, C.Q, *CASE).semi_static == 0.0


@pytest.mark.parametrize("V_kmh, lam, zeta", [(300.0, 1.5, 0.0), (200.0, 1.2, 0.1), (160.0, 3.0, 0.0)])
def test_contact_loss_sagitta_is_where_q_plus_p_reaches_zero(V_kmh, lam, zeta):
    """At α_lift the smallest Q + P over the whole passage (dip and ringing, sampled densely
    with railnb.defect.contact_force) is 0: shallower dips keep the wheel on the rail."""
    V = V_kmh / 3.6
    alpha = design.contact_loss_sagitta(V, lam, C.Q, *CASE, damping_ratio=zeta)
    M = C.m_nsm + C.m_track
    n = lam / (V * C.natural_period)
    F0_per_alpha = C.h_track * C.m_nsm / M
    mu = np.linspace(0.0, 6.0, 600001)
    lowest = defect.contact_force(mu, n, C.m_nsm / M, zeta).min()
    assert C.Q + alpha * F0_per_alpha * lowest == pytest.approx(0.0, abs=1e-6 * C.Q)
    # In a curve, the loaded wheel (+Q_I) lifts later, the unloaded one (−Q_I) earlier.
    assert design.contact_loss_sagitta(V, lam, C.Q, *CASE, zeta, 20e3) > alpha
    assert design.contact_loss_sagitta(V, lam, C.Q, *CASE, zeta, -20e3) < alpha


def test_sleeper_reaction_through_reaction_ratio():
    props = design.track_properties(C.layers, C.m_nsm)
    assert props.rho == pytest.approx(C.rho, rel=1e-12)
    assert props.h_track == pytest.approx(C.h_track, rel=1e-12)
    assert props.m_track == pytest.approx(C.m_track, rel=1e-12)
    assert props.reaction_ratio == pytest.approx(props.rho / props.h_track, rel=1e-12)  # Ā = ρ/h
    assert props.natural_period == pytest.approx(C.natural_period, rel=1e-12)
    assert design.sleeper_reaction(200e3, props.reaction_ratio) == pytest.approx(
        200e3 * track.static_reaction_ratio(C.E, C.J, C.rho, C.spacing)
    )


# --- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: design.resonance_speed(0.0, *CASE), r"^wavelength \[m\]"),
        (lambda: design.resonance_speed(1.0, -1.0, 1000, 400), r"^h \[N/m\]"),
        (lambda: design.worst_wavelength(np.nan, *CASE), r"^speed \[m/s\]"),
        (lambda: design.fast_peak_response(-0.1), r"^n \[-\]"),
        (lambda: design.force_ratio(50, 1, -1e-3, C.Q, *CASE), r"^sagitta \[m\]"),
        (lambda: design.force_ratio(1e-3, 60, 1e-3, C.Q, *CASE), r"N_MAX"),
        (lambda: design.force_ratio(50, 1, 1e-3, C.Q, *CASE, "wheel"), r"^force must be 'contact'"),
        (lambda: design.contact_loss_sagitta(50, 1, C.Q, *CASE, damping_ratio=1.0), r"^damping_ratio \[-\]"),
        (lambda: design.total_wheel_load(50, 1, 1e-3, C.Q, *CASE, cant_deficiency=-0.1),
         r"^cant_deficiency \[m\]"),
        (lambda: design.sleeper_reaction(1e5, 1.5), r"^reaction_ratio \[-\]"),
    ],
)
def test_bad_input_names_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()
