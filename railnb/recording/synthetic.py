r"""Synthetic recordings: a random rail surface with cosine dips at known places, seen by a recording system.

No public recording was found that comes with a licence to ship, so railnb's tests and
notebooks are built on recordings it makes itself, whose every dip is known:

.. math:: \eta_r(x) = \eta_{r,\,\mathrm{background}}(x)
          + \sum_{d \,\in\, r} \frac{\alpha_d}{2}\left(1 + \cos\frac{2\pi (x - c_d)}{\lambda_d}\right)
          \Big|_{|x - c_d| \le \lambda_d/2}, \qquad m_r = \mathcal{M}[\eta_r]

for each rail r, with the background a random profile of a standard spectrum
(:func:`railnb.irregularity.random_profile`, one independent draw per rail), the dips d at
centre c_d, wavelength λ_d and sagitta α_d on the rails they name, and 𝓜 the operator of the
recording system (:func:`railnb.recording.measure`).

The profile is drawn over the recording and 210 m of context on either side (three times D2's
long edge; more for a chord longer than 420 m), the operator applied to the whole, and the
context cut off: so the recording's ends are measured as its middle is, and a recording of the
same length, step and seed shows the same profile through every operator.

Location drift
--------------
A recording car's chainage is its odometer's, and it drifts from the line's: wheel slip, a
worn wheel's diameter, a milepost reset; runs of one line weeks apart disagree by metres. With
``drift`` the file's chainage s of a point whose true chainage (the line's, where the dips are
placed) is x is

.. math:: s = x + e(x), \qquad e(x) = e_0 + r\,(x - x_0) \quad \text{or} \quad
          e \ \text{linear between given points } (x_k, e_k),

with s increasing in x (1 + de/dx > 0). The file's samples stay on its own grid
s_i = start + i·step, and sample i shows the line at its true place x_i, the root of
s_i = x_i + e(x_i): a dip placed at c appears at c + e(c), its wavelength stretched by
1 + e'(c). The operator runs along the file's grid, as the car's filters run along its
odometer. The background is the same line's whatever the drift: drawn on the true grid as
without drift (same length, step and seed) and read at x_i by Fourier interpolation (the
draw is a sum of cosines, periodic over the drawn length: beyond the drawn context it goes
on periodically).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._validation import check
from .measuring import measure
from .records import Recording, measurement

__all__ = ["Dip", "synthetic", "CONTEXT"]

#: The profile drawn beyond each end of a synthetic recording, cut off after the operator. [m]
CONTEXT = 210.0


class Dip(NamedTuple):
    """A cosine dip of a synthetic recording."""

    #: Chainage of the dip's centre. [m]
    chainage: float
    #: Wavelength λ, > 0. [m]
    wavelength: float
    #: Sagitta α (depth), ≥ 0. [m]
    sagitta: float
    #: The rail it is on: "left", "right" or "both". [-]
    rail: str = "both"


def _dips(dips):
    out = []
    for i, item in enumerate(dips):
        try:
            dip = Dip(*item)
        except TypeError:
            raise ValueError(f"dips[{i}] must be (chainage [m], wavelength [m], sagitta [m], rail); "
                             f"got {item!r}") from None
        c = float(check(f"dips[{i}].chainage", dip.chainage, "m"))
        lam = float(check(f"dips[{i}].wavelength", dip.wavelength, "m", 0.0, 500.0, low_open=True))
        alpha = float(check(f"dips[{i}].sagitta", dip.sagitta, "m", 0.0))
        if dip.rail not in ("left", "right", "both"):
            raise ValueError(f"dips[{i}].rail must be 'left', 'right' or 'both'; got {dip.rail!r}")
        out.append(Dip(c, lam, alpha, dip.rail))
    return out


def _spectrum(spectrum):
    from .. import irregularity  # on first use: it brings scipy.signal, which reading a file does not need

    if spectrum is None or isinstance(spectrum, irregularity.Spectrum):
        return spectrum
    if isinstance(spectrum, str) and spectrum in irregularity.SPECTRA:
        return irregularity.SPECTRA[spectrum]
    raise ValueError("spectrum must be a railnb.irregularity.Spectrum, one of the names of "
                     f"railnb.irregularity.SPECTRA {sorted(irregularity.SPECTRA)}, or None (no background); "
                     f"got {spectrum!r}")


def _drift(drift, start):
    """The true chainage x of each file chainage s (the inverse of s = x + e(x)), and e in words; or None."""
    if drift is None:
        return None
    try:
        table = np.asarray(drift, dtype=float)
    except (TypeError, ValueError):
        table = None
    if table is not None and table.shape == (2,):
        e0 = float(check("drift[0] (offset e0)", table[0], "m"))
        r = float(check("drift[1] (stretch r)", table[1], "-", -0.5, 0.5, low_open=True, high_open=True,
                        hint="An odometer off by half its reading is not a drift."))
        return (lambda s: start + (s - start - e0) / (1.0 + r),
                f"e(x) = {e0:g} m + {r:g} (x - {start:g} m)")
    if table is None or table.ndim != 2 or table.shape[1] != 2 or table.shape[0] < 1:
        raise ValueError("drift must be a pair (offset e0 [m], stretch r [-]) or rows (true chainage x_k [m], "
                         f"error e_k [m]) with x_k increasing; got {drift!r:.80}")
    xk = check("drift[:, 0] (true chainage x_k)", table[:, 0], "m")
    ek = check("drift[:, 1] (error e_k)", table[:, 1], "m")
    if np.any(np.diff(xk) <= 0.0):
        raise ValueError(f"drift's true chainages x_k [m] must increase; got {xk.tolist()!r:.80}")
    sk = xk + ek
    if np.any(np.diff(sk) <= 0.0):
        i = int(np.flatnonzero(np.diff(sk) <= 0.0)[0])
        raise ValueError(f"drift must keep the file's chainage increasing (1 + de/dx > 0): between x = {xk[i]:g} "
                         f"and {xk[i + 1]:g} m the error goes from {ek[i]:g} to {ek[i + 1]:g} m")

    def true(s):
        return np.where(s < sk[0], s - ek[0], np.where(s > sk[-1], s - ek[-1], np.interp(s, sk, xk)))

    return true, "e(x) linear between " + ", ".join(f"({x:g} m, {e:g} m)" for x, e in zip(xk, ek))


def _periodic_read(eta, step, where, up=4):
    """The periodic draw ``eta`` (samples ``step`` apart from 0) at the positions ``where`` [m]: its cosines
    evaluated on a grid ``up`` times finer (zero-padded inverse FFT: exact), and a cubic through the four
    fine samples around each position."""
    n = eta.size
    spectrum = np.fft.rfft(eta)
    fine = np.fft.irfft(spectrum, n=up * n) * up
    q = np.asarray(where, dtype=float) / (step / up)
    i0 = np.floor(q).astype(np.int64)
    f = q - i0
    weights = (-f * (f - 1.0) * (f - 2.0) / 6.0, (f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0,
               -(f + 1.0) * f * (f - 2.0) / 2.0, (f + 1.0) * f * (f - 1.0) / 6.0)
    m = fine.size
    return sum(w * fine[(i0 + t) % m] for w, t in zip(weights, (-1, 0, 1, 2)))


def synthetic(length, step=0.25, *, spectrum="German low disturbance", dips=(), measured="raw", seed=0,
              start=0.0, drift=None) -> Recording:
    r"""A recording of two rails: a random background and cosine dips at known places, as ``measured`` sees them.

    .. math:: m_r = \mathcal{M}\Big[\eta_{r,\,\mathrm{background}}
              + \sum_{d \in r} \eta_d\Big] \quad (\text{module docstring})

    Parameters
    ----------
    length : float
        Length of the recording, > 0. [m]
    step : float, optional
        Distance between samples, > 0 (default 0.25 m). [m]
    spectrum : Spectrum, str or None, optional
        The background's spectrum: a :class:`railnb.irregularity.Spectrum`, a name of
        :data:`railnb.irregularity.SPECTRA` (default "German low disturbance"), or None for
        a line without background. Waves shorter than two steps are left out (and the notes
        say so). [-]
    dips : sequence of Dip or tuple, optional
        The dips: (chainage of the centre [m], wavelength [m], sagitta [m], rail "left",
        "right" or "both"). [-]
    measured : str, tuple or Measurement, optional
        The recording system (:func:`railnb.recording.measurement`): "raw" (default), "D1",
        "D2", ("chord", L). [-]
    seed : int, optional
        The random draw: the same seed, the same background (the two rails drawn
        independently from it). [-]
    start : float, optional
        Chainage of the first sample. [m]
    drift : (float, float) or array_like of shape (k, 2), optional
        The file's location error e(x) = s − x (module docstring): a pair (offset e₀ [m],
        stretch r [-], |r| < 0.5), e = e₀ + r (x − start); or rows (true chainage x_k [m],
        error e_k [m]), x_k increasing, e linear between them and constant beyond. None
        (default): the file's chainage is the line's. [m]

    Returns
    -------
    Recording
        Chainage ``start + i·step``, both rails, one segment; ``notes`` say what was drawn.

    Examples
    --------
    A 10 mm, 10 m dip on the left rail, raw and in D1 (:func:`railnb.limits.d1_mean_to_peak`: 6.06 mm):

    >>> rec = synthetic(400.0, spectrum=None, dips=[(200.0, 10.0, 0.010, "left")])
    >>> round(float(rec.left.max()) * 1e3, 3), float(rec.right.max())
    (10.0, 0.0)
    >>> round(float(synthetic(400.0, spectrum=None, dips=[(200.0, 10.0, 0.010)], measured="D1").left.max()) * 1e3, 2)
    6.06

    The same dip in a recording whose odometer reads 1 ‰ long from an error of 3 m at the start: the
    file shows it at 200 + 3 + 0.001 × 200 = 203.2 m:

    >>> drifted = synthetic(400.0, spectrum=None, dips=[(200.0, 10.0, 0.010, "left")], drift=(3.0, 1e-3))
    >>> float(drifted.chainage[np.argmax(drifted.left)])
    203.25
    """
    length = float(check("length", length, "m", 0.0, low_open=True))
    step = float(check("step", step, "m", 0.0, length, low_open=True))
    start = float(check("start", start, "m"))
    m = measurement(measured)
    sp = _spectrum(spectrum)
    dips = _dips(dips)
    drifted = _drift(drift, start)
    n = int(round(length / step))
    context = max(CONTEXT, m.chord / 2.0 + 2.0 * step if m.kind == "chord" else 0.0)
    pad = int(np.ceil(context / step))
    x = start + (np.arange(n + 2 * pad) - pad) * step
    notes = [f"synthetic: {n} samples at {step:g} m, {m.label}"]
    rails = {}
    generators = np.random.default_rng(seed).spawn(2)
    for rail, rng in zip(("left", "right"), generators):
        rails[rail] = _background(sp, x.size, step, rng, notes if rail == "left" else [])
    if sp is not None:
        notes.append(f"background: {sp.name}, seed {seed!r}, the rails drawn independently")
    true = x
    if drifted is not None:  # each file sample shows the line at its true place
        locate, said = drifted
        true = locate(x)
        rails = {rail: _periodic_read(eta, step, true - x[0]) for rail, eta in rails.items()}
        notes.append(f"location drift: the file's chainage s = x + e(x) of a point at true chainage x, {said}")
    for dip in dips:
        near = np.abs(true - dip.chainage) < dip.wavelength / 2.0
        shape = 0.5 * dip.sagitta * (1.0 + np.cos(2.0 * np.pi * (true[near] - dip.chainage) / dip.wavelength))
        for rail in (("left", "right") if dip.rail == "both" else (dip.rail,)):
            rails[rail][near] += shape
    if dips:
        notes.append(f"{len(dips)} cosine dip{'s' if len(dips) > 1 else ''}: "
                     + "; ".join(f"{d.chainage:g} m, λ {d.wavelength:g} m, α {d.sagitta * 1e3:g} mm, {d.rail}"
                                 for d in dips))
    cut = slice(pad, pad + n)
    levels = {rail: measure(eta, step, m)[cut] for rail, eta in rails.items()}
    return Recording.from_arrays(x[cut], levels["left"], levels["right"], m, notes=notes, source="synthetic")


def _background(sp, size, step, rng, notes):
    from .. import irregularity

    if sp is None:
        return np.zeros(size)
    lam_min, lam_max = sp.wavelength_band
    band = None
    if step > lam_min / 2.0:
        band = (sp.band[0], np.pi / step * (1.0 - 1e-9))
        notes.append(f"the spectrum's waves shorter than two steps ({lam_min:.3g}–{2 * step:.3g} m) left out")
    samples = max(size, int(np.ceil(lam_max / step)) + 1)
    return irregularity.random_profile(sp, samples * step, step, seed=rng, band=band).eta[:size].copy()
