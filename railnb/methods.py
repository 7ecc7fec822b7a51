"""The methods track engineers already use for the dynamic wheel load, beside railnb's.

* **Eisenmann's dynamic amplification factor**, the design rule of German practice
  quoted in Esveld, *Modern Railway Track*: the wheel load is normally distributed
  about its static value with a standard deviation that grows with speed and track
  quality; the design load is the static load plus k_σ standard deviations.
* **Jenkins et al. (1974), the P1/P2 forces at a dipped rail joint**: the closed-form
  peak forces of British Rail's research for a wheel crossing a kink of total angle
  θ in the rail (Jenkins writes 2α; railnb keeps α for the sagitta); P2 is the
  low-frequency peak of the unsprung mass on the track,
  the one comparable with the paper's model.

Every constant below was looked for with the ``search`` tool (stored public pages and
code; the books and reports themselves could not be read). What was and was not
confirmed is stated at each function.

References
----------
.. [1] C. Esveld, *Modern Railway Track*, 2nd ed., MRT-Productions, 2001, §2.4
   (not read; the formula is quoted from it in the sources below).
.. [2] J. Eisenmann, "Stochastische Grundlagen für die Fahrzeugbeanspruchung des
   Oberbaues", 1969 (not read).
.. [3] L. Balmaseda, I. Gallego, S. Sánchez-Cambronero, A. Rivas, *360.revista de Alta
   Velocidad* Nº 5, p. 304 (read: t = 1/2/3 for 68.3/95.5/99.7 %, φ = 0.1/0.2/0.3
   for very good/good/poor track, Eisenmann 1969 after a DB test campaign; railnb writes
   k_σ for t and q for φ, ``railnb/data/glossary.md``).
.. [4] H. H. Jenkins, J. E. Stephenson, G. A. Clayton, G. W. Morland, D. Lyon, "The
   effect of track and vehicle parameters on wheel/rail vertical dynamic forces",
   Railway Engineering Journal 3(1), 1974, 2–16 (not read).
.. [5] N. K. Mandal, M. Dhanasekar, Y. Q. Sun, "Impact forces at dipped rail joints",
   Proc. IMechE Part F (J. Rail and Rapid Transit), doi:10.1177/0954409714537816
   (found; only its abstract could be read: P1 high-frequency, short; P2 lower
   frequency, lower amplitude, longer).
"""

from __future__ import annotations

import numpy as np
from scipy import constants

from ._validation import as_output, check

__all__ = [
    "EISENMANN_QUALITY",
    "EISENMANN_CONFIDENCE",
    "EISENMANN_SPEED_RANGE",
    "eisenmann_speed_factor",
    "eisenmann_factor",
    "eisenmann_load",
    "equivalent_dip_angle",
    "jenkins_p1",
    "jenkins_p2",
]

#: Eisenmann's track-quality factor q (the sources' φ: the standard deviation of the
#: load per unit static load at V ≤ 60 km/h). Confirmed in [3]. [-]
EISENMANN_QUALITY = {"very good": 0.1, "good": 0.2, "poor": 0.3}
#: Coverage factor k_σ (the sources' t) and the share of wheel loads within ±k_σ·σ.
#: Confirmed in [3]. [-]
EISENMANN_CONFIDENCE = {1: 0.683, 2: 0.955, 3: 0.997}
#: Speeds where the speed term is defined, 60 < V ≤ 200 km/h (1 below 60). [m/s]
EISENMANN_SPEED_RANGE = (60.0 * constants.kmh, 200.0 * constants.kmh)


