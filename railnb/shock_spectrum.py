r"""The shock response spectrum of the cosine defect: the peaks on it, after it, and overall.

Beyond the paper, which stops at the end of the defect (μ = 1) and at ζ = 0. The
wheel crosses the dip (α/2)(1 − cos 2πμ) in the normalised damped equation of
:func:`railnb.defect.passage`,

.. math:: y'' + 2\zeta (2\pi n)\, y' + (2\pi n)^2 y =
          \begin{cases} -2\pi^2 \cos 2\pi\mu & 0 \le \mu \le 1 \\
          0 & \mu > 1, \end{cases}

and the shock response spectrum collects, for every frequency ratio n = T₁/T_n
(and damping ratio ζ), three numbers of each sign:

* the **primary** peak, the extreme of y while the wheel is on the defect,
  0 ≤ μ ≤ 1 (at ζ = 0 the positive one is the paper's Table 1,
  :func:`railnb.defect.peak_response`);
* the **residual** peak, the extreme of the free vibration after it, μ ≥ 1;
* the **overall** extreme (the "maximax"), the larger of the two.

The residual peak
-----------------
After the defect the wheel rings from y₁ = y(1), v₁ = y'(1). Undamped, the ringing
has the constant amplitude

.. math:: A = \sqrt{y_1^2 + \left(\frac{v_1}{2\pi n}\right)^2},

so the residual peaks are ±A. With 0 < ζ < 1 the free vibration is a damped
sinusoid, and so is its slope, y'(τ) = e^{−ζωτ}(v₁ cos ω_dτ + (a/ω_d) sin ω_dτ) with
ω = 2πn, ω_d = ω√(1 − ζ²), a = −ζωv₁ − ω²y₁ and τ = μ − 1. Its zeros, the extrema of
y, are at ω_dτ = ψ + π/2 + kπ with ψ = atan2(a, v₁ω_d): closed-form times, no
search. Extrema alternate in sign and shrink, so the residual peaks are the first
two extrema (or y₁ itself, when y falls or rises away from it from the start).

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Eq. (10) and Table 1.
.. [2] C. M. Harris, A. G. Piersol, *Harris' Shock and Vibration Handbook*, 5th ed.,
   ch. 8 (primary, residual and maximax shock response spectra).
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from . import _bandpass, _modes, _peaks, defect
from ._validation import as_output, check

__all__ = [
    "Peaks",
    "ShockSpectrum",
    "primary_peaks",
    "residual_peaks",
    "residual_amplitude",
    "shock_spectrum",
    "residual_excess",
    "residual_dominance",
    "residual_versus_table_1",
    "FORCES",
    "force_spectrum",
    "primary_force_peak",
]

_ZETA_HINT = (
    "The shock spectrum is defined here for underdamped motion (0 <= damping_ratio < 1); "
    "for the overdamped passage itself use railnb.defect.passage."
)


class Peaks(NamedTuple):
    """Largest and smallest y of one part of the passage, and where they occur."""

    #: The largest (most positive) y. [-]
    max: object
    #: μ where it occurs. [-]
    mu_max: object
    #: The smallest (most negative) y. [-]
    min: object
    #: μ where it occurs. [-]
    mu_min: object


class ShockSpectrum(NamedTuple):
    """The shock response spectrum at one (n, ζ): primary, residual, overall, both signs."""

    #: Largest y on the defect, 0 ≤ μ ≤ 1. [-]
    primary_max: object
    #: Smallest y on the defect. [-]
    primary_min: object
    #: Largest y after the defect, μ ≥ 1. [-]
    residual_max: object
    #: Smallest y after the defect. [-]
    residual_min: object
    #: Largest y of the whole passage (the maximax). [-]
    overall_max: object
    #: Smallest y of the whole passage. [-]
    overall_min: object


def _inputs(n, damping_ratio):
    n = check("n", n, "-", 0.0, defect.N_MAX, low_open=True)
    zeta = check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True, hint=_ZETA_HINT)
    return np.broadcast_arrays(n, zeta)


# -- the primary peaks: bracket on a grid, polish with Newton --------------------------------


def _damped_state_of(mu, n, zeta):
    """y, y' on the defect, damped: by two modes where that is exact (n ≥ 10, ζ ≤ 0.9, see
    :func:`railnb._modes.forced_modes`), else by the divided differences."""
    mu, n, zeta = np.broadcast_arrays(mu, n, zeta)
    modal = (n >= 10.0) & (zeta <= 0.9)
    if modal.all():
        return _modes.forced_modes(mu, n, zeta)
    if not modal.any():
        return _modes.forced(mu, n, zeta)
    y, dy = np.empty(mu.shape), np.empty(mu.shape)
    y[modal], dy[modal] = _modes.forced_modes(mu[modal], n[modal], zeta[modal])
    rest = ~modal
    y[rest], dy[rest] = _modes.forced(mu[rest], n[rest], zeta[rest])
    return y, dy


# The grid's y, y' kept for the other sign, for another mass ratio (P/F₀ is affine in r), and
# for the other spectrum at the same n and ζ: y's and the forces' searches share their grids.
_damped_state = _peaks.GridMemo(_damped_state_of)


def _on_defect(mu, n, zeta, slopes=True):
    """y, y', y'' on the defect (y'' from the equation of motion), the kernel of the search."""
    y, dy = _damped_state(mu, n, zeta)
    if not slopes:
        return (y,)
    w = 2.0 * np.pi * n
    d2y = -2.0 * np.pi**2 * np.cos(2.0 * np.pi * mu) - 2.0 * zeta * w * dy - w * w * y
    return y, dy, d2y


