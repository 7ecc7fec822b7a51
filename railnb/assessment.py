r"""The verdict on one dip: the allowable sagitta of a wheel-force limit, and every criterion at once.

:mod:`railnb.limits` holds the standards' limits and the geometry that turns a cosine dip into
the quantities they are written in; this module adds the dynamics — the wheel–rail contact
force the dip causes over the whole passage, on the right wheel, from the model that holds
there, read as the standard measures it — and from it the allowable sagitta of a force
limit, :func:`assess` (every criterion of one defect together) and :func:`allowable_speed`
(the speed up to which the dip is acceptable: the speed restriction it calls for).

The allowable sagitta of a wheel-force limit
--------------------------------------------
Every force of the paper's model is linear in the sagitta: F₀ = α·m_NSM·ω_n² times a
function of n = λ/(V T_n) (:mod:`railnb.defect`). So the largest α for which the largest
contact force of the whole passage (on the dip and in the ringing after it) stays within a
limit is one division (:func:`allowable_sagitta`), and so is the α at which the contact
force falls to zero and the wheel lifts off. The model cannot follow the wheel in the air,
so the allowable sagitta is the smaller of the two, and the result says which one governs.

Which wheel
-----------
In a curve with cant deficiency the semi-static load Q_I (the paper's Section 2) loads the
outer wheel, Q + Q_I, and unloads the inner one, Q − Q_I. A dip under either wheel is judged
on both: the force limit on the outer wheel (the larger static load), lift-off on the inner
wheel (the smaller static load to lose):

.. math:: Q + Q_I + P_{max} \le Q_{max,lim}, \qquad Q - Q_I + P_{min} > 0 .

Which model
-----------
Notebook 09's map (:func:`railnb.model_comparison.paper_model_border`) finds the paper's
model within ±10 % of a rail on discrete sleepers with Hertz contact for n above 1.49 on the
case-study track and wheel, and too low below (down to 0.65 of the beam model's increment).
``model="auto"`` (the default) takes the paper's model where n ≥ :data:`PAPER_MODEL_FROM_N`
(the map's border with a margin for tracks and wheels unlike the map's: the border moved to
1.51 for a locomotive's wheel in notebook 09's exercise 1) and the beam model elsewhere
(:func:`railnb.interaction.run` on the case's track, :meth:`~railnb.interaction.DiscreteTrack.from_case`,
and wheel: its largest contact force over the whole run, contact loss included). The beam
model's force is not linear in α once the wheel flies: its allowable sagitta is found by a
root-find on the beam model itself, not by a scaling.

Which reading of EN 14363
-------------------------
EN 14363 / UIC 518 limit the 99.85 % value of the vertical wheel force low-passed at 20 Hz in
a vehicle's test run. A model of one dip has no statistics, and its single peak is another
quantity. railnb computes both readings of the single event — the unfiltered peak, and the
force low-passed at 20 Hz over the whole passage (:data:`railnb.shock_spectrum.LOWPASS_CUTOFF`,
a zero-phase Butterworth of order 4) — and by default compares the **stricter** of the two
(``force_reading="strictest"``): mostly the unfiltered peak, but a low-pass can overshoot and
exceed it (by up to 8 % for a damped track near n ≈ 5), so neither one is conservative
everywhere. The table says which reading was compared.

What "acceptable" means
-----------------------
Below each rule's own level (:data:`railnb.limits.LEVELS`): FRA's minimum safety standard,
EN 13848-5's immediate action limit, Bane NOR's maintenance limit, EN 14363's acceptance
limit of a vehicle's test used as a yardstick for the model's force. Not "needs no
maintenance".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import NamedTuple

import numpy as np
from scipy import constants, optimize

from . import _bandpass, defect, interaction, limits, loads, model_comparison, presets, shock_spectrum, track
from ._validation import as_output, check

__all__ = [
    "AllowableSagitta",
    "AllowableCurves",
    "GOVERNED_BY",
    "MODELS",
    "FORCE_READINGS",
    "PAPER_MODEL_FROM_N",
    "allowable_sagitta",
    "allowable_sagitta_curves",
    "WHEEL_FORCE",
    "LIFT_OFF",
    "ALLOWABLE",
    "CLASS_SPEED",
    "class_speed_criterion",
    "Input",
    "Assessment",
    "assess",
    "AllowableSpeed",
    "allowable_speed",
    "LOWPASS_OVERSHOOT",
    "WheelLoads",
    "wheel_loads",
]

_KMH = constants.kmh  # 1/3.6 m/s

#: The models a verdict can use: "auto" (the paper's where it holds, the beam model elsewhere),
#: "paper" (the paper's one-spring model, closed form) or "beam" (a rail on discrete sleepers
#: with Hertz contact, railnb.interaction).
MODELS = ("auto", "paper", "beam")
#: The readings of EN 14363's force: "strictest" (the larger of the other two), "unfiltered"
#: (the single event's peak) or "filtered" (low-passed at 20 Hz, zero phase).
FORCE_READINGS = ("strictest", "unfiltered", "filtered")
#: The frequency ratio n = λ/(V T_n) from which ``model="auto"`` takes the paper's model: the
#: shipped map's border, n = 1.49 (:func:`railnb.model_comparison.paper_model_border`), with a
#: margin of a third for tracks and wheels other than the map's (tested against the map). [-]
PAPER_MODEL_FROM_N = 2.0
_FILTER_TEXT = (f"low-passed at {shock_spectrum.LOWPASS_CUTOFF:g} Hz (railnb's reading of EN 14363's filter: "
                f"Butterworth, order {shock_spectrum.LOWPASS_ORDER}, forward and backward, zero phase)")


# -- the allowable sagitta of a wheel-force limit ----------------------------------------------

#: What sets the allowable sagitta (:class:`AllowableSagitta`): the force limit; the wheel
#: lifting off the rail before the force reaches it; or the static loads, which alone reach
#: the limit (or leave the inner wheel no contact force), so that no dip is allowed.
GOVERNED_BY = ("force limit", "lift-off", "static loads")

_FORCE_HINT = ("force must be 'contact' (the wheel–rail contact force P, for a wheel-force limit) or "
               "'track' (the force into the track h_TRACK·z + Γ·z', for a limit on the track's load)")


class AllowableSagitta(NamedTuple):
    """The largest sagitta a force limit allows, what sets it, and its two candidates."""

    #: The allowable sagitta, min(force_limited, lift_off); 0 where the static loads alone
    #: reach the limit. [m]
    sagitta: object
    #: The sagitta at which Q + Q_I + the largest increment of the force (outer wheel) reaches
    #: the limit. [m]
    force_limited: object
    #: The sagitta at which the contact force of the inner wheel, Q − Q_I + P, falls to zero:
    #: the wheel lifts off. [m]
    lift_off: object
    #: One of :data:`GOVERNED_BY` per point (a str for scalar input).
    governed_by: object
    #: The largest increment of the force over the whole passage per unit sagitta, by the
    #: reading compared: m_NSM ω_n² · max P/F₀ (or F/F₀); NaN for the beam model, whose force
    #: is not linear in the sagitta. [N/m]
    increment_per_sagitta: object
    #: Which force the limit is on: "contact" or "track".
    force: str
    #: Which reading of the force set ``force_limited``: "unfiltered" or "filtered" per point.
    reading: object = "unfiltered"
    #: Which model: "paper" or "beam".
    model: str = "paper"


def _force_choice(force):
    if force not in shock_spectrum.FORCES:
        raise ValueError(f"{_FORCE_HINT}; got {force!r}.")
    return force


def _reading_choice(reading):
    if not isinstance(reading, str) or reading not in FORCE_READINGS:
        raise ValueError(f"force_reading must be one of {FORCE_READINGS} ('strictest': the larger of the unfiltered "
                         f"peak and the force {_FILTER_TEXT}); got {reading!r}")
    return reading


def _track_inputs(h, m_nsm, m_track):
    return (
        check("h", h, "N/m", 0.0, low_open=True),
        check("m_nsm", m_nsm, "kg", 0.0, low_open=True),
        check("m_track", m_track, "kg", 0.0),
    )


def _frequency_ratio(wavelength, speed, period):
    n = wavelength / (speed * period)
    if np.any(n > defect.N_MAX):
        raise ValueError(
            f"wavelength/(speed*T_n) [-] must be at most {defect.N_MAX:g} (railnb.defect.N_MAX), the "
            f"model's domain; got {float(np.max(n)):.6g}. Beyond it the crossing is quasi-static and the "
            "dynamic increment below 1e-6 of the sagitta's: lower the wavelength or raise the speed."
        )
    return n


def _increments(n, zeta, mass_ratio, force, reading="unfiltered", cutoff_period=None):
    """(largest increment of ``force`` by ``reading``, which reading it is, largest unloading of
    the contact force), per F₀. Lift-off is an instant: judged on the unfiltered force."""
    spectrum = shock_spectrum.force_spectrum(n, zeta, mass_ratio, force)
    contact = spectrum if force == "contact" else shock_spectrum.force_spectrum(n, zeta, mass_ratio)
    top = np.asarray(spectrum.overall_max)
    which = np.full(top.shape, "unfiltered", dtype=object)
    if reading != "unfiltered":
        low_passed = np.asarray(shock_spectrum.lowpassed_force_extremes(n, zeta, mass_ratio, cutoff_period, force)[0])
        if reading == "filtered":
            top, which = np.broadcast_arrays(low_passed, np.array("filtered", dtype=object))
        else:
            higher = low_passed > top
            top = np.where(higher, low_passed, top)
            which = np.where(higher, "filtered", which)
    return top, which, -np.asarray(contact.overall_min)


def _allowable(per, unloading, room, lift_base):
    """The allowable sagitta from the increments per sagitta [N/m] (``per`` of the limited
    force, on the outer wheel; ``unloading`` of the contact force, on the inner wheel), the
    room Q_lim − Q − Q_I and the inner wheel's static load Q − Q_I [N]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        force_limited = np.where(room <= 0.0, 0.0, np.where(per > 0.0, room / per, np.inf))
        lift = np.where(lift_base <= 0.0, 0.0, np.where(unloading > 0.0, lift_base / unloading, np.inf))
    sagitta = np.minimum(force_limited, lift)
    governed = np.where((room <= 0.0) | (lift_base <= 0.0), GOVERNED_BY[2],
                        np.where(lift < force_limited, GOVERNED_BY[1], GOVERNED_BY[0]))
    return sagitta, force_limited, lift, governed


