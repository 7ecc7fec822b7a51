"""The wheel on an isolated cosine defect, in the paper's normalised form (Sections 4–5).

Everything here is dimensionless. Along the defect μ = x/λ = t/T₁ runs from 0 to 1;
n = ω_n/ω₁ = T₁/T_n compares the time to cross the defect with the natural period;
y = (m_NSM + m_TRACK)/m_NSM · z/α is the deflection per unit sagitta, scaled by the
mass ratio. With these, Eq. (10) of the paper is

.. math:: y(\\mu, n) = \\frac{1}{2}\\,\\frac{1}{1 - n^2}
          \\left[\\cos 2\\pi\\mu - \\cos 2\\pi n\\mu\\right],

the solution of y'' + (2πn)² y = −2π² cos 2πμ with y(0) = y'(0) = 0 (primes are
d/dμ): a dip of full depth α, (α/2)(1 − cos 2πx/λ), entered at rest.

Resonance
---------
At n = 1 the printed formula is 0/0. Written as a product,

.. math:: y = -\\pi\\mu\\, \\frac{\\sin \\pi\\mu(1+n)}{1+n}\\,
          \\operatorname{sinc} \\mu(1-n),

with sinc x = sin(πx)/(πx), it is exact and smooth through n = 1: no branch, no
cancellation, the same relative accuracy at |n − 1| = 1e-12 as anywhere else.

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   ``shared/paper/``, Eq. (10), (13) and Table 1.
"""

from __future__ import annotations

import cmath
import functools

import numpy as np

from ._validation import as_output, check
from .motion import _forced, _free, _phi1, _roots

