r"""Closed-form zero-phase Butterworth band-pass of a cosine dip (the machinery of
:func:`railnb.limits.band_mean_to_peak`).

The filter
----------
In spatial frequency ν [cycles/m] the filter is a Butterworth high-pass of order N
with cut-off ν_a = 1/λ_long, in cascade with a Butterworth low-pass of order N with
cut-off ν_b = 1/λ_short, applied forward and backward (zero phase), so that its
frequency response is real and equal to the squared Butterworth magnitudes:

.. math:: H(\nu) = \frac{1}{1 + (\nu_a/\nu)^{2N}}\;\frac{1}{1 + (\nu/\nu_b)^{2N}}
          = \frac{\nu^{2N}\,\nu_b^{2N}}{(\nu^{2N} + \nu_a^{2N})(\nu^{2N} + \nu_b^{2N})}.

Its kernel (impulse response), by residues in the upper half plane (H is even, decays
as ν^{-2N} and has simple poles at ν^{2N} = -ν_a^{2N} and ν^{2N} = -ν_b^{2N}), is a
sum of decaying complex exponentials,

.. math:: K(x) = \sum_p A_p\, e^{2\pi i p |x|}, \qquad
          A_p = 2\pi i\,\mathrm{Res}_{\nu=p} H,

with Res = p ν_b^{2N} / (2N (ν_b^{2N} - ν_a^{2N})) at the N upper poles of the
high-pass family and minus the same expression at those of the low-pass family.

The dip
-------
Centred at u = 0, a cosine dip of sagitta α is η(v) = (α/2)(1 + cos 2πv/λ) for
|v| ≤ λ/2 and 0 elsewhere. Its filtered profile η_f = K * η is, term by term,
∫ e^{iβ|u − v|} e^{iγv} dv over the dip with β = 2πp and γ ∈ {0, ±2π/λ}, an
elementary integral (split at v = u when the point u lies on the dip). The result is
exact up to rounding; ``tests/test_limits.py`` checks it against filtering the
sampled dip with ``scipy.signal.sosfiltfilt`` and against an FFT with the same H.

The peak
--------
η_f is even in u. Its largest magnitude is searched on u ∈ [0, λ/2 + 3 λ_long]: beyond,
the slowest pole's envelope has fallen by e^{−6π sin(π/2N)} from the dip's edge
(7e-4 at N = 4, 0.025 at N = 8), so no larger extreme lies there. A grid of spacing
λ_short/40 shared by a chunk of wavelengths (a real matrix product over the poles, no
exponential per cell) locates it; a golden-section search over the two neighbouring
grid intervals refines it (48 steps: the bracket shrinks by 1e-10).
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np

_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


@lru_cache(maxsize=16)
def impulse_poles(short: float, long: float, order: int):
    """Upper-half-plane poles p [1/m] and amplitudes A_p [1/m] of the impulse response."""
    ka, kb = 1.0 / long, 1.0 / short
    n = int(order)
    roots = np.exp(1j * np.pi * (2 * np.arange(n) + 1) / (2 * n))
    pa, pb = ka * roots, kb * roots
    scale = kb ** (2 * n) / (2 * n * (kb ** (2 * n) - ka ** (2 * n)))
    residues = np.concatenate([pa * scale, -pb * scale])
    poles = np.concatenate([pa, pb])
    poles.setflags(write=False)
    amplitudes = 2j * np.pi * residues
    amplitudes.setflags(write=False)
    return poles, amplitudes


def response(k, short: float, long: float, order: int):
    """The filter's real, zero-phase frequency response H(k) (``k`` in 1/m, any sign)."""
    k = np.abs(np.asarray(k, dtype=float))
    n = int(order)
    with np.errstate(divide="ignore", over="ignore"):
        high = np.where(k > 0.0, 1.0 / (1.0 + (1.0 / (long * k)) ** (2 * n)), 0.0)
    return high / (1.0 + (short * k) ** (2 * n))


