"""railnb.irregularity: spectra, random profiles, and the wheel's response to them."""

import numpy as np
import pytest
from scipy.integrate import quad

from railnb import defect, dynamics, irregularity as ir, motion
from railnb.presets import CASE_STUDY as CS

H, M_NSM, M_TRACK = CS.h_track, CS.m_nsm, CS.m_track
LOW = ir.german_spectrum("low")


# -- spectra ------------------------------------------------------------------------------------


def test_fra_formula_and_units():
    # S = k A_v Ω_c² / (Ω² (Ω² + Ω_c²)), A_v in cm²·rad/m → m²·rad/m with 1e-4.
    sp = ir.fra_spectrum(4)
    w = 0.5
    expected = 0.25 * 0.5376e-4 * 0.8245**2 / (w**2 * (w**2 + 0.8245**2))
    assert sp(w) == pytest.approx(expected, rel=1e-14)
    assert ir.fra_spectrum(4, k=1.0)(w) == pytest.approx(4 * expected, rel=1e-14)
    assert sp.wavelength_band == pytest.approx((1.524, 304.8))


def test_german_formula_and_band():
    sp = ir.german_spectrum("high")
    w = 1.3
    expected = 1.080e-6 * 0.8246**2 / ((w**2 + 0.0206**2) * (w**2 + 0.8246**2))
    assert sp(w) == pytest.approx(expected, rel=1e-14)
    assert sp.wavelength_band == pytest.approx((0.5, 80.0))
    # Low disturbance is the better track, everywhere.
    w = np.geomspace(*LOW.band, 50)
    assert np.all(LOW(w) < sp(w))


def test_fra_classes_get_better_with_class_number():
    w = np.geomspace(*ir.FRA_BAND, 20)
    levels = np.array([ir.fra_spectrum(c)(w) for c in range(1, 7)])
    assert np.all(np.diff(levels, axis=0) < 0)


def test_fra_constants_scale_as_the_squared_mco_limits():
    # The A_v of classes 1–6 are proportional to the squares of the FRA 62-ft
    # mid-chord-offset profile limits 3, 2.75, 2.25, 2, 1.25, 0.5 in (an observation
    # recorded in the module docstring), and with k = 1 each limit is 2.0 σ of the
    # 62-ft MCO over 1.524–304.8 m.
    limits_in = {1: 3.0, 2: 2.75, 3: 2.25, 4: 2.0, 5: 1.25, 6: 0.5}
    ratio = {c: ir.FRA_AV[c] / limits_in[c] ** 2 for c in limits_in}
    # (within 1.2 %: the printed A_v have 3–5 significant figures)
    assert max(ratio.values()) / min(ratio.values()) == pytest.approx(1.0, abs=0.012)
    chord = 62 * 0.3048
    for c, limit in limits_in.items():
        sp = ir.fra_spectrum(c, k=1.0)
        var, _ = quad(lambda w: sp(w) * (1 - np.cos(w * chord / 2)) ** 2, *sp.band, limit=400)
        assert limit * 0.0254 / np.sqrt(var) == pytest.approx(2.0, abs=0.03)


def test_per_cycle_conversion_preserves_variance():
    sp = ir.fra_spectrum(5)
    lo, hi = sp.band
    per_cycle, _ = quad(lambda f: ir.spectral_density_per_cycle(f, sp), lo / (2 * np.pi),
                        hi / (2 * np.pi), limit=200)
    assert per_cycle == pytest.approx(ir.profile_variance(sp), rel=1e-8)


@pytest.mark.parametrize("name", list(ir.SPECTRA))
def test_closed_form_variance_equals_quadrature(name):
    sp = ir.SPECTRA[name]
    numeric, _ = quad(sp, *sp.band, limit=400, epsrel=1e-12)
    assert ir.profile_variance(sp) == pytest.approx(numeric, rel=1e-9)
    # A sub-band.
    band = (0.1, 2.0)
    numeric, _ = quad(sp, *band, limit=400, epsrel=1e-12)
    assert ir.profile_variance(sp, band) == pytest.approx(numeric, rel=1e-9)


