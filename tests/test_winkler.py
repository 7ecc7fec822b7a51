"""railnb.winkler against independent evaluations: the Fourier integral, extended-precision
residue sums, Zimmermann's static line, the beam equation itself, and the textbook facts."""

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, simpson
from scipy.optimize import minimize_scalar

from railnb import track, winkler
from railnb.presets import CASE_STUDY as CS

# UIC60 on the case-study support (TRACK_MODELS.md §1 uses EI ≈ 6.43 MN·m², m ≈ 60 kg/m).
E, J, M = CS.E, CS.J, 60.21  # Pa, m⁴, kg/m (60.21 kg/m: UIC60 tables)
K = CS.rho / CS.spacing  # N/m², the smeared support k = ρ/ℓ
P = CS.Q  # N
RAIL = (E, J, M, K)
BETA = (K / (4 * E * J)) ** 0.25  # 1/m
W_ST = P * BETA / (2 * K)  # m, the static deflection under the load
C_CR = (4 * K * E * J / M**2) ** 0.25  # m/s
C_CRIT = 2 * np.sqrt(K * M)  # N·s/m², critical damping: ζ = c / C_CRIT


def speed_damping(alpha, zeta):
    """Dimensional speed [m/s] and foundation damping [N·s/m²] for v = V/c_cr and ζ."""
    return alpha * C_CR, zeta * C_CRIT


# ---------------------------------------------------------------------------
# Independent references
# ---------------------------------------------------------------------------


def fourier_deflection(r, speed, load, E, J, m, k, c):
    """w(r) = (P/2π) ∫ e^{iκr} / (EJκ⁴ − mV²κ² − icVκ + k) dκ by quadrature.

    Sign convention: w(x − Vt) with w = (1/2π)∫ W(κ) e^{iκr} dκ turns −cV w' into
    −icVκ W (the brief writes +icVκ, which is the same integral for −r). Real w:
    the integrand at −κ is the conjugate, so w = (P/π) ∫₀^∞ Re[…] dκ. Scaled κ = βq
    and the denominator by k, so that quad's tolerances mean what they say.
    """
    beta = (k / (4 * E * J)) ** 0.25

    def den(q):
        kap = beta * q
        return (E * J * kap**4 - m * speed**2 * kap**2 + k - 1j * c * speed * kap) / k

    alpha2 = m * speed**2 / (2 * np.sqrt(k * E * J))
    points = sorted({np.sqrt(2 * alpha2), 1.0, np.sqrt(2.0)})
    top = 30.0
    real = lambda q: (1 / den(q)).real  # noqa: E731
    imag = lambda q: (1 / den(q)).imag  # noqa: E731
    tol = dict(epsabs=1e-12, epsrel=1e-10)
    if r == 0:
        body = quad(real, 0, top, points=points, limit=2000, **tol)[0]
        tail = quad(real, top, np.inf, epsabs=1e-12)[0]
    else:
        x = beta * r
        f = lambda q: (np.exp(1j * q * x) / den(q)).real  # noqa: E731
        body = quad(f, 0, top, points=points, limit=4000, **tol)[0]
        if abs(x) < 0.01:  # slow oscillation, where QAWF goes wrong: plain quad, in octaves,
            # to q = 1e5; beyond it |integrand| < 4/q⁴ leaves less than 2e-15.
            edges = top * 2.0 ** np.arange(0, np.ceil(np.log2(1e5 / top)) + 1)
            tail = sum(quad(f, lo, hi, limit=1000, epsabs=1e-14)[0] for lo, hi in zip(edges[:-1], edges[1:]))
        else:
            tail = (quad(real, top, np.inf, weight="cos", wvar=abs(x), epsabs=1e-12)[0]
                    - np.sign(x) * quad(imag, top, np.inf, weight="sin", wvar=abs(x), epsabs=1e-12)[0])
    return load * beta / (np.pi * k) * (body + tail)


LD, CLD = np.longdouble, np.clongdouble
EXTENDED = np.finfo(LD).eps < 1e-18
needs_extended = pytest.mark.skipif(
    not EXTENDED, reason="numpy's longdouble is plain double on this platform: no reference"
)


def _poly(s, alpha, zeta):
    """σ⁴ + 4v²σ² − 8ζvσ + 4 in extended precision, written as
    (σ² + 2v²)² + 4(1 − v)(1 + v)(1 + v²) − 8ζvσ so that it stays accurate near c_cr."""
    a, z = LD(alpha), LD(zeta)
    return (s * s + 2 * a * a) ** 2 + 4 * (1 - a) * (1 + a) * (1 + a * a) - 8 * z * a * s


def _dpoly(s, alpha, zeta):
    a, z = LD(alpha), LD(zeta)
    return 4 * s**3 + 8 * a * a * s - 8 * z * a


def _roots(alpha, zeta):
    """The four roots of the scaled quartic: numpy's companion roots, polished by 60
    Newton steps in extended precision."""
    r = np.roots([1.0, 0.0, 4 * alpha**2, -8 * zeta * alpha, 4.0]).astype(CLD)
    for _ in range(60):
        r = r - _poly(r, alpha, zeta) / _dpoly(r, alpha, zeta)
    return r


