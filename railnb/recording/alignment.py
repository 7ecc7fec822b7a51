r"""Align two runs of one line: the chainage offset that puts the same features at the same place.

A recording car's chainage is its odometer's: two runs of one line, weeks apart, disagree on
where a feature is by metres, and the disagreement drifts along the line (wheel slip, a worn
wheel's diameter, milepost resets). Before two screenings of a line can be compared defect by
defect, the runs are aligned, as the tools around recordings do, by the cross-correlation of
their signals.

The offset
----------
The offset :math:`\tau` of ``other`` on ``reference`` is what to **add** to ``other``'s chainage
to put a feature at the chainage ``reference`` gives it:

.. math:: s_{ref} = s_{other} + \tau(s_{ref}).

It is the lag at which the normalised cross-correlation of the two runs' searched signals
(:func:`railnb.recording.searched_signal`: D1 of a raw recording, the measured channel
otherwise — band-passed, so without a mean) peaks, both rails together:

.. math:: \rho(\tau) = \frac{\sum_r \sum_k a_r(s_k)\, b_r(s_k - \tau)}
          {\sqrt{\sum_r \sum_k a_r(s_k)^2 \cdot \sum_r \sum_k b_r(s_k - \tau)^2}}

with a the reference's signal and b the other's, each sum over the samples s_k of the window
where both runs have data at that lag (gaps left out, never bridged). Each rail's signal is
first clipped at ±3 σ (:data:`CLIP`; σ = 1.4826 × its median absolute value, the rms of its
background whatever its dips): the large dips, which change between runs (grown, tamped, new),
weigh no more than the background texture around them, which does not. (On the shipped growth
runs, the last run's new 17 mm dip lowered its 500 m window's ρ to 0.68 unclipped, 0.80
clipped; the other windows' median was 0.96.) ρ is computed for every lag of whole reference
steps within ±``max_offset`` by FFTs (the masked normalised cross-correlation: products,
energies and overlaps each one correlation), and the peak is refined to a fraction of a step by
the parabola through the three largest values:

.. math:: \tau = \tau_j + h\,\frac{\rho_{j-1} - \rho_{j+1}}{2\,(\rho_{j-1} - 2\rho_j + \rho_{j+1})}.

Its value, :attr:`Alignment.correlation`, is the confidence: 1 for the same signal, about
1/√(1 + q²) for a run whose independent noise is q times the signal's rms. A lag where the two
runs overlap on less than half the window's samples is not considered.

Runs of different steps, starts and lengths: the other run's searched signal is computed on its
own samples, segment by segment, and read on the reference's grid by linear interpolation
within its segments (a point between two segments is a gap). Both runs must be searched in the
same signal (two raw runs, a raw and a D1 run, two runs under the same chord).

Drift
-----
With ``window`` the reference's part that the other run can reach is cut into windows at the
multiples of ``window`` of its chainage (a piece at either end shorter than half a window joins
its neighbour); each gets its own offset, at the centroid of the samples it compared.
:meth:`Alignment.offset_at` interpolates them linearly along the reference's chainage (constant
beyond the first and last centroid), and :attr:`Alignment.offset` is their median. A drift
within a window blurs its peak: a stretch r moves the offset by r·window across it (0.5 m for
1 ‰ over 500 m); the window's offset is that of its middle.

When it refuses
---------------
Two unrelated signals correlate too: over a window of W metres of D1 signal (about W/3
independent samples) the largest of the 2·max_offset/h lags is that of chance. On German
low-disturbance background, 200 pairs of unrelated 500 m windows searched over ±50 m at 0.25 m
peaked at ρ = 0.16 (median), 0.28 (99th percentile), 0.29 at most; a shorter window peaks
higher. Below :data:`MIN_CORRELATION` (0.5) the offset is refused — a ValueError naming the
chainage range, the correlation found, the threshold and what to change —, and so is a peak at
the edge of the search (the offset may lie beyond ``max_offset``). One offset cannot follow a
drift: over 100 km a stretch of 0.3 ‰ moves it by 30 m, and the whole run's ρ falls to chance
(0.09 on two such runs), refused with the advice to pass a window.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy import signal

from .._validation import check
from .measuring import searched_measurement, searched_signal
from .records import Recording

__all__ = ["CLIP", "MIN_CORRELATION", "MIN_OVERLAP", "Alignment", "align"]

#: The smallest peak correlation an offset is trusted from (module docstring). [-]
MIN_CORRELATION = 0.5
#: The searched signals are clipped at this many robust standard deviations before they are correlated. [-]
CLIP = 3.0
#: A lag is compared only where the runs overlap on at least this fraction of the window's samples. [-]
MIN_OVERLAP = 0.5


@dataclass(frozen=True, eq=False)
class Alignment:
    r"""The chainage offset of one run on another (:func:`align`): s_ref = s_other + offset_at(s_ref).

    Attributes
    ----------
    offset : float
        What to add to the other run's chainage to put its features at the reference's
        chainage: the median of the windows' offsets (the one offset without windows). [m]
    correlation : float
        The peak normalised cross-correlation: the confidence, the lowest of the windows'. [-]
    chainage : ndarray
        Where each window's offset holds: the centroid of the reference samples it compared. [m]
    offsets : ndarray
        Each window's offset. [m]
    correlations : ndarray
        Each window's peak correlation. [-]
    windows : ndarray
        Each window's (start, end) on the reference's chainage, shape (k, 2). [m]
    max_offset : float
        The largest offset searched. [m]
    window : float or None
        The window asked for (None: one offset for the whole overlap). [m]
    min_correlation : float
        The correlation below which an offset was refused. [-]
    rails : tuple of str
        The rails correlated.
    searched : str
        The signal correlated (its label).
    """

    offset: float
    correlation: float
    chainage: np.ndarray
    offsets: np.ndarray
    correlations: np.ndarray
    windows: np.ndarray
    max_offset: float
    window: float | None
    min_correlation: float
    rails: tuple
    searched: str

    def __post_init__(self):
        for name in ("chainage", "offsets", "correlations", "windows"):
            getattr(self, name).setflags(write=False)

    def offset_at(self, chainage):
        r"""The offset at reference chainage ``chainage``: the windows' offsets interpolated linearly,
        constant beyond the first and last window's centroid. [m]

        Parameters
        ----------
        chainage : array_like
            Chainage on the reference run. [m]

        Returns
        -------
        float or ndarray
            The offset τ(s_ref), of ``chainage``'s shape. [m]
        """
        s = np.asarray(check("chainage", chainage, "m"), dtype=float)
        out = np.interp(s, self.chainage, self.offsets)
        return float(out) if out.ndim == 0 else out

    def to_reference(self, chainage):
        r"""The reference's chainage of the other run's chainage ``chainage``: the root of
        s_ref = s_other + τ(s_ref), by fixed-point steps (τ changes by far less than 1 m per m). [m]

        Parameters
        ----------
        chainage : array_like
            Chainage on the other run. [m]

        Returns
        -------
        float or ndarray
            Chainage on the reference run, of ``chainage``'s shape. [m]
        """
        s_other = np.asarray(check("chainage", chainage, "m"), dtype=float)
        s = s_other + self.offset
        for _ in range(4):  # |dτ/ds| < 0.1: each step gains a digit at least
            s = s_other + np.interp(s, self.chainage, self.offsets)
        return float(s) if s.ndim == 0 else s

    def from_reference(self, chainage):
        r"""The other run's chainage of the reference's chainage ``chainage``: s_ref − τ(s_ref). [m]"""
        s = np.asarray(check("chainage", chainage, "m"), dtype=float)
        out = s - np.interp(s, self.chainage, self.offsets)
        return float(out) if out.ndim == 0 else out


def _on_grid(rec, signals, rails, positions):
    """The recording's signals read at ``positions`` [m] by linear interpolation within its segments, and
    the mask of positions inside a segment (elsewhere 0)."""
    c = rec.chainage
    seg = np.zeros(c.size, dtype=np.int64)
    seg[[a for a, _ in rec.segments[1:]]] = 1
    seg = np.cumsum(seg)
    j = np.clip(np.searchsorted(c, positions, side="right"), 1, c.size - 1)
    lo, hi = c[j - 1], c[j]
    tol = 1e-9 * max(1.0, float(np.abs(c).max()))
    inside = (positions >= lo - tol) & (positions <= hi + tol) & (seg[j - 1] == seg[j])
    # a position on a segment's last (or a lone) sample: that sample
    at_end = ~inside & (np.abs(positions - lo) <= tol)
    at_last = ~inside & (np.abs(positions - hi) <= tol)
    w = np.clip((positions - lo) / (hi - lo), 0.0, 1.0)
    w = np.where(at_end, 0.0, np.where(at_last, 1.0, w))
    mask = inside | at_end | at_last
    out = {}
    for rail in rails:
        v = signals[rail]
        out[rail] = np.where(mask, (1.0 - w) * v[j - 1] + w * v[j], 0.0)
    return out, mask.astype(float)


def _clipped(signals):
    """Each rail's signal clipped at ±CLIP σ, σ = 1.4826 × its median absolute value (the rms of a Gaussian
    background, whatever its dips); a signal without background (σ = 0) as it is."""
    out = {}
    for rail, v in signals.items():
        sigma = 1.4826 * float(np.median(np.abs(v)))
        out[rail] = np.clip(v, -CLIP * sigma, CLIP * sigma) if sigma > 0.0 else v
    return out


def _ref_grid(rec, signals, rails):
    """The reference's signals on its full regular grid (gaps as zeros), and the mask."""
    k = np.rint((rec.chainage - rec.chainage[0]) / rec.step).astype(np.int64)
    size = int(k[-1]) + 1
    mask = np.zeros(size)
    mask[k] = 1.0
    out = {}
    for rail in rails:
        full = np.zeros(size)
        full[k] = signals[rail]
        out[rail] = full
    return out, mask