def _coefficients(wavelength, short: float, long: float, order: int):
    """Per-wavelength coefficients of the closed form (arrays over λ and the poles).

    With β = 2πp, ω = 2π/λ, h = λ/2 and the three terms γ ∈ {0, +ω, −ω} of the dip
    (weights 1, ½, ½), η_f/α = ½ Re of

    * on the dip (|u| < h):  base(u) − Σ A_p P_p e^{iβ(u+h)} + Σ A_p M_p e^{iβ(h−u)},
    * beyond it (|u| ≥ h):        − Σ A_p P_p e^{iβ(u+h)} + Σ A_p Q_p e^{iβ(u−h)},

    with base(u) = Σ_γ w_γ K_γ e^{iγu}, K_γ = Σ_p A_p [1/(i(γ−β)) − 1/(i(γ+β))],
    P_p = Σ_γ w_γ e^{−iγh}/(i(γ−β)), M_p = Σ_γ w_γ e^{iγh}/(i(γ+β)) and
    Q_p = Σ_γ w_γ e^{iγh}/(i(γ−β)). Every exponential decays (Im β > 0).
    """
    poles, amplitudes = impulse_poles(short, long, order)
    lam = np.asarray(wavelength, dtype=float)[..., None]
    beta = 2.0 * np.pi * poles
    half = lam / 2.0
    K = []
    P = M = Q = 0.0
    for sign, weight in ((0.0, 1.0), (1.0, 0.5), (-1.0, 0.5)):
        g = sign * 2.0 * np.pi / lam
        K.append(weight * np.sum(amplitudes * (1.0 / (1j * (g - beta)) - 1.0 / (1j * (g + beta))), axis=-1))
        P = P + weight * np.exp(-1j * g * half) / (1j * (g - beta))
        M = M + weight * np.exp(1j * g * half) / (1j * (g + beta))
        Q = Q + weight * np.exp(1j * g * half) / (1j * (g - beta))
    return beta, half, K, amplitudes * P, amplitudes * M, amplitudes * Q


def _base(u, lam, K):
    omega = 2.0 * np.pi / lam
    return K[0] + K[1] * np.exp(1j * omega * u) + K[2] * np.exp(-1j * omega * u)


def filtered_dip(u, wavelength, short: float, long: float, order: int):
    """η_f(u)/α: the filtered cosine dip of unit sagitta, u measured from its centre [m].

    ``u`` and ``wavelength`` broadcast together; the result is a real float array.
    """
    u, lam = np.broadcast_arrays(np.abs(np.asarray(u, dtype=float)), np.asarray(wavelength, dtype=float))
    return _evaluate(u, lam, _coefficients(lam, short, long, order))


def _evaluate(u, lam, coefficients):
    """η_f/α at |u| for wavelengths ``lam`` of the same shape, coefficients precomputed."""
    beta, half, K, AP, AM, AQ = coefficients
    uu = u[..., None]
    inside = uu < half
    near = np.exp(1j * beta * (uu + half))
    far = np.exp(1j * beta * np.abs(uu - half))
    total = -np.sum(AP * near, axis=-1) + np.sum(np.where(inside, AM, AQ) * far, axis=-1)
    total = total + np.where(u < lam / 2.0, _base(u, lam, K), 0.0)
    return 0.5 * total.real


