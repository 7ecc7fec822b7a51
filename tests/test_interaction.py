"""Tests of railnb.interaction: the wheel on a discretely supported rail with Hertz contact.

Every number a test checks against comes from an independent source: Zimmermann's
smeared beam (railnb.track), the exact simply supported beam frequencies, Hertz' law
itself, Jenkins' P2 (railnb.methods), or the same model at halved/doubled resolution.
The runs here take 0.1–1 s each (the whole file ~30 s on 2 shared cores).
"""

import math

import numpy as np
import pytest

from railnb import _interaction, interaction, methods, model_comparison, track, winkler
from railnb.presets import CASE_STUDY

Q = CASE_STUDY.Q
V300 = 300 / 3.6


@pytest.fixture(scope="module")
def paper_run(case_track, wheel):
    """The paper's case: 300 km/h over its 5.35 m dip, here 1 mm deep."""
    return interaction.run(case_track, wheel, V300, interaction.cosine_dip(5.35, 1e-3))


# --- the beam element ------------------------------------------------------------------


def _simply_supported_frequency(shear_stiffness, n_el=40, length=1.0, EI=6.4e6, m=60.0):
    """Lowest frequency of a simply supported beam from railnb's elements (dense eig)."""
    h = length / n_el
    ke, me = _interaction.element_matrices(EI, m, h, shear_stiffness)
    N = 2 * (n_el + 1)
    K, M = np.zeros((N, N)), np.zeros((N, N))
    for e in range(n_el):
        sl = slice(2 * e, 2 * e + 4)
        K[sl, sl] += ke
        M[sl, sl] += me
    free = [i for i in range(N) if i not in (0, N - 2)]  # w = 0 at both ends
    from scipy.linalg import eigh

    w2 = eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True)[0]
    return math.sqrt(w2)


def test_euler_bernoulli_element_gives_the_exact_simply_supported_frequency():
    exact = (math.pi / 1.0) ** 2 * math.sqrt(6.4e6 / 60.0)
    assert _simply_supported_frequency(None) == pytest.approx(exact, rel=1e-6)


def test_timoshenko_element_gives_the_shear_corrected_frequency():
    # Simply supported, shear flexible, no rotary inertia: ω = ω_EB / √(1 + (π/L)² EI/κGA).
    kGA = 2.5e8
    exact = (math.pi) ** 2 * math.sqrt(6.4e6 / 60.0) / math.sqrt(1 + math.pi**2 * 6.4e6 / kGA)
    e20, e40 = (_simply_supported_frequency(kGA, n) / exact - 1 for n in (20, 40))
    assert 0 < e40 < 1e-4
    assert e20 / e40 == pytest.approx(4.0, rel=0.05)  # converges as h² (shear-dominated elements)
    # and it reduces to Euler–Bernoulli as κGA grows
    k_eb, m_eb = _interaction.element_matrices(6.4e6, 60.0, 0.15)
    k_t, m_t = _interaction.element_matrices(6.4e6, 60.0, 0.15, 1e30)
    np.testing.assert_allclose(k_t, k_eb, rtol=1e-12)
    np.testing.assert_allclose(m_t, m_eb, rtol=1e-12)


def test_timoshenko_rail_lowers_the_pinned_pinned_resonance(case_track):
    # The rail's Bloch mode at q = π (the pinned–pinned wave) with shear and rotary inertia.
    eb = case_track._bloch
    tim = case_track.replace(shear_stiffness=2.5e8, rotary_inertia=7850 * 3.06e-5)._bloch

    def pp(b):
        f = np.sort(np.abs(b.lam[-1].imag)) / (2 * np.pi)
        return f[np.argmin(abs(f - case_track.pinned_pinned_frequency))]

    assert pp(eb) == pytest.approx(case_track.pinned_pinned_frequency, rel=0.01)
    assert 0.75 * pp(eb) < pp(tim) < 0.95 * pp(eb)


def test_pinned_pinned_frequency_honours_the_rails_shear_and_rotary_inertia(case_track):
    """DiscreteTrack.pinned_pinned_frequency is the simply supported span's: for a Timoshenko rail
    the lower root of the frequency equation, computed here by its own (numpy's roots), the
    discrete track's own pinned–pinned wave (its Bloch mode at q = π), and Euler–Bernoulli's
    π/(2ℓ²)·√(EJ/m_r) in the limit κGA → ∞, ρJ → 0."""
    EJ, m, ell = case_track.E * case_track.J, case_track.rail_mass, case_track.spacing
    euler = math.pi / (2 * ell**2) * math.sqrt(EJ / m)
    assert case_track.pinned_pinned_frequency == pytest.approx(euler, rel=1e-14)
    kGA, rho_j = interaction.UIC60_SHEAR_STIFFNESS, interaction.STEEL_DENSITY * case_track.J
    tim = case_track.with_shear()
    assert (tim.shear_stiffness, tim.rotary_inertia) == (kGA, rho_j)
    q = math.pi / ell
    roots = np.roots([rho_j * m / kGA, -(m + rho_j * q**2 + EJ * q**2 * m / kGA), EJ * q**4])  # in ω²
    closed = math.sqrt(roots.real.min()) / (2 * math.pi)
    assert tim.pinned_pinned_frequency == pytest.approx(closed, rel=1e-12)
    assert round(tim.pinned_pinned_frequency) == 1070  # notebook 09: near the ~1 kHz quoted for UIC60
    f = np.sort(np.abs(tim._bloch.lam[-1].imag)) / (2 * np.pi)
    assert f[np.argmin(abs(f - closed))] == pytest.approx(closed, rel=0.01)  # the track's own wave
    # shear alone: ω_EB/√(1 + q²EJ/κGA); then the Euler–Bernoulli limit
    shear_only = case_track.replace(shear_stiffness=kGA).pinned_pinned_frequency
    assert shear_only == pytest.approx(euler / math.sqrt(1 + q**2 * EJ / kGA), rel=1e-12)
    for stiff in (1e12, 1e16):
        limit = case_track.replace(shear_stiffness=stiff, rotary_inertia=1e-6 * rho_j).pinned_pinned_frequency
        assert limit == pytest.approx(euler, rel=10 * EJ * q**2 / stiff + 1e-6)
    with pytest.raises(ValueError, match=r"^density \[kg/m\^3\]"):
        case_track.with_shear(density=-1.0)