def _correlate(a, b):
    """Σ_k a_k b_{k+s} for s = 0 … len(b) − len(a) (scipy's 'valid' correlation), by FFT: the direct sum
    calls BLAS's dot once per lag, which on a loaded machine took seconds where the FFT takes milliseconds."""
    return signal.correlate(b, a, mode="valid", method="fft")


def _window_peak(a, ma, b, mb, rails, first, last, lags):
    """The peak of ρ over the lags 0 … 2·lags for the reference samples [first, last) (their grid
    indices) against the other's samples [first − lags, last + lags) of the extended grid (index + lags).
    Returns (s at the peak with its fraction, ρ there, the overlap's centroid index, why not)."""
    A = [a[r][first:last] for r in rails]
    mA = ma[first:last]
    B = [b[r][first:last + 2 * lags] for r in rails]
    mB = mb[first:last + 2 * lags]
    count = _correlate(mA, mB)
    num = sum(_correlate(x, y) for x, y in zip(A, B))
    ea = sum(_correlate(x * x, mB) for x in A)
    eb = sum(_correlate(mA, y * y) for y in B)
    need = MIN_OVERLAP * float(mA.sum())
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = num / np.sqrt(np.clip(ea, 0.0, None) * np.clip(eb, 0.0, None))
    valid = (count >= need - 0.5) & (ea > 0.0) & (eb > 0.0) & np.isfinite(rho)
    if not valid.any():
        return None, None, None, "the runs overlap on less than half the window at every lag searched"
    rho = np.where(valid, rho, -np.inf)
    s = int(np.argmax(rho))
    if s == 0 or s == rho.size - 1 or not (valid[s - 1] and valid[s + 1]):
        return s, float(rho[s]), None, "edge"
    y0, y1, y2 = rho[s - 1], rho[s], rho[s + 1]
    curvature = y0 - 2.0 * y1 + y2
    delta = 0.5 * (y0 - y2) / curvature if curvature < 0.0 else 0.0
    peak = float(min(y1 - 0.25 * (y0 - y2) * delta, 1.0))
    both = mA * mB[s:s + mA.size]
    centroid = float(np.sum(both * np.arange(mA.size)) / both.sum()) + first
    return s + delta, peak, centroid, ""


