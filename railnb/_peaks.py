"""Maxima over the defect of the normalised response (internal): Table 1 and Eq. (13).

:func:`railnb.defect.peak_response` (the paper's Table 1, max of y over 0 ≤ μ ≤ 1) and
:func:`railnb.defect.peak_acceleration_factor` (max of |f|, Eq. 13) are computed here, and
the damped primary peaks of :mod:`railnb.shock_spectrum` use the same search. A *kernel*
gives a function of μ to maximise with its first two μ-derivatives, (v, v', v''); the
slopes of y come from the closed forms of :mod:`railnb._modes` and the curvature from the
equation of motion itself.

The strategy, from robust to fast:

1. **Robust search** (:func:`maximum`, :func:`search`). For n < 10 a grid over the
   defect with 16 nodes per oscillation brackets every local maximum and the ends; each
   discrete maximum starts a safeguarded Newton iteration on v' (:func:`newton`: a step
   leaving the bracket is replaced by bisection), and the largest polished value wins.
   For n ≥ 10 the maxima of y and +f lie within 2/n of μ = ½ and those of −f within 2/n of
   the ends (outside, 2(n² − 1)·y ≤ 1 + cos(4π/n), while the node k/n nearest ½ already
   reaches 1 + cos(π/n)), so three windows of that width suffice.
2. **Tabulated starts** (:func:`fast_max`). Table 1 depends on n alone, so the location
   μ*(n) is tabulated once per kernel, every 1/512 in n on [0, 10], by the robust search
   (:func:`table`). A query polishes only the maxima of its two neighbouring nodes (the
   winner can switch branch between them) and the ends. For n ≥ 10, starts next to the
   nodes k/n of cos 2πnμ (:func:`y_starts`, :func:`minus_f_starts`); y itself has a
   cheaper plain Newton on cos 2πnμ − cos 2πμ there (:func:`large_y_max`).
3. **Interpolated maxima** for many n at once (≥ 4096, below n = 100; :func:`y_max`):
   μ*(n) is interpolated, cubic Hermite with each branch's slope dμ*/dn = −y_μn/y_μμ, from
   a table every 1/512 in n (:func:`spline_table`, built once, ~0.25 s, and checked inside
   every interval against the polished maximum); y is evaluated there, a true value of y,
   equal to the maximum to rounding. The intervals where the winner changes branch (about
   one in a thousand) go to step 2.

Everything is exact to about 1e-12 in the peak (``tests/test_defect.py`` checks each step
against the robust search). Inputs are trusted: :mod:`railnb.defect` validates them.
"""

from __future__ import annotations

import functools
import threading
from collections import OrderedDict

import numpy as np

from ._modes import undamped, undamped_curvature, undamped_slope

def y_kernel(x, n, slopes=True):
    """y, dy/dμ, d²y/dμ²: undamped, undamped_slope and undamped_curvature with their common sinc and sines shared."""
    if not slopes:
        return (undamped(x, n),)
    half = np.pi * x * (1.0 + n)
    sinc = np.sinc(x * (1.0 - n))  # even: the same for μ(n − 1)
    y = -np.pi * x * np.sin(half) / (1.0 + n) * sinc
    dy = -np.pi / (1.0 + n) * (np.sin(2.0 * np.pi * n * x) + 2.0 * np.pi * x * np.cos(half) * sinc)
    return y, dy, undamped_curvature(x, n, y)


def f_kernel(x, n, slopes=True):
    phase = 2.0 * np.pi * n * x
    y = undamped(x, n)
    f = y + 0.5 * np.cos(phase)
    if not slopes:
        return (f,)
    return (
        f,
        undamped_slope(x, n) - np.pi * n * np.sin(phase),
        undamped_curvature(x, n, y) - 2.0 * (np.pi * n) ** 2 * np.cos(phase),
    )


def minus_f_kernel(x, n, slopes=True):
    return tuple(-v for v in f_kernel(x, n, slopes))


TABLE_STEP = 1.0 / 512.0  # node spacing in n of the μ*(n) table


@functools.lru_cache(maxsize=None)
def table(kernel):
    """μ*(n) of a kernel at the nodes k/512 of [0, 10 + 1/512], by the robust search (once)."""
    nodes = np.arange(0.0, N_WINDOWS + 2 * TABLE_STEP, TABLE_STEP)
    return nodes, maximum(nodes, kernel)[1]


def polish(x, n, half_width, kernel):
    """Newton on the slope from x, kept in [x − w, x + w] ∩ [0, 1]."""
    lo, hi = np.maximum(x - half_width, 0.0), np.minimum(x + half_width, 1.0)
    return newton(x.copy(), (n,), lo, hi, kernel)