def test_critical_speed_counts_the_sleepers(case_track):
    """One track critical speed per track: Winkler's c_cr of the rail with its sleepers' mass spread
    along it, m₀ = m_r + m_s/ℓ (the case's m0, so notebook 07's 1361 km/h), k = ρ_total/ℓ; the
    rail's mass alone would give 2786 km/h."""
    k = case_track.rho_total / case_track.spacing
    assert case_track.smeared_mass == pytest.approx(CASE_STUDY.m0, rel=1e-12)
    assert case_track.critical_speed == pytest.approx(
        winkler.critical_speed(CASE_STUDY.E, CASE_STUDY.J, CASE_STUDY.m0, CASE_STUDY.rho / CASE_STUDY.spacing), rel=1e-12)
    assert round(case_track.critical_speed * 3.6) == 1361
    assert round(float(winkler.critical_speed(case_track.E, case_track.J, case_track.rail_mass, k)) * 3.6) == 2786


# --- statics and the smeared support ---------------------------------------------------


def test_from_case_maps_the_layers_onto_the_paper_static_track(case_track):
    pad, sleeper, ballast, subgrade = CASE_STUDY.layers
    assert case_track.pad_stiffness == pytest.approx(1 / (1 / pad + 1 / sleeper))
    assert case_track.foundation_stiffness == pytest.approx(1 / (1 / ballast + 1 / subgrade))
    assert case_track.rho_total == pytest.approx(CASE_STUDY.rho, rel=1e-12)
    assert case_track.smeared_deflection(Q) == pytest.approx(CASE_STUDY.z_static, rel=1e-12)
    # the smeared mass is the case's m0, so Eq. (8) gives the paper's m_TRACK
    m0 = case_track.rail_mass + case_track.sleeper_mass / case_track.spacing
    assert m0 == pytest.approx(CASE_STUDY.m0)


def test_static_deflection_brackets_zimmermann_by_the_documented_ripple(case_track):
    z_sleeper, z_mid = case_track.static_deflection(Q, [0.0, 0.3])
    z_smeared = case_track.smeared_deflection(Q)
    assert z_sleeper < z_smeared < z_mid  # stiffer above a sleeper
    ripple = case_track.deflection_ripple
    assert ripple == pytest.approx((z_mid - z_sleeper) / 2 / z_smeared)
    assert 0.002 < ripple < 0.005  # ±0.33 % for the case study
    assert abs((z_mid + z_sleeper) / 2 / z_smeared - 1) < ripple


@pytest.mark.parametrize("rail", ["Euler–Bernoulli", "Timoshenko"])
def test_static_deflection_between_the_nodes_does_not_depend_on_the_elements(case_track, rail):
    """The elements' nodal solution is exact in statics; with each element's own share under
    a load inside it (clamped at both ends) so is the deflection anywhere: 4, 5 or 64
    elements a span give one influence line (without that share, z(5 cm)/z(0) − 1 was 28 %
    off on the Euler–Bernoulli rail at ℓ/4 and of the wrong sign on the Timoshenko rail)."""
    t = case_track if rail == "Euler–Bernoulli" else case_track.replace(
        shear_stiffness=2.5e8, rotary_inertia=7850 * case_track.J)
    x = np.array([0.0, 0.02, 0.05, 0.11, 0.2, 0.3, 0.45])
    fine = t.replace(element_size=t.spacing / 64).static_deflection(Q, x)
    for elements in (4, 5):
        z = t.replace(element_size=t.spacing / elements).static_deflection(Q, x)
        np.testing.assert_allclose(z, fine, rtol=1e-9, atol=0)
    # the clamped element's share is a³b³/(3EJh³) on the Euler–Bernoulli rail
    bloch = case_track._bloch
    a = np.array([0.01, 0.05, 0.1])
    b = bloch.h - a
    np.testing.assert_allclose(bloch.interior_compliance(a),
                               a**3 * b**3 / (3 * bloch.EI * bloch.h**3), rtol=1e-12)
    assert bloch.interior_compliance(np.array([0.0, bloch.h]))[0] == 0.0
    # a load a rounding off a sleeper, on either side of the ring's seam, is on the sleeper
    # (no NaN from a tiny element part, no jump to the next node)
    near = t.static_deflection(Q, np.array([1e-80, -1e-300, np.nextafter(t.length, 0.0), t.length]))
    np.testing.assert_allclose(near, t.static_deflection(Q, 0.0), rtol=1e-12)