def _filtered_on_grid(u, wavelength, short, long, order):
    """The same as :func:`filtered_dip` on one grid ``u`` (1-D) shared by all wavelengths
    (1-D): real matrix products over the poles, (n_λ × 2N) @ (2N × n_u), no per-cell exp
    (only the real part is formed: Re(C E) = Re C Re E − Im C Im E)."""
    coefficients = _coefficients(wavelength, short, long, order)
    beta, half, K, AP, AM, AQ = coefficients
    lam = np.asarray(wavelength, dtype=float)[:, None]
    h_max = float(half.max())
    if float(np.max(beta.imag)) * h_max > 600.0:  # e^{-iβu} would overflow: cell by cell
        return _evaluate(*np.broadcast_arrays(u[None, :], lam), coefficients=_coefficients(
            np.broadcast_to(lam, (lam.shape[0], u.size)), short, long, order))
    eh = np.exp(1j * beta * half)  # (n_λ, 2N), |.| ≤ 1
    e_pos = np.exp(1j * np.outer(beta, u))  # (2N, n_u), decays with u
    e_neg = np.exp(-1j * np.outer(beta, np.minimum(u, h_max)))  # grows; only used for u < h

    def real_product(c, e):  # einsum, not BLAS: a threaded BLAS on a short inner
        # dimension (2N) was 3-100x slower on a shared machine
        return np.einsum("ip,pu->iu", c.real, e.real) - np.einsum("ip,pu->iu", c.imag, e.imag)

    near = real_product(-AP * eh, e_pos)
    theta = 2.0 * np.pi * u[None, :] / lam
    base = (K[0].real[:, None] + (K[1] + K[2]).real[:, None] * np.cos(theta)
            - (K[1] - K[2]).imag[:, None] * np.sin(theta))
    inside = u[None, :] < lam / 2.0
    on = real_product(AM * eh, e_neg) + base
    off = real_product(AQ / eh, e_pos)
    return 0.5 * (near + np.where(inside, on, off))


def peak(wavelength, short: float, long: float, order: int):
    """Largest |η_f|/α over the whole line, its signed value and its |u| [m].

    ``wavelength`` is a 1-D float array (≤ 500 m); returns three arrays of its shape.
    """
    lam = np.asarray(wavelength, dtype=float).ravel()
    out_abs = np.empty_like(lam)
    out_signed = np.empty_like(lam)
    out_u = np.empty_like(lam)
    step = short / 40.0
    order_idx = np.argsort(lam)
    start = 0
    while start < lam.size:
        # a chunk of wavelengths shares one grid on [0, max λ/2 + 3 λ_long]
        stop = start + 1
        while stop < lam.size:
            span = lam[order_idx[stop]] / 2.0 + 3.0 * long
            if (stop - start + 1) * span / step > 400_000 or lam[order_idx[stop]] > 2.0 * lam[order_idx[start]] + 10.0 * short:
                break
            stop += 1
        idx = order_idx[start:stop]
        span = lam[idx].max() / 2.0 + 3.0 * long
        grid = np.linspace(0.0, span, int(np.ceil(span / step)) + 1)
        y = _filtered_on_grid(grid, lam[idx], short, long, order)
        rows = np.arange(idx.size)
        i = np.argmax(np.abs(y), axis=1)
        du = grid[1] - grid[0]
        lo = np.maximum(grid[i] - du, 0.0)
        hi = grid[i] + du
        coefficients = _coefficients(lam[idx], short, long, order)
        u_best = _golden(lambda uu: -np.abs(_evaluate(uu, lam[idx], coefficients)), lo, hi)
        y_best = _evaluate(u_best, lam[idx], coefficients)
        y_grid = y[rows, i]
        better = np.abs(y_best) >= np.abs(y_grid)
        out_abs[idx] = np.where(better, np.abs(y_best), np.abs(y_grid))
        out_signed[idx] = np.where(better, y_best, y_grid)
        out_u[idx] = np.where(better, u_best, grid[i])
        start = stop
    return out_abs, out_signed, out_u


def _golden(f, lo, hi, iterations=48):
    """Vectorised golden-section minimisation of ``f`` on [lo, hi] (unimodal there)."""
    a, b = lo.copy(), hi.copy()
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iterations):
        left = fc < fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        c, d = np.where(left, b - _GOLDEN * (b - a), d), np.where(left, c, a + _GOLDEN * (b - a))
        f_new = f(np.where(left, c, d))
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
    return (a + b) / 2.0