def newton(x, params, lo, hi, kernel):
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


def y_starts(n):
    """Newton starts for the maximum of y, n >= 10.

    2(n² − 1)·y = cos 2πnμ − cos 2πμ is at least 1 + cos(π/n) at the node k/n nearest ½
    and at most 1 + cos 2πd at |μ − ½| >= d: the maximum lies within 1/(2n) of ½, where
    the slope vanishes within ~1/n³ of a node k/n, k = ⌊n/2⌋ or ⌊n/2⌋ + 1.
    """
    return (np.floor(0.5 * n)[:, None] + np.arange(0.0, 2.0)) / n[:, None]


def minus_f_starts(n):
    """Newton starts for the maximum of −f, n >= 10: the half-nodes (k + ½)/n within
    1/(2n) of the ends (the same bound as for y, with n² cos 2πnμ leading)."""
    last = np.floor(n - 0.5)[:, None]
    k = np.concatenate([np.zeros_like(last), last - 1.0, last], axis=1)
    return (k + 0.5) / n[:, None]


LARGE_STARTS = {y_kernel: y_starts, f_kernel: y_starts, minus_f_kernel: minus_f_starts}


def fast_max(n, kernel):
    """Maximum over μ in [0, 1] of a kernel for a validated 1-D array of n.

    n < 10: the tabulated μ* of the two neighbouring nodes (one start, interpolated,
    when both are on the same branch; both when the winner switches between them);
    n >= 10: the starts of :data:`LARGE_STARTS`. Each start is polished by Newton;
    the ends μ = 0 and 1 are always candidates.
    """
    if kernel is y_kernel and not (n < N_WINDOWS).all():
        # n >= 10 have their own, cheaper iteration (see large_y_max).
        small = n < N_WINDOWS
        peak, where = np.empty_like(n), np.empty_like(n)
        peak[~small], where[~small] = large_y_max(n[~small])
        if small.any():
            peak[small], where[small] = fast_max(n[small], kernel)
        return peak, where
    small = n < N_WINDOWS
    nodes, mu_star = table(kernel)
    ns = n[small]
    j = np.minimum((ns / TABLE_STEP).astype(np.intp), nodes.size - 2)
    left, right = mu_star[j], mu_star[j + 1]
    same = np.abs(right - left) < 0.01
    weight = (ns - nodes[j]) / TABLE_STEP
    large_starts = LARGE_STARTS[kernel](n[~small])
    starts = np.full((n.size, max(2, large_starts.shape[1])), np.nan)
    starts[small, 0] = np.where(same, left + weight * (right - left), left)
    starts[small, 1] = np.where(same, np.nan, right)
    starts[~small, : large_starts.shape[1]] = large_starts
    rows, cols = np.nonzero(np.isfinite(starts) & (starts >= 0.0) & (starts <= 1.0))
    x = polish(starts[rows, cols], n[rows], 0.25 / (n[rows] + 1.0), kernel)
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


def large_y_max(n):
    """Maximum of y over the defect for n >= 10 (validated 1-D array), and where.

    There 1 − n² is far from 0 and 2(n² − 1)·y = cos 2πnμ − cos 2πμ needs no sinc: a
    plain Newton iteration on its slope, from the two nodes k/n nearest ½ of
    :func:`y_starts`, each within 1/n³ of its maximum and a quarter period (1/(4n))
    inside its basin, converges quadratically (four steps at n = 10, two at n = 100).
    The ends are candidates too (y(0) = 0, y(1) ≤ 0 here, so they never win); the
    first start wins a tie.
    """
    x = y_starts(n)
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

#: Arrays of at least this many n (the design map, a benchmark) use the interpolated μ*(n): its
#: table is built once per process, which only arrays this large repay (what it costs:
#: benchmarks/results/latest.md, ``peak_response``, "its table of μ*(n)").
SPLINE_MIN_SIZE = 4096
#: ... for n below this; above, the polishing path (large_y_max).
SPLINE_TOP = 100.0
SPLINE_STEP = 1.0 / 512.0
#: Where each interval of the table is checked, and how closely.
SPLINE_CHECKS = (0.25, 0.5, 0.75)
SPLINE_PEAK_TOL, SPLINE_MU_TOL = 1e-13, 1e-10