def test_sleeper_passing_ripple_is_converged_at_the_default_elements(case_track, wheel):
    """The contact force on a perfect rail at 40 m/s, at the default ℓ/4 against ℓ/16: its
    largest excess over Q within 1.5 % (it was 21 % off before the elements' own share)."""
    def excess(t):
        r = interaction.run(t, wheel, 40.0, interaction.flat(1.2), before=0.0, after=0.0,
                            time_step=4e-6)
        n = round(t.spacing / (r.speed * r.time_step))
        return r.contact_force[n:2 * n].max() - Q

    default, fine = excess(case_track), excess(case_track.replace(element_size=0.6 / 16))
    assert fine > 300.0
    assert abs(default / fine - 1) < 0.015


def test_timoshenko_rail_gets_elements_that_its_shear_leaves_quasi_static(case_track, wheel):
    """An element's interior is taken quasi-statically, so its first mode clamped at both ends
    must lie well above what the model resolves: by default 8×, 4 elements a span on the
    Euler–Bernoulli rail (9×) and 27 on UIC60's Timoshenko rail (its shear puts ℓ/4 at 1.2×),
    where the paper's 5.35 m dip at 300 km/h is within 1 % of ℓ/48 (ℓ/4, before the elements'
    own share under the load, gave 13.9 kN: 60 % above it); below 4× is refused. A stiff shear
    asks for no more than the Euler–Bernoulli rail does."""
    timo = case_track.replace(shear_stiffness=2.5e8, rotary_inertia=7850 * case_track.J)
    assert timo.shear_length == pytest.approx(math.sqrt(case_track.E * case_track.J / 2.5e8))
    assert timo.elements_per_span == 27 and case_track.elements_per_span == 4
    assert timo.replace(rotary_inertia=0.0).elements_per_span == 27  # the default, carried on
    assert case_track.replace(shear_stiffness=1e12).elements_per_span == 4
    dip = interaction.cosine_dip(5.35, 1e-3)
    default = interaction.run(timo, wheel, V300, dip).peak_increment()
    fine = interaction.run(timo.replace(element_size=0.6 / 48), wheel, V300, dip).peak_increment()
    assert abs(default / fine - 1) < 0.01
    coarse = case_track.replace(element_size=0.15).replace(shear_stiffness=2.5e8)
    assert coarse.elements_per_span == 4  # an element size given is kept
    with pytest.raises(ValueError, match=r"element_size \[m\] must be in \(0, 0\.0446\d\] for this "
                                         r"Timoshenko rail: an element clamped at both ends must "
                                         r"vibrate at least 4× above .*got 0\.15 \(ℓ/4\)"):
        interaction.run(coarse, wheel, V300, dip)


def _scaled(case_track, spacing):
    """The same smeared track (k = ρ/ℓ, m₀) on sleepers at another spacing."""
    f = spacing / case_track.spacing
    return case_track.replace(spacing=spacing, pad_stiffness=case_track.pad_stiffness * f,
                              pad_damping=case_track.pad_damping * f,
                              sleeper_mass=case_track.sleeper_mass * f,
                              foundation_stiffness=case_track.foundation_stiffness * f,
                              foundation_damping=case_track.foundation_damping * f)


def test_slowly_moving_load_tends_to_zimmermann_as_the_spacing_shrinks(case_track):
    """The discrete track under a slowly moving constant load against the smeared
    (Winkler/Zimmermann) support: the deflection under the load, and its ripple from
    sleeper to mid-span, converge on Zimmermann's line as ℓ → 0 at fixed k = ρ/ℓ."""
    k = case_track.rho_total / case_track.spacing
    zimmermann = float(track.deflection_line(0.0, Q, case_track.E, case_track.J, k * 1.0, 1.0))
    errors = []
    for spacing in (0.6, 0.3, 0.15):
        t = _scaled(case_track, spacing)
        r = interaction.moving_load(t, Q, 2.0, 2 * spacing)
        z = r["rail_deflection"]
        errors.append(max(abs(z.max() / zimmermann - 1), abs(z.min() / zimmermann - 1)))
    assert errors[0] < 0.0075
    assert errors[1] < errors[0] / 4 and errors[2] < errors[1] / 4  # ~ℓ² (Fourier series)