def eisenmann_speed_factor(speed, *, extrapolate=False):
    r"""Eisenmann's speed factor χ(V) (the sources write η, railnb's profile).

    .. math:: \chi(V) = \begin{cases} 1 & V \le 60\ \text{km/h} \\
              1 + \dfrac{V - 60}{140} & 60 < V \le 200\ \text{km/h}\end{cases}

    with V in km/h: 1 at 60 km/h, 2 at 200 km/h.

    Parameters
    ----------
    speed : array_like
        Running speed V, ≥ 0. [m/s]
    extrapolate : bool, optional
        Above 200 km/h the formula is outside its range: ``False`` (default) raises
        ``ValueError``; ``True`` continues the straight line (an extrapolation, to be
        labelled as such).

    Returns
    -------
    float or ndarray
        χ. [-]

    Notes
    -----
    The speed term is quoted, in this form and range, in the secondary sources
    found (a worked example beside HSR data quoting "Eisenmann"); Esveld itself
    could not be read, so the constants 60 and 140 km/h are **not confirmed**
    against [1]. Some texts give a separate rule above 200 km/h; none was confirmed.

    Examples
    --------
    >>> eisenmann_speed_factor(200 / 3.6), eisenmann_speed_factor(30 / 3.6)
    (2.0, 1.0)
    """
    speed = check("speed", speed, "m/s", 0.0)
    kmh = speed / constants.kmh
    if not extrapolate and np.any(kmh > 200.0 * (1 + 1e-12)):
        bad = float(kmh[kmh > 200.0 * (1 + 1e-12)].flat[0])
        raise ValueError(
            f"speed [m/s] must be in [0, {EISENMANN_SPEED_RANGE[1]:.6g}] (0–200 km/h) for "
            f"Eisenmann's formula; got {bad * constants.kmh!r} ({bad:.6g} km/h). "
            "Pass extrapolate=True to continue the straight line beyond its range."
        )
    return as_output(np.where(kmh <= 60.0, 1.0, 1.0 + (kmh - 60.0) / 140.0))


def _quality(quality):
    if isinstance(quality, str):
        try:
            return np.asarray(EISENMANN_QUALITY[quality])
        except KeyError:
            raise ValueError(
                f"quality must be a number in [0, 1] or one of {sorted(EISENMANN_QUALITY)}; "
                f"got {quality!r}."
            ) from None
    return check("quality", quality, "-", 0.0, 1.0)


def eisenmann_factor(speed, quality, coverage, *, extrapolate=False):
    r"""Eisenmann's dynamic amplification factor of the wheel load.

    .. math:: \frac{Q_{dyn}}{Q_{stat}} = 1 + k_\sigma\, q\, \chi(V),
              \qquad \chi = 1 + \frac{V - 60}{140} \ (60 < V \le 200\ \text{km/h})

    (the sources write t, φ and η for k_σ, q and χ).

    Parameters
    ----------
    speed : array_like
        Running speed V. [m/s]
    quality : array_like or str
        Track-quality factor q: 0.1 "very good", 0.2 "good", 0.3 "poor"
        (:data:`EISENMANN_QUALITY`), or a number in [0, 1]. [-]
    coverage : array_like
        Coverage factor k_σ: 1, 2, 3 cover 68.3, 95.5, 99.7 % of wheel loads
        (:data:`EISENMANN_CONFIDENCE`); any k_σ ≥ 0. [-]
    extrapolate : bool, optional
        As in :func:`eisenmann_speed_factor`.

    Returns
    -------
    float or ndarray
        Q_dyn/Q_stat. [-]

    Notes
    -----
    q·χ is the coefficient of variation of the wheel load, so q·χ·Q_stat is
    comparable with railnb's σ_P of the wheel–rail contact force on a random profile
    (:func:`railnb.irregularity.load_std` with ``force="contact"``); σ_F, of the force
    into the track, is the paper's quantity. Valid 0 ≤ V ≤ 200 km/h. The values of
    k_σ and q are confirmed in [3]; the speed term is not confirmed against
    Esveld [1] (see :func:`eisenmann_speed_factor`).

    Examples
    --------
    Good track at 160 km/h, 99.7 %:

    >>> round(eisenmann_factor(160 / 3.6, "good", 3), 4)
    2.0286
    """
    chi = eisenmann_speed_factor(speed, extrapolate=extrapolate)
    q = _quality(quality)
    coverage = check("coverage", coverage, "-", 0.0)
    return as_output(1.0 + coverage * q * np.asarray(chi))


def eisenmann_load(Q, speed, quality, coverage, *, extrapolate=False):
    """Eisenmann's design wheel load, Q_dyn = Q_stat (1 + k_σ q χ(V)).

    Parameters
    ----------
    Q : array_like
        Static wheel load Q_stat, ≥ 0. [N]
    speed, quality, coverage, extrapolate
        As in :func:`eisenmann_factor`. [m/s], [-], [-]

    Returns
    -------
    float or ndarray
        Q_dyn; the dynamic increment is Q_dyn − Q_stat. [N]

    Examples
    --------
    The case study's 112.5 kN wheel on very good track at 200 km/h, 3σ:

    >>> round(eisenmann_load(112.5e3, 200 / 3.6, "very good", 3))
    180000
    """
    Q = check("Q", Q, "N", 0.0)
    return as_output(Q * np.asarray(eisenmann_factor(speed, quality, coverage, extrapolate=extrapolate)))