# -- readings of the filter's definition --------------------------------------------------------
#
# A band's definition ("D1: 3 m < λ ≤ 25 m") does not say how sharp its edges are, what the
# response is at the edge wavelengths, nor whether the filter runs once along the line
# (causal) or forward and backward (zero phase). A Reading is one answer to those three
# questions; the closed form above is the zero-phase one with the edges at −6 dB (each
# Butterworth at its cut-off, squared by the second pass).


class Reading(NamedTuple):
    """One reading of a band-pass's definition: a Butterworth high-pass at the band's long edge
    in cascade with a Butterworth low-pass at its short edge."""

    #: Butterworth order of each edge, 1–8. [-]
    order: int = 4
    #: The filter's response at the band's edge wavelengths: "-6 dB" or "-3 dB". [-]
    edge: str = "-6 dB"
    #: "zero": applied forward and backward (zero phase, the response squared); "causal":
    #: once along the line, as a recording car filters while it runs. [-]
    phase: str = "zero"

    @property
    def label(self) -> str:
        """The reading in words."""
        how = "zero-phase (forward and backward)" if self.phase == "zero" else "causal (one pass)"
        return f"{how} Butterworth, order {self.order} per edge, {self.edge.replace('-', '−')} at the band's edges"


EDGES = ("-6 dB", "-3 dB")
PHASES = ("zero", "causal")


def check_reading(reading) -> Reading:
    """``reading`` as a :class:`Reading`, or a ValueError that says what is accepted."""
    if not isinstance(reading, Reading):
        raise ValueError(f"reading must be a railnb._bandpass.Reading(order, edge, phase); got {reading!r}")
    order = reading.order
    if isinstance(order, (bool, np.bool_)) or not isinstance(order, (int, np.integer)) or not 1 <= order <= 8:
        raise ValueError(f"reading.order [-] must be an integer in [1, 8]; got {order!r}")
    if reading.edge not in EDGES:
        raise ValueError(f"reading.edge must be one of {EDGES}; got {reading.edge!r}")
    if reading.phase not in PHASES:
        raise ValueError(f"reading.phase must be one of {PHASES}; got {reading.phase!r}")
    return Reading(int(order), reading.edge, reading.phase)


def cutoffs(short: float, long: float, reading: Reading):
    """The cut-off wavelengths (shortest, longest) [m] of the two Butterworths that put the band's
    edges ``short`` and ``long`` at the reading's level.

    One Butterworth of order N is at |B| = 1/√2 (−3 dB) at its cut-off, and
    |B|² = 1/(1 + x^{2N}) with x the frequency over the cut-off's (its inverse for the
    high-pass). Applied twice (zero phase) the response is |B|², −6 dB at the cut-off.
    For the edge at −3 dB the zero-phase cut-offs move outwards by x^{2N} = √2 − 1; for the
    edge at −6 dB a causal (one-pass) filter's cut-offs move inwards by x^{2N} = 3.
    """
    n = 2 * reading.order
    if reading.phase == "zero":
        x = 1.0 if reading.edge == "-6 dB" else (np.sqrt(2.0) - 1.0) ** (1.0 / n)
    else:
        x = 1.0 if reading.edge == "-3 dB" else 3.0 ** (1.0 / n)
    # the low-pass at the short edge: cut-off frequency ν_b/x, its wavelength short·x; the
    # high-pass at the long edge: cut-off frequency ν_a·x, wavelength long/x
    return short * x, long / x