def test_scaled_spectrum():
    assert LOW.scaled(2.0)(0.3) == pytest.approx(2 * LOW(0.3), rel=1e-15)
    assert ir.profile_variance(LOW.scaled(3.0)) == pytest.approx(3 * ir.profile_variance(LOW))


def test_spectral_density_broadcasts():
    w = np.geomspace(0.1, 10, 7)
    assert ir.spectral_density(w, LOW).shape == (7,)
    assert isinstance(ir.spectral_density(1.0, LOW), float)


# -- random profile ------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["FRA class 4", "German low disturbance"])
def test_profile_variance_matches_spectrum_integral(name):
    sp = ir.SPECTRA[name]
    # Over the whole (periodic) length: the band integral, for any seed and length.
    for length, seed in ((1.3 * sp.wavelength_band[1], 1), (10 * sp.wavelength_band[1], 7)):
        p = ir.random_profile(sp, length, 0.25, seed=seed)
        assert np.var(p.eta) == pytest.approx(ir.profile_variance(sp), rel=1e-9)
        assert abs(np.mean(p.eta)) < 1e-12 * np.std(p.eta)
    # Over half the length it scatters: the mean over 24 seeds is within 3 standard
    # errors of the integral (sampling error estimated from the same 24 draws).
    half = np.array([
        np.var(ir.random_profile(sp, 4 * sp.wavelength_band[1], 0.25, seed=s).eta[: int(8 * sp.wavelength_band[1])])
        for s in range(24)
    ])
    assert abs(half.mean() - ir.profile_variance(sp)) < 3 * half.std(ddof=1) / np.sqrt(half.size)
    assert half.std() > 0.01 * half.mean()  # there is sampling error to speak of


def test_profile_is_reproducible_and_seed_dependent():
    a = ir.random_profile(LOW, 500.0, 0.2, seed=3)
    b = ir.random_profile(LOW, 500.0, 0.2, seed=3)
    c = ir.random_profile(LOW, 500.0, 0.2, seed=4)
    np.testing.assert_array_equal(a.eta, b.eta)
    assert not np.allclose(a.eta, c.eta)
    g = ir.random_profile(LOW, 500.0, 0.2, seed=np.random.default_rng(3))
    np.testing.assert_array_equal(a.eta, g.eta)
    assert a.x[1] - a.x[0] == pytest.approx(0.2)
    assert a.x.size == 2500


def test_profile_is_roughly_gaussian():
    p = ir.random_profile(LOW, 4000.0, 0.2, seed=11)
    s = p.eta.std()
    inside = np.mean(np.abs(p.eta) <= 2 * s)
    assert inside == pytest.approx(0.9545, abs=0.02)


def test_profile_sub_band():
    band = (2 * np.pi / 20, 2 * np.pi / 2)
    p = ir.random_profile(LOW, 800.0, 0.1, seed=0, band=band)
    assert np.var(p.eta) == pytest.approx(ir.profile_variance(LOW, band), rel=1e-9)
    spectrum = np.abs(np.fft.rfft(p.eta)) ** 2
    w = 2 * np.pi * np.fft.rfftfreq(p.x.size, 0.1)
    outside = (w < band[0] - 2 * np.pi / 800.0) | (w > band[1] + 2 * np.pi / 800.0)
    assert spectrum[outside].max() < 1e-20 * spectrum.max()


# -- the wheel's response -----------------------------------------------------------------------


def test_frequency_response_matches_motion_magnification():
    w_n = np.sqrt(H / (M_NSM + M_TRACK))
    r = np.array([0.1, 0.5, 0.99, 1.0, 2.0, 10.0])
    for zeta in (0.05, 0.3):
        h_z = ir.frequency_response(r * w_n, H, M_NSM, M_TRACK, zeta)
        with np.errstate(divide="ignore"):
            expected = motion.magnification(1 / r, zeta, M_NSM / (M_NSM + M_TRACK))  # n = ω_n/ω
        np.testing.assert_allclose(np.abs(h_z), np.abs(expected), rtol=1e-12)
    assert ir.frequency_response(0.0, H, M_NSM, M_TRACK, 0.1) == 0
    assert abs(ir.frequency_response(1e9, H, M_NSM, M_TRACK, 0.1)) == pytest.approx(
        M_NSM / (M_NSM + M_TRACK), rel=1e-6
    )