@pytest.mark.parametrize("speed_ratio", [0.3, 0.6])
def test_moving_load_tends_to_winkler_as_the_spacing_shrinks(case_track, speed_ratio):
    """The discrete track under a constant load moving at 0.3 and 0.6 c_cr against the
    closed form of railnb.winkler: with a rigid pad, a negligible sleeper mass and the
    foundation k·ℓ, c·ℓ per seat (ζ = 0.1), the discrete rail is the Winkler rail sampled
    at the sleepers; as ℓ shrinks the deflection under the load (its mean over a span)
    converges on Winkler's w(0) — 0.1 % at 0.6 m, 0.01 % at 0.3 m — and its ripple vanishes."""
    E, J, m = case_track.E, case_track.J, case_track.rail_mass
    k = case_track.rho_total / case_track.spacing
    c = 0.1 * 2 * math.sqrt(k * m)
    V = speed_ratio * winkler.critical_speed(E, J, m, k)
    exact = winkler.deflection(0.0, V, Q, E, J, m, k, c)
    assert exact > 1.04 * winkler.deflection(0.0, 0.0, Q, E, J, m, k, c)  # a dynamic case
    errors, ripples = [], []
    for spacing in (0.6, 0.3, 0.15):
        t = interaction.DiscreteTrack(E, J, m, spacing, 1e12 * spacing, 0.0, 1e-3 * spacing,
                                      k * spacing, c * spacing, element_size=spacing / 4)
        z = interaction.moving_load(t, Q, V, 2 * spacing)["rail_deflection"]
        errors.append(abs(z.mean() / exact - 1))
        ripples.append((z.max() - z.min()) / exact)
    assert errors[0] < 2e-3 and errors[1] < 2e-4 and errors[2] < 1e-4
    assert ripples[0] < 5e-3 and ripples[1] < ripples[0] / 10 and ripples[2] < ripples[1] / 10


def test_slowly_moving_load_matches_the_static_discrete_track(case_track):
    r = interaction.moving_load(case_track, Q, 1.0, 0.6)
    z = r["rail_deflection"]
    static = case_track.static_deflection(Q, r["s"])
    np.testing.assert_allclose(z, static, rtol=2e-4)
    # the rail-seat force above a sleeper is Zimmermann's Ā·Q within the discreteness
    seat0 = r["rail_seat_force"][0]
    A = track.static_reaction_ratio(case_track.E, case_track.J, case_track.rho_total, 0.6)
    assert seat0 == pytest.approx(A * Q, rel=0.01)


# --- far from the defect ---------------------------------------------------------------


def test_far_from_the_defect_the_contact_force_is_the_wheel_load(case_track, wheel):
    r = interaction.run(case_track, wheel, 100 / 3.6, interaction.flat(6.0), before=0.0, after=0.0)
    P = r.contact_force
    assert P.mean() == pytest.approx(Q, rel=2e-4)
    ripple = (P.max() - P.min()) / 2
    assert 100 < ripple < 0.01 * Q  # the sleeper-passing ripple, ±0.7 kN at 100 km/h
    # rail deflection: Zimmermann within 1 % (the discreteness ±0.33 %, amplified by the
    # sleeper-passing frequency 46 Hz near the wheel-on-track resonance 39 Hz)
    z = r.rail_deflection / case_track.smeared_deflection(Q)
    assert abs(z - 1).max() < 0.01
    assert not r.lost_contact.any()


def test_the_run_starts_in_its_periodic_steady_state(case_track, wheel):
    """No start-up transient: the contact force repeats sleeper by sleeper from the first."""
    r = interaction.run(case_track, wheel, V300, interaction.flat(6.0), before=0.0, after=0.0)
    n = round(case_track.spacing / (r.speed * r.time_step))
    P = r.contact_force
    ripple = P.max() - P.min()
    assert ripple > 1000.0
    assert abs(P[:-5 * n] - P[5 * n:]).max() < 0.01 * ripple  # 0.2 % at 300 km/h, 0.6 % at 200
    # started from the plain static equilibrium instead, it rings for metres
    cold = interaction.run(case_track, wheel, V300, interaction.flat(6.0), before=0.0, after=0.0,
                           start="static").contact_force
    assert abs(cold[:-5 * n] - cold[5 * n:]).max() > 0.3 * ripple


@pytest.mark.parametrize("speed, time_step", [(5.0, 4e-4), (5.0, 1e-4), (50.0, 4e-5)])
def test_moving_load_starts_periodic_at_a_step_finer_than_its_default(case_track, speed,
                                                                      time_step):
    """A finer step than the default one, as a convergence check takes, balances the steady
    state on every s-th step; with the modes' own λ, not λ recovered from e^{λΔt} (which is
    off by 2πi/Δt for the fast modes a moving load keeps), it starts steady: the deflection
    and the seat force one sleeper span on are those at the start (they were 2.5 % and
    more than the seat force's size apart)."""
    r = interaction.moving_load(case_track, Q, speed, 2 * case_track.spacing,
                                time_step=time_step)
    z, seat = r["rail_deflection"], r["rail_seat_force"]
    k = int(np.argmin(abs(r["s"] - case_track.spacing)))
    assert abs(r["s"][k] - case_track.spacing) < 1e-9
    assert abs(z[k] - z[0]) < 1e-5 * abs(z).max()
    assert abs(seat[k] - seat[0]) < 1e-4 * abs(seat).max()


