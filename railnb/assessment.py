"""The verdict on one dip: the allowable sagitta of a wheel-force limit, and every criterion at once.

:mod:`railnb.limits` holds the standards' limits and the geometry that turns a cosine dip into
the quantities they are written in; this module adds the dynamics: the wheel–rail contact
force the dip causes over the whole passage, and from it the allowable sagitta of a
force limit, and :func:`assess`, every criterion of one defect together.

The allowable sagitta of a wheel-force limit
--------------------------------------------
Every force of the paper's model is linear in the sagitta: F₀ = α·m_NSM·ω_n² times a
function of n = λ/(V T_n) (:mod:`railnb.defect`). So the largest α for which
Q + Q_I + the largest increment of the wheel–rail contact force over the whole passage
(on the dip and in the ringing after it) stays within a limit is one division
(:func:`allowable_sagitta`), and so is the α at which the contact force reaches −(Q + Q_I)
and the wheel lifts off. The model cannot follow the wheel in the air, so the allowable
sagitta is the smaller of the two, and the result says which one governs.
:func:`allowable_sagitta_curves` draws it against wavelength for several speeds from one
shock spectrum; :func:`assess` puts every criterion of one defect together, each with its
value, limit, margin, verdict, status and source (:class:`Assessment`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy import constants

from . import defect, limits, loads, presets, shock_spectrum, track
from ._validation import as_output, check

__all__ = [
    "AllowableSagitta",
    "AllowableCurves",
    "GOVERNED_BY",
    "allowable_sagitta",
    "allowable_sagitta_curves",
    "WHEEL_FORCE",
    "LIFT_OFF",
    "ALLOWABLE",
    "Input",
    "Assessment",
    "assess",
]

_KMH = constants.kmh  # 1/3.6 m/s


# -- the allowable sagitta of a wheel-force limit ----------------------------------------------

#: What sets the allowable sagitta (:class:`AllowableSagitta`): the force limit; the wheel
#: lifting off the rail before the force reaches it; or the static loads Q + Q_I, which alone
#: reach the limit (or leave the wheel no contact force), so that no dip is allowed.
GOVERNED_BY = ("force limit", "lift-off", "static loads")

_FORCE_HINT = ("force must be 'contact' (the wheel–rail contact force P, for a wheel-force limit) or "
               "'track' (the force into the track h_TRACK·z + Γ·z', for a limit on the track's load)")


class AllowableSagitta(NamedTuple):
    """The largest sagitta a force limit allows, what sets it, and its two candidates."""

    #: The allowable sagitta, min(force_limited, lift_off); 0 where the static loads alone
    #: reach the limit. [m]
    sagitta: object
    #: The sagitta at which Q + Q_I + the largest increment of the force reaches the limit. [m]
    force_limited: object
    #: The sagitta at which the contact force P reaches −(Q + Q_I): the wheel lifts off. [m]
    lift_off: object
    #: One of :data:`GOVERNED_BY` per point (a str for scalar input).
    governed_by: object
    #: The largest increment of the force over the whole passage per unit sagitta,
    #: m_NSM ω_n² · max P/F₀ (or F/F₀). [N/m]
    increment_per_sagitta: object
    #: Which force the limit is on: "contact" or "track".
    force: str


def _force_choice(force):
    if force not in shock_spectrum.FORCES:
        raise ValueError(f"{_FORCE_HINT}; got {force!r}.")
    return force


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


def _increments(n, zeta, mass_ratio, force):
    """(largest increment of ``force``, largest unloading of the contact force), per F₀."""
    spectrum = shock_spectrum.force_spectrum(n, zeta, mass_ratio, force)
    contact = spectrum if force == "contact" else shock_spectrum.force_spectrum(n, zeta, mass_ratio)
    return np.asarray(spectrum.overall_max), -np.asarray(contact.overall_min)


def _allowable(per, unloading, room, base):
    """The allowable sagitta from the increments per sagitta [N/m] (``per`` of the limited
    force, ``unloading`` of the contact force), the room Q_lim − Q − Q_I and Q + Q_I [N]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        force_limited = np.where(room <= 0.0, 0.0, np.where(per > 0.0, room / per, np.inf))
        lift = np.where(base <= 0.0, 0.0, np.where(unloading > 0.0, base / unloading, np.inf))
    sagitta = np.minimum(force_limited, lift)
    governed = np.where((room <= 0.0) | (base <= 0.0), GOVERNED_BY[2],
                        np.where(lift < force_limited, GOVERNED_BY[1], GOVERNED_BY[0]))
    return sagitta, force_limited, lift, governed