def _windows(lo, hi, window):
    """The windows' edges over [lo, hi]: at the multiples of ``window`` of the chainage, a piece at either end
    shorter than half a window joined to its neighbour; [lo, hi] itself without a window."""
    if window is None:
        return np.array([lo, hi])
    inner = window * np.arange(np.floor(lo / window) + 1, np.ceil(hi / window))
    edges = np.concatenate([[lo], inner[(inner > lo) & (inner < hi)], [hi]])
    if edges.size > 2 and edges[1] - edges[0] < 0.5 * window:
        edges = np.delete(edges, 1)
    if edges.size > 2 and edges[-1] - edges[-2] < 0.5 * window:
        edges = np.delete(edges, -2)
    return edges


def align(reference, other, *, max_offset=50.0, window=None, min_correlation=MIN_CORRELATION) -> Alignment:
    r"""The chainage offset that puts ``other``'s features where ``reference`` has them (module docstring).

    .. math:: s_{ref} = s_{other} + \tau, \qquad \tau = \arg\max_{|\tau| \le \tau_{max}} \rho(\tau)

    Parameters
    ----------
    reference : Recording
        The run whose chainage the offset maps onto. [-]
    other : Recording
        The run to align, of the same line, searched in the same signal (:func:`searched_signal`:
        two raw runs, raw and D1, ...); any step, start, length and gaps. [-]
    max_offset : float, optional
        The largest offset searched, > 0 (default 50 m). [m]
    window : float, optional
        Cut the reference into windows of about this length, each with its own offset
        (a location drift along the line), at least twice ``max_offset``; None (default): one
        offset for the whole overlap. [m]
    min_correlation : float, optional
        The peak correlation below which an offset is refused, in (0, 1] (default
        :data:`MIN_CORRELATION`). [-]

    Returns
    -------
    Alignment
        ``offset`` [m], ``correlation`` [-], and per window ``chainage``, ``offsets``,
        ``correlations``, ``windows``; :meth:`Alignment.offset_at`,
        :meth:`Alignment.to_reference`.

    Raises
    ------
    ValueError
        A window whose peak correlation is below ``min_correlation``, or whose peak lies at the
        edge of the search (its range, correlation and offset named); runs searched in
        different signals, without a rail in common, or that do not overlap; bad parameters.

    Examples
    --------
    Two runs of the same 3 km line, the second's odometer 4.3 m behind at the start and gaining
    0.5 ‰ (wheel slip: s_other = x − 4.3 + 0.0005 x), each with its own measurement noise (a fifth
    of the background's rms): the offset in each 1 km window is the drift's at its middle,
    τ = 4.3 − 0.0005 x:

    >>> from railnb.recording import synthetic
    >>> first = synthetic(3000.0, seed=2)
    >>> second = synthetic(3000.0, seed=2, drift=(-4.3, 5e-4))
    >>> noise = synthetic(3000.0, seed=9)
    >>> second = Recording.from_arrays(second.chainage, second.left + 0.2 * noise.left,
    ...                                second.right + 0.2 * noise.right)
    >>> a = align(first, second, max_offset=20.0, window=1000.0)
    >>> [round(float(c)) for c in a.chainage], [round(float(t), 2) for t in a.offsets]
    ([502, 1500, 2500], [4.05, 3.57, 3.05])
    >>> round(a.correlation, 2), round(a.offset_at(1000.0), 2), round(a.to_reference(995.0), 2)
    (0.98, 3.81, 998.81)
    """
    for name, rec in (("reference", reference), ("other", other)):
        if not isinstance(rec, Recording):
            raise ValueError(f"{name} must be a railnb.recording.Recording; got {type(rec).__name__}")
    max_offset = float(check("max_offset", max_offset, "m", 0.0, low_open=True))
    if window is not None:
        window = float(check("window", window, "m", 2.0 * max_offset, hint=(
            f"A window must hold the search (±max_offset = ±{max_offset:g} m) twice over; pass a longer window "
            "or a smaller max_offset.")))
    min_correlation = float(check("min_correlation", min_correlation, "-", 0.0, 1.0, low_open=True))
    s_ref, s_other = searched_measurement(reference.measured), searched_measurement(other.measured)
    if s_ref != s_other:
        raise ValueError(f"reference and other must be searched in the same signal to be aligned; reference's is "
                         f"{s_ref.label}, other's {s_other.label}")
    rails = tuple(r for r in reference.rails if r in other.rails)
    if not rails:
        raise ValueError(f"reference ({'+'.join(reference.rails)}) and other ({'+'.join(other.rails)}) have no rail "
                         "in common to align on")
    h = reference.step
    lags = int(np.ceil(max_offset / h))
    a, ma = _ref_grid(reference, _clipped(searched_signal(reference)), rails)
    c0 = float(reference.chainage[0])
    # the other run on the reference's grid, extended by the search either side
    positions = c0 + (np.arange(-lags, ma.size + lags)) * h
    b, mb = _on_grid(other, _clipped(searched_signal(other)), rails, positions)
    lo = max(c0, float(other.chainage[0]) - max_offset)
    hi = min(float(reference.chainage[-1]), float(other.chainage[-1]) + max_offset)
    if hi - lo < 2.0 * max_offset:
        raise ValueError(f"other ({other.chainage[0]:.6g}–{other.chainage[-1]:.6g} m) and reference "
                         f"({reference.chainage[0]:.6g}–{reference.chainage[-1]:.6g} m) overlap on "
                         f"{max(hi - lo, 0.0):.4g} m within max_offset = {max_offset:g} m: too little to align")
    edges = _windows(lo, hi, window)
    rows = []
    asked = f"window = {window:g} m" if window is not None else "window = None (one offset)"
    for wa, wb in itertools.pairwise(edges):
        first = int(np.ceil((wa - c0) / h - 1e-9))
        last = int(np.floor((wb - c0) / h + 1e-9)) + (1 if wb == hi else 0)
        last = min(last, ma.size)
        s, rho, centroid, why = _window_peak(a, ma, b, mb, rails, first, last, lags)
        where = f"reference chainage {wa:.1f}–{wb:.1f} m"
        if why not in ("", "edge"):
            raise ValueError(f"align: over {where} {why} (max_offset = {max_offset:g} m, {asked})")
        offset = (lags - s) * h
        if rho < min_correlation:
            advice = ("pass a window (e.g. 500 m) to follow a drift" if window is None else
                      "a shorter window follows a drift, a longer one correlates more samples")
            raise ValueError(f"align: over {where} the correlation of the searched signals peaks at ρ = {rho:.3f} "
                             f"(offset {offset:+.3g} m), below min_correlation = {min_correlation:g}: too low to "
                             f"trust. The runs may not record the same track there, be offset by more than "
                             f"max_offset = {max_offset:g} m, or drift within the window ({asked}): {advice}.")
        if why == "edge":
            raise ValueError(f"align: over {where} the correlation peaks at the edge of the search, offset "
                             f"{offset:+.3g} m (ρ = {rho:.3f}): the offset may lie beyond max_offset = "
                             f"{max_offset:g} m; pass a larger max_offset ({asked})")
        rows.append((c0 + centroid * h, offset, rho, wa, wb))
    chainage, offsets, rhos, starts, ends = (np.array(col, dtype=float) for col in zip(*rows))
    return Alignment(float(np.median(offsets)), float(rhos.min()), chainage, offsets, rhos,
                     np.column_stack([starts, ends]), max_offset, window, min_correlation, rails, s_ref.label)