def _below_defect(mu, n, zeta, slopes=True):
    """−y, −y', −y'': minima of y as maxima."""
    return tuple(-v for v in _on_defect(mu, n, zeta, slopes))


def _primary(n, zeta, sign, kernel=None, extra=()):
    """max of sign·v over [0, 1] of a kernel (default y) for n, ζ (and extra parameters),
    in groups of n of about the same size, each sharing one bracketing grid
    (:func:`railnb._peaks.grouped_search`, the search of :func:`railnb.defect.peak_response`)."""
    if kernel is None:
        kernel = _on_defect if sign > 0 else _below_defect
    flat = tuple(p.ravel() for p in np.broadcast_arrays(n, zeta, *extra))
    best, where = _peaks.grouped_search(flat, np.arange(flat[0].size), kernel)
    shape = np.broadcast(n, zeta, *extra).shape
    return (sign * best).reshape(shape) + 0.0, where.reshape(shape)


def primary_peaks(n, damping_ratio=0.0):
    r"""The extremes of y while the wheel is on the defect (the primary shock spectrum).

    .. math:: y^{+}_{prim}(n, \zeta) = \max_{0 \le \mu \le 1} y(\mu), \qquad
              y^{-}_{prim}(n, \zeta) = \min_{0 \le \mu \le 1} y(\mu)

    with y the damped passage (:func:`railnb.defect.passage`).

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, in (0, 1000]. [-]
    damping_ratio : array_like, optional
        ζ in [0, 1); broadcast against ``n``. [-]

    Returns
    -------
    Peaks
        ``max``, ``mu_max``, ``min``, ``mu_min``, each shaped like the broadcast of
        ``n`` and ``damping_ratio``. [-]

    Notes
    -----
    Exact to about 1e-12, found like :func:`railnb.defect.peak_response`: a grid of 16
    points per oscillation brackets every local extreme (and the ends), a
    safeguarded Newton iteration on y' polishes each. At ζ = 0, ``max`` is Table 1.
    y(0) = 0, so ``max`` ≥ 0 ≥ ``min``.

    Examples
    --------
    >>> p = primary_peaks(2 / 3)
    >>> round(p.max, 4), round(p.mu_max, 4), round(p.min, 4)
    (1.4708, 0.926, -0.6374)
    >>> round(primary_peaks(2 / 3, 0.1).max, 4)
    1.1998
    """
    n, zeta = _inputs(n, damping_ratio)
    top, mu_top = _primary(n, zeta, 1.0)
    low, mu_low = _primary(n, zeta, -1.0)
    return Peaks(as_output(top), as_output(mu_top), as_output(low), as_output(mu_low))


