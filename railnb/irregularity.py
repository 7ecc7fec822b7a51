r"""The random rail surface: standard vertical-profile spectra, random profiles, the wheel's response.

The paper's abstract starts from a running surface "of a random form" and asks for the
dynamic load to be treated statistically; its body treats one cosine defect. This module
closes that loop with the *same* linear model as the isolated defect (Sections 3–4):

.. math:: (m_{NSM} + m_{TRACK})\, \ddot z + \Gamma\, \dot z + h_{TRACK}\, z
          = -m_{NSM}\, \ddot\eta(t), \qquad \eta(t) = \eta(x = V t),
          \qquad \Gamma = 2 \zeta \sqrt{h_{TRACK} M},

driven now by a random profile η(x) drawn from a standard spectrum; z is the track
deflection under the wheel, the wheel is at z + η. Two forces follow, as on the defect
(:mod:`railnb.defect`, "Which deflection, which force"):

* the **force into the track** F = h_TRACK·z + Γ·ż (the paper's dynamic load h·z when
  undamped): :func:`load_std` and :func:`force_increment` by default;
* the **wheel–rail contact force** P = −m_NSM(z̈ + η̈) = m_NSM ω²(z + η) in the frequency
  domain (``force="contact"``), whose variance density does not fall off at short
  wavelengths: the band decides σ_P (:func:`load_density`).

A design value is k_σ·σ with the coverage factor k_σ (1, 2, 3 for 68.3, 95.5, 99.7 %,
:func:`design_load_increment`; the sources write t).

Convention: one-sided, per radian
---------------------------------
Every spectral density in railnb is **one-sided in angular spatial frequency**:
Ω = 2π/λ [rad/m], S(Ω) [m²/(rad/m)], and the profile's variance is

.. math:: \sigma_\eta^2 = \int_0^\infty S(\Omega)\, d\Omega
          \quad(\text{over the valid band in practice}).

Per cycle (f = 1/λ [cycle/m]) the same spectrum is S_f(f) = 2π S(2πf)
(:func:`spectral_density_per_cycle`); a two-sided density is S/2 on (−∞, ∞).
Published codes disagree on these factors and on the FRA factor k; what was checked,
where, and what could not be confirmed is in ``docs/irregularity_sources.md``. In short:
the German constants and the one-sided per-radian reading agree across independent
codes; **the FRA factor k = 1/4 is not confirmed** (railnb defaults to k = 0.25 and
exposes ``k``).

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), abstract and Sections 3–4.
.. [2] A. Hamid, K. Rasmussen, M. Baluja, T.-L. Yang, "Analytical descriptions of
   track geometry variations", FRA report (abstract read at fra.dot.gov eLib L16793;
   the report itself not read).
.. [3] V. K. Garg, R. V. Dukkipati, *Dynamics of Railway Vehicle Systems*, Academic
   Press, 1984 (not read; cited through [4]).
.. [4] D. Cantero, "TTB-2D: Train-Track-Bridge interaction simulation tool for
   Matlab", SoftwareX 20 (2022) 101253; its source file of profile options (read).
.. [5] W. W. Guo, H. Xia, G. De Roeck, K. Liu, "Integral model for train-track-bridge
   interaction on the Sesia viaduct", Computers & Structures 112–113 (2012) 205–216
   (cited by [4] for the German spectra; not read).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
from scipy import special

from . import _discrete
from ._validation import as_output, check

__all__ = [
    "Spectrum",
    "Profile",
    "FRA_AV",
    "FRA_OMEGA_C",
    "FRA_K",
    "FRA_BAND",
    "GERMAN_AV",
    "GERMAN_OMEGA_C",
    "GERMAN_OMEGA_R",
    "GERMAN_BAND",
    "SPECTRA",
    "fra_spectrum",
    "german_spectrum",
    "spectral_density",
    "spectral_density_per_cycle",
    "profile_variance",
    "random_profile",
    "FORCES",
    "frequency_response",
    "force_response",
    "load_density",
    "deflection_std",
    "load_std",
    "track_deflection",
    "force_increment",
    "confidence",
    "design_load_increment",
]

_TWO_PI = 2.0 * np.pi

#: FRA vertical-profile roughness A_v of track classes 1–6. [cm²·rad/m]
FRA_AV = MappingProxyType({1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339})
#: FRA cut-off Ω_c. [rad/m]
FRA_OMEGA_C = 0.8245
#: The factor k in front of the FRA formula in [3]/[4] (not confirmed; see module). [-]
FRA_K = 0.25
#: Wavelength band of the FRA spectra, 1.524–304.8 m (5–1000 ft), as Ω. [rad/m]
FRA_BAND = (_TWO_PI / 304.8, _TWO_PI / 1.524)

#: German high-speed roughness A_v, low and high disturbance. [m²·rad/m]
GERMAN_AV = MappingProxyType({"low": 4.032e-7, "high": 1.080e-6})
#: German cut-off Ω_c. [rad/m]
GERMAN_OMEGA_C = 0.8246
#: German roll-off Ω_r. [rad/m]
GERMAN_OMEGA_R = 0.0206
#: Wavelength band of the German spectra used here, 0.5–80 m, as Ω. [rad/m]
GERMAN_BAND = (_TWO_PI / 80.0, _TWO_PI / 0.5)

#: The forces the functions below compute: the force into the track F = h_TRACK·z + Γ·z'
#: and the wheel–rail contact force P (:mod:`railnb.defect`, "Which deflection, which force").
FORCES = ("track", "contact")

# Points of the log-spaced grid of the frequency-domain integrals (odd, for Simpson).
_N_GRID = 4097


@dataclass(frozen=True)
class Spectrum:
    r"""A one-sided vertical-profile PSD of the form used by the FRA and German spectra.

    .. math:: S(\Omega) = \frac{A\, \Omega_c^2}{(\Omega^2 + \Omega_r^2)(\Omega^2 + \Omega_c^2)}

    Attributes
    ----------
    name : str
        Label for plots and tables.
    A : float
        Roughness coefficient, all factors (k, cm² → m²) included. [m²·rad/m]
    omega_c : float
        Cut-off Ω_c. [rad/m]
    omega_r : float
        Roll-off Ω_r (0 for the FRA spectra, whose S grows as 1/Ω²). [rad/m]
    band : tuple of float
        (Ω_low, Ω_high), the band where the spectrum is valid. [rad/m]
    source : str
        Where the constants come from and what was (not) confirmed.
    """

    name: str
    A: float
    omega_c: float
    omega_r: float
    band: tuple
    source: str

    def __call__(self, omega):
        """S(Ω), see :func:`spectral_density`. [m²/(rad/m)]"""
        return spectral_density(omega, self)

    @property
    def wavelength_band(self) -> tuple:
        """(λ_min, λ_max) of the valid band. [m]"""
        return (_TWO_PI / self.band[1], _TWO_PI / self.band[0])

    def scaled(self, factor: float) -> Spectrum:
        """The same spectrum with its level multiplied by ``factor`` (> 0). [-]"""
        factor = float(check("factor", factor, "-", 0.0, low_open=True))
        return replace(self, A=self.A * factor, name=f"{factor:g} × {self.name}")


class Profile(NamedTuple):
    """A sampled vertical profile: positions x [m] and the profile η(x) [m]."""

    x: np.ndarray
    eta: np.ndarray


def fra_spectrum(track_class: int, k: float = FRA_K) -> Spectrum:
    r"""FRA vertical-profile spectrum of a US track class (1 = worst, 6 = best).

    .. math:: S(\Omega) = \frac{k\, A_v\, \Omega_c^2}{\Omega^2 (\Omega^2 + \Omega_c^2)}

    with A_v from :data:`FRA_AV` [cm²·rad/m] (× 10⁻⁴ to m²·rad/m), Ω_c = 0.8245 rad/m
    and S one-sided in m²/(rad/m) (module docstring).

    Parameters
    ----------
    track_class : int
        FRA track class, 1 to 6. [-]
    k : float, optional
        The factor in front of the formula: 0.25 as in Garg & Dukkipati (through
        Berawi/TTB-2D), **not confirmed** against the FRA report; some codes use 1. [-]

    Returns
    -------
    Spectrum
        Valid for wavelengths 1.524–304.8 m (:data:`FRA_BAND`).

    Notes
    -----
    The FRA form has no roll-off: S ∝ 1/Ω² at long wavelengths, so the profile's
    variance is governed by the longest wavelength kept. Class 6 is the best track.

    Examples
    --------
    Standard deviation of a class-6 profile over the band, with k = 0.25:

    >>> round(float(np.sqrt(profile_variance(fra_spectrum(6)))) * 1e3, 2)
    6.29
    """
    if isinstance(track_class, bool) or not isinstance(track_class, (int, np.integer)):
        raise TypeError(f"track_class must be an integer 1–6; got {track_class!r}")
    if track_class not in FRA_AV:
        raise ValueError(f"track_class [-] must be an integer in [1, 6]; got {track_class!r}.")
    k = float(check("k", k, "-", 0.0, low_open=True))
    return Spectrum(
        name=f"FRA class {int(track_class)}",
        A=k * FRA_AV[int(track_class)] * 1e-4,
        omega_c=FRA_OMEGA_C,
        omega_r=0.0,
        band=FRA_BAND,
        source=(
            f"FRA (Hamid et al.) via Garg & Dukkipati / Berawi / TTB-2D: A_v = "
            f"{FRA_AV[int(track_class)]} cm²·rad/m, Ω_c = 0.8245 rad/m, k = {k:g} "
            "(k = 0.25 not confirmed against the FRA report)"
        ),
    )


def german_spectrum(level: str = "low") -> Spectrum:
    r"""German high-speed vertical-profile spectrum, low or high disturbance.

    .. math:: S(\Omega) = \frac{A_v\, \Omega_c^2}{(\Omega^2 + \Omega_r^2)(\Omega^2 + \Omega_c^2)}

    with A_v = 4.032e-7 (low) or 1.080e-6 (high) m²·rad/m, Ω_c = 0.8246 rad/m,
    Ω_r = 0.0206 rad/m; S one-sided in m²/(rad/m).

    Parameters
    ----------
    level : {"low", "high"}
        Disturbance level: "low" is the better track.

    Returns
    -------
    Spectrum
        With the band 0.5–80 m (:data:`GERMAN_BAND`), as used by the codes found;
        TTB-2D uses 3–150 m. The band is a choice, not a confirmed part of the spectrum.

    Examples
    --------
    >>> round(float(np.sqrt(profile_variance(german_spectrum("low")))) * 1e3, 2)
    2.07
    """
    if level not in GERMAN_AV:
        raise ValueError(f"level must be one of {sorted(GERMAN_AV)}; got {level!r}.")
    return Spectrum(
        name=f"German {level} disturbance",
        A=GERMAN_AV[level],
        omega_c=GERMAN_OMEGA_C,
        omega_r=GERMAN_OMEGA_R,
        band=GERMAN_BAND,
        source=(
            f"German high-speed spectrum ({level}): A_v = {GERMAN_AV[level]:g} m²·rad/m, "
            "Ω_c = 0.8246, Ω_r = 0.0206 rad/m; constants agree across the codes found, "
            "primary source (DB/ORE) not read"
        ),
    )


#: The eight standard spectra by name, best track last within each family.
SPECTRA = MappingProxyType(
    {
        **{f"FRA class {c}": fra_spectrum(c) for c in FRA_AV},
        "German high disturbance": german_spectrum("high"),
        "German low disturbance": german_spectrum("low"),
    }
)


def _spectrum(spectrum) -> Spectrum:
    if not isinstance(spectrum, Spectrum):
        raise TypeError(
            "spectrum must be a railnb.irregularity.Spectrum (e.g. fra_spectrum(4) or "
            f"german_spectrum('low')); got {type(spectrum).__name__}"
        )
    return spectrum


def _band(spectrum: Spectrum, band):
    """Validate an optional (Ω_low, Ω_high) inside the spectrum's band."""
    if band is None:
        return spectrum.band
    lo_v, hi_v = spectrum.band
    try:
        lo, hi = band
    except (TypeError, ValueError):
        raise TypeError(f"band must be a pair (omega_low, omega_high) in rad/m; got {band!r}") from None
    lo = float(check("band[0]", lo, "rad/m", 0.0, low_open=True))
    hi = float(check("band[1]", hi, "rad/m", lo, low_open=True, hint="band[1] must exceed band[0]."))
    if lo < lo_v * (1 - 1e-12) or hi > hi_v * (1 + 1e-12):
        raise ValueError(
            f"band [rad/m] must lie inside the valid band of {spectrum.name}, "
            f"[{lo_v:.6g}, {hi_v:.6g}] rad/m; got ({lo:.6g}, {hi:.6g})."
        )
    return lo, hi