def residue_shape(xi, alpha, zeta):
    """u(ξ) = ±8 Σ e^{σξ}/p'(σ) over the two roots decaying on ξ's side (Re σ < 0 ahead,
    Re σ > 0 behind), in extended precision. Loses accuracy where two roots on one side
    nearly coincide (their residues cancel) — use contour_shape there."""
    r = _roots(alpha, zeta)
    xi = LD(xi)
    pair = r[r.real < 0] if xi >= 0 else r[r.real > 0]
    assert len(pair) == 2, r
    sign = 1 if xi >= 0 else -1
    return float((sign * 8 * np.sum(np.exp(pair * xi) / _dpoly(pair, alpha, zeta))).real)


def contour_shape_behind(xi, alpha, zeta, nodes=4096):
    """u(ξ ≤ 0) from the two roots behind (Re σ > 0) as one contour integral
    −(1/2πi)∮ 8 e^{σξ}/p(σ) dσ round a circle that holds both of them and neither of
    the other two: the trapezoidal rule converges geometrically and nothing cancels,
    however close the pair. Valid while the pair is small beside its distance to the
    other two (heavy damping, where the pair behind turns real)."""
    assert xi <= 0
    r = _roots(alpha, zeta)
    xi = LD(xi)
    side = r.real > 0
    pair, other = r[side], r[~side]
    centre = pair.mean()
    inner, outer = np.abs(pair - centre).max(), np.abs(other - centre).min()
    assert inner < 0.95 * outer
    radius = (inner + outer) / 2
    s = centre + radius * np.exp(1j * (2 * np.pi / nodes) * np.arange(nodes)).astype(CLD)
    value = np.mean(np.exp(s * xi) / _poly(s, alpha, zeta) * (s - centre))
    return float((-8 * value).real)


def shape(xi, alpha, zeta):
    """u(ξ) through the public, dimensional API (on the case-study rail)."""
    v, c = speed_damping(alpha, zeta)
    return winkler.deflection(np.asarray(xi) / BETA, v, P, *RAIL, c) / W_ST


# ---------------------------------------------------------------------------
# critical_speed
# ---------------------------------------------------------------------------


def test_critical_speed_of_uic60_is_775_m_per_s():
    # TRACK_MODELS.md §1: EI ≈ 6.43 MN·m², m ≈ 60 kg/m, k = 30.4 MN/m per 0.6 m → ≈ 775 m/s.
    c = winkler.critical_speed(6.43e6, 1.0, 60.0, 30.4e6 / 0.6)
    assert c == pytest.approx(775.0, abs=1.0)
    # The case study's consistent ρ with 60.21 kg/m: 773.8 m/s, 2786 km/h.
    assert winkler.critical_speed(*RAIL) == pytest.approx(773.8, abs=0.05)


@pytest.mark.parametrize("rail", [RAIL, (200e9, 2e-5, 45.0, 2e7), (210e9, 3.06e-5, 300.0, 1.5e8)])
def test_critical_speed_is_the_slowest_free_bending_wave(rail):
    # Independent definition: the minimum over wavenumbers of the phase speed
    # c(κ) = √((EJκ⁴ + k)/(mκ²)) of free waves e^{iκ(x − ct)} of the undamped beam.
    E_, J_, m_, k_ = rail

    def phase(logk):
        kap = np.exp(logk)
        return np.sqrt((E_ * J_ * kap**4 + k_) / (m_ * kap**2))

    best = minimize_scalar(phase, bracket=(-5.0, 0.0, 5.0), tol=1e-12)
    assert winkler.critical_speed(*rail) == pytest.approx(best.fun, rel=1e-10)


def test_critical_speed_broadcasts_and_differs_from_the_defect_resonance_speed():
    k = np.array([2e7, 5e7, 1e8])
    out = winkler.critical_speed(E, J, M, k)
    assert out.shape == (3,) and np.all(np.diff(out) > 0)
    assert isinstance(winkler.critical_speed(*RAIL), float)
    # Doubling the rail mass lowers c_cr by √2 (c_cr ∝ m^(−1/2)).
    assert winkler.critical_speed(E, J, 2 * M, K) == pytest.approx(C_CR / np.sqrt(2), rel=1e-14)


# ---------------------------------------------------------------------------
# V = 0: Zimmermann
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("spacing", [0.3, 0.6, 1.0])
def test_at_rest_it_is_zimmermanns_line(spacing):
    r = np.linspace(-5.0, 5.0, 2001)
    w = winkler.deflection(r, 0.0, P, *RAIL)
    z = track.deflection_line(r, P, E, J, K * spacing, spacing)
    np.testing.assert_allclose(w, z, rtol=1e-13, atol=1e-13 * W_ST)
    # With damping too: at V = 0 the damper does not move.
    np.testing.assert_allclose(winkler.deflection(r, 0.0, P, *RAIL, 5 * C_CRIT), z, rtol=1e-13,
                               atol=1e-13 * W_ST)


def test_static_deflection_under_the_load():
    # w(0) = P/(8EJβ³) = 1.317 mm for the case study (PHYSICS.md: z_static ≈ 1.32 mm).
    w0 = winkler.deflection(0.0, 0.0, P, *RAIL)
    assert w0 == pytest.approx(P / (8 * E * J * BETA**3), rel=1e-14)
    assert w0 == pytest.approx(CS.z_static, rel=1e-12)