# -- the residual peaks: closed-form extremum times of the free vibration ---------------------


def _residual(n, zeta, start=None):
    """The extremes of the free vibration after the defect from its state (y₁, v₁) at
    μ = 1 (by default the wheel's, from the passage): (max, μ of it, min, μ of it)."""
    y1, v1 = _modes.forced(1.0, n, zeta) if start is None else start
    w = 2.0 * np.pi * n
    wd = w * np.sqrt(1.0 - zeta * zeta)
    a = -zeta * w * v1 - w * w * y1  # y''(1+) + ζω v₁
    theta1 = np.mod(np.arctan2(a, v1 * wd) + 0.5 * np.pi, np.pi)
    tau = np.stack([np.zeros_like(n), theta1 / wd, (theta1 + np.pi) / wd])
    y = np.stack([y1, _modes.free(tau[1], n, zeta, y1, v1), _modes.free(tau[2], n, zeta, y1, v1)])
    i_max = np.argmax(y, axis=0)[None]
    i_min = np.argmin(y, axis=0)[None]

    def pick(arr, i):
        return np.take_along_axis(arr, i, axis=0)[0]

    return pick(y, i_max) + 0.0, 1.0 + pick(tau, i_max), pick(y, i_min) + 0.0, 1.0 + pick(tau, i_min)


def residual_peaks(n, damping_ratio=0.0):
    r"""The extremes of the free vibration after the defect (the residual shock spectrum).

    .. math:: y^{+}_{res}(n, \zeta) = \max_{\mu \ge 1} y(\mu), \qquad
              y^{-}_{res}(n, \zeta) = \min_{\mu \ge 1} y(\mu)

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, in (0, 1000]. [-]
    damping_ratio : array_like, optional
        ζ in [0, 1); broadcast against ``n``. [-]

    Returns
    -------
    Peaks
        ``max``, ``mu_max`` (≥ 1), ``min``, ``mu_min`` (≥ 1). [-]

    Notes
    -----
    Closed form (module docstring): the extrema of a damped sinusoid are at
    ω_d(μ − 1) = ψ + π/2 + kπ; they alternate in sign and decay, so only the first
    two and μ = 1 itself are candidates. At ζ = 0 the peaks are ±A,
    :func:`residual_amplitude`. Where the wheel leaves the defect at rest
    (y₁ = v₁ = 0: n = 2, 3, 4, … undamped) both are 0.

    Examples
    --------
    Undamped at n = 2/3 the ringing after the defect (1.5588) exceeds the paper's
    peak on it (1.4708):

    >>> r = residual_peaks(2 / 3)
    >>> round(r.max, 4), round(r.min, 4)
    (1.5588, -1.5588)
    >>> round(residual_peaks(2 / 3, 0.1).max, 4)
    1.0159
    """
    n, zeta = _inputs(n, damping_ratio)
    return Peaks(*(as_output(v) for v in _residual(n, zeta)))


def residual_amplitude(n):
    r"""Amplitude of the undamped free vibration after the defect.

    .. math:: A(n) = \sqrt{y(1, n)^2 + \left(\frac{y'(1, n)}{2\pi n}\right)^2}

    with y and y' from Eq. (10) at the end of the defect.

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, > 0. [-]

    Returns
    -------
    float or ndarray
        A ≥ 0; the residual peaks at ζ = 0 are ±A. [-]

    Notes
    -----
    A vanishes at n = 2, 3, 4, …: the wheel then leaves the defect exactly at rest
    (the forcing's spectrum has zeros there). At n = 1, A = π/2.

    Examples
    --------
    >>> round(residual_amplitude(1.0), 6) == round(np.pi / 2, 6)
    True
    >>> round(residual_amplitude(2.5), 4)
    0.1905
    """
    n = check("n", n, "-", 0.0, low_open=True)
    return as_output(np.hypot(_modes.undamped(1.0, n), _modes.undamped_slope(1.0, n) / (2.0 * np.pi * n)))