__all__ = [
    "response",
    "response_slope",
    "acceleration_factor",
    "peak_response",
    "peak_acceleration_factor",
    "passage",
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

#: Largest frequency ratio n of the grid-based searches (:mod:`railnb.spectrum`), whose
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


def _y(mu, n):
    """Eq. (10) in product form, exact through n = 1 (inputs trusted)."""
    return -np.pi * mu * np.sin(np.pi * mu * (1.0 + n)) / (1.0 + n) * np.sinc(mu * (1.0 - n))


def _dy(mu, n):
    """dy/dμ of Eq. (10), in a form exact through n = 1."""
    return (
        -np.pi
        / (1.0 + n)
        * (
            np.sin(2.0 * np.pi * n * mu)
            + 2.0 * np.pi * mu * np.cos(np.pi * mu * (1.0 + n)) * np.sinc(mu * (n - 1.0))
        )
    )


def _d2y(mu, n, y):
    """d²y/dμ² from the equation of motion itself: y'' = −2π² cos 2πμ − (2πn)² y."""
    return -2.0 * np.pi**2 * np.cos(2.0 * np.pi * mu) - (2.0 * np.pi * n) ** 2 * y


def response(mu, n):
    """Normalised deflection of the wheel on the defect, Eq. (10).

    .. math:: y(\\mu, n) = \\frac{m_{NSM} + m_{TRACK}}{m_{NSM}} \\frac{z}{\\alpha}
              = \\frac{1}{2}\\,\\frac{1}{1 - n^2}
              \\left[\\cos 2\\pi\\mu - \\cos 2\\pi n\\mu\\right]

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
    return as_output(_y(_mu(mu), _n(n)))


def response_slope(mu, n):
    """Slope dy/dμ of Eq. (10), exact through n = 1.

    .. math:: \\frac{dy}{d\\mu} = \\frac{\\pi}{1 - n^2}
              \\left[n \\sin 2\\pi n\\mu - \\sin 2\\pi\\mu\\right]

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
    return as_output(_dy(_mu(mu), _n(n)))


def acceleration_factor(mu, n):
    """The bracket of Eq. (13): the wheel's acceleration per unit ω₁² and sagitta.

    .. math:: f(\\mu, n) = \\frac{1}{2}\\,\\frac{1}{1 - n^2}
              \\left[\\cos 2\\pi\\mu - n^2 \\cos 2\\pi n\\mu\\right]
              = y(\\mu, n) + \\tfrac{1}{2}\\cos 2\\pi n\\mu

    so that (m_NSM + m_TRACK)/m_NSM · z''/α = −ω₁² f, with ω₁ = 2π/T₁ = 2π/(n T_n);
    in units of g, Eq. (13) divides by g.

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
    return as_output(_y(mu, n) + 0.5 * np.cos(2.0 * np.pi * n * mu))


def peak_response(n):
    """The maximum of the signed y(μ, n) over the defect, and where it occurs: Table 1.

    .. math:: \\zeta(n) = \\max_{0 \\le \\mu \\le 1} y(\\mu, n)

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
    Exact to about 1e-12, not read off a grid. Table 1 depends on n alone, so the
    work that does not depend on the query is done once: for n < 10, the location
    μ*(n) of the maximum is tabulated (every 1/512 in n) by the robust search — a
    grid of 16 nodes per oscillation brackets every local maximum and the ends, a
    safeguarded Newton iteration on dy/dμ, with d²y/dμ² from the equation of motion,
    polishes each, the largest wins. A query n then polishes only the maxima of its
    two neighbouring nodes (the winner can switch branch between them) and the ends.
    For n ≥ 10 the maximum lies within 1/(2n) of μ = ½, next to a node k/n of
    cos 2πnμ, so two Newton starts, k = ⌊n/2⌋ and ⌊n/2⌋ + 1, suffice, on the plain
    cos 2πnμ − cos 2πμ (no sinc is needed that far from n = 1). Many n at once (≥ 4096,
    as in a design map) skip the polishing where they can: below n = 100, μ*(n) is
    interpolated (cubic Hermite, with the slope dμ*/dn of each branch) from a table every
    1/512 in n, and y is evaluated there (a true value of y, equal to the polished
    maximum to rounding); the table is built once (~0.25 s) and checked inside each of its intervals
    against the polished maximum, and the n of the intervals where the winner changes
    branch (about one in a thousand) are polished as above. The paper read its Table 1
    off a graph; the exact values differ from the printed ones by less than 0.02
    (``tests/test_defect.py``). The global maximum is 1.4709 at n ≈ 0.668,
    μ ≈ 0.926 (printed: 1.465 at 0.91 λ for n = 2/3).

    Examples
    --------
    >>> peak, mu = peak_response(2.0 / 3.0)
    >>> round(peak, 4), round(mu, 4)
    (1.4708, 0.926)
    """
    n = _n(n)
    peak, where = _y_max(n.ravel())
    # + 0.0 turns the -0.0 of y(0, n) into 0.0.
    return as_output(peak.reshape(n.shape) + 0.0), as_output(where.reshape(n.shape))


def peak_acceleration_factor(n):
    """The largest |f(μ, n)| over the defect: the peak of Eq. (13) per unit ω₁².

    .. math:: |f|_{max}(n) = \\max_{0 \\le \\mu \\le 1}
              \\left|\\frac{1}{2}\\,\\frac{\\cos 2\\pi\\mu - n^2 \\cos 2\\pi n\\mu}{1 - n^2}\\right|

    so that the largest wheel acceleration on the defect is
    α · m_NSM/(m_NSM + m_TRACK) · ω₁² · |f|_max.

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
    Exact, by the same table and Newton polish as :func:`peak_response` (for n ≥ 10,
    +f peaks next to a node k/n near μ = ½, −f next to a half-node (k + ½)/n near
    an end).

    Examples
    --------
    >>> peak, mu = peak_acceleration_factor(2.5)
    >>> round(peak, 4), round(mu, 4)
    (0.6905, 1.0)
    """
    n = _n(n)
    plus, mu_plus = _fast_max(n.ravel(), _f_kernel)
    minus, mu_minus = _fast_max(n.ravel(), _minus_f_kernel)
    use_minus = minus > plus
    return (
        as_output(np.where(use_minus, minus, plus).reshape(n.shape)),
        as_output(np.where(use_minus, mu_minus, mu_plus).reshape(n.shape)),
    )


def _y_kernel(x, n, slopes=True):
    """y, dy/dμ, d²y/dμ²: _y, _dy and _d2y with their common sinc and sines shared."""
    if not slopes:
        return (_y(x, n),)
    half = np.pi * x * (1.0 + n)
    sinc = np.sinc(x * (1.0 - n))  # even: the same for μ(n − 1)
    y = -np.pi * x * np.sin(half) / (1.0 + n) * sinc
    dy = -np.pi / (1.0 + n) * (np.sin(2.0 * np.pi * n * x) + 2.0 * np.pi * x * np.cos(half) * sinc)
    return y, dy, _d2y(x, n, y)


def _f_kernel(x, n, slopes=True):
    phase = 2.0 * np.pi * n * x
    y = _y(x, n)
    f = y + 0.5 * np.cos(phase)
    if not slopes:
        return (f,)
    return (
        f,
        _dy(x, n) - np.pi * n * np.sin(phase),
        _d2y(x, n, y) - 2.0 * (np.pi * n) ** 2 * np.cos(phase),
    )


def _minus_f_kernel(x, n, slopes=True):
    return tuple(-v for v in _f_kernel(x, n, slopes))


_TABLE_STEP = 1.0 / 512.0  # node spacing in n of the μ*(n) table


@functools.lru_cache(maxsize=None)
def _table(kernel):
    """μ*(n) of a kernel at the nodes k/512 of [0, 10 + 1/512], by the robust search (once)."""
    nodes = np.arange(0.0, _N_WINDOWS + 2 * _TABLE_STEP, _TABLE_STEP)
    return nodes, _maximum(nodes, kernel)[1]


def _polish(x, n, half_width, kernel):
    """Newton on the slope from x, kept in [x − w, x + w] ∩ [0, 1]."""
    lo, hi = np.maximum(x - half_width, 0.0), np.minimum(x + half_width, 1.0)
    return _newton(x.copy(), (n,), lo, hi, kernel)


def _newton(x, params, lo, hi, kernel):
    """Safeguarded Newton for a maximum of kernel(·, *params) in [lo, hi], in place on x.

    ``params`` is a tuple of arrays aligned with x (n; or n and ζ for the damped
    spectrum)

    The bracket follows the sign of the slope (positive left of the maximum); a step
    that leaves it is replaced by bisection. Points stop once their step is at the
    rounding level.
    """
    active = np.arange(x.size)
    for _ in range(60):
        xa, la, ha = x[active], lo[active], hi[active]
        _, d, dd = kernel(xa, *(p[active] for p in params))
        rising = d > 0
        la = np.where(rising, xa, la)
        ha = np.where(rising, ha, xa)
        with np.errstate(divide="ignore", invalid="ignore"):
            new = xa + np.where(dd < 0, -d / dd, np.nan)
        new = np.where((new >= la) & (new <= ha), new, 0.5 * (la + ha))
        x[active], lo[active], hi[active] = new, la, ha
        active = active[np.abs(new - xa) > 1e-15 + 1e-13 * np.abs(xa)]
        if not active.size:
            break
    return x


def _y_starts(n):
    """Newton starts for the maximum of y, n >= 10.

    2(n² − 1)·y = cos 2πnμ − cos 2πμ is at least 1 + cos(π/n) at the node k/n nearest ½
    and at most 1 + cos 2πd at |μ − ½| >= d: the maximum lies within 1/(2n) of ½, where
    the slope vanishes within ~1/n³ of a node k/n, k = ⌊n/2⌋ or ⌊n/2⌋ + 1.
    """
    return (np.floor(0.5 * n)[:, None] + np.arange(0.0, 2.0)) / n[:, None]


def _minus_f_starts(n):
    """Newton starts for the maximum of −f, n >= 10: the half-nodes (k + ½)/n within
    1/(2n) of the ends (the same bound as for y, with n² cos 2πnμ leading)."""
    last = np.floor(n - 0.5)[:, None]
    k = np.concatenate([np.zeros_like(last), last - 1.0, last], axis=1)
    return (k + 0.5) / n[:, None]


_LARGE_STARTS = {_y_kernel: _y_starts, _f_kernel: _y_starts, _minus_f_kernel: _minus_f_starts}


def _fast_max(n, kernel):
    """Maximum over μ in [0, 1] of a kernel for a validated 1-D array of n.

    n < 10: the tabulated μ* of the two neighbouring nodes (one start, interpolated,
    when both are on the same branch; both when the winner switches between them);
    n >= 10: the starts of :data:`_LARGE_STARTS`. Each start is polished by Newton;
    the ends μ = 0 and 1 are always candidates.
    """
    if kernel is _y_kernel and not (n < _N_WINDOWS).all():
        # n >= 10 have their own, cheaper iteration (see _large_y_max).
        small = n < _N_WINDOWS
        peak, where = np.empty_like(n), np.empty_like(n)
        peak[~small], where[~small] = _large_y_max(n[~small])
        if small.any():
            peak[small], where[small] = _fast_max(n[small], kernel)
        return peak, where
    small = n < _N_WINDOWS
    nodes, mu_star = _table(kernel)
    ns = n[small]
    j = np.minimum((ns / _TABLE_STEP).astype(np.intp), nodes.size - 2)
    left, right = mu_star[j], mu_star[j + 1]
    same = np.abs(right - left) < 0.01
    weight = (ns - nodes[j]) / _TABLE_STEP
    large_starts = _LARGE_STARTS[kernel](n[~small])
    starts = np.full((n.size, max(2, large_starts.shape[1])), np.nan)
    starts[small, 0] = np.where(same, left + weight * (right - left), left)
    starts[small, 1] = np.where(same, np.nan, right)
    starts[~small, : large_starts.shape[1]] = large_starts
    rows, cols = np.nonzero(np.isfinite(starts) & (starts >= 0.0) & (starts <= 1.0))
    x = _polish(starts[rows, cols], n[rows], 0.25 / (n[rows] + 1.0), kernel)
    # Candidates: the left end, the polished starts, the right end; only real ones evaluated.
    candidates = np.full((n.size, starts.shape[1] + 2), np.nan)
    candidates[:, 0], candidates[:, -1] = 0.0, 1.0
    candidates[rows, cols + 1] = x
    values = np.full(candidates.shape, -np.inf)
    values[:, 0] = kernel(np.zeros_like(n), n, slopes=False)[0]
    values[:, -1] = kernel(np.ones_like(n), n, slopes=False)[0]
    values[rows, cols + 1] = kernel(x, n[rows], slopes=False)[0]
    best = np.argmax(values, axis=1)  # the first, i.e. the left end, on a tie with it
    index = np.arange(n.size)
    return values[index, best], candidates[index, best]


def _large_y_max(n):
    """Maximum of y over the defect for n >= 10 (validated 1-D array), and where.

    There 1 − n² is far from 0 and 2(n² − 1)·y = cos 2πnμ − cos 2πμ needs no sinc: a
    plain Newton iteration on its slope, from the two nodes k/n nearest ½ of
    :func:`_y_starts`, each within 1/n³ of its maximum and a quarter period (1/(4n))
    inside its basin, converges quadratically (four steps at n = 10, two at n = 100).
    The ends are candidates too (y(0) = 0, y(1) ≤ 0 here, so they never win); the
    first start wins a tie.
    """
    x = _y_starts(n)
    w = 2.0 * np.pi * n[:, None]
    v = 2.0 * np.pi
    for _ in range(20):
        step = (v * np.sin(v * x) - w * np.sin(w * x)) / (w * w * np.cos(w * x) - v * v * np.cos(v * x))
        x += step
        if np.abs(step).max() <= 1e-15:
            break
    x = np.clip(x, 0.0, 1.0)
    ends = np.zeros((n.size, 2))
    ends[:, 1] = (np.cos(2.0 * np.pi * n) - 1.0) / (2.0 * (n * n - 1.0))  # y(1, n); y(0, n) = 0
    values = np.concatenate(
        [ends[:, :1], (np.cos(w * x) - np.cos(v * x)) / (2.0 * (n[:, None] ** 2 - 1.0)), ends[:, 1:]], axis=1
    )
    candidates = np.concatenate([np.zeros((n.size, 1)), x, np.ones((n.size, 1))], axis=1)
    best = np.argmax(values, axis=1)  # the first, i.e. the left end, on a tie
    index = np.arange(n.size)
    return values[index, best], candidates[index, best]


# -- many n at once: μ*(n) interpolated -----------------------------------------------------------

#: Arrays of at least this many n (the design map, a benchmark) use the interpolated μ*(n):
#: its table costs ~0.25 s once, what the polishing path spends on ~3·10⁵ n.
_SPLINE_MIN_SIZE = 4096
#: ... for n below this; above, the polishing path (_large_y_max).
_SPLINE_TOP = 100.0
_SPLINE_STEP = 1.0 / 512.0
#: Where each interval of the table is checked, and how closely.
_SPLINE_CHECKS = (0.25, 0.5, 0.75)
_SPLINE_PEAK_TOL, _SPLINE_MU_TOL = 1e-13, 1e-10


@functools.lru_cache(maxsize=None)
def _spline_table():
    """μ*(n) and h·dμ*/dn at the nodes k/512 of [0, 100 + 1/512] (by :func:`_fast_max`),
    and which intervals the cubic Hermite interpolant of μ* may not be used in.

    On a branch (one local maximum winning), μ*(n) is smooth: at an interior maximum
    dμ*/dn = −y_μn / y_μμ (implicit functions; y_μn by a complex step in n, exact to
    rounding), at an end 0. Where the winner changes branch between two nodes, or an
    interior maximum reaches an end, the interpolant is wrong inside the interval; every
    interval is checked at a quarter, half and three quarters of it against the polished
    maximum, and marked bad unless y at the interpolated μ is within 1e-13 of it and μ
    within 1e-10 (about one interval in a thousand is bad; ``tests/test_defect.py``).
    """
    h = _SPLINE_STEP
    nodes = np.arange(0.0, _SPLINE_TOP + 2.0 * h, h)
    peak, mu = _fast_max(nodes, _y_kernel)
    tiny = 1e-30
    y_mu_n = np.imag(_dy(mu, nodes + 1j * tiny)) / tiny
    y_mu_mu = _d2y(mu, nodes, peak)
    interior = (mu > 0.0) & (mu < 1.0) & (y_mu_mu < 0.0)
    slope = np.where(interior, -y_mu_n / np.where(interior, y_mu_mu, -1.0), 0.0) * h
    bad = np.zeros(nodes.size - 1, dtype=bool)
    for fraction in _SPLINE_CHECKS:
        at = nodes[:-1] + fraction * h
        want_peak, want_mu = _fast_max(at, _y_kernel)
        got_mu = _hermite(at, mu, slope)
        bad |= ~((np.abs(_y(got_mu, at) - want_peak) <= _SPLINE_PEAK_TOL)
                 & (np.abs(got_mu - want_mu) <= _SPLINE_MU_TOL))
    for array in (mu, slope, bad):
        array.flags.writeable = False
    return mu, slope, bad


def _hermite(n, mu, slope):
    """The cubic Hermite interpolant of the table (μ* and h·dμ*/dn at k/512), in [0, 1]."""
    s = n / _SPLINE_STEP
    j = s.astype(np.intp)
    t = s - j
    m0, m1, d0, d1 = mu[j], mu[j + 1], slope[j], slope[j + 1]
    rise = m1 - m0
    x = m0 + t * (d0 + t * ((3.0 * rise - 2.0 * d0 - d1) + t * (d0 + d1 - 2.0 * rise)))
    return np.clip(x, 0.0, 1.0, out=x)


def _y_max(n):
    """Maximum of y over the defect for a validated 1-D array of n, and where: many n
    below 100 by the interpolated μ*(n), the rest by :func:`_fast_max`."""
    if n.size < _SPLINE_MIN_SIZE:
        return _fast_max(n, _y_kernel)
    inside = n < _SPLINE_TOP
    if inside.all():
        return _spline_y_max(n)
    peak, where = np.empty_like(n), np.empty_like(n)
    peak[inside], where[inside] = _spline_y_max(n[inside])
    peak[~inside], where[~inside] = _fast_max(n[~inside], _y_kernel)
    return peak, where


def _spline_y_max(n):
    """Maximum of y over the defect for 0 ≤ n < 100 (validated 1-D array), and where: y at
    the interpolated μ*(n) (:func:`_spline_table`), a true value of y; with μ within 1e-10
    of its place, y is within |y''|·1e-20 of the maximum (the slope vanishes there), below
    rounding. The n in a bad interval go to :func:`_fast_max`."""
    mu, slope, bad = _spline_table()
    x = _hermite(n, mu, slope)
    peak = _y(x, n)
    rework = np.flatnonzero(bad[(n / _SPLINE_STEP).astype(np.intp)])
    if rework.size:
        peak[rework], x[rework] = _fast_max(n[rework], _y_kernel)
    return peak, x


#: Above this n the maximum is searched only in windows around μ = 0, ½ and 1.
_N_WINDOWS = 10.0
_PER_OSCILLATION = 16  # grid nodes per period of the fastest term, to bracket every extremum
_CHUNK = 2048


def _maximum(n, kernel):
    """Maximum over μ in [0, 1] of kernel(μ, n)[0] for every n (validated array).

    For n < 10 a grid over the whole defect with 16 nodes per oscillation brackets every
    local maximum. For n ≥ 10 the maxima of y and of ±f lie within 2/n of μ = ½ (y, +f)
    or of the ends (−f): outside those windows 2(n² − 1)·y ≤ 1 + cos(4π/n), while the
    node k/n nearest ½ already reaches 1 + cos(π/n) (likewise for f, with n² in front),
    so three windows of width 2/n, with the same node density, suffice: the cost per n
    no longer grows with n.
    """
    flat = n.ravel()
    peak = np.empty_like(flat)
    where = np.empty_like(flat)
    small = np.flatnonzero(flat < _N_WINDOWS)
    for idx in np.array_split(small, max(1, -(-small.size // _CHUNK))):
        if idx.size:
            points = int(_PER_OSCILLATION * (np.ceil(flat[idx].max()) + 2)) + 1
            grid = np.linspace(0.0, 1.0, points)[None, :]
            peak[idx], where[idx] = _peak_on_grid((flat[idx],), grid, kernel)
    large = np.flatnonzero(flat >= _N_WINDOWS)
    u = np.linspace(0.0, 1.0, 4 * _PER_OSCILLATION + 1)[None, :]
    for idx in np.array_split(large, max(1, -(-large.size // _CHUNK))):
        if idx.size:
            nn = flat[idx]
            w = 2.0 / nn[:, None]
            best, at = None, None
            for grid in (u * w, 0.5 - w + 2.0 * u * w, 1.0 - w + u * w):
                value, mu = _peak_on_grid((nn,), grid, kernel)
                if best is None:
                    best, at = value, mu
                else:
                    better = value > best
                    best, at = np.where(better, value, best), np.where(better, mu, at)
            peak[idx], where[idx] = best, at
    return peak.reshape(n.shape), where.reshape(n.shape)


def _peak_on_grid(params, grid, kernel):
    """Maxima of kernel(μ, *params) for rows of 1-D params, each over its row of ``grid``
    (or one shared row).

    Every discrete local maximum of the grid (ends included) starts a safeguarded
    Newton iteration on the slope, kept inside its bracket of neighbouring nodes; the
    largest polished value of each row wins.
    """
    size = params[0].size
    grid = np.broadcast_to(grid, (size, grid.shape[1]))
    points = grid.shape[1]
    Y = kernel(grid, *(p[:, None] for p in params), slopes=False)[0]
    padded = np.pad(Y, ((0, 0), (1, 1)), constant_values=-np.inf)
    is_max = (padded[:, 1:-1] >= padded[:, :-2]) & (padded[:, 1:-1] > padded[:, 2:])
    rows, cols = np.nonzero(is_max)
    rowparams = tuple(p[rows] for p in params)
    lo = grid[rows, np.maximum(cols - 1, 0)]
    hi = grid[rows, np.minimum(cols + 1, points - 1)]
    x = _newton(grid[rows, cols].copy(), rowparams, lo, hi, kernel)
    value = kernel(x, *rowparams, slopes=False)[0]
    # Never worse than the grid node we started from.
    start_value = Y[rows, cols]
    keep = start_value > value
    value = np.where(keep, start_value, value)
    x = np.where(keep, grid[rows, cols], x)
    best = np.full(size, -np.inf)
    np.maximum.at(best, rows, value)
    winner = value >= best[rows]
    mu_best = np.full(size, np.nan)
    # The first μ among the winners of each row (rows are sorted, cols ascending).
    first = np.flatnonzero(winner)
    r = rows[first]
    _, pick = np.unique(r, return_index=True)
    mu_best[r[pick]] = x[first[pick]]
    return best, mu_best


def passage(mu, n, damping_ratio=0.0):
    """The whole passage: y(μ) on the defect (0 ≤ μ ≤ 1) and the free vibration after it.

    The normalised equation of motion with damping (Eq. 5/7 in the form of Eq. 10),

    .. math:: y'' + 2\\zeta(2\\pi n)\\, y' + (2\\pi n)^2 y =
              \\begin{cases} -2\\pi^2 \\cos 2\\pi\\mu & 0 \\le \\mu \\le 1 \\\\
              0 & \\mu > 1 \\end{cases}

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
        return as_output(_passage_scalar(mu, float(n), float(zeta)))
    on, dy = _forced(np.minimum(mu, 1.0), n, zeta)
    y1, v1 = _forced(1.0, n, zeta)
    off = _free(np.maximum(mu - 1.0, 0.0), n, zeta, y1, v1)
    return as_output(np.where(mu > 1.0, off, on))


def _passage_scalar(mu, n, zeta):
    """passage for one n and ζ: the same divided differences, with the roots' constants
    computed once, each point evaluated only on its side of μ = 1, and the plain
    difference quotient (e^{pμ} − e^{qμ})/(p − q) wherever |p − q| > 0.1 (its rounding
    error is then below 1e-14 of y); expm1 only for near-coincident roots. An evenly
    spaced μ (a plot's ``linspace``) away from resonance goes to :func:`_passage_uniform`."""
    if mu.ndim == 1 and mu.size >= 2 * _BLOCK and zeta < 1.0:
        y = _passage_uniform(mu, n, zeta)
        if y is not None:
            return y
    a = 2j * np.pi
    b, c = _roots(np.float64(n), np.float64(zeta))
    b, c = complex(b), complex(c)
    y = np.empty_like(mu)
    on = mu <= 1.0
    x = mu[on]
    eb = np.exp(b * x)
    ec = np.conj(eb) if zeta < 1.0 else np.exp(c * x)
    y[on] = -2.0 * np.pi**2 * ((_diff(a, b, np.exp(a * x), eb, x) - _diff(b, c, eb, ec, x)) / (a - c)).real
    if not on.all():
        y1, v1 = _forced(1.0, np.float64(n), np.float64(zeta))
        tau = mu[~on] - 1.0
        eb = np.exp(b * tau)
        ec = np.conj(eb) if zeta < 1.0 else np.exp(c * tau)
        h1 = _diff(b, c, eb, ec, tau)
        y[~on] = (y1 * (ec - c * h1) + v1 * h1).real
    return y


_BLOCK = 64  # points per block of the evenly spaced path: e^{s·μ_k} = anchor_j · base_m
#: Largest sum of the modal coefficients |α| + |β| + |γ| of the evenly spaced path: its
#: rounding error is below ~4 ulp of that sum, 1e-13 absolute at this bound (n = 1 with
#: ζ = 0.01 has 52, and 1.3e-14). Nearer resonance (or critical damping) the coefficients
#: grow and the divided differences of the general path are used instead.
_MODAL_LIMIT = 100.0


@functools.lru_cache(maxsize=32)
def _even_grid(start, step, size):
    """What an evenly spaced μ of (start, step, size) shares between calls: the grid itself
    (to check a μ against), μ_0 + BΔj and Δm for its blocks, and how many μ_k are ≤ 1."""
    k = np.arange(size, dtype=float)
    grid = start + step * k
    grid.flags.writeable = False
    blocks = -(-size // _BLOCK)
    args = np.concatenate([step * np.arange(_BLOCK, dtype=float),
                           start + step * (np.arange(blocks) * float(_BLOCK))])
    args.flags.writeable = False
    return grid, args, int(np.searchsorted(grid, 1.0, side="right"))


def _passage_uniform(mu, n, zeta):
    """passage on an evenly spaced, increasing μ for 0 ≤ ζ < 1, or None if μ is not such
    a grid or the case is too near resonance, critical damping or underflow.

    With ζ < 1 the roots are b and c = b̄, and the closed form is a sum of modes:
    y = Re[α e^{aμ} + β e^{bμ}] on the defect (a = 2πi) and y = Re[γ e^{b(μ−1)}] after
    it, with α, β, γ from the same divided differences as the general path. On a grid
    μ_k = μ_0 + kΔ, k = B·j + m, each e^{sμ_k} is the product of e^{s(μ_0 + BΔj)} and
    e^{sΔm}: about 2√N complex exponentials instead of N, then one small matrix
    product per side of μ = 1. Each product is within 3 ulp of e^{sμ_k} (no recurrence,
    no error growth along the grid).
    """
    size = mu.size
    start, stop = float(mu[0]), float(mu[-1])
    step = (stop - start) / (size - 1)
    if not step > 0.0:
        return None
    grid, args, on = _even_grid(start, step, size)
    off_grid = mu - grid
    tol = 8e-16 * max(abs(stop), 1.0)
    if not off_grid @ off_grid <= tol * tol:  # implies |μ_k − grid_k| ≤ tol for every k
        return None  # not evenly spaced (to rounding)
    if (on and mu[on - 1] > 1.0) or (on < size and mu[on] <= 1.0):
        on = int(np.searchsorted(mu, 1.0, side="right"))  # a μ within rounding of 1
    w = 2.0 * np.pi * n
    a = 2j * np.pi
    b = w * complex(-zeta, np.sqrt(1.0 - zeta * zeta))
    c = b.conjugate()
    if abs(a - b) < 1e-3 or abs(b - c) < 1e-3 or w * zeta * max(stop, 1.0) > 600.0:
        return None
    k1 = 1.0 / ((a - b) * (a - c))
    k2 = 1.0 / ((b - c) * (a - c))
    alpha = -2.0 * np.pi**2 * k1
    beta = -2.0 * np.pi**2 * (k2.conjugate() - k1 - k2)
    eb1 = cmath.exp(b)
    y1 = (alpha + beta * eb1).real  # y and y' at μ = 1 (e^{a} = 1)
    v1 = (alpha * a + beta * b * eb1).real
    g = (v1 - y1 * c) / (b - c)
    gamma = (y1 + 2j * g.imag) / eb1  # Re[γ e^{bμ}] = Re[(y1 + 2i Im g) e^{b(μ−1)}]
    if abs(alpha) + abs(beta) + abs(gamma * eb1) > _MODAL_LIMIT:
        return None
    # Column m of the bases, then row j of the anchors: e^{sΔm} and e^{s(μ_0 + BΔj)}, s = a, b;
    # μ_k ≤ 1 for k < on.
    e = np.exp(np.multiply.outer((a, b), args))
    e_base, e_anchor = e[:, :_BLOCK], e[:, _BLOCK:]
    right = np.ascontiguousarray(e_base).view(float).reshape(2, _BLOCK, 2).transpose(0, 2, 1).reshape(4, _BLOCK)
    y = np.empty(size)
    if on:  # Re[α A B + β A' B'] = [Re αA, −Im αA, Re βA', −Im βA'] · [Re B, Im B, Re B', Im B']
        rows = -(-on // _BLOCK)
        modes = np.conj(e_anchor[:, :rows] * np.array([[alpha], [beta]]))
        left = modes.view(float).reshape(2, rows, 2).transpose(1, 0, 2).reshape(rows, 4)
        y[:on] = (left @ right).ravel()[:on]
    if on < size:
        first = on // _BLOCK
        mode = np.conj(gamma * e_anchor[1, first:])
        y[on:] = (mode.view(float).reshape(-1, 2) @ right[2:]).ravel()[on - first * _BLOCK:size - first * _BLOCK]
    return y


def _diff(p, q, ep, eq, x):
    """(e^{px} − e^{qx})/(p − q) given ep = e^{px}, eq = e^{qx}; stable for p ≈ q."""
    if abs(p - q) > 0.1:
        return (ep - eq) / (p - q)
    return x * eq * _phi1((p - q) * x)
