"""The wheel on the defect in the units an engineer thinks in (Sections 3–5).

:mod:`railnb.defect` works in the paper's dimensionless μ, n and y. This module
takes a speed V [m/s], a defect wavelength λ [m] and sagitta (depth) α [m], the
track's dynamic stiffness h_TRACK [N/m] and the masses [kg], and returns seconds,
metres, m/s² and newtons, on the defect (0 ≤ t ≤ T₁, undamped, as the paper):

* T₁ = λ/V, the time to cross the defect, and n = T₁/T_n;
* the **track deflection** under the wheel, z(t) = α · m_NSM/(m_NSM + m_TRACK) · y(t/T₁, n),
  Eq. (9), and its acceleration z''(t), Eq. (12b)/(13) (Figure 2 plots z'', the track's);
* the **wheel displacement** z + η and the **wheel acceleration** z'' + η'', η the dip
  (α/2)(1 − cos 2πVt/λ) the wheel follows;
* the **force into the track** F = h_TRACK · z (what the paper calls the dynamic load;
  it passes through the rail seat into sleepers and ballast) and the **wheel–rail contact
  force** P = h_TRACK · z + m_TRACK · z'' = −m_NSM (z'' + η''): the two differ by the force
  that accelerates the participating track mass (:mod:`railnb.defect`, "Which deflection,
  which force").

Which force the paper means
---------------------------
The paper does not write down how it turns z into a load. Its "dynamic increase of the
acting load both on railway track and on the railway vehicle" is read here as the force
in the track spring, h_TRACK · z, the quantity added to the static wheel load
Q = h_TRACK · z_static (the same spring). With Table 1's reading at n = 2.5 it gives
9.6 % of Q for the case study (the paper's conclusion states 9.24 % without the inputs
that would reproduce it). The contact force, the one a wheel-force limit and a
measuring wheelset see, is smaller there (the track mass takes part of the swing) and
jumps at both ends of the dip.

For the whole passage, with damping and the ringing after the defect, see
:func:`railnb.shock_spectrum.force_spectrum` and :mod:`railnb.design`.

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Eq. (9)–(13).
"""

from __future__ import annotations

import numpy as np

from . import _modes, defect, shock_spectrum
from ._validation import as_output, check

__all__ = [
    "forcing_period",
    "frequency_ratio",
    "track_deflection",
    "wheel_displacement",
    "track_acceleration",
    "wheel_acceleration",
    "track_force_increment",
    "contact_force_increment",
    "peak_track_deflection",
    "peak_track_force_increment",
    "peak_contact_force_increment",
]


def _speed_wavelength(speed, wavelength):
    return (
        check("speed", speed, "m/s", 0.0, low_open=True),
        check("wavelength", wavelength, "m", 0.0, low_open=True),
    )


def _track(h, m_nsm, m_track):
    return (
        check("h", h, "N/m", 0.0, low_open=True),
        check("m_nsm", m_nsm, "kg", 0.0, low_open=True),
        check("m_track", m_track, "kg", 0.0),
    )


def forcing_period(speed, wavelength):
    r"""Time for the wheel to cross the defect, T₁ (Section 4).

    .. math:: T_1 = \frac{\lambda}{V}

    (The extracted text prints "ω₁ = λ/V"; it is T₁ = λ/V, and ω₁ = 2π/T₁.)

    Parameters
    ----------
    speed : array_like
        Running speed V. [m/s]
    wavelength : array_like
        Defect wavelength λ. [m]

    Returns
    -------
    float or ndarray
        T₁. [s]

    Examples
    --------
    A 10 m defect at 300 km/h:

    >>> round(forcing_period(300 / 3.6, 10.0), 4)
    0.12
    """
    speed, wavelength = _speed_wavelength(speed, wavelength)
    return as_output(wavelength / speed)


def frequency_ratio(speed, wavelength, natural_period):
    """The paper's frequency ratio n = ω_n/ω₁ = T₁/T_n.

    Parameters
    ----------
    speed : array_like
        Running speed V. [m/s]
    wavelength : array_like
        Defect wavelength λ. [m]
    natural_period : array_like
        Natural period T_n of the wheel on the track
        (:func:`railnb.track.natural_period`). [s]

    Returns
    -------
    float or ndarray
        n. [-]

    Notes
    -----
    n < 1: the wheel crosses the defect faster than one natural period (short
    defect or high speed); n ≈ 2/3 gives the largest deflection on the defect.

    Examples
    --------
    >>> round(frequency_ratio(300 / 3.6, 10.0, 0.0307), 3)
    3.909
    """
    speed, wavelength = _speed_wavelength(speed, wavelength)
    Tn = check("natural_period", natural_period, "s", 0.0, low_open=True)
    return as_output(wavelength / speed / Tn)