def shock_spectrum(n, damping_ratio=0.0):
    r"""The shock response spectrum of the cosine defect: primary, residual and overall.

    .. math:: y^{\pm}_{all} = \pm\max\left(\pm y^{\pm}_{prim},\; \pm y^{\pm}_{res}\right)

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, in (0, 1000]. [-]
    damping_ratio : array_like, optional
        ζ in [0, 1); broadcast against ``n``. [-]

    Returns
    -------
    ShockSpectrum
        ``primary_max``, ``primary_min``, ``residual_max``, ``residual_min``,
        ``overall_max`` (the maximax), ``overall_min``. [-]

    Examples
    --------
    >>> s = shock_spectrum([0.5, 2 / 3, 2.5])
    >>> np.round(s.overall_max, 4)
    array([1.3333, 1.5588, 0.1905])
    """
    n, zeta = _inputs(n, damping_ratio)
    top, _ = _primary(n, zeta, 1.0)
    low, _ = _primary(n, zeta, -1.0)
    rtop, _, rlow, _ = _residual(n, zeta)
    out = (top, low, rtop, rlow, np.maximum(top, rtop), np.minimum(low, rlow))
    return ShockSpectrum(*(as_output(v) for v in out))


def residual_excess(n, damping_ratio=0.0):
    r"""How far the ringing after the defect exceeds the peak on it.

    .. math:: \Delta y(n, \zeta) = y^{+}_{res} - y^{+}_{prim}

    Parameters
    ----------
    n : array_like
        Frequency ratio, in (0, 1000]. [-]
    damping_ratio : array_like, optional
        ζ in [0, 1). [-]

    Returns
    -------
    float or ndarray
        Δy; positive where the free vibration after the defect goes higher than
        the paper's Table 1 peak (at ζ = 0), negative where it stays below. [-]

    Examples
    --------
    >>> round(residual_excess(1.0), 4)
    0.3672
    """
    n, zeta = _inputs(n, damping_ratio)
    return as_output(_residual(n, zeta)[0] - _primary(n, zeta, 1.0)[0])


def residual_dominance(damping_ratio=0.0, n_max=3.0):
    """The intervals of n where the residual peak exceeds the primary one.

    Parameters
    ----------
    damping_ratio : float, optional
        ζ in [0, 1). [-]
    n_max : float, optional
        Upper end of the search, in (0, 100]. [-]

    Returns
    -------
    list of (float, float)
        Disjoint intervals (n_low, n_high) of (0, n_max] where
        :func:`residual_excess` ≥ 0; ends found by Brent's method to 1e-12, except
        an end at 0 or ``n_max`` itself. [-]

    Notes
    -----
    The sign is bracketed on a grid of 200 points per unit n, so intervals narrower
    than 0.005 could be missed; a first interval that reaches down to the grid's
    first point is reported from 0 (both peaks vanish as n → 0). Equality counts
    as "exceeds": undamped, the two peaks touch at n = 1/2 (both 4/3), which would
    otherwise split the first interval in two. At n = 2, 3, … the undamped
    residual is 0.

    Examples
    --------
    >>> [(round(a, 4), round(b, 4)) for a, b in residual_dominance(0.0, 2.0)]
    [(0.0, 1.6346)]
    """
    zeta = float(check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True))
    n_max = float(check("n_max", n_max, "-", 0.0, 100.0, low_open=True))
    points = int(np.ceil(200 * n_max))
    grid = np.linspace(n_max / points, n_max, points)
    excess = np.asarray(residual_excess(grid, zeta))
    above = excess >= -1e-12

    def f(x):
        return float(residual_excess(x, zeta))

    intervals = []
    start = 0.0 if above[0] else None
    for i in np.flatnonzero(np.diff(above.astype(int))):
        a, b = grid[i], grid[i + 1]
        x = brentq(f, a, b, xtol=1e-13) if f(a) * f(b) < 0 else 0.5 * (a + b)
        if above[i + 1]:
            start = x
        else:
            intervals.append((start, x))
            start = None
    if start is not None:
        intervals.append((start, n_max))
    return intervals