def equivalent_dip_angle(sagitta, wavelength):
    r"""Total dip angle θ of a joint equivalent to a cosine dip: twice its largest slope.

    .. math:: \theta = 2 \max_x \left|\frac{d}{dx}\,
              \frac{\alpha}{2}\left(1 - \cos\frac{2\pi x}{\lambda}\right)\right|
              = \frac{2\pi \alpha}{\lambda}

    for a dip of depth (sagitta) α and wavelength λ: each side has the slope πα/λ
    (Jenkins writes 2α for θ).

    Parameters
    ----------
    sagitta : array_like
        Depth α of the cosine dip, ≥ 0. [m]
    wavelength : array_like
        Its wavelength λ, > 0. [m]

    Returns
    -------
    float or ndarray
        θ. [rad]

    Notes
    -----
    **An approximation, not an identity.** Jenkins' formulas are for a kink: the
    slope jumps by θ and stays. A cosine dip turns its slope from −πα/λ to +πα/λ
    over λ/2, and its slopes do not persist. With this mapping and no damping,
    P2 − P0 over railnb's undamped peak on the defect
    (:func:`railnb.dynamics.peak_track_force_increment`) is exactly 1/(n·ŷ(n)), with
    n = T₁/T_n and ŷ the peak of Eq. (10) (Table 1): 1.02 at n = 2/3, where the
    paper's peak is largest; 1.49 at n = 0.5 and 2; 0.83 at n = 1; 7.5 at n = 0.25
    and 3.5 at n = 3 (``tests/test_methods.py``). So the mapping is fair (within
    ±50 %) for 0.5 ≲ n ≲ 2 and wrong in both limits, where the ratio grows: a short dip
    crossed fast (n → 0) is over before the wheel can follow, and railnb's peak on it
    falls like n² while P2 ∝ V/λ grows; over a long dip (n → ∞) the wheel follows
    quasi-statically and both fall, P2 like 1/λ, railnb's peak like 1/λ², so P2 − P0 is
    then a gross overestimate, not a growing force.

    Examples
    --------
    A 1 mm dip over 10 m:

    >>> round(equivalent_dip_angle(1e-3, 10.0) * 1e3, 4)
    0.6283
    """
    a = check("sagitta", sagitta, "m", 0.0)
    lam = check("wavelength", wavelength, "m", 0.0, low_open=True)
    return as_output(2.0 * np.pi * a / lam)


