"""railnb.track against the paper's Section 2, Eq. (8) and its case-study numbers."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from railnb import track, units
from railnb.presets import CASE_STUDY as CS

# The paper's z_static calculation, in its own units (N, mm).
E_MM, J_MM, L_MM, RHO_MM, Q = 210_000.0, 3.06e7, 600.0, 85_396.0, 112_500.0


def test_fourth_root_reproduces_the_printed_factor():
    # Section 5 prints (l^3/(E J rho^3))^(...) = 1.524228617e-5 mm/N. Only the 4th root gives it.
    fourth = (L_MM**3 / (E_MM * J_MM * RHO_MM**3)) ** 0.25
    square = (L_MM**3 / (E_MM * J_MM * RHO_MM**3)) ** 0.5
    assert fourth == pytest.approx(1.524228617e-5, rel=1e-9)
    assert square < 1e-9  # the printed square root is off by four orders of magnitude
    # railnb, in SI: z_static for Q = 1 N times 2√2, converted to mm/N.
    per_newton = track.static_deflection(1.0, CS.E, CS.J, CS.rho_zstatic, CS.spacing)
    assert per_newton * 2 * np.sqrt(2) * 1e3 == pytest.approx(1.524228617e-5, rel=1e-9)


def test_static_deflection_is_the_printed_0606_mm():
    z = track.static_deflection(Q, CS.E, CS.J, CS.rho_zstatic, CS.spacing)
    assert units.m_to_mm(z) == pytest.approx(0.606, abs=5e-4)  # printed to 3 decimals


def test_printed_h_track_needs_a_softer_rho_than_the_z_static_uses():
    # PHYSICS.md: h_TRACK = 8539.6 t/m needs rho ≈ 3036 t/m (J = 3055 cm^4), not 8539.6 t/m.
    for J, expected in ((3.055e-5, 3036.0), (3.06e-5, 3034.1)):
        h = lambda r: track.dynamic_stiffness(CS.E, J, r, CS.spacing)  # noqa: E731
        lo, hi = 1e6, 1e9
        for _ in range(200):  # bisection, independent of the preset's closed-form inverse
            mid = np.sqrt(lo * hi)
            lo, hi = (mid, hi) if h(mid) < CS.h_track else (lo, mid)
        assert units.n_per_m_to_tf_per_m(lo, "paper") == pytest.approx(expected, abs=0.5)
    assert track.dynamic_stiffness(CS.E, CS.J, CS.rho, CS.spacing) == pytest.approx(CS.h_track)
    # ...and with that rho, z_static = Q/h_TRACK ≈ 1.32 mm, not 0.606 mm.
    z = track.static_deflection(CS.Q, CS.E, CS.J, CS.rho, CS.spacing)
    assert z == pytest.approx(CS.Q / CS.h_track, rel=1e-12)
    assert units.m_to_mm(z) == pytest.approx(1.317, abs=1e-3)


def test_m_track_implies_m0_of_252_kg_per_m():
    assert CS.m0 == pytest.approx(252.3, abs=0.1)
    m = track.participating_mass(CS.m0, CS.E, CS.J, CS.rho, CS.spacing)
    assert m == pytest.approx(426.0, rel=1e-12)


def test_natural_period_paper_vs_computed():
    Tn = track.natural_period(CS.h_track, CS.m_nsm, CS.m_track)
    assert Tn == pytest.approx(0.0257, abs=5e-5)
    assert abs(Tn - CS.natural_period_paper) > 0.004  # the printed 0.0307 s is not this
    # 0.0307 s fits a moving mass of about 2.0 t on the same h_TRACK.
    mass = CS.h_track * (CS.natural_period_paper / (2 * np.pi)) ** 2
    assert mass == pytest.approx(2039.0, abs=1.0)


def test_total_stiffness_series_and_broadcast():
    assert track.total_stiffness([60e6]) == 60e6
    assert track.total_stiffness([100e6, 100e6, 100e6, 100e6]) == pytest.approx(25e6)
    out = track.total_stiffness([np.array([100e6, 200e6]), 100e6])
    np.testing.assert_allclose(out, [50e6, 200e6 / 3])
    assert track.total_stiffness(CS.layers) == pytest.approx(CS.rho, rel=1e-12)


@given(st.lists(st.floats(1e5, 1e11), min_size=1, max_size=6))
def test_total_stiffness_below_softest_layer(layers):
    rho = track.total_stiffness(layers)
    assert rho <= min(layers) * (1 + 1e-12)
    assert rho >= min(layers) / len(layers) * (1 - 1e-12)


@given(
    st.floats(50e9, 250e9),
    st.floats(1e-6, 1e-4),
    st.floats(1e6, 1e9),
    st.floats(0.3, 1.0),
)
def test_h_track_is_rho_over_A(E, J, rho, spacing):
    A = track.static_reaction_ratio(E, J, rho, spacing)
    h = track.dynamic_stiffness(E, J, rho, spacing)
    L = track.characteristic_length(E, J, rho, spacing)
    assert h == pytest.approx(rho / A, rel=1e-12)
    assert A == pytest.approx(spacing / (2 * L), rel=1e-12)
    assert h == pytest.approx(2 * (rho / spacing) * L, rel=1e-12)  # 2kL


def test_deflection_line_shape_and_sleeper_reactions():
    args = (CS.Q, CS.E, CS.J, CS.rho, CS.spacing)
    z0 = track.static_deflection(*args)
    assert track.deflection_line(0.0, *args) == pytest.approx(z0)
    L = track.characteristic_length(CS.E, CS.J, CS.rho, CS.spacing)
    # Zero crossing at 3πL/4 and symmetric.
    assert track.deflection_line(0.75 * np.pi * L, *args) == pytest.approx(0.0, abs=1e-15)
    x = np.linspace(-10, 10, 7)
    np.testing.assert_allclose(track.deflection_line(x, *args), track.deflection_line(-x, *args))
    # Equilibrium: the sleeper reactions rho*y at x = k*l sum to the wheel load.
    k = np.arange(-60, 61)
    total = np.sum(CS.rho * track.deflection_line(k * CS.spacing, *args))
    assert total == pytest.approx(CS.Q, rel=0.02)  # discrete supports vs continuous beam
    assert CS.rho * track.deflection_line(0.0, *args) == pytest.approx(
        track.static_reaction_ratio(CS.E, CS.J, CS.rho, CS.spacing) * CS.Q
    )


def test_scalar_in_float_out_and_broadcast_shapes():
    assert isinstance(track.dynamic_stiffness(CS.E, CS.J, CS.rho, CS.spacing), float)
    out = track.dynamic_stiffness(CS.E, CS.J, np.array([[1e7], [1e8]]), np.array([0.5, 0.6, 0.7]))
    assert out.shape == (2, 3)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: track.total_stiffness([]), r"layers \[N/m\].*empty"),
        (lambda: track.total_stiffness([80e6, 0.0]), r"layers\[1\] \[N/m\].*\(0, inf\).*got 0\.0"),
        (lambda: track.total_stiffness([80e6, -5.0]), r"layers\[1\].*got -5\.0"),
        (lambda: track.total_stiffness([np.nan]), r"layers\[0\].*got nan"),
        (lambda: track.dynamic_stiffness(210e9, 3e-5, np.inf, 0.6), r"rho \[N/m\].*got inf"),
        (lambda: track.static_reaction_ratio(-1, 3e-5, 1e8, 0.6), r"E \[Pa\].*got -1\.0"),
        (lambda: track.static_deflection(-1, 210e9, 3e-5, 1e8, 0.6), r"Q \[N\].*\[0, inf\)"),
        (lambda: track.participating_mass(-3, 210e9, 3e-5, 1e8, 0.6), r"m0 \[kg/m\]"),
        (lambda: track.natural_period(8e7, 0.0, 400), r"m_nsm \[kg\].*got 0\.0"),
        (lambda: track.natural_period(8e7, 1000, -1), r"m_track \[kg\].*got -1\.0"),
        (lambda: track.deflection_line(np.nan, 1e5, 210e9, 3e-5, 1e8, 0.6), r"x \[m\]"),
        (lambda: track.characteristic_length(210e9, 3e-5, 1e8, [0.6, 0.0]), r"spacing.*element 1"),
    ],
)
def test_bad_input_raises_value_error_naming_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("bad", ["80", None, True, 1 + 2j, [1, "a"], {"a": 1}])
def test_non_numbers_raise_type_error(bad):
    with pytest.raises(TypeError, match="rho"):
        track.dynamic_stiffness(210e9, 3e-5, bad, 0.6)


# -- the one chain: track_model -------------------------------------------------------------------


def test_track_model_derives_every_quantity_by_the_functions():
    # the record stores what the track is made of; each derived value is the function's own
    t = track.track_model(CS.layers, CS.E, CS.J, CS.spacing, CS.m0, CS.m_nsm)
    rho = track.total_stiffness(CS.layers)
    assert t.rho == rho and (t.E, t.J, t.spacing, t.m0, t.m_nsm, t.damping_ratio) == (
        CS.E, CS.J, CS.spacing, CS.m0, CS.m_nsm, 0.0)
    assert t.h_track == track.dynamic_stiffness(CS.E, CS.J, rho, CS.spacing)
    assert t.m_track == track.participating_mass(CS.m0, CS.E, CS.J, rho, CS.spacing)
    assert t.reaction_ratio == track.static_reaction_ratio(CS.E, CS.J, rho, CS.spacing)
    assert t.characteristic_length == track.characteristic_length(CS.E, CS.J, rho, CS.spacing)
    assert t.natural_period == track.natural_period(t.h_track, CS.m_nsm, t.m_track)
    assert t.moving_mass == CS.m_nsm + t.m_track and t.mass_ratio == CS.m_nsm / t.moving_mass
    assert t.damping == 0.0 and t._replace(damping_ratio=0.1).damping == pytest.approx(
        0.2 * np.sqrt(t.h_track * t.moving_mass), rel=1e-15)
    # the paper's printed h_TRACK and m_TRACK, from the case study's layers (its rho and m0 were derived from them)
    assert t.h_track == pytest.approx(CS.h_track, rel=1e-12) and t.m_track == pytest.approx(CS.m_track, rel=1e-12)
    assert t.reaction_ratio == pytest.approx(t.rho / t.h_track, rel=1e-12)  # Ā = ρ/h_TRACK
    assert all(isinstance(getattr(t, name), float) for name in (
        "rho", "h_track", "m_track", "reaction_ratio", "natural_period", "moving_mass", "mass_ratio", "damping"))


def test_track_model_broadcasts_layers_and_masses():
    soft = np.array([0.5, 1.0, 2.0])
    t = track.track_model([CS.layers[0], CS.layers[1], soft * CS.layers[2], soft * CS.layers[3]],
                          CS.E, CS.J, CS.spacing, CS.m0, np.array([[800.0], [1200.0]]))
    assert t.h_track.shape == (3,) and t.natural_period.shape == (2, 3) and t.mass_ratio.shape == (2, 3)
    assert np.all(np.diff(t.h_track) > 0) and np.all(np.diff(t.m_track) < 0)  # stiffer: h up, m_TRACK down
    assert np.all(np.diff(t.natural_period, axis=1) < 0) and np.all(t.natural_period[1] > t.natural_period[0])


@pytest.mark.parametrize("kwargs, match", [
    ({"m0": -1.0}, r"m0 \[kg/m\] must be a finite number in \[0, inf\); got -1\.0"),
    ({"m_nsm": 0.0}, r"m_nsm \[kg\] must be a finite number in \(0, inf\); got 0\.0"),
    ({"spacing": 0.0}, r"spacing \[m\] must be a finite number in \(0, inf\); got 0\.0"),
    ({"damping_ratio": -0.1}, r"damping_ratio \[-\] must be a finite number in \[0, inf\); got -0\.1"),
    ({"layers": [1e8, -1e8]}, r"layers\[1\] \[N/m\] must be a finite number in \(0, inf\)"),
])
def test_track_model_refuses_bad_input_by_name(kwargs, match):
    args = dict(layers=CS.layers, E=CS.E, J=CS.J, spacing=CS.spacing, m0=CS.m0, m_nsm=CS.m_nsm) | kwargs
    with pytest.raises(ValueError, match=match):
        track.track_model(**args)