def residual_versus_table_1():
    """The paper's Table 1 beside the exact primary peak and the undamped residual peak.

    Returns
    -------
    dict of str → (str, ndarray)
        Columns ``n`` [-], ``table_1_printed`` [-], ``primary_exact`` [-],
        ``residual`` [-], ``excess_over_exact`` [-] (residual − exact primary),
        ``excess_over_printed`` [-] (residual − printed) and
        ``excess_percent`` [%] (relative to the printed value), in the paper's row
        order; ready for :func:`railnb.export.write_csv`.

    Examples
    --------
    >>> t = residual_versus_table_1()
    >>> np.round(t["excess_percent"][1], 1)
    array([   5.8, -100. ,   23.1,   30.4,   15.4,    6. ,    3.9,   -0.5])
    """
    n = np.array([row[0] for row in defect.TABLE_1])
    printed = np.array([row[1] for row in defect.TABLE_1])
    zeta = np.zeros_like(n)
    primary = _primary(n, zeta, 1.0)[0]
    residual = _residual(n, zeta)[0]
    excess = residual - printed
    return {
        "n": ("-", n),
        "table_1_printed": ("-", printed),
        "primary_exact": ("-", primary),
        "residual": ("-", residual),
        "excess_over_exact": ("-", residual - primary),
        "excess_over_printed": ("-", excess),
        "excess_percent": ("%", 100.0 * excess / printed),
    }


# -- the two forces: the wheel–rail contact force and the force into the track ----------------

#: The forces :func:`force_spectrum` computes: the wheel–rail contact force P and the force
#: into the track F (:mod:`railnb.defect`, "Which deflection, which force").
FORCES = ("contact", "track")


def _force_kernel(mu, n, zeta, r, slopes=True):
    """P/F₀ on the defect, damped (F/F₀ at r = 1), and its first two μ-derivatives."""
    y, dy = _damped_state(mu, n, zeta)
    w = 2.0 * np.pi * n
    kappa = zeta / (np.pi * n)
    c = np.cos(2.0 * np.pi * mu)
    d2y = -2.0 * np.pi**2 * c - 2.0 * zeta * w * dy - w * w * y
    jump = (1.0 - r) / (2.0 * n * n)
    value = r * (y + kappa * dy) - jump * c
    if not slopes:
        return (value,)
    sine = np.sin(2.0 * np.pi * mu)
    d3y = 4.0 * np.pi**3 * sine - 2.0 * zeta * w * d2y - w * w * dy
    return (value, r * (dy + kappa * d2y) + 2.0 * np.pi * jump * sine,
            r * (d2y + kappa * d3y) + 4.0 * np.pi**2 * jump * c)


def _minus_force_kernel(mu, n, zeta, r, slopes=True):
    return tuple(-v for v in _force_kernel(mu, n, zeta, r, slopes))


def _undamped_force_kernel(mu, n, r, slopes=True):
    """P/F₀ on the defect without damping, from the sinc form of Eq. (10)."""
    y = _modes.undamped(mu, n)
    c = np.cos(2.0 * np.pi * mu)
    jump = (1.0 - r) / (2.0 * n * n)
    value = r * y - jump * c
    if not slopes:
        return (value,)
    sine = np.sin(2.0 * np.pi * mu)
    return (value, r * _modes.undamped_slope(mu, n) + 2.0 * np.pi * jump * sine,
            r * _modes.undamped_curvature(mu, n, y) + 4.0 * np.pi**2 * jump * c)


def _minus_undamped_force_kernel(mu, n, r, slopes=True):
    return tuple(-v for v in _undamped_force_kernel(mu, n, r, slopes))


def _force_windows(zeta, n):
    """The margin of the search windows for the damped force (comment in _force_extremes)."""
    beta = 2.0 * np.pi * zeta * n
    return np.minimum(2.0 * beta * np.exp(-0.5 * beta) / (4.0 * np.pi**2) + 0.002, 0.025)


def _primary_force(n, zeta, r, sign):
    """max of sign·P/F₀ on the defect (validated, broadcast arrays)."""
    if not np.any(zeta):
        kernel = _undamped_force_kernel if sign > 0 else _minus_undamped_force_kernel
        return sign * _peaks.maximum(n, kernel, r)[0]
    kernel = _force_kernel if sign > 0 else _minus_force_kernel
    return sign * _peaks.maximum(n, kernel, zeta, r, margin=_force_windows(zeta, n))[0]