def _density(omega, sp: Spectrum):
    w2 = omega * omega
    return sp.A * sp.omega_c**2 / ((w2 + sp.omega_r**2) * (w2 + sp.omega_c**2))


def spectral_density(omega, spectrum: Spectrum):
    r"""One-sided spectral density of the vertical profile, S(Ω).

    .. math:: S(\Omega) = \frac{A\, \Omega_c^2}{(\Omega^2 + \Omega_r^2)(\Omega^2 + \Omega_c^2)}

    Parameters
    ----------
    omega : array_like
        Angular spatial frequency Ω = 2π/λ, > 0. [rad/m]
    spectrum : Spectrum
        From :func:`fra_spectrum`, :func:`german_spectrum` or :data:`SPECTRA`.

    Returns
    -------
    float or ndarray
        S(Ω), one-sided: σ² = ∫ S dΩ. [m²/(rad/m)]

    Notes
    -----
    The formula is evaluated wherever Ω > 0; only inside ``spectrum.band`` is it a
    statement about real track.

    Examples
    --------
    At a 10 m wavelength on German low-disturbance track:

    >>> f"{spectral_density(2 * np.pi / 10, german_spectrum('low')):.4g}"
    '6.455e-07'
    """
    sp = _spectrum(spectrum)
    omega = check("omega", omega, "rad/m", 0.0, low_open=True)
    return as_output(_density(omega, sp))