def test_hold_weights_are_exact_to_rounding_through_small_steps():
    """φ₁ and φ₂ of the first-order hold against their series in exact rational arithmetic,
    from |λΔt| = 1e-12 (where the quotients lose everything) past the switch at 1 to 3."""
    from fractions import Fraction

    def exact(z):
        x, y = Fraction(z.real), Fraction(z.imag)
        phi1, phi2 = [Fraction(0), Fraction(0)], [Fraction(0), Fraction(0)]
        pr, pi, fact = Fraction(1), Fraction(0), 1
        for j in range(45):  # zʲ/(j+1)! and zʲ/(j+2)!; the tail beyond, at |z| = 3: < 1e-33
            phi1[0] += pr / (fact * (j + 1))
            phi1[1] += pi / (fact * (j + 1))
            phi2[0] += pr / (fact * (j + 1) * (j + 2))
            phi2[1] += pi / (fact * (j + 1) * (j + 2))
            pr, pi, fact = pr * x - pi * y, pr * y + pi * x, fact * (j + 1)
        return complex(*map(float, phi1)), complex(*map(float, phi2))

    z = np.array([m * np.exp(1j * a) for m in (1e-12, 1e-4, 1e-2, 0.5, 0.999, 1.001, 3.0)
                  for a in np.linspace(np.pi / 2, np.pi, 5)])
    dt = 2e-5
    e, a0, a1 = _interaction.hold_weights(z / dt, dt)
    for zi, a0i, a1i in zip(z, a0, a1):
        phi1, phi2 = exact(zi)
        assert abs(a1i / dt - phi2) <= 4e-16 * abs(phi2)
        assert abs((a0i + a1i) / dt - phi1) <= 4e-16 * abs(phi1)


def test_sleeper_offset_is_a_shift_of_the_sleepers(case_track, wheel):
    dip = interaction.cosine_dip(5.35, 1e-3)
    a = interaction.run(case_track, wheel, V300, dip, sleeper_offset=0.0)
    b = interaction.run(case_track, wheel, V300, dip, sleeper_offset=0.6)
    c = interaction.run(case_track, wheel, V300, dip, sleeper_offset=0.3)
    np.testing.assert_allclose(a.contact_force, b.contact_force, rtol=1e-9)
    assert abs(a.contact_force - c.contact_force).max() > 100.0
    assert a.sleepers[0] >= a.s[0] and np.allclose(np.diff(a.sleepers), 0.6)
    assert 0.0 in np.round(a.sleepers, 12) and 0.3 in np.round(c.sleepers, 12)


# --- converged -------------------------------------------------------------------------


@pytest.mark.parametrize("change", ["time_step", "element_size", "length"])
def test_peak_increment_is_converged(case_track, wheel, paper_run, change):
    """Halve the time step, halve the element size, double the track: the peak dynamic
    increment of the contact force moves by less than 1 %."""
    dip = interaction.cosine_dip(5.35, 1e-3)
    if change == "time_step":
        other = interaction.run(case_track, wheel, V300, dip, time_step=paper_run.time_step / 2)
    elif change == "element_size":
        other = interaction.run(case_track.replace(element_size=case_track.element_size / 2),
                                wheel, V300, dip)
    else:
        other = interaction.run(case_track.replace(length=2 * case_track.length), wheel, V300, dip)
    a, b = paper_run.peak_increment(0, 8.35), other.peak_increment(0, 8.35)
    assert a > 5e3
    assert b == pytest.approx(a, rel=0.01)


def test_joint_impact_is_converged(case_track, wheel):
    joint = interaction.dipped_joint(5e-3, length=3.0)
    a = interaction.run(case_track, wheel, 160 / 3.6, joint, after=1.0)
    b = interaction.run(case_track, wheel, 160 / 3.6, joint, time_step=a.time_step / 2, after=1.0)
    c = interaction.run(case_track.replace(element_size=0.075), wheel, 160 / 3.6, joint, after=1.0)
    for other in (b, c):
        assert other.peak_increment() == pytest.approx(a.peak_increment(), rel=0.01)


# --- contact ---------------------------------------------------------------------------


def test_hertz_law_holds_at_every_step(paper_run, wheel):
    r = paper_run
    delta = r.wheel_displacement - r.rail_deflection - interaction.cosine_dip(5.35, 1e-3)(r.s)
    np.testing.assert_allclose(r.contact_force, wheel.hertz_constant * delta**1.5, rtol=1e-9)


def test_contact_loss_force_is_exactly_zero_in_the_air(case_track, wheel):
    """A deep, short dip at speed lifts the wheel: P = 0 exactly during the flight, the
    wheel is above the rail surface, and the landing force is reported."""
    dip = interaction.cosine_dip(1.0, 4e-3)
    r = interaction.run(case_track, wheel, V300, dip)
    lost = r.lost_contact
    assert lost.any()
    assert (r.contact_force[lost] == 0.0).all()
    assert (r.contact_force[~lost] > 0.0).all()
    gap = r.wheel_displacement - r.rail_deflection - dip(r.s)
    assert (gap[lost] <= 0.0).all() and (gap[~lost] > 0.0).all()
    (lift, land), (lift2, _), *_ = r.flights
    assert 0.0 < lift < land < lift2 < dip.end + 3.0
    assert r.landing_forces[0] == r.contact_force[(r.s >= land) & (r.s < lift2)].max()
    assert r.landing_forces[0] > 3 * Q  # the wheel lands hard: 460 kN


def test_linearised_contact_is_close_for_a_small_defect_and_unilateral(case_track, wheel):
    dip = interaction.cosine_dip(5.35, 1e-3)
    hz = interaction.run(case_track, wheel, V300, dip)
    lin = interaction.run(case_track, wheel, V300, dip, contact="linear")
    assert lin.peak_increment(0, 8.35) == pytest.approx(hz.peak_increment(0, 8.35), rel=0.02)
    deep = interaction.run(case_track, wheel, V300, interaction.cosine_dip(1.0, 4e-3), contact="linear")
    assert deep.lost_contact.any() and (deep.contact_force >= 0).all()