def _as_text(values):
    values = np.asarray(values)
    return values.item() if values.ndim == 0 else values


def _limit_value(force_limit):
    return force_limit.value if isinstance(force_limit, limits.LimitValue) else force_limit


def allowable_sagitta(wavelength, speed, Q, h, m_nsm, m_track, force_limit, semi_static_load=0.0,
                      damping_ratio=0.0, force="contact", *, reading="strictest"):
    r"""The largest sagitta of a cosine dip for which a force stays within a limit over the whole passage.

    The paper's model in closed form:

    .. math:: \alpha_{allow} = \min(\alpha_F,\ \alpha_{lift}), \qquad
              \alpha_F = \frac{Q_{lim} - Q - Q_I}{m_{NSM}\,\omega_n^2\,\max_{\mu \ge 0} P/F_0},
              \qquad
              \alpha_{lift} = \frac{Q - Q_I}{m_{NSM}\,\omega_n^2\,\left|\min_{\mu \ge 0} P/F_0\right|}

    with F₀ = α·m_NSM·ω_n² = α·h_TRACK·m_NSM/M (M = m_NSM + m_TRACK), n = λ/(V T_n), and
    the extremes of the contact force P/F₀ (or, ``force="track"``, of the force into the
    track F/F₀ in α_F) on the defect and in the ringing after it
    (:func:`railnb.shock_spectrum.force_spectrum`, ``overall_max``, ``overall_min``); α_F on the
    outer wheel (Q + Q_I), α_lift on the inner wheel (Q − Q_I).

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ of the dip, > 0. [m]
    speed : array_like
        Running speed V, > 0. [m/s]
    Q : array_like
        Static wheel load, > 0. [N]
    h : array_like
        Dynamic stiffness of the track under the wheel h_TRACK, > 0. [N/m]
    m_nsm : array_like
        Unsprung (non-suspended) mass per wheel m_NSM, > 0. [kg]
    m_track : array_like
        Participating track mass m_TRACK, ≥ 0. [kg]
    force_limit : array_like or limits.LimitValue
        The limit Q_lim on the total force Q + Q_I + increment of the outer wheel, ≥ 0, e.g.
        :func:`railnb.limits.wheel_force_limit`. [N]
    semi_static_load : array_like, optional
        Q_I, the semi-static increment in a curve (:func:`railnb.loads.semi_static_load`):
        on the outer wheel, taken off the inner one; 0 on straight track. [N]
    damping_ratio : array_like, optional
        ζ of the track under the wheel, in [0, 1). [-]
    force : {"contact", "track"}, optional
        The force the limit is on: the wheel–rail contact force P (default; a wheel-force
        limit such as EN 14363's) or the force into the track h_TRACK·z + Γ·z'. [-]
    reading : {"strictest", "unfiltered", "filtered"}, optional
        Which reading of the force is held to the limit: the single event's unfiltered peak,
        the force low-passed at 20 Hz as EN 14363 measures it
        (:func:`railnb.shock_spectrum.lowpassed_force_extremes`, with f_c T_n of this track),
        or the stricter of the two (default). [-]

    Returns
    -------
    AllowableSagitta
        ``sagitta`` (the allowable one), ``force_limited`` (α_F), ``lift_off`` (α_lift),
        ``governed_by`` (:data:`GOVERNED_BY`), ``increment_per_sagitta``, ``force``,
        ``reading`` (which set α_F) and ``model`` ("paper"), broadcast over the inputs. [m], [N/m]

    Raises
    ------
    ValueError
        For an input out of range, and for n = λ/(V T_n) above ``railnb.defect.N_MAX``
        (the model's domain; beyond it the dip is crossed quasi-statically).

    Notes
    -----
    *Where it holds.* This is the paper's one-spring model, which notebook 09's map finds
    within ±10 % of a rail on discrete sleepers with Hertz contact only for n above 1.49 (on
    the case-study track and wheel) and too low below, down to 0.65 of the beam model's
    increment. For a verdict, :func:`assess` uses the beam model where n < 2
    (:data:`PAPER_MODEL_FROM_N`); this closed form does not.

    *Linear in α.* Every force increment is F₀ times a function of n (and ζ, m_NSM/M), so
    the total Q + Q_I + α·m_NSM ω_n² max(P/F₀) reaches the limit at a single α_F; the
    low-pass is linear too (and passes the static load unchanged). Where the static loads
    alone reach the limit (Q + Q_I ≥ Q_lim) no dip is allowed: 0, governed by "static loads".

    *Lift-off governs where it comes first.* The linear model (Eq. 5/7) presses the
    wheel on the rail whatever the sign of the contact force: beyond α_lift it would
    pull the wheel down, which a wheel cannot do. It leaves the rail instead and lands
    again, and no linear result says how hard (:mod:`railnb.methods` has Jenkins' P1/P2
    for impacts). So the model cannot vouch for any sagitta beyond α_lift, whatever the
    limit: the allowable sagitta is the smaller of the two. The inner wheel of a curve has
    the less static load to lose: cant deficiency lowers α_lift as it lowers α_F. For
    ``force="track"`` the lift-off is still that of the contact force.

    *The reading.* EN 14363 limits the 99.85 % value of a test run's force low-passed at
    20 Hz; a model of one dip has one event. Neither the unfiltered peak nor the low-passed
    one bounds the other (the low-pass overshoots a fast swing), so the default compares the
    larger and ``reading`` says which it was.

    Examples
    --------
    The case study, a 10 m dip at 300 km/h, against EN 14363 (170 kN for a 112.5 kN wheel
    above 250 km/h): the contact force allows 25.1 mm; the wheel would lift off only at
    47.1 mm:

    >>> c = presets.CASE_STUDY
    >>> V = 300 / 3.6
    >>> a = allowable_sagitta(10.0, V, c.Q, c.h_track, c.m_nsm, c.m_track, limits.wheel_force_limit(V, c.Q))
    >>> round(a.sagitta * 1e3, 1), round(a.lift_off * 1e3, 1), a.governed_by, a.reading
    (25.1, 47.1, 'force limit', 'unfiltered')

    A tram (35 kN per wheel; limit 125 kN) over a 1 m dip at 80 km/h: the wheel lifts off
    at 6.3 mm, long before the contact force would reach the limit (at 17.9 mm); in a curve
    with 100 mm of cant deficiency the inner wheel lifts off at 5.3 mm:

    >>> t = presets.build_case(vehicle="tram")
    >>> V = 80 / 3.6
    >>> a = allowable_sagitta(1.0, V, t.Q, t.h_track, t.m_nsm, t.m_track, limits.wheel_force_limit(V, t.Q))
    >>> round(a.force_limited * 1e3, 1), round(a.lift_off * 1e3, 1), a.governed_by
    (17.9, 6.3, 'lift-off')
    >>> q_i = float(loads.semi_static_load(t.Q, 0.1, 1.8, 1.5))
    >>> b = allowable_sagitta(1.0, V, t.Q, t.h_track, t.m_nsm, t.m_track, limits.wheel_force_limit(V, t.Q), q_i)
    >>> round(b.lift_off * 1e3, 2)
    5.28
    """
    _force_choice(force)
    reading = _reading_choice(reading)
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    Q = check("Q", Q, "N", 0.0, low_open=True)
    h, m_nsm, m_track = _track_inputs(h, m_nsm, m_track)
    limit = check("force_limit", _limit_value(force_limit), "N", 0.0)
    semi = check("semi_static_load", semi_static_load, "N")
    zeta = check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True)
    moving = m_nsm + m_track
    period = track.natural_period(h, m_nsm, m_track)
    n = _frequency_ratio(wavelength, speed, period)
    scale = h * m_nsm / moving  # F₀/α = m_NSM ω_n²
    if reading == "unfiltered":
        top, which, unloading = _increments(n, zeta, m_nsm / moving, force)
    else:
        shape = np.broadcast_shapes(np.shape(n), np.shape(zeta), np.shape(moving), np.shape(period))
        parts = [np.empty(shape), np.empty(shape, dtype=object), np.empty(shape)]
        for index in np.ndindex(shape):
            args = [float(np.broadcast_to(v, shape)[index]) for v in (n, zeta, m_nsm / moving, period)]
            for part, value in zip(parts, _increments(*args[:3], force, reading,
                                                      shock_spectrum.LOWPASS_CUTOFF * args[3])):
                part[index] = value.item() if isinstance(value, np.ndarray) else value
        top, which, unloading = parts
    per, unloading = scale * top, scale * unloading
    sagitta, force_limited, lift, governed = _allowable(per, unloading, limit - (Q + semi), Q - semi)
    shape = np.broadcast_shapes(sagitta.shape, governed.shape, np.shape(per))
    out = (np.broadcast_to(v, shape) for v in (sagitta, force_limited, lift))
    return AllowableSagitta(*(as_output(v) for v in out), _as_text(np.broadcast_to(governed, shape)),
                            as_output(np.broadcast_to(per, shape)), force, _as_text(np.broadcast_to(which, shape)),
                            "paper")


class AllowableCurves(NamedTuple):
    """Allowable sagitta against wavelength for several speeds (:func:`allowable_sagitta_curves`).

    Row j is the speed ``speed[j]``; column i the frequency ratio ``frequency_ratio[i]``,
    the same for every speed, at the wavelength λ = n V T_n of that speed. Outside the
    wavelength range the row holds NaN (and "" in ``governed_by``).
    """

    #: The speeds, one row each, shape (S,). [m/s]
    speed: object
    #: The frequency ratios n of the columns, shape (N,). [-]
    frequency_ratio: object
    #: λ = n V T_n, shape (S, N). [m]
    wavelength: object
    #: The allowable sagitta, shape (S, N). [m]
    sagitta: object
    #: α_F, shape (S, N). [m]
    force_limited: object
    #: α_lift, shape (S, N). [m]
    lift_off: object
    #: :data:`GOVERNED_BY` per point, shape (S, N).
    governed_by: object
    #: The force limit of each speed, shape (S,). [N]
    force_limit: object
    #: "contact" or "track".
    force: str
    #: The reading of the force held to the limit ("strictest", "unfiltered", "filtered").
    reading: str = "strictest"


