r"""The wheel on an isolated cosine defect, in the paper's normalised form (Sections 4–5).

Everything here is dimensionless. Along the defect μ = x/λ = t/T₁ runs from 0 to 1;
n = ω_n/ω₁ = T₁/T_n compares the time to cross the defect with the natural period;
y = (m_NSM + m_TRACK)/m_NSM · z/α is the deflection per unit sagitta, scaled by the
mass ratio. With these, Eq. (10) of the paper is

.. math:: y(\mu, n) = \frac{1}{2}\,\frac{1}{1 - n^2}
          \left[\cos 2\pi\mu - \cos 2\pi n\mu\right],

the solution of y'' + (2πn)² y = −2π² cos 2πμ with y(0) = y'(0) = 0 (primes are
d/dμ): a dip of full depth α, (α/2)(1 − cos 2πx/λ), entered at rest.

Resonance
---------
At n = 1 the printed formula is 0/0. Written as a product,

.. math:: y = -\pi\mu\, \frac{\sin \pi\mu(1+n)}{1+n}\,
          \operatorname{sinc} \mu(1-n),

with sinc x = sin(πx)/(πx), it is exact and smooth through n = 1: no branch, no
cancellation, the same relative accuracy at |n − 1| = 1e-12 as anywhere else.

Which deflection, which force
-----------------------------
z is the **track deflection** under the wheel (positive: the track pressed further
down); the wheel itself stands on the rail at **z + η**, η the dip of the profile
under it. The participating track mass on the spring h_TRACK (and a damper Γ) and the
unsprung mass obey, with P the dynamic increment of the wheel–rail contact force
(compressive positive),

.. math:: m_{TRACK}\, \ddot z + \Gamma \dot z + h_{TRACK}\, z = P, \qquad
          m_{NSM}\, (\ddot z + \ddot\eta) = -P,

whose sum is the paper's Eq. (5)/(7), M z̈ + Γ ż + h z = −m_NSM η̈ (M = m_NSM + m_TRACK
stands on the left because the track mass moves with z; only the wheel's mass on the
right, because only the wheel follows the profile). Two forces follow, and they differ:

* the **force into the track** (through rail seat, sleepers, ballast),
  F = h_TRACK z + Γ ż — the paper's "dynamic load" h_TRACK z when Γ = 0
  (:func:`track_force`);
* the **wheel–rail contact force** P = F + m_TRACK z̈ = −m_NSM (z̈ + η̈)
  (:func:`contact_force`), which jumps where the profile's curvature η̈ does: at the
  entry and the end of the dip.

In units of F₀ = α·m_NSM·ω_n² = α·h_TRACK·m_NSM/M, with
c(μ) = cos 2πμ on the defect (0 before and after it, where η̈ = 0),

.. math:: \frac{F}{F_0} = y + \frac{\zeta}{\pi n}\, y', \qquad
          \frac{P}{F_0} = \frac{m_{NSM}}{M}\left(y + \frac{\zeta}{\pi n}\, y'\right)
          - \frac{m_{TRACK}}{M}\, \frac{c(\mu)}{2 n^2}.

Undamped, F/F₀ is y itself: Table 1 is the peak of the force into the track.

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Eq. (10), (13) and Table 1.
"""

from __future__ import annotations

import numpy as np

from . import _modes, _peaks
from ._validation import as_output, check

__all__ = [
    "response",
    "response_slope",
    "acceleration_factor",
    "peak_response",
    "peak_acceleration_factor",
    "passage",
    "track_force",
    "contact_force",
    "TABLE_1",
    "N_MAX",
]

#: Table 1 of the paper as printed: n = T₁/T_n and the maximum of y read off a graph.
TABLE_1 = (
    (2.5, 0.18),
    (2.0, 0.335),
    (1.5, 0.65),
    (1.0, 1.205),
    (0.8, 1.415),
    (0.6667, 1.47),
    (0.6, 1.43),
    (0.5, 1.34),
)

#: Largest frequency ratio n of the grid-based searches (:mod:`railnb.shock_spectrum`), whose
#: cost grows with n; beyond it the peak on the defect is below 1e-6 (a quasi-static
#: crossing). :func:`peak_response` and :func:`peak_acceleration_factor` take any n.
N_MAX = 1000.0

_MU_HINT = (
    "Eq. (10) describes the wheel on the defect only (0 <= mu <= 1); "
    "after the defect the wheel vibrates freely."
)


def _mu(mu):
    return check("mu", mu, "-", 0.0, 1.0, hint=_MU_HINT)


def _n(n, high=None):
    return check("n", n, "-", 0.0, high)


