r"""The measuring system's model: what a recording shows of a cosine dip, and the fit of one dip in that domain.

A recording car does not report the rail's profile η(x) but an operator of it
(:class:`railnb.recording.Measurement`): a chord's mid-ordinate (FRA's 31, 62 and 124 ft
chords of 49 CFR 213.63 and 213.331) or a level band-passed to EN 13848-1's D1 or D2
(:data:`railnb.limits.BANDS`). This module applies that
operator — to a sampled signal, segment by segment and never across a gap
(:func:`measure`), and to the paper's cosine dip (:func:`measured_dip`) — and fits an
isolated dip **in the measured domain**: the dip passed through the same operator, compared
with the recorded signal (:func:`fit_dip`, :func:`find_defects`).

The operators
-------------
The dip of sagitta α (its depth) and wavelength λ, centred at u = 0, downward positive:

.. math:: \eta(u) = \frac{\alpha}{2}\left(1 + \cos\frac{2\pi u}{\lambda}\right), \quad |u| \le \lambda/2,
          \qquad \eta = 0 \ \text{elsewhere.}

* ``"raw"``: the longitudinal level itself, m = η.
* ``("chord", L)``: the mid-ordinate of a chord of length L whose middle is at x,

  .. math:: m(x) = \eta(x) - \tfrac{1}{2}\left[\eta(x - L/2) + \eta(x + L/2)\right],

  largest at the dip's centre (:func:`railnb.limits.chord_midordinate`). On a sampled
  signal the ends of the chord are interpolated by cubics between samples; within L/2 of a
  segment's end the chord reaches past the data and the profile is extended by its mirror
  image there, as :func:`railnb._bandpass.sampled` extends it.
* ``"D1"``, ``"D2"``: the band-passed level, a Butterworth high-pass at the band's long edge
  in cascade with a low-pass at its short edge (:class:`railnb._bandpass.Reading`: order,
  level at the edges, zero phase or causal). A zero-phase reading's dip is evaluated in
  closed form (:func:`railnb._bandpass.filtered_dip`, at the cut-offs of
  :func:`railnb._bandpass.cutoffs`); a causal one's by filtering the dip sampled at 50
  points over the shorter of λ and the short cut-off (:func:`railnb._bandpass.sampled`,
  starting at rest before the dip) and interpolating linearly. A sampled signal goes
  through :func:`railnb._bandpass.sampled`, the digital twin of the same filter.

The fit
-------
Over a window of samples x_i (weights w_i: 1 on the data, 0 off it) the measured dip of
unit sagitta g(x − c; λ) is compared with the signal y. The sagitta enters linearly, so for
given centre c and wavelength λ the best α is one division — beside a level a and a slope b
for a raw recording, whose long waves are a level and a slope over a dip:

.. math:: S(c, \lambda) = \min_{\alpha, a, b} \sum_i w_i
          \left[y_i - \alpha\, g(x_i - c; \lambda) - a - b x_i\right]^2 .

(c, λ) is searched within bounds (:func:`wavelength_bounds`): on a grid of λ in geometric
steps of 4 % and of c on whole samples, S of every pair is one matrix product (the measured
dips g of the grid computed once per recording step and kept); a parabola through the three
best shifts and the three best wavelengths gives the vertex, where S is evaluated exactly
(the exact operator at the vertex's c and λ). Where that misfit is below 1 % of the dip's
peak — a line without background, where precision shows — a Newton step of the exact S
(±1 % in λ, ±¼ sample in c) polishes it: the dip comes back to 1e-4 of λ and α (tested). On
a background the vertex is kept: polishing would move λ by a fraction of the grid's
parabola error, far inside the range the data allow. It runs in two stages:
the dip is located in the signal searched (D1 of a raw recording, the measured channel
otherwise) with its centre within the extent of its marked lobes, on every sixth λ of the
grid; then it is fitted in the measured domain over its **footprint** — where the located
dip's searched signal exceeds 5 % of its peak, widened by a quarter of that length on
either side; for a raw recording, the dip and half a wavelength either side (over a
footprint of D1's lobes a level and a slope do not hold the line's long waves: a 6 mm, 8 m
dip on German low-disturbance track came back as 3.4 mm there). The ``residual`` is the rms
misfit over that footprint.

What the operator can tell, and what the data can
-------------------------------------------------
``identifiable`` says whether the **measuring system** resolves λ: whether the noise-free
measured dip of λ differs from that of every wavelength 4 % away by more than 1 % of its
peak (rms over its footprint, each with its best α and centre). railnb computes that once
per recording step for the whole grid. A raw profile resolves every λ; D1 does not below
about 3 m (a dip shorter than the band shows the filter's kernel times its area α λ/2: only
that product is told); a band's λ outside the band is decided by the filter's reading beyond
its edges, where readings differ most, so it is not identifiable either. A chord's transfer
function for a sinusoid, 1 − cos(πL/λ), vanishes at λ = L/2, L/4, ..., but an isolated dip
is not a sinusoid: the chord centred on it reads α for every λ ≤ L and the shape around it
(the dip and its two half-depth copies L/2 away) gives λ — the 62-ft chord resolves every λ
of its grid, L/2 included (tested).

``wavelength_low``, ``wavelength_high`` and ``consistent`` say what **this recording's data**
tell, background included: a λ is consistent with the data if its best fit's sum of squares
over the footprint is

.. math:: S(\lambda) \le C^2\, S_{min} + n\,(\epsilon P)^2, \qquad C = 2,\ \epsilon = 0.01,

a misfit up to twice the best fit's rms, or 1 % of the fitted dip's peak P in the measured
domain over the n samples. C was set from trials on German low-disturbance background
(20 seeds × dips of 3, 6, 12 and 20 m, 12–20 mm, raw, D1 and under a 62-ft chord): the true
λ's best misfit over the fit's own was at most 2.22 times its rms (raw; 95th percentile 1.58),
1.44 (D1) and 1.78 (chord), so C = 2 holds the truth in 99–100 % of such fits. The range's
ends are where S crosses that limit between the grid's wavelengths. The best sagitta for
each consistent λ comes with it, so that a screening can take the most unfavourable and say so.

Finding the dips
----------------
:func:`find_defects` marks where the searched signal's magnitude reaches the threshold,
joins marks less than the operator's reach apart (the band's long edge; the chord's length)
— a dip and its filter's side lobes are one defect — and fits each group. If marks of the
group lie where the fitted dip's own searched signal stays under half the threshold,
another dip is there: the fitted one is taken out of the signal (through the operator's
sampled twin) and the group fitted again, up to five dips a group. A group whose best fit
is a hump (negative sagitta) that no dip explains — the best dip leaves more than half the
lobes' energy (:data:`HUMP_ENERGY`) — is not a dip and is left out (counted in the table's
``attrs``); where a dip explains that much it is judged as a dip, since a band-passed long dip
has side lobes that a hump centred on one fits nearly as well, and a dip left out is a defect
missed. The same dip on both rails — centres within a quarter of the shorter
wavelength, and wavelengths within a ratio of 1.5 or ranges consistent with the data that
overlap — is one defect with ``rail="both"``, its values those of the rail with the deeper
dip (``fitted_on``). A dip below the threshold on one rail is not looked for there: a dip
on both rails that only one rail's marks show is that rail's.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.lib.stride_tricks import as_strided

from .. import _bandpass
from .._validation import as_output, check
from .records import Measurement, Recording, measurement

__all__ = ["CONSISTENT", "FLOOR", "RESOLVED", "FOOTPRINT", "GRID_RATIO", "measure", "searched_signal", "searched_measurement",
           "measured_dip", "wavelength_bounds", "Fit", "fit_dip", "find_defects", "DEFECT_UNITS", "DipView", "dip_view"]

#: A wavelength is consistent with the data while its fit's rms misfit is within this factor of the best. [-]
CONSISTENT = 2.0
#: ... or within this fraction of the fitted dip's peak in the measured domain (module docstring). [-]
FLOOR = 0.01
#: The widest ratio of the consistent wavelengths for which λ counts as resolved. [-]
RESOLVED = 1.2
#: The footprint of a dip: where its searched signal exceeds this fraction of its peak. [-]
FOOTPRINT = 0.05
#: A mark is a hump (left out) only if a hump fits better and no dip explains this fraction of its
#: energy: otherwise it is judged as a dip (a dip left out is a defect missed). [-]
HUMP_ENERGY = 0.5
#: The ratio of consecutive wavelengths of the search's grid. [-]
GRID_RATIO = 1.04
#: The coarse grid that locates a dip: every this many wavelengths of the fine one. [-]
_COARSE = 6
#: The order of the polynomial fitted beside a dip in a raw recording (1: a level and a slope). [-]
BASELINE = 1
#: Samples of the dip over the shorter of λ and the short cut-off, for a causal reading. [-]
_CAUSAL_POINTS = 50

#: The unit of each column of :func:`find_defects`' table.
DEFECT_UNITS = {"chainage": "m", "rail": "-", "wavelength": "m", "sagitta": "m", "residual": "m",
                "identifiable": "-", "wavelength_low": "m", "wavelength_high": "m", "sagitta_at_low": "m",
                "sagitta_at_high": "m", "peak": "m", "fitted_on": "-", "segment": "-", "note": "-",
                "consistent": "m"}


# -- the operators ---------------------------------------------------------------------------------


def _cosine_dip(u, wavelength):
    """η(u)/α of the dip centred at u = 0."""
    return np.where(np.abs(u) < wavelength / 2.0, 0.5 * (1.0 + np.cos(2.0 * np.pi * u / wavelength)), 0.0)


def _chord_of_dip(u, wavelength, chord):
    half = chord / 2.0
    return _cosine_dip(u, wavelength) - 0.5 * (_cosine_dip(u - half, wavelength) + _cosine_dip(u + half, wavelength))


def _at_offset(extended, index, q):
    """extended(index + q) for a constant offset q [samples], by the cubic through the four samples around
    it (Lagrange: its error is O(h⁴) where a straight line's is O(h²))."""
    n0 = int(np.floor(q))
    f = q - n0
    weights = (-f * (f - 1.0) * (f - 2.0) / 6.0, (f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0,
               -(f + 1.0) * f * (f - 2.0) / 2.0, (f + 1.0) * f * (f - 1.0) / 6.0)
    return sum(w * extended[index + n0 + t] for w, t in zip(weights, (-1, 0, 1, 2)))


def _chord_of_samples(values, step, chord):
    """m_i = η_i − [η(x_i − L/2) + η(x_i + L/2)]/2 on one segment, ends mirrored, the chord's ends
    interpolated by cubics between samples."""
    if values.size < 2:  # a lone sample mirrored is a constant: no mid-ordinate
        return np.zeros_like(values)
    q = chord / 2.0 / step
    width = int(np.ceil(q)) + 2
    extended = np.pad(values, width, mode="reflect")
    index = np.arange(values.size) + width
    return values - 0.5 * (_at_offset(extended, index, -q) + _at_offset(extended, index, q))


def _operate(m: Measurement, values, step):
    """The operator of ``m`` on one gap-free segment."""
    if m.kind == "raw":
        return values.copy()
    if m.kind == "chord":
        return _chord_of_samples(values, step, m.chord)
    if values.size < 2:  # the band-pass removes the mean: a lone sample has none left
        return np.zeros_like(values)
    return _bandpass.sampled(values, step, *m.band, m.reading)


def _segments(segments, n):
    if segments is None:
        return ((0, n),)
    out = []
    for item in segments:
        try:
            a, b = (int(v) for v in item)
        except (TypeError, ValueError):
            raise ValueError(f"segments must be (start, stop) index pairs; got {item!r}") from None
        if not 0 <= a < b <= n:
            raise ValueError(f"segments must be index ranges 0 <= start < stop <= {n}; got ({a}, {b})")
        out.append((a, b))
    return tuple(out)


def measure(values, step, measured, segments=None):
    r"""A sampled longitudinal level as the recording system ``measured`` reports it, segment by segment.

    .. math:: m = \mathcal{M}[\eta] \quad \text{on each gap-free segment (module docstring)}

    Parameters
    ----------
    values : array_like
        The longitudinal level η, evenly spaced by ``step`` within each segment, downward
        positive (1-D). [m]
    step : float
        The step between samples, > 0. [m]
    measured : str, tuple or Measurement
        ``"raw"``, ``"D1"``, ``"D2"``, ``("D1", reading)``, ``("chord", L)``
        (:func:`railnb.recording.measurement`). [-]
    segments : sequence of (int, int), optional
        The gap-free index ranges (``Recording.segments``); default the whole signal. No
        operator reaches across two segments. [-]

    Returns
    -------
    ndarray
        The measured signal, of ``values``' length. [m]

    Examples
    --------
    A 62-ft chord over a 10 m, 10 mm dip reads the whole sagitta at the dip's centre
    (:func:`railnb.limits.chord_midordinate`):

    >>> x = np.arange(-40.0, 40.0, 0.25)
    >>> eta = 0.010 * np.where(abs(x) < 5, 0.5 * (1 + np.cos(2 * np.pi * x / 10)), 0)
    >>> round(float(measure(eta, 0.25, ("chord", 18.8976)).max()) * 1e3, 3)
    10.0
    """
    m = measurement(measured)
    eta = check("values", values, "m")
    if eta.ndim != 1:
        raise ValueError(f"values must be 1-D; got shape {eta.shape}")
    h = float(check("step", step, "m", 0.0, low_open=True))
    out = np.empty_like(eta)
    for a, b in _segments(segments, eta.size):
        out[a:b] = _operate(m, eta[a:b], h)
    return out


def _searched_of(rec, searched):
    """The Measurement searched in ``rec``: the default (:func:`searched_measurement`), or ``searched``
    — an operator on a raw recording's level (a short chord for the short waves D1 hides)."""
    if searched is None:
        return searched_measurement(rec.measured)
    s = measurement(searched)
    if rec.measured.kind != "raw" and s != rec.measured:
        raise ValueError(f"searched: a {rec.measured.label} recording can be searched only in what it measured; "
                         f"another operator ({s.label}) needs the raw level; got searched={searched!r}")
    return s


def searched_signal(rec: Recording, searched=None) -> dict:
    r"""The signal :func:`find_defects` searches, per rail: the D1 band-passed level of a raw recording
    (railnb's reading, ``_bandpass.Reading()``), the measured channel itself otherwise — or, for a
    raw recording, the operator ``searched``. [m]

    Parameters
    ----------
    rec : Recording
        The recording. [-]
    searched : str, tuple or Measurement, optional
        Another operator on a raw recording's level, e.g. ``("chord", 3.0)`` (the short waves). [-]

    Returns
    -------
    dict
        ``{rail: ndarray}`` for each rail recorded, segment by segment. [m]

    Examples
    --------
    >>> from railnb.recording import synthetic
    >>> rec = synthetic(400.0, spectrum=None, dips=[(200.0, 10.0, 0.010, "left")])
    >>> round(float(searched_signal(rec)["left"].max()) * 1e3, 2)  # limits.d1_mean_to_peak: 6.06
    6.06
    """
    if not isinstance(rec, Recording):
        raise ValueError(f"rec must be a railnb.recording.Recording; got {type(rec).__name__}")
    s = _searched_of(rec, searched)
    if s == rec.measured:
        return {rail: rec.level(rail) for rail in rec.rails}
    return {rail: measure(rec.level(rail), rec.step, s, rec.segments) for rail in rec.rails}


def searched_measurement(measured) -> Measurement:
    """What :func:`searched_signal` is, as a :class:`Measurement`: D1 for a raw recording
    (railnb's reading), the measured channel itself otherwise.

    Examples
    --------
    >>> searched_measurement("raw").name, searched_measurement(("chord", 18.8976)).name
    ('D1', 'chord')
    """
    m = measurement(measured)
    return measurement("D1") if m.kind == "raw" else m


_searched_measurement = searched_measurement


def _dip_unit(m: Measurement, u, wavelength):
    """g(u; λ): the measured dip of unit sagitta, u and wavelength broadcast (validated inputs)."""
    if m.kind == "raw":
        return _cosine_dip(u, wavelength)
    if m.kind == "chord":
        return _chord_of_dip(u, wavelength, m.chord)
    short, long = _bandpass.cutoffs(*m.band, m.reading)
    if m.reading.phase == "zero":
        return _bandpass.filtered_dip(u, wavelength, short, long, m.reading.order)
    u, lam = np.broadcast_arrays(np.asarray(u, dtype=float), np.asarray(wavelength, dtype=float))
    out = np.empty(u.shape)
    for value in np.unique(lam):  # each wavelength its own filter run
        at = lam == value
        out[at] = _causal_dip(u[at], float(value), m)
    return out


def _causal_dip(u, wavelength, m):
    short_c, _ = _bandpass.cutoffs(*m.band, m.reading)
    step = min(wavelength, short_c) / _CAUSAL_POINTS
    start = -wavelength / 2.0 - 2.0 * step
    end = max(float(u.max(initial=start)), start) + 2.0 * step
    s = np.arange(start, end + step, step)
    y = _bandpass.sampled(_cosine_dip(s, wavelength), step, *m.band, m.reading, pad=0.0)
    return np.interp(u, s, y, left=0.0, right=float(y[-1]))


def measured_dip(u, wavelength, sagitta, measured="raw"):
    r"""The cosine dip as the recording system ``measured`` reports it.

    .. math:: m(u) = \alpha\, g(u; \lambda) = \mathcal{M}[\eta](u)

    with η the dip centred at u = 0 and 𝓜 the operator of ``measured`` (module docstring):
    η itself, the chord mid-ordinate η(u) − [η(u − L/2) + η(u + L/2)]/2, or the band-passed
    dip of :func:`railnb._bandpass.filtered_dip` (zero phase) or of the sampled filter
    (causal).

    Parameters
    ----------
    u : array_like
        Position from the dip's centre. [m]
    wavelength : array_like
        Wavelength λ, > 0 (≤ 500 m for a band). [m]
    sagitta : array_like
        Sagitta α, the dip's depth, ≥ 0. [m]
    measured : str, tuple or Measurement, optional
        :func:`railnb.recording.measurement`'s forms; default ``"raw"``. [-]

    Returns
    -------
    float or ndarray
        The measured dip, downward positive, broadcast over the inputs. [m]

    Examples
    --------
    A 10 m, 10 mm dip at its centre: in D1 (as :func:`railnb.limits.filtered_dip`), under a
    62-ft chord, and under a 5 m chord (its ends inside the dip, at a quarter of α each):

    >>> [round(measured_dip(0.0, 10.0, 0.010, m) * 1e3, 3) for m in ("D1", ("chord", 18.8976), ("chord", 5.0))]
    [6.06, 10.0, 5.0]
    """
    m = measurement(measured)
    u = check("u", u, "m")
    lam = check("wavelength", wavelength, "m", 0.0, 500.0 if m.kind == "band" else None, low_open=True)
    alpha = check("sagitta", sagitta, "m", 0.0)
    return as_output(alpha * _dip_unit(m, u, lam))


def wavelength_bounds(measured, step):
    r"""The wavelengths a fit searches by default, (λ_min, λ_max). [m]

    .. math:: \lambda_{min} = \max(4h,\ 1\ \mathrm{m}\ \text{or}\ \lambda_{short}/3), \qquad
              \lambda_{max} = 60\ \mathrm{m}\ (\text{raw}),\ 2.4\,\lambda_{long}\ (\text{band}),\ 4L\ (\text{chord})

    Four samples per wavelength at least; for a band, down to a third of its short edge and up
    to 2.4 times its long edge (D1: 1–60 m, D2: 8.3–168 m), where the band still shows a dip's
    flanks; for a chord up to four chord lengths.

    Parameters
    ----------
    measured : str, tuple or Measurement
        What the recording holds. [-]
    step : float
        The recording's step h, > 0. [m]

    Returns
    -------
    tuple of float
        (λ_min, λ_max). [m]

    Examples
    --------
    >>> wavelength_bounds("D1", 0.25), wavelength_bounds(("chord", 18.8976), 0.5)
    ((1.0, 60.0), (2.0, 75.5904))
    """
    m = measurement(measured)
    h = float(check("step", step, "m", 0.0, low_open=True))
    if m.kind == "raw":
        return (max(4.0 * h, 1.0), 60.0)
    if m.kind == "chord":
        return (max(4.0 * h, 1.0), 4.0 * m.chord)
    short, long = m.band
    return (max(4.0 * h, short / 3.0), 2.4 * long)


def _reach(m: Measurement) -> float:
    """How far beyond a dip's ends its measured signal reaches (a template's margin). [m]"""
    if m.kind == "raw":
        return 0.0
    if m.kind == "chord":
        return m.chord / 2.0
    return m.band[1]


def _join(m: Measurement) -> float:
    """Marks of the searched signal closer than this are one defect's lobes. [m]"""
    return m.chord if m.kind == "chord" else m.band[1]


def _symmetric(m: Measurement) -> bool:
    """Whether the operator keeps a dip symmetric about its centre (all but a causal band-pass)."""
    return m.kind != "band" or m.reading.phase == "zero"


def _shift_range(m: Measurement, step) -> int:
    """Whole samples searched either side of a located centre in the fine fit."""
    metres = 4.0 if m.kind == "band" and m.reading.phase == "causal" else 1.0
    return int(np.ceil(max(metres, 4.0 * step) / step))


class _Bank(NamedTuple):
    """The measured dips of unit sagitta on a recording's grid: ``templates[k, j]`` = g((j − J) h; λ_k)."""

    wavelengths: np.ndarray
    half: int
    templates: np.ndarray
    squares: np.ndarray


@lru_cache(maxsize=8)
def _bank(m: Measurement, step: float, low: float, high: float) -> _Bank:
    """The measured dips of the search's grid of λ on [low, high], kept per operator and step."""
    n = int(np.ceil(np.log(high / low) / np.log(GRID_RATIO))) + 1
    lam = np.geomspace(low, high, n)
    reach = _reach(m)
    half = int(np.ceil((high / 2.0 + reach) / step))
    templates = np.zeros((n, 2 * half + 1))
    symmetric = _symmetric(m)
    for k, value in enumerate(lam):  # each λ over its own support only (a few hundred samples)
        j = int(np.ceil((value / 2.0 + reach) / step))
        u = np.arange(0 if symmetric else -j, j + 1) * step
        g = _dip_unit(m, u, value)
        if symmetric:
            templates[k, half:half + j + 1] = g
            templates[k, half - j:half + 1] = g[::-1]
        else:
            templates[k, half - j:half + j + 1] = g
    for array in (lam, templates):
        array.setflags(write=False)
    squares = templates * templates
    squares.setflags(write=False)
    return _Bank(lam, half, templates, squares)


# -- the fit ---------------------------------------------------------------------------------------


class Fit(NamedTuple):
    """One isolated dip fitted in the measured domain (module docstring)."""

    #: The dip's centre. [m]
    centre: float
    #: Wavelength λ of the best fit. [m]
    wavelength: float
    #: Sagitta α (depth) of the best fit, ≥ 0. [m]
    sagitta: float
    #: rms misfit over the dip's footprint. [m]
    residual: float
    #: True if the measuring system resolves λ here (module docstring). [-]
    identifiable: bool
    #: The range of λ consistent with this recording's data, (lowest, highest). [m]
    wavelength_range: tuple
    #: The consistent wavelengths and the best sagitta for each: shape (2, n), rows λ and α. [m]
    consistent: np.ndarray
    #: The largest magnitude of the searched signal over the dip's lobes. [m]
    peak: float
    #: Why the measuring system does not resolve λ ("" if it does). [-]
    note: str


class _Window(NamedTuple):
    start: int
    y: np.ndarray
    w: np.ndarray


def _window(level, segment, start, length, region=None):
    """Samples [start, start + length) of ``level``: the data (0 off the segment) and its weights."""
    y = np.zeros(length)
    w = np.zeros(length)
    a = max(start, segment[0], region[0] if region else segment[0])
    b = min(start + length, segment[1], region[1] if region else segment[1])
    if b > a:
        y[a - start:b - start] = level[a:b]
        w[a - start:b - start] = 1.0
    return _Window(start, y * w, w)


def _windows(x, width):
    """The read-only sliding windows of a 1-D array (numpy's sliding_window_view without its checks,
    12 µs a call, called some 800 times for a 100 km recording)."""
    return as_strided(x, (x.size - width + 1, width), (x.strides[0], x.strides[0]), writeable=False)


def _correlate(views, templates):
    """views @ templates.T for sliding windows (shifts × width) and templates (n × width): by BLAS for a
    few shifts, by einsum for many — a threaded BLAS took 4-12 ms where einsum took 0.4 ms for 100 shifts
    of 18 templates of 441 samples, on a shared machine (its threads spin on the busy core)."""
    if views.shape[0] <= 16:
        return views @ templates.T
    return np.einsum("sj,kj->sk", views, templates)


def _scan(win: _Window, templates, squares, baseline, shifts=slice(None)):
    """Sum of squares S and sagitta α of the best fit for every shift (rows) and template (columns).

    Shift s puts a template's centre at window index s + J (``shifts``: the ones wanted, default every
    one). With a baseline of order p ≥ 0, a polynomial of that order (a level, a slope, ...) is fitted
    too: projected out of the data and of each template (p = −1: none).
    """
    width = templates.shape[1]
    wy = win.y  # already weighted (0 off the data)
    Vy = _windows(wy, width)[shifts]
    Vw = _windows(win.w, width)[shifts]
    num = _correlate(Vy, templates)
    den = _correlate(Vw, squares)
    total = float(wy @ win.y)
    if baseline >= 0 and win.w.sum() > baseline + 1:  # more samples than coefficients: G is regular
        x = (np.arange(wy.size) - 0.5 * (wy.size - 1)) / max(wy.size, 1)
        B = np.vander(x, baseline + 1, increasing=True)
        G = B.T @ (B * win.w[:, None])
        Gi = np.linalg.inv(G)
        By = B.T @ wy
        coef = Gi @ By
        q = np.stack([_correlate(_windows(win.w * B[:, i], width)[shifts], templates)
                      for i in range(baseline + 1)])
        total -= float(By @ coef)
        num = num - np.tensordot(coef, q, axes=1)
        den = den - np.einsum("i...,ij,j...->...", q, Gi, q)
    good = den > 1e-12 * max(float(den.max(initial=0.0)), 1e-300)
    alpha = np.where(good, num / np.where(good, den, 1.0), 0.0)
    sse = np.maximum(total - alpha * num, 0.0)
    return sse, alpha, max(total, 0.0)


def _vertex(left, mid, right):
    """The vertex's offset of the parabola through (−1, left), (0, mid), (1, right); 0 if it opens down."""
    curvature = left - 2.0 * mid + right
    return 0.5 * (left - right) / curvature if curvature > 0.0 else 0.0


def _parabola(left, mid, right):
    """Vertex offset δ ∈ [−½, ½] of the parabola through (−1, left), (0, mid), (1, right), and its value."""
    curvature = left - 2.0 * mid + right
    ok = curvature > 0.0
    delta = np.where(ok, 0.5 * (left - right) / np.where(ok, curvature, 1.0), 0.0)
    delta = np.clip(delta, -0.5, 0.5)
    return delta, mid - 0.25 * (left - right) * delta


def _solve(y, g, baseline):
    """Sagitta α and sum of squares of the least-squares fit of α g (beside a polynomial of order
    ``baseline``, as in :func:`_scan`) to y, for each row of g: arrays of g's leading shape."""
    g = np.atleast_2d(g)
    if baseline >= 0:  # project the polynomials out of y and of each g
        x = (np.arange(y.size) - 0.5 * (y.size - 1)) / max(y.size, 1)
        B = np.vander(x, baseline + 1, increasing=True)
        Gi = np.linalg.inv(B.T @ B)
        y = y - B @ (Gi @ (B.T @ y))
        g = g - ((g @ B) @ Gi) @ B.T
    num, den = g @ y, np.einsum("ij,ij->i", g, g)
    good = den > 1e-300
    alpha = np.where(good, num / np.where(good, den, 1.0), 0.0)
    return alpha, np.maximum(float(y @ y) - alpha * num, 0.0)


def _polish(m, y, on, J, step, baseline, wavelength, shift, bounds, vertex):
    """A Newton step of the exact sum of squares from the grid's vertex: S exactly at ±1 % in λ and ±¼ sample
    in the centre, a parabola along each through the vertex's S, their minimum (within those steps)
    evaluated exactly. Returns (λ, shift, α, S, g), the best of the vertex, the four points and that
    minimum; ``vertex`` is the vertex's."""
    P = np.array([-1.0, 1.0, 0.0, 0.0])
    Q = np.array([0.0, 0.0, -1.0, 1.0])
    lams = np.clip(wavelength * GRID_RATIO ** (0.25 * P), *bounds)
    shifts = shift + 0.25 * Q
    g = _dip_unit(m, (on[None, :] - (shifts[:, None] + J)) * step, lams[:, None])
    alpha, sse = _solve(y, g, baseline)
    candidates = [vertex] + [(float(lams[i]), float(shifts[i]), float(alpha[i]), float(sse[i]), g[i])
                             for i in range(4)]
    dp, dq = (float(np.clip(_vertex(sse[i], vertex[3], sse[j]), -1.0, 1.0)) for i, j in ((0, 1), (2, 3)))
    if dp or dq:  # within the stencil
        lam_v = float(np.clip(wavelength * GRID_RATIO ** (0.25 * dp), *bounds))
        shift_v = shift + 0.25 * dq
        g_v = _dip_unit(m, (on - (shift_v + J)) * step, lam_v)
        a_v, s_v = _solve(y, g_v, baseline)
        candidates.append((lam_v, shift_v, float(a_v[0]), float(s_v[0]), g_v))
    return min(candidates, key=lambda item: item[3])


class _Located(NamedTuple):
    centre: int
    wavelength: float
    footprint: tuple
    hump: bool


def _locate(searched, segment, lo, hi, bank, symmetric=True):
    """Stage 1: the best dip of the coarse grid with its centre in samples [lo, hi], compared with the
    searched signal over [lo, hi] (a defect's marked lobes); ``hump`` if a negative sagitta fits better
    and no dip explains :data:`HUMP_ENERGY` of the lobes' energy.

    A symmetric operator's dip (and hump) is centred on an extreme of the signal it makes, so only the
    extremes of [lo, hi] and their neighbours are tried; a causal one's anywhere in [lo, hi].
    """
    rows = np.arange(0, bank.wavelengths.size, _COARSE)
    J = bank.half
    win = _window(searched, segment, lo - J, hi - lo + 1 + 2 * J, (lo, hi + 1))
    part = searched[lo:hi + 1]
    if symmetric and part.size > 2:
        inner = np.flatnonzero((np.diff(np.sign(np.diff(part))) != 0)) + 1
        extremes = np.unique(np.concatenate([inner, [int(np.argmax(part)), int(np.argmin(part))]]))
        shifts = np.unique(np.clip(np.concatenate([extremes - 1, extremes, extremes + 1]), 0, part.size - 1))
    else:
        shifts = np.arange(part.size)
    sse, alpha, total = _scan(win, bank.templates[rows], bank.squares[rows], -1, shifts=shifts)
    best_hump = float(sse.min())
    sse = np.where(alpha > 0.0, sse, total)
    # a hump only where no dip explains the lobes (at least half their energy): a long dip band-passed
    # has side lobes that a hump centred on one fits nearly as well, and a dip dropped is a defect missed
    hump = best_hump < float(sse.min()) and float(sse.min()) > (1.0 - HUMP_ENERGY) * total
    r, k = np.unravel_index(np.argmin(sse), sse.shape)
    centre = lo + int(shifts[r])
    g = np.abs(bank.templates[rows[k]])
    big = np.flatnonzero(g >= FOOTPRINT * g.max())
    first, last = centre + big[0] - J, centre + big[-1] - J
    widen = max(int(np.ceil(0.25 * (last - first))), 2)
    return _Located(centre, float(bank.wavelengths[rows[k]]), (first - widen, last + widen + 1), hump)


def _region(m, located_centre, wavelength, footprint, step):
    """The samples a dip is fitted over: for a raw recording the dip and half a wavelength either
    side (a level and a slope hold there, the line's long waves do not); otherwise its footprint."""
    if m.kind != "raw":
        return footprint
    half = int(np.ceil(max(wavelength, 4.0 * step) / step))
    return (located_centre - half, located_centre + half + 1)


def _profile(win, bank, baseline, S):
    """Per wavelength of the bank: the least sum of squares over the shifts (parabola through the
    best three), the sagitta there and the shift [samples]; and the raw table of sums."""
    sse, alpha, total = _scan(win, bank.templates, bank.squares, baseline)
    sse = np.where(alpha > 0.0, sse, total)
    shifts = np.clip(np.argmin(sse, axis=0), 1, 2 * S - 1)
    cols = np.arange(sse.shape[1])
    delta, s_min = _parabola(sse[shifts - 1, cols], sse[shifts, cols], sse[shifts + 1, cols])
    a0, am, ap = alpha[shifts, cols], alpha[shifts - 1, cols], alpha[shifts + 1, cols]
    a_min = a0 + 0.5 * delta * (ap - am) + 0.5 * delta * delta * (ap - 2.0 * a0 + am)
    return np.clip(s_min, 0.0, sse[shifts, cols]), a_min, shifts + delta, sse


def _edges(lam, sums, ok, limit):
    """The lowest and highest λ consistent with the data: the extreme consistent λ of the grid, each moved
    to where S crosses the limit on the way to its inconsistent neighbour (linear in log λ)."""
    inside = np.flatnonzero(ok)
    edges = []
    for i, j in ((inside[0], inside[0] - 1), (inside[-1], inside[-1] + 1)):
        if 0 <= j < lam.size and sums[j] > sums[i]:
            t = float(np.clip((limit - sums[i]) / (sums[j] - sums[i]), 0.0, 1.0))
            edges.append(float(np.exp(np.log(lam[i]) + t * (np.log(lam[j]) - np.log(lam[i])))))
        else:
            edges.append(float(lam[i]))
    return edges[0], edges[1]


def _around(ok, k):
    """The contiguous run of True in ``ok`` that holds index k: (first, last)."""
    bad = np.flatnonzero(~ok)
    below, above = bad[bad < k], bad[bad > k]
    return (int(below[-1]) + 1 if below.size else 0), (int(above[0]) - 1 if above.size else ok.size - 1)


@lru_cache(maxsize=8)
def _resolution(m: Measurement, step: float, low: float, high: float):
    """What the operator itself resolves: for each wavelength λ_k of the bank, the run of wavelengths
    whose best fit to the noise-free measured dip of λ_k misses it by at most FLOOR of its peak (rms over
    the dip's region). Arrays (lowest, highest) [m], computed once per bank."""
    bank = _bank(m, step, low, high)
    J, S = bank.half, _shift_range(m, step)
    baseline = BASELINE if m.kind == "raw" else -1
    lam = bank.wavelengths
    lowest, highest = np.empty(lam.size), np.empty(lam.size)
    for k in range(lam.size):  # one scan per wavelength of the grid, once
        g = bank.templates[k]
        y = np.zeros(2 * S + 1 + 2 * J)
        y[S:S + 2 * J + 1] = g
        big = np.flatnonzero(np.abs(g) >= FOOTPRINT * np.abs(g).max())
        widen = max(int(np.ceil(0.25 * (big[-1] - big[0]))), 2)
        centre = S + J
        region = _region(m, centre, lam[k], (S + big[0] - widen, S + big[-1] + widen + 1), step)
        win = _window(y, (0, y.size), 0, y.size, region)
        s_min, _, _, _ = _profile(win, bank, baseline, S)
        peak = float(np.max(np.abs(win.y)))
        first, last = _around(s_min <= win.w.sum() * (FLOOR * peak) ** 2, k)
        lowest[k], highest[k] = lam[first], lam[last]
    return lowest, highest


def _fit_located(m, level, segment, located, bank, step, chainage, peak, bounds):
    """Stage 2: the fit in the measured domain around a located dip (module docstring)."""
    J, S = bank.half, _shift_range(m, step)
    region = _region(m, located.centre, located.wavelength, located.footprint, step)
    region = (max(region[0], segment[0]), min(region[1], segment[1]))
    baseline = BASELINE if m.kind == "raw" else -1
    centre = located.centre
    for _ in range(4):  # re-centre while the best shift is the range's last
        win = _window(level, segment, centre - S - J, 2 * S + 1 + 2 * J, region)
        s_min, a_min, shifts, sse = _profile(win, bank, baseline, S)
        k = int(np.argmin(s_min))
        whole = int(np.argmin(sse[:, k]))
        if 0 < whole < 2 * S:
            break
        centre += whole - S
    n = float(win.w.sum())
    lam = bank.wavelengths
    dk = float(_parabola(s_min[k - 1], s_min[k], s_min[k + 1])[0]) if 0 < k < lam.size - 1 else 0.0
    on = np.flatnonzero(win.w)
    y = win.y[on]
    wavelength, shift = float(np.clip(lam[k] * GRID_RATIO ** dk, lam[0], lam[-1])), float(shifts[k])
    g = _dip_unit(m, (on - (shift + J)) * step, wavelength)
    a, s_exact = (float(v[0]) for v in _solve(y, g, baseline))
    if s_exact <= n * (FLOOR * abs(a) * float(np.abs(g).max(initial=0.0))) ** 2:
        # a misfit under the model's precision: the grid's parabolas are not precise enough, polish
        wavelength, shift, a, s_exact, g = _polish(m, y, on, J, step, baseline, wavelength, shift,
                                                   (lam[0], lam[-1]), (wavelength, shift, a, s_exact, g))
    at = win.start + J + shift
    i0 = int(np.floor(at))
    centre_m = float(chainage[i0] + (at - i0) * step)
    # the wavelengths consistent with the data
    peak_fit = abs(a) * float(np.max(np.abs(g), initial=0.0))
    limit = CONSISTENT ** 2 * min(s_exact, float(s_min[k])) + n * (FLOOR * peak_fit) ** 2
    # the grid and the fit itself, in order of λ
    at_fit = int(np.searchsorted(lam, wavelength))
    lam_all, s_all, a_all = (np.concatenate([v[:at_fit], [x], v[at_fit:]])
                             for v, x in ((lam, wavelength), (s_min, s_exact), (a_min, a)))
    ok = (s_all <= limit) & (a_all > 0.0)
    ok[at_fit] = True
    consistent = np.vstack([lam_all[ok], a_all[ok]])
    low, high = _edges(lam_all, s_all, ok, limit)
    # what the operator resolves at this wavelength
    lowest, highest = _resolution(m, step, *bounds)
    r_low, r_high = float(lowest[k]), float(highest[k])
    notes = []
    if r_low <= lam[0] or r_high >= lam[-1]:
        notes.append(f"{m.name} cannot tell this dip from one at the search's bound "
                     f"{lam[0] if r_low <= lam[0] else lam[-1]:.3g} m")
    if r_high / r_low > RESOLVED:
        notes.append(f"{m.name} shows dips from {r_low:.3g} to {r_high:.3g} m alike (within {FLOOR:.0%} of "
                     "the peak)")
    if m.kind == "band" and not m.band[0] <= wavelength <= m.band[1]:
        notes.append(f"λ outside band {m.name} ({m.band[0]:g}–{m.band[1]:g} m) is decided by the filter's "
                     "reading beyond its edges")
    return Fit(centre_m, wavelength, max(a, 0.0), float(np.sqrt(s_exact / max(n, 1.0))), not notes,
               (low, high), consistent, float(peak), "; ".join(notes))


def _prepare(rec, wavelengths, searched=None):
    m = rec.measured
    if wavelengths is None:
        low, high = wavelength_bounds(m, rec.step)
    else:
        try:
            low, high = (float(v) for v in wavelengths)
        except (TypeError, ValueError):
            raise ValueError(f"wavelengths must be a pair (shortest, longest) [m]; got {wavelengths!r}") from None
        low = float(check("wavelengths[0]", low, "m", 2.0 * rec.step, low_open=True,
                          hint="A dip needs more than two samples per wavelength."))
        high = float(check("wavelengths[1]", high, "m", low * GRID_RATIO ** 2,
                           500.0 if m.kind == "band" else None, hint="It must exceed wavelengths[0]."))
    s = _searched_of(rec, searched)
    bank_m = _bank(m, rec.step, low, high)
    # another operator searches the wavelengths fitted only: it is asked for a part of the range
    bank_s = bank_m if s == m else _bank(s, rec.step, *((low, high) if searched is not None else
                                                        wavelength_bounds(s, rec.step)))
    return m, s, bank_m, bank_s, (low, high)


def _segment_of(rec, i):
    starts = np.array([a for a, _ in rec.segments])
    j = int(np.searchsorted(starts, i, side="right") - 1)
    return j, rec.segments[j]


def fit_dip(rec: Recording, rail: str, near, *, within=10.0, wavelengths=None) -> Fit:
    r"""Fit one cosine dip near a chainage, in the recording's measured domain.

    .. math:: \min_{c, \lambda} \min_{\alpha} \sum_i w_i \left[y_i - \alpha\, g(x_i - c; \lambda)\right]^2

    (with a level and a slope for a raw recording; module docstring).

    Parameters
    ----------
    rec : Recording
        The recording. [-]
    rail : {"left", "right"}
        The rail. [-]
    near : float
        A chainage near the dip's centre. [m]
    within : float, optional
        The dip's centre is searched within this distance of ``near``, > 0 (default 10 m). [m]
    wavelengths : (float, float), optional
        The wavelengths searched (default :func:`wavelength_bounds`). [m]

    Returns
    -------
    Fit

    Examples
    --------
    A 12 m, 8 mm dip at chainage 300 m seen by a 62-ft chord, on a clean line:

    >>> from railnb.recording import synthetic
    >>> rec = synthetic(600.0, spectrum=None, dips=[(300.0, 12.0, 0.008, "left")], measured=("chord", 18.8976))
    >>> f = fit_dip(rec, "left", 302.0)
    >>> round(f.centre, 2), round(f.wavelength, 2), round(f.sagitta * 1e3, 2), f.identifiable
    (300.0, 12.0, 8.0, True)
    """
    if not isinstance(rec, Recording):
        raise ValueError(f"rec must be a railnb.recording.Recording; got {type(rec).__name__}")
    level = rec.level(rail)
    near = float(check("near", near, "m", float(rec.chainage[0]), float(rec.chainage[-1])))
    within = float(check("within", within, "m", 0.0, low_open=True))
    m, s, bank_m, bank_s, bounds = _prepare(rec, wavelengths)
    i = int(np.searchsorted(rec.chainage, near))
    _, segment = _segment_of(rec, min(i, len(rec) - 1))
    lo = max(int(np.searchsorted(rec.chainage, near - within)), segment[0])
    hi = min(int(np.searchsorted(rec.chainage, near + within, side="right")) - 1, segment[1] - 1)
    searched = level if s == m else measure(level[segment[0]:segment[1]], rec.step, s)
    offset = 0 if s == m else segment[0]
    seg_s = segment if s == m else (0, segment[1] - segment[0])
    located = _locate(searched, seg_s, lo - offset, hi - offset, bank_s, _symmetric(s))
    located = _Located(located.centre + offset, located.wavelength,
                       (located.footprint[0] + offset, located.footprint[1] + offset), located.hump)
    peak = float(np.max(np.abs(searched[lo - offset:hi - offset + 1])))
    return _fit_located(m, level, segment, located, bank_m, rec.step, rec.chainage, peak, bounds)


class DipView(NamedTuple):
    """A fitted dip beside the data it was fitted to, in the measured domain (:func:`dip_view`)."""

    #: Chainage of the samples shown. [m]
    chainage: np.ndarray
    #: The measured signal, less the fit's level and slope for a raw recording. [m]
    measured: np.ndarray
    #: The fitted dip as the recording system reports it (:func:`measured_dip`). [m]
    fitted: np.ndarray
    #: True on the samples the fit is made over (a raw recording: the dip and half a wavelength either side). [-]
    fitted_over: np.ndarray
    #: rms of measured − fitted over those samples. [m]
    residual: float


def dip_view(rec: Recording, rail: str, centre, wavelength, sagitta, *, margin=None) -> DipView:
    r"""The measured signal around a fitted dip and the dip itself, in the recording's measured domain.

    .. math:: y_i - (b_0 + b_1 x_i) \quad 	ext{beside} \quad lpha\, g(x_i - c; \lambda)

    with (b₀, b₁) the least-squares level and slope of y − αg over the samples the fit is made
    over (a raw recording's long waves, which the fit takes out the same way; none for a band or
    a chord), extended over the view.

    Parameters
    ----------
    rec : Recording
        The recording. [-]
    rail : {"left", "right"}
        The rail. [-]
    centre, wavelength, sagitta : float
        The fitted dip (a row of :func:`find_defects`). [m]
    margin : float, optional
        Shown either side of the dip beyond half its wavelength (default: a wavelength, at least
        10 m). [m]

    Returns
    -------
    DipView

    Examples
    --------
    >>> from railnb.recording import synthetic
    >>> rec = synthetic(400.0, spectrum=None, dips=[(200.0, 10.0, 0.010, "left")])
    >>> v = dip_view(rec, "left", 200.0, 10.0, 0.010)
    >>> round(float(v.fitted.max()) * 1e3, 3), round(v.residual * 1e6, 3)
    (10.0, 0.0)
    """
    if not isinstance(rec, Recording):
        raise ValueError(f"rec must be a railnb.recording.Recording; got {type(rec).__name__}")
    level = rec.level(rail)
    c = float(check("centre", centre, "m", float(rec.chainage[0]), float(rec.chainage[-1])))
    lam = float(check("wavelength", wavelength, "m", 0.0, 500.0, low_open=True))
    alpha = float(check("sagitta", sagitta, "m", 0.0))
    margin = max(lam, 10.0) if margin is None else float(check("margin", margin, "m", 0.0))
    i = min(int(np.searchsorted(rec.chainage, c)), len(rec) - 1)
    _, (a, z) = _segment_of(rec, i)
    shown = (rec.chainage >= c - 0.5 * lam - margin) & (rec.chainage <= c + 0.5 * lam + margin)
    shown[:a] = False
    shown[z:] = False
    x = rec.chainage[shown]
    y = level[shown]
    g = measured_dip(x - c, lam, alpha, rec.measured)
    if rec.measured.kind == "raw":
        over = np.abs(x - c) <= max(lam, 4.0 * rec.step)
    else:
        big = np.abs(g) >= FOOTPRINT * max(float(np.abs(g).max(initial=0.0)), 1e-300)
        over = big if big.any() else np.ones(x.size, dtype=bool)
    if rec.measured.kind == "raw" and over.sum() > BASELINE + 1:
        B = np.vander(x - c, BASELINE + 1, increasing=True)
        coef, *_ = np.linalg.lstsq(B[over], (y - g)[over], rcond=None)
        y = y - B @ coef
    misfit = (y - g)[over]
    return DipView(x, y, g, over, float(np.sqrt(np.mean(misfit ** 2))) if misfit.size else 0.0)


#: The most dips fitted in one group of marks (each fitted dip is taken out of the signal before the next). [-]
_MOST_PER_GROUP = 5


def _fit_group(m, s, b, level, chainage, segment, g0, g1, margin, threshold, bank_m, bank_s, bounds, step):
    """The dips of one group of marks [g0, g1] of the searched signal ``b``: located, fitted, taken out of
    the signal (searched and measured domain), and again while a mark of the group is left — two dips less
    than the join apart are two fits. Returns the fits and whether the first was a hump (then none)."""
    pad = bank_s.half + bank_m.half + 2 * margin + 2 * int(np.ceil(bounds[1] / step))
    a, z = max(segment[0], g0 - pad), min(segment[1], g1 + pad + 1)
    local = (0, z - a)
    work = b[a:z].copy()
    same = s == m
    measured = work if same else level[a:z].copy()
    lo, hi = max(g0 - margin, a) - a, min(g1 + margin, z - 1) - a
    fits = []
    for _ in range(_MOST_PER_GROUP):
        located = _locate(work, local, lo, hi, bank_s, _symmetric(s))
        if located.hump:
            return fits, not fits
        peak = float(np.max(np.abs(work[g0 - a:g1 - a + 1])))
        fit = _fit_located(m, measured, local, located, bank_m, step, chainage[a:z], peak, bounds)
        if any(abs(fit.centre - f.centre) <= 0.25 * min(fit.wavelength, f.wavelength) for f in fits):
            break  # the same dip again: what is left of it is misfit, not another dip
        fits.append(fit)
        if _explained(work, g0 - a, g1 - a, chainage[a:z], fit, bank_s, threshold):
            break
        # take the fitted dip out of each domain: the sampled dip through the operator's sampled twin (as the
        # searched signal of a raw recording was made; within 3e-3 of the closed form for a band)
        c = int(np.searchsorted(chainage[a:z], fit.centre))
        for signal, op in ((work, s),) if same else ((work, s), (measured, m)):
            reach = int(np.ceil((fit.wavelength / 2.0 + 3.0 * _reach(op)) / step)) + 1
            i0, i1 = max(c - reach, 0), min(c + reach + 1, z - a)
            eta = fit.sagitta * _cosine_dip(chainage[a + i0:a + i1] - fit.centre, fit.wavelength)
            signal[i0:i1] -= _operate(op, eta, step)
        if np.max(np.abs(work[g0 - a:g1 - a + 1])) < threshold:
            break
    return fits, False


def _explained(work, first, last, chainage, fit, bank, threshold):
    """True if every mark of samples [first, last] lies where the fitted dip's own searched signal (the
    bank's dip of the nearest λ) reaches half the threshold: no other dip is needed there."""
    marks = np.flatnonzero(np.abs(work[first:last + 1]) >= threshold) + first
    k = int(np.argmin(np.abs(np.log(bank.wavelengths / fit.wavelength))))
    j = np.rint((chainage[marks] - fit.centre) / (chainage[1] - chainage[0])).astype(int) + bank.half
    inside = (j >= 0) & (j < bank.templates.shape[1])
    own = np.zeros(marks.size)
    own[inside] = fit.sagitta * np.abs(bank.templates[k, j[inside]])
    return bool((own >= 0.5 * threshold).all())


def _groups(signal, segments, threshold, join_samples):
    """(first, last) sample of each group of marks |signal| ≥ threshold, joined within a segment."""
    marked = np.abs(signal) >= threshold
    seg_id = np.zeros(signal.size, dtype=np.int64)
    seg_id[[a for a, _ in segments[1:]]] = 1
    seg_id = np.cumsum(seg_id)
    prev = np.concatenate([[False], marked[:-1] & (seg_id[1:] == seg_id[:-1])])
    nxt = np.concatenate([marked[1:] & (seg_id[1:] == seg_id[:-1]), [False]])
    starts = np.flatnonzero(marked & ~prev)
    ends = np.flatnonzero(marked & ~nxt)
    if starts.size == 0:
        return starts, ends
    new = np.ones(starts.size, dtype=bool)
    new[1:] = (starts[1:] - ends[:-1] > join_samples) | (seg_id[starts[1:]] != seg_id[ends[:-1]])
    first = starts[new]
    last = np.maximum.reduceat(ends, np.flatnonzero(new))
    return first, last


def find_defects(rec: Recording, threshold, *, wavelengths=None, rails=None, both_within=0.25, searched=None):
    r"""The isolated dips of a recording: found in the searched signal, fitted in the measured domain.

    .. math:: |b(x)| \ge b_{thr} \ \Rightarrow\ \text{a defect's lobe}, \qquad
              \text{each defect: } \min_{c, \lambda, \alpha}
              \textstyle\sum w \left[y - \alpha g(x - c; \lambda)\right]^2

    with b the searched signal (:func:`searched_signal`: D1 of a raw recording, the measured
    channel otherwise) and g the measured dip of unit sagitta (module docstring). Marks closer
    than the operator's reach are one defect's lobes; a group that holds more than one dip is
    fitted dip by dip, each taken out of the signal before the next.

    Parameters
    ----------
    rec : Recording
        The recording. [-]
    threshold : float
        The magnitude of the searched signal that marks a defect, > 0 — in the searched
        signal's own quantity (D1 level for a raw recording). [m]
    wavelengths : (float, float), optional
        The wavelengths the fit searches (default :func:`wavelength_bounds`). [m]
    rails : sequence of str, optional
        The rails to search (default every rail recorded). [-]
    both_within : float, optional
        Dips on the two rails are one defect (``rail="both"``) when their centres are within
        this fraction of the shorter wavelength, in [0, 1] (default 0.25). [-]
    searched : str, tuple or Measurement, optional
        Search a raw recording in another operator of its level (:func:`searched_signal`),
        e.g. ``("chord", 3.0)`` for the dips shorter than D1's band, with ``wavelengths`` the
        range it is to find; the fit stays in the measured domain. [-]

    Returns
    -------
    pandas.DataFrame
        One row per defect, sorted by chainage: ``chainage`` [m, the dip's centre], ``rail``
        ("left", "right", "both"), ``wavelength`` [m], ``sagitta`` [m], ``residual`` [m, rms
        misfit over the footprint], ``identifiable``, ``wavelength_low``, ``wavelength_high``
        [m, the λ consistent with the data], ``sagitta_at_low``, ``sagitta_at_high`` [m, the
        best sagitta at those], ``consistent`` (an array of shape (2, n): each consistent λ
        and its best α [m]), ``peak`` [m, the searched signal's largest magnitude over the
        defect], ``fitted_on`` (the rail whose fit is given), ``segment`` (its index in
        ``rec.segments``), ``note`` (why λ is not resolved). ``attrs`` holds the units
        (:data:`DEFECT_UNITS`), the threshold, what was searched and fitted, and the humps
        left out.

    Examples
    --------
    Two dips in a raw recording of a clean line, one on both rails:

    >>> from railnb.recording import synthetic
    >>> rec = synthetic(1000.0, spectrum=None, dips=[(300.0, 8.0, 0.006, "both"), (700.0, 15.0, 0.010, "right")])
    >>> table = find_defects(rec, 0.002)
    >>> table[["chainage", "rail", "wavelength"]].round(2).values.tolist()
    [[300.0, 'both', 8.0], [700.0, 'right', 15.0]]
    >>> [round(a * 1e3, 2) for a in table["sagitta"]]
    [6.0, 10.0]
    """
    import pandas as pd

    if not isinstance(rec, Recording):
        raise ValueError(f"rec must be a railnb.recording.Recording; got {type(rec).__name__}")
    threshold = float(check("threshold", threshold, "m", 0.0, low_open=True))
    both_within = float(check("both_within", both_within, "-", 0.0, 1.0))
    rails = rec.rails if rails is None else tuple(rails)
    for rail in rails:
        rec.level(rail)
    m, s, bank_m, bank_s, bounds = _prepare(rec, wavelengths, searched)
    searched = searched_signal(rec, searched)
    step = rec.step
    join = int(np.ceil(_join(s) / step))
    margin = _shift_range(s, step)
    starts = np.array([a for a, _ in rec.segments])
    found, humps = [], 0
    for rail in rails:
        b = searched[rail]
        first, last = _groups(b, rec.segments, threshold, join)
        seg_index = np.searchsorted(starts, first, side="right") - 1
        for g0, g1, j in zip(first, last, seg_index):  # a few groups per km
            fits, hump = _fit_group(m, s, b, rec.level(rail), rec.chainage, rec.segments[j], g0, g1, margin,
                                    threshold, bank_m, bank_s, bounds, step)
            humps += hump
            found += [(rail, int(j), fit) for fit in fits]
    found = _one_per_dip(found, both_within)
    table = pd.DataFrame(_columns(found), columns=list(DEFECT_UNITS))
    table = table.sort_values("chainage", kind="stable", ignore_index=True)
    table.attrs.update(units=dict(DEFECT_UNITS), threshold=threshold, searched=s.label, measured=m.label,
                       humps_left_out=humps, rails=rails)
    return table


def _same(f, g, within):
    close = abs(f.centre - g.centre) <= within * min(f.wavelength, g.wavelength)
    similar = max(f.wavelength, g.wavelength) / min(f.wavelength, g.wavelength) <= 1.5
    overlap = f.wavelength_range[0] <= g.wavelength_range[1] and g.wavelength_range[0] <= f.wavelength_range[1]
    return close and (similar or overlap)


def _one_per_dip(found, within):
    """One row per dip: the same dip found twice on one rail (two groups of its lobes) once, the better
    fit; the same dip on both rails one row, ``rail="both"``, with the deeper rail's fit."""
    by_rail = {}
    for rail, j, fit in sorted(found, key=lambda item: item[2].centre):
        kept = by_rail.setdefault(rail, [])
        if kept and kept[-1][0] == j and _same(fit, kept[-1][1], 0.25):
            if fit.residual < kept[-1][1].residual:
                kept[-1] = (j, fit)
            continue
        kept.append((j, fit))
    rows = {(rail, i): (rail, j, fit, False) for rail, items in by_rail.items() for i, (j, fit) in enumerate(items)}
    if len(by_rail) == 2:
        left, right = by_rail["left"], by_rail["right"]
        centres = np.array([fit.centre for _, fit in right])
        pairs = []
        for i, (j, fit) in enumerate(left):  # each left dip against the right dips near it
            reach = within * fit.wavelength
            for k in range(int(np.searchsorted(centres, fit.centre - reach)),
                           int(np.searchsorted(centres, fit.centre + reach, side="right"))):
                if right[k][0] == j and _same(fit, right[k][1], within):
                    pairs.append((abs(fit.centre - right[k][1].centre), i, k))
        used = set()
        for _, i, k in sorted(pairs):
            if ("left", i) in used or ("right", k) in used:
                continue
            used.update({("left", i), ("right", k)})
            (j, f), (_, g) = left[i], right[k]
            rail, fit = ("left", f) if f.sagitta >= g.sagitta else ("right", g)
            del rows[("left", i)], rows[("right", k)]
            rows[("both", i)] = (rail, j, fit, True)
    return list(rows.values())


def _columns(kept):
    out = {name: [] for name in DEFECT_UNITS}
    for rail, j, fit, both in kept:
        lam, alpha = fit.consistent
        low, high = int(np.argmin(lam)), int(np.argmax(lam))
        for name, value in (("chainage", fit.centre), ("rail", "both" if both else rail),
                            ("wavelength", fit.wavelength), ("sagitta", fit.sagitta), ("residual", fit.residual),
                            ("identifiable", fit.identifiable), ("wavelength_low", fit.wavelength_range[0]),
                            ("wavelength_high", fit.wavelength_range[1]), ("sagitta_at_low", float(alpha[low])),
                            ("sagitta_at_high", float(alpha[high])), ("peak", fit.peak), ("fitted_on", rail),
                            ("segment", j), ("note", fit.note), ("consistent", fit.consistent)):
            out[name].append(value)
    return out
