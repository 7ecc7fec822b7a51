r"""The equation of motion of the wheel under a cosine forcing, Section 3 (Eq. 4–6).

The wheel (non-suspended mass m_NSM, with the participating track mass m_TRACK
moving along, M = m_NSM + m_TRACK) on the track spring h_TRACK with a damper Γ,
driven by a cosine profile of amplitude a, ω = 2πV/λ (Eq. 4 prints a cos ωt, the rail's
height; downward, as railnb counts the profile η and z, it is η = a(1 − cos ωt), so that
−m_NSM η̈ is the right-hand side below):

.. math:: M \ddot z + \Gamma \dot z + h_{TRACK}\, z = -m_{NSM}\, a\, \omega^2 \cos\omega t

(Eq. 5 prints m_NSM on the left; Section 4 adds m_TRACK to it, Eq. 7, and railnb
uses M throughout: the track mass moves with the track deflection z, while only the
wheel follows the profile, so only m_NSM multiplies its curvature — see
:mod:`railnb.defect`, "Which deflection, which force".) Started from rest,
z(0) = ż(0) = 0, the solution is Eq. (6): a transient, damped free oscillation at
ω_n√(1 − ζ²), plus the steady state a·B·cos(ωt − φ), with ω_n = √(h/M) and the damping
ratio ζ = Γ / (2√(h M)).

Erratum: the transient's phase
------------------------------
Eq. (6) prints the transient as A e^{−ζω_n t} sin(ω_n√(1 − ζ²) t − φ), with the steady
state's φ. Starting from rest fixes its amplitude *and its own phase* ψ, which is another
constant: A sin ψ = a B cos φ and A cos ψ = −a B (sin φ/n + ζ cos φ)/√(1 − ζ²), with
n = ω_n/ω as in Section 4 (:func:`transient_constants`). Undamped, ψ = ±π/2 whatever φ is
(0 or π).

Normalised form
---------------
With μ = ωt/2π = t/T₁, n = ω_n/ω and y = (M/m_NSM)·z/(2a) — the scaling of Section 4,
where a cosine dip of depth α is a = α/2 — the equation becomes

.. math:: y'' + 2\zeta (2\pi n)\, y' + (2\pi n)^2 y = -2\pi^2 \cos 2\pi\mu,

and at ζ = 0 its solution from rest is the paper's Eq. (10).

Resonance
---------
The two parts of Eq. (6) grow without bound as ζ → 0 at ω = ω_n, while their sum
stays finite; subtracting them loses every digit. railnb computes the sum directly
(:mod:`railnb._modes`) as a second divided difference of e^{sμ} over the forcing root
2πi and the two roots λ₁,₂ = 2πn(−ζ ± i√(1 − ζ²)) of the characteristic polynomial, with
``expm1`` for the near-coincident pairs. It is exact at n = 1 for any ζ ≥ 0, at ζ = 1 (critical) and
beyond (overdamped).

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Eq. (4)–(7).
"""

from __future__ import annotations

import numpy as np

from . import _modes
from ._validation import as_output, check

__all__ = [
    "damping_ratio",
    "magnification",
    "phase",
    "steady_state",
    "transient",
    "transient_constants",
    "forced_response",
]


# -- public, dimensional -------------------------------------------------------------------------


def damping_ratio(gamma, h, m_nsm, m_track):
    r"""Damping ratio of the wheel on the track.

    .. math:: \zeta = \frac{\Gamma}{2\sqrt{h_{TRACK}(m_{NSM} + m_{TRACK})}}

    Parameters
    ----------
    gamma : array_like
        Viscous damping Γ of the track under the wheel. [N·s/m]
    h : array_like
        Dynamic stiffness h_TRACK. [N/m]
    m_nsm, m_track : array_like
        Non-suspended and participating track mass. [kg]

    Returns
    -------
    float or ndarray
        ζ. [-]

    Examples
    --------
    >>> round(damping_ratio(50e3, 85.396e6, 1000.0, 426.0), 4)
    0.0716
    """
    gamma = check("gamma", gamma, "N s/m", 0.0)
    h = check("h", h, "N/m", 0.0, low_open=True)
    m_nsm = check("m_nsm", m_nsm, "kg", 0.0, low_open=True)
    m_track = check("m_track", m_track, "kg", 0.0)
    return as_output(gamma / (2.0 * np.sqrt(h * (m_nsm + m_track))))


def _frequency_ratio(n):
    return check("n", n, "-", 0.0)


def _zeta(z):
    return check("damping_ratio", z, "-", 0.0)