@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.5])
def test_frequency_domain_integral_matches_adaptive_quadrature(zeta):
    V = 250 / 3.6
    w_n = np.sqrt(H / (M_NSM + M_TRACK))
    f = lambda w: abs(ir.frequency_response(V * w, H, M_NSM, M_TRACK, zeta)) ** 2 * LOW(w)
    var, _ = quad(f, *LOW.band, points=[w_n / V], limit=1000, epsrel=1e-12)
    assert ir.deflection_std(LOW, V, H, M_NSM, M_TRACK, zeta) == pytest.approx(np.sqrt(var), rel=1e-5)


@pytest.mark.parametrize("force", ir.FORCES)
@pytest.mark.parametrize("zeta", [0.02, 0.3])
def test_force_sigma_matches_adaptive_quadrature_of_the_force_response(force, zeta):
    V = 250 / 3.6
    w_n = np.sqrt(H / (M_NSM + M_TRACK))
    f = lambda w: abs(ir.force_response(V * w, H, M_NSM, M_TRACK, zeta, force)) ** 2 * LOW(w)
    var, _ = quad(f, *LOW.band, points=[w_n / V], limit=1000, epsrel=1e-12)
    assert ir.load_std(LOW, V, H, M_NSM, M_TRACK, zeta, force=force) == pytest.approx(np.sqrt(var), rel=1e-5)
    w = np.geomspace(*LOW.band, 7)
    np.testing.assert_allclose(ir.load_density(w, LOW, V, H, M_NSM, M_TRACK, zeta, force), f(w), rtol=1e-12)


def test_force_responses_are_the_two_free_bodies():
    # F = (h + iΓω) z and P = −m(z'' + η'') = m ω² (z + η), for η = e^{iωt}; and P = F + m_TRACK z''.
    w = np.array([3.0, 80.0, 245.0, 900.0])
    zeta = 0.15
    gamma = 2 * zeta * np.sqrt(H * (M_NSM + M_TRACK))
    z = ir.frequency_response(w, H, M_NSM, M_TRACK, zeta)
    F = ir.force_response(w, H, M_NSM, M_TRACK, zeta)
    P = ir.force_response(w, H, M_NSM, M_TRACK, zeta, "contact")
    np.testing.assert_allclose(F, (H + 1j * gamma * w) * z, rtol=1e-13)
    np.testing.assert_allclose(P, F - M_TRACK * w**2 * z, rtol=1e-12)
    # Without track mass the two forces are one.
    np.testing.assert_allclose(ir.force_response(w, H, M_NSM, 0.0, zeta, "contact"),
                               ir.force_response(w, H, M_NSM, 0.0, zeta), rtol=1e-12)


def test_contact_force_density_does_not_fall_off_at_short_waves():
    # On S ∝ Ω⁻⁴ (Ω ≫ Ω_c) |P/η|²S → m²(m_TRACK/M)² V⁴ A Ω_c², a constant, while the
    # density of F falls like Ω⁻²: the band's short end decides σ_P, not σ_F.
    V, zeta = 300 / 3.6, 0.1
    M = M_NSM + M_TRACK
    w = np.array([200.0, 400.0, 800.0])  # far beyond the band: the formula's limit
    P = ir.load_density(w, LOW, V, H, M_NSM, M_TRACK, zeta, "contact")
    F = ir.load_density(w, LOW, V, H, M_NSM, M_TRACK, zeta)
    plateau = M_NSM**2 * (M_TRACK / M) ** 2 * V**4 * LOW.A * LOW.omega_c**2
    np.testing.assert_allclose(P, plateau, rtol=2e-3)
    assert F[0] / F[1] == pytest.approx(4.0, rel=0.02) and F[1] / F[2] == pytest.approx(4.0, rel=0.01)
    # Inside the band: cutting the short end takes more from σ_P than from σ_F (relative).
    full = [ir.load_std(LOW, V, H, M_NSM, M_TRACK, zeta, force=f) for f in ir.FORCES]
    cut = [ir.load_std(LOW, V, H, M_NSM, M_TRACK, zeta, band=(LOW.band[0], 2 * np.pi / 1.0), force=f)
           for f in ir.FORCES]
    assert cut[0] / full[0] > cut[1] / full[1]