@given(
    st.floats(50e9, 250e9), st.floats(1e-6, 1e-4), st.floats(20.0, 500.0),
    st.floats(1e6, 1e9), st.floats(0.3, 1.2), st.floats(-10.0, 10.0),
)
def test_at_rest_equals_zimmermann_for_any_track(E_, J_, m_, k_, spacing, x):
    w = winkler.deflection(x, 0.0, 1e5, E_, J_, m_, k_)
    z = track.deflection_line(x, 1e5, E_, J_, k_ * spacing, spacing)
    scale = track.static_deflection(1e5, E_, J_, k_ * spacing, spacing)
    assert w == pytest.approx(z, rel=1e-12, abs=1e-13 * scale)


@pytest.mark.parametrize("zeta", [0.0, 0.1, 2.0])
def test_smooth_as_speed_goes_to_zero(zeta):
    # No root coalescence at V → 0 (the roots tend to ±1 ± i): the change from the
    # static line is O(v) with damping (the lag, 8ζv) and O(v²) without.
    r = np.linspace(-4.0, 4.0, 81)
    static = shape(r, 0.0, 0.0)
    for alpha in (1e-300, 1e-200, 1e-12, 1e-8, 1e-6, 1e-4):
        change = np.max(np.abs(shape(r, alpha, zeta) - static))
        bound = 3 * (zeta * alpha + alpha**2) + 1e-15
        assert change <= bound, (alpha, change)
    # ...and the O(v²) term undamped is the exact one under the load, 1/√(1 − v²) − 1 ≈ v²/2.
    assert shape(0.0, 1e-4, 0.0) - 1 == pytest.approx(0.5e-8, rel=1e-6)


# ---------------------------------------------------------------------------
# Against the Fourier integral
# ---------------------------------------------------------------------------

CASES = [  # (v, ζ): sub-critical, near and at c_cr, super-critical, heavy damping
    (0.3, 0.0), (0.8, 0.0), (0.5, 0.05), (0.95, 0.02), (1.0, 0.05), (1.0, 0.3),
    (1.3, 0.02), (2.0, 0.1), (0.4, 1.5), (1.0, 2.0), (3.0, 0.5),
]


@pytest.mark.parametrize("alpha,zeta", CASES)
def test_equals_the_fourier_integral(alpha, zeta):
    v, c = speed_damping(alpha, zeta)
    r = np.array([-6.0, -2.5, -0.9, -0.2, 0.0, 0.15, 0.7, 1.9, 4.0]) / BETA
    closed = winkler.deflection(r, v, P, *RAIL, c)
    numeric = np.array([fourier_deflection(ri, v, P, *RAIL, c) for ri in r])
    np.testing.assert_allclose(closed, numeric, rtol=0, atol=1e-11 * W_ST)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.0, 3.0), st.floats(0.02, 2.0), st.floats(-8.0, 8.0))
def test_fourier_integral_property(alpha, zeta, xi):
    v, c = speed_damping(alpha, zeta)
    r = xi / BETA
    assert winkler.deflection(r, v, P, *RAIL, c) == pytest.approx(
        fourier_deflection(r, v, P, *RAIL, c), abs=1e-11 * W_ST)


def test_fourier_sign_convention_puts_the_damped_peak_behind():
    # With e^{iκr} and −icVκ (our convention) the Fourier integral itself has its
    # largest deflection behind the load; the brief's +icVκ would mirror it ahead.
    v, c = speed_damping(0.9, 0.1)
    r = np.linspace(-2.0, 2.0, 81) / BETA
    numeric = np.array([fourier_deflection(ri, v, P, *RAIL, c) for ri in r])
    assert r[np.argmax(numeric)] < 0
    assert numeric[r < 0].max() > numeric[r > 0].max() * 1.01


# ---------------------------------------------------------------------------
# Against extended precision, where roots come together
# ---------------------------------------------------------------------------

XI = np.array([-5.0, -2.0, -0.7, -0.05, 0.0, 0.05, 0.7, 2.0, 5.0])


# A unit rail: EJ = 1, m = 1, k = 4 give β = 1, c_cr = 2 and w_st = P/8 = 1 for P = 8,
# so deflection(ξ, 2v, 8, 1, 1, 1, 4, 4ζ) = u(ξ; v, ζ). For dyadic v (v² exact) no
# rounding enters v² = mV²/(2√(kEJ)): the shape itself is tested, not its inputs.
UNIT = (1.0, 1.0, 1.0, 4.0)


def unit_shape(xi, alpha, zeta):
    return winkler.deflection(xi, 2 * alpha, 8.0, *UNIT, 4 * zeta)


@needs_extended
@pytest.mark.parametrize("alpha,zeta", [
    (0.5, 0.1), (2.0, 0.7), (0.75, 0.0), (1 - 2.0**-10, 1e-3), (1 - 2.0**-20, 1e-6),
    (1.0, 1e-4), (1.0, 1e-8), (1 + 2.0**-23, 1e-7), (1 - 2.0**-26, 1e-8), (1 - 2.0**-26, 0.0),
    (1 + 2.0**-26, 1e-9),
])
def test_accuracy_near_the_critical_speed(alpha, zeta):
    peak = winkler.dynamic_amplification(alpha, zeta)
    reference = np.array([residue_shape(x, alpha, zeta) for x in XI])
    assert np.max(np.abs(unit_shape(XI, alpha, zeta) - reference)) <= 2e-15 * peak
    # The peak value, at the peak position, against the reference there.
    at = winkler.peak_position(alpha, zeta)
    assert peak == pytest.approx(abs(residue_shape(at, alpha, zeta)), rel=2e-15)