def spectral_density_per_cycle(f, spectrum: Spectrum):
    """The same spectrum per cycle: S_f(f) = 2π S(2πf).

    Parameters
    ----------
    f : array_like
        Spatial frequency f = 1/λ, > 0. [cycle/m]
    spectrum : Spectrum
        As in :func:`spectral_density`.

    Returns
    -------
    float or ndarray
        S_f(f), one-sided: σ² = ∫ S_f df. [m²/(cycle/m)]

    Examples
    --------
    >>> sp = german_spectrum("low")
    >>> bool(np.isclose(spectral_density_per_cycle(0.1, sp), 2 * np.pi * sp(2 * np.pi * 0.1)))
    True
    """
    sp = _spectrum(spectrum)
    f = check("f", f, "cycle/m", 0.0, low_open=True)
    return as_output(_TWO_PI * _density(_TWO_PI * f, sp))


def _antiderivative(omega, sp: Spectrum):
    """∫ S dΩ in closed form (partial fractions), up to a constant."""
    a, b = sp.omega_r, sp.omega_c
    if a == 0.0:
        return sp.A * (-1.0 / omega - np.arctan(omega / b) / b)
    return sp.A * b * b / (b * b - a * a) * (np.arctan(omega / a) / a - np.arctan(omega / b) / b)


def profile_variance(spectrum: Spectrum, band=None) -> float:
    r"""Variance of the profile over a band, σ_η² = ∫ S(Ω) dΩ, in closed form.

    .. math:: \int \frac{A \Omega_c^2\, d\Omega}{(\Omega^2+\Omega_r^2)(\Omega^2+\Omega_c^2)}
              = \frac{A\,\Omega_c^2}{\Omega_c^2 - \Omega_r^2}
              \left[\frac{1}{\Omega_r}\arctan\frac{\Omega}{\Omega_r}
              - \frac{1}{\Omega_c}\arctan\frac{\Omega}{\Omega_c}\right]

    and, for the FRA form (Ω_r = 0), A [−1/Ω − arctan(Ω/Ω_c)/Ω_c], between the band's ends.

    Parameters
    ----------
    spectrum : Spectrum
        As in :func:`spectral_density`.
    band : (float, float), optional
        (Ω_low, Ω_high) inside the spectrum's valid band; default the whole band. [rad/m]

    Returns
    -------
    float
        σ_η². [m²]

    Examples
    --------
    >>> f"{profile_variance(german_spectrum('high')):.4g}"
    '1.152e-05'
    """
    sp = _spectrum(spectrum)
    lo, hi = _band(sp, band)
    return float(_antiderivative(hi, sp) - _antiderivative(lo, sp))