def sampled(values, step: float, short: float, long: float, reading: Reading, pad=None):
    """A sampled signal through the band-pass as ``reading`` reads it. [same unit as values]

    ``values`` are evenly spaced by ``step`` [m] along the line, without gaps. The ends are
    extended by their mirror image over ``pad`` metres (default three times the band's longest
    wavelength, over which the filter's memory fades) so that a record's first and last
    samples are filtered as the middle is; near an end (within ``pad``) the result still
    depends on that choice, and a caller that needs it exact must keep the filter's context
    there (a longer record). The digital filters are scipy's Butterworths (bilinear,
    prewarped), the discrete twins of the continuous filter of :func:`response`: for a
    step of 1/100 of the short edge they agree to 1e-4 of the peak (tested).
    """
    from scipy import signal

    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"values must be 1-D; got shape {x.shape}")
    short_c, long_c = cutoffs(short, long, reading)
    fs = 1.0 / step
    if fs <= 2.0 / short_c:
        raise ValueError(f"step [m] must be below {short_c / 2:.6g} (half the low-pass cut-off wavelength "
                         f"{short_c:.6g} m, the Nyquist limit) for this band; got {step!r}")
    sos, zi = (a.copy() for a in _sections(reading.order, float(short_c), float(long_c), float(fs)))  # writable
    width = int(np.ceil((3.0 * long if pad is None else float(pad)) / step))
    width = min(width, x.size - 1)
    extended = np.pad(x, width, mode="reflect") if width > 0 else x
    # forward from the steady state of the first sample, and for zero phase backward from the last's:
    # scipy's sosfiltfilt(padtype=None), with the steady state designed once (a third of its time)
    y, _ = signal.sosfilt(sos, extended, zi=zi * extended[0])
    if reading.phase == "zero":
        y, _ = signal.sosfilt(sos, y[::-1], zi=zi * y[-1])
        y = y[::-1]
    return y[width:width + x.size] if width > 0 else y


@lru_cache(maxsize=32)
def _sections(order, short_c, long_c, fs):
    """The digital filters of :func:`sampled` as second-order sections, and their steady state per unit
    input, designed once per band, reading and step: the design (0.8 ms) cost more than filtering a dip's
    thousand samples (0.1 ms)."""
    from scipy import signal

    sos = np.vstack([signal.butter(order, 1.0 / long_c, "highpass", fs=fs, output="sos"),
                     signal.butter(order, 1.0 / short_c, "lowpass", fs=fs, output="sos")])
    zi = signal.sosfilt_zi(sos)
    for a in (sos, zi):
        a.setflags(write=False)  # kept: :func:`sampled` hands out copies
    return sos, zi


def sampled_peak(wavelength: float, short: float, long: float, reading: Reading, points=100):
    """Largest |η_f|/α of a cosine dip of unit sagitta through ``reading``'s filter. [-]

    The dip is sampled with ``points`` samples over the shorter of its wavelength and the short
    edge, in a zero record: for a zero-phase reading six long-edge wavelengths on either side,
    for a causal one from just before the dip (a causal filter at rest stays at rest on zeros)
    to six long-edge wavelengths after it — the filters' memory has faded by then (the slowest
    pole of order 8 to 6e-4). The peak is refined by the parabola through its three samples.
    """
    lam = float(wavelength)
    step = min(lam, short) / points
    tail = 6.0 * long
    head = tail if reading.phase == "zero" else 2.0 * step
    s = np.arange(-head, lam + tail + step / 2, step)
    eta = np.where((s >= 0.0) & (s <= lam), 0.5 * (1.0 - np.cos(2.0 * np.pi * s / lam)), 0.0)
    y = np.abs(sampled(eta, step, short, long, reading, pad=0.0))
    i = int(np.argmax(y))
    if 0 < i < y.size - 1:
        a, b, c = y[i - 1], y[i], y[i + 1]
        denominator = a - 2.0 * b + c
        if denominator < 0.0:
            return float(b - 0.125 * (a - c) ** 2 / denominator)
    return float(y[i])


# -- a zero-phase low-pass of a time signal (EN 14363's force, as railnb reads it) ---------------