@pytest.mark.parametrize("force", ir.FORCES)
def test_time_domain_sigma_matches_frequency_domain_sigma(force):
    p = ir.random_profile(LOW, 2000.0, 0.025, seed=5)
    for kmh in (120, 300):
        V = kmh / 3.6
        dq = ir.force_increment(p.eta, 0.025, V, H, M_NSM, M_TRACK, 0.1, force=force)
        assert dq.std() == pytest.approx(ir.load_std(LOW, V, H, M_NSM, M_TRACK, 0.1, force=force), rel=0.005)


def test_time_domain_needs_steps_short_against_the_natural_period():
    # At 20 km/h a sample passes every 9 ms, 2.9 per T_n at Δx = 0.05 m: the kinks of the
    # piecewise-linear profile take 42 % off σ_F at the samples; 14 per T_n (Δx = 0.01 m) 1.6 %.
    V = 20 / 3.6
    sigma = ir.load_std(LOW, V, H, M_NSM, M_TRACK, 0.1)
    ratio = {}
    for dx in (0.05, 0.01):
        p = ir.random_profile(LOW, 500.0, dx, seed=1)
        ratio[dx] = ir.force_increment(p.eta, dx, V, H, M_NSM, M_TRACK, 0.1).std() / sigma
    assert ratio[0.05] == pytest.approx(0.58, abs=0.01)
    assert ratio[0.01] == pytest.approx(0.984, abs=0.002)


def test_both_forces_from_one_run():
    p = ir.random_profile(LOW, 400.0, 0.05, seed=4)
    args = (p.eta, 0.05, 200 / 3.6, H, M_NSM, M_TRACK, 0.1)
    F, P = ir.force_increment(*args, force=("track", "contact"))
    np.testing.assert_array_equal(F, ir.force_increment(*args))
    np.testing.assert_array_equal(P, ir.force_increment(*args, force="contact"))


def test_time_domain_sigma_on_a_band():
    band = (2 * np.pi / 20.0, 2 * np.pi / 1.0)
    p = ir.random_profile(LOW, 1000.0, 0.05, seed=3, band=band)
    V = 250 / 3.6
    for force in ir.FORCES:
        dq = ir.force_increment(p.eta, 0.05, V, H, M_NSM, M_TRACK, 0.1, force=force)
        assert dq.std() == pytest.approx(ir.load_std(LOW, V, H, M_NSM, M_TRACK, 0.1, band, force), rel=0.01)


@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_time_domain_forces_reproduce_the_whole_passage(zeta):
    # From rest over a 12 m dip and two dip lengths after it: F and P against
    # railnb.defect.track_force / contact_force (closed form), away from the dip's ends
    # where the sampled profile kinks (there ż is the mean of its two sides).
    wavelength, alpha, dx = 12.0, 2e-3, 0.002
    x = np.arange(int(round(3 * wavelength / dx))) * dx
    eta = np.where(x <= wavelength, alpha / 2 * (1 - np.cos(2 * np.pi * x / wavelength)), 0.0)
    M = M_NSM + M_TRACK
    F0 = alpha * H * M_NSM / M
    mu = x / wavelength
    away = (np.abs(mu - 1.0) > 2 * dx / wavelength) & (mu > 2 * dx / wavelength)
    for kmh in (80.0, 200.0, 350.0):
        V = kmh / 3.6
        n = wavelength / V / CS.natural_period
        F = ir.force_increment(eta, dx, V, H, M_NSM, M_TRACK, zeta, from_rest=True)
        P = ir.force_increment(eta, dx, V, H, M_NSM, M_TRACK, zeta, force="contact", from_rest=True)
        np.testing.assert_allclose(F[away], F0 * defect.track_force(mu[away], n, zeta), atol=2e-5 * F0)
        np.testing.assert_allclose(P[away], F0 * defect.contact_force(mu[away], n, M_NSM / M, zeta),
                                   atol=2e-5 * F0)
        # The contact force jumps where the dip's curvature does; the force into the track does not.
        jump = (M_TRACK / M) / (2 * n * n) * F0
        assert P[1] == pytest.approx(-jump, rel=0.02) and abs(F[1]) < 0.02 * jump