def _force_extremes(n, zeta, r):
    """Primary max, min and residual max, min of P/F₀ (validated, broadcast arrays)."""
    # For n >= 10 both searches look only in windows near μ = ½ and the ends (_peaks.maximum):
    # the force's quasi-static part, −cos 2πμ/(2n²) shifted by at most ζ/(πn) in μ, peaks
    # there, and the transient, whose amplitude is no larger, reaches its crests within any
    # window of two of its periods; damped, its decay pulls the largest sum ahead by up to
    # β e^{−β/2}/(4π²) ≤ 0.019 (β = 2πζn), hence twice that as a margin (tests/test_shock_spectrum.py
    # checks the windows against the full grid, damped and undamped).
    top = _primary_force(n, zeta, r, 1.0)
    low = _primary_force(n, zeta, r, -1.0)
    # After the defect η'' = 0 and P = r·F; F/F₀ = y + κy' is itself a free vibration,
    # started from its value and slope at μ = 1 (y'' from the free equation there).
    y1, v1 = _modes.forced(1.0, n, zeta)
    w = 2.0 * np.pi * n
    kappa = zeta / (np.pi * n)
    start = (y1 + kappa * v1, v1 - kappa * (2.0 * zeta * w * v1 + w * w * y1))
    rtop, _, rlow, _ = _residual(n, zeta, start)
    return top + 0.0, low + 0.0, r * rtop + 0.0, r * rlow + 0.0


def _force_inputs(n, damping_ratio, mass_ratio, force):
    n, zeta = _inputs(n, damping_ratio)
    if force not in FORCES:
        raise ValueError(
            f"force must be 'contact' (the wheel–rail contact force) or 'track' (the force into "
            f"the track); got {force!r}."
        )
    r = check("mass_ratio", mass_ratio, "-", 0.0, 1.0, low_open=True)
    r = np.ones_like(n) if force == "track" else r
    return np.broadcast_arrays(n, zeta, r)


def primary_force_peak(n, damping_ratio=0.0, mass_ratio=1.0, force="contact"):
    """The largest increment of a force on the defect, per F₀ (``primary_max`` of
    :func:`force_spectrum`, alone and so in half the time).

    Parameters
    ----------
    n, damping_ratio, mass_ratio, force
        As in :func:`force_spectrum`. [-]

    Returns
    -------
    float or ndarray
        max over 0 ≤ μ ≤ 1 of P/F₀ (or F/F₀). [-]

    Examples
    --------
    >>> round(primary_force_peak(2.5, mass_ratio=1000 / 1426), 4)
    0.1431
    """
    n, zeta, r = _force_inputs(n, damping_ratio, mass_ratio, force)
    return as_output(_primary_force(n, zeta, r, 1.0) + 0.0)