def _as_text(values):
    values = np.asarray(values)
    return values.item() if values.ndim == 0 else values


def _limit_value(force_limit):
    return force_limit.value if isinstance(force_limit, limits.LimitValue) else force_limit


def allowable_sagitta(wavelength, speed, Q, h, m_nsm, m_track, force_limit, semi_static_load=0.0,
                      damping_ratio=0.0, force="contact"):
    """The largest sagitta of a cosine dip for which a force stays within a limit over the whole passage.

    .. math:: \\alpha_{allow} = \\min(\\alpha_F,\\ \\alpha_{lift}), \\qquad
              \\alpha_F = \\frac{Q_{lim} - Q - Q_I}{m_{NSM}\\,\\omega_n^2\\,\\max_{\\mu \\ge 0} P/F_0},
              \\qquad
              \\alpha_{lift} = \\frac{Q + Q_I}{m_{NSM}\\,\\omega_n^2\\,\\left|\\min_{\\mu \\ge 0} P/F_0\\right|}

    with F₀ = α·m_NSM·ω_n² = α·h_TRACK·m_NSM/M (M = m_NSM + m_TRACK), n = λ/(V T_n), and
    the extremes of the contact force P/F₀ (or, ``force="track"``, of the force into the
    track F/F₀ in α_F) on the defect and in the ringing after it
    (:func:`railnb.shock_spectrum.force_spectrum`, ``overall_max``, ``overall_min``).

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
        The limit Q_lim on the total force Q + Q_I + increment, ≥ 0, e.g.
        :func:`limits.wheel_force_limit`. [N]
    semi_static_load : array_like, optional
        Q_I, the semi-static increment in a curve (:func:`railnb.loads.semi_static_load`);
        0 on straight track. [N]
    damping_ratio : array_like, optional
        ζ of the track under the wheel, in [0, 1). [-]
    force : {"contact", "track"}, optional
        The force the limit is on: the wheel–rail contact force P (default; a wheel-force
        limit such as EN 14363's) or the force into the track h_TRACK·z + Γ·z'. [-]

    Returns
    -------
    AllowableSagitta
        ``sagitta`` (the allowable one), ``force_limited`` (α_F), ``lift_off`` (α_lift),
        ``governed_by`` (:data:`GOVERNED_BY`), ``increment_per_sagitta`` and ``force``, each
        broadcast over the inputs. [m], [N/m]

    Raises
    ------
    ValueError
        For an input out of range, and for n = λ/(V T_n) above ``railnb.defect.N_MAX``
        (the model's domain; beyond it the dip is crossed quasi-statically).

    Notes
    -----
    *Linear in α.* Every force increment is F₀ times a function of n (and ζ, m_NSM/M), so
    the total Q + Q_I + α·m_NSM ω_n² max(P/F₀) reaches the limit at a single α_F. Where the
    static loads alone reach the limit (Q + Q_I ≥ Q_lim) no dip is allowed: 0, governed by
    "static loads".

    *Lift-off governs where it comes first.* The linear model (Eq. 5/7) presses the
    wheel on the rail whatever the sign of the contact force: beyond α_lift it would
    pull the wheel down, which a wheel cannot do. It leaves the rail instead and lands
    again, and no linear result says how hard (:mod:`railnb.methods` has Jenkins' P1/P2
    for impacts). So the model cannot vouch for any sagitta beyond α_lift, whatever the
    limit: the allowable sagitta is the smaller of the two, and ``governed_by`` says
    which one it is ("lift-off" where α_lift < α_F). Both are returned, so a chart can
    show them. For ``force="track"`` the lift-off is still that of the contact force.

    *The peak, not a measurement.* EN 14363 limits the contact force measured on a
    test run, low-pass filtered at 20 Hz (99.85 % percentile; secondary: UIC 518's test
    table as reproduced on gensys.se/course/UIC518_tests.html, not in ``shared/LIMITS.md``);
    this is the model's peak,
    unfiltered, which for a short, fast dip includes the instantaneous jump of P where the
    dip begins (:func:`railnb.defect.contact_force`): conservative there.

    Examples
    --------
    The case study, a 10 m dip at 300 km/h, against EN 14363 (170 kN for a 112.5 kN wheel
    above 250 km/h): the contact force allows 25.1 mm; the wheel would lift off only at
    47.1 mm:

    >>> c = presets.CASE_STUDY
    >>> V = 300 / 3.6
    >>> a = allowable_sagitta(10.0, V, c.Q, c.h_track, c.m_nsm, c.m_track, limits.wheel_force_limit(V, c.Q))
    >>> round(a.sagitta * 1e3, 1), round(a.lift_off * 1e3, 1), a.governed_by
    (25.1, 47.1, 'force limit')

    A tram (35 kN per wheel; limit 125 kN) over a 1 m dip at 80 km/h: the wheel lifts off
    at 6.3 mm, long before the contact force would reach the limit (at 17.9 mm):

    >>> t = presets.build_case(vehicle="tram")
    >>> V = 80 / 3.6
    >>> a = allowable_sagitta(1.0, V, t.Q, t.h_track, t.m_nsm, t.m_track, limits.wheel_force_limit(V, t.Q))
    >>> round(a.force_limited * 1e3, 1), round(a.lift_off * 1e3, 1), a.governed_by
    (17.9, 6.3, 'lift-off')
    """
    _force_choice(force)
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    speed = check("speed", speed, "m/s", 0.0, low_open=True)
    Q = check("Q", Q, "N", 0.0, low_open=True)
    h, m_nsm, m_track = _track_inputs(h, m_nsm, m_track)
    limit = check("force_limit", _limit_value(force_limit), "N", 0.0)
    semi = check("semi_static_load", semi_static_load, "N")
    zeta = check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True)
    moving = m_nsm + m_track
    n = _frequency_ratio(wavelength, speed, track.natural_period(h, m_nsm, m_track))
    scale = h * m_nsm / moving  # F₀/α = m_NSM ω_n²
    top, unloading = _increments(n, zeta, m_nsm / moving, force)
    base = Q + semi
    per, unloading = scale * top, scale * unloading
    sagitta, force_limited, lift, governed = _allowable(per, unloading, limit - base, base)
    shape = np.broadcast_shapes(sagitta.shape, governed.shape, np.shape(per))
    out = (np.broadcast_to(v, shape) for v in (sagitta, force_limited, lift))
    return AllowableSagitta(*(as_output(v) for v in out), _as_text(np.broadcast_to(governed, shape)),
                            as_output(np.broadcast_to(per, shape)), force)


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