@lru_cache(maxsize=64)
def _grid_increments(k_low, k_high, log_step, zeta, mass_ratio, force, reading="unfiltered", cutoff_period=None):
    """The increments per F₀ on the grid n = exp(k·log_step), k_low ≤ k ≤ k_high (kept: a
    chart asks again for the same track at another line speed)."""
    n = np.exp(np.arange(k_low, k_high + 1) * log_step)
    top, _, unloading = _increments(n, zeta, mass_ratio, force, reading, cutoff_period)
    for values in (n, top, unloading):
        values.setflags(write=False)
    return n, top, unloading


def allowable_sagitta_curves(speed, Q, h, m_nsm, m_track, force_limit, semi_static_load=0.0, damping_ratio=0.0,
                             force="contact", wavelength_range=(1.0, 70.0), speed_range=None, step=0.05, *,
                             reading="strictest"):
    r""":func:`allowable_sagitta` against wavelength for several speeds, from one shock spectrum.

    .. math:: \alpha_{allow}(\lambda_{ij}, V_j), \qquad \lambda_{ij} = n_i\, V_j\, T_n, \qquad
              n_i = (1 + s)^{k_i}

    For one track the dynamic increment depends on (λ, V) through n = λ/(V T_n) alone
    (:mod:`railnb.design`), so the spectrum is computed once on a geometric grid of n
    (ratio 1 + s between neighbours, s = ``step``) and every speed reads its curve off it
    at its own wavelengths. Every point is exact: it equals :func:`allowable_sagitta` at
    (λ_ij, V_j) with the same ``reading``.

    Parameters
    ----------
    speed : array_like
        The speeds of the curves, 1-D, > 0. [m/s]
    Q, h, m_nsm, m_track : float
        Static wheel load, h_TRACK, m_NSM and m_TRACK of one track and vehicle. [N], [N/m],
        [kg], [kg]
    force_limit : array_like or limits.LimitValue
        The limit for each speed (broadcast to ``speed``), ≥ 0, e.g.
        ``limits.wheel_force_limit(speed, Q)``. [N]
    semi_static_load, damping_ratio, force
        As in :func:`allowable_sagitta` (scalars). [N], [-], [-]
    wavelength_range : (float, float), optional
        The wavelengths to cover, 0 < shortest < longest. [m]
    speed_range : (float, float), optional
        The speeds the grid of n must serve (default: those of ``speed``). A chart whose
        line speed moves passes its whole range, so that the grid, and the spectrum kept
        for it, stay the same as the speed moves. [m/s]
    step : float, optional
        Ratio minus one between neighbouring n (and wavelengths), in (0, 1]. [-]
    reading : {"strictest", "unfiltered", "filtered"}, optional
        As in :func:`allowable_sagitta`. A chart that must follow a slider cheaply may draw
        the unfiltered one and say so. [-]

    Returns
    -------
    AllowableCurves
        Rows per speed, columns per n; NaN outside ``wavelength_range``, and where
        n > ``railnb.defect.N_MAX`` (long dips at low speed: quasi-static) the grid ends.

    Notes
    -----
    The grid is n_k = (1 + s)^k for whole numbers k, whatever the track: the spectrum
    for a (k range, ζ, m_NSM/M, force, reading) is kept (64 of them), so a chart that moves
    only the line speed, the loads or the limit does not compute it again. Cost: one
    :func:`railnb.shock_spectrum.force_spectrum` of the grid (about 140 values of n for
    1–70 m at 20–300 km/h, s = 0.05), and for a filtered reading one low-passed passage per n.

    Examples
    --------
    The case study at 160 and 300 km/h: one spectrum of 102 frequency ratios, 87 of them
    inside 1–70 m for each speed; the point nearest 10 m at 300 km/h is the exact
    allowable sagitta there:

    >>> c = presets.CASE_STUDY
    >>> V = np.array([160.0, 300.0]) / 3.6
    >>> k = allowable_sagitta_curves(V, c.Q, c.h_track, c.m_nsm, c.m_track, limits.wheel_force_limit(V, c.Q))
    >>> k.sagitta.shape, np.isfinite(k.sagitta).sum(axis=1).tolist()
    ((2, 102), [87, 87])
    >>> i = int(np.nanargmin(np.abs(k.wavelength[1] - 10.0)))
    >>> lam = float(k.wavelength[1, i])
    >>> a = allowable_sagitta(lam, V[1], c.Q, c.h_track, c.m_nsm, c.m_track, limits.wheel_force_limit(V[1], c.Q))
    >>> round(lam, 2), round(float(k.sagitta[1, i]) * 1e3, 2), bool(abs(a.sagitta / k.sagitta[1, i] - 1) < 1e-12)
    (10.2, 26.51, True)
    """
    _force_choice(force)
    reading = _reading_choice(reading)
    speed = np.atleast_1d(check("speed", speed, "m/s", 0.0, low_open=True))
    if speed.ndim != 1:
        raise ValueError(f"speed [m/s] must be 1-D (one curve per speed); got shape {speed.shape}")
    Q = float(check("Q", Q, "N", 0.0, low_open=True))
    h, m_nsm, m_track = (float(v) for v in _track_inputs(h, m_nsm, m_track))
    limit = np.broadcast_to(check("force_limit", _limit_value(force_limit), "N", 0.0), speed.shape)
    semi = float(check("semi_static_load", semi_static_load, "N"))
    zeta = float(check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True))
    step = float(check("step", step, "-", 0.0, 1.0, low_open=True))
    try:
        shortest, longest = (float(v) for v in wavelength_range)
    except (TypeError, ValueError):
        raise ValueError(f"wavelength_range [m] must be a pair (shortest, longest); got {wavelength_range!r}") from None
    if not 0.0 < shortest < longest < np.inf:
        raise ValueError(f"wavelength_range [m] must satisfy 0 < shortest < longest < inf; got {wavelength_range!r}")
    slow, fast = (float(speed.min()), float(speed.max())) if speed_range is None else (
        float(v) for v in speed_range)
    if not (0.0 < slow <= speed.min() and speed.max() <= fast):
        raise ValueError(f"speed_range [m/s] must hold every speed, 0 < low <= {speed.min():g} and high >= "
                         f"{speed.max():g}; got {speed_range!r}")
    moving = m_nsm + m_track
    period = float(track.natural_period(h, m_nsm, m_track))
    log_step = float(np.log1p(step))
    k_low = int(np.floor(np.log(shortest / (fast * period)) / log_step))
    k_high = int(np.ceil(np.log(longest / (slow * period)) / log_step))
    k_high = min(k_high, int(np.floor(np.log(defect.N_MAX) / log_step)))
    cutoff = None if reading == "unfiltered" else shock_spectrum.LOWPASS_CUTOFF * period
    n, top, unloading = _grid_increments(k_low, k_high, log_step, zeta, m_nsm / moving, force, reading, cutoff)
    scale = h * m_nsm / moving
    per = scale * top[None, :]
    sagitta, force_limited, lift, governed = _allowable(per, scale * unloading[None, :], limit[:, None] - (Q + semi),
                                                        Q - semi)
    wavelength = n[None, :] * speed[:, None] * period
    tolerance = 1e-12 * longest
    outside = (wavelength < shortest - tolerance) | (wavelength > longest + tolerance)
    parts = [np.where(outside, np.nan, np.broadcast_to(v, outside.shape)) for v in (sagitta, force_limited, lift)]
    governed = np.where(outside, "", np.broadcast_to(governed, outside.shape))
    return AllowableCurves(speed, n.copy(), wavelength, *parts, governed, np.array(limit, dtype=float), force,
                           reading)


# -- the beam model's verdict --------------------------------------------------------------------

_BEAM_RUNS = 4  # tries of a run, its run-out doubled each time the wheel has not landed by its end
_SAGITTA_SEARCH = 0.5  # [m] the deepest dip the beam model is asked about (railnb.interaction.cosine_dip's bound)
_BEAM_TEXT = ("the beam model: a rail on discrete sleepers with Hertz contact (railnb.interaction.run on the "
              "case's track, railnb.interaction.DiscreteTrack.from_case, and wheel)")


@lru_cache(maxsize=16)
def _beam_track(case):
    """The case's discrete track, kept: its Bloch modes are solved once per case."""
    return interaction.DiscreteTrack.from_case(case)


class _BeamPassage(NamedTuple):
    """One run of the beam model over the dip, as a verdict reads it."""

    #: The largest contact force of the whole run, landings included. [N]
    peak: float
    #: The same low-passed at 20 Hz (railnb's reading of EN 14363's filter). [N]
    peak_filtered: float
    #: The smallest contact force (0 where the wheel flies). [N]
    smallest: float
    #: The wheel left the rail somewhere on the run.
    lost: bool
    #: How far the wheel flew, in all. [m]
    flight: float


@lru_cache(maxsize=1024)
def _beam_passage(case, load, m_nsm, speed, wavelength, sagitta):
    """The beam model's run at one setting (kept: a root-find and a speed scan ask again)."""
    track_ = _beam_track(case)
    wheel = interaction.Wheel(m_nsm, load)
    profile = interaction.cosine_dip(wavelength, sagitta) if sagitta > 0 else interaction.flat(wavelength)
    after = max(3.0, 0.1 * speed)  # the low-pass needs the force of ~0.1 s after the dip
    for attempt in range(_BEAM_RUNS):
        try:
            run = interaction.run(track_, wheel, speed, profile, after=after)
            break
        except interaction.RunTooShort:  # in the air, or landing, at the end: run on past it
            if attempt == _BEAM_RUNS - 1:
                raise
            after *= 2.0
    force = run.contact_force
    smooth = _bandpass.lowpass(force, run.time_step, shock_spectrum.LOWPASS_CUTOFF, shock_spectrum.LOWPASS_ORDER)
    flight = float(run.lost_contact.sum() * run.speed * run.time_step)
    return _BeamPassage(float(force.max()), float(smooth.max()), float(force.min()), bool(run.lost_contact.any()),
                        flight)