def force_spectrum(n, damping_ratio=0.0, mass_ratio=1.0, force="contact"):
    r"""The shock spectrum of a force: its extremes on the defect, after it, and overall.

    .. math:: \frac{P}{F_0} = \frac{m_{NSM}}{M}\left(y + \frac{\zeta}{\pi n}\, y'\right)
              - \frac{m_{TRACK}}{M}\,\frac{c(\mu)}{2 n^2}, \qquad
              \frac{F}{F_0} = y + \frac{\zeta}{\pi n}\, y'

    in units of F₀ = α·m_NSM·ω_n² (:func:`railnb.defect.contact_force`,
    :func:`railnb.defect.track_force`; M = m_NSM + m_TRACK, c = cos 2πμ on the
    defect, 0 after it).

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, in (0, 1000]. [-]
    damping_ratio : array_like, optional
        ζ in [0, 1). [-]
    mass_ratio : array_like, optional
        m_NSM/(m_NSM + m_TRACK), in (0, 1]; ignored for ``force="track"``. [-]
    force : {"contact", "track"}, optional
        The wheel–rail contact force P (default) or the force into the track F. [-]

    Returns
    -------
    ShockSpectrum
        ``primary_max``, ``primary_min`` (on the defect, 0 ≤ μ ≤ 1), ``residual_max``,
        ``residual_min`` (μ ≥ 1), ``overall_max``, ``overall_min`` (the whole passage,
        the zero force before the dip included), each per F₀, broadcast together. [-]

    Notes
    -----
    The largest force increment on the way over the dip and after it is
    ``overall_max``·F₀; the wheel loses contact where P reaches −(Q + Q_I), i.e. at the
    sagitta (Q + Q_I)/(m_NSM ω_n² |``overall_min``|) (:func:`railnb.design.contact_loss_sagitta`).
    The on-defect extremes are found as :func:`primary_peaks` finds y's (a bracketing grid,
    Newton); undamped, for n ≥ 10, in windows near μ = ½ and the ends, which hold for P
    as for y (:mod:`railnb._peaks`). After the defect the extremes are in closed form, as in
    :func:`residual_peaks`. At ζ = 0 the track force's ``primary_max`` is Table 1.

    Examples
    --------
    The case study (m_NSM/M = 1000/1426) at n = 2.5: the contact force swings less than the
    force into the track, up and down:

    >>> c = force_spectrum(2.5, mass_ratio=1000 / 1426)
    >>> t = force_spectrum(2.5, force="track")
    >>> round(c.overall_max, 4), round(t.overall_max, 4)
    (0.1431, 0.1905)
    >>> round(c.overall_min, 4), round(t.overall_min, 4)
    (-0.1575, -0.1905)
    """
    n, zeta, r = _force_inputs(n, damping_ratio, mass_ratio, force)
    top, low, rtop, rlow = _force_extremes(n, zeta, r)
    out = (top, low, rtop, rlow, np.maximum(np.maximum(top, rtop), 0.0), np.minimum(np.minimum(low, rlow), 0.0))
    return ShockSpectrum(*(as_output(v) for v in out))


# -- the force as EN 14363 measures it: low-passed at 20 Hz ----------------------------------------

__all__ += ["LOWPASS_CUTOFF", "LOWPASS_ORDER", "lowpassed_force_extremes"]

#: EN 14363 / UIC 518 evaluate the vertical wheel force low-passed at 20 Hz (UIC 518's test
#: table as reproduced on https://www.gensys.se/course/UIC518_tests.html, secondary). The
#: filter's type and order are not given there: railnb reads it as a Butterworth low-pass of
#: order :data:`LOWPASS_ORDER` at this cut-off, applied forward and backward (zero phase,
#: −6 dB at the cut-off). [Hz]
LOWPASS_CUTOFF = 20.0
#: The Butterworth order of railnb's reading of EN 14363's low-pass. [-]
LOWPASS_ORDER = 4
_PER_PERIOD = 40  # samples per T_n (or per T₁, where the dip is shorter)