@needs_extended
@settings(max_examples=200, deadline=None)
@given(st.floats(0.0, 3.0), st.floats(1e-3, 0.5), st.floats(-6.0, 6.0))
def test_accuracy_property(alpha, zeta, xi):
    # Random speeds and damping (ζ ≤ 0.5 keeps the two roots behind apart: they meet
    # only for ζ ≳ 1, tested above with the contour reference). A few ulp of the peak away
    # from c_cr; within 3 % of it and lightly damped some tens: hypothesis found 1.1e-13 at
    # v = 1.00075, ζ = 0.0039, ξ = 0 (8e-15 of the peak, 13.4), a scan of 4000 draws there
    # 1.4e-14 of it (the module's docstring states both bounds).
    peak = winkler.dynamic_amplification(alpha, zeta)
    bound = 4e-14 if 0.97 < alpha < 1.03 else 4e-15
    assert abs(unit_shape(xi, alpha, zeta) - residue_shape(xi, alpha, zeta)) <= bound * peak


@needs_extended
@pytest.mark.parametrize("k", range(1, 13))
def test_undamped_amplification_near_critical_is_exact(k):
    # Below c_cr undamped, max|w|/w_st = 1/√(1 − v²), reached under the load (derived in
    # railnb.winkler: the roots are ±√(1 − v²) ± i√(1 + v²)); v = 1 − 10⁻ᵏ, the
    # reference in extended precision.
    alpha = 1 - 10.0**-k
    exact = 1 / np.sqrt((LD(1) - LD(alpha)) * (LD(1) + LD(alpha)))
    assert winkler.dynamic_amplification(alpha, 0.0) == pytest.approx(float(exact), rel=4e-16)
    assert winkler.peak_position(alpha, 0.0) == 0.0


@needs_extended
@pytest.mark.parametrize("gap", [1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12])
def test_dimensional_deflection_near_critical_is_as_accurate_as_its_inputs(gap):
    # The only loss is the conditioning of the problem: relative error ≲ 2e-16/|1 − v²|.
    v = C_CR * (1 - gap)
    w = winkler.deflection(0.0, v, P, *RAIL)
    a2 = LD(M) * LD(v) ** 2 / (2 * np.sqrt(LD(K) * LD(E) * LD(J)))
    beta = (LD(K) / (4 * LD(E) * LD(J))) ** LD(0.25)
    exact = LD(P) * beta / (2 * LD(K)) / np.sqrt(1 - a2)
    assert abs(w - float(exact)) / float(exact) * float(1 - a2) <= 2e-16


def _coalescence(alpha):
    """ζ at which the two roots behind the load meet in a real double root σ > 0:
    p(σ) = p'(σ) = 0 give 3σ⁴ + 4v²σ² − 4 = 0 and ζv = σ(σ² + 2v²)/2."""
    s2 = (2.0 / 3.0) * (np.sqrt(alpha**4 + 3.0) - alpha**2)
    s = np.sqrt(s2)
    return s * (s2 + 2 * alpha**2) / 2 / alpha


@needs_extended
@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.8, 1.5])
@pytest.mark.parametrize("offset", [0.0, 1e-15, -1e-15, 1e-12, -1e-9, 1e-6, -1e-3])
def test_accurate_and_smooth_through_the_double_root_behind(alpha, offset):
    zeta = _coalescence(alpha) * (1 + offset)
    xi = np.array([-4.0, -1.5, -0.6, -0.1, 0.0])
    reference = np.array([contour_shape_behind(x, alpha, zeta) for x in xi])
    peak = winkler.dynamic_amplification(alpha, zeta)
    assert np.max(np.abs(shape(xi, alpha, zeta) - reference)) <= 2e-15 * peak


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.8, 1.5])
def test_smooth_in_damping_across_the_double_root(alpha):
    # Second differences in ζ across the coalescence are those of a smooth function.
    zc = _coalescence(alpha)
    h = 1e-4 * zc
    zetas = zc + h * np.arange(-3, 4)
    xi = np.array([-3.0, -1.0, -0.3, 0.0, 0.4])
    u = np.array([shape(xi, alpha, z) for z in zetas])
    second = u[2:] - 2 * u[1:-1] + u[:-2]
    assert np.max(np.abs(second)) < 1e-7
    assert np.max(np.abs(np.diff(second, axis=0))) < 1e-10


# ---------------------------------------------------------------------------
# The beam equation itself
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("alpha,zeta", [
    (0.0, 0.0), (0.7, 0.0), (0.7, 0.2), (1.0, 0.1), (1.8, 0.05), (1.8, 0.0),
])
def test_matching_conditions_at_the_load(alpha, zeta):
    # w, w', w'' continuous at r = 0; EJ w''' jumps by the load P (one-sided
    # differences of step h on each side; their error is O(h)).
    v, c = speed_damping(alpha, zeta)
    h = 1e-4 / BETA
    n = np.arange(6)
    right = winkler.deflection(n * h, v, P, *RAIL, c)
    left = winkler.deflection(-n * h, v, P, *RAIL, c)

    def derivatives(f, sign):  # forward differences of orders 1–3 at 0, second-order accurate
        d1 = (-3 * f[0] + 4 * f[1] - f[2]) / (2 * h)
        d2 = (2 * f[0] - 5 * f[1] + 4 * f[2] - f[3]) / h**2
        d3 = (-5 * f[0] + 18 * f[1] - 24 * f[2] + 14 * f[3] - 3 * f[4]) / (2 * h**3)
        return sign * d1, d2, sign * d3

    r1, r2, r3 = derivatives(right, 1)
    l1, l2, l3 = derivatives(left, -1)
    assert right[0] == left[0]
    assert abs(r1 - l1) < 1e-6 * W_ST * BETA
    assert abs(r2 - l2) < 1e-5 * W_ST * BETA**2
    assert E * J * (r3 - l3) == pytest.approx(P, rel=1e-3)