def _beam_force(passage, reading):
    """(the force by ``reading``, which reading it is)."""
    if reading == "unfiltered" or (reading == "strictest" and passage.peak >= passage.peak_filtered):
        return passage.peak, "unfiltered"
    return passage.peak_filtered, "filtered"


def _beam_allowable(case, outer, inner, m_nsm, speed, wavelength, limit, reading, hints):
    """The beam model's allowable sagitta: α_F, where the outer wheel's force by ``reading``
    reaches ``limit`` (a root-find on the beam model), and α_lift, the shallowest dip at which
    the inner wheel leaves the rail (bisection), starting from the paper's ``hints``."""
    def force(alpha):
        return _beam_force(_beam_passage(case, outer, m_nsm, speed, wavelength, alpha), reading)[0] - limit

    if force(0.0) >= 0.0:
        force_limited = 0.0
    else:
        low, high = 0.0, float(min(max(hints[0], 1e-5), _SAGITTA_SEARCH))
        while force(high) < 0.0:
            if high >= _SAGITTA_SEARCH:
                high = math.inf
                break
            low, high = high, min(1.6 * high, _SAGITTA_SEARCH)
        force_limited = high if math.isinf(high) else optimize.brentq(force, low, high, xtol=1e-7, rtol=1e-4)

    def lost(alpha):
        return _beam_passage(case, inner, m_nsm, speed, wavelength, alpha).lost

    low, high = 0.0, float(min(max(hints[1], 1e-5), _SAGITTA_SEARCH))
    while not lost(high):
        if high >= _SAGITTA_SEARCH:
            high = math.inf
            break
        low, high = high, min(1.6 * high, _SAGITTA_SEARCH)
    if math.isfinite(high):
        while high - low > max(1e-7, 1e-3 * high):
            middle = 0.5 * (low + high)
            low, high = (low, middle) if lost(middle) else (middle, high)
    lift = high
    governed = GOVERNED_BY[2] if force_limited == 0.0 else GOVERNED_BY[1] if lift < force_limited else GOVERNED_BY[0]
    return AllowableSagitta(min(force_limited, lift), force_limited, lift, governed, float("nan"), "contact",
                            reading if reading != "strictest" else "strictest", "beam")


# -- one defect, every criterion ----------------------------------------------------------------

_LIFT_SOURCE = ("railnb's model: the inner wheel keeps contact while Q − Q_I + P > 0 (the paper's model: "
                "railnb.defect.contact_force, railnb.design.contact_loss_sagitta; the beam model: its contact "
                "force, 0 in the air)")
_SPEED_MAX_KMH = 300.0
_CURVE_KEYS = ("cant_deficiency", "h_cg", "gauge")
_CURVE_NAMES = {"cant_deficiency": "cant deficiency", "h_cg": "height of the centre of gravity",
                "gauge": "distance of the contact points"}

#: The names of the criteria of :func:`assess` that do not come from a geometry table, in order.
WHEEL_FORCE = "EN 14363 wheel–rail contact force"
LIFT_OFF = "lift-off: the wheel stays on the rail"
ALLOWABLE = "allowable sagitta (EN 14363 contact force, lift-off)"
CLASS_SPEED = "FRA class maximum speed"


class Input(NamedTuple):
    """One input of an :class:`Assessment`, as a calculation note lists it."""

    #: What it is ("wavelength", "static wheel load", ...).
    name: str
    #: Its symbol in ``railnb/data/glossary.md`` ("λ", "Q", ...).
    symbol: str
    #: Its value, SI (or a name, for a choice). [unit]
    value: object
    #: Unit of ``value`` ("" for a name).
    unit: str
    #: Where it comes from: "given", a preset's "status: source", or "derived: formula".
    source: str


@dataclass(frozen=True)
class Assessment:
    """The verdict on one defect at one line speed: every criterion, the allowable sagitta, the inputs.

    Attributes
    ----------
    criteria : tuple of limits.Criterion
        In order: the EN 14363 contact force (outer wheel), lift-off (inner wheel), the
        allowable sagitta, EN 13848-5 D1, FRA (the rows of the class that apply, and the class's
        maximum speed, if a class was given), Bane NOR (at an insulated joint). Each has value,
        limit, margin (limit − value, in the limit's quantity), verdict, status, source, level,
        railnb's reading, the wheel, the model and the sagitta at which it would fail.
    allowable : AllowableSagitta
        The allowable sagitta of the contact force at this wavelength and speed.
    inputs : tuple of Input
        Everything the verdict used, with its source.
    notes : tuple of str
        What the numbers do not say by themselves (model, reading, lift-off, criteria not
        checked, D2, what "acceptable" means).
    model : str
        The model that gave the forces: "paper" or "beam".
    """

    criteria: tuple
    allowable: AllowableSagitta
    inputs: tuple
    notes: tuple = ()
    model: str = "paper"
    request: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def acceptable(self) -> bool:
        """True if the defect passes every criterion: below each rule's own level
        (:data:`railnb.limits.LEVELS`), not "needs no maintenance"."""
        return all(bool(c.passes) for c in self.criteria)

    @property
    def failing(self) -> tuple:
        """The names of the criteria the defect fails."""
        return tuple(c.name for c in self.criteria if not c.passes)

    def criterion(self, name) -> limits.Criterion:
        """The criterion whose name starts with ``name`` (e.g. ``LIFT_OFF``, "EN 13848-5")."""
        for c in self.criteria:
            if c.name.startswith(name):
                return c
        raise ValueError(f"name must start one of the criteria's names {[c.name for c in self.criteria]}; "
                         f"got {name!r}")

    def value(self, name):
        """The value of the input called ``name`` (:attr:`Input.name`), SI."""
        for item in self.inputs:
            if item.name == name:
                return item.value
        raise ValueError(f"name must be one of {[i.name for i in self.inputs]}; got {name!r}")

    @property
    def model_text(self) -> str:
        """Which model gave the forces, and why, in words."""
        return next(i.source for i in self.inputs if i.name == "model of the forces")

    @property
    def governing(self) -> limits.Criterion:
        """The criterion with the least headroom on the sagitta axis: the one that sets the
        deepest acceptable dip of this wavelength at this speed (the engineer's margin)."""
        on_axis = [c for c in self.criteria if np.isfinite(c.allowable_sagitta)]
        return min(on_axis, key=lambda c: c.allowable_sagitta)

    @property
    def utilisation(self) -> float:
        """The sagitta over the deepest acceptable one, the largest over every criterion on the
        sagitta axis (> 1: fails). [-]"""
        allowed = self.governing.allowable_sagitta
        alpha = self.value("sagitta")
        return float(alpha / allowed) if allowed > 0 else math.inf


    @cached_property
    def allowable_speed(self):
        """The speed up to which the dip is acceptable (:func:`allowable_speed`, the same
        inputs), computed when first asked: the speed restriction it calls for."""
        if not self.request:
            raise ValueError("allowable_speed needs the inputs of railnb.assessment.assess: this Assessment was "
                             "made by hand; call railnb.assessment.allowable_speed with the dip and the case")
        return allowable_speed(**self.request)

    def table(self) -> list:
        """One dict per criterion, for a table: the numbers (SI), the verdict, the status's label,
        the level, railnb's reading, the wheel, the model, the criterion's allowable sagitta."""
        return [
            {"criterion": c.name, "quantity": c.quantity, "value": c.value, "limit": c.limit, "margin": c.margin,
             "unit": c.unit, "verdict": "pass" if c.passes else "fail", "status": c.status,
             "label": limits.status_label(c.status), "source": c.source, "applies_to": c.applies_to,
             "level": c.level, "reading": c.reading, "wheel": c.wheel, "model": c.model,
             "allowable_sagitta": c.allowable_sagitta}
            for c in self.criteria
        ]


def _vehicle(case, vehicle):
    """(name, Q, m_NSM, source of Q, source of m_NSM) of the vehicle to assess."""
    if vehicle is None:
        if isinstance(case, presets.Case):
            name = dict(case.choices).get("vehicle", "the case's vehicle")
            return name, case.Q, case.m_nsm, case.sources.get("Q", ""), case.sources.get("m_nsm", "")
        return ("the paper's case study (Section 5)", case.Q, case.m_nsm, presets.SOURCES["Q"],
                presets.SOURCES["m_nsm"])
    if isinstance(vehicle, presets.Vehicle):
        v = vehicle
    elif isinstance(vehicle, str) and vehicle in presets.VEHICLES:
        v = presets.VEHICLES[vehicle]
    else:
        accepted = ", ".join(repr(n) for n in presets.preset_names()["vehicle"])
        raise ValueError(f"vehicle must be None (the case's own), a railnb.presets.Vehicle or one of {accepted}; "
                         f"got {vehicle!r}")
    return v.name, v.Q.value, v.m_nsm.value, v.Q.describe(), v.m_nsm.describe()


class WheelLoads(NamedTuple):
    """The vehicle a verdict judges, and its wheels' static loads in a curve (:func:`wheel_loads`)."""

    #: The vehicle's name.
    vehicle: str
    #: Static wheel load Q. [N]
    Q: float
    #: Unsprung mass per wheel m_NSM. [kg]
    m_nsm: float
    #: The semi-static load Q_I of the curve (0 on straight track). [N]
    semi_static: float

    @property
    def outer(self) -> float:
        """The outer wheel's static load, Q + Q_I. [N]"""
        return self.Q + self.semi_static

    @property
    def inner(self) -> float:
        """The inner wheel's static load, Q − Q_I. [N]"""
        return self.Q - self.semi_static