def test_primary_suspension_to_a_fixed_frame_adds_its_spring_quasi_statically(case_track):
    """A primary suspension k₁ to a sprung mass too heavy to move: on a long dip taken
    slowly the wheel follows the rail down and the spring unloads it,
    ΔP = −k₁(α + ΔP·c_rail + δ(Q + ΔP) − δ(Q)) − m_w·η̈, with c_rail the static
    compliance of the discrete rail and δ(P) = (P/C_H)^(2/3) Hertz' compression."""
    k1, lam, alpha, V = 5e6, 20.0, 1e-2, 20.0
    w = interaction.Wheel(1000.0, Q, suspension_stiffness=k1, sprung_mass=1e9)
    r = interaction.run(case_track, w, V, interaction.cosine_dip(lam, alpha), before=0.5, after=0.0)
    at = np.argmin(abs(r.s - lam / 2))
    c_rail = float(case_track.static_deflection(1.0, r.s[at] % case_track.spacing))
    inertia = w.mass * alpha / 2 * (2 * np.pi * V / lam) ** 2  # −m·η̈ at the bottom

    def delta(P):
        return (P / w.hertz_constant) ** (2 / 3)

    from scipy.optimize import brentq

    dP = brentq(lambda x: x + k1 * (alpha + x * c_rail + delta(Q + x) - delta(Q)) - inertia,
                -Q / 2, 0.0)
    assert dP < -30e3
    assert r.contact_force[at] - Q == pytest.approx(dP, rel=0.01)


def test_a_negligible_suspension_changes_nothing(case_track, wheel):
    tiny = interaction.Wheel(1000.0, Q, suspension_stiffness=100.0, sprung_mass=1.0)
    dip = interaction.cosine_dip(5.35, 1e-3)
    a = interaction.run(case_track, wheel, V300, dip).peak_increment(0, 8.35)
    b = interaction.run(case_track, tiny, V300, dip).peak_increment(0, 8.35)
    assert b == pytest.approx(a, rel=1e-4)


# --- the dipped joint ------------------------------------------------------------------


@pytest.mark.parametrize("speed_kmh, angle", [(100, 5e-3), (200, 3e-3)])
def test_dipped_joint_shows_p1_and_p2_and_p2_matches_jenkins(case_track, wheel, speed_kmh, angle):
    """P1, the first peak (the largest within 0.5 ms of the kink), falls in Jenkins' P1
    window of 0.25–0.5 ms (Jenkins et al., 1974, as commonly quoted), is the first local maximum, and is
    above P2; P2 between T_n/8 and T_n/2 (model_comparison.joint_peaks, which notebook 09 reads
    them with). Increments are measured from the same run on a perfect rail, which takes the
    sleeper-passing ripple out.

    Like with like: the beam model's contact P2 is 1.28–1.32 times the paper's model's own
    contact P2 (m_NSM/M of its force into the track after the kink) — the paper's is 22–24 %
    low; Jenkins' formula, the first peak of the force into the track damped to first order in
    ζ, is 0.88–0.93 of the paper's model's exact one (ζ = 0.17). The beam model's contact P2 also
    comes within ±5 % of Jenkins' formula (0.99–1.02 from 80 to 250 km/h): two different forces
    that happen to agree on this track, not a check of either."""
    V = speed_kmh / 3.6
    j = model_comparison.dipped_joint_forces(case_track, wheel, V, angle)
    d = model_comparison.equivalent_one_dof(case_track, wheel)
    p = j.beam_peaks
    assert 0.25e-3 <= p.p1_time <= 0.5e-3 and p.first_peak_time == p.p1_time
    jenkins = methods.jenkins_p2(Q, angle, V, wheel.mass, d.m_track, d.h_track, d.damping) - Q
    assert j.jenkins_p2 == pytest.approx(jenkins, rel=1e-12)
    assert p.p1 > 1.1 * p.p2
    assert p.p2 == pytest.approx(jenkins, rel=0.05)
    assert 1.25 < p.p2 / j.paper_contact_p2 < 1.35  # contact against contact: the paper's is 22–24 % low
    assert j.paper_contact_p2 == pytest.approx(j.mass_ratio * j.paper_track_p2, rel=1e-6)
    assert 0.85 < j.jenkins_p2 / j.paper_track_p2 < 0.95  # track against track: first order in ζ = 0.17


# --- profiles --------------------------------------------------------------------------


def test_profiles():
    dip = interaction.cosine_dip(4.0, 2e-3)
    s = np.linspace(-1, 5, 61)
    expected = np.where((s >= 0) & (s <= 4), 1e-3 * (1 - np.cos(2 * np.pi * s / 4)), 0.0)
    np.testing.assert_allclose(dip(s), expected, atol=1e-18)
    joint = interaction.dipped_joint(0.01, length=2.0)
    assert float(joint(1.0)) == pytest.approx(0.005)
    assert float(joint(0.5)) == pytest.approx(0.0025) and float(joint(2.5)) == 0.0
    samp = interaction.sampled_profile(s, expected)
    np.testing.assert_allclose(samp(s), expected)
    assert samp.feature == pytest.approx(20 * 0.1)  # one step per sample interval