def _state(t, speed, wavelength, h, m_nsm, m_track):
    """Validate a time on the defect; return μ, n, the mass ratio and ω₁."""
    speed, wavelength = _speed_wavelength(speed, wavelength)
    h, m_nsm, m_track = _track(h, m_nsm, m_track)
    t = check("t", t, "s", 0.0)
    T1 = wavelength / speed
    mu = t / T1
    if np.any(mu > 1.0 + 1e-12):
        bad = np.broadcast_to(mu > 1.0 + 1e-12, np.broadcast(mu, T1).shape)
        T1b = np.broadcast_to(T1, bad.shape)[bad].flat[0]
        tb = float(np.broadcast_to(t, bad.shape)[bad].flat[0])
        raise ValueError(
            f"t [s] must be a finite number in [0, T1] with T1 = wavelength/speed = "
            f"{T1b:.6g} s; got {tb!r}. Eq. (9) describes the wheel on the defect only."
        )
    mu = np.minimum(mu, 1.0)
    M = m_nsm + m_track
    n = T1 / (2.0 * np.pi * np.sqrt(M / h))
    return mu, n, m_nsm / M, 2.0 * np.pi / T1, h


def track_deflection(t, speed, wavelength, sagitta, h, m_nsm, m_track):
    r"""Supplementary deflection of the track under the wheel on the defect, z(t), Eq. (9).

    .. math:: z(t) = \frac{\alpha}{2}\,\frac{m_{NSM}}{m_{NSM} + m_{TRACK}}\,
              \frac{1}{1 - n^2}\left[\cos\omega_1 t - \cos\omega_n t\right]

    Parameters
    ----------
    t : array_like
        Time since the wheel entered the defect, 0 ≤ t ≤ T₁ = λ/V. [s]
    speed : array_like
        Running speed V. [m/s]
    wavelength : array_like
        Defect wavelength λ. [m]
    sagitta : array_like
        Depth of the defect α, the dip is (α/2)(1 − cos 2πx/λ). [m]
    h : array_like
        Dynamic stiffness h_TRACK. [N/m]
    m_nsm : array_like
        Non-suspended mass. [kg]
    m_track : array_like
        Participating track mass. [kg]

    Returns
    -------
    float or ndarray
        z(t), with the paper's sign: positive when the track is pressed further down
        than under the static load. The wheel is at z + η
        (:func:`wheel_displacement`). [m]

    Notes
    -----
    Exact through resonance (ω₁ = ω_n), see :mod:`railnb.defect`.

    Examples
    --------
    The case study at the end of a 1 mm defect with n = 2.5 (the paper's 0.133 mm):

    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> V = 10.0 / (2.5 * Tn)
    >>> round(track_deflection(10.0 / V, V, 10.0, 1e-3, 85.396e6, 1000, 426) * 1e3, 4)
    -0.1336
    """
    mu, n, ratio, _, _ = _state(t, speed, wavelength, h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    return as_output(alpha * ratio * _modes.undamped(mu, n))


def track_acceleration(t, speed, wavelength, sagitta, h, m_nsm, m_track):
    r"""Acceleration of the track deflection under the wheel, z''(t), Eq. (12b) and (13).

    .. math:: \ddot z(t) = -\alpha\, \frac{m_{NSM}}{m_{NSM} + m_{TRACK}}\,
              \omega_1^2\, \frac{1}{2}\,\frac{1}{1-n^2}
              \left[\cos\omega_1 t - n^2\cos\omega_n t\right]

    Parameters
    ----------
    t, speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [s], [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        z''(t). [m/s²]; divide by :data:`railnb.units.G` for Eq. (13)'s g.

    Notes
    -----
    This is what the paper's Figure 2 plots: the track's acceleration, not the wheel's;
    the wheel accelerates at z'' + η'' (:func:`wheel_acceleration`).

    Examples
    --------
    Entering a 1 mm, 10 m defect at 300 km/h on the case-study track:

    >>> round(track_acceleration(0.0, 300 / 3.6, 10.0, 1e-3, 85.396e6, 1000, 426), 3)
    -0.961
    """
    mu, n, ratio, w1, _ = _state(t, speed, wavelength, h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    factor = _modes.undamped(mu, n) + 0.5 * np.cos(2.0 * np.pi * n * mu)
    return as_output(-alpha * ratio * w1**2 * factor)


def _dip(mu, alpha, w1):
    """η and η'' of the dip (α/2)(1 − cos 2πμ) at μ = t/T₁, ω₁ = 2π/T₁."""
    c = np.cos(2.0 * np.pi * mu)
    return 0.5 * alpha * (1.0 - c), 0.5 * alpha * w1**2 * c


def wheel_displacement(t, speed, wavelength, sagitta, h, m_nsm, m_track):
    r"""Vertical displacement of the wheel on the defect, z(t) + η(t), downward positive.

    .. math:: z + \eta = \alpha\, \frac{m_{NSM}}{M}\, y(\mu, n)
              + \frac{\alpha}{2}\left(1 - \cos 2\pi\mu\right), \qquad \mu = \frac{t}{T_1}

    Parameters
    ----------
    t, speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [s], [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        z + η, from the wheel's static position; the track deflection z plus the dip η
        of the profile under the wheel. [m]

    Examples
    --------
    At the bottom of a 1 mm dip crossed slowly (n = 20) the wheel is 1 mm down, the
    track hardly deflected:

    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> V = 10.0 / (20 * Tn)
    >>> round(wheel_displacement(5.0 / V, V, 10.0, 1e-3, 85.396e6, 1000, 426) * 1e3, 4)
    1.0018
    """
    mu, n, ratio, w1, _ = _state(t, speed, wavelength, h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    eta, _ = _dip(mu, alpha, w1)
    return as_output(alpha * ratio * _modes.undamped(mu, n) + eta)


def wheel_acceleration(t, speed, wavelength, sagitta, h, m_nsm, m_track):
    r"""Vertical acceleration of the wheel on the defect, z''(t) + η''(t).

    .. math:: \ddot z + \ddot\eta = -\frac{P}{m_{NSM}}
              = -\alpha\, \frac{m_{NSM}}{M}\, \omega_1^2\, f(\mu, n)
              + \frac{\alpha}{2}\, \omega_1^2 \cos 2\pi\mu

    Parameters
    ----------
    t, speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [s], [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        The wheel's acceleration, downward positive. [m/s²]

    Notes
    -----
    What an axle-box accelerometer measures. It jumps at the entry of the dip (the dip's
    curvature does), where the track's acceleration (:func:`track_acceleration`) does not.

    Examples
    --------
    Entering a 1 mm, 10 m defect at 300 km/h: the wheel starts to fall into the dip while
    the track's deflection is pulled up:

    >>> round(wheel_acceleration(0.0, 300 / 3.6, 10.0, 1e-3, 85.396e6, 1000, 426), 3)
    0.41
    """
    mu, n, ratio, w1, _ = _state(t, speed, wavelength, h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    _, eta2 = _dip(mu, alpha, w1)
    factor = _modes.undamped(mu, n) + 0.5 * np.cos(2.0 * np.pi * n * mu)
    return as_output(-alpha * ratio * w1**2 * factor + eta2)


def track_force_increment(t, speed, wavelength, sagitta, h, m_nsm, m_track):
    """Dynamic increment of the force into the track on the defect, F(t) = h_TRACK·z(t).

    Parameters
    ----------
    t, speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [s], [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        F(t), the spring force of the track under the wheel beyond the static one,
        positive when the track is pressed further down. [N]

    Notes
    -----
    The paper's dynamic load (module docstring). Since h·m_NSM/(m_NSM + m_TRACK) =
    m_NSM ω_n², F = α m_NSM ω_n² y. The wheel–rail contact force differs:
    :func:`contact_force_increment`.

    Examples
    --------
    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> V = 10.0 / (2.5 * Tn)
    >>> round(track_force_increment(10.0 / V, V, 10.0, 1e-3, 85.396e6, 1000, 426))
    -11407
    """
    mu, n, ratio, _, h = _state(t, speed, wavelength, h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    return as_output(h * alpha * ratio * _modes.undamped(mu, n))


def contact_force_increment(t, speed, wavelength, sagitta, h, m_nsm, m_track):
    r"""Dynamic increment of the wheel–rail contact force on the defect, P(t).

    .. math:: P = h_{TRACK}\, z + m_{TRACK}\, \ddot z = -m_{NSM}\,(\ddot z + \ddot\eta)
              = \alpha\, m_{NSM}\, \omega_n^2 \left[\frac{m_{NSM}}{M}\, y - \frac{m_{TRACK}}{M}\,
              \frac{\cos 2\pi\mu}{2 n^2}\right]

    Parameters
    ----------
    t, speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [s], [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        P(t), positive when the wheel presses harder on the rail. [N]

    Notes
    -----
    The force into the track (:func:`track_force_increment`) plus what accelerates the
    participating track mass; the quantity peers' models (and wheel-force limits) report.
    At t = 0 it jumps to −(m_TRACK/M)·α m_NSM ω₁²/2 (the curvature of the dip starts at once).

    Examples
    --------
    At the end of the dip at the paper's n = 2.5: −9.4 kN of contact force against
    −11.4 kN of force into the track:

    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> V = 10.0 / (2.5 * Tn)
    >>> round(contact_force_increment(10.0 / V, V, 10.0, 1e-3, 85.396e6, 1000, 426))
    -9430
    """
    mu, n, ratio, _, h = _state(t, speed, wavelength, h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    scale = h * alpha * ratio  # α m_NSM ω_n²
    force = ratio * _modes.undamped(mu, n) - (1.0 - ratio) * np.cos(2.0 * np.pi * mu) / (2.0 * n * n)
    return as_output(scale * force)


def _peak(speed, wavelength, sagitta, h, m_nsm, m_track):
    speed, wavelength = _speed_wavelength(speed, wavelength)
    h, m_nsm, m_track = _track(h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    M = m_nsm + m_track
    n = wavelength / speed / (2.0 * np.pi * np.sqrt(M / h))
    peak, mu = defect.peak_response(n)
    return alpha * m_nsm / M * np.asarray(peak), np.asarray(mu), h


def peak_track_deflection(speed, wavelength, sagitta, h, m_nsm, m_track):
    r"""Largest supplementary track deflection on the defect, z_max (Eq. 11 and Table 1).

    .. math:: z_{max} = \alpha\, \frac{m_{NSM}}{m_{NSM} + m_{TRACK}}\,
              \max_{0\le\mu\le 1} y(\mu, n)

    Parameters
    ----------
    speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        z_max (signed maximum; 0 when the wheel never goes below its entry
        level on the defect). [m]

    Examples
    --------
    Eq. (11): at the worst n ≈ 2/3 a 1 mm defect adds about 1.03 mm on the
    case-study track:

    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> round(peak_track_deflection(10.0 / (Tn * 2 / 3), 10.0, 1e-3, 85.396e6, 1000, 426) * 1e3, 3)
    1.031
    """
    z, _, _ = _peak(speed, wavelength, sagitta, h, m_nsm, m_track)
    return as_output(z)


def peak_track_force_increment(speed, wavelength, sagitta, h, m_nsm, m_track):
    """Largest increment of the force into the track on the defect, F_max = h_TRACK · z_max.

    Parameters
    ----------
    speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        ΔQ_max. [N]

    Examples
    --------
    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> round(peak_track_force_increment(10.0 / (2.5 * Tn), 10.0, 1e-3, 85.396e6, 1000, 426))
    10457
    """
    z, _, h = _peak(speed, wavelength, sagitta, h, m_nsm, m_track)
    return as_output(h * z)


def peak_contact_force_increment(speed, wavelength, sagitta, h, m_nsm, m_track):
    r"""Largest increment of the wheel–rail contact force on the defect, P_max.

    .. math:: P_{max} = \alpha\, m_{NSM}\, \omega_n^2 \max_{0 \le \mu \le 1}
              \left[\frac{m_{NSM}}{M}\, y(\mu, n) - \frac{m_{TRACK}}{M}\,\frac{\cos 2\pi\mu}{2 n^2}\right]

    Parameters
    ----------
    speed, wavelength, sagitta, h, m_nsm, m_track : array_like
        As in :func:`track_deflection`. [m/s], [m], [m], [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        P_max on the defect, undamped (the paper's scope; for the whole passage, damped,
        :func:`railnb.shock_spectrum.force_spectrum`). [N]

    Examples
    --------
    The paper's n = 2.5 on the case-study track, 1 mm: 10.5 kN into the track, but
    8.6 kN between wheel and rail:

    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> round(peak_contact_force_increment(10.0 / (2.5 * Tn), 10.0, 1e-3, 85.396e6, 1000, 426))
    8567
    """
    speed, wavelength = _speed_wavelength(speed, wavelength)
    h, m_nsm, m_track = _track(h, m_nsm, m_track)
    alpha = check("sagitta", sagitta, "m", 0.0)
    M = m_nsm + m_track
    n = wavelength / speed / (2.0 * np.pi * np.sqrt(M / h))
    r = m_nsm / M
    peak = shock_spectrum.primary_force_peak(np.minimum(n, defect.N_MAX), 0.0, r)
    return as_output(alpha * h * r * np.asarray(peak))