def lowpassed_force_extremes(n, damping_ratio=0.0, mass_ratio=1.0, cutoff_period=LOWPASS_CUTOFF * 0.0257,
                             force="contact"):
    r"""The largest and smallest force of the whole passage low-passed as EN 14363 measures it, per F₀.

    .. math:: \max_t \mathcal{L}\left[\frac{P}{F_0}\right](t), \qquad
              \min_t \mathcal{L}\left[\frac{P}{F_0}\right](t)

    with P/F₀ the passage of :func:`force_spectrum` (zero before the dip, the dip, the ringing
    after it) and 𝓛 the zero-phase Butterworth low-pass of order :data:`LOWPASS_ORDER` at the
    cut-off f_c (railnb's reading of EN 14363's 20 Hz low-pass, :data:`LOWPASS_CUTOFF`).

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, in (0, 1000]. [-]
    damping_ratio : array_like, optional
        ζ in [0, 1). [-]
    mass_ratio : array_like, optional
        m_NSM/(m_NSM + m_TRACK), in (0, 1]; ignored for ``force="track"``. [-]
    cutoff_period : float, optional
        f_c·T_n, the cut-off in units of the natural frequency's period, > 0 (default 20 Hz
        with the case study's T_n = 0.0257 s). [-]
    force : {"contact", "track"}, optional
        The wheel–rail contact force P (default) or the force into the track F. [-]

    Returns
    -------
    (max, min) : tuple of float or ndarray
        The low-passed force's extremes per F₀, broadcast over n, ζ and the mass ratio. [-]

    Notes
    -----
    The passage is sampled at 1/40 of the shorter of T_n and T₁, with samples at the dip's
    ends (where the contact force jumps, the mean of its two sides), from four cut-off periods
    before the dip to four after it, the ends held at rest (the filter's memory has faded by
    then); the extremes are sought up to two cut-off periods after the dip and refined by the
    parabola through their three samples (the maximum within 1e-3 of a sampling sixteen times
    as fine for n ≥ 1, tested). The low-pass can overshoot: where the passage holds a fast
    swing the low-passed maximum exceeds the unfiltered one (by 7.7 % at n ≈ 5, ζ = 0.2,
    m_NSM/M = 0.7, f_c T_n = 0.42, tested), so neither reading bounds the other:
    :func:`railnb.assessment.allowable_sagitta` takes the stricter. The low-passed minimum is
    given for completeness: lift-off is an instant, judged on the unfiltered force.

    Examples
    --------
    The case study's 5.35 m dip at 300 km/h (n = 2.5): the 20 Hz low-pass takes most of the
    swing, the contact force's peak from 0.143 F₀ to 0.067 F₀:

    >>> top, low = lowpassed_force_extremes(2.5, 0.0, 1000 / 1426, 20.0 * 0.02572)
    >>> round(float(force_spectrum(2.5, 0.0, 1000 / 1426).overall_max), 3), round(float(top), 3)
    (0.143, 0.067)
    """
    n, zeta, r = _force_inputs(n, damping_ratio, mass_ratio, force)
    c = float(check("cutoff_period", cutoff_period, "-", 0.0, low_open=True))
    shape = np.broadcast_shapes(n.shape, zeta.shape, r.shape)
    top, low = np.empty(shape), np.empty(shape)
    for index in np.ndindex(shape):
        top[index], low[index] = _lowpassed(float(np.broadcast_to(n, shape)[index]),
                                            float(np.broadcast_to(zeta, shape)[index]),
                                            float(np.broadcast_to(r, shape)[index]), c, force)
    return as_output(top), as_output(low)


@lru_cache(maxsize=4096)
def _lowpassed(n, zeta, r, cutoff_period, force, per_period=_PER_PERIOD):
    """(max, min) of the low-passed passage at one point (kept: a dashboard asks again). The
    grid has samples at the dip's ends, where the contact force jumps; they take the mean of
    the two sides, so that the sampled passage integrates like the continuous one."""
    count = int(np.ceil(per_period * max(1.0, n) - 1e-9))  # steps over the dip
    step = n / count  # ≤ min(1, n)/per_period, in units of T_n
    pad = int(np.ceil(4.0 / cutoff_period / step))
    tau = np.arange(-pad, count + pad + 1) * step
    mu = np.maximum(tau / n, 0.0)
    if force == "contact":
        value = defect.contact_force(mu, n, r, zeta)
    else:
        value = defect.track_force(mu, n, zeta)
    value = np.where(tau >= 0.0, value, 0.0)
    if force == "contact":  # the samples on the jumps take the mean of both sides (second order)
        value[pad] *= 0.5
        after = defect.contact_force(np.nextafter(1.0, 2.0), n, r, zeta)
        value[pad + count] = 0.5 * (value[pad + count] + after)
    smooth = _bandpass.lowpass(value, step, cutoff_period, LOWPASS_ORDER, pad=0.0)
    keep = tau <= n + 2.0 / cutoff_period
    return _refined(smooth[keep], np.argmax), -_refined(-smooth[keep], np.argmax)


def _refined(y, arg):
    i = int(arg(y))
    if 0 < i < y.size - 1:
        a, b, c = y[i - 1], y[i], y[i + 1]
        d = a - 2.0 * b + c
        if d < 0.0:
            return float(b - 0.125 * (a - c) ** 2 / d)
    return float(y[i])