@pytest.mark.parametrize("alpha,zeta", [(0.6, 0.0), (0.6, 0.3), (1.0, 0.1), (2.5, 0.2), (2.5, 0.0)])
def test_solves_the_moving_frame_equation_away_from_the_load(alpha, zeta):
    # EJ w'''' + mV² w'' − cV w' + k w = 0 for r ≠ 0, by central differences.
    v, c = speed_damping(alpha, zeta)
    # Step βh = 0.01 balances rounding (~30 ε/(βh)⁴) and truncation (~(βh)²); a wrong
    # term would leave a residual of order ζv or v² of k w_st, far above the 1e-3 allowed.
    h = 1e-2 / BETA
    for r0 in (-1.7 / BETA, -0.6 / BETA, 0.5 / BETA, 2.2 / BETA):
        f = winkler.deflection(r0 + h * np.arange(-3, 4), v, P, *RAIL, c)
        d1 = (-f[5] + 8 * f[4] - 8 * f[2] + f[1]) / (12 * h)
        d2 = (-f[5] + 16 * f[4] - 30 * f[3] + 16 * f[2] - f[1]) / (12 * h**2)
        d4 = (-f[6] + 12 * f[5] - 39 * f[4] + 56 * f[3] - 39 * f[2] + 12 * f[1] - f[0]) \
            / (6 * h**4)
        residual = E * J * d4 + M * v**2 * d2 - c * v * d1 + K * f[3]
        assert abs(residual) < 1e-3 * K * W_ST, (r0, residual / (K * W_ST))


def _load_on_foundation(alpha, zeta, reach):
    """∫ k w dr by Simpson's rule on ξ ∈ [−reach, reach] (steps 0.01/β, split at the load)."""
    v, c = speed_damping(alpha, zeta)
    xi = np.linspace(0.0, reach, int(100 * reach) + 1)
    total = 0.0
    for side in (1, -1):
        total += simpson(K * winkler.deflection(side * xi / BETA, v, P, *RAIL, c), x=xi / BETA)
    return total


@settings(max_examples=30, deadline=None)
@given(st.floats(0.0, 2.0), st.floats(0.1, 2.0))
def test_the_foundation_carries_the_load(alpha, zeta):
    # Equilibrium: ∫ k w dr = P wherever the steady state decays (damped, or undamped
    # below c_cr) — integrate u'''' + 4v²u'' − 8ζvu' + 4u = 8δ over ξ: 4∫u = 8.
    # (The slowest decay here, v = 2 and ζ = 0.1, is e^(−0.05|ξ|): reach 600.)
    assert _load_on_foundation(alpha, zeta, 600.0) == pytest.approx(P, rel=1e-7)


@pytest.mark.parametrize("alpha", [0.0, 0.5, 0.9])
def test_the_foundation_carries_the_load_undamped(alpha):
    assert _load_on_foundation(alpha, 0.0, 100.0) == pytest.approx(P, rel=1e-7)


# ---------------------------------------------------------------------------
# The shape: the facts of the problem Frýba and Mathews treat — derived in the module's
# docstrings, checked here on the public functions
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("alpha", [0.0, 0.4, 0.9, 0.999])
def test_undamped_below_critical_is_symmetric_with_its_peak_under_the_load(alpha):
    v, _ = speed_damping(alpha, 0.0)
    r = np.linspace(-6.0, 6.0, 1201) / BETA
    w = winkler.deflection(r, v, P, *RAIL)
    np.testing.assert_allclose(w, w[::-1], rtol=0, atol=1e-14 * np.abs(w).max())
    assert np.argmax(w) == 600
    assert w.max() == pytest.approx(W_ST / np.sqrt(1 - alpha**2), rel=1e-13)


def test_damping_breaks_the_symmetry_and_the_peak_lags():
    v, c = speed_damping(0.8, 0.1)
    r = np.linspace(-4.0, 4.0, 80001) / BETA
    w = winkler.deflection(r, v, P, *RAIL, c)
    assert r[np.argmax(w)] < -0.05 / BETA
    assert np.max(np.abs(w - w[::-1])) > 0.05 * W_ST


def _crossings(r, w):
    """Zero crossings of w along r, by linear interpolation."""
    i = np.flatnonzero(np.sign(w[:-1]) * np.sign(w[1:]) < 0)
    return r[i] - w[i] * (r[i + 1] - r[i]) / (w[i + 1] - w[i])