@functools.lru_cache(maxsize=None)
def spline_table():
    """μ*(n) and h·dμ*/dn at the nodes k/512 of [0, 100 + 1/512] (by :func:`fast_max`),
    and which intervals the cubic Hermite interpolant of μ* may not be used in.

    On a branch (one local maximum winning), μ*(n) is smooth: at an interior maximum
    dμ*/dn = −y_μn / y_μμ (implicit functions; y_μn by a complex step in n, exact to
    rounding), at an end 0. Where the winner changes branch between two nodes, or an
    interior maximum reaches an end, the interpolant is wrong inside the interval; every
    interval is checked at a quarter, half and three quarters of it against the polished
    maximum, and marked bad unless y at the interpolated μ is within 1e-13 of it and μ
    within 1e-10 (about one interval in a thousand is bad; ``tests/test_defect.py``).
    """
    h = SPLINE_STEP
    nodes = np.arange(0.0, SPLINE_TOP + 2.0 * h, h)
    peak, mu = fast_max(nodes, y_kernel)
    tiny = 1e-30
    y_mu_n = np.imag(undamped_slope(mu, nodes + 1j * tiny)) / tiny
    y_mu_mu = undamped_curvature(mu, nodes, peak)
    interior = (mu > 0.0) & (mu < 1.0) & (y_mu_mu < 0.0)
    slope = np.where(interior, -y_mu_n / np.where(interior, y_mu_mu, -1.0), 0.0) * h
    bad = np.zeros(nodes.size - 1, dtype=bool)
    for fraction in SPLINE_CHECKS:
        at = nodes[:-1] + fraction * h
        want_peak, want_mu = fast_max(at, y_kernel)
        got_mu = hermite(at, mu, slope)
        bad |= ~((np.abs(undamped(got_mu, at) - want_peak) <= SPLINE_PEAK_TOL)
                 & (np.abs(got_mu - want_mu) <= SPLINE_MU_TOL))
    for array in (mu, slope, bad):
        array.flags.writeable = False
    return mu, slope, bad


def hermite(n, mu, slope):
    """The cubic Hermite interpolant of the table (μ* and h·dμ*/dn at k/512), in [0, 1]."""
    s = n / SPLINE_STEP
    j = s.astype(np.intp)
    t = s - j
    m0, m1, d0, d1 = mu[j], mu[j + 1], slope[j], slope[j + 1]
    rise = m1 - m0
    x = m0 + t * (d0 + t * ((3.0 * rise - 2.0 * d0 - d1) + t * (d0 + d1 - 2.0 * rise)))
    return np.clip(x, 0.0, 1.0, out=x)


def y_max(n):
    """Maximum of y over the defect for a validated 1-D array of n, and where: many n
    below 100 by the interpolated μ*(n), the rest by :func:`fast_max`."""
    if n.size < SPLINE_MIN_SIZE:
        return fast_max(n, y_kernel)
    inside = n < SPLINE_TOP
    if inside.all():
        return spline_y_max(n)
    peak, where = np.empty_like(n), np.empty_like(n)
    peak[inside], where[inside] = spline_y_max(n[inside])
    peak[~inside], where[~inside] = fast_max(n[~inside], y_kernel)
    return peak, where


def spline_y_max(n):
    """Maximum of y over the defect for 0 ≤ n < 100 (validated 1-D array), and where: y at
    the interpolated μ*(n) (:func:`spline_table`), a true value of y; with μ within 1e-10
    of its place, y is within |y''|·1e-20 of the maximum (the slope vanishes there), below
    rounding. The n in a bad interval go to :func:`fast_max`."""
    mu, slope, bad = spline_table()
    x = hermite(n, mu, slope)
    peak = undamped(x, n)
    rework = np.flatnonzero(bad[(n / SPLINE_STEP).astype(np.intp)])
    if rework.size:
        peak[rework], x[rework] = fast_max(n[rework], y_kernel)
    return peak, x


#: Above this n the maximum is searched only in windows around μ = 0, ½ and 1.
N_WINDOWS = 10.0
PER_OSCILLATION = 16  # grid nodes per period of the fastest term, to bracket every extremum
CHUNK = 2048  # n searched at once, at most
MAX_NODES = 1 << 21  # grid nodes (rows of n × nodes of μ) evaluated at once, at most


def grid_points(n_top):
    """Nodes of a grid over the defect that brackets every extremum for n up to ``n_top``:
    :data:`PER_OSCILLATION` per period of the fastest term, over ⌈n_top⌉ + 2 periods."""
    return int(PER_OSCILLATION * (np.ceil(n_top) + 2)) + 1