def wheel_loads(case=presets.CASE_STUDY, vehicle=None, curve=None) -> WheelLoads:
    """The vehicle of a verdict (the case's own, or ``vehicle``) and its wheels' loads in ``curve``.

    Examples
    --------
    >>> w = wheel_loads(presets.build_case(vehicle="tram"), curve={"cant_deficiency": 0.1, "h_cg": 1.8, "gauge": 1.5})
    >>> round(w.outer / 1e3, 2), round(w.inner / 1e3, 2)
    (40.6, 29.4)
    """
    name, Q, m_nsm, _, _ = _vehicle(case, vehicle)
    return WheelLoads(name, Q, m_nsm, _semi_static(Q, curve)[0])


def _case_sources(case):
    return case.sources if isinstance(case, presets.Case) else presets.SOURCES


def _semi_static(Q, curve):
    if curve is None:
        return 0.0, {}
    if not hasattr(curve, "keys") or set(curve.keys()) != set(_CURVE_KEYS):
        raise ValueError(f"curve must be None (straight track) or a mapping with exactly the keys {_CURVE_KEYS} "
                         f"[m], like railnb.design.ILLUSTRATIVE_CURVE; got {curve!r}")
    values = {key: float(check(key, curve[key], "m", 0.0, low_open=key != "cant_deficiency")) for key in _CURVE_KEYS}
    semi = float(loads.semi_static_load(Q, values["cant_deficiency"], values["h_cg"], values["gauge"]))
    if semi >= Q:
        raise ValueError(
            f"curve: the semi-static load Q_I = {semi:.6g} N reaches the static wheel load Q = {Q:.6g} N, beyond the "
            "model's domain (Q_I < Q: the inner wheel stays loaded); got cant deficiency "
            f"{values['cant_deficiency']:g} m, h_cg {values['h_cg']:g} m, gauge {values['gauge']:g} m"
        )
    return semi, values


@lru_cache(maxsize=256)
def _point_spectrum(n, zeta, mass_ratio):
    """max and min of P/F₀ and max of F/F₀ over the passage at one (n, ζ, m_NSM/M), kept: a
    dashboard assesses the same point again when only the sagitta or a limit moves."""
    contact = shock_spectrum.force_spectrum(n, zeta, mass_ratio)
    into_track = shock_spectrum.force_spectrum(n, zeta, mass_ratio, "track")
    return float(contact.overall_max), float(contact.overall_min), float(into_track.overall_max)


def _model_choice(model):
    if not isinstance(model, str) or model not in MODELS:
        raise ValueError(f"model must be one of {MODELS} ('auto': the paper's model where n >= {PAPER_MODEL_FROM_N:g}, "
                         f"the beam model on discrete sleepers elsewhere); got {model!r}")
    return model


def _which_model(n, model):
    """("paper" or "beam", why, in words) for a dip at frequency ratio ``n``."""
    border = model_comparison.paper_model_border()
    holds = n >= PAPER_MODEL_FROM_N
    where = (f"notebook 09's map: within ±{100 * border.tolerance:.0f} % of the beam model for n above "
             f"{border.frequency_ratio:.2f} on the case-study track and wheel, down to {border.lowest_ratio:.2f} of "
             f"it below; railnb takes n ≥ {PAPER_MODEL_FROM_N:g}, a margin for other tracks and wheels")
    if model == "paper":
        return "paper", ("the paper's model, as asked" + ("" if holds else
                         f" — it does not hold here: n = {n:.3g} < {PAPER_MODEL_FROM_N:g} ({where}); its force is "
                         "likely too low, the beam model's is the verdict to trust (model='auto')"))
    if model == "beam":
        return "beam", f"{_BEAM_TEXT}, as asked (n = {n:.3g})"
    if holds:
        return "paper", f"the paper's model: n = {n:.3g} ≥ {PAPER_MODEL_FROM_N:g}, where it holds ({where})"
    return "beam", f"{_BEAM_TEXT}: n = {n:.3g} < {PAPER_MODEL_FROM_N:g}, where the paper's model does not hold ({where})"


def _force_text(which, unfiltered, filtered, reading):
    """How the compared force was read, in words, with both readings' values [N]."""
    other = (f"low-passed {filtered / 1e3:.4g} kN" if which == "unfiltered" else f"unfiltered {unfiltered / 1e3:.4g} kN")
    if reading == "strictest":
        chosen = "the unfiltered peak of the single event" if which == "unfiltered" else f"the force {_FILTER_TEXT}"
        return f"{chosen}: the stricter of the two readings here ({other})"
    return (f"the unfiltered peak of the single event, as asked ({other})" if which == "unfiltered"
            else f"the force {_FILTER_TEXT}, as asked ({other})")


def class_speed_criterion(track_class, traffic="passenger"):
    """(the criterion's name, the speed limit) of an FRA class's maximum speed (49 CFR 213.9, 213.307).

    >>> name, limit = class_speed_criterion(6)
    >>> name, round(limit.value * 3.6, 1)
    ('FRA class maximum speed: 49 CFR 213.307, class 6, trains', 177.0)
    """
    track_class = limits.check_track_class(track_class)
    class_speed = limits.fra_class_speed(track_class, limits.check_traffic(traffic))
    traffic_text = "trains" if track_class >= 6 else f"{traffic} trains"
    return f"{CLASS_SPEED}: {class_speed.rows[0].rule}, class {track_class}, {traffic_text}", class_speed