def response(mu, n):
    r"""Normalised deflection of the wheel on the defect, Eq. (10).

    .. math:: y(\mu, n) = \frac{m_{NSM} + m_{TRACK}}{m_{NSM}} \frac{z}{\alpha}
              = \frac{1}{2}\,\frac{1}{1 - n^2}
              \left[\cos 2\pi\mu - \cos 2\pi n\mu\right]

    Parameters
    ----------
    mu : array_like
        Position on the defect, μ = x/λ = t/T₁, in [0, 1]. [-]
    n : array_like
        Frequency ratio n = ω_n/ω₁ = T₁/T_n, ≥ 0. [-]

    Returns
    -------
    float or ndarray
        y, broadcast over ``mu`` and ``n``. [-]

    Notes
    -----
    Exact and smooth through resonance n = 1 (see the module docstring); at n = 1,
    y = −(πμ/2)·sin 2πμ. The sign is the paper's. μ > 1 raises ``ValueError``:
    after the defect the forcing stops and Eq. (10) no longer holds.

    Examples
    --------
    The end of the defect for n = 2.5, the case study's 0.1905 (Section 5):

    >>> round(response(1.0, 2.5), 4)
    -0.1905
    >>> abs(response(0.5, 1.0) - response(0.5, 1.0 + 1e-12)) < 1e-11
    True
    """
    return as_output(_modes.undamped(_mu(mu), _n(n)))


def response_slope(mu, n):
    r"""Slope dy/dμ of Eq. (10), exact through n = 1.

    .. math:: \frac{dy}{d\mu} = \frac{\pi}{1 - n^2}
              \left[n \sin 2\pi n\mu - \sin 2\pi\mu\right]

    Parameters
    ----------
    mu : array_like
        Position on the defect, in [0, 1]. [-]
    n : array_like
        Frequency ratio, ≥ 0. [-]

    Returns
    -------
    float or ndarray
        dy/dμ; the velocity is ż = α (m_NSM/(m_NSM + m_TRACK)) · (dy/dμ) / T₁. [-]

    Examples
    --------
    >>> response_slope(0.0, 2.5)
    -0.0
    """
    return as_output(_modes.undamped_slope(_mu(mu), _n(n)))


def acceleration_factor(mu, n):
    r"""The bracket of Eq. (13): the track's acceleration under the wheel per unit ω₁² and sagitta.

    .. math:: f(\mu, n) = \frac{1}{2}\,\frac{1}{1 - n^2}
              \left[\cos 2\pi\mu - n^2 \cos 2\pi n\mu\right]
              = y(\mu, n) + \tfrac{1}{2}\cos 2\pi n\mu

    so that (m_NSM + m_TRACK)/m_NSM · z''/α = −ω₁² f, with ω₁ = 2π/T₁ = 2π/(n T_n);
    in units of g, Eq. (13) divides by g. z is the track deflection under the wheel, so z''
    is the track's acceleration; the wheel's is z'' + η'' (:func:`railnb.dynamics.wheel_acceleration`).

    Parameters
    ----------
    mu : array_like
        Position on the defect, in [0, 1]. [-]
    n : array_like
        Frequency ratio, ≥ 0. [-]

    Returns
    -------
    float or ndarray
        f. [-]

    Notes
    -----
    The second form is the same algebra without the 0/0 at n = 1, so it is exact
    there and at |n − 1| = 1e-12.

    Examples
    --------
    >>> acceleration_factor(0.0, 2.5)
    0.5
    >>> round(acceleration_factor(1.0, 2.5), 4)
    -0.6905
    """
    mu = _mu(mu)
    n = _n(n)
    return as_output(_modes.undamped(mu, n) + 0.5 * np.cos(2.0 * np.pi * n * mu))


def peak_response(n):
    r"""The maximum of the signed y(μ, n) over the defect, and where it occurs: Table 1.

    .. math:: \zeta(n) = \max_{0 \le \mu \le 1} y(\mu, n)

    (the paper calls it ζ; railnb keeps ζ for the damping ratio).

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, ≥ 0 (finite). [-]

    Returns
    -------
    peak : float or ndarray
        max y, shaped like ``n``. [-]
    mu_at_peak : float or ndarray
        The μ in [0, 1] where it occurs (the first one, on an exact tie; where two maxima
        tie to rounding, n a few ulp from an exact tie such as n = 7, either). [-]

    Notes
    -----
    Exact to about 1e-12, not read off a grid: every local maximum is bracketed and
    polished by Newton's method, with the work that does not depend on the query (a
    table of μ*(n)) done once per process; many n at once use an interpolated μ*(n)
    checked against the polished one. The strategy is described in :mod:`railnb._peaks`.
    The paper read its Table 1 off a graph; the exact values differ from the printed
    ones by up to 0.021 (n = 0.6; ``tests/test_defect.py``). The global maximum is
    1.4709 at n ≈ 0.668, μ ≈ 0.926 (printed: 1.465 at 0.91 λ for n = 2/3).

    Examples
    --------
    >>> peak, mu = peak_response(2.0 / 3.0)
    >>> round(peak, 4), round(mu, 4)
    (1.4708, 0.926)
    """
    n = _n(n)
    peak, where = _peaks.y_max(n.ravel())
    # + 0.0 turns the -0.0 of y(0, n) into 0.0.
    return as_output(peak.reshape(n.shape) + 0.0), as_output(where.reshape(n.shape))