@pytest.mark.parametrize("alpha", [1.2, 2.0, 4.0])
def test_above_critical_short_waves_ahead_long_waves_behind(alpha):
    v, _ = speed_damping(alpha, 0.0)
    r = np.linspace(-60.0, 60.0, 240001) / BETA
    w = winkler.deflection(r, v, P, *RAIL)
    assert winkler.deflection(0.0, v, P, *RAIL) == 0.0  # nothing under the load, undamped
    ahead = np.diff(_crossings(r[r > 0], w[r > 0]))
    behind = np.diff(_crossings(r[r < 0], w[r < 0]))
    # Wavelengths 2π/(β√q±) from the free waves at phase speed V: EJκ⁴ − mV²κ² + k = 0.
    kap = np.sqrt(np.roots([E * J, -M * v**2, K]).real)
    short, long_ = 2 * np.pi / kap.max(), 2 * np.pi / kap.min()
    np.testing.assert_allclose(2 * ahead, short, rtol=1e-4)
    np.testing.assert_allclose(2 * behind, long_, rtol=1e-4)
    # Undamped they do not decay, and the long wave behind is the larger one.
    amp_behind = np.abs(w[r < -10 / BETA]).max()
    assert np.abs(w[r < -30 / BETA]).max() == pytest.approx(amp_behind, rel=1e-6)
    assert amp_behind > np.abs(w[r > 0]).max()
    # ...and it is the limit of vanishing damping.
    c = 1e-9 * C_CRIT
    np.testing.assert_allclose(winkler.deflection(r[::1000], v, P, *RAIL, c), w[::1000],
                               atol=1e-7 * W_ST)


def test_above_critical_with_damping_waves_decay_both_ways():
    v, c = speed_damping(1.5, 0.1)
    r = np.linspace(-60.0, 60.0, 24001) / BETA
    w = winkler.deflection(r, v, P, *RAIL, c)
    for side in (1, -1):
        x = side * r
        near = np.abs(w[(x > 10 / BETA) & (x < 20 / BETA)]).max()
        far = np.abs(w[(x > 40 / BETA) & (x < 50 / BETA)]).max()
        assert far < 0.3 * near
        assert len(_crossings(r[x > 0], w[x > 0])) > 5  # still waves, not a creep


# ---------------------------------------------------------------------------
# dynamic_amplification and peak_position
# ---------------------------------------------------------------------------


def test_amplification_is_dimensionless():
    # The same (v, ζ) on two very different tracks give the same max|w|/w_st.
    r = np.linspace(-8.0, 8.0, 160001)
    for rail in (RAIL, (70e9, 1e-5, 20.0, 3e6)):
        E_, J_, m_, k_ = rail
        beta = (k_ / (4 * E_ * J_)) ** 0.25
        v = 0.9 * winkler.critical_speed(*rail)
        c = 0.2 * 2 * np.sqrt(k_ * m_)
        w = winkler.deflection(r / beta, v, 1e4, *rail, c)
        assert np.abs(w).max() / (1e4 * beta / (2 * k_)) == pytest.approx(
            winkler.dynamic_amplification(0.9, 0.2), rel=1e-8)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.0, 4.0), st.one_of(st.just(0.0), st.floats(1e-3, 5.0)))
def test_amplification_and_position_against_a_dense_grid(alpha, zeta):
    if zeta == 0.0 and abs(alpha - 1) < 1e-2:
        alpha = 0.99
    amp = winkler.dynamic_amplification(alpha, zeta)
    pos = winkler.peak_position(alpha, zeta)
    xi = np.linspace(-12.0, 12.0, 120001)
    u = np.abs(shape(xi, alpha, zeta))
    assert amp >= u.max() * (1 - 1e-12)  # the exact maximum is never below a sample
    assert amp <= u.max() * (1 + 1e-5)  # ...and the grid comes close to it
    assert abs(shape(pos, alpha, zeta)) == pytest.approx(amp, rel=1e-12)
    if np.sort(u)[-1] - np.sort(u)[-2] > 0 and not (zeta == 0 and alpha > 1):
        # (undamped above c_cr every crest is a maximum: the position is the nearest)
        assert pos == pytest.approx(xi[np.argmax(u)], abs=0.05)


def test_undamped_amplification_formulas():
    below = np.linspace(0.0, 0.999, 50)
    np.testing.assert_allclose(winkler.dynamic_amplification(below, 0.0), 1 / np.sqrt(1 - below**2),
                               rtol=1e-14)
    above = np.linspace(1.001, 10.0, 50)
    root = np.sqrt(above**4 - 1)
    q_behind = 2 * above**2 - 2 * root
    np.testing.assert_allclose(winkler.dynamic_amplification(above, 0.0),
                               2 / (root * np.sqrt(q_behind)), rtol=1e-12)
    np.testing.assert_allclose(winkler.peak_position(above, 0.0), -np.pi / (2 * np.sqrt(q_behind)),
                               rtol=1e-12)
    # Falls like 2/v at high speed.
    assert winkler.dynamic_amplification(1e3, 0.0) * 1e3 == pytest.approx(2.0, rel=1e-5)


def test_finite_peak_near_critical_with_damping():
    alpha = np.linspace(0.5, 2.0, 3001)
    for zeta in (0.02, 0.05, 0.1, 0.3):
        amp = winkler.dynamic_amplification(alpha, zeta)
        assert np.all(np.isfinite(amp))
        top = alpha[np.argmax(amp)]
        # Light damping: the largest response is at c_cr, within 0.2 % (just above it);
        # heavier damping moves it below (0.96 c_cr at ζ = 0.3).
        assert abs(top - 1) < (2e-3 if zeta <= 0.1 else 0.05)
    # Light damping: A ≈ 2^(-1/4) ζ^(-1/2) at c_cr; under the load 8^(-1/4) ζ^(-1/2).
    for zeta in (1e-6, 1e-8):
        assert winkler.dynamic_amplification(1.0, zeta) * np.sqrt(zeta) == pytest.approx(
            2**-0.25, rel=1e-2 * np.sqrt(zeta / 1e-6) + 1e-4)
        assert shape(0.0, 1.0, zeta) * np.sqrt(zeta) == pytest.approx(8**-0.25, rel=1e-3)
        assert winkler.peak_position(1.0, zeta) == pytest.approx(-np.pi / (4 * np.sqrt(2)), rel=1e-2)


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.6, 0.9, 0.99, 1.0, 1.5, 3.0])
def test_more_damping_lower_peak(alpha):
    zeta = np.geomspace(1e-4, 10.0, 300)
    assert np.all(np.diff(winkler.dynamic_amplification(alpha, zeta)) < 0)


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.6, 0.9, 0.99])
def test_below_critical_the_peak_moves_behind_with_damping(alpha):
    zeta = np.geomspace(1e-4, 1.0, 300)
    pos = winkler.peak_position(alpha, zeta)
    assert np.all(pos < 0)
    assert np.all(np.diff(pos) < 0)
    assert winkler.peak_position(alpha, 0.0) == 0.0
    assert winkler.peak_position(0.0, 0.7) == 0.0