def assess(wavelength, sagitta, speed, case=presets.CASE_STUDY, vehicle=None, *, track_class=None,
           traffic="passenger", rails=None, insulated_joint=False, curve=None, damping_ratio=0.0,
           convention="strictest", model="auto", force_reading="strictest"):
    r"""Is this defect acceptable? Every criterion for one dip at one line speed, with margins and sources.

    .. math:: Q + Q_I + P_{max} \le Q_{max,lim}, \qquad Q - Q_I + P_{min} > 0, \qquad
              \alpha \le \alpha_{allow}, \qquad D1(\lambda, \alpha) \le D1_{IAL}(V), \qquad
              m_{FRA}(\lambda, \alpha) \le m_{lim}, \qquad V \le V_{class}

    with P the wheel–rail contact force increment over the whole passage — the paper's model
    where it holds, the beam model on discrete sleepers where it does not (module docstring,
    ``model``) — on the outer wheel for the force limit and on the inner wheel for lift-off,
    Q_max,lim of :func:`railnb.limits.wheel_force_limit`, α_allow the allowable sagitta, and
    the geometry limits of EN 13848-5, 49 CFR 213 (FRA) and Bane NOR
    (:func:`railnb.limits.geometry_checks`).

    Parameters
    ----------
    wavelength : float
        Wavelength λ of the dip, 0 < λ ≤ 500 m. [m]
    sagitta : float
        Sagitta (depth) α, ≥ 0: a dip. [m]
    speed : float
        Line speed, 0 < V ≤ 300 km/h (the end of EN 13848-5's and Bane NOR's tables). [m/s]
    case : CaseStudy, optional
        The track (and, unless ``vehicle`` is given, the vehicle): ``railnb.presets.CASE_STUDY``
        (default) or a :func:`railnb.presets.build_case` result.
    vehicle : str or Vehicle, optional
        A vehicle of ``railnb.presets.VEHICLES`` (its m_NSM and Q replace the case's); None
        (default) keeps the case's own.
    track_class : int, optional
        FRA track class 1–9 to check as well (its geometry limits and its maximum speed);
        None (default) does not check FRA.
    traffic : {"passenger", "freight"}, optional
        Whose FRA class speed applies (49 CFR 213.9). [-]
    rails : {"both", "one"}, optional
        The dip in both rails (the paper's) or in one rail, which FRA also limits as a
        crosslevel error; default "one" at an insulated joint, "both" elsewhere. [-]
    insulated_joint : bool, optional
        The dip is at an insulated rail joint: Bane NOR's joint-dip tolerance applies.
    curve : mapping, optional
        ``{"cant_deficiency": I, "h_cg": h_CG, "gauge": e}`` [m] of a curve (e.g.
        ``railnb.design.ILLUSTRATIVE_CURVE``): Q_I on the outer wheel and off the inner one,
        and FRA's curve rows (its tables (b) above 5 in); None (default): straight track.
    damping_ratio : float, optional
        ζ of the track under the wheel in the paper's model, in [0, 1). The beam model's
        track has its own damping (its pads' and ballast's). [-]
    convention : {"strictest", "railnb"} or railnb._bandpass.Reading, optional
        Which reading of EN 13848-1's D1 filter (:func:`railnb.limits.d1_mean_to_peak`);
        default the strictest plausible one. [-]
    model : {"auto", "paper", "beam"}, optional
        The model of the forces (module docstring); default "auto". [-]
    force_reading : {"strictest", "unfiltered", "filtered"}, optional
        Which reading of EN 14363's force (:func:`allowable_sagitta`); default the stricter of
        the unfiltered peak and the 20 Hz low-passed one. [-]

    Returns
    -------
    Assessment
        ``criteria`` (each value, limit, margin, verdict, status, source, level, reading,
        wheel, model, own allowable sagitta), ``allowable``, ``inputs`` (with sources),
        ``notes``, ``model``; ``acceptable`` is True if every criterion passes;
        ``allowable_speed`` computes :func:`allowable_speed` when first asked.

    Raises
    ------
    ValueError
        Naming what was received and what is accepted: an unknown vehicle, FRA class, model,
        reading or traffic, a case that is not one of railnb's, a speed outside 0–300 km/h, a
        wavelength outside 0–500 m, a negative sagitta (a bump, not a dip), a curve whose Q_I
        reaches Q, a dip so long or a speed so low that n = λ/(V T_n) exceeds
        ``railnb.defect.N_MAX``, and settings the beam model cannot resolve (it says why).

    Notes
    -----
    Lift-off is the model's own bound (status "model"): beyond it the paper's linear model is
    no prediction, and the beam model's wheel flies (its landing force is in the force
    criterion). The geometry criteria do not depend on the vehicle; the wheel-force ones do.
    Every value that is not verified carries its label (:func:`railnb.limits.status_label`) in
    :meth:`Assessment.table`.

    Examples
    --------
    A 10 m, 10 mm dip at 300 km/h on the case study, on FRA class 9 track (the 31-ft chord,
    9.45 m, is shorter than the dip and sees a little less than its depth):

    >>> a = assess(10.0, 0.010, 300 / 3.6, track_class=9)
    >>> for c in a.criteria:
    ...     print(f"{c.name}: {c.value:.4g} <= {c.limit:.4g} {c.unit}, {'pass' if c.passes else 'fail'}, {c.status}")
    EN 14363 wheel–rail contact force: 1.354e+05 <= 1.7e+05 N, pass, unsourced
    lift-off: the wheel stays on the rail: 2.388e+04 <= 1.125e+05 N, pass, model
    allowable sagitta (EN 14363 contact force, lift-off): 0.01 <= 0.02511 m, pass, unsourced
    EN 13848-5 D1 immediate action limit: 0.006603 <= 0.016 m, pass, unsourced
    49 CFR 213.331 class 9, 31 ft chord: 0.009925 <= 0.0127 m, pass, verified
    49 CFR 213.331 class 9, 62 ft chord: 0.01 <= 0.01905 m, pass, verified
    49 CFR 213.331 class 9, 124 ft chord: 0.01 <= 0.0254 m, pass, verified
    FRA class maximum speed: 49 CFR 213.307, class 9, trains: 83.33 <= 98.35 m/s, pass, verified
    >>> a.acceptable, a.model, a.governing.name
    (True, 'paper', '49 CFR 213.331 class 9, 31 ft chord')

    The dashboard's trainset at 300 km/h over a 1 m dip (n = 0.57): the paper's model passes
    0.90 mm, the beam model it is replaced by there does not (196 kN against 170 kN):

    >>> t = presets.build_case()
    >>> assess(1.0, 0.9e-3, 300 / 3.6, t, model="paper").acceptable, assess(1.0, 0.9e-3, 300 / 3.6, t).acceptable
    (True, False)
    """
    if not isinstance(case, presets.CaseStudy):
        raise ValueError("case must be railnb.presets.CASE_STUDY or a railnb.presets.build_case(...) result; "
                         f"got {type(case).__name__} {case!r:.80}")
    lam = float(check("wavelength", wavelength, "m", 0.0, limits.LONGEST_WAVELENGTH, low_open=True))
    alpha = float(check("sagitta", sagitta, "m", 0.0,
                        hint="The defect is a dip (downwards, α ≥ 0); a bump is beyond the model."))
    V = float(check("speed", speed, "m/s", 0.0, _SPEED_MAX_KMH * _KMH * (1 + 1e-12), low_open=True,
                    hint="assess compares the defect with EN 13848-5 and Bane NOR, whose tables end at 300 km/h, "
                         "and the dynamics need V > 0."))
    zeta = float(check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True))
    if track_class is not None:
        track_class = limits.check_track_class(track_class)
    traffic = limits.check_traffic(traffic)
    default_rails = "one" if insulated_joint else "both"
    rails = limits.check_rails(default_rails if rails is None else rails)
    model = _model_choice(model)
    reading = _reading_choice(force_reading)
    request = dict(wavelength=lam, sagitta=alpha, case=case, vehicle=vehicle, track_class=track_class,
                   traffic=traffic, rails=rails, insulated_joint=insulated_joint, curve=curve, damping_ratio=zeta,
                   convention=convention, model=model, force_reading=reading)
    vehicle_name, Q, m_nsm, q_source, m_source = _vehicle(case, vehicle)
    semi, curve_values = _semi_static(Q, curve)
    outer, inner = Q + semi, Q - semi
    h, m_track = case.h_track, case.m_track
    moving = m_nsm + m_track
    period = float(track.natural_period(h, m_nsm, m_track))
    n = float(_frequency_ratio(lam, V, period))
    used, why = _which_model(n, model)
    wheel_limit = limits.wheel_force_limit(V, Q)
    outer_wheel, inner_wheel = (("outer wheel (Q + Q_I)", "inner wheel (Q − Q_I)") if semi > 0 else
                                ("either wheel (straight track: Q_I = 0)",) * 2)
    scale = h * m_nsm / moving  # F₀/α = m_NSM ω_n² of the paper's model
    top, low, track_top = _point_spectrum(n, zeta, m_nsm / moving)
    paper = _allowable(np.asarray(scale * top), np.asarray(-scale * low), wheel_limit.value - outer, inner)
    if used == "paper":
        top_f = shock_spectrum.lowpassed_force_extremes(n, zeta, m_nsm / moving,
                                                        shock_spectrum.LOWPASS_CUTOFF * period)[0]
        unfiltered, filtered = outer + alpha * scale * top, outer + alpha * scale * float(top_f)
        if reading == "unfiltered" or (reading == "strictest" and top >= top_f):
            force_value, which, per = unfiltered, "unfiltered", scale * top
        else:
            force_value, which, per = filtered, "filtered", scale * float(top_f)
        parts = _allowable(np.asarray(per), np.asarray(-scale * low), wheel_limit.value - outer, inner)
        allowed = AllowableSagitta(*(float(v) for v in parts[:3]), parts[3].item(), float(per), "contact", which,
                                   "paper")
        fall, lost, flight = -alpha * scale * low, alpha >= allowed.lift_off, 0.0
    else:
        try:
            p_out = _beam_passage(case, outer, m_nsm, V, lam, alpha)
            p_in = p_out if semi == 0 else _beam_passage(case, inner, m_nsm, V, lam, alpha)
            allowed = _beam_allowable(case, outer, inner, m_nsm, V, lam, float(wheel_limit.value), reading,
                                      (float(paper[1]), float(paper[2])))
        except ValueError as exc:
            raise ValueError(f"model: {_BEAM_TEXT} refuses this dip ({exc}); model='paper' gives the paper's model "
                             "where it does not hold") from exc
        unfiltered, filtered = p_out.peak, p_out.peak_filtered
        force_value, which = _beam_force(p_out, reading)
        fall, lost, flight = inner - p_in.smallest, p_in.lost, p_in.flight

    lift_limit = limits.LimitValue(inner, "N", "static and semi-static load of the inner wheel, Q − Q_I", "model",
                                   _LIFT_SOURCE, "the contact force may fall by Q − Q_I at most",
                                   level=limits.LEVELS["model"])
    by_force = allowed.governed_by != GOVERNED_BY[1]
    allowed_limit = limits.LimitValue(
        allowed.sagitta, "m", "allowable sagitta of the dip", wheel_limit.status if by_force else "model",
        f"railnb.assessment, the {used} model, governed by {allowed.governed_by}: "
        + (wheel_limit.source if by_force else _LIFT_SOURCE),
        f"λ = {lam:g} m at V = {V / _KMH:.4g} km/h; governed by {allowed.governed_by}",
        level=wheel_limit.level if by_force else limits.LEVELS["model"])
    force_criterion = limits.compare(
        WHEEL_FORCE, "largest contact force over the passage, Q + Q_I + P_max", force_value, wheel_limit,
        wheel=outer_wheel, model=why, reading=_force_text(which, unfiltered, filtered, reading),
        allowable_sagitta=allowed.force_limited)
    lift_criterion = limits.compare(
        LIFT_OFF, "largest fall of the contact force over the passage, −P_min", fall, lift_limit,
        wheel=inner_wheel, model=why, allowable_sagitta=allowed.lift_off)._replace(passes=not lost)
    criteria = [force_criterion, lift_criterion,
                limits.compare(ALLOWABLE, "sagitta α", alpha, allowed_limit, model=why,
                               allowable_sagitta=allowed.sagitta)]
    geometry = limits.geometry_checks(lam, alpha, V, track_class, rails=rails, insulated_joint=insulated_joint,
                                      curve=curve_values or None, convention=convention)
    criteria += [c for c in geometry if c.name != limits.BANE_NOR_CRITERION]
    if track_class is not None:
        name, class_speed = class_speed_criterion(track_class, traffic)
        criteria.append(limits.compare(name, "line speed", V, class_speed))
    criteria += [c for c in geometry if c.name == limits.BANE_NOR_CRITERION]

    sources = _case_sources(case)
    case_name = ("the paper's case study (Section 5)" if not isinstance(case, presets.Case)
                 else "; ".join(f"{kind} {name}" for kind, name in case.choices))
    inputs = [
        Input("wavelength", "λ", lam, "m", "given"),
        Input("sagitta", "α", alpha, "m", "given"),
        Input("line speed", "V", V, "m/s", "given"),
        Input("track", "", case_name, "", "railnb.presets"),
        Input("vehicle", "", vehicle_name, "", "railnb.presets"),
        Input("static wheel load", "Q", Q, "N", q_source),
        Input("unsprung mass per wheel", "m_NSM", m_nsm, "kg", m_source),
        Input("dynamic stiffness of the track", "h_TRACK", h, "N/m", sources.get("h_track", "")),
        Input("participating track mass", "m_TRACK", m_track, "kg", sources.get("m_track", "")),
        Input("damping ratio", "ζ", zeta, "-", "given (the paper's model; the beam model's track has its own)"),
        *[Input(_CURVE_NAMES[key], symbol, curve_values[key], "m", "given")
          for key, symbol in zip(_CURVE_KEYS, ("I", "h_CG", "e")) if curve_values],
        Input("semi-static load", "Q_I", semi, "N",
              "derived: Q_I = (2 I h_CG / e²) Q (railnb.loads.semi_static_load), on the outer wheel, off the inner"
              if curve_values else "straight track: 0"),
        Input("natural period", "T_n", period, "s", "derived: T_n = 2π √((m_NSM + m_TRACK)/h_TRACK)"),
        Input("frequency ratio", "n", n, "-", "derived: n = λ/(V T_n)"),
        Input("model of the forces", "", used, "", why),
        Input("reading of EN 14363's force", "", reading, "",
              "given: " + _force_text(which, unfiltered, filtered, reading)),
        Input("dip in", "", f"{rails} rail{'s' if rails == 'both' else ''}", "",
              "given" if request["rails"] != default_rails or not insulated_joint else "default at an insulated joint"),
        Input("force per sagitta", "F₀/α", scale, "N/m", "derived: F₀/α = m_NSM ω_n² = h_TRACK m_NSM/M"),
        Input("largest contact force", "Q + Q_I + P_max", force_value, "N",
              f"derived: the {used} model, {outer_wheel}, {which}"),
    ]
    if used == "paper":
        inputs += [
            Input("largest contact force increment", "P_max", alpha * scale * top, "N",
                  "derived: α (F₀/α) max P/F₀ over the whole passage (railnb.shock_spectrum.force_spectrum), "
                  "unfiltered"),
            Input("smallest contact force increment", "P_min", alpha * scale * low, "N", "derived: α (F₀/α) min P/F₀"),
            Input("largest increment of the force into the track", "F_max", alpha * scale * track_top, "N",
                  "derived: α (F₀/α) max F/F₀ (force='track'); for the load on sleepers and ballast, not a wheel "
                  "limit"),
        ]
    else:
        inputs.append(Input("smallest contact force, inner wheel", "P_min,total", inner - fall, "N",
                            "derived: the beam model's run (0 while the wheel is in the air)"))
    if track_class is not None:
        inputs += [Input("FRA track class", "", track_class, "", "given"), Input("traffic", "", traffic, "", "given")]

    notes = [f"Forces from {why}."]
    if used == "beam":
        notes.append("The beam model's track has its own damping (its pads' and ballast's illustrative loss factors, "
                     "railnb.interaction.DiscreteTrack.from_case); the damping ratio ζ given is the paper's model's.")
    wheel_word = inner_wheel.split(" (")[0]
    if lost:
        notes.append((f"The {wheel_word} lifts off the rail from a sagitta of {allowed.lift_off * 1e3:.3g} mm on (this "
                      f"dip: {alpha * 1e3:.3g} mm): the linear model cannot follow the wheel in the air, so its contact "
                      "force beyond that is no prediction, and the defect fails on lift-off.") if used == "paper" else
                     (f"In the beam model the {wheel_word} leaves the rail ({flight * 1e3:.3g} mm in the air, from a "
                      f"sagitta of {allowed.lift_off * 1e3:.3g} mm on): the defect fails on lift-off; the landing "
                      "force is in the force criterion."))
    notes.append(f"EN 14363 limits the 99.85 % value of the vertical wheel force low-passed at "
                 f"{shock_spectrum.LOWPASS_CUTOFF:g} Hz in a vehicle's test run (UIC 518's test table as reproduced on "
                 "gensys.se: secondary); a model of one dip has no statistics. railnb compares "
                 + _force_text(which, unfiltered, filtered, reading) + ".")
    d2 = float(limits.d2_mean_to_peak(lam, alpha))
    notes.append(f"D2 (25–70 m) mean-to-peak value of this dip: {d2 * 1e3:.3g} mm (railnb's own reading of the filter: "
                 "zero-phase, order 4, −6 dB), for information: railnb's table holds no EN 13848-5 limit for D2 (none "
                 "found in a public source).")
    if track_class is None:
        notes.append("FRA (49 CFR 213.63/213.331, the class speeds of 213.9/213.307) not checked: no track class "
                     "given.")
    elif rails == "both":
        notes.append("FRA's crosslevel rows not checked: the dip is in both rails (rails='both'); a dip in one rail "
                     "is a crosslevel error of its full depth too (rails='one').")
    if not insulated_joint:
        notes.append("Bane NOR's joint-dip tolerance applies at insulated joints: not checked (insulated_joint=False).")
    notes.append("Acceptable means below each rule's own level — FRA's minimum safety standard, EN 13848-5's "
                 "immediate action limit, Bane NOR's maintenance limit, EN 14363's vehicle-acceptance limit as a "
                 "yardstick — not that the dip needs no maintenance.")
    if not isinstance(case, presets.Case):
        notes.append(f"T_n = {period * 1e3:.3g} ms from h_TRACK and the masses; the paper's printed 0.0307 s "
                     "is not derivable from its own numbers (railnb.errata) and is not used.")
    return Assessment(tuple(criteria), allowed, tuple(inputs), tuple(notes), used, request)