def test_sampled_profile_runs_like_the_same_dip(case_track, wheel):
    s = np.linspace(0, 5.35, 536)  # every 10 mm
    dip = interaction.cosine_dip(5.35, 1e-3)
    a = interaction.run(case_track, wheel, V300, dip)
    b = interaction.run(case_track, wheel, V300, interaction.sampled_profile(s, dip(s)),
                        time_step=a.time_step)
    assert b.peak_increment(0, 8.35) == pytest.approx(a.peak_increment(0, 8.35), rel=0.01)


# --- bad input and refused settings ----------------------------------------------------


def test_bad_parameters_name_parameter_unit_range_and_value(case_track):
    args = dict(E=210e9, J=3.06e-5, rail_mass=60.0, spacing=0.6, pad_stiffness=2e8,
                pad_damping=3e4, sleeper_mass=120.0, foundation_stiffness=4e7,
                foundation_damping=5e4)
    with pytest.raises(ValueError, match=r"E \[Pa\] must be a finite number in \(0, inf\); got -1\.0"):
        interaction.DiscreteTrack(**{**args, "E": -1.0})
    with pytest.raises(ValueError, match=r"pad_damping \[N s/m\].*\[0, inf\).*-5\.0"):
        interaction.DiscreteTrack(**{**args, "pad_damping": -5.0})
    with pytest.raises(ValueError, match=r"length \[m\].*waves that run round it"):
        interaction.DiscreteTrack(**args, length=5.0)
    with pytest.raises(ValueError, match=r"mass \[kg\] must be a finite number in \(0, inf\); got 0\.0"):
        interaction.Wheel(0.0, Q)
    with pytest.raises(ValueError, match=r"suspension_stiffness \[N/m\] and sprung_mass \[kg\] go together"):
        interaction.Wheel(1000.0, Q, suspension_stiffness=1e6)
    with pytest.raises(ValueError, match=r"wavelength \[m\].*got 0\.0"):
        interaction.cosine_dip(0.0, 1e-3)
    with pytest.raises(ValueError, match=r"s \[m\] must be strictly increasing"):
        interaction.sampled_profile([0.0, 1.0, 1.0], [0.0, 1e-3, 0.0])
    with pytest.raises(TypeError):
        interaction.run(case_track, "wheel", 30.0, interaction.flat())
    with pytest.raises(ValueError, match=r"mass \[kg\] must be a single number; got an array"):
        interaction.Wheel([1000.0, 2000.0], Q)
    with pytest.raises(ValueError, match=r"E \[Pa\] must be a single number"):
        interaction.DiscreteTrack(**{**args, "E": np.array([210e9])})


def test_refuses_a_profile_finer_than_any_speed_can_step(case_track, wheel):
    """Its shortest feature sets the time step at every speed alike (20 steps along it, 40 by
    default), so that a span's steps do not fall with speed: the profile is named, not a
    speed that cannot help."""
    s = np.arange(0.0, 0.2, 2e-5)
    fine = interaction.sampled_profile(s, 1e-4 * np.sin(2 * np.pi * s / 0.1))
    for speed in (50.0, 150.0, 300.0):
        with pytest.raises(ValueError, match=r"the profile's shortest feature \[m\] .* must be at "
                                             r"least 0\.0012 .*at any speed; got 0\.0004 "):
            interaction.run(case_track, wheel, speed, fine)


def test_moving_load_refuses_a_step_that_makes_a_span_too_long(case_track):
    with pytest.raises(ValueError, match=r"time_step \[s\] must be a finite number in \[0\.003, .*"
                                         r"got 1e-06\. At 0\.01 m/s a sleeper span takes more than "
                                         r"20000 steps below it"):
        interaction.moving_load(case_track, Q, 0.01, 0.6, time_step=1e-6)


def test_moving_load_deflects_the_discrete_track_most_below_the_speed_limit_of_run(case_track):
    """What run's speed limit (0.9 V_s, V_s the critical speed of the rail with its sleepers'
    mass) is set against: the discrete track's own resonance, where a moving load deflects it
    most (1.11× static near 280 m/s for the case study), lies below it; the track critical
    speed c_cr of the rail alone (774 m/s) is far above."""
    static = case_track.static_deflection(Q, np.array([0.0, case_track.spacing / 2])).mean()
    speeds = np.array([100.0, 200.0, 250.0, 280.0, 310.0, 340.0])
    amplification = [interaction.moving_load(case_track, Q, v, 1.2)["rail_deflection"].max() / static
                     for v in speeds]
    assert speeds[int(np.argmax(amplification))] == 280.0 and round(max(amplification), 2) == 1.11
    with pytest.raises(ValueError, match=r"speed \[m/s\]"):
        interaction.run(case_track, interaction.Wheel(1000.0, Q), 345.0, interaction.flat())