def random_profile(spectrum: Spectrum, length, spacing, seed=None, band=None) -> Profile:
    r"""A random vertical profile with the given spectrum: sum of cosines by inverse FFT.

    .. math:: \eta(x_j) = \sum_{k} a_k \cos(\Omega_k x_j + \epsilon_k), \qquad
              a_k^2 = 2 \int_{\Omega_k - \Delta\Omega/2}^{\Omega_k + \Delta\Omega/2} S\, d\Omega
              \approx 2\, S(\Omega_k)\, \Delta\Omega, \qquad
              \Omega_k = k\, \Delta\Omega, \quad \Delta\Omega = \frac{2\pi}{N \Delta x}

    over the bins that meet the band (each integral cut to the band, in closed form),
    with independent phases ε_k uniform on [0, 2π) drawn from
    ``numpy.random.default_rng(seed)``; evaluated with ``numpy.fft.irfft``.

    Parameters
    ----------
    spectrum : Spectrum
        As in :func:`spectral_density`.
    length : float
        Length of the profile, at least the longest wavelength of the band. [m]
    spacing : float
        Distance between samples, at most half the shortest wavelength of the band. [m]
    seed : int, numpy.random.Generator or None
        Same seed, same profile. ``None`` draws fresh entropy.
    band : (float, float), optional
        (Ω_low, Ω_high) inside the spectrum's band; default the whole band. [rad/m]

    Returns
    -------
    Profile
        ``x`` (N samples, 0 to length − spacing) and ``eta``. [m], [m]

    Notes
    -----
    The profile is periodic with period N·Δx (it is an inverse FFT), Gaussian in
    the limit of many cosines, with mean zero. Random phases with fixed amplitudes
    make its variance over the whole length equal :func:`profile_variance` for any
    seed (to rounding); over a part of the length it scatters around it (sampling
    error, larger for a short part on a spectrum dominated by long waves). The
    bins at the band's ends put their share at Ω_k, up to ΔΩ/2 outside the band.
    N = round(length/spacing) is limited to 2²⁴.

    Examples
    --------
    >>> p = random_profile(german_spectrum("low"), 2000.0, 0.1, seed=1)
    >>> len(p.x), round(float(p.eta.std()) * 1e3, 2)
    (20000, 2.07)
    """
    sp = _spectrum(spectrum)
    lo, hi = _band(sp, band)
    lam_min, lam_max = _TWO_PI / hi, _TWO_PI / lo
    length = float(
        check("length", length, "m", lam_max * (1 - 1e-9), hint=(
            f"The profile must hold the longest wavelength of the band ({lam_max:.6g} m)."
        ))
    )
    spacing = float(
        check("spacing", spacing, "m", 0.0, lam_min / 2.0, low_open=True, hint=(
            f"At least two samples per shortest wavelength ({lam_min:.6g} m) are needed."
        ))
    )
    n = int(round(length / spacing))
    if n > 1 << 24:
        raise ValueError(
            f"length/spacing [-] must be at most {1 << 24}; got {n} (length {length:g} m, "
            f"spacing {spacing:g} m). Use a coarser spacing or a shorter profile."
        )
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    d_omega = _TWO_PI / (n * spacing)
    k = np.arange(n // 2 + 1)
    # Each cosine carries the variance of its frequency bin [Ω_k ± ΔΩ/2] ∩ band,
    # integrated in closed form: the bins tile the band exactly.
    left = np.clip((k - 0.5) * d_omega, lo, hi)
    right = np.clip((k + 0.5) * d_omega, lo, hi)
    usable = (right > left) & (k > 0) & (2 * k < n)
    amplitude = np.zeros(k.size)
    amplitude[usable] = np.sqrt(
        2.0 * (_antiderivative(right[usable], sp) - _antiderivative(left[usable], sp))
    )
    phase = rng.uniform(0.0, _TWO_PI, size=k.size)
    coefficients = 0.5 * n * amplitude * np.exp(1j * phase)
    eta = np.fft.irfft(coefficients, n=n)
    return Profile(np.arange(n) * spacing, eta)


def _track(h, m_nsm, m_track, damping_ratio, zeta_low=0.0):
    return (
        check("h", h, "N/m", 0.0, low_open=True),
        check("m_nsm", m_nsm, "kg", 0.0, low_open=True),
        check("m_track", m_track, "kg", 0.0),
        check(
            "damping_ratio", damping_ratio, "-", zeta_low, 2.0,
            hint="Without damping the response to a continuous spectrum has no finite variance."
            if zeta_low > 0 else "",
        ),
    )


def _force(force):
    if force not in FORCES:
        raise ValueError(
            f"force must be 'track' (the force into the track, F = h_TRACK·z + Γ·z') or 'contact' "
            f"(the wheel–rail contact force P); got {force!r}."
        )
    return force


def _h_z(w, h, m, M, zeta):
    """z/η at angular frequency w [rad/s]: m w² / (h − M w² + i Γ w)."""
    gamma = 2.0 * zeta * np.sqrt(h * M)
    return m * w * w / (h - M * w * w + 1j * gamma * w)


def frequency_response(omega, h, m_nsm, m_track, damping_ratio):
    r"""Receptance of the track under the wheel to the profile, H(ω) = z/η, of the linear model.

    .. math:: H(\omega) = \frac{m_{NSM}\, \omega^2}{h_{TRACK} - M \omega^2 + i\, \Gamma\, \omega},
              \qquad M = m_{NSM} + m_{TRACK}, \quad \Gamma = 2\zeta\sqrt{h_{TRACK} M}

    from M z'' + Γ z' + h z = −m_NSM η'' with η = e^{iωt}.

    Parameters
    ----------
    omega : array_like
        Angular frequency in time, ω = V Ω, ≥ 0. [rad/s]
    h : array_like
        Dynamic stiffness h_TRACK. [N/m]
    m_nsm : array_like
        Non-suspended mass. [kg]
    m_track : array_like
        Participating track mass. [kg]
    damping_ratio : array_like
        ζ, in [0, 2]. [-]

    Returns
    -------
    complex or ndarray of complex
        H(ω): the track deflection z per unit profile η. [m/m]

    Notes
    -----
    |H| equals :func:`railnb.motion.magnification` (with the mass ratio) at
    r = ω/ω_n. H → 0 as ω → 0 (the wheel follows a long wave without pressing the
    track) and H → −m_NSM/M as ω → ∞ (the track gives way against the short wave). The
    sign convention is the paper's. The wheel's displacement is z + η = (1 + H) η.

    Examples
    --------
    At resonance, ω = ω_n, with ζ = 0.1 on the case-study track:

    >>> w_n = np.sqrt(85.396e6 / 1426.0)
    >>> round(abs(frequency_response(w_n, 85.396e6, 1000.0, 426.0, 0.1)), 3)
    3.506
    """
    omega = check("omega", omega, "rad/s", 0.0)
    h, m, mt, zeta = _track(h, m_nsm, m_track, damping_ratio)
    value = _h_z(omega, h, m, m + mt, zeta)
    return complex(value) if value.ndim == 0 else value


def force_response(omega, h, m_nsm, m_track, damping_ratio, force="track"):
    r"""A force's increment per unit profile, G(ω) = F/η or P/η, of the linear model.

    .. math:: \frac{F}{\eta} = (h_{TRACK} + i\,\Gamma\,\omega)\, H(\omega), \qquad
              \frac{P}{\eta} = m_{NSM}\, \omega^2 \left(1 + H(\omega)\right)

    with H = z/η (:func:`frequency_response`): the force into the track F = h_TRACK z + Γ ż,
    and the wheel–rail contact force P = −m_NSM (z̈ + η̈), the wheel's mass times its
    acceleration (:mod:`railnb.defect`, "Which deflection, which force").

    Parameters
    ----------
    omega : array_like
        Angular frequency in time, ω = V Ω, ≥ 0. [rad/s]
    h, m_nsm, m_track, damping_ratio : array_like
        As in :func:`frequency_response`. [N/m], [kg], [kg], [-]
    force : {"track", "contact"}, optional
        The force into the track F (default) or the contact force P. [-]

    Returns
    -------
    complex or ndarray of complex
        G(ω). [N/m]

    Notes
    -----
    At high frequency the two part ways: F/η → −(m_NSM/M)(h + iΓω), whose spring part stays
    bounded, while P/η → m_NSM (m_TRACK/M) ω², growing without bound — the wheel has to
    drag the track mass through every short wave (1 + H → m_TRACK/M). Without track mass
    P = F. On a spectrum S ∝ Ω⁻⁴ (the short-wave end of the FRA
    and German forms) |P/η|²·S therefore tends to a constant: the contact force's variance
    grows with every short wave the band admits (:func:`load_density`).

    Examples
    --------
    At resonance on the case-study track, ζ = 0.1, per mm of profile:

    >>> w_n = np.sqrt(85.396e6 / 1426.0)
    >>> track = (85.396e6, 1000.0, 426.0, 0.1)
    >>> round(abs(force_response(w_n, *track)) * 1e-6, 1), round(abs(force_response(w_n, *track, "contact")) * 1e-6, 1)
    (305.4, 218.3)
    """
    omega = check("omega", omega, "rad/s", 0.0)
    h, m, mt, zeta = _track(h, m_nsm, m_track, damping_ratio)
    force = _force(force)
    M = m + mt
    H = _h_z(omega, h, m, M, zeta)
    if force == "track":
        value = (h + 2j * zeta * np.sqrt(h * M) * omega) * H
    else:
        value = m * omega * omega * (1.0 + H)
    return complex(value) if value.ndim == 0 else value


@functools.lru_cache(maxsize=64)
def _spectral_weights(sp: Spectrum, lo: float, hi: float):
    """Ω² on the log grid of [lo, hi] and the Simpson weights times S(Ω)·Ω, so that
    ∫ g(Ω) S(Ω) dΩ = Σ g(Ω_i)·q_i (composite Simpson in u = ln Ω, dΩ = Ω du)."""
    u = np.linspace(np.log(lo), np.log(hi), _N_GRID)
    omega = np.exp(u)
    simpson = np.ones(_N_GRID)
    simpson[1:-1:2], simpson[2:-1:2] = 4.0, 2.0
    q = simpson * ((u[-1] - u[0]) / (_N_GRID - 1) / 3.0) * _density(omega, sp) * omega
    omega2 = omega * omega
    omega2.flags.writeable = q.flags.writeable = False
    return omega2, q


def _gain(w2, h, m, M, zeta, kind):
    """|z/η|², |F/η|² or |P/η|² at w2 = ω² [rad²/s²], in real arithmetic, broadcasting:
    |H|² = (m ω²)² / ((h − M ω²)² + Γ² ω²), |F/η|² = |h + iΓω|²·|H|²,
    |P/η|² = (m ω²)²·|1 + H|² with |1 + H|² = ((h − m_TRACK ω²)² + Γ² ω²) / (same den)."""
    gamma2 = (2.0 * zeta) ** 2 * (h * M)  # Γ²
    den = (h - M * w2) ** 2 + gamma2 * w2
    num = (m * w2) ** 2
    if kind == "track":
        num = num * (h * h + gamma2 * w2)
    elif kind == "contact":
        num = num * ((h - (M - m) * w2) ** 2 + gamma2 * w2)
    return num / den


#: Elements of the gain matrix (speeds × Ω grid) evaluated at a time, about 1 MB of float64:
#: its temporaries then stay in the processor's cache and in memory already mapped. Over the
#: random-track dashboard's 96 speeds at once the same sums took several times as long in a
#: process that got fresh pages for each large temporary (a kernel under ipympl, measured once
#: by hand); the headless benchmarks' processes do not show it (both cost the same there), so
#: no results file holds it: the browser benchmark's notebook 08 is where it would show.
_BLOCK = 2**17


def _variance(sp: Spectrum, band, speed, h, m, M, zeta, kind):
    """∫ gain(VΩ) S(Ω) dΩ on a log grid in Ω (Simpson), broadcasting over the parameters:
    one matrix-vector product with the cached weights, :data:`_BLOCK` elements at a time."""
    omega2, q = _spectral_weights(sp, float(band[0]), float(band[1]))
    params = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (speed, h, m, M, zeta)))
    shape = params[0].shape
    flat = [x.ravel() for x in params]
    out = np.empty(flat[0].size)
    rows = max(1, _BLOCK // omega2.size)
    for start in range(0, out.size, rows):
        block = slice(start, start + rows)
        V, h_, m_, M_, zeta_ = (x[block, None] for x in flat)
        out[block] = _gain(V * V * omega2, h_, m_, M_, zeta_, kind) @ q
    return out.reshape(shape)


def load_density(omega, spectrum: Spectrum, speed, h, m_nsm, m_track, damping_ratio, force="track"):
    r"""What each wavelength adds to a force's variance: |G(VΩ)|² S(Ω) per rad/m.

    .. math:: \frac{d\sigma_F^2}{d\Omega} = \left|\frac{F}{\eta}(V\Omega)\right|^2 S(\Omega),
              \qquad \frac{d\sigma_P^2}{d\Omega} = \left|\frac{P}{\eta}(V\Omega)\right|^2 S(\Omega)

    the integrand of :func:`load_std` (G of :func:`force_response`).

    Parameters
    ----------
    omega : array_like
        Angular spatial frequency Ω = 2π/λ, > 0. [rad/m]
    spectrum : Spectrum
        As in :func:`spectral_density`.
    speed : array_like
        Running speed V. [m/s]
    h, m_nsm, m_track, damping_ratio : array_like
        As in :func:`frequency_response`. [N/m], [kg], [kg], [-]
    force : {"track", "contact"}, optional
        The force into the track F (default) or the wheel–rail contact force P. [-]

    Returns
    -------
    float or ndarray
        The variance density, one-sided per rad/m. [N²/(rad/m)]

    Notes
    -----
    Evaluated wherever Ω > 0, as :func:`spectral_density`: only inside the spectrum's band
    is it a statement about real track. On the short-wave side of the resonance
    (V Ω ≫ ω_n) the density of F falls like Ω⁻² on these spectra, while that of P tends to
    the constant m_NSM² (m_TRACK/M)² V⁴ A Ω_c² (:func:`force_response`): σ_P is set by the
    shortest wavelength the band keeps, σ_F hardly.

    Examples
    --------
    German low disturbance, the case-study track at 300 km/h, ζ = 0.1, at λ = 0.5 m:

    >>> sp, track = german_spectrum("low"), (85.396e6, 1000.0, 426.0, 0.1)
    >>> w = 2 * np.pi / 0.5
    >>> f"{load_density(w, sp, 300 / 3.6, *track):.3g}", f"{load_density(w, sp, 300 / 3.6, *track, 'contact'):.3g}"
    ('7.59e+04', '9.08e+05')
    """
    sp = _spectrum(spectrum)
    omega = check("omega", omega, "rad/m", 0.0, low_open=True)
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    h, m, mt, zeta = _track(h, m_nsm, m_track, damping_ratio)
    w2 = (speed * omega) ** 2
    return as_output(_gain(w2, h, m, m + mt, zeta, _force(force)) * _density(omega, sp))


def deflection_std(spectrum: Spectrum, speed, h, m_nsm, m_track, damping_ratio, band=None):
    r"""Standard deviation of the track deflection z under the wheel on a random profile.

    .. math:: \sigma_z^2 = \int_{\Omega_1}^{\Omega_2}
              \left|H(V\Omega)\right|^2 S(\Omega)\, d\Omega

    (equivalently ∫|H(ω)|² S_t(ω) dω with the time-domain density S_t(ω) = S(ω/V)/V).

    Parameters
    ----------
    spectrum : Spectrum
        As in :func:`spectral_density`.
    speed : array_like
        Running speed V. [m/s]
    h, m_nsm, m_track : array_like
        As in :func:`frequency_response`. [N/m], [kg], [kg]
    damping_ratio : array_like
        ζ, in [0.01, 2]: without damping the variance is infinite. [-]
    band : (float, float), optional
        (Ω_low, Ω_high) inside the spectrum's band; default the whole band. [rad/m]

    Returns
    -------
    float or ndarray
        σ_z, broadcast over speed and the track parameters. [m]

    Notes
    -----
    Simpson's rule on 4097 log-spaced points of Ω: relative error below 1e-5 for
    ζ ≥ 0.01 against adaptive quadrature (``tests/test_irregularity.py``).

    Examples
    --------
    Case-study track, German low disturbance, 300 km/h, ζ = 0.1:

    >>> s = deflection_std(german_spectrum("low"), 300 / 3.6, 85.396e6, 1000.0, 426.0, 0.1)
    >>> round(s * 1e3, 4)
    0.1919
    """
    sp = _spectrum(spectrum)
    band = _band(sp, band)
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    h, m, mt, zeta = _track(h, m_nsm, m_track, damping_ratio, zeta_low=0.01)
    return as_output(np.sqrt(_variance(sp, band, speed, h, m, m + mt, zeta, "deflection")))


def load_std(spectrum: Spectrum, speed, h, m_nsm, m_track, damping_ratio, band=None, force="track"):
    r"""Standard deviation of a force's dynamic increment on a random profile.

    .. math:: \sigma_F^2 = \int_{\Omega_1}^{\Omega_2}
              \left|h_{TRACK} + i\Gamma V\Omega\right|^2 \left|H(V\Omega)\right|^2 S(\Omega)\, d\Omega,
              \qquad
              \sigma_P^2 = \int_{\Omega_1}^{\Omega_2}
              m_{NSM}^2 (V\Omega)^4 \left|1 + H(V\Omega)\right|^2 S(\Omega)\, d\Omega

    for the force into the track F = h_TRACK z + Γ ż (``force="track"``) and the wheel–rail
    contact force P = −m_NSM (z̈ + η̈) = m_NSM ω² (z + η) (``force="contact"``);
    :func:`force_response`, :func:`load_density`.

    Parameters
    ----------
    spectrum, speed, h, m_nsm, m_track, damping_ratio, band
        As in :func:`deflection_std`. [-], [m/s], [N/m], [kg], [kg], [-], [rad/m]
    force : {"track", "contact"}, optional
        Which force (default the force into the track, the paper's dynamic load). [-]

    Returns
    -------
    float or ndarray
        σ_F or σ_P. [N]

    Notes
    -----
    **The band decides σ_P.** Both integrands peak at the wavelength the wheel resonates on,
    λ = V T_n; beyond it, towards short waves, that of F falls off and that of P does not
    (:func:`load_density`), so σ_P grows with every short wave the band admits. The bands of
    :data:`SPECTRA` (0.5 m and 1.524 m at the short end) are the ones used by the codes
    found, not limits of the track: shorter waves (rail roughness, welds) would add to σ_P,
    not to σ_F. The damper's part Γż of F adds 2 % to h·σ_z at ζ = 0.1 in the example below
    (16.72 against 16.38 kN).

    Examples
    --------
    >>> sp, track = german_spectrum("low"), (85.396e6, 1000.0, 426.0, 0.1)
    >>> round(load_std(sp, 300 / 3.6, *track) / 1e3, 2), round(load_std(sp, 300 / 3.6, *track, force="contact") / 1e3, 2)
    (16.72, 12.37)
    """
    sp = _spectrum(spectrum)
    band = _band(sp, band)
    force = _force(force)
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    h, m, mt, zeta = _track(h, m_nsm, m_track, damping_ratio, zeta_low=0.01)
    return as_output(np.sqrt(_variance(sp, band, speed, h, m, m + mt, zeta, force)))


def _profile_samples(eta, spacing, speed):
    eta = check("eta", eta, "m")
    if eta.ndim != 1 or eta.size < 2:
        raise ValueError(f"eta [m] must be a 1-D array of at least 2 samples; got shape {eta.shape}.")
    spacing = float(check("spacing", spacing, "m", 0.0, low_open=True))
    speed = float(check("speed", speed, "m/s", 0.0, low_open=True))
    return eta, spacing, speed


def _scalar(name, value):
    if np.ndim(value) != 0:
        raise ValueError(f"{name} must be a scalar for the time-domain response; got shape {np.shape(value)}.")
    return float(value)


def _respond(eta, spacing, speed, h, m_nsm, m_track, damping_ratio, from_rest):
    eta, spacing, speed = _profile_samples(eta, spacing, speed)
    h, m, mt, zeta = (
        _scalar(name, v)
        for name, v in zip(("h", "m_nsm", "m_track", "damping_ratio"),
                           _track(h, m_nsm, m_track, damping_ratio))
    )
    if not from_rest and zeta <= 0.0:
        raise ValueError(
            f"damping_ratio [-] must be in (0, 2] for the stationary response; got {zeta!r}. "
            "Without damping the run-in never ends; pass from_rest=True to start at rest."
        )
    return _discrete.respond(eta, spacing / speed, h, m, m + mt, zeta, bool(from_rest)), (h, m, mt, zeta)


def track_deflection(eta, spacing, speed, h, m_nsm, m_track, damping_ratio, *, from_rest=False):
    """The track deflection z(t) under the wheel over a sampled profile, in the time domain.

    Solves (m_NSM + m_TRACK) z'' + Γ z' + h z = −m_NSM η''(t), η(t) = η(x = V t), for
    the profile linearly interpolated between samples, exactly (one matrix exponential
    per step, :mod:`railnb._discrete`).

    Parameters
    ----------
    eta : array_like
        Profile η at x_j = j·spacing (1-D), e.g. :func:`random_profile`'s ``eta``. [m]
    spacing : float
        Distance between samples; the time step is spacing/speed. [m]
    speed : float
        Running speed V. [m/s]
    h, m_nsm, m_track : float
        As in :func:`frequency_response`. [N/m], [kg], [kg]
    damping_ratio : float
        ζ, in [0, 2]; > 0 unless ``from_rest``. [-]
    from_rest : bool, optional
        False (default): the stationary response, treating the profile as periodic
        (as :func:`random_profile` makes it) and running in over its tail.
        True: the track at rest at the first sample, the profile level before it (and
        after the last), as on the paper's isolated defect.

    Returns
    -------
    ndarray
        z at t_j = j·spacing/speed, with the paper's sign (positive: pressed further
        down). The wheel is at z + η. [m]

    Notes
    -----
    Exact for the piecewise-linear profile; against the smooth profile, linear
    interpolation scales a wavelength λ by sinc²(Δx/λ) (0.985 at 15 samples per
    wavelength). Keep ≥ 10 samples per shortest wavelength that matters: on the
    case-study track at 120 km/h (German low, ζ = 0.1) σ_F of :func:`force_increment`
    comes out 4.8 % low with Δx = 0.1 m, 1.2 % low with 0.05 m and 0.3 % low with
    0.025 m (σ_P 4.5, 1.1 and 0.3 %; over the whole length of a :func:`random_profile`
    whatever the seed, its amplitudes being fixed). Keep also ≥ 10 steps Δt = Δx/V per
    natural period T_n: the kinks of the piecewise-linear profile kick the track once a
    step, and at the samples their response cancels part of the smooth profile's. At
    20 km/h on that track (T_n = 25.7 ms) Δx = 0.05 m gives 2.9 steps per T_n and σ_F
    42 % low, Δx = 0.01 m 14 steps and 1.6 % low (``tests/test_irregularity.py``).

    Examples
    --------
    The paper's case: a 1 mm, 10 m cosine dip entered from rest, ζ = 0, n = 2.5;
    at the end of the defect z = −0.1336 mm (as :func:`railnb.dynamics.track_deflection`):

    >>> Tn = 2 * np.pi * np.sqrt(1426 / 85.396e6)
    >>> V, dx = 10.0 / (2.5 * Tn), 0.001
    >>> x = np.arange(0.0, 10.0 + dx / 2, dx)
    >>> eta = 0.5e-3 * (1 - np.cos(2 * np.pi * x / 10.0))
    >>> z = track_deflection(eta, dx, V, 85.396e6, 1000.0, 426.0, 0.0, from_rest=True)
    >>> round(float(z[-1]) * 1e3, 4)
    -0.1336
    """
    state, _ = _respond(eta, spacing, speed, h, m_nsm, m_track, damping_ratio, from_rest)
    return state.z


def force_increment(eta, spacing, speed, h, m_nsm, m_track, damping_ratio, *, force="track", from_rest=False):
    r"""A force's dynamic increment over a sampled profile, in the time domain.

    .. math:: F = h_{TRACK}\, z + \Gamma\, \dot z, \qquad
              P = -m_{NSM}(\ddot z + \ddot\eta) = \frac{m_{NSM}}{M}\left(F - m_{TRACK}\,\ddot\eta\right)

    the force into the track (``force="track"``) and the wheel–rail contact force
    (``force="contact"``), from the state of :func:`track_deflection` (the second form of P
    from the two free bodies, :mod:`railnb.defect`).

    Parameters
    ----------
    eta, spacing, speed, h, m_nsm, m_track, damping_ratio, from_rest
        As in :func:`track_deflection`. [m], [m], [m/s], [N/m], [kg], [kg], [-]
    force : {"track", "contact"} or tuple of them, optional
        Which force (default the force into the track); a tuple such as
        ``("track", "contact")`` returns each, from one run. [-]

    Returns
    -------
    ndarray or tuple of ndarray
        F or P at t_j = j·spacing/speed, positive when the track is pressed further down
        (F) or the wheel presses harder on the rail (P). [N]

    Notes
    -----
    The profile is linear between samples, so it kinks at each: ż jumps there and η̈ is
    an impulse. At the samples ż is the mean of its two sides and η̈ the impulse spread
    over one step (the second difference / Δt², :mod:`railnb._discrete`); away from the
    ends of a sampled dip both converge to the smooth profile's values as Δx → 0
    (``tests/test_irregularity.py``: against :func:`railnb.defect.contact_force`).

    Examples
    --------
    >>> p = random_profile(german_spectrum("low"), 2000.0, 0.1, seed=1)
    >>> track = (300 / 3.6, 85.396e6, 1000.0, 426.0, 0.1)
    >>> round(float(force_increment(p.eta, 0.1, *track).std()) / 1e3, 2)
    16.58
    >>> round(float(force_increment(p.eta, 0.1, *track, force="contact").std()) / 1e3, 2)
    12.24
    """
    several = isinstance(force, (tuple, list))
    forces = [_force(f) for f in (force if several else (force,))]
    state, (h, m, mt, zeta) = _respond(eta, spacing, speed, h, m_nsm, m_track, damping_ratio, from_rest)
    F = h * state.z + 2.0 * zeta * np.sqrt(h * (m + mt)) * state.dz
    out = {"track": F}
    if "contact" in forces:
        out["contact"] = m / (m + mt) * (F - mt * state.ddeta)
    return tuple(out[f] for f in forces) if several else out[forces[0]]


def confidence(coverage):
    r"""Probability that a Gaussian variable lies within ±k_σ σ of its mean.

    .. math:: P(|X| \le k_\sigma\sigma) = \operatorname{erf}(k_\sigma/\sqrt{2})

    Parameters
    ----------
    coverage : array_like
        The coverage factor k_σ ≥ 0 (the sources' t). [-]

    Returns
    -------
    float or ndarray
        P, the 68.3 / 95.5 / 99.7 % of k_σ = 1 / 2 / 3. [-]

    Examples
    --------
    >>> [round(confidence(k) * 100, 2) for k in (1, 2, 3)]
    [68.27, 95.45, 99.73]
    """
    k = check("coverage", coverage, "-", 0.0)
    return as_output(special.erf(k / np.sqrt(2.0)))


def design_load_increment(sigma, coverage):
    r"""Statistical design value of a force's dynamic increment, k_σ · σ.

    .. math:: F_{design} = k_\sigma\, \sigma_F \quad (\text{or } k_\sigma\, \sigma_P)

    Parameters
    ----------
    sigma : array_like
        σ of the force (e.g. :func:`load_std`), ≥ 0. [N]
    coverage : array_like
        The coverage factor k_σ: 1, 2, 3 for 68.3, 95.4, 99.7 % (:func:`confidence`);
        any k_σ ≥ 0 (the sources write t). [-]

    Returns
    -------
    float or ndarray
        The design increment, exceeded (one side) with probability (1 − P)/2. [N]

    Notes
    -----
    The engineering rounding "95.5 %" for k_σ = 2 is 95.45 %.

    Examples
    --------
    >>> design_load_increment(10e3, 3)
    30000.0
    """
    sigma = check("sigma", sigma, "N", 0.0)
    k = check("coverage", coverage, "-", 0.0)
    return as_output(sigma * k)