# -- the speed this dip allows -----------------------------------------------------------------------


class AllowableSpeed(NamedTuple):
    """The speed up to which a dip is acceptable (:func:`allowable_speed`)."""

    #: The highest speed V such that every criterion passes at every speed up to V; 0 where
    #: none passes even at the lowest speed searched. [m/s]
    speed: float
    #: The criterion that sets it.
    governed_by: str
    #: Each criterion's own speed: up to which it alone passes (inf: over the whole range). [m/s]
    limits: dict
    #: Speed ranges (low, high) above ``speed`` where the dynamics pass again (a resonance
    #: passed), each within the geometry's own speed. [m/s]
    windows: tuple
    #: How finely the dynamics were searched (the paper's model; the beam model's). [m/s]
    resolution: tuple
    #: What the numbers do not say by themselves.
    notes: tuple = ()


_DYNAMICS = "EN 14363 contact force and lift-off (the dynamics)"
_SEARCHED = "the top of the speeds searched"


def _band_speed(rule, value, band=None):
    """The top of the highest speed band of ``rule`` whose limit the value meets, every slower
    band meeting it too (their limits only grow as the speed falls); 0 if the slowest fails. [m/s]"""
    rows = sorted((r for r in limits.LIMITS if r.rule == rule and r.speed_band is not None
                   and (band is None or r.band == band)), key=lambda r: r.speed_band[1])
    speed = 0.0
    for row in rows:
        if value > row.value * (1 + 1e-12):
            break
        speed = row.speed_band[1]
    return speed


#: A bound on how far the 20 Hz low-passed peak of the paper's model can exceed the unfiltered
#: one: at most 7.7 % found (n ≈ 5, ζ = 0.2), 1.25 kept (tested over n, ζ, m_NSM/M and f_c T_n).
#: A speed scan computes the low-passed force only where the unfiltered one times this could
#: reach the limit; everywhere else it cannot. [-]
LOWPASS_OVERSHOOT = 1.25


_TABLE_STEP = 0.005  # the spectrum table's ratio between neighbouring n, minus one
_TABLE_N = (0.02, defect.N_MAX)
#: The band around a limit within which a speed scan evaluates the spectrum exactly instead of
#: reading the table: the table's interpolation is within 1 % (tested), half of it. [-]
_TABLE_BAND = 0.02


@lru_cache(maxsize=32)
def _spectrum_table(zeta, ratio):
    """log n, log max P/F₀ and log |min P/F₀| of the contact force on a fine geometric grid of
    n (kept per track: a speed scan, and a screening of many dips, read it)."""
    log_n = np.arange(np.log(_TABLE_N[0]), np.log(_TABLE_N[1]) + 1e-12, np.log1p(_TABLE_STEP))
    spectrum = shock_spectrum.force_spectrum(np.exp(log_n), zeta, ratio)
    table = (log_n, np.log(spectrum.overall_max), np.log(-spectrum.overall_min))
    for values in table:
        values.setflags(write=False)
    return table


def _from_table(n, zeta, ratio):
    """max P/F₀ and min P/F₀ at ``n`` interpolated in the table (log–log): within 1 % (tested)."""
    log_n, log_top, log_low = _spectrum_table(zeta, ratio)
    x = np.log(n)
    return np.exp(np.interp(x, log_n, log_top)), -np.exp(np.interp(x, log_n, log_low))


def _dynamics(lam, alpha, speeds, case, m_nsm, outer, inner, Q, zeta, model, reading, period, scale, ratio):
    """Whether the force (outer wheel) and lift-off (inner wheel) pass at each speed of
    ``speeds`` [m/s]: the paper's model where it holds — read off the spectrum table, and
    evaluated exactly wherever the table's value lies within :data:`_TABLE_BAND` of a limit —
    and the beam model run elsewhere."""
    speeds = np.asarray(speeds, dtype=float)
    n = lam / (speeds * period)
    limit = np.asarray(limits.wheel_force_limit(speeds, Q).value, dtype=float) * np.ones_like(speeds)
    ok = np.ones(speeds.shape, dtype=bool)
    quasi = n > defect.N_MAX
    ok[quasi] = outer <= limit[quasi]
    beam = np.array([_which_model(x, model)[0] == "beam" for x in n]) & ~quasi
    paper = np.flatnonzero(~beam & ~quasi)
    if paper.size:
        exact = np.ones(paper.size, dtype=bool)
        tabled = n[paper] >= _TABLE_N[0]
        if tabled.any():
            top, low = _from_table(n[paper][tabled], zeta, ratio)
            force, fall, lim = outer + alpha * scale * top, alpha * scale * -low, limit[paper][tabled]
            factor = 1.0 if reading == "unfiltered" else LOWPASS_OVERSHOOT
            sure_pass = (force - outer) * factor + outer <= (1 - _TABLE_BAND) * lim
            sure_pass &= fall <= (1 - _TABLE_BAND) * inner
            sure_fail = fall >= (1 + _TABLE_BAND) * inner
            if reading != "filtered":  # the unfiltered peak alone fails the strictest reading
                sure_fail |= force >= (1 + _TABLE_BAND) * lim
            where = np.flatnonzero(tabled)
            ok[paper[where[sure_pass]]] = True
            ok[paper[where[sure_fail]]] = False
            exact[where[sure_pass | sure_fail]] = False
        index = paper[exact]
        if index.size:
            spectrum = shock_spectrum.force_spectrum(n[index], zeta, ratio)
            top, low = np.atleast_1d(spectrum.overall_max), np.atleast_1d(spectrum.overall_min)
            force = outer + alpha * scale * top
            good = (alpha * scale * -low <= inner) & (force <= limit[index])
            if reading != "unfiltered":
                near = outer + alpha * scale * top * LOWPASS_OVERSHOOT > limit[index]
                for i in np.flatnonzero(near):
                    top_f = shock_spectrum.lowpassed_force_extremes(float(n[index][i]), zeta, ratio,
                                                                    shock_spectrum.LOWPASS_CUTOFF * period)[0]
                    filtered = outer + alpha * scale * float(top_f) <= limit[index][i]
                    unfiltered = force[i] <= limit[index][i]
                    both = filtered if reading == "filtered" else (filtered and unfiltered)
                    good[i] = both and alpha * scale * -low[i] <= inner
                if reading == "filtered":
                    far = ~near
                    good[far] = alpha * scale * -low[far] <= inner
            ok[index] = good
    for i in np.flatnonzero(beam):
        p_out = _beam_passage(case, outer, m_nsm, float(speeds[i]), lam, alpha)
        p_in = p_out if outer == inner else _beam_passage(case, inner, m_nsm, float(speeds[i]), lam, alpha)
        ok[i] = _beam_force(p_out, reading)[0] <= limit[i] and not p_in.lost
    return ok, beam