def test_refuses_a_run_that_ends_with_the_wheel_in_the_air(case_track, wheel):
    """A 50 mrad joint at 300 km/h: the wheel is still flying when the run ends, 3 m after the
    joint; its landing, the largest force, would be missed, so the run is refused."""
    with pytest.raises(interaction.RunTooShort, match=r"after \[m\] must be longer than 3: the wheel, in the air "
                                         r"since s = .* has not landed when the run ends"):
        interaction.run(case_track, wheel, V300, interaction.dipped_joint(0.05))
    assert issubclass(interaction.RunTooShort, ValueError)  # a refusal like the others
    # 400 km/h over a 2 m, 10 mm dip: the wheel lands 10 mm before the run's end, its force
    # still rising (149.6 kN there; 388.6 kN at its peak, 1 m on)
    from railnb.model_comparison import map_track_and_wheel

    track_, wheel_ = map_track_and_wheel()
    deep = interaction.cosine_dip(2.0, 10e-3)
    with pytest.raises(interaction.RunTooShort, match=r"after \[m\] must be longer than 3: the wheel landed at "
                                         r"s = 4\.99\d m and its landing force was still rising"):
        interaction.run(track_, wheel_, 400 / 3.6, deep)
    longer = interaction.run(track_, wheel_, 400 / 3.6, deep, after=4.0)
    assert round(longer.landing_forces[-1] / 1e3, 1) == 388.6


def test_refuses_a_time_step_it_cannot_resolve(case_track, wheel):
    dip = interaction.cosine_dip(5.35, 1e-3)
    with pytest.raises(ValueError, match=r"time_step \[s\] must be in .*at least 10 steps per .* period"):
        interaction.run(case_track, wheel, V300, dip, time_step=2e-4)
    with pytest.raises(ValueError, match=r"time_step \[s\].*shortest feature"):
        interaction.run(case_track, wheel, V300, interaction.cosine_dip(0.05, 1e-5), time_step=6e-5)


def test_refuses_elements_too_coarse_and_speeds_near_critical(case_track, wheel):
    coarse = case_track.replace(element_size=0.6)
    with pytest.raises(ValueError, match=r"element_size \[m\].*elements per bending wavelength"):
        interaction.run(coarse, wheel, V300, interaction.cosine_dip(5.35, 1e-3))
    with pytest.raises(ValueError, match=r"speed \[m/s\] must be a finite number in \(0, 340\.24\d\]; got 345\.0\..*"
                                         r"below V_s = 378 m/s, the critical speed of the rail with its sleepers"):
        interaction.run(case_track, wheel, 345.0, interaction.cosine_dip(5.35, 1e-3))
    with pytest.raises(ValueError, match=r"speed \[m/s\].*critical speed"):
        interaction.run(case_track, wheel, 800.0, interaction.cosine_dip(5.35, 1e-3))
    with pytest.raises(ValueError, match=r"speed \[m/s\] must be at least .*moving_load"):
        interaction.run(case_track, wheel, 0.5, interaction.cosine_dip(5.35, 1e-3))


def test_runs_that_share_a_span_set_up_give_what_a_fresh_track_gives(wheel):
    """A root-find's runs differ only in the dip's depth, and share everything a run computes
    before its first step (``_interaction._span_setup``): the shared set-up changes no bit of
    a run, and is not sent along with the track to another process."""
    import pickle

    speed, lam = 200 / 3.6, 3.0
    shared = interaction.DiscreteTrack.from_case(CASE_STUDY)
    size = len(pickle.dumps(shared._bloch))  # its Bloch modes, solved
    first = interaction.run(shared, wheel, speed, interaction.cosine_dip(lam, 1e-3))
    again = interaction.run(shared, wheel, speed, interaction.cosine_dip(lam, 3e-3))
    inner = interaction.run(shared, interaction.Wheel(wheel.mass, 0.5 * wheel.load), speed,
                            interaction.cosine_dip(lam, 3e-3))
    assert len(_interaction._SETUPS[shared._bloch]) == 1  # one set-up served all three
    assert len(pickle.dumps(shared)) < size + 1000
    for load, sagitta, shown in ((wheel.load, 3e-3, again), (0.5 * wheel.load, 3e-3, inner),
                                 (wheel.load, 1e-3, first)):
        fresh = interaction.run(interaction.DiscreteTrack.from_case(CASE_STUDY), interaction.Wheel(wheel.mass, load),
                                speed, interaction.cosine_dip(lam, sagitta))
        for name in ("contact_force", "wheel_displacement", "rail_deflection", "rail_seat_force"):
            np.testing.assert_array_equal(getattr(shown, name), getattr(fresh, name), err_msg=name)
    assert first.contact_force.max() < again.contact_force.max()  # the depths differ: a real run each


def test_runs_in_threads_share_and_evict_set_ups_safely(wheel):
    """A dashboard may run the beam model in threads: runs at three speeds at once on one track
    (more settings than a track keeps, so set-ups are evicted as others are added) each give
    what the same run alone gives."""
    from concurrent.futures import ThreadPoolExecutor

    shared = interaction.DiscreteTrack.from_case(CASE_STUDY)
    speeds = [150 / 3.6, 200 / 3.6, 250 / 3.6] * 3
    dip = interaction.cosine_dip(3.0, 1e-3)
    with ThreadPoolExecutor(max_workers=3) as pool:
        peaks = list(pool.map(lambda v: interaction.run(shared, wheel, v, dip).contact_force.max(), speeds))
    alone = {v: interaction.run(interaction.DiscreteTrack.from_case(CASE_STUDY), wheel, v, dip).contact_force.max()
             for v in set(speeds)}
    assert peaks == [alone[v] for v in speeds]
    assert len(_interaction._SETUPS[shared._bloch]) <= _interaction._SETUPS_KEPT