def test_doubling_the_spectrum_scales_sigma_by_sqrt_two():
    V = 200 / 3.6
    one = ir.load_std(LOW, V, H, M_NSM, M_TRACK, 0.1)
    two = ir.load_std(LOW.scaled(2.0), V, H, M_NSM, M_TRACK, 0.1)
    assert two / one == pytest.approx(np.sqrt(2), rel=1e-12)
    # In the time domain too (same seed: the profile scales by √2 exactly).
    a = ir.random_profile(LOW, 400.0, 0.1, seed=2)
    b = ir.random_profile(LOW.scaled(2.0), 400.0, 0.1, seed=2)
    np.testing.assert_allclose(b.eta, np.sqrt(2) * a.eta, rtol=1e-11, atol=0)
    za = ir.track_deflection(a.eta, 0.1, V, H, M_NSM, M_TRACK, 0.1)
    zb = ir.track_deflection(b.eta, 0.1, V, H, M_NSM, M_TRACK, 0.1)
    assert zb.std() / za.std() == pytest.approx(np.sqrt(2), rel=1e-10)


def test_time_domain_reproduces_the_isolated_defect():
    # From rest, undamped: the paper's Eq. (9) through railnb.dynamics.track_deflection.
    wavelength, alpha, dx = 12.0, 2e-3, 0.002
    x = np.arange(0.0, wavelength + dx / 2, dx)
    eta = alpha / 2 * (1 - np.cos(2 * np.pi * x / wavelength))
    for kmh in (80.0, 200.0, 350.0):
        V = kmh / 3.6
        z = ir.track_deflection(eta, dx, V, H, M_NSM, M_TRACK, 0.0, from_rest=True)
        exact = dynamics.track_deflection(x / V, V, wavelength, alpha, H, M_NSM, M_TRACK)
        np.testing.assert_allclose(z, exact, atol=1e-6 * alpha)


def test_stationary_response_is_periodic_and_independent_of_start():
    p = ir.random_profile(LOW, 300.0, 0.1, seed=9)
    V = 160 / 3.6
    z = ir.track_deflection(p.eta, 0.1, V, H, M_NSM, M_TRACK, 0.1)
    shifted = ir.track_deflection(np.roll(p.eta, 700), 0.1, V, H, M_NSM, M_TRACK, 0.1)
    np.testing.assert_allclose(np.roll(z, 700), shifted, atol=1e-9 * np.abs(z).max())


def test_sigma_broadcasts_over_speed_and_stiffness():
    V = np.array([100.0, 200.0, 300.0]) / 3.6
    h = np.array([[60e6], [120e6]])
    s = ir.load_std(LOW, V, h, M_NSM, M_TRACK, 0.1)
    assert s.shape == (2, 3)
    assert s[1, 2] == pytest.approx(ir.load_std(LOW, V[2], 120e6, M_NSM, M_TRACK, 0.1), rel=1e-12)
    # Faster is worse on this spectrum and track.
    assert np.all(np.diff(s, axis=1) > 0)


def test_design_values_and_confidence():
    assert [round(float(ir.confidence(t)), 4) for t in (1, 2, 3)] == [0.6827, 0.9545, 0.9973]
    np.testing.assert_allclose(ir.design_load_increment(5e3, np.array([1, 2, 3])), [5e3, 10e3, 15e3])