@pytest.mark.parametrize("alpha", [1.0, 1.5, 3.0])
def test_at_and_above_critical_the_peak_is_behind(alpha):
    assert np.all(winkler.peak_position(alpha, np.geomspace(1e-6, 10.0, 100)) < 0)


def test_wheel_displacement_of_the_case_study():
    # The rail's part of the wheel displacement is the deflection under the load, w(0):
    # 1.325 mm at 300 km/h, 0.6 % more than at rest; the docstring numbers.
    v = 300 / 3.6
    w0 = winkler.deflection(0.0, v, P, *RAIL)
    assert w0 * 1e3 == pytest.approx(1.325, abs=5e-4)
    assert w0 / W_ST == pytest.approx(1 / np.sqrt(1 - (v / C_CR) ** 2), rel=1e-13)


# ---------------------------------------------------------------------------
# Broadcasting and bad input
# ---------------------------------------------------------------------------


def test_broadcasting():
    r = np.linspace(-2.0, 2.0, 7)
    speeds = np.array([[0.0], [100.0], [900.0]])
    out = winkler.deflection(r, speeds, P, *RAIL, 0.1 * C_CRIT)
    assert out.shape == (3, 7)
    for i, v in enumerate(speeds[:, 0]):
        for j, x in enumerate(r):
            assert out[i, j] == winkler.deflection(float(x), float(v), P, *RAIL, 0.1 * C_CRIT)
    assert isinstance(winkler.deflection(0.1, 50.0, P, *RAIL), float)
    amp = winkler.dynamic_amplification(np.array([0.5, 1.0, 2.0])[:, None], np.array([0.05, 0.2]))
    assert amp.shape == (3, 2)
    assert amp[1, 0] == winkler.dynamic_amplification(1.0, 0.05)
    loads = winkler.deflection(0.0, 100.0, np.array([1e5, 2e5]), *RAIL)
    assert loads[1] == pytest.approx(2 * loads[0], rel=1e-15)


@pytest.mark.parametrize("name,index,value,unit", [
    ("r", 0, np.nan, "m"),
    ("speed", 1, -1.0, "m/s"),
    ("speed", 1, np.nan, "m/s"),
    ("load", 2, -1.0, "N"),
    ("E", 3, 0.0, "Pa"),
    ("J", 4, -1e-5, "m^4"),
    ("rail_mass", 5, 0.0, "kg/m"),
    ("foundation_modulus", 6, -5.0, "N/m^2"),
    ("foundation_damping", 7, -1.0, "N*s/m^2"),
    ("foundation_damping", 7, np.inf, "N*s/m^2"),
])
def test_bad_input_names_parameter_unit_range_and_value(name, index, value, unit):
    args = [0.0, 100.0, P, E, J, M, K, 0.0]
    args[index] = value
    with pytest.raises(ValueError, match=re.escape(f"{name} [{unit}] must be ") + ".*; got"):
        winkler.deflection(*args)


def test_bad_input_messages_are_complete():
    with pytest.raises(ValueError, match=r"rail_mass \[kg/m\] must be a finite number in \(0, inf\); got 0.0"):
        winkler.critical_speed(E, J, 0.0, K)
    with pytest.raises(ValueError, match=r"speed_ratio \[-\] must be a finite number in \[0, 1e\+06\]; got -0.1"):
        winkler.dynamic_amplification(-0.1, 0.0)
    with pytest.raises(ValueError, match=r"damping_ratio \[-\] .*got nan"):
        winkler.peak_position(0.5, np.nan)
    with pytest.raises(ValueError, match=r"speed_ratio \[-\] .*got 2000000.0"):
        winkler.dynamic_amplification(2e6, 0.1)
    with pytest.raises(ValueError, match=r"speed \[m/s\] must be at most 1e\+06 times the track critical speed"):
        winkler.deflection(0.0, 1e6 * C_CR * 1.01, P, *RAIL)
    with pytest.raises(ValueError, match=r"foundation_damping \[N\*s/m\^2\] must be at most 1e\+06 times"):
        winkler.deflection(0.0, 10.0, P, *RAIL, 2e6 * C_CRIT)