def jenkins_p2(P0, dip_angle, speed, m_unsprung, m_track, k_track, c_track):
    r"""Jenkins' P2 force at a dipped joint (British Rail, 1974).

    .. math:: P_2 = P_0 + \theta\, V \sqrt{\frac{M_u}{M_u + M_t}}
              \left[1 - \frac{C_t\, \pi}{4 \sqrt{K_t (M_u + M_t)}}\right]
              \sqrt{K_t M_u}

    Parameters
    ----------
    P0 : array_like
        Static wheel load, ≥ 0. [N]
    dip_angle : array_like
        Total joint dip angle θ (Jenkins' 2α), ≥ 0 (:func:`equivalent_dip_angle` for a
        cosine dip). [rad]
    speed : array_like
        Running speed V, ≥ 0. [m/s]
    m_unsprung : array_like
        Unsprung mass per wheel M_u (railnb's m_NSM). [kg]
    m_track : array_like
        Equivalent track mass M_t (railnb's m_TRACK). [kg]
    k_track : array_like
        Equivalent track stiffness K_t (railnb's h_TRACK). [N/m]
    c_track : array_like
        Equivalent track damping C_t, ≥ 0. [N·s/m]

    Returns
    -------
    float or ndarray
        P2, the total wheel–rail force (P0 included). [N]

    Notes
    -----
    With M = M_u + M_t, ω_n = √(K_t/M) and ζ = C_t/(2√(K_t M)) the increment is

    .. math:: P_2 - P_0 = \theta\, V\, M_u\, \omega_n \left(1 - \frac{\pi}{2}\zeta\right),

    the first peak of railnb's own linear model after a kink: the kink changes the
    wheel's vertical velocity by θV, the spring force then peaks at
    h·(M_u/M)·θV/ω_n = θV M_u ω_n undamped, and damping lowers the first peak by
    e^{−ζπ/2} ≈ 1 − πζ/2 to first order (``tests/test_methods.py`` checks both). In
    railnb's terms that spring force is the **force into the track** F; after the kink the
    wheel–rail contact force is P = (m_NSM/M)·F (the track mass takes the rest), so the
    formula compares with the peak of F on a dip, not with that of P.
    The formula is widely quoted in this form; Jenkins et al. [4] could not be read,
    so the grouping of the damping term and the validity range in speed were **not
    confirmed** against the original. British Rail's typical M_t, K_t, C_t (for its
    track) were not confirmed either and are not used: railnb passes its own
    m_TRACK, h_TRACK and Γ = 2ζ√(h M). Meaningful for ζ < 2/π (the bracket > 0).
    For a cosine dip through :func:`equivalent_dip_angle` it agrees with railnb's
    peak on the defect near n = 2/3 and not in the limits (see there).

    Examples
    --------
    The case-study track (ζ = 0.1) at 200 km/h over a kink of θ = 5 mrad:

    >>> c = 2 * 0.1 * np.sqrt(85.396e6 * 1426.0)
    >>> round(jenkins_p2(112.5e3, 5e-3, 200 / 3.6, 1000.0, 426.0, 85.396e6, c))
    169798
    """
    P0 = check("P0", P0, "N", 0.0)
    angle = check("dip_angle", dip_angle, "rad", 0.0, 0.5)
    V = check("speed", speed, "m/s", 0.0)
    Mu = check("m_unsprung", m_unsprung, "kg", 0.0, low_open=True)
    Mt = check("m_track", m_track, "kg", 0.0)
    K = check("k_track", k_track, "N/m", 0.0, low_open=True)
    C = check("c_track", c_track, "N s/m", 0.0)
    M = Mu + Mt
    bracket = 1.0 - C * np.pi / (4.0 * np.sqrt(K * M))
    return as_output(P0 + angle * V * np.sqrt(Mu / M) * bracket * np.sqrt(K * Mu))


def jenkins_p1(P0, dip_angle, speed, m_unsprung, m_rail, k_contact):
    r"""Jenkins' P1 force at a dipped joint: the high-frequency peak (British Rail, 1974).

    .. math:: P_1 = P_0 + \theta\, V
              \sqrt{\frac{K_H\, m_e}{1 + m_e / M_u}}

    Parameters
    ----------
    P0 : array_like
        Static wheel load, ≥ 0. [N]
    dip_angle : array_like
        Total joint dip angle θ (Jenkins' 2α), ≥ 0. [rad]
    speed : array_like
        Running speed V, ≥ 0. [m/s]
    m_unsprung : array_like
        Unsprung mass per wheel M_u. [kg]
    m_rail : array_like
        Effective rail mass m_e that moves in the first ~0.5 ms, > 0. [kg]
    k_contact : array_like
        Linearised Hertzian contact stiffness K_H, > 0. [N/m]

    Returns
    -------
    float or ndarray
        P1 (P0 included). [N]

    Notes
    -----
    P1 is the peak of the wheel and the effective rail mass bouncing on the contact
    spring, at a few hundred Hz to over 1 kHz. The paper's model, with no contact
    spring, has nothing to compare it with; the beam model (:mod:`railnb.interaction`)
    shows P1 as its first contact-force peak, within 0.5 ms of the kink (notebook 09),
    but is not compared with this formula, for want of a sourced m_e. The
    formula is quoted from memory of its common form and **could not be confirmed**
    against Jenkins et al. [4] or a secondary source here; no typical m_e or K_H is
    given for the same reason. It is the undamped first peak of M_u and m_e coupled
    by K_H after a vertical-velocity step θV (the same argument as P2), which
    ``tests/test_methods.py`` checks.

    Examples
    --------
    >>> round(jenkins_p1(112.5e3, 5e-3, 200 / 3.6, 1000.0, 30.0, 1.5e9))
    170561
    """
    P0 = check("P0", P0, "N", 0.0)
    angle = check("dip_angle", dip_angle, "rad", 0.0, 0.5)
    V = check("speed", speed, "m/s", 0.0)
    Mu = check("m_unsprung", m_unsprung, "kg", 0.0, low_open=True)
    me = check("m_rail", m_rail, "kg", 0.0, low_open=True)
    kh = check("k_contact", k_contact, "N/m", 0.0, low_open=True)
    return as_output(P0 + angle * V * np.sqrt(kh * me / (1.0 + me / Mu)))
