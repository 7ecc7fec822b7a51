r"""A constant load moving on an infinite rail on a viscoelastic Winkler foundation.

The rail is an Euler–Bernoulli beam (bending stiffness EJ, mass m per metre) on a
continuous foundation of stiffness k and viscous damping c per metre of rail; a load
P moves along it at constant speed V. With w positive **downwards** (as
:func:`railnb.track.deflection_line`),

.. math:: E J\, \frac{\partial^4 w}{\partial x^4} + m\, \frac{\partial^2 w}{\partial t^2}
          + c\, \frac{\partial w}{\partial t} + k\, w = P\, \delta(x - V t).

In the frame moving with the load, r = x − Vt (r > 0 ahead of the load, r < 0
behind it), the steady state solves

.. math:: E J\, w'''' + m V^2 w'' - c V w' + k w = P\, \delta(r),

whose solutions e^{sr} have the characteristic quartic
EJ s⁴ + mV² s² − cV s + k = 0. Scaled by Zimmermann's wavenumber
β = (k/(4EJ))^(1/4) (ξ = βr, s = βσ) it depends on two numbers only:

.. math:: \sigma^4 + 4v^2\sigma^2 - 8\zeta_W v\,\sigma + 4 = 0, \qquad
          v = \frac{V}{c_{cr}}\ (\text{Frýba's}\ \alpha), \quad
          c_{cr} = \left(\frac{4 k E J}{m^2}\right)^{1/4}, \quad
          \zeta_W = \frac{c}{2\sqrt{k m}},

and w = w_st · u(ξ; v, ζ_W) with the static deflection under the load
w_st = P/(8EJβ³) = Pβ/(2k) (:func:`deflection` gives the closed form of u).
c_cr is the **track critical speed** (:func:`critical_speed`): the speed of the
slowest bending wave the rail on its foundation can carry. It is not the defect
resonance speed of the paper's one-degree-of-freedom model
(:func:`railnb.design.resonance_speed`).

* V = 0: Zimmermann's line u = e^{−|ξ|}(cos ξ + sin |ξ|), for any damping.
* Undamped, V < c_cr: symmetric, u(0) = 1/√(1 − v²), and that is the maximum.
* Undamped, V = c_cr: no bounded steady state (:func:`deflection` refuses it).
* Undamped, V > c_cr: two waves that do not decay, the shorter ahead of the load
  (wavenumber √q₊) and the longer behind it (√q₋), and u(0) = 0 — the limit of
  vanishing damping.
* Damped: finite at every speed; the largest deflection lags behind the load
  (:func:`peak_position`) and is :func:`dynamic_amplification` times w_st.

How it is computed
------------------
The quartic has no cubic term, so it splits exactly into the two roots that decay
ahead (Re σ < 0) and the two that decay behind (Re σ > 0):
(σ² + √U σ + q₊)(σ² − √U σ + q₋). U ≥ 0 and D = U − 4(1 − v²) ≥ 0 solve

.. math:: U\, D\, (D + 8) = 64\, \zeta_W^2 v^2,

a cubic with positive coefficients in the smaller of U and D, solved by Newton's
method from above (monotone, to a few ulps); then t = √(D(D + 8)),
q₊ = (D + 4 + t)/2 and q₋ = 4/q₊. Summing the residues of each pair in the form of
a divided difference gives the closed form of :func:`deflection`, in which every
denominator is a sum of positive terms: there is no cancellation where two roots
meet — the pair behind the load becomes a real double root on a line of heavy
damping, and all four roots close in on ±i√2 as V → c_cr undamped — nor at V → 0
(the roots are then ±1 ± i, well apart). The maximum of |u| is taken exactly: on
each side the stationary points of |u| follow in decreasing order, so the first one
ahead, the first one behind and ξ = 0 are the only candidates.

Accuracy, against references in extended precision (``tests/test_winkler.py``: a
residue sum over polished roots, and near the double root a contour integral): the
dimensionless shape and :func:`dynamic_amplification` to 2e-15 of the peak value
for random v ≤ 3 and 10⁻³ ≤ ζ_W ≤ 0.5 outside 0.97 < v < 1.03, and to 4e-14 within it
(1.4e-14 the worst of 4000 random draws there, v = 1.0004, ζ_W = 0.0016), through the
double root behind (ζ_W up to 6),
and at 1 − v = 1.5e-8, undamped or with ζ_W = 1e-8; the undamped amplification to
4e-16 up to 1 − v = 1e-12. :func:`deflection` computes v from dimensional inputs,
and near c_cr undamped the problem itself amplifies the rounding of that quotient:
its relative error there stays below 2e-16/|1 − v²| (1e-10 at V = 0.999999 c_cr),
as it would for any method given the same floating-point inputs.

References
----------
.. [1] L. Frýba, *Vibration of Solids and Structures under Moving Loads*, 3rd ed.,
   Thomas Telford, London, 1999 (1st ed. 1972), Chapter 2: the infinite beam on an
   elastic foundation under a moving force.
.. [2] P. M. Mathews, "Vibrations of a beam on elastic foundation", *ZAMM* 38,
   105–115 (1958); part II, *ZAMM* 39, 13–19 (1959).
.. [3] J. T. Kenney, "Steady-state vibrations of beam on elastic foundation for
   moving load", *J. Appl. Mech.* 21, 359–364 (1954).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.special import exprel

from ._validation import as_output, check

__all__ = [
    "critical_speed",
    "deflection",
    "dynamic_amplification",
    "peak_position",
    "point_stiffness",
    "apparent_mass",
]

#: Largest speed ratio V/c_cr and damping ratio ζ_W accepted: far beyond any track,
#: and far below where the arithmetic of the closed form could overflow.
_MAX_RATIO = 1e6


def _beam(E, J, rail_mass, foundation_modulus):
    """Validate the four parameters of the rail on its foundation."""
    return (
        check("E", E, "Pa", 0.0, low_open=True),
        check("J", J, "m^4", 0.0, low_open=True),
        check("rail_mass", rail_mass, "kg/m", 0.0, low_open=True),
        check("foundation_modulus", foundation_modulus, "N/m^2", 0.0, low_open=True),
    )


def critical_speed(E, J, rail_mass, foundation_modulus):
    r"""The track critical speed of a rail on a Winkler foundation.

    .. math:: c_{cr} = \left(\frac{4 k E J}{m^2}\right)^{1/4}

    The lowest phase speed of a bending wave in the rail on its foundation; an
    undamped load moving at c_cr has no bounded steady state (module docstring).

    Parameters
    ----------
    E : array_like
        Young's modulus of the rail. [Pa]
    J : array_like
        Second moment of area of the rail. [m⁴]
    rail_mass : array_like
        Mass of the rail per metre, m. [kg/m]
    foundation_modulus : array_like
        Foundation stiffness per metre of rail, k; for sleepers of stiffness ρ at
        spacing ℓ, k = ρ/ℓ. [N/m²]

    Returns
    -------
    float or ndarray
        c_cr. [m/s]

    Notes
    -----
    This is the **track critical speed**, a property of the beam on its foundation.
    It is not the defect resonance speed of :func:`railnb.design.resonance_speed`,
    the speed at which a cosine dip of given wavelength excites the wheel on the
    track spring most. Track-only critical speeds lie far above train speeds; soft
    soils lower the real one (ground waves, not modelled here).

    Examples
    --------
    UIC60 (EJ = 6.43 MN·m², 60.21 kg/m) on the paper's case-study support
    (ρ = 30.3 kN/mm every 0.6 m, :data:`railnb.presets.CASE_STUDY`): 774 m/s, or
    2786 km/h, nine times the case study's 300 km/h.

    >>> from railnb.presets import CASE_STUDY as c
    >>> round(critical_speed(c.E, c.J, 60.21, c.rho / c.spacing), 1)
    773.8

    With the sleepers' mass spread along the rail (the case's m₀ = 252 kg/m), which moves
    with the rail at these frequencies: 378 m/s, 1361 km/h — the track critical speed
    railnb gives a track (:attr:`railnb.interaction.DiscreteTrack.critical_speed`).

    >>> round(critical_speed(c.E, c.J, c.m0, c.rho / c.spacing) * 3.6)
    1361
    """
    E, J, m, k = _beam(E, J, rail_mass, foundation_modulus)
    return as_output((4.0 * k * E * J / m**2) ** 0.25)


def deflection(r, speed, load, E, J, rail_mass, foundation_modulus, foundation_damping=0.0):
    r"""Steady-state deflection of the rail under a load moving at constant speed.

    With ξ = βr, β = (k/(4EJ))^(1/4), w_st = P/(8EJβ³) = Pβ/(2k) and the numbers
    U, D, t, q₊, q₋ of the module docstring (a = √U/2, Δ = t² + 2U(D + 4)):

    .. math:: w(r) = \frac{8\, w_{st}}{\Delta}\; e^{-a|\xi|}
              \left[(U \mp t)\, \frac{\sinh \delta_\pm |\xi|}{\delta_\pm}
              + 2\sqrt{U}\, \cosh \delta_\pm |\xi| \right],
              \qquad \delta_\pm^2 = \frac{U}{4} - q_\pm,

    upper signs ahead of the load (r ≥ 0), lower signs behind it (r ≤ 0); for
    δ² < 0, sinh δ|ξ|/δ = sin ω|ξ|/ω and cosh δ|ξ| = cos ω|ξ| with ω² = −δ².
    It is continuous with w' and w'' at r = 0, EJ w''' jumps there by the load,
    and it decays on both sides (or, undamped above c_cr, stays bounded).

    Parameters
    ----------
    r : array_like
        Position relative to the load, r = x − Vt: ahead (+) or behind (−). [m]
    speed : array_like
        Speed V of the load, towards +x; 0 gives the static line. [m/s]
    load : array_like
        The load P, downwards. [N]
    E : array_like
        Young's modulus of the rail. [Pa]
    J : array_like
        Second moment of area of the rail. [m⁴]
    rail_mass : array_like
        Mass of the rail per metre, m. [kg/m]
    foundation_modulus : array_like
        Foundation stiffness per metre of rail, k (ρ/ℓ for discrete supports). [N/m²]
    foundation_damping : array_like, optional
        Foundation viscous damping per metre of rail, c; damping ratio
        ζ_W = c/(2√(km)). Default 0. [N·s/m²]

    Returns
    -------
    float or ndarray
        w(r), positive downwards, in the broadcast shape of all arguments. [m]

    Raises
    ------
    ValueError
        For a parameter out of range (naming it, its unit, the range and the
        value), and undamped at the track critical speed (no bounded steady
        state exists there).

    Notes
    -----
    The deflection under the load, w(0), is the rail's contribution to the wheel
    displacement of a wheel riding on it. At V = 0 this is
    :func:`railnb.track.deflection_line` with ρ = kℓ for any ℓ. Undamped above c_cr
    it is the limit of vanishing damping. Speed ratios V/c_cr and damping ratios up
    to 10⁶ are accepted. Accuracy: module docstring.

    Examples
    --------
    The case-study track (k = ρ/ℓ) with a UIC60 rail under the paper's wheel load:
    under the wheel 1.317 mm at rest (the case study's z_static), 1.325 mm at
    300 km/h (V/c_cr = 0.11); at the track critical speed with 5 % damping 3.43 mm
    under the wheel and 4.98 mm at the peak, 0.53 m behind it
    (:func:`dynamic_amplification`, :func:`peak_position`):

    >>> import numpy as np
    >>> from railnb.presets import CASE_STUDY as c
    >>> rail = (c.E, c.J, 60.21, c.rho / c.spacing)
    >>> round(deflection(0.0, 0.0, c.Q, *rail) * 1e3, 3)
    1.317
    >>> round(deflection(0.0, 300 / 3.6, c.Q, *rail) * 1e3, 3)
    1.325
    >>> damping = 0.05 * 2 * np.sqrt(rail[3] * 60.21)  # ζ_W = 5 %
    >>> v_cr = critical_speed(*rail)
    >>> round(deflection(0.0, v_cr, c.Q, *rail, damping) * 1e3, 2)
    3.43
    >>> r = np.linspace(-3.0, 3.0, 60001)
    >>> w = deflection(r, v_cr, c.Q, *rail, damping)
    >>> round(float(w.max()) * 1e3, 2), round(float(r[w.argmax()]), 2)
    (4.98, -0.53)
    """
    r = check("r", r, "m")
    speed = check("speed", speed, "m/s", 0.0)
    load = check("load", load, "N", 0.0)
    E, J, m, k = _beam(E, J, rail_mass, foundation_modulus)
    c = check("foundation_damping", foundation_damping, "N*s/m^2", 0.0)
    speed, load, E, J, m, k, c = np.broadcast_arrays(speed, load, E, J, m, k, c)
    EJ = E * J
    beta = (k / (4.0 * EJ)) ** 0.25
    c_cr = (4.0 * k * EJ / m**2) ** 0.25
    alpha2 = m * speed**2 / (2.0 * np.sqrt(k * EJ))  # (V/c_cr)², without a fourth root
    _refuse(np.sqrt(alpha2) > _MAX_RATIO, "speed", "m/s", speed,
            f"at most {_MAX_RATIO:g} times the track critical speed c_cr = {{ref:.6g}} m/s", c_cr)
    zeta = c / (2.0 * np.sqrt(k * m))
    _refuse(zeta > _MAX_RATIO, "foundation_damping", "N*s/m^2", c,
            f"at most {_MAX_RATIO:g} times the critical damping 2*sqrt(k*m) = {{ref:.6g}} N*s/m^2",
            2.0 * np.sqrt(k * m))
    gamma = c * speed * beta / (2.0 * k)  # ζ_Wv = cVβ/(2k)
    roots = _factor(4.0 * (1.0 - alpha2), gamma)
    _refuse(roots.den == 0.0, "speed", "m/s", speed,
            "different from the track critical speed c_cr = {ref!r} m/s when "
            "foundation_damping = 0: the undamped steady state is unbounded there (give "
            "foundation_damping > 0 or another speed)", c_cr)
    w_static = load * beta / (2.0 * k)
    return as_output(w_static * _shape(beta * r, alpha2, roots))


def dynamic_amplification(speed_ratio, damping_ratio):
    r"""The largest deflection of the rail under a moving load, over the static one.

    .. math:: A(v, \zeta_W) = \frac{\max_r |w(r)|}{w_{st}}
              = \max_\xi |u(\xi; v, \zeta_W)|, \qquad
              v = \frac{V}{c_{cr}}\ (\text{Frýba's}\ \alpha), \quad \zeta_W = \frac{c}{2\sqrt{k m}}

    Why two numbers suffice: put ξ = βr and w = w_st u(ξ), with β = (k/(4EJ))^(1/4)
    and w_st = Pβ/(2k), into EJ w'''' + mV² w'' − cV w' + k w = P δ(r). Then
    d/dr = β d/dξ and δ(r) = β δ(ξ). Divide by k w_st/4 = Pβ/8 and use
    EJβ⁴ = k/4, mV²β²/k = mV²/(2√(kEJ)) = V²/c_cr² = v² and, since c_cr β = √(k/m),
    cVβ/k = 2 · c/(2√(km)) · Vβ√(m/k) = 2ζ_Wv:

    .. math:: u'''' + 4v^2 u'' - 8\zeta_W v\, u' + 4u = 8\, \delta(\xi).

    E, J, m, k, c and P enter u only through v and ζ_W, so A does too.

    Parameters
    ----------
    speed_ratio : array_like
        v = V/c_cr, the speed over the track critical speed (:func:`critical_speed`),
        in [0, 10⁶]. [-]
    damping_ratio : array_like
        ζ_W = c/(2√(km)), the foundation's damping ratio, in [0, 10⁶]. [-]

    Returns
    -------
    float or ndarray
        A ≥ 0 in the broadcast shape. [-]

    Raises
    ------
    ValueError
        For ratios out of range, and for v = 1 with ζ_W = 0 (unbounded).

    Notes
    -----
    Undamped below c_cr, A = 1/√(1 − v²), reached under the load; undamped above,
    A is the amplitude of the long wave behind the load,
    2 / (√(v⁴ − 1) √(2v² − 2√(v⁴ − 1))), which falls like 2/v. With damping the
    peak is finite at every speed, falls as ζ_W grows and lags behind the load
    (:func:`peak_position`); at v = 1, A ≈ 2^(−1/4) ζ_W^(−1/2) as ζ_W → 0, and the
    deflection under the load ≈ 8^(−1/4) ζ_W^(−1/2) w_st. Exact, not read off a grid
    (module docstring).

    Examples
    --------
    Undamped at half the critical speed, 1/√0.75; at the critical speed with 5 %
    and 10 % damping:

    >>> round(dynamic_amplification(0.5, 0.0), 6)
    1.154701
    >>> [round(dynamic_amplification(1.0, z), 3) for z in (0.05, 0.1)]
    [3.782, 2.647]
    """
    alpha, zeta = _ratios(speed_ratio, damping_ratio)
    return as_output(_peak(alpha, zeta)[0])


def peak_position(speed_ratio, damping_ratio):
    r"""Where the rail deflects most under a moving load, relative to the load.

    .. math:: \xi^* = \beta\, r^* = \arg\max_\xi |u(\xi; v, \zeta_W)|, \qquad
              \beta = \left(\frac{k}{4 E J}\right)^{1/4}

    Parameters
    ----------
    speed_ratio : array_like
        v = V/c_cr, in [0, 10⁶]. [-]
    damping_ratio : array_like
        ζ_W = c/(2√(km)), in [0, 10⁶]. [-]

    Returns
    -------
    float or ndarray
        ξ* = βr*: ahead of the load (+) or behind it (−), in units of Zimmermann's
        characteristic length 1/β (:func:`railnb.track.characteristic_length`);
        r* = ξ*/β. [-]

    Notes
    -----
    0 at V = 0 and undamped below c_cr (the peak is under the load). With damping
    the peak lags behind the load; below c_cr it moves further behind as the
    damping grows (for ζ_W up to about 5). At c_cr it stays behind as ζ_W → 0, tending
    to −π/(4√2) = −0.555. Undamped above c_cr every crest of the wave behind is a
    maximum; this is the nearest, −π/(2√q₋) (module docstring).

    Examples
    --------
    At the critical speed with 10 % damping, 0.66/β behind the load — on the
    case-study track (1/β = 0.84 m) 0.55 m:

    >>> round(peak_position(1.0, 0.1), 3)
    -0.657
    """
    alpha, zeta = _ratios(speed_ratio, damping_ratio)
    return as_output(_peak(alpha, zeta)[1])


# ---------------------------------------------------------------------------
# The dimensionless kernel: factorisation, shape, maximum
# ---------------------------------------------------------------------------


def _refuse(bad, name, unit, value, must, reference):
    """Raise ValueError at the first element where ``bad``: the parameter, its unit,
    what it must be (``must``, with ``{ref}`` the reference value there) and its value."""
    if np.any(bad):
        i = np.flatnonzero(np.ravel(bad))[0]
        got = float(np.ravel(value)[i])
        ref = float(np.ravel(reference)[i])
        where = "" if np.ndim(bad) == 0 else f" (element {i})"
        raise ValueError(f"{name} [{unit}] must be {must.format(ref=ref)}; got {got!r}{where}.")


def _ratios(speed_ratio, damping_ratio):
    alpha = check("speed_ratio", speed_ratio, "-", 0.0, _MAX_RATIO)
    zeta = check("damping_ratio", damping_ratio, "-", 0.0, _MAX_RATIO)
    return alpha, zeta


class _Roots(NamedTuple):
    """The factorisation (σ² + √U σ + q₊)(σ² − √U σ + q₋) of the scaled quartic, and
    den = t² + 2U(D + 4), the denominator of the closed form."""

    U: np.ndarray
    D: np.ndarray
    t: np.ndarray
    q_ahead: np.ndarray
    q_behind: np.ndarray
    den: np.ndarray


def _factor(e, gamma):
    """Split σ⁴ + 4v²σ² − 8γσ + 4 into its decaying-ahead and decaying-behind pairs.

    ``e`` = 4(1 − v²) (signed; the caller computes it without cancellation),
    ``gamma`` = ζ_Wv ≥ 0. U and D = U − e solve U D (D + 8) = 64γ² with U, D ≥ 0. The
    smaller of the two, x, solves x (x + |e|)(x + |e| + 8 [e < 0]) = 64γ², a cubic
    with positive coefficients: Newton's method from an upper bound decreases
    monotonically onto the root, and the residual's only cancellation is the final
    subtraction, so x is exact to a few ulps (its condition number is below 1).
    """
    e, gamma = np.broadcast_arrays(np.asarray(e, float), np.asarray(gamma, float))
    a1 = np.abs(e)
    b1 = 8.0 + np.maximum(-e, 0.0)
    c0 = 64.0 * gamma * gamma
    # Upper bounds from each term of x(x + a1)(x + b1) ≥ x³, b1 x², a1 b1 x.
    x = np.minimum(np.cbrt(c0), np.sqrt(c0 / b1))
    positive = a1 > 0.0
    x = np.where(positive, np.minimum(x, c0 / np.where(positive, a1 * b1, 1.0)), x)
    for _ in range(100):
        f = x * (x + a1) * (x + b1) - c0
        fp = (x + a1) * (x + b1) + x * (x + b1) + x * (x + a1)
        step = np.where((f > 0.0) & (fp > 0.0), f / np.where(fp > 0.0, fp, 1.0), 0.0)
        new = x - step
        if not np.any(new < x):
            break
        x = np.where(new < x, np.maximum(new, 0.0), x)
    U = x + np.maximum(e, 0.0)
    D = x + np.maximum(-e, 0.0)
    t = np.sqrt(D * (D + 8.0))
    q_ahead = 0.5 * (D + 4.0 + t)
    q_behind = 4.0 / q_ahead
    den = t * t + 2.0 * U * (D + 4.0)
    return _Roots(U, D, t, q_ahead, q_behind, den)


def _side(s, a, d2, X, Y):
    """e^{−as} [X sinh(δs)/δ + Y cosh(δs)] for s ≥ 0, δ² = d2 of either sign.

    Written so that nothing overflows (δ < a when δ is real: a² − δ² = q₋ > 0) and
    nothing divides by δ: at δ² = 0 both branches give e^{−as}(X s + Y).
    """
    osc = d2 < 0.0
    om = np.sqrt(np.where(osc, -d2, 0.0))
    de = np.sqrt(np.where(osc, 0.0, d2))
    decay = np.exp(-a * s)
    cos_part = decay * np.cos(om * s)
    sin_part = decay * s * np.sinc(om * s / np.pi)
    slow = (a * a - de * de) / np.where(a + de > 0.0, a + de, 1.0)  # a − δ, without cancellation
    near = np.exp(-slow * s)
    cosh_part = 0.5 * (near + np.exp(-(a + de) * s))
    sinh_part = s * near * exprel(-2.0 * de * s)
    return X * np.where(osc, sin_part, sinh_part) + Y * np.where(osc, cos_part, cosh_part)


def _shape(xi, alpha2, roots):
    """u(ξ) = w/w_st, the closed form of :func:`deflection`."""
    U, D, t = roots.U, roots.D, roots.t
    root_U = np.sqrt(U)
    a = 0.5 * root_U
    s = np.abs(xi)
    # δ₊² = U/4 − q₊ = −((D + 4 + 2t)/4 + v²) < 0, δ₋² = U/4 − q₋ of either sign.
    ahead = _side(s, a, -(0.25 * (D + 4.0 + 2.0 * t) + alpha2), U - t, 2.0 * root_U)
    behind = _side(s, a, 0.25 * U - roots.q_behind, U + t, 2.0 * root_U)
    return 8.0 * np.where(xi >= 0.0, ahead, behind) / roots.den


def _peak(alpha, zeta):
    """(max |u|, ξ at the max) for speed ratio v and damping ratio ζ_W.

    On each side u = e^{−as}[X sinh(δs)/δ + Y cosh(δs)]; u' vanishes where
    A cosh(δs) + B sinh(δs)/δ = 0 with A = X − aY, B = Yδ² − aX. Ahead, A = −t and
    B = −√U (D + 4 + t/2) (always oscillating: the stationary points follow with
    decreasing |u|, the first at ωs ∈ (π/2, π]); behind, A = t and
    B = −√U (2q₋ + t/2), the first stationary point at ωs ∈ [0, π/2] or, when the
    two roots behind are real, tanh(δs)/δ = t/(√U (2q₋ + t/2)), at most one. So the
    maximum of |u| is at ξ = 0, at the first stationary point ahead or at the
    first one behind.
    """
    alpha, zeta = np.broadcast_arrays(alpha, zeta)
    roots = _factor(4.0 * (1.0 - alpha) * (1.0 + alpha), zeta * alpha)
    if np.any(roots.den == 0.0):
        bad = roots.den == 0.0
        raise ValueError(
            "speed_ratio [-] must differ from 1 when damping_ratio [-] is 0 (or below "
            "about 1e-150): the undamped steady state at the track critical speed is "
            f"unbounded; got speed_ratio = {float(alpha[bad].flat[0])!r}, damping_ratio = "
            f"{float(zeta[bad].flat[0])!r}. Give damping_ratio > 0 or another speed_ratio."
        )
    alpha2 = alpha * alpha
    U, D, t, q = roots.U, roots.D, roots.t, roots.q_behind
    root_U = np.sqrt(U)
    # Ahead: ω² = (D + 4 + 2t)/4 + v² ≥ 1.
    om_ahead = np.sqrt(0.25 * (D + 4.0 + 2.0 * t) + alpha2)
    theta = np.pi - np.arctan2(t * om_ahead, root_U * (D + 4.0 + 0.5 * t))
    xi_ahead = theta / om_ahead
    # Behind.
    d2 = 0.25 * U - q
    bm = root_U * (2.0 * q + 0.5 * t)
    tau = t / np.where(bm > 0.0, bm, 1.0)
    osc = d2 < 0.0
    om = np.sqrt(np.where(osc, -d2, 0.0))
    s_osc = np.where(om > 0.0, np.arctan2(t * om, bm) / np.where(om > 0.0, om, 1.0), tau)
    de = np.sqrt(np.where(osc, 0.0, d2))
    x = de * tau
    real_ok = (bm > 0.0) & (x < 1.0)
    s_real = np.where(
        de > 0.0, np.arctanh(np.where(real_ok, x, 0.0)) / np.where(de > 0.0, de, 1.0), tau
    )
    s_behind = np.where(osc, s_osc, np.where(real_ok, s_real, 0.0))
    candidates = np.stack(np.broadcast_arrays(0.0 * xi_ahead, xi_ahead, -s_behind))
    values = np.abs(_shape(candidates, alpha2, roots))
    best = np.argmax(values, axis=0)
    amp = np.take_along_axis(values, best[None], axis=0)[0]
    where = np.take_along_axis(candidates, best[None], axis=0)[0]
    return amp, where


def point_stiffness(frequency, E, J, rail_mass, foundation_modulus, foundation_damping=0.0):
    r"""The dynamic stiffness of the rail under a harmonic point load that stands still.

    .. math:: E J\, w'''' + (k + i\omega c - m\omega^2)\, w = P e^{i\omega t}\,\delta(x)
              \quad\Rightarrow\quad
              K(\omega) = \frac{P}{w(0)} = 8 E J \beta^3
              = 2\sqrt 2\, (E J)^{1/4} \left(k + i\omega c - m\omega^2\right)^{3/4}

    with β⁴ = (k + iωc − mω²)/(4EJ), the principal root (Zimmermann's line at ω = 0).
    K(0) = 2√2 (EJ)^{1/4} k^{3/4} is the paper's h_TRACK of Eq. (8) with k = ρ/ℓ.

    Parameters
    ----------
    frequency : array_like
        f = ω/2π, ≥ 0. [Hz]
    E, J, rail_mass, foundation_modulus : array_like
        As in :func:`critical_speed`; ``rail_mass`` the mass per metre that moves with the
        rail (with the sleepers' share: m₀). [Pa], [m⁴], [kg/m], [N/m²]
    foundation_damping : array_like, optional
        c per metre of rail, ≥ 0. [N·s/m²]

    Returns
    -------
    complex or ndarray
        K(ω): its real part the stiffness less the inertia, its imaginary part ω times the
        damping. [N/m]

    Notes
    -----
    Undamped above the cut-off √(k/m)/2π the bracket is negative: the principal root of
    k − mω² + i0 is taken, the limit of vanishing damping (a wave carries energy away).

    Examples
    --------
    At rest it is h_TRACK (the case study's 85.4 kN/mm with k = ρ/ℓ):

    >>> from railnb.presets import CASE_STUDY as c
    >>> round(float(point_stiffness(0.0, c.E, c.J, c.m0, c.rho / c.spacing).real) / 1e6, 2)
    85.4
    """
    f = check("frequency", frequency, "Hz", 0.0)
    E, J, m, k = _beam(E, J, rail_mass, foundation_modulus)
    c = check("foundation_damping", foundation_damping, "N s/m^2", 0.0)
    w = 2.0 * np.pi * f
    bracket = (k - m * w * w) + 1j * (w * c + 0.0)
    out = 2.0 * np.sqrt(2.0) * (E * J) ** 0.25 * bracket**0.75
    return out if out.ndim else complex(out)


def apparent_mass(frequency, E, J, rail_mass, foundation_modulus, foundation_damping=0.0):
    r"""The mass the rail seems to have under a harmonic point load: (K(0) − Re K(ω))/ω².

    .. math:: m_a(\omega) = \frac{K(0) - \mathrm{Re}\, K(\omega)}{\omega^2}
              \ \xrightarrow{\ \omega \to 0,\ c = 0\ }\ \frac{3}{4}\, m_{TRACK},
              \qquad m_{TRACK} = 2\sqrt 2\, m \left(\frac{E J}{k}\right)^{1/4}

    (:func:`point_stiffness`): the mass a one-mass model on the spring K(0) = h_TRACK needs
    to have the rail's dynamic stiffness at ω — the mass that moves with the load. m_TRACK
    is the paper's participating mass (Eq. 8, with m = m₀ and k = ρ/ℓ); the ¾ is the
    exponent of (k − mω²)^{3/4} to first order in ω². Undamped it grows to m_TRACK at the
    cut-off √(k/m)/2π, where Re K = 0.

    Parameters
    ----------
    frequency : array_like
        f = ω/2π, > 0. [Hz]
    E, J, rail_mass, foundation_modulus, foundation_damping : array_like
        As in :func:`point_stiffness`. [Pa], [m⁴], [kg/m], [N/m²], [N·s/m²]

    Returns
    -------
    float or ndarray
        m_a. [kg]

    Examples
    --------
    The case study's smeared track (m₀ = 252 kg/m), undamped, at the 15.6 Hz of its 5.35 m
    dip and the 57.5 Hz of the paper's worst dip (1.45 m) at 300 km/h: 0.75 and 0.84 of
    its m_TRACK = 426 kg:

    >>> from railnb.presets import CASE_STUDY as c
    >>> beam = (c.E, c.J, c.m0, c.rho / c.spacing)
    >>> [round(float(apparent_mass(f, *beam)) / c.m_track, 2) for f in (15.6, 57.5)]
    [0.75, 0.84]
    """
    f = check("frequency", frequency, "Hz", 0.0, low_open=True)
    E, J, m, k = _beam(E, J, rail_mass, foundation_modulus)
    c = check("foundation_damping", foundation_damping, "N s/m^2", 0.0)
    w = 2.0 * np.pi * f
    static = 2.0 * np.sqrt(2.0) * (E * J) ** 0.25 * k**0.75  # K(0)
    # K(ω)/K(0) − 1 = (1 + x + iy)^{3/4} − 1 = e^{a + ib} − 1, x = −mω²/k, y = ωc/k, taken without
    # the cancellation at small ω: a = ¾·½·log1p(2x + x² + y²), b = ¾·atan2(y, 1 + x), and
    # Re(e^{a+ib} − 1) = expm1(a)·cos b − 2 sin²(b/2).
    x, y = -m * w * w / k, w * c / k
    with np.errstate(divide="ignore"):  # at the undamped cut-off |1 + z| = 0: a = −∞, Re K = 0
        a = 0.375 * np.log1p(2.0 * x + x * x + y * y)
    b = 0.75 * np.arctan2(y, 1.0 + x)
    return as_output(-static * (np.expm1(a) * np.cos(b) - 2.0 * np.sin(b / 2) ** 2) / (w * w))