def test_undamped_at_the_critical_speed_is_refused():
    with pytest.raises(ValueError, match=r"speed \[m/s\] must be different from the track critical "
                                         r"speed c_cr = 773\.8.* m/s when foundation_damping = 0: .*unbounded"):
        winkler.deflection(0.0, C_CR, P, *RAIL)
    with pytest.raises(ValueError, match=r"\(element 2\)"):
        winkler.deflection(0.0, np.array([100.0, 500.0, C_CR]), P, *RAIL)
    with pytest.raises(ValueError, match=r"speed_ratio \[-\] must differ from 1 when damping_ratio \[-\] is 0"):
        winkler.dynamic_amplification(1.0, 0.0)
    with pytest.raises(ValueError, match="unbounded"):
        winkler.peak_position(np.array([0.5, 1.0]), 0.0)
    # Damped, the same speed is fine and finite; and a hair off c_cr undamped, too.
    assert np.isfinite(winkler.deflection(0.0, C_CR, P, *RAIL, 1e-6 * C_CRIT))
    assert winkler.dynamic_amplification(1 - 1e-15, 0.0) > 1e7


def test_types_are_checked():
    with pytest.raises(TypeError, match="speed"):
        winkler.deflection(0.0, "300", P, *RAIL)
    with pytest.raises(TypeError, match="damping_ratio"):
        winkler.dynamic_amplification(0.5, True)


# --- the rail under a harmonic point load: dynamic stiffness and apparent mass -----------------


@pytest.mark.parametrize("f, zeta", [(0.0, 0.0), (15.6, 0.0), (57.5, 0.0), (30.0, 0.3), (120.0, 0.1)])
def test_point_stiffness_is_the_inverse_of_the_receptance_integral(f, zeta):
    """w(0)/P = (1/π)∫₀^∞ dξ/(EJξ⁴ + k + iωc − mω²), integrated by quad (an independent oracle,
    not the closed form's root); at rest K is h_TRACK of Eq. (8) with k = ρ/ℓ."""
    m0 = CS.m0
    w = 2 * np.pi * f
    c = zeta * 2 * np.sqrt(K * m0)
    kappa = K - m0 * w * w + 1j * w * c

    def part(fn):
        return quad(lambda x: fn(1.0 / (E * J * x**4 + kappa)), 0.0, np.inf, limit=400, epsabs=0, epsrel=1e-12)[0]

    receptance = (part(np.real) + 1j * part(np.imag)) / np.pi
    K_w = winkler.point_stiffness(f, E, J, m0, K, c)
    assert K_w == pytest.approx(1.0 / receptance, rel=1e-9)
    if f == 0.0:
        assert K_w.real == pytest.approx(track.dynamic_stiffness(E, J, CS.rho, CS.spacing), rel=1e-12)


def test_apparent_mass_is_three_quarters_of_m_track_at_low_frequency_and_nearly_constant():
    """Undamped, (K(0) − Re K)/ω² → ¾·m_TRACK (Eq. 8 with m₀) as ω → 0, and grows to m_TRACK at the
    cut-off √(k/m)/2π; with the case study's damping (Γ·Ā/ℓ, notebook 09) it stays within
    0.71–0.74 of m_TRACK over the dips' 15–58 Hz at 300 km/h."""
    m0 = CS.m0
    m_track = track.participating_mass(m0, E, J, CS.rho, CS.spacing)
    assert float(winkler.apparent_mass(1e-3, E, J, m0, K)) == pytest.approx(0.75 * m_track, rel=1e-9)
    f_low = np.array([0.5, 20.0])
    direct = (winkler.point_stiffness(0.0, E, J, m0, K).real - winkler.point_stiffness(f_low, E, J, m0, K).real)
    np.testing.assert_allclose(winkler.apparent_mass(f_low, E, J, m0, K), direct / (2 * np.pi * f_low) ** 2, rtol=1e-6)
    cut = np.sqrt(K / m0) / (2 * np.pi)
    assert float(winkler.apparent_mass(cut, E, J, m0, K)) == pytest.approx(m_track, rel=1e-9)
    f = np.linspace(15.0, 58.0, 44)
    undamped = winkler.apparent_mass(f, E, J, m0, K) / m_track
    assert np.all(np.diff(undamped) > 0) and 0.75 < undamped[0] < undamped[-1] < 0.85
    from railnb import interaction, model_comparison

    t = interaction.DiscreteTrack.from_case(CS)
    one = model_comparison.equivalent_one_dof(t, interaction.Wheel(CS.m_nsm, CS.Q))
    gamma = 2 * one.damping_ratio * np.sqrt(one.h_track * (one.m_nsm + one.m_track))  # Γ of the paper's model
    c = gamma * float(track.static_reaction_ratio(E, J, CS.rho, CS.spacing)) / CS.spacing
    damped = winkler.apparent_mass(f, E, J, m0, K, c) / m_track
    assert 0.71 < damped.min() and damped.max() < 0.74 and np.ptp(damped) < 0.03


def test_point_stiffness_broadcasts_and_checks_its_input():
    out = winkler.point_stiffness(np.array([[0.0], [10.0]]), E, J, np.array([60.0, 250.0]), K)
    assert out.shape == (2, 2) and np.iscomplexobj(out)
    assert isinstance(winkler.point_stiffness(10.0, E, J, 60.0, K), complex)
    assert isinstance(winkler.apparent_mass(10.0, E, J, 60.0, K), float)
    with pytest.raises(ValueError, match=r"^frequency \[Hz\]"):
        winkler.apparent_mass(0.0, E, J, 60.0, K)
    with pytest.raises(ValueError, match=r"^foundation_damping \[N s/m\^2\]"):
        winkler.point_stiffness(10.0, E, J, 60.0, K, -1.0)