def magnification(n, damping_ratio, mass_ratio=1.0):
    r"""The steady-state factor B of Eq. (6), signed as the forcing −m a ω² cos ωt makes it.

    .. math:: B = -\frac{m_{NSM}}{M}\,
              \frac{1}{\sqrt{(n^2 - 1)^2 + (2\zeta n)^2}}, \qquad n = \frac{\omega_n}{\omega}

    (the textbook form in the forcing over the natural frequency, ω/ω_n = 1/n).

    Parameters
    ----------
    n : array_like
        Natural over forcing frequency, n = ω_n/ω, ≥ 0: the paper's n = T₁/T_n when the
        cosine is the dip's (ω = ω₁). [-]
    damping_ratio : array_like
        ζ ≥ 0. [-]
    mass_ratio : array_like, optional
        m_NSM / (m_NSM + m_TRACK); 1 gives the factor per unit mass ratio. [-]

    Returns
    -------
    float or ndarray
        B: negative, the steady track deflection a·B·cos(ωt − φ) swings against the
        profile's a·cos ωt below resonance (n > 1) and, lagging by φ → π, with it above;
        −inf at n = 1, ζ = 0. [-]

    Examples
    --------
    >>> round(magnification(2.0, 0.0), 4)
    -0.3333
    >>> round(magnification(1.0, 0.1), 3)
    -5.0
    """
    n, zeta = _frequency_ratio(n), _zeta(damping_ratio)
    m = check("mass_ratio", mass_ratio, "-", 0.0, 1.0)
    with np.errstate(divide="ignore"):
        return as_output(-m / np.hypot(n * n - 1.0, 2.0 * zeta * n))


def phase(n, damping_ratio):
    r"""The phase lag φ of the steady state behind the forcing, Eq. (6).

    .. math:: \varphi = \operatorname{atan2}(2\zeta n,\; n^2 - 1) \in [0, \pi],
              \qquad n = \frac{\omega_n}{\omega}

    Parameters
    ----------
    n : array_like
        n = ω_n/ω, ≥ 0. [-]
    damping_ratio : array_like
        ζ ≥ 0. [-]

    Returns
    -------
    float or ndarray
        φ: 0 for slow forcing (n ≫ 1), π/2 at resonance, π for fast forcing. [rad]

    Examples
    --------
    >>> round(phase(1.0, 0.05), 6) == round(np.pi / 2, 6)
    True
    """
    n, zeta = _frequency_ratio(n), _zeta(damping_ratio)
    return as_output(np.arctan2(2.0 * zeta * n, n * n - 1.0))


def _state(t, speed, wavelength, amplitude, zeta, h, m_nsm, m_track):
    t = check("t", t, "s", 0.0)
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    amplitude = check("amplitude", amplitude, "m", 0.0)
    zeta = _zeta(zeta)
    h = check("h", h, "N/m", 0.0, low_open=True)
    m_nsm = check("m_nsm", m_nsm, "kg", 0.0, low_open=True)
    m_track = check("m_track", m_track, "kg", 0.0)
    M = m_nsm + m_track
    mu = t * speed / wavelength
    n = wavelength / speed * np.sqrt(h / M) / (2.0 * np.pi)
    return mu, n, zeta, 2.0 * amplitude * m_nsm / M


def _require_bounded(n, zeta, part):
    """Refuse exact undamped resonance, where each part of Eq. (6) is unbounded."""
    if np.any((n == 1.0) & (zeta == 0.0)):
        raise ValueError(
            "damping_ratio [-] must be > 0 at resonance (speed = wavelength/T_n): the "
            f"undamped {part} is unbounded there; use forced_response for the total."
        )


def steady_state(t, speed, wavelength, amplitude, damping_ratio, h, m_nsm, m_track):
    """The steady-state part of Eq. (6), a·B·cos(ωt − φ).

    Parameters
    ----------
    t : array_like
        Time, ≥ 0. [s]
    speed : array_like
        Running speed V. [m/s]
    wavelength : array_like
        Wavelength λ of the cosine profile. [m]
    amplitude : array_like
        Amplitude a of the profile, Eq. (4): η = a(1 − cos ωt) downward (a dip of depth α
        repeated has a = α/2). [m]
    damping_ratio : array_like
        ζ ≥ 0 (see :func:`damping_ratio`). [-]
    h : array_like
        Dynamic stiffness h_TRACK. [N/m]
    m_nsm, m_track : array_like
        Non-suspended and participating track mass. [kg]

    Returns
    -------
    float or ndarray
        The steady-state deflection. [m]

    Raises
    ------
    ValueError
        At resonance (ω = ω_n) without damping, where it is unbounded; the total
        :func:`forced_response` stays finite there.

    Examples
    --------
    >>> round(steady_state(0.0, 50.0, 10.0, 0.5e-3, 0.0, 85.396e6, 1000, 426) * 1e3, 5)
    -0.00588
    """
    mu, n, zeta, scale = _state(t, speed, wavelength, amplitude, damping_ratio, h, m_nsm, m_track)
    _require_bounded(n, zeta, "steady state")
    return as_output(scale * _modes.steady(mu, n, zeta))