def peak_acceleration_factor(n):
    r"""The largest |f(μ, n)| over the defect: the peak of Eq. (13) per unit ω₁².

    .. math:: |f|_{max}(n) = \max_{0 \le \mu \le 1}
              \left|\frac{1}{2}\,\frac{\cos 2\pi\mu - n^2 \cos 2\pi n\mu}{1 - n^2}\right|

    so that the largest acceleration of the track under the wheel (of the track deflection z,
    not of the wheel, z + η) on the defect is α · m_NSM/(m_NSM + m_TRACK) · ω₁² · |f|_max.

    Parameters
    ----------
    n : array_like
        Frequency ratio n = T₁/T_n, ≥ 0 (finite). [-]

    Returns
    -------
    peak : float or ndarray
        |f|_max ≥ ½ (at entry, μ = 0, f = ½ for every n). [-]
    mu_at_peak : float or ndarray
        Where it occurs. [-]

    Notes
    -----
    Exact, by the same search as :func:`peak_response` (:mod:`railnb._peaks`).

    Examples
    --------
    >>> peak, mu = peak_acceleration_factor(2.5)
    >>> round(peak, 4), round(mu, 4)
    (0.6905, 1.0)
    """
    n = _n(n)
    plus, mu_plus = _peaks.fast_max(n.ravel(), _peaks.f_kernel)
    minus, mu_minus = _peaks.fast_max(n.ravel(), _peaks.minus_f_kernel)
    use_minus = minus > plus
    return (
        as_output(np.where(use_minus, minus, plus).reshape(n.shape)),
        as_output(np.where(use_minus, mu_minus, mu_plus).reshape(n.shape)),
    )


def passage(mu, n, damping_ratio=0.0):
    r"""The whole passage: y(μ) on the defect (0 ≤ μ ≤ 1) and the free vibration after it.

    The normalised equation of motion with damping (Eq. 5/7 in the form of Eq. 10),

    .. math:: y'' + 2\zeta(2\pi n)\, y' + (2\pi n)^2 y =
              \begin{cases} -2\pi^2 \cos 2\pi\mu & 0 \le \mu \le 1 \\
              0 & \mu > 1 \end{cases}

    from rest, y(0) = y'(0) = 0. Beyond the paper, which stops at μ = 1 and ζ = 0.

    Parameters
    ----------
    mu : array_like
        Position x/λ = t/T₁ since the wheel entered the defect, ≥ 0. [-]
    n : array_like
        Frequency ratio T₁/T_n, > 0. [-]
    damping_ratio : array_like, optional
        ζ = Γ/(2√(h M)) ≥ 0; ζ ≥ 1 (critical, overdamped) is supported. [-]

    Returns
    -------
    float or ndarray
        y(μ) = (M/m_NSM)·z/α. [-]

    Notes
    -----
    Closed form, exact at resonance and for near-coincident roots (see
    :mod:`railnb.motion`); equal to :func:`response` when ζ = 0 and μ ≤ 1. After the
    defect the wheel rings at ω_n√(1 − ζ²) from its state at μ = 1.

    Examples
    --------
    >>> round(passage(1.0, 2.5), 4) == round(response(1.0, 2.5), 4)
    True
    >>> round(passage(1.5, 2.5, 0.1), 4)
    -0.0099
    """
    mu = check("mu", mu, "-", 0.0)
    n = check("n", n, "-", 0.0, low_open=True)
    zeta = check("damping_ratio", damping_ratio, "-", 0.0)
    if n.ndim == 0 and zeta.ndim == 0:
        return as_output(_modes.passage(mu, float(n), float(zeta)))
    on, _ = _modes.forced(np.minimum(mu, 1.0), n, zeta)
    y1, v1 = _modes.forced(1.0, n, zeta)
    off = _modes.free(np.maximum(mu - 1.0, 0.0), n, zeta, y1, v1)
    return as_output(np.where(mu > 1.0, off, on))