def grouped_search(params, rows, kernel):
    """(max, μ at the max) over [0, 1] of kernel(μ, *params) for the ``rows`` of the 1-D
    ``params`` (n first): one bracketing grid per group of similar n (:func:`similar_n`,
    :func:`grid_points` of the group's largest n), evaluated in chunks of at most
    :data:`CHUNK` n and :data:`MAX_NODES` nodes, and the candidates of all of them polished
    together (:func:`search`)."""
    n = params[0][rows]
    if not rows.size:
        return np.empty(0), np.empty(0)
    pieces = []
    for group in similar_n(n):
        size = max(1, min(CHUNK, MAX_NODES // grid_points(n[group[-1]])))
        for part in np.array_split(group, -(-group.size // size)):
            pieces.append((rows[part], np.linspace(0.0, 1.0, grid_points(n[part].max()))[None, :]))
    peak, where = search(params, pieces, kernel)
    return peak[rows], where[rows]


class GridMemo:
    """``func(mu, n, zeta)`` remembered for the last few bracketing grids, by the content of
    its inputs.

    A search evaluates its kernel once on a whole grid (rows of n × nodes of μ) and then at a
    few points for Newton; the grid is the cost. The same grid comes back when the same n and ζ
    are searched again for the other sign (a spectrum's maximum and minimum), or with another
    parameter the kernel is affine in (the contact force's mass ratio: P/F₀ = r·(y + κy′) −
    (1 − r)/(2n²)·cos 2πμ, and only y, y′ cost), so the part that does not change is kept.
    Inputs under ``least`` elements are not remembered (Newton's points: the key would cost
    more than they do). The arrays returned are read-only.
    """

    def __init__(self, func, size=8, least=4096):
        self.func, self.size, self.least = func, size, least
        self._cache = OrderedDict()
        self._lock = threading.Lock()

    def __call__(self, mu, n, zeta):
        mu, n, zeta = (np.asarray(a, dtype=float) for a in (mu, n, zeta))
        if np.broadcast(mu, n, zeta).size < self.least:
            return self.func(mu, n, zeta)
        key = tuple((a.shape, a.tobytes()) for a in (mu, n, zeta))
        with self._lock:
            hit = self._cache.get(key)
            if hit is not None:
                self._cache.move_to_end(key)
                return hit
        value = tuple(self.func(mu, n, zeta))
        for array in value:
            array.flags.writeable = False
        with self._lock:
            self._cache[key] = value
            while len(self._cache) > self.size:
                self._cache.popitem(last=False)
        return value


def similar_n(n):
    """The indices of ``n`` (1-D, > 0) in groups of about the same size, in ascending order:
    ceil(n) = 1, 2, 3–4, 5–8, … . A grid as fine as a group's largest n needs then costs at
    most about twice what each of its n needs (one grid for all of n = 0.1 … 10, as fine as
    n = 10 needs, made a spectrum cost 2.5 times as much)."""
    order = np.argsort(n, kind="stable")
    key = np.ceil(np.log2(np.maximum(np.ceil(n[order]), 1.0)))
    return np.split(order, np.flatnonzero(np.diff(key)) + 1) if order.size else []


def maximum(n, kernel, *extra, margin=0.0):
    """Maximum over μ in [0, 1] of kernel(μ, n, *extra)[0] for every n (validated array;
    ``extra`` are parameters shaped like n, e.g. a damping ratio and a mass ratio).

    For n < 10 a grid over the whole defect with 16 nodes per oscillation brackets every
    local maximum (one grid per group of n of about the same size, :func:`similar_n`). For
    n ≥ 10 the maxima of y and of ±f lie within 2/n of μ = ½ (y, +f)
    or of the ends (−f): outside those windows 2(n² − 1)·y ≤ 1 + cos(4π/n), while the
    node k/n nearest ½ already reaches 1 + cos(π/n) (likewise for f, with n² in front),
    so three windows of half-width 2/n, with the same node density, suffice: the cost per n
    no longer grows with n. (The undamped contact force of :mod:`railnb.shock_spectrum`
    has the same structure: with ν = m_NSM/M, 2(n² − 1)·P/F₀ = ν cos 2πnμ − (1 − (1 − ν)/n²)
    cos 2πμ.)
    ``margin`` (a number, or an array shaped like n) widens each window by that much μ:
    with damping the decaying transient pulls the largest sum of it and the quasi-static
    part ahead of μ = ½ (or 1) by about β e^{−β/2}/(4π²) (β = 2πζn), at most 0.019.
    """
    flat = n.ravel()
    extra = tuple(np.broadcast_to(e, n.shape).ravel() for e in extra)
    margin = np.broadcast_to(margin, n.shape).ravel()
    peak = np.empty_like(flat)
    where = np.empty_like(flat)
    small = np.flatnonzero(flat < N_WINDOWS)
    peak[small], where[small] = grouped_search((flat, *extra), small, kernel)
    large = np.flatnonzero(flat >= N_WINDOWS)
    width = flat * margin  # windows of 2 + n·margin oscillations: sort so that a chunk shares one grid
    order = large[np.argsort(width[large], kind="stable")]
    pieces = []
    for idx in np.array_split(order, max(1, -(-order.size // CHUNK))):
        if idx.size:
            w = (2.0 + width[idx, None]) / flat[idx, None]  # half-width of each window
            steps = int(np.ceil(4 * PER_OSCILLATION * (1.0 + width[idx].max() / 2.0)))
            u = np.linspace(0.0, 1.0, steps + 1)[None, :]
            pieces += [(idx, np.clip(grid, 0.0, 1.0)) for grid in (u * w, 0.5 - w + 2.0 * u * w, 1.0 - w + u * w)]
    if pieces:
        best, at = search((flat, *extra), pieces, kernel)
        peak[large], where[large] = best[large], at[large]
    return peak.reshape(n.shape), where.reshape(n.shape)


def candidates(params, rows, grid, kernel):
    """The local maxima of kernel(μ, *params) on ``grid`` (a row of μ for each of ``rows``,
    or one row for all), as (row, start, lo, hi, node, node value).

    Every discrete local maximum of a row (ends included) brackets a maximum between its
    neighbouring nodes (lo, hi). Newton starts from the vertex of the parabola through the
    three nodes (an end node: from itself), about one step nearer than the node.
    """
    grid = np.broadcast_to(grid, (rows.size, grid.shape[1]))
    points = grid.shape[1]
    Y = kernel(grid, *(p[rows, None] for p in params), slopes=False)[0]
    padded = np.pad(Y, ((0, 0), (1, 1)), constant_values=-np.inf)
    is_max = (padded[:, 1:-1] >= padded[:, :-2]) & (padded[:, 1:-1] > padded[:, 2:])
    local, cols = np.nonzero(is_max)
    left, right = np.maximum(cols - 1, 0), np.minimum(cols + 1, points - 1)
    node, lo, hi = grid[local, cols], grid[local, left], grid[local, right]
    value, below, above = Y[local, cols], Y[local, left], Y[local, right]
    with np.errstate(divide="ignore", invalid="ignore"):
        s_lo, s_hi = (value - below) / (node - lo), (above - value) / (hi - node)
        curvature = 2.0 * (s_hi - s_lo) / (hi - lo)
        slope = (s_lo * (hi - node) + s_hi * (node - lo)) / (hi - lo)
        bent = (cols > 0) & (cols < points - 1) & (curvature < 0.0)
        step = np.where(bent, -slope / np.where(bent, curvature, -1.0), 0.0)
    start = np.clip(node + step, lo, hi)
    return rows[local], start, lo, hi, node, value


def search(params, pieces, kernel):
    """The maximum over μ, and where, of kernel(μ, *params) for the rows of the 1-D
    ``params`` that ``pieces`` ((rows, grid) pairs, :func:`candidates`) cover; −inf and
    NaN elsewhere.

    The candidates of all pieces are polished together by one safeguarded Newton iteration
    on the slope, each kept inside its bracket; a polished value is never worse than its
    node. The largest value of each row wins; on a tie the first candidate (by piece, then
    μ). (Every candidate is polished: the parabola's rise above its node is no bound on the
    true one where the response changes fast against the grid — heavily damped, near
    μ = 0 it was 7 times too small — so none can be dropped as too low to win.)
    """
    row, start, lo, hi, node, node_value = (
        np.concatenate(a) for a in zip(*(candidates(params, rows, grid, kernel) for rows, grid in pieces)))
    rowparams = tuple(p[row] for p in params)
    x = newton(start, rowparams, lo, hi, kernel)
    value = kernel(x, *rowparams, slopes=False)[0]
    worse = node_value > value
    value = np.where(worse, node_value, value)
    x = np.where(worse, node, x)
    best = np.full(params[0].size, -np.inf)
    np.maximum.at(best, row, value)
    where = np.full(params[0].size, np.nan)
    first = np.flatnonzero(value >= best[row])
    _, pick = np.unique(row[first], return_index=True)
    where[row[first[pick]]] = x[first[pick]]
    return best, where
