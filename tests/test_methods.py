"""railnb.methods: Eisenmann's factor and Jenkins' P1/P2, against hand-computed values."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from railnb import defect, dynamics, irregularity as ir, methods
from railnb.presets import CASE_STUDY as CS

KMH = 1 / 3.6


# -- Eisenmann ----------------------------------------------------------------------------------


def test_eisenmann_constants_as_quoted():
    # Balmaseda et al., 360.revista de Alta Velocidad Nº 5, p. 304.
    assert methods.EISENMANN_QUALITY == {"very good": 0.1, "good": 0.2, "poor": 0.3}
    assert methods.EISENMANN_CONFIDENCE == {1: 0.683, 2: 0.955, 3: 0.997}
    # The confidences are those of a normal distribution (railnb.irregularity.confidence).
    for t, p in methods.EISENMANN_CONFIDENCE.items():
        assert float(ir.confidence(t)) == pytest.approx(p, abs=6e-4)


@pytest.mark.parametrize(
    "kmh, phi, t, expected",
    [
        (40.0, "good", 2, 1.4),  # below 60 km/h: 1 + 2 · 0.2
        (60.0, "poor", 1, 1.3),  # 1 + 0.3 · 1
        (130.0, "very good", 3, 1.45),  # η = 1 + 70/140 = 1.5; 1 + 3 · 0.1 · 1.5
        (160.0, "good", 3, 1 + 0.6 * (1 + 100 / 140)),  # 2.0286
        (200.0, 0.3, 3, 2.8),  # η = 2; 1 + 3 · 0.3 · 2
    ],
)
def test_eisenmann_hand_values(kmh, phi, t, expected):
    assert methods.eisenmann_factor(kmh * KMH, phi, t) == pytest.approx(expected, rel=1e-12)


def test_eisenmann_load_and_broadcasting():
    V = np.array([50.0, 100.0, 200.0]) * KMH
    t = np.array([[1], [2], [3]])
    f = methods.eisenmann_factor(V, "good", t)
    assert f.shape == (3, 3)
    np.testing.assert_allclose(f[:, 2], 1 + 0.2 * 2 * np.array([1, 2, 3]))
    assert methods.eisenmann_load(CS.Q, 200 * KMH, "very good", 3) == pytest.approx(180e3)


def test_eisenmann_outside_its_range():
    with pytest.raises(ValueError, match=r"speed \[m/s\] must be in \[0, 55.5556\].*got .*\(250 km/h\)"):
        methods.eisenmann_factor(250 * KMH, "good", 3)
    # Explicitly extrapolated, the straight line continues.
    assert methods.eisenmann_speed_factor(270 * KMH, extrapolate=True) == pytest.approx(2.5)


def test_eisenmann_bad_input():
    with pytest.raises(ValueError, match=r"quality must be a number in \[0, 1\] or one of"):
        methods.eisenmann_factor(100 * KMH, "excellent", 3)
    with pytest.raises(ValueError, match=r"quality \[-\] must be a finite number in \[0, 1\]; got 1.5"):
        methods.eisenmann_factor(100 * KMH, 1.5, 3)
    with pytest.raises(ValueError, match=r"coverage \[-\] .*; got -1.0"):
        methods.eisenmann_factor(100 * KMH, 0.2, -1)
    with pytest.raises(TypeError):
        methods.eisenmann_factor("100", 0.2, 3)


# -- Jenkins ------------------------------------------------------------------------------------


def test_equivalent_dip_angle_is_twice_the_largest_slope():
    a, lam = 2e-3, 8.0
    x = np.linspace(0, lam, 100001)
    slope = np.gradient(a / 2 * (1 - np.cos(2 * np.pi * x / lam)), x)
    assert methods.equivalent_dip_angle(a, lam) == pytest.approx(2 * slope.max(), rel=1e-6)
    assert methods.equivalent_dip_angle(a, lam) == pytest.approx(2 * np.pi * a / lam)


def test_p2_hand_value():
    # ω_n = √(85.396e6/1426) = 244.717 rad/s; ζ = 0.1 → bracket 1 − π·0.1/2 = 0.842920;
    # 2αVM_uω_n = 5e-3 · 55.5556 · 1000 · 244.717 = 67 977 N → ΔP2 = 57 299 N.
    M = 1426.0
    c = 2 * 0.1 * np.sqrt(85.396e6 * M)
    p2 = methods.jenkins_p2(112.5e3, 5e-3, 200 * KMH, 1000.0, 426.0, 85.396e6, c)
    assert p2 - 112.5e3 == pytest.approx(57_299, abs=1.0)


def test_p2_is_the_first_peak_of_the_linear_model_after_a_kink():
    # Undamped: after a kink 2α the wheel's vertical velocity jumps by 2αV; the model
    # M z'' + h z = 0 from z'(0) = (m/M) 2αV peaks at h z = 2αV m ω_n = ΔP2 exactly.
    h, m, mt = CS.h_track, CS.m_nsm, CS.m_track
    M = m + mt
    angle, V = 4e-3, 150 * KMH
    w_n = np.sqrt(h / M)
    p2 = methods.jenkins_p2(0.0, angle, V, m, mt, h, 0.0)
    assert p2 == pytest.approx(h * (m / M) * angle * V / w_n, rel=1e-12)
    # Damped: the exact first peak of the spring force is e^{-ζ(π/2 + O(ζ))}·undamped;
    # Jenkins' bracket is its first-order expansion 1 − πζ/2.
    for zeta, tol in ((0.02, 2e-3), (0.1, 2.5e-2)):
        c = 2 * zeta * np.sqrt(h * M)
        sol = solve_ivp(lambda t, y: [y[1], -(c * y[1] + h * y[0]) / M], (0, 2 / w_n),
                        [0.0, m / M * angle * V], rtol=1e-11, atol=1e-15, dense_output=True)
        t = np.linspace(0, 2 / w_n, 20001)
        peak = h * sol.sol(t)[0].max()
        assert methods.jenkins_p2(0.0, angle, V, m, mt, h, c) == pytest.approx(peak, rel=tol)


def test_p2_is_the_peak_of_the_force_into_the_track_not_of_the_contact_force():
    # A kink of θ in the sampled profile, run over from rest in the time domain
    # (railnb.irregularity): the force into the track F peaks at Jenkins' P2 − P0; the
    # contact force after the kink is (m_NSM/M)·F, the track mass taking the rest.
    h, m, mt = CS.h_track, CS.m_nsm, CS.m_track
    angle, V, dx = 4e-3, 150 * KMH, 0.001
    x = np.arange(4000) * dx
    eta = angle * np.maximum(x - 0.5, 0.0)  # level, then down at the angle θ
    F = ir.force_increment(eta, dx, V, h, m, mt, 0.0, from_rest=True)
    P = ir.force_increment(eta, dx, V, h, m, mt, 0.0, force="contact", from_rest=True)
    after = (x > 0.5 + 2 * dx) & (x < x[-1])  # from rest, the profile is level beyond the last sample
    assert F.max() == pytest.approx(methods.jenkins_p2(0.0, angle, V, m, mt, h, 0.0), rel=1e-4)
    np.testing.assert_allclose(P[after], m / (m + mt) * F[after], rtol=1e-9, atol=1e-9 * F.max())


def test_p2_against_railnb_isolated_defect():
    # With 2α = 2πa/λ and no damping, ΔP2 / railnb's peak on the defect is 1/(n ŷ(n)):
    # ΔP2 = (2πa/λ) V m ω_n and ΔQ_max = a m ω_n² ŷ(n), with V/λ = 1/T1 = 1/(n T_n).
    h, m, mt = CS.h_track, CS.m_nsm, CS.m_track
    Tn = 2 * np.pi * np.sqrt((m + mt) / h)
    a, lam = 1e-3, 3.0
    n = np.array([0.25, 0.5, 2 / 3, 1.0, 2.0, 3.0])
    V = lam / (n * Tn)
    p2 = methods.jenkins_p2(0.0, methods.equivalent_dip_angle(a, lam), V, m, mt, h, 0.0)
    exact = dynamics.peak_track_force_increment(V, lam, a, h, m, mt)
    ratio = p2 / exact
    np.testing.assert_allclose(ratio, 1 / (n * defect.peak_response(n)[0]), rtol=1e-9)
    # Fair near the paper's worst case n ≈ 2/3, wrong in both limits.
    assert ratio[2] == pytest.approx(1.0, abs=0.03)
    assert np.all((ratio[1:5] > 0.8) & (ratio[1:5] < 1.5 + 1e-9))
    assert ratio[0] > 7 and ratio[-1] > 3


def test_p1_is_the_peak_of_two_masses_on_the_contact_spring():
    # Wheel M_u moving down at 2αV onto a resting rail mass m_e through K_H: the peak
    # contact force is 2αV √(K_H μ), μ = M_u m_e/(M_u + m_e).
    Mu, me, kh, angle, V = 900.0, 40.0, 1.4e9, 6e-3, 120 * KMH
    mu = Mu * me / (Mu + me)
    expected = angle * V * np.sqrt(kh * mu)
    assert methods.jenkins_p1(0.0, angle, V, Mu, me, kh) == pytest.approx(expected, rel=1e-12)
    assert methods.jenkins_p1(100e3, angle, V, Mu, me, kh) == pytest.approx(100e3 + expected)


def test_jenkins_broadcasting_and_bad_input():
    V = np.linspace(0, 300, 4) * KMH
    p2 = methods.jenkins_p2(CS.Q, 1e-3, V, CS.m_nsm, CS.m_track, CS.h_track, 1e4)
    assert p2.shape == (4,) and p2[0] == CS.Q and np.all(np.diff(p2) > 0)
    with pytest.raises(ValueError, match=r"k_track \[N/m\] .* \(0, inf\); got 0.0"):
        methods.jenkins_p2(CS.Q, 1e-3, 50.0, 1000.0, 400.0, 0.0, 1e4)
    with pytest.raises(ValueError, match=r"dip_angle \[rad\] .* \[0, 0.5\]; got -0.001"):
        methods.jenkins_p2(CS.Q, -1e-3, 50.0, 1000.0, 400.0, 8e7, 1e4)
    with pytest.raises(ValueError, match=r"wavelength \[m\] .*; got 0.0"):
        methods.equivalent_dip_angle(1e-3, 0.0)
    with pytest.raises(TypeError):
        methods.jenkins_p1(CS.Q, 1e-3, 50.0, None, 30.0, 1.5e9)
