r"""Design questions beyond the paper: the worst speed and wavelength, the total load, contact loss.

Two forces act on the defect (:mod:`railnb.defect`, "Which deflection, which force"): the
**force into the track** F = h_TRACK·z (the paper's dynamic load; through the rail seat
into sleepers and ballast) and the **wheel–rail contact force** P = F + m_TRACK·z''
(what a wheel-force limit and a measuring wheelset see). Every function here that
returns a load says which one, with ``force="contact"`` or ``force="track"``.

The force into the track on the defect is F_max = h_TRACK · z_max, with
z_max = α (m_NSM/M) ŷ(n) and ŷ(n) the peak of Table 1 (:func:`railnb.defect.peak_response`;
M = m_NSM + m_TRACK; the paper writes ζ for ŷ, railnb keeps ζ for the damping ratio).
Since h_TRACK m_NSM/M = m_NSM ω_n²,

.. math:: \frac{F_{max}}{\alpha} = m_{NSM}\, \omega_n^2\, \hat y(n), \qquad
          n = \frac{T_1}{T_n} = \frac{\lambda}{V\, T_n}.

For a given track the speed V and the wavelength λ enter **only through n**, so the worst
combination is the n* that maximises ŷ(n): n* = 0.6678 (Section 5 of the paper reads 2/3
off its graph). Hence, for the force into the track,

* the **defect resonance speed** of a wavelength, V* = λ/(n* T_n) (:func:`resonance_speed`) —
  not the *track critical speed* of a load moving along the rail, a property of the beam on
  its foundation alone (hundreds of m/s; :mod:`railnb.winkler`);
* the worst wavelength for a speed, λ* = n* V T_n.

The contact force has no such worst case: it carries −(m_TRACK/M)·m_NSM η'' on top of
(m_NSM/M)·F, the force that makes the track mass follow the dip's curvature, and that
grows like (V/λ)² without bound as the dip gets shorter or the train faster, until the
wheel loses contact (:func:`contact_loss_sagitta`).

The total load on the wheel adds the static load Q, the semi-static load in a curve Q_I
(:func:`railnb.loads.semi_static_load`, I the cant deficiency) and the largest dynamic increment
of the passage, on the defect or in the ringing after it (:func:`passage_force_per_sagitta`);
the sleeper under the wheel takes the share Ā of the force into the track (Eq. 2,
:func:`railnb.track.static_reaction_ratio`).

The fast table
--------------
A design map evaluates ŷ(n) on 10⁵–10⁶ cells per slider move; the exact
:func:`railnb.defect.peak_response` takes about 0.1 ms per value. Because n is the
only variable, :func:`fast_peak_response` interpolates a cached table of the exact
values (10 201 nodes: spacing 0.0005 for n ≤ 2, 0.01 up to n = 64; built once in
about 1.3 s). Beyond n = 64 it uses the envelope 1/(n² − 1) (the peak of Eq. 10 is
½/(n² − 1) · max(cos 2πnμ − cos 2πμ) and the bracket reaches 2 − O(1/n²)).
Measured against the exact values (``tests/test_design.py``): absolute error below
1e-5 for n ≤ 64 (7.8e-6 at most on 8000 random n, 5.3e-6 of the global peak
1.4708) and below 2e-7 beyond. The contact force depends on m_NSM/M as well; its maps use
:func:`railnb.shock_spectrum.force_spectrum` directly.

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Section 2 (Eq. 2, Q_I), Section 4 (Eq. 8), Section 5 (Table 1).
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy.optimize import minimize_scalar

from . import defect, loads, shock_spectrum, track
from ._validation import as_output, check
from .presets import CASE_STUDY

__all__ = [
    "ILLUSTRATIVE_CURVE",
    "TotalLoad",
    "FORCES",
    "worst_frequency_ratio",
    "resonance_speed",
    "worst_wavelength",
    "fast_peak_response",
    "track_properties",
    "force_per_sagitta",
    "passage_force_per_sagitta",
    "force_ratio",
    "total_wheel_load",
    "sleeper_reaction",
    "contact_loss_sagitta",
]

#: A curve for the total-load examples (illustrative, not in the paper): cant deficiency
#: I = 0.1 m, centre of gravity 1.8 m above the rail, contact-point distance e = 1.5 m.
ILLUSTRATIVE_CURVE = {"cant_deficiency": 0.1, "h_cg": 1.8, "gauge": 1.5}

#: Where the fast table ends and the envelope 1/(n² − 1) takes over. [-]
TABLE_N_MAX = 64.0

#: The forces a load function can return: the wheel–rail contact force P or the force into
#: the track F = h_TRACK·z (module docstring).
FORCES = shock_spectrum.FORCES


class TotalLoad(NamedTuple):
    """The wheel load and its parts. [N]"""

    #: Static wheel load Q. [N]
    static: object
    #: Semi-static increment in a curve, Q_I. [N]
    semi_static: object
    #: Dynamic increment of the force named by ``force``: its largest over the passage, on the
    #: defect or in the ringing after it. [N]
    dynamic: object
    #: Their sum. [N]
    total: object
    #: Which force: "contact" (wheel–rail) or "track" (into the track). [-]
    force: str = "contact"


# -- the worst frequency ratio --------------------------------------------------------------


@lru_cache(maxsize=1)
def worst_frequency_ratio():
    r"""The frequency ratio n* at which the force into the track peaks highest on the defect.

    .. math:: n^* = \arg\max_n \hat y(n), \qquad
              \hat y(n) = \max_{0 \le \mu \le 1} y(\mu, n)

    Returns
    -------
    n_star : float
        n* = 0.6678 (the paper reads 2/3 off its graph). [-]
    peak : float
        ŷ(n*) = 1.4708 (printed 1.465). [-]

    Notes
    -----
    Bounded Brent search on the exact :func:`railnb.defect.peak_response` in
    [0.6, 0.75] (ŷ is smooth there: the maximum stays interior, μ ≈ 0.926). n* is
    accurate to about 1e-8, as a maximum is flat; the peak to about 1e-15.
    Computed once and cached.

    Examples
    --------
    >>> n_star, peak = worst_frequency_ratio()
    >>> round(n_star, 4), round(peak, 4)
    (0.6678, 1.4708)
    """
    res = minimize_scalar(
        lambda n: -defect.peak_response(n)[0],
        bounds=(0.6, 0.75),
        method="bounded",
        options={"xatol": 1e-10},
    )
    return float(res.x), float(-res.fun)


def _masses(h, m_nsm, m_track):
    return (
        check("h", h, "N/m", 0.0, low_open=True),
        check("m_nsm", m_nsm, "kg", 0.0, low_open=True),
        check("m_track", m_track, "kg", 0.0),
    )


def _period(h, m_nsm, m_track):
    return 2.0 * np.pi * np.sqrt((m_nsm + m_track) / h)


def resonance_speed(wavelength, h, m_nsm, m_track):
    r"""The defect resonance speed: where a defect of wavelength λ drives the force into the
    track highest.

    .. math:: V^* = \frac{\lambda}{n^* T_n}, \qquad
              T_n = 2\pi\sqrt{\frac{m_{NSM} + m_{TRACK}}{h_{TRACK}}}

    Parameters
    ----------
    wavelength : array_like
        Defect wavelength λ. [m]
    h : array_like
        Dynamic stiffness h_TRACK. [N/m]
    m_nsm : array_like
        Non-suspended mass. [kg]
    m_track : array_like
        Participating track mass. [kg]

    Returns
    -------
    float or ndarray
        V*. [m/s]

    Notes
    -----
    F_max depends on V only through n (module docstring), so V* maximises it exactly
    (up to n*'s 1e-8). Faster than V*, the force into the track falls again: the wheel
    crosses the defect too fast for the track to follow it (the contact force does not
    fall: :func:`force_per_sagitta`). Not the track critical speed of a moving load on
    the rail (:mod:`railnb.winkler`), which is a property of the beam and its foundation.

    Examples
    --------
    A 10 m defect on the case-study track (T_n = 0.0257 s): 2100 km/h; a 1.5 m one:

    >>> from railnb.presets import CASE_STUDY as c
    >>> round(resonance_speed(10.0, c.h_track, c.m_nsm, c.m_track) * 3.6)
    2100
    >>> round(resonance_speed(1.5, c.h_track, c.m_nsm, c.m_track) * 3.6)
    315
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    h, m_nsm, m_track = _masses(h, m_nsm, m_track)
    return as_output(wavelength / (worst_frequency_ratio()[0] * _period(h, m_nsm, m_track)))


def worst_wavelength(speed, h, m_nsm, m_track):
    r"""The defect wavelength that drives the force into the track highest at a speed.

    .. math:: \lambda^* = n^* V T_n

    Parameters
    ----------
    speed : array_like
        Running speed V. [m/s]
    h, m_nsm, m_track : array_like
        As in :func:`resonance_speed`. [N/m], [kg], [kg]

    Returns
    -------
    float or ndarray
        λ*. [m]

    Examples
    --------
    At 300 km/h on the case-study track the worst defect is 1.43 m long:

    >>> from railnb.presets import CASE_STUDY as c
    >>> round(worst_wavelength(300 / 3.6, c.h_track, c.m_nsm, c.m_track), 2)
    1.43
    """
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    h, m_nsm, m_track = _masses(h, m_nsm, m_track)
    return as_output(worst_frequency_ratio()[0] * speed * _period(h, m_nsm, m_track))


# -- the fast table -------------------------------------------------------------------------


@lru_cache(maxsize=1)
def _peak_table():
    n = np.unique(np.r_[np.linspace(0.0, 2.0, 4001), np.arange(2.0, TABLE_N_MAX + 0.005, 0.01)])
    peak, _ = defect.peak_response(n)
    n.flags.writeable = False
    peak.flags.writeable = False
    return n, peak


def fast_peak_response(n):
    r"""Table 1's peak ŷ(n), interpolated from a cached table of exact values (fast).

    .. math:: \hat y(n) \approx \operatorname{interp}(n;\ n_i, \hat y(n_i))
              \ (n \le 64), \qquad \hat y(n) \approx \frac{1}{n^2 - 1}\ (n > 64)

    Parameters
    ----------
    n : array_like
        Frequency ratio, in [0, 1000]. [-]

    Returns
    -------
    float or ndarray
        ŷ(n). [-]

    Notes
    -----
    Absolute error below 1e-5 for n ≤ 64 and below 2e-7 beyond, measured against
    :func:`railnb.defect.peak_response` (module docstring, ``tests/test_design.py``).
    The first call builds the table (about 1.3 s); then 10⁶ values take ~20 ms.

    Examples
    --------
    >>> round(fast_peak_response(2 / 3), 4), round(defect.peak_response(2 / 3)[0], 4)
    (1.4708, 1.4708)
    """
    n = check("n", n, "-", 0.0, defect.N_MAX)
    return as_output(_fast_peak(n))


def _fast_peak(n):
    nodes, peak = _peak_table()
    with np.errstate(divide="ignore"):
        envelope = 1.0 / (np.maximum(n, TABLE_N_MAX) ** 2 - 1.0)
    return np.where(n <= TABLE_N_MAX, np.interp(n, nodes, peak), envelope)


# -- the track from its layers ----------------------------------------------------------------


def track_properties(
    layers, m_nsm, m0=CASE_STUDY.m0, E=CASE_STUDY.E, J=CASE_STUDY.J, spacing=CASE_STUDY.spacing
):
    """:func:`railnb.track.track_model` with the case study's rail, sleepers and m₀ as defaults.

    A thin alias for the calls that vary only the layers and the unsprung mass (notebooks
    01–08 and their tests): the one chain layers → ρ_total → h_TRACK, m_TRACK → T_n lives in
    :func:`railnb.track.track_model`, whose floor is below the presets and so cannot default
    to the case study.

    Parameters
    ----------
    layers : sequence of array_like
        Layer stiffnesses per rail seat (Eq. 3). [N/m]
    m_nsm : array_like
        Non-suspended mass, for T_n. [kg]
    m0 : array_like, optional
        Track mass per metre moving with the wheel; default the case study's. [kg/m]
    E, J, spacing : array_like, optional
        Rail modulus, second moment of area, sleeper spacing; default the case
        study's. [Pa], [m⁴], [m]

    Returns
    -------
    railnb.track.TrackModel
        ``rho`` [N/m] and the derived ``h_track`` [N/m], ``m_track`` [kg],
        ``reaction_ratio`` [-], ``natural_period`` [s], ``moving_mass`` [kg], ``mass_ratio`` [-].

    Examples
    --------
    The case study's layers give back its h_TRACK = 8539.6 t/m and m_TRACK = 0.426 t:

    >>> p = track_properties(CASE_STUDY.layers, CASE_STUDY.m_nsm)
    >>> round(p.h_track / 1e4, 1), round(p.m_track, 1), round(p.reaction_ratio, 4)
    (8539.6, 426.0, 0.3553)
    """
    return track.track_model(layers, E, J, spacing, m0, m_nsm)


# -- loads ------------------------------------------------------------------------------------


def _n_and_scale(speed, wavelength, h, m_nsm, m_track):
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    h, m_nsm, m_track = _masses(h, m_nsm, m_track)
    n = wavelength / (speed * _period(h, m_nsm, m_track))
    if np.any(n > defect.N_MAX):
        raise ValueError(
            f"wavelength/(speed*T_n) [-] must be at most {defect.N_MAX:g} "
            f"(railnb.defect.N_MAX); got {float(np.max(n)):.6g}. Beyond it the dynamic "
            "increment is below 1e-6 of the sagitta's: lower the wavelength or raise the speed."
        )
    return n, h * m_nsm / (m_nsm + m_track), m_nsm / (m_nsm + m_track)


def force_per_sagitta(speed, wavelength, h, m_nsm, m_track, force="contact", *, fast=False):
    r"""The largest increment of a force on the defect per unit sagitta, undamped.

    .. math:: \frac{P_{max}}{\alpha} = m_{NSM}\,\omega_n^2 \max_{0\le\mu\le 1}
              \left[\frac{m_{NSM}}{M}\, y - \frac{m_{TRACK}}{M}\frac{\cos 2\pi\mu}{2n^2}\right], \qquad
              \frac{F_{max}}{\alpha} = m_{NSM}\,\omega_n^2\, \hat y(n)

    with m_NSM ω_n² = h_TRACK m_NSM/M and n = λ/(V T_n).

    Parameters
    ----------
    speed : array_like
        Running speed V. [m/s]
    wavelength : array_like
        Defect wavelength λ. [m]
    h, m_nsm, m_track : array_like
        As in :func:`resonance_speed`. [N/m], [kg], [kg]
    force : {"contact", "track"}, optional
        The wheel–rail contact force P (default) or the force into the track F. [-]
    fast : bool, optional
        For ``force="track"``: use :func:`fast_peak_response` (error below 1e-5 in ŷ)
        instead of the exact peak; for maps.

    Returns
    -------
    float or ndarray
        P_max/α or F_max/α; multiply by 1e-3 for newtons per mm of sagitta. [N/m]

    Notes
    -----
    On the defect, as the paper; the ringing after it can go higher
    (:func:`railnb.shock_spectrum.force_spectrum` has the whole passage, damped).

    Examples
    --------
    The case study, 10 m defect at 300 km/h: 2.7 kN per mm of sagitta into the track,
    2.3 kN between wheel and rail:

    >>> c = CASE_STUDY
    >>> round(force_per_sagitta(300 / 3.6, 10.0, c.h_track, c.m_nsm, c.m_track, "track") * 1e-3)
    2734
    >>> round(force_per_sagitta(300 / 3.6, 10.0, c.h_track, c.m_nsm, c.m_track) * 1e-3)
    2290
    """
    if force not in FORCES:
        raise ValueError(
            f"force must be 'contact' (the wheel–rail contact force) or 'track' (the force into "
            f"the track, h_TRACK·z); got {force!r}."
        )
    n, scale, r = _n_and_scale(speed, wavelength, h, m_nsm, m_track)
    if force == "track":
        peak = _fast_peak(n) if fast else defect.peak_response(n)[0]
    else:
        peak = shock_spectrum.primary_force_peak(n, 0.0, r)
    return as_output(scale * np.asarray(peak))


def passage_force_per_sagitta(speed, wavelength, h, m_nsm, m_track, force="contact", damping_ratio=0.0):
    r"""The largest increment of a force over the whole passage per unit sagitta: on the defect or after it.

    .. math:: \frac{\Delta_{max}}{\alpha} = m_{NSM}\,\omega_n^2 \max_{\mu \ge 0} \frac{P}{F_0}
              \ \text{or}\ \max_{\mu \ge 0} \frac{F}{F_0}

    (:func:`railnb.shock_spectrum.force_spectrum`, ``overall_max``; F₀ = α m_NSM ω_n²): what
    :func:`force_per_sagitta` gives on the defect alone, and the ringing after it besides.

    Parameters
    ----------
    speed, wavelength : array_like
        V and λ. [m/s], [m]
    h, m_nsm, m_track : array_like
        As in :func:`resonance_speed`. [N/m], [kg], [kg]
    force : {"contact", "track"}, optional
        The wheel–rail contact force P (default) or the force into the track F. [-]
    damping_ratio : array_like, optional
        ζ in [0, 1); 0, the paper's, by default. [-]

    Returns
    -------
    float or ndarray
        Δ_max/α; multiply by 1e-3 for newtons per mm of sagitta. [N/m]

    Examples
    --------
    The case study at 300 km/h over 1.5 m: the contact force's 47.7 kN per mm on the defect,
    66.6 kN over the passage:

    >>> c = CASE_STUDY
    >>> track = (c.h_track, c.m_nsm, c.m_track)
    >>> round(force_per_sagitta(300 / 3.6, 1.5, *track) * 1e-6, 1), round(passage_force_per_sagitta(300 / 3.6, 1.5, *track) * 1e-6, 1)
    (47.7, 66.6)
    """
    if force not in FORCES:
        raise ValueError(
            f"force must be 'contact' (the wheel–rail contact force) or 'track' (the force into "
            f"the track, h_TRACK·z); got {force!r}."
        )
    n, scale, r = _n_and_scale(speed, wavelength, h, m_nsm, m_track)
    top = np.asarray(shock_spectrum.force_spectrum(n, damping_ratio, r, force).overall_max)
    return as_output(scale * top)


def force_ratio(speed, wavelength, sagitta, Q, h, m_nsm, m_track, force="contact", *, fast=False):
    r"""The largest increment of a force on the defect relative to the static wheel load.

    .. math:: \frac{P_{max}}{Q}\ \text{or}\ \frac{F_{max}}{Q}
              = \frac{\alpha}{Q}\,\frac{F_{max}}{\alpha}\ (\text{:func:`force_per_sagitta`})

    Parameters
    ----------
    speed, wavelength : array_like
        V and λ. [m/s], [m]
    sagitta : array_like
        Depth α of the defect. [m]
    Q : array_like
        Static wheel load. [N]
    h, m_nsm, m_track : array_like
        As in :func:`resonance_speed`. [N/m], [kg], [kg]
    force : {"contact", "track"}, optional
        As in :func:`force_per_sagitta`.
    fast : bool, optional
        As in :func:`force_per_sagitta`.

    Returns
    -------
    float or ndarray
        P_max/Q or F_max/Q. [-]

    Notes
    -----
    The conclusion of the paper quotes 9.24 %; its inputs are not all given.
    With the case-study track, α = 1 mm and n = 2.5 the exact peak of the force into
    the track gives 9.3 % (Table 1's printed 0.18 gives 9.6 %, :mod:`railnb.dynamics`);
    the contact force 7.6 %.

    Examples
    --------
    >>> c = CASE_STUDY
    >>> V = 10.0 / (2.5 * c.natural_period)
    >>> args = (V, 10.0, 1e-3, c.Q, c.h_track, c.m_nsm, c.m_track)
    >>> round(100 * force_ratio(*args, "track"), 2), round(100 * force_ratio(*args), 2)
    (9.3, 7.61)
    """
    alpha = check("sagitta", sagitta, "m", 0.0)
    Q = check("Q", Q, "N", 0.0, low_open=True)
    per = np.asarray(force_per_sagitta(speed, wavelength, h, m_nsm, m_track, force, fast=fast))
    return as_output(alpha * per / Q)


def total_wheel_load(
    speed,
    wavelength,
    sagitta,
    Q,
    h,
    m_nsm,
    m_track,
    cant_deficiency=0.0,
    h_cg=ILLUSTRATIVE_CURVE["h_cg"],
    gauge=ILLUSTRATIVE_CURVE["gauge"],
    *,
    force="contact",
    damping_ratio=0.0,
):
    r"""The largest load of the passage: static + semi-static + the largest dynamic increment of a force.

    .. math:: Q_{total} = Q + Q_I + \Delta, \qquad
              Q_I = \frac{2 I h_{CG}}{e^2} Q, \qquad
              \Delta = \alpha\, m_{NSM}\,\omega_n^2 \max_{\mu \ge 0} \frac{P}{F_0}\ (\text{contact})
              \ \text{or}\ \max_{\mu \ge 0} \frac{F}{F_0}\ (\text{track})

    with F₀ = α m_NSM ω_n² and the largest P/F₀ or F/F₀ over the whole passage — on the
    defect and in the ringing after it (:func:`railnb.shock_spectrum.force_spectrum`,
    ``overall_max``): the one definition of the largest dynamic load railnb uses, the one
    :func:`railnb.assessment.assess` judges against a limit.

    Parameters
    ----------
    speed, wavelength : array_like
        V and λ. [m/s], [m]
    sagitta : array_like
        Depth α of the defect. [m]
    Q : array_like
        Static wheel load. [N]
    h, m_nsm, m_track : array_like
        As in :func:`resonance_speed`. [N/m], [kg], [kg]
    cant_deficiency : array_like, optional
        I of the curve; 0 on straight track (default). [m]
    h_cg, gauge : array_like, optional
        Centre-of-gravity height and contact-point distance e; defaults from
        :data:`ILLUSTRATIVE_CURVE`. [m], [m]
    force : {"contact", "track"}, optional
        The wheel–rail contact force (default: the wheel load) or the force into the track
        (the load on rail seat and sleeper, :func:`sleeper_reaction`).
    damping_ratio : array_like, optional
        ζ in [0, 1) of the track under the wheel; 0, the paper's, by default. [-]

    Returns
    -------
    TotalLoad
        ``static``, ``semi_static``, ``dynamic``, ``total`` [N], broadcast together, and
        ``force``, which force they are.

    Notes
    -----
    The parts are added as the paper adds them (linear superposition), on the **outer**
    wheel of a curve (+Q_I): the wheel that carries the larger load. The inner wheel
    carries Q − Q_I and is the one that lifts off first (:func:`contact_loss_sagitta` with
    ``semi_static_load=-Q_I``). The largest increment on the defect alone, the paper's,
    is :func:`force_per_sagitta`; after a short or fast dip the ringing goes higher: at
    300 km/h over a 1.5 m dip the contact force's 47.7 kN per mm on the defect is 28 %
    below the passage's 66.6 kN.

    Examples
    --------
    The case study at 300 km/h over a 1 mm, 1.5 m defect in the illustrative curve: the
    track carries 95.0 kN more, the wheel presses 66.6 kN harder on the rail:

    >>> c = CASE_STUDY
    >>> args = (300 / 3.6, 1.5, 1e-3, c.Q, c.h_track, c.m_nsm, c.m_track)
    >>> t = total_wheel_load(*args, cant_deficiency=0.1, force="track")
    >>> [round(v / 1e3, 1) for v in t[:4]], t.force
    ([112.5, 18.0, 95.0, 225.5], 'track')
    >>> round(total_wheel_load(*args, cant_deficiency=0.1).dynamic / 1e3, 1)
    66.6
    """
    Q = check("Q", Q, "N", 0.0, low_open=True)
    alpha = check("sagitta", sagitta, "m", 0.0)
    per = np.asarray(passage_force_per_sagitta(speed, wavelength, h, m_nsm, m_track, force, damping_ratio))
    semi = np.asarray(loads.semi_static_load(Q, cant_deficiency, h_cg, gauge))
    dyn = alpha * per
    static, semi, dyn = np.broadcast_arrays(Q, semi, dyn)
    parts = (as_output(v) for v in (static, semi, dyn, static + semi + dyn))
    return TotalLoad(*parts, force)


def sleeper_reaction(track_load, reaction_ratio):
    r"""The load on the sleeper under the wheel, R = Ā · (load into the track) (Eq. 2).

    .. math:: R = \bar{A}\, (Q + Q_I + F_{max})

    Parameters
    ----------
    track_load : array_like
        The load the track carries under the wheel: static + semi-static + the force into
        the track, e.g. ``total_wheel_load(..., force="track").total``. [N]
    reaction_ratio : array_like
        Ā in (0, 1], :func:`railnb.track.static_reaction_ratio`. [-]

    Returns
    -------
    float or ndarray
        R. [N]

    Notes
    -----
    Ā is the static share (Zimmermann). Using it for the dynamic part is the
    quasi-static assumption: it holds while the defect is much longer than the
    characteristic length L (about 0.8 m here) and n is not small. It applies to the
    force into the track, not to the contact force, whose difference accelerates the
    track mass.

    Examples
    --------
    >>> round(sleeper_reaction(218.3e3, 0.3553) / 1e3, 1)
    77.6
    """
    track_load = check("track_load", track_load, "N", 0.0)
    ratio = check("reaction_ratio", reaction_ratio, "-", 0.0, 1.0, low_open=True)
    return as_output(ratio * track_load)


def contact_loss_sagitta(speed, wavelength, Q, h, m_nsm, m_track, damping_ratio=0.0, semi_static_load=0.0):
    r"""The sagitta at which the wheel lifts off the rail somewhere on the passage.

    .. math:: \alpha_{lift} = \frac{Q + Q_I}{m_{NSM}\,\omega_n^2\,
              \left|\min_{\mu \ge 0} P/F_0\right|}

    The contact force is P = F₀·(P/F₀) with F₀ = α m_NSM ω_n² (linear in α), and the wheel
    loses contact when the total, Q + Q_I + P, reaches 0: on the defect or in the ringing
    after it (:func:`railnb.shock_spectrum.force_spectrum`, ``overall_min``).

    Parameters
    ----------
    speed, wavelength : array_like
        V and λ. [m/s], [m]
    Q : array_like
        Static wheel load. [N]
    h, m_nsm, m_track : array_like
        As in :func:`resonance_speed`. [N/m], [kg], [kg]
    damping_ratio : array_like, optional
        ζ in [0, 1) of the track under the wheel. [-]
    semi_static_load : array_like, optional
        Q_I, the semi-static increment in a curve (on the loaded wheel; on the unloaded one
        pass a negative value). [N]

    Returns
    -------
    float or ndarray
        α_lift: deeper dips of this wavelength at this speed lift the wheel. [m]

    Notes
    -----
    Within the paper's model (rigid wheel–rail contact, linear track), which cannot show
    what happens once the wheel is in the air; :mod:`railnb.interaction` can.

    Examples
    --------
    A 1.5 m dip at 300 km/h on the case-study track lifts the wheel from 1.7 mm on;
    a 5.35 m one (n = 2.5) only from 11.9 mm:

    >>> c = CASE_STUDY
    >>> track = (c.Q, c.h_track, c.m_nsm, c.m_track)
    >>> round(contact_loss_sagitta(300 / 3.6, 1.5, *track) * 1e3, 2)
    1.69
    >>> round(contact_loss_sagitta(300 / 3.6, 5.35, *track) * 1e3, 1)
    11.9
    """
    Q = check("Q", Q, "N", 0.0, low_open=True)
    semi = check("semi_static_load", semi_static_load, "N")
    n, scale, r = _n_and_scale(speed, wavelength, h, m_nsm, m_track)
    low = np.asarray(shock_spectrum.force_spectrum(n, damping_ratio, r).overall_min)
    with np.errstate(divide="ignore"):
        return as_output(np.where(low < 0.0, (Q + semi) / (scale * np.abs(low)), np.inf))