def allowable_speed(wavelength, sagitta, case=presets.CASE_STUDY, vehicle=None, *, track_class=None,
                    traffic="passenger", rails=None, insulated_joint=False, curve=None, damping_ratio=0.0,
                    convention="strictest", model="auto", force_reading="strictest", speed_range=None,
                    resolution=1.0 * _KMH, beam_resolution=5.0 * _KMH):
    r"""The speed up to which a dip is acceptable: the temporary speed restriction it calls for.

    .. math:: V_{allow} = \min\left(V_{dyn},\ V_{D1},\ V_{FRA},\ V_{Bane}\right), \qquad
              V_{dyn} = \sup\{V : \text{force and lift-off pass at every } v \le V\}

    with V_D1 and V_Bane the top of the highest speed band whose limit the dip meets
    (EN 13848-5's D1 immediate action limits; Bane NOR's joint tolerance at an insulated
    joint), V_FRA the maximum speed (49 CFR 213.9, 213.307) of the highest class, up to the
    given one, whose surface limits the dip meets — the segment is reclassified there
    (213.9(b), 213.307(b); :func:`railnb.limits.highest_fra_class`) — and V_dyn from the forces
    of :func:`assess` at each speed (the model that holds there, the force limit of that
    speed's band, the outer wheel's force and the inner wheel's lift-off).

    Parameters
    ----------
    wavelength, sagitta : float
        The dip. [m]
    case, vehicle, track_class, traffic, rails, insulated_joint, curve, damping_ratio, convention, model, force_reading
        As in :func:`assess`.
    speed_range : (float, float), optional
        The speeds searched, 0 < low < high ≤ 300 km/h; default 5 km/h (or where the dip's
        n reaches ``railnb.defect.N_MAX``, below which its crossing is quasi-static) to
        300 km/h. [m/s]
    resolution : float, optional
        The grid of the search where the paper's model holds, > 0 (default 1 km/h); the first
        failure is refined to a tenth of it by bisection. [m/s]
    beam_resolution : float, optional
        The grid where the beam model is run (one run a speed, two in a curve), ≥ ``resolution``
        (default 5 km/h). [m/s]

    Returns
    -------
    AllowableSpeed
        ``speed``, ``governed_by``, each criterion's own speed (``limits``), the ``windows``
        above it where the dynamics pass again, ``resolution``, ``notes``. [m/s]

    Notes
    -----
    Not monotone in speed: the dynamic force rises towards the defect's resonance and may fall
    past it, so the whole range is searched on a grid, never by a bisection from one side; a
    restriction must hold at every speed below it, so a window above the first failure is
    reported, not offered as the allowable speed. The search is no finer than its grid: a
    failing range narrower than the grid can be missed. The low-passed force is computed
    only where it could reach the limit (:data:`LOWPASS_OVERSHOOT`).

    Examples
    --------
    A 5 m dip of 12 mm on the case study: the dynamics allow it up to 247 km/h, D1 up to
    300 km/h (the end of its table); a 40 m dip of 46 mm in one rail of FRA class 4 track
    reclassifies it to class 2: 30 mph.

    >>> s = allowable_speed(5.0, 0.012)
    >>> round(s.speed * 3.6), s.governed_by, round(s.limits["EN 13848-5 D1 immediate action limit"] * 3.6)
    (247, 'EN 14363 contact force and lift-off (the dynamics)', 300)
    >>> round(allowable_speed(40.0, 0.046, track_class=4, rails="one").speed / 0.44704)
    30
    """
    if not isinstance(case, presets.CaseStudy):
        raise ValueError("case must be railnb.presets.CASE_STUDY or a railnb.presets.build_case(...) result; "
                         f"got {type(case).__name__} {case!r:.80}")
    lam = float(check("wavelength", wavelength, "m", 0.0, limits.LONGEST_WAVELENGTH, low_open=True))
    alpha = float(check("sagitta", sagitta, "m", 0.0))
    zeta = float(check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True))
    if track_class is not None:
        track_class = limits.check_track_class(track_class)
    traffic = limits.check_traffic(traffic)
    rails = limits.check_rails(("one" if insulated_joint else "both") if rails is None else rails)
    model = _model_choice(model)
    reading = _reading_choice(force_reading)
    step = float(check("resolution", resolution, "m/s", 0.0, low_open=True))
    beam_step = float(check("beam_resolution", beam_resolution, "m/s", step))
    _, Q, m_nsm, _, _ = _vehicle(case, vehicle)
    semi, curve_values = _semi_static(Q, curve)
    outer, inner = Q + semi, Q - semi
    h, m_track = case.h_track, case.m_track
    moving = m_nsm + m_track
    period = float(track.natural_period(h, m_nsm, m_track))
    top_speed = _SPEED_MAX_KMH * _KMH
    quasi_static = lam / (defect.N_MAX * period)  # below it n > N_MAX: the crossing is quasi-static
    if speed_range is None:
        low, high = max(5.0 * _KMH, quasi_static), top_speed
    else:
        try:
            low, high = (float(v) for v in speed_range)
        except (TypeError, ValueError):
            raise ValueError(f"speed_range [m/s] must be a pair (low, high); got {speed_range!r}") from None
        if not 0.0 < low < high <= top_speed * (1 + 1e-12):
            raise ValueError(f"speed_range [m/s] must satisfy 0 < low < high <= {top_speed:.6g} (300 km/h); got "
                             f"{speed_range!r}")
    notes = []

    # the geometry: each rule's own speed
    own = {}
    d1 = float(limits.d1_mean_to_peak(lam, alpha, convention=convention))
    own[limits.D1_CRITERION] = _band_speed("EN 13848-5", d1, "D1")
    if insulated_joint:
        own[limits.BANE_NOR_CRITERION] = _band_speed("Bane NOR", float(limits.chord_midordinate(lam, alpha, 1.0)))
    curved, cant = limits.curve_cant_deficiency(curve_values or None)
    if track_class is not None:
        met = limits.highest_fra_class(lam, alpha, track_class, rails=rails, curved=curved, cant_deficiency=cant)
        name = f"FRA, 49 CFR 213.9(b): the highest class up to {track_class} whose surface limits the dip meets"
        if met is None:
            own[name] = 0.0
            notes.append("The dip fails even FRA class 1's surface limits: 213.9(b) lets operations go on at class 1 "
                         "speeds for at most 30 days under a designated person's authority — not applied here.")
        else:
            own[name] = float(limits.fra_class_speed(met, traffic).value)
            if met < track_class:
                notes.append(f"FRA: the segment is reclassified from class {track_class} to class {met} "
                             f"(213.9(b)), whose {traffic} speed is {own[name] / _KMH:.0f} km/h.")
    geometry = min(own.values())
    high = min(high, max(geometry, low))

    # the dynamics, on a grid over the whole range up to the geometry's speed
    args = (lam, alpha)
    rest = (case, m_nsm, outer, inner, Q, zeta, model, reading, period, h * m_nsm / moving, m_nsm / moving)
    grid = np.arange(low, high + 0.5 * step, step)
    grid = grid[grid <= high * (1 + 1e-12)]
    beam = np.array([_which_model(lam / (v * period), model)[0] == "beam" for v in grid])
    coarse = np.round((grid - low) / beam_step, 6) % 1 == 0
    grid = grid[~beam | coarse | (np.arange(grid.size) == grid.size - 1)]
    ok, beam = _dynamics(*args, grid, *rest)
    windows = ()
    if ok.all():
        dynamics = math.inf
    elif not ok[0]:
        dynamics = 0.0
    else:
        first = int(np.argmin(ok))
        a, b = float(grid[first - 1]), float(grid[first])
        while b - a > 0.1 * step:
            middle = 0.5 * (a + b)
            a, b = (middle, b) if _dynamics(*args, [middle], *rest)[0][0] else (a, middle)
        dynamics = a
        edges = np.flatnonzero(np.diff(ok[first:].astype(np.int8))) + first + 1
        starts = [i for i in edges if ok[i]]
        windows = tuple((float(grid[i]), float(grid[next((j - 1 for j in edges if j > i), grid.size - 1)]))
                        for i in starts)
        if windows:
            notes.append("Above the allowable speed the dynamics pass again at " + ", ".join(
                f"{a / _KMH:.0f}–{b / _KMH:.0f} km/h" for a, b in windows) + " (a resonance passed): a restriction "
                "must hold at every speed below it, so those are not offered.")
    own[_DYNAMICS] = dynamics
    if speed_range is not None:  # the search's own top: no speed above it was looked at
        own[_SEARCHED] = high
    governed = min(own, key=own.get)
    speed = min(own.values())
    if math.isinf(speed):
        speed = top_speed
        notes.append("Every criterion passes up to 300 km/h, the end of EN 13848-5's and Bane NOR's tables.")
    elif governed == _SEARCHED:
        notes.append(f"Every criterion passes up to {high / _KMH:.0f} km/h, the top of the speeds searched.")
    if beam.any():
        notes.append(f"Where n < {PAPER_MODEL_FROM_N:g} (here above {lam / (PAPER_MODEL_FROM_N * period) / _KMH:.0f} "
                     f"km/h) the forces are the beam model's, run every {beam_step / _KMH:.0f} km/h.")
    return AllowableSpeed(float(speed), governed, own, windows, (step, beam_step), tuple(notes))