def lowpass(values, step: float, cutoff: float, order: int = 4, pad=None):
    """A sampled signal through a Butterworth low-pass of ``order`` at ``cutoff`` [1/unit of
    ``step``], applied forward and backward (zero phase: −6 dB at the cut-off). The ends are
    held at their first and last values over ``pad`` (default four cut-off periods), so that
    a record that starts and ends at rest is filtered as if it went on at rest."""
    from scipy import signal

    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"values must be 1-D; got shape {x.shape}")
    fs = 1.0 / step
    if fs <= 2.0 * cutoff:
        raise ValueError(f"step must be below {0.5 / cutoff:.6g} (half a period of the cut-off) for a "
                         f"low-pass at {cutoff:g}; got {step!r}")
    sos = signal.butter(order, cutoff, "lowpass", fs=fs, output="sos")
    width = int(np.ceil((4.0 / cutoff if pad is None else float(pad)) / step))
    extended = np.concatenate([np.full(width, x[0]), x, np.full(width, x[-1])])
    return signal.sosfiltfilt(sos, extended, padtype=None)[width:width + x.size]


def _tail(short, long, readings):
    """How far the slowest filter of ``readings`` reaches beyond the dip: its slowest high-pass
    pole's fade to e^{-7.4}, 7.4/(2π sin(π/2N)) of its cut-off wavelength. [m]"""
    return max(7.4 / (2.0 * np.pi * np.sin(np.pi / (2 * r.order))) * cutoffs(short, long, r)[1] for r in readings)


@lru_cache(maxsize=32)
def _responses(count, step, short, long, readings):
    """The filters' frequency responses on the FFT grid of ``count`` samples ``step`` apart, one
    row per reading: |HP|² |LP|² for a zero-phase reading, HP·LP (the continuous Butterworths,
    complex) for a causal one."""
    from scipy import signal

    omega = 2.0 * np.pi * np.fft.rfftfreq(count, step)
    rows = np.empty((len(readings), omega.size), dtype=complex)
    for i, r in enumerate(readings):
        short_c, long_c = cutoffs(short, long, r)
        h = np.ones(omega.size, dtype=complex)
        for kind, cut in (("highpass", long_c), ("lowpass", short_c)):
            z, p, k = signal.butter(r.order, 2.0 * np.pi / cut, kind, analog=True, output="zpk")
            h *= signal.freqs_zpk(z, p, k, worN=omega)[1]
        rows[i] = np.abs(h) ** 2 if r.phase == "zero" else h
    rows.setflags(write=False)
    return rows


def reading_peaks(wavelength: float, short: float, long: float, readings, points=64):
    """Largest |η_f|/α of a cosine dip of unit sagitta through each of ``readings``' filters, all
    at once. [-]

    The dip is sampled with ``points`` samples over the shorter of its wavelength and the short
    edge, in a zero record that reaches as far on either side as the slowest filter needs
    (:func:`sampled_peak`), and filtered in the frequency domain by the continuous filters'
    responses (a causal reading's phase included); each peak is refined by the parabola through
    its three samples. Within 2e-5 of :func:`sampled_peak` with 400 points (tested), and one
    FFT for all readings: a few ms for the 28 of :data:`railnb.limits.PLAUSIBLE_READINGS`.
    """
    readings = tuple(readings)
    lam = float(wavelength)
    step = min(lam, short) / points
    tail = _tail(short, long, readings)
    count = int(2 ** np.ceil(np.log2((lam + 2.0 * tail) / step)))
    x = (np.arange(count) - int(np.ceil(tail / step))) * step
    eta = np.where((x >= 0.0) & (x <= lam), 0.5 * (1.0 - np.cos(2.0 * np.pi * x / lam)), 0.0)
    y = np.abs(np.fft.irfft(np.fft.rfft(eta)[None, :] * _responses(count, step, short, long, readings), count,
                            axis=1))
    i = np.argmax(y, axis=1)
    rows = np.arange(len(readings))
    a, b, c = y[rows, i - 1], y[rows, i], y[rows, (i + 1) % count]
    d = a - 2.0 * b + c
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(d < 0.0, b - 0.125 * (a - c) ** 2 / d, b)