def transient(t, speed, wavelength, amplitude, damping_ratio, h, m_nsm, m_track):
    """The transient part of Eq. (6): what makes the motion start from rest.

    A · e^{−ζω_n t} · sin(ω_n√(1 − ζ²) t − ψ) with A and ψ set by z(0) = ż(0) = 0
    (:func:`transient_constants`; ψ is not the steady state's φ, as Eq. 6 prints it);
    computed as :func:`forced_response` minus :func:`steady_state`. Parameters as in
    :func:`steady_state`. [s], [m/s], [m], [m], [-], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        The transient deflection. [m]

    Examples
    --------
    At t = 0 it cancels the steady state:

    >>> args = (50.0, 10.0, 0.5e-3, 0.05, 85.396e6, 1000, 426)
    >>> abs(transient(0.0, *args) + steady_state(0.0, *args)) < 1e-18
    True
    """
    mu, n, zeta, scale = _state(t, speed, wavelength, amplitude, damping_ratio, h, m_nsm, m_track)
    _require_bounded(n, zeta, "transient")
    return as_output(scale * (_modes.forced(mu, n, zeta)[0] - _modes.steady(mu, n, zeta)))


def transient_constants(n, damping_ratio, mass_ratio=1.0):
    r"""Amplitude and phase of the transient of Eq. (6), per unit profile amplitude a.

    .. math:: z_{tr} = A\, e^{-\zeta\omega_n t}\,
              \sin\left(\omega_n\sqrt{1-\zeta^2}\, t - \psi\right), \qquad
              A \sin\psi = a B \cos\varphi, \quad
              A \cos\psi = -a B\, \frac{\sin\varphi / n + \zeta\cos\varphi}{\sqrt{1 - \zeta^2}}

    from z_tr(0) = −a B cos φ and ż_tr(0) = −a B ω sin φ (the transient cancels the steady
    state at rest; ω/ω_n = 1/n).

    Parameters
    ----------
    n : array_like
        n = ω_n/ω, ≥ 0 (≠ 1 without damping). [-]
    damping_ratio : array_like
        ζ in [0, 1): an underdamped transient. [-]
    mass_ratio : array_like, optional
        m_NSM/(m_NSM + m_TRACK), as in :func:`magnification`. [-]

    Returns
    -------
    amplitude : float or ndarray
        A/a ≥ 0. [-]
    phase : float or ndarray
        ψ in (−π, π]: the transient's own phase, not the steady state's φ. [rad]

    Examples
    --------
    Undamped, below resonance (φ = 0) the transient is −aB cos ω_n t: ψ = −π/2, and
    with damping ψ moves away from −π/2 while φ leaves 0:

    >>> A, psi = transient_constants(2.0, 0.0)
    >>> round(A, 4), round(psi / np.pi, 4)
    (0.3333, -0.5)
    >>> A, psi = transient_constants(2.0, 0.2)
    >>> round(psi, 4), round(phase(2.0, 0.2), 4)
    (-1.2429, 0.2606)
    """
    n = _frequency_ratio(n)
    zeta = check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True,
                 hint="The transient oscillates only underdamped (damping_ratio < 1).")
    m = check("mass_ratio", mass_ratio, "-", 0.0, 1.0)
    if np.any((n == 1.0) & (zeta == 0.0)):
        raise ValueError("damping_ratio [-] must be > 0 at resonance (n = 1): the undamped "
                         "transient is unbounded there.")
    with np.errstate(divide="ignore", invalid="ignore"):
        B = -m / np.hypot(n * n - 1.0, 2.0 * zeta * n)
        phi = np.arctan2(2.0 * zeta * n, n * n - 1.0)
        sin_part = B * np.cos(phi)
        cos_part = -B * (np.sin(phi) / n + zeta * np.cos(phi)) / np.sqrt(1.0 - zeta * zeta)
    return as_output(np.hypot(sin_part, cos_part)), as_output(np.arctan2(sin_part, cos_part))


def forced_response(t, speed, wavelength, amplitude, damping_ratio, h, m_nsm, m_track):
    """The complete solution of Eq. (5) from rest: transient + steady state, Eq. (6).

    Parameters as in :func:`steady_state`. [s], [m/s], [m], [m], [-], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        z(t). [m]

    Notes
    -----
    Computed directly (module docstring), so it is exact at resonance, where the
    two parts are unbounded, and for any ζ ≥ 0 including critical and overdamped.
    With ζ = 0 and a = α/2 it is the paper's Eq. (9) on the defect.

    Examples
    --------
    Undamped, at resonance, z = −(m/M)·a·πμ·sin 2πμ with μ = t/T₁ (secular growth),
    so −(m/M)·a·π/4 at a quarter period:

    >>> import numpy as np
    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> z = forced_response(Tn / 4, 10.0 / Tn, 10.0, 1e-3, 0.0, 85.396e6, 1000, 426)
    >>> round(z / (-1000 / 1426 * 1e-3 * np.pi / 4), 12)
    1.0
    """
    mu, n, zeta, scale = _state(t, speed, wavelength, amplitude, damping_ratio, h, m_nsm, m_track)
    return as_output(scale * _modes.forced(mu, n, zeta)[0])
