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


def synthetic(length, step=0.25, *, spectrum="German low disturbance", dips=(), measured="raw", seed=0,
              start=0.0) -> Recording:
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
    """
    length = float(check("length", length, "m", 0.0, low_open=True))
    step = float(check("step", step, "m", 0.0, length, low_open=True))
    start = float(check("start", start, "m"))
    m = measurement(measured)
    sp = _spectrum(spectrum)
    dips = _dips(dips)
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
    for dip in dips:
        near = np.abs(x - dip.chainage) < dip.wavelength / 2.0
        shape = 0.5 * dip.sagitta * (1.0 + np.cos(2.0 * np.pi * (x[near] - dip.chainage) / dip.wavelength))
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