@lru_cache(maxsize=64)
def _grid_increments(k_low, k_high, log_step, zeta, mass_ratio, force):
    """The increments per F₀ on the grid n = exp(k·log_step), k_low ≤ k ≤ k_high (kept: a
    chart asks again for the same track at another line speed)."""
    n = np.exp(np.arange(k_low, k_high + 1) * log_step)
    top, unloading = _increments(n, zeta, mass_ratio, force)
    for values in (n, top, unloading):
        values.setflags(write=False)
    return n, top, unloading


def allowable_sagitta_curves(speed, Q, h, m_nsm, m_track, force_limit, semi_static_load=0.0, damping_ratio=0.0,
                             force="contact", wavelength_range=(1.0, 70.0), speed_range=None, step=0.05):
    """:func:`allowable_sagitta` against wavelength for several speeds, from one shock spectrum.

    .. math:: \\alpha_{allow}(\\lambda_{ij}, V_j), \\qquad \\lambda_{ij} = n_i\\, V_j\\, T_n, \\qquad
              n_i = (1 + s)^{k_i}

    For one track the dynamic increment depends on (λ, V) through n = λ/(V T_n) alone
    (:mod:`railnb.design`), so the spectrum is computed once on a geometric grid of n
    (ratio 1 + s between neighbours, s = ``step``) and every speed reads its curve off it
    at its own wavelengths. Every point is exact: it equals :func:`allowable_sagitta` at
    (λ_ij, V_j).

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

    Returns
    -------
    AllowableCurves
        Rows per speed, columns per n; NaN outside ``wavelength_range``, and where
        n > ``railnb.defect.N_MAX`` (long dips at low speed: quasi-static) the grid ends.

    Notes
    -----
    The grid is n_k = (1 + s)^k for whole numbers k, whatever the track: the spectrum
    for a (k range, ζ, m_NSM/M, force) is kept (64 of them), so a chart that moves only the
    line speed, the loads or the limit does not compute it again. Cost: one
    :func:`railnb.shock_spectrum.force_spectrum` of the grid (about 140 values of n for
    1–70 m at 20–300 km/h, s = 0.05: ~15 ms undamped, ~40 ms damped).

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
    n, top, unloading = _grid_increments(k_low, k_high, log_step, zeta, m_nsm / moving, force)
    scale = h * m_nsm / moving
    base = Q + semi
    per = scale * top[None, :]
    sagitta, force_limited, lift, governed = _allowable(per, scale * unloading[None, :], limit[:, None] - base, base)
    wavelength = n[None, :] * speed[:, None] * period
    tolerance = 1e-12 * longest
    outside = (wavelength < shortest - tolerance) | (wavelength > longest + tolerance)
    parts = [np.where(outside, np.nan, np.broadcast_to(v, outside.shape)) for v in (sagitta, force_limited, lift)]
    governed = np.where(outside, "", np.broadcast_to(governed, outside.shape))
    return AllowableCurves(speed, n.copy(), wavelength, *parts, governed, np.array(limit, dtype=float), force)


# -- one defect, every criterion ----------------------------------------------------------------

_LIFT_SOURCE = ("railnb's one-spring model (the paper's Eq. 5/7 with the wheel–rail contact force P, "
                "railnb.defect.contact_force): the wheel keeps contact while Q + Q_I + P ≥ 0; "
                "railnb.design.contact_loss_sagitta")
_SPEED_MAX_KMH = 300.0
_CURVE_KEYS = ("cant_deficiency", "h_cg", "gauge")
_CURVE_NAMES = {"cant_deficiency": "cant deficiency", "h_cg": "height of the centre of gravity",
                "gauge": "distance of the contact points"}

#: The names of the criteria of :func:`assess` that do not come from a geometry table, in order.
WHEEL_FORCE = "EN 14363 wheel–rail contact force"
LIFT_OFF = "lift-off: the wheel stays on the rail"
ALLOWABLE = "allowable sagitta (EN 14363 contact force, lift-off)"


class Input(NamedTuple):
    """One input of an :class:`Assessment`, as a calculation note lists it."""

    #: What it is ("wavelength", "static wheel load", ...).
    name: str
    #: Its symbol in ``docs/glossary.md`` ("λ", "Q", ...).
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
        In order: the EN 14363 contact force, lift-off, the allowable sagitta, EN 13848-5 D1,
        FRA (one per chord of the class, if a class was given), Bane NOR (at an insulated
        joint). Each has value, limit, margin (limit − value, in the limit's quantity),
        verdict, status and source.
    allowable : AllowableSagitta
        The allowable sagitta of the contact force at this wavelength and speed.
    inputs : tuple of Input
        Everything the verdict used, with its source.
    notes : tuple of str
        What the numbers do not say by themselves (lift-off, criteria not checked, D2).
    """

    criteria: tuple
    allowable: AllowableSagitta
    inputs: tuple
    notes: tuple = ()

    @property
    def acceptable(self) -> bool:
        """True if the defect passes every criterion."""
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

    def table(self) -> list:
        """One dict per criterion, for a table: the numbers (SI), the verdict, the status's label."""
        return [
            {"criterion": c.name, "quantity": c.quantity, "value": c.value, "limit": c.limit, "margin": c.margin,
             "unit": c.unit, "verdict": "pass" if c.passes else "fail", "status": c.status,
             "label": limits.status_label(c.status), "source": c.source, "applies_to": c.applies_to}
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


def assess(wavelength, sagitta, speed, case=presets.CASE_STUDY, vehicle=None, *, track_class=None,
           insulated_joint=False, curve=None, damping_ratio=0.0, order=4):
    """Is this defect acceptable? Every criterion for one dip at one line speed, with margins and sources.

    .. math:: Q + Q_I + P_{max} \\le Q_{max,lim}, \\qquad Q + Q_I + P_{min} \\ge 0, \\qquad
              \\alpha \\le \\alpha_{allow}, \\qquad D1(\\lambda, \\alpha) \\le D1_{IAL}(V), \\qquad
              \\max_x |m_{L_c}(x)| \\le m_{lim}

    with P the wheel–rail contact force increment over the whole passage
    (:func:`railnb.shock_spectrum.force_spectrum`), Q_max,lim of :func:`limits.wheel_force_limit`,
    α_allow of :func:`allowable_sagitta`, and the geometry limits of EN 13848-5, 49 CFR 213
    (FRA) and Bane NOR (:func:`limits.en13848_d1_limit`, :func:`limits.fra_surface_limits`,
    :func:`limits.bane_nor_joint_dip_limit`).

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
        FRA track class 1–9 to check as well; None (default) does not check FRA.
    insulated_joint : bool, optional
        The dip is at an insulated rail joint: Bane NOR's joint-dip tolerance applies.
    curve : mapping, optional
        ``{"cant_deficiency": I, "h_cg": h_CG, "gauge": e}`` [m] of a curve (e.g.
        ``railnb.design.ILLUSTRATIVE_CURVE``), for Q_I on the outer wheel; None (default):
        straight track, Q_I = 0.
    damping_ratio : float, optional
        ζ of the track under the wheel, in [0, 1). [-]
    order : int, optional
        Butterworth order per edge of the D1 filter (:func:`band_mean_to_peak`). [-]

    Returns
    -------
    Assessment
        ``criteria`` (each value, limit, margin, verdict, status, source), ``allowable``,
        ``inputs`` (with sources), ``notes``; ``acceptable`` is True if every criterion passes.

    Raises
    ------
    ValueError
        Naming what was received and what is accepted: an unknown vehicle or FRA class, a
        case that is not one of railnb's, a speed outside 0–300 km/h, a wavelength outside
        0–500 m, a negative sagitta (a bump, not a dip), a curve whose Q_I reaches Q, and
        a dip so long or a speed so low that n = λ/(V T_n) exceeds ``railnb.defect.N_MAX``.

    Notes
    -----
    The wheel-force criterion compares the model's largest contact force over the whole
    passage (unfiltered) with EN 14363's limit on a measured, 20 Hz filtered force
    (:func:`allowable_sagitta`, Notes). Lift-off is the model's own bound (status
    "model"): beyond it the linear model's forces are not a prediction. The geometry
    criteria do not depend on the vehicle; the wheel-force ones do. Every secondary value
    carries its label (:func:`limits.status_label`) in :meth:`Assessment.table`.

    Examples
    --------
    A 10 m, 10 mm dip at 300 km/h on the case study, on FRA class 9 track (the 31-ft chord,
    9.45 m, is shorter than the dip and sees a little less than its depth):

    >>> a = assess(10.0, 0.010, 300 / 3.6, track_class=9)
    >>> for c in a.criteria:
    ...     print(f"{c.name}: {c.value:.4g} <= {c.limit:.4g} {c.unit}, {'pass' if c.passes else 'fail'}, {c.status}")
    EN 14363 wheel–rail contact force: 1.354e+05 <= 1.7e+05 N, pass, secondary
    lift-off: the wheel stays on the rail: 2.388e+04 <= 1.125e+05 N, pass, model
    allowable sagitta (EN 14363 contact force, lift-off): 0.01 <= 0.02511 m, pass, secondary
    EN 13848-5 D1 immediate action limit: 0.00606 <= 0.016 m, pass, secondary
    49 CFR 213.331 class 9, 31 ft chord: 0.009925 <= 0.0127 m, pass, verified
    49 CFR 213.331 class 9, 62 ft chord: 0.01 <= 0.01905 m, pass, verified
    49 CFR 213.331 class 9, 124 ft chord: 0.01 <= 0.0254 m, pass, verified
    >>> a.acceptable
    True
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
    order = limits.check_order(order)
    vehicle_name, Q, m_nsm, q_source, m_source = _vehicle(case, vehicle)
    semi, curve_values = _semi_static(Q, curve)
    h, m_track = case.h_track, case.m_track
    moving = m_nsm + m_track
    period = float(track.natural_period(h, m_nsm, m_track))
    n = float(_frequency_ratio(lam, V, period))
    scale = h * m_nsm / moving
    top, low, track_top = _point_spectrum(n, zeta, m_nsm / moving)
    p_max, p_min = alpha * scale * top, alpha * scale * low
    wheel = limits.wheel_force_limit(V, Q)
    # allowable_sagitta(lam, V, Q, h, m_nsm, m_track, wheel, semi, zeta), from the spectrum at hand
    per, unloading = scale * top, -scale * low
    parts = _allowable(np.asarray(per), np.asarray(unloading), wheel.value - (Q + semi), Q + semi)
    allowed = AllowableSagitta(*(float(v) for v in parts[:3]), parts[3].item(), float(per), "contact")

    lift_limit = limits.LimitValue(Q + semi, "N", "static and semi-static load Q + Q_I", "model", _LIFT_SOURCE,
                            "the contact force may fall by Q + Q_I at most")
    by_force = allowed.governed_by != GOVERNED_BY[1]
    allowed_limit = limits.LimitValue(
        allowed.sagitta, "m", "allowable sagitta of the dip", wheel.status if by_force else "model",
        f"railnb.limits.allowable_sagitta, governed by {allowed.governed_by}: "
        + (wheel.source if by_force else _LIFT_SOURCE),
        f"λ = {lam:g} m at V = {V / _KMH:.4g} km/h; governed by {allowed.governed_by}")
    criteria = [
        limits.compare(WHEEL_FORCE, "largest contact force over the passage, Q + Q_I + P_max", Q + semi + p_max, wheel),
        limits.compare(LIFT_OFF, "largest fall of the contact force over the passage, −P_min", -p_min, lift_limit),
        limits.compare(ALLOWABLE, "sagitta α", alpha, allowed_limit),
        limits.compare("EN 13848-5 D1 immediate action limit", "D1 mean-to-peak value", limits.d1_mean_to_peak(lam, alpha, order),
                limits.en13848_d1_limit(V)),
    ]
    if track_class is not None:
        for name, lim in limits.fra_surface_limits(track_class).items():
            criteria.append(limits.compare(f"{lim.rows[0].rule} class {track_class}, {name} chord",
                                    f"{name} chord mid-ordinate", limits.chord_midordinate(lam, alpha, limits.FRA_CHORDS[name]), lim))
    if insulated_joint:
        criteria.append(limits.compare("Bane NOR insulated-joint dip, 1 m base", "1 m chord mid-ordinate",
                                limits.chord_midordinate(lam, alpha, 1.0), limits.bane_nor_joint_dip_limit(V)))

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
        Input("damping ratio", "ζ", zeta, "-", "given"),
        *[Input(_CURVE_NAMES[key], symbol, curve_values[key], "m", "given")
          for key, symbol in zip(_CURVE_KEYS, ("I", "h_CG", "e")) if curve_values],
        Input("semi-static load", "Q_I", semi, "N",
              "derived: Q_I = (2 I h_CG / e²) Q (railnb.loads.semi_static_load)" if curve_values
              else "straight track: 0"),
        Input("natural period", "T_n", period, "s", "derived: T_n = 2π √((m_NSM + m_TRACK)/h_TRACK)"),
        Input("frequency ratio", "n", n, "-", "derived: n = λ/(V T_n)"),
        Input("force per sagitta", "F₀/α", scale, "N/m", "derived: F₀/α = m_NSM ω_n² = h_TRACK m_NSM/M"),
        Input("largest contact force increment", "P_max", p_max, "N",
              "derived: α (F₀/α) max P/F₀ over the whole passage (railnb.shock_spectrum.force_spectrum)"),
        Input("smallest contact force increment", "P_min", p_min, "N", "derived: α (F₀/α) min P/F₀"),
        Input("largest increment of the force into the track", "F_max", alpha * scale * track_top, "N",
              "derived: α (F₀/α) max F/F₀ (force='track'); for the load on sleepers and ballast, not a wheel limit"),
    ]
    if track_class is not None:
        inputs.append(Input("FRA track class", "", track_class, "", "given"))
    notes = []
    if alpha >= allowed.lift_off:
        notes.append(f"The wheel lifts off the rail from a sagitta of {allowed.lift_off * 1e3:.3g} mm on (this dip: "
                     f"{alpha * 1e3:.3g} mm): the linear model cannot follow the wheel in the air, so its contact "
                     "force beyond that is no prediction, and the defect fails on lift-off.")
    notes.append("EN 14363 limits the contact force measured on a test run, filtered at 20 Hz (99.85 % percentile; "
                 "secondary: UIC 518's test table as reproduced on gensys.se, not checked against the standard); "
                 "railnb compares the model's unfiltered peak over the whole passage, which for a short, fast dip "
                 "holds the instantaneous jump of P where the dip begins: conservative there.")
    d2 = float(limits.d2_mean_to_peak(lam, alpha, order))
    notes.append(f"D2 (25–70 m) mean-to-peak value of this dip: {d2 * 1e3:.3g} mm, for information: railnb's table "
                 "holds no EN 13848-5 limit for D2 (none found in a public source).")
    if track_class is None:
        notes.append("FRA (49 CFR 213.63/213.331) not checked: no track class given.")
    if not insulated_joint:
        notes.append("Bane NOR's joint-dip tolerance applies at insulated joints: not checked (insulated_joint=False).")
    if not isinstance(case, presets.Case):
        notes.append(f"T_n = {period * 1e3:.3g} ms from h_TRACK and the masses; the paper's printed 0.0307 s "
                     "is not derivable from its own numbers (railnb.errata) and is not used.")
    return Assessment(tuple(criteria), allowed, tuple(inputs), tuple(notes))