def _passage_inputs(mu, n, damping_ratio):
    return (
        check("mu", mu, "-", 0.0),
        check("n", n, "-", 0.0, low_open=True),
        check("damping_ratio", damping_ratio, "-", 0.0),
    )


def _track_force(mu, n, zeta):
    y, dy = _modes.passage_state(*np.broadcast_arrays(mu, n, zeta))
    return y + zeta / (np.pi * n) * dy


def track_force(mu, n, damping_ratio=0.0):
    r"""The force into the track over the whole passage, per F₀ = α·m_NSM·ω_n².

    .. math:: \frac{F}{F_0} = \frac{h_{TRACK}\, z + \Gamma \dot z}{\alpha\, m_{NSM}\, \omega_n^2}
              = y + \frac{\zeta}{\pi n}\, y'

    (module docstring): the spring and damper force of the track under the wheel, what
    the rail seat passes on to the sleepers and the ballast.

    Parameters
    ----------
    mu : array_like
        Position x/λ = t/T₁ since the wheel entered the defect, ≥ 0. [-]
    n : array_like
        Frequency ratio T₁/T_n, > 0. [-]
    damping_ratio : array_like, optional
        ζ = Γ/(2√(h M)) ≥ 0. [-]

    Returns
    -------
    float or ndarray
        F/F₀; F = h_TRACK·z + Γ·ż. [-]

    Notes
    -----
    Undamped it is y, the paper's Eq. (10) on the defect, so its maximum there is
    Table 1 (:func:`peak_response`); it is continuous at both ends of the dip.

    Examples
    --------
    >>> round(track_force(1.0, 2.5), 4) == round(response(1.0, 2.5), 4)
    True
    >>> round(track_force(0.5, 2.5, 0.1), 4)
    0.0941
    """
    mu, n, zeta = _passage_inputs(mu, n, damping_ratio)
    return as_output(_track_force(mu, n, zeta) + 0.0)


def contact_force(mu, n, mass_ratio, damping_ratio=0.0):
    r"""The wheel–rail contact force increment over the whole passage, per F₀ = α·m_NSM·ω_n².

    .. math:: \frac{P}{F_0} = -\frac{m_{NSM}\,(\ddot z + \ddot\eta)}{\alpha\, m_{NSM}\, \omega_n^2}
              = \frac{m_{NSM}}{M}\left(y + \frac{\zeta}{\pi n}\, y'\right)
              - \frac{m_{TRACK}}{M}\,\frac{c(\mu)}{2 n^2}

    with M = m_NSM + m_TRACK and c = cos 2πμ on the defect, 0 after it
    (module docstring).

    Parameters
    ----------
    mu : array_like
        Position x/λ = t/T₁ since the wheel entered the defect, ≥ 0. [-]
    n : array_like
        Frequency ratio T₁/T_n, > 0. [-]
    mass_ratio : array_like
        m_NSM/(m_NSM + m_TRACK), in (0, 1]; 1 without track mass. [-]
    damping_ratio : array_like, optional
        ζ ≥ 0. [-]

    Returns
    -------
    float or ndarray
        P/F₀, positive when the wheel presses harder on the rail. [-]

    Notes
    -----
    P = F + m_TRACK·z̈: the force into the track plus what accelerates the track mass.
    Where the profile's curvature jumps (entering the dip, μ = 0, and leaving it, μ = 1)
    so does P, by (m_TRACK/M)/(2n²): the wheel's acceleration z̈ + η̈ jumps there, the track's
    does not. Quasi-static (n ≫ 1) P ≈ F ≈ −m_NSM·η̈; for a fast, short dip (n small)
    P dips at the entry by far more than F, and the wheel can lose contact
    (P ≤ −Q, :func:`railnb.shock_spectrum.force_spectrum`). μ = 1 is taken on the defect.

    Examples
    --------
    Entering the dip at the case study's n = 2.5 (m_NSM/M = 1000/1426): P falls by
    (m_TRACK/M)/(2n²) at once, while the force into the track starts from 0:

    >>> r = 1000 / 1426
    >>> round(contact_force(0.0, 2.5, r), 4), track_force(0.0, 2.5)
    (-0.0239, 0.0)
    >>> round(contact_force(1.0, 2.5, r), 4), round(r * response(1.0, 2.5), 4)
    (-0.1575, -0.1336)
    """
    mu, n, zeta = _passage_inputs(mu, n, damping_ratio)
    r = check("mass_ratio", mass_ratio, "-", 0.0, 1.0, low_open=True)
    c = np.where(mu <= 1.0, np.cos(2.0 * np.pi * mu), 0.0)
    return as_output(r * _track_force(mu, n, zeta) - (1.0 - r) * c / (2.0 * n * n))