# -- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: ir.fra_spectrum(7), r"track_class \[-\] must be an integer in \[1, 6\]; got 7"),
        (lambda: ir.fra_spectrum(3, k=0.0), r"k \[-\] must be a finite number in \(0, inf\); got 0.0"),
        (lambda: ir.german_spectrum("medium"), r"level must be one of \['high', 'low'\]; got 'medium'"),
        (lambda: ir.spectral_density(-1.0, LOW), r"omega \[rad/m\] .* \(0, inf\); got -1.0"),
        (lambda: ir.random_profile(LOW, 50.0, 0.1), r"length \[m\] .*; got 50.0.*longest wavelength"),
        (lambda: ir.random_profile(LOW, 100.0, 0.3), r"spacing \[m\] .* \(0, 0.25\]; got 0.3"),
        (lambda: ir.random_profile(LOW, 100.0, 0.1, band=(0.01, 1.0)), r"band \[rad/m\] must lie inside"),
        (lambda: ir.deflection_std(LOW, 50.0, H, M_NSM, M_TRACK, 0.0),
         r"damping_ratio \[-\] .* \[0.01, 2\]; got 0.0"),
        (lambda: ir.load_std(LOW, -5.0, H, M_NSM, M_TRACK, 0.1), r"speed \[m/s\] .*; got -5.0"),
        (lambda: ir.track_deflection([0.0, 1e-3], 0.1, 50.0, H, M_NSM, M_TRACK, 0.0),
         r"damping_ratio \[-\] must be in \(0, 2\] .*; got 0.0"),
        (lambda: ir.track_deflection(np.zeros((2, 3)), 0.1, 50.0, H, M_NSM, M_TRACK, 0.1),
         r"eta \[m\] must be a 1-D array"),
        (lambda: ir.design_load_increment(-1.0, 2), r"sigma \[N\] .*; got -1.0"),
        (lambda: ir.design_load_increment(1.0, -2), r"coverage \[-\] .*; got -2"),
        (lambda: ir.load_std(LOW, 50.0, H, M_NSM, M_TRACK, 0.1, force="wheel"), r"force must be 'track'"),
        (lambda: ir.force_increment([0.0, 1e-3], 0.1, 50.0, H, M_NSM, M_TRACK, 0.1, force="P"),
         r"force must be 'track' .*; got 'P'"),
    ],
)
def test_bad_values_raise_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize(
    "call",
    [
        lambda: ir.fra_spectrum("4"),
        lambda: ir.fra_spectrum(True),
        lambda: ir.spectral_density("1", LOW),
        lambda: ir.spectral_density(1.0, "German low"),
        lambda: ir.load_std(LOW, None, H, M_NSM, M_TRACK, 0.1),
        lambda: ir.random_profile(LOW, 100.0, 0.1, band=3.0),
    ],
)
def test_non_numbers_raise_type_error(call):
    with pytest.raises(TypeError):
        call()


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.3, 1.0, 2.0])
@pytest.mark.parametrize("dt", [1e-6, 1e-5, 3e-3, 2e-2, 0.1])
def test_the_step_matrices_are_scipys_exponential(zeta, dt):
    """railnb._discrete's one-step matrices (its own exponential of the balanced matrix, no
    LAPACK) against scipy.linalg.expm of the plain one, for the case study's track from tiny
    to coarse steps, undamped to overdamped: each column within 2e-12 of its largest entry."""
    from scipy import linalg

    from railnb import _discrete

    h, M = 85.396e6, 1426.0  # the case study's h_TRACK [N/m] and M [kg]
    gamma = 2.0 * zeta * np.sqrt(h * M)
    big = np.zeros((4, 4))
    big[:2, :2] = [[0.0, 1.0], [-h / M, -gamma / M]]
    big[1, 2], big[2, 3] = 1.0 / M, 1.0
    want = linalg.expm(big * dt)[:2]
    phi, det, g_a, g_b = _discrete._step_matrices(dt, h, M, gamma)
    got = np.column_stack([phi, g_a, g_b])
    scale = np.abs(want).max(axis=0)
    assert np.all(np.abs(got - want) <= 2e-12 * scale), (got - want) / scale
    assert det == pytest.approx(np.linalg.det(want[:, :2]), rel=1e-12)
