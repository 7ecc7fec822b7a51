"""Limits from the standards, as one table, and the geometry that compares a cosine dip with them.

An engineer who finds a dip asks whether it is acceptable at the line speed. This module
holds the limits as data — :data:`LIMITS`, one frozen row per value, each with its unit,
what it applies to, its source, where it was read and its status — and the geometry that
turns a cosine dip of wavelength λ and sagitta α into the quantities those limits are
written in: a chord mid-ordinate (FRA, Bane NOR) and a band-pass filtered
mean-to-peak value (EN 13848-5). Every function reads the table; every limit leaves the
module as a :class:`LimitValue` that carries its status and source.

Status
------
* ``"verified"`` — read in a public copy of the rule itself (the Code of Federal
  Regulations, Bane NOR's technical regulations).
* ``"secondary"`` — as reproduced in secondary sources, not read in the standard
  itself. Keep the label wherever the value is shown: check against the standard.

The dip and its sign
--------------------
The dip is the paper's cosine of full depth α (the sagitta) over one wavelength, in
otherwise straight track, downwards positive (symbols as in ``docs/glossary.md``):

.. math:: \\eta(x) = \\frac{\\alpha}{2}\\left(1 - \\cos\\frac{2\\pi x}{\\lambda}\\right),
          \\quad 0 \\le x \\le \\lambda, \\qquad \\eta = 0 \\text{ elsewhere.}

Chord mid-ordinate
------------------
A chord of length L_c whose middle is at x measures the mid-ordinate

.. math:: m(x) = \\eta(x) - \\tfrac{1}{2}\\left[\\eta(x - L_c/2) + \\eta(x + L_c/2)\\right],

positive when the rail lies below the chord — the sign of 49 CFR 213.65, "profile
deviation ... (down is positive, up is negative)". Its largest magnitude over every
position of the chord (213.331 places "the midpoint of the specified chord at the point
of maximum measurement") is, derived in :func:`chord_midordinate`,

.. math:: \\max_x |m| = \\alpha \\quad (\\lambda \\le L_c), \\qquad
          \\frac{\\alpha}{2}\\left(1 - \\cos\\frac{\\pi L_c}{\\lambda}\\right) \\quad (\\lambda > L_c),

always reached with the chord centred on the dip, and always downwards.

Longitudinal level in a wavelength band
---------------------------------------
A recording car reports longitudinal level filtered to a band of EN 13848-1 — D1
3–25 m, D2 25–70 m — and EN 13848-5 limits the isolated defect as a mean-to-peak
value. railnb implements the band as stated in :func:`band_mean_to_peak` (zero-phase
Butterworth, order 4 per edge by default, cut-offs at the band's wavelengths) and
evaluates the filtered dip in closed form (:mod:`railnb._bandpass`). The standard's own
filter definition was not read (secondary knowledge): the order and exact transfer
function of a given recording car may differ, and so may its D1 value by a few per
cent (the ``order`` argument shows how much).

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

What the table does not hold
----------------------------
* EN 13848-5 alert and intervention limits (ranges in an annex): no public copy found.
* The RSSB GMRT2141 P2 limit: the four values usually quoted with it are inconsistent
  with each other (``shared/LIMITS.md``); not used until a source resolves it.
* 49 CFR 213.331(c) (three or more deviations within five chord lengths): a rule for
  repeated defects, not for an isolated dip.

References
----------
.. [1] 49 CFR 213.63 (track surface, classes 1–5) and 213.9 (class speeds), as amended
   at 78 FR 16101, Mar. 13, 2013; read in the eCFR text mirrored in the GitHub
   repository AlextheYounga/ecfr (``part-213-Track-Safety-Standards/subpart-C-Track-
   Geometry/section-213.63.md``) and on law.cornell.edu/cfr/text/49/213.63.
.. [2] 49 CFR 213.331 (track surface, classes 6–9), 78 FR 16106, Mar. 13, 2013, and
   213.307 (class speeds); read in the same eCFR mirror (``subpart-G-...``).
.. [3] 49 CFR 213.65 (combined alinement and surface): the sign convention "down is
   positive"; read on lexfed.com/cfr/49/b/ii/213/c/213-65.
.. [4] EN 13848-5:2008+A1:2010, *Railway applications — Track — Track geometry quality
   — Part 5: Geometric quality levels*; the D1 immediate action limits as reproduced in
   ``shared/LIMITS.md`` (secondary: the table itself was not read). Its definitions of
   the immediate action, intervention and alert limits were read in an excerpt of
   BS EN 13848-5:2008 on freestandardsdownload.com.
.. [5] EN 13848-1, *Part 1: Characterisation of track geometry*: the wavelength bands
   D1 3–25 m, D2 25–70 m, D3 70–150 m (secondary, ``shared/LIMITS.md``).
.. [6] EN 14363 / UIC 518: Q_max,lim = 90 kN + Q₀ with the speed-band caps, as
   reproduced in ``shared/LIMITS.md`` (secondary). The quantity is the vertical wheel
   force Q filtered at 20 Hz, 99.85 % percentile (UIC 518's test table as reproduced on
   gensys.se/course/UIC518_tests.html: secondary too, and not in ``shared/LIMITS.md``).
.. [7] Bane NOR, Teknisk regelverk, "TABELL: Toleranser for høydefeil på kjøreflaten
   isolerte skjøter - målebasis = 1 m" (maintenance limits, unloaded track) and the
   quality classes Q0–Q5 of "Overbygning/Vedlikehold/Sporets geometri, beliggenhet og
   kvalitet", trv.banenor.no (verified).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy import constants

from . import _bandpass, defect, loads, presets, shock_spectrum, track
from ._validation import as_output, check

__all__ = [
    "Limit",
    "LimitValue",
    "Criterion",
    "LIMITS",
    "BANDS",
    "FRA_CHORDS",
    "FRA_CLASSES",
    "STATUSES",
    "limits_table",
    "fra_surface_limit",
    "fra_surface_limits",
    "en13848_d1_limit",
    "wheel_force_limit",
    "bane_nor_joint_dip_limit",
    "chord_midordinate",
    "chord_allowable_sagitta",
    "filtered_dip",
    "band_mean_to_peak",
    "d1_mean_to_peak",
    "d2_mean_to_peak",
    "fra_allowable_sagitta",
    "en13848_allowable_sagitta",
    "bane_nor_allowable_sagitta",
    "compare",
    "geometry_checks",
    "CRITERION_STATUSES",
    "status_label",
    "AllowableSagitta",
    "AllowableCurves",
    "GOVERNED_BY",
    "allowable_sagitta",
    "allowable_sagitta_curves",
    "Assessment",
    "assess",
]

#: The statuses a limit can have (see the module docstring).
STATUSES = ("verified", "secondary")
#: The statuses a criterion of :func:`assess` can have: a limit's, or ``"model"`` for a bound
#: that railnb's model sets itself (the wheel lifting off the rail), not a standard.
CRITERION_STATUSES = (*STATUSES, "model")
_LABELS = {
    "verified": "verified",
    "secondary": "secondary: check against the standard",
    "model": "model: railnb's one-spring model, not a standard's limit",
}


def status_label(status) -> str:
    """The status as it must be shown beside a value: a secondary one never goes without it.

    Examples
    --------
    >>> status_label("secondary")
    'secondary: check against the standard'
    """
    try:
        return _LABELS[status]
    except (KeyError, TypeError):
        raise ValueError(f"status must be one of {CRITERION_STATUSES}; got {status!r}") from None

_IN = constants.inch  # 0.0254 m
_FT = constants.foot  # 0.3048 m
_MPH = constants.mph  # 0.44704 m/s
_KMH = constants.kmh  # 1/3.6 m/s

#: The chords of 49 CFR 213.63 and 213.331: 31, 62 and 124 ft. [m]
FRA_CHORDS = {"31 ft": 31 * _FT, "62 ft": 62 * _FT, "124 ft": 124 * _FT}
#: FRA track classes with surface limits: 1–5 (213.63), 6–9 (213.331).
FRA_CLASSES = tuple(range(1, 10))


@dataclass(frozen=True)
class Limit:
    """One row of :data:`LIMITS`: one value of one rule, with what it applies to.

    Attributes
    ----------
    rule : str
        Short name of the rule ("49 CFR 213.63", "EN 13848-5", ...).
    quantity : str
        What is limited, in the rule's words.
    value : float
        The limit in SI units. [see ``unit``]
    unit : str
        Unit of ``value`` ("m" or "N").
    status : str
        ``"verified"`` or ``"secondary"`` (:data:`STATUSES`).
    source : str
        Document and section.
    read_in : str
        Where the value was read.
    printed : str
        The value as the rule prints it ("2 1/4 in", "20 mm").
    track_class : int or None
        FRA class (1–9), if the row applies to one.
    chord : float or None
        Chord or measuring base the value applies to. [m]
    speed_band : tuple of float or None
        (low, high] speeds the row applies to, low exclusive (−inf for "up to"),
        high inclusive (inf for "above"). [m/s]
    band : str
        Wavelength band ("D1" ...), if any.
    condition : str
        A further condition ("" for the general case).
    note : str
        Anything a user must know to apply the value.
    """

    rule: str
    quantity: str
    value: float
    unit: str
    status: str
    source: str
    read_in: str
    printed: str
    track_class: int | None = None
    chord: float | None = None
    speed_band: tuple | None = None
    band: str = ""
    condition: str = ""
    note: str = ""

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}; got {self.status!r}")

    @property
    def applies_to(self) -> str:
        """What the row applies to, in words (class, chord, speed band, condition)."""
        parts = []
        if self.track_class is not None:
            parts.append(f"FRA class {self.track_class}")
        if self.chord is not None:
            parts.append(f"{self.chord:.4g} m chord" if self.rule.startswith("49 CFR")
                         else f"{self.chord:g} m base")
        if self.band:
            parts.append(f"band {self.band}")
        if self.speed_band is not None:
            parts.append(_speed_band_text(self.speed_band))
        if self.condition:
            parts.append(self.condition)
        return ", ".join(parts)


@dataclass(frozen=True)
class LimitValue:
    """A limit as it leaves the module: the value with its unit, status and source.

    ``value`` is a float for scalar input and an array for array input. ``float()``
    works on scalars. A secondary value keeps its label: :attr:`label` says so.
    """

    value: object
    unit: str
    quantity: str
    status: str
    source: str
    applies_to: str
    rows: tuple = field(default=(), repr=False)

    def __float__(self):
        return float(self.value)

    @property
    def label(self) -> str:
        """The status as shown beside the value ("secondary: check against the standard")."""
        return status_label(self.status)


class Criterion(NamedTuple):
    """One criterion checked: the value, its limit, the margin and the verdict."""

    #: The rule and what it limits.
    name: str
    #: The quantity compared, e.g. "chord mid-ordinate".
    quantity: str
    #: The defect's value of that quantity. [unit]
    value: object
    #: The limit. [unit]
    limit: object
    #: limit − value: how far below the limit, in the limit's own quantity. [unit]
    margin: object
    #: Unit of value, limit and margin.
    unit: str
    #: True where value ≤ limit.
    passes: object
    #: "verified", "secondary" or "model" (:data:`CRITERION_STATUSES`; show it with
    #: :func:`status_label`).
    status: str
    #: Where the limit comes from.
    source: str
    #: What the limit applies to.
    applies_to: str


def _speed_band_text(band) -> str:
    low, high = band
    lo, hi = low / _KMH, high / _KMH
    if np.isinf(low):
        return f"V ≤ {hi:.0f} km/h"
    if np.isinf(high):
        return f"V > {lo:.0f} km/h"
    return f"{lo:.0f} < V ≤ {hi:.0f} km/h"


def _kmh_band(low_kmh, high_kmh):
    low = -np.inf if low_kmh is None else low_kmh * _KMH
    high = np.inf if high_kmh is None else high_kmh * _KMH
    return (low, high)


# -- the table ------------------------------------------------------------------------------

_FRA_63 = "49 CFR 213.63(a), track surface, classes 1–5 [78 FR 16101, Mar. 13, 2013]"
_FRA_63B = "49 CFR 213.63(b), track surface at a qualified cant deficiency Eu > 5 in"
_FRA_331 = "49 CFR 213.331(a), track surface, classes 6–9 [78 FR 16106, Mar. 13, 2013]"
_FRA_331B = "49 CFR 213.331(b), track surface at a qualified cant deficiency Eu > 5 in"
_ECFR = "eCFR text, GitHub AlextheYounga/ecfr, part-213 section files; cross-read on law.cornell.edu"
_PROFILE = "deviation from uniform profile on either rail at the mid-ordinate of the chord"
_EN = "EN 13848-5:2008+A1:2010, immediate action limit, longitudinal level, isolated defect, D1"
_EN14363 = "EN 14363 / UIC 518, maximum vertical wheel force Q_max,lim = 90 kN + Q0, capped by speed"
_BANE = ("Bane NOR Teknisk regelverk, TABELL: Toleranser for høydefeil på kjøreflaten "
         "isolerte skjøter - målebasis = 1 m (vedlikeholdsgrense)")
_BANE_READ = "trv.banenor.no/wiki/TABELL:Toleranser_for_høydefeil_på_kjøreflaten_isolerte_skjøter"

_rows = []
# 213.63(a): 62-ft chord, classes 1–5: 3, 2 3/4, 2 1/4, 2, 1 1/4 in.
for cls, inches, printed in ((1, 3.0, "3"), (2, 2.75, "2 3/4"), (3, 2.25, "2 1/4"), (4, 2.0, "2"),
                             (5, 1.25, "1 1/4")):
    _rows.append(Limit("49 CFR 213.63", _PROFILE, inches * _IN, "m", "verified", _FRA_63, _ECFR,
                       f"{printed} in", track_class=cls, chord=FRA_CHORDS["62 ft"]))
# 213.63(b): Eu > 5 in; 31-ft chord classes 3–5: 1 in; 62-ft: 2 1/4, 2 1/4, 1 3/4, 1 1/4, 1 in.
for cls in (3, 4, 5):
    _rows.append(Limit("49 CFR 213.63", _PROFILE, 1.0 * _IN, "m", "verified", _FRA_63B, _ECFR, "1 in",
                       track_class=cls, chord=FRA_CHORDS["31 ft"],
                       condition="qualified cant deficiency Eu > 5 in"))
for cls, inches, printed in ((1, 2.25, "2 1/4"), (2, 2.25, "2 1/4"), (3, 1.75, "1 3/4"), (4, 1.25, "1 1/4"),
                             (5, 1.0, "1")):
    _rows.append(Limit("49 CFR 213.63", _PROFILE, inches * _IN, "m", "verified", _FRA_63B, _ECFR,
                       f"{printed} in", track_class=cls, chord=FRA_CHORDS["62 ft"],
                       condition="qualified cant deficiency Eu > 5 in"))
# 213.331(a): classes 6–9; 31 ft: 1, 1, 3/4, 1/2; 62 ft: 1, 1, 1, 3/4; 124 ft: 1 3/4, 1 1/2, 1 1/4, 1 in.
_331 = {
    "31 ft": ((1.0, "1"), (1.0, "1"), (0.75, "3/4"), (0.5, "1/2")),
    "62 ft": ((1.0, "1"), (1.0, "1"), (1.0, "1"), (0.75, "3/4")),
    "124 ft": ((1.75, "1 3/4"), (1.5, "1 1/2"), (1.25, "1 1/4"), (1.0, "1")),
}
for chord_name, values in _331.items():
    for cls, (inches, printed) in zip((6, 7, 8, 9), values):
        _rows.append(Limit("49 CFR 213.331", _PROFILE, inches * _IN, "m", "verified", _FRA_331, _ECFR,
                           f"{printed} in", track_class=cls, chord=FRA_CHORDS[chord_name],
                           note="uniformity: the midpoint of the chord at the point of maximum "
                                "measurement (footnote 1)"))
# 213.331(b): Eu > 5 in, 124-ft chord: 1 1/2, 1 1/4, 1 1/4, 1 in.
for cls, (inches, printed) in zip((6, 7, 8, 9), ((1.5, "1 1/2"), (1.25, "1 1/4"), (1.25, "1 1/4"), (1.0, "1"))):
    _rows.append(Limit("49 CFR 213.331", _PROFILE, inches * _IN, "m", "verified", _FRA_331B, _ECFR,
                       f"{printed} in", track_class=cls, chord=FRA_CHORDS["124 ft"],
                       condition="qualified cant deficiency Eu > 5 in"))
# EN 13848-5, D1 immediate action limits, mean to peak.
for low, high, mm in ((None, 80, 28), (80, 120, 26), (120, 160, 23), (160, 230, 20), (230, 300, 16)):
    _rows.append(Limit("EN 13848-5", "longitudinal level, isolated defect, mean to peak", mm * 1e-3, "m",
                       "secondary", _EN, "shared/LIMITS.md (as reproduced in secondary sources)",
                       f"{mm} mm", speed_band=_kmh_band(low, high), band="D1",
                       condition="immediate action limit",
                       note="D1 = 3 m < λ ≤ 25 m (EN 13848-1); the standard's table was not read"))
# EN 14363 / UIC 518: 90 kN + Q0, capped at 200/190/180/170/160 kN.
_rows.append(Limit("EN 14363", "vertical wheel force Q, increment over the static load Q0", 90e3, "N",
                   "secondary", _EN14363, "shared/LIMITS.md (as reproduced in secondary sources)",
                   "90 kN + Q0", note="Q filtered at 20 Hz, 99.85 % percentile: the UIC 518 test table as "
                                      "reproduced on gensys.se/course/UIC518_tests.html (secondary; not in "
                                      "shared/LIMITS.md)"))
for low, high, kn in ((None, 160, 200), (160, 200, 190), (200, 250, 180), (250, 300, 170), (300, None, 160)):
    _rows.append(Limit("EN 14363", "vertical wheel force Q, cap by speed", kn * 1e3, "N", "secondary",
                       _EN14363, "shared/LIMITS.md (as reproduced in secondary sources)", f"{kn} kN",
                       speed_band=_kmh_band(low, high)))
# Bane NOR: running-surface dip at insulated joints, 1 m base, by quality class.
for q, low, high, mm, printed in (("Q0", 230, 300, 0.5, "± 0,5 mm"), ("Q1", 160, 230, 0.5, "± 0,5 mm"),
                                  ("Q2", 120, 160, 0.5, "± 0,5 mm"), ("Q3", 80, 120, 1.0, "± 1,0 mm"),
                                  ("Q4", 40, 80, 1.2, "± 1,2 mm"), ("Q5", None, 40, 2.0, "± 2,0 mm")):
    _rows.append(Limit("Bane NOR", "height error of the running surface at insulated joints", mm * 1e-3,
                       "m", "verified", _BANE, _BANE_READ, printed, chord=1.0,
                       speed_band=_kmh_band(low, high), condition=f"quality class {q}",
                       note="maintenance limit, measured on unloaded track with a 1 m base; railnb "
                            "reads the base as a 1 m chord mid-ordinate"))

#: Every limit railnb knows, one frozen row per value (:class:`Limit`).
LIMITS = tuple(_rows)
del _rows

#: The wavelength bands of EN 13848-1 for longitudinal level, (shortest, longest) [m]
#: (secondary: ``shared/LIMITS.md``).
BANDS = {"D1": (3.0, 25.0), "D2": (25.0, 70.0), "D3": (70.0, 150.0)}


def limits_table(rule=None):
    """The rows of :data:`LIMITS`, all or one rule's, as a list of dicts (for a table or CSV).

    Parameters
    ----------
    rule : str, optional
        "49 CFR 213.63", "49 CFR 213.331", "EN 13848-5", "EN 14363" or "Bane NOR".

    Examples
    --------
    >>> rows = limits_table("49 CFR 213.63")
    >>> rows[2]["printed"], round(rows[2]["value"], 5), rows[2]["status"]
    ('2 1/4 in', 0.05715, 'verified')
    """
    rules = sorted({row.rule for row in LIMITS})
    if rule is not None and rule not in rules:
        raise ValueError(f"rule must be one of {rules}; got {rule!r}")
    return [
        {"rule": r.rule, "quantity": r.quantity, "value": r.value, "unit": r.unit, "printed": r.printed,
         "applies_to": r.applies_to, "status": r.status, "source": r.source, "read_in": r.read_in,
         "note": r.note}
        for r in LIMITS if rule is None or r.rule == rule
    ]


# -- looking limits up ------------------------------------------------------------------------


def _track_class(track_class) -> int:
    ok = isinstance(track_class, (int, np.integer)) and not isinstance(track_class, (bool, np.bool_))
    if not ok or int(track_class) not in FRA_CLASSES:
        raise ValueError(
            "track_class must be an FRA track class, one of 1, 2, 3, 4, 5 (49 CFR 213.63) or "
            f"6, 7, 8, 9 (49 CFR 213.331); got {track_class!r}"
        )
    return int(track_class)


def _chord_name(chord):
    for name, length in FRA_CHORDS.items():
        if abs(chord - length) < 1e-3:
            return name
    return None


def _fra_rows(track_class, high_cant_deficiency):
    rows = {}
    for r in LIMITS:
        if r.track_class != track_class or not r.rule.startswith("49 CFR"):
            continue
        name = _chord_name(r.chord)
        if r.condition and high_cant_deficiency:
            rows[name] = r  # (b) replaces (a) where it gives a value
        elif not r.condition:
            rows.setdefault(name, r)
    return {name: rows[name] for name in FRA_CHORDS if name in rows}


def _as_limit_value(row: Limit) -> LimitValue:
    return LimitValue(row.value, row.unit, row.quantity, row.status, row.source, row.applies_to, (row,))


def fra_surface_limits(track_class, high_cant_deficiency=False):
    """All FRA surface (profile) limits of a track class, one per chord.

    Parameters
    ----------
    track_class : int
        FRA class 1–9.
    high_cant_deficiency : bool, optional
        Operations at a qualified cant deficiency Eu > 5 in: paragraph (b) of 213.63 or
        213.331 replaces (a) for the chords it lists.

    Returns
    -------
    dict
        Chord name ("31 ft", "62 ft", "124 ft") → :class:`LimitValue` [m]; classes 1–5
        have the 62-ft chord (and the 31-ft one for 3–5 under (b)), classes 6–9 all three.

    Examples
    --------
    >>> limits = fra_surface_limits(7)
    >>> {name: round(v.value / 0.0254, 3) for name, v in limits.items()}
    {'31 ft': 1.0, '62 ft': 1.0, '124 ft': 1.5}
    """
    track_class = _track_class(track_class)
    return {name: _as_limit_value(row) for name, row in _fra_rows(track_class, bool(high_cant_deficiency)).items()}


def fra_surface_limit(track_class, chord=FRA_CHORDS["62 ft"], high_cant_deficiency=False):
    """The FRA limit on the mid-ordinate of one chord of a surface (profile) deviation.

    49 CFR 213.63 (classes 1–5): "The deviation from uniform profile on either rail at the
    mid-ordinate of a 62-foot chord may not be more than" 3, 2¾, 2¼, 2, 1¼ in for
    classes 1–5; 213.331 (classes 6–9) gives 31-, 62- and 124-ft chords.

    Parameters
    ----------
    track_class : int
        FRA class 1–9.
    chord : float, optional
        Chord length: 31, 62 (default) or 124 ft, i.e. 9.4488, 18.8976 or 37.7952 m. [m]
    high_cant_deficiency : bool, optional
        See :func:`fra_surface_limits`.

    Returns
    -------
    LimitValue
        The largest allowed mid-ordinate, with status "verified" and its source. [m]

    Raises
    ------
    ValueError
        For a class outside 1–9 or a chord the class has no limit for (the message
        lists the chords it has).

    Examples
    --------
    Class 4, 62-ft chord: 2 in.

    >>> lim = fra_surface_limit(4)
    >>> round(lim.value * 1e3, 1), lim.status
    (50.8, 'verified')
    """
    track_class = _track_class(track_class)
    chord = float(check("chord", chord, "m", 0.0, low_open=True))
    rows = _fra_rows(track_class, bool(high_cant_deficiency))
    name = _chord_name(chord)
    if name not in rows:
        accepted = ", ".join(f"{n} ({FRA_CHORDS[n]:.4f} m)" for n in rows)
        raise ValueError(
            f"chord [m]: FRA class {track_class} has a surface limit for the chord(s) {accepted}; "
            f"got {chord:.6g}"
        )
    return _as_limit_value(rows[name])


def _speed_rows(rule, speed, name, high_kmh, extra=lambda r: True):
    """The rows of ``rule`` that hold each speed, by (low, high] bands."""
    hint = f"{rule} gives values for 0 <= V <= {high_kmh:g} km/h." if np.isfinite(high_kmh) else ""
    speed = check(name, speed, "m/s", 0.0, high_kmh * _KMH * (1 + 1e-12) if np.isfinite(high_kmh) else None,
                  hint=hint)
    rows = [r for r in LIMITS if r.rule == rule and r.speed_band is not None and extra(r)]
    v_kmh = speed / _KMH
    index = np.full(speed.shape, -1)
    for i, r in enumerate(rows):
        low, high = (b / _KMH for b in r.speed_band)
        inside = (v_kmh > low + 1e-9) & (v_kmh <= high + 1e-9) if np.isfinite(low) else (v_kmh <= high + 1e-9)
        index = np.where(inside & (index < 0), i, index)
    return speed, rows, index


def _from_bands(rows, index, quantity):
    values = np.array([r.value for r in rows])[index]
    used = tuple(rows[i] for i in np.unique(index))
    applies = "; ".join(r.applies_to for r in used)
    status = "verified" if all(r.status == "verified" for r in used) else "secondary"
    return LimitValue(as_output(values), rows[0].unit, quantity, status, rows[0].source, applies, used)


def en13848_d1_limit(speed):
    """EN 13848-5 immediate action limit of longitudinal level, band D1, mean to peak.

    ========================  ======
    speed V [km/h]             limit
    ========================  ======
    V ≤ 80                     28 mm
    80 < V ≤ 120               26 mm
    120 < V ≤ 160              23 mm
    160 < V ≤ 230              20 mm
    230 < V ≤ 300              16 mm
    ========================  ======

    Parameters
    ----------
    speed : array_like
        Line speed, 0–300 km/h. [m/s]

    Returns
    -------
    LimitValue
        The limit, status "secondary" (as reproduced in secondary sources, not read in
        the standard). [m]

    Notes
    -----
    Compare it with :func:`d1_mean_to_peak` of the dip, not with the sagitta: the band
    filter changes what a recording car sees. The limits railnb has (``shared/LIMITS.md``)
    end at 300 km/h; above it there is none here, and a ``ValueError`` says so.

    Examples
    --------
    >>> lim = en13848_d1_limit(250 / 3.6)
    >>> round(lim.value * 1e3), lim.label
    (16, 'secondary: check against the standard')
    """
    _, rows, index = _speed_rows("EN 13848-5", speed, "speed", 300.0)
    return _from_bands(rows, index, rows[0].quantity)


def wheel_force_limit(speed, static_load):
    """The EN 14363 / UIC 518 limit of the vertical wheel force.

    .. math:: Q_{max,lim} = \\min\\left(90\\ \\text{kN} + Q_0,\\; Q_{cap}(V)\\right)

    with Q_cap = 200, 190, 180, 170, 160 kN for V ≤ 160, ≤ 200, ≤ 250, ≤ 300, > 300 km/h.

    Parameters
    ----------
    speed : array_like
        Running speed, ≥ 0. [m/s]
    static_load : array_like
        Static wheel load Q₀, ≥ 0. [N]

    Returns
    -------
    LimitValue
        Q_max,lim, status "secondary", broadcast over speed and static load. [N]

    Notes
    -----
    The limit is on the **wheel–rail contact force** (EN 14363 calls the vertical wheel
    force Q; railnb's Q is the static wheel load, EN 14363's Q₀) as measured in an on-track test,
    not on the force into the track. The measurement (filtered at 20 Hz, 99.85 % percentile)
    is UIC 518's test table as reproduced on gensys.se/course/UIC518_tests.html (secondary;
    not in ``shared/LIMITS.md``).

    Examples
    --------
    A 22.5 t axle (Q₀ = 110.3 kN) at 120 km/h: 200 kN, the cap; at 250 km/h: 180 kN.

    >>> round(wheel_force_limit(120 / 3.6, 110.3e3).value / 1e3, 1)
    200.0
    >>> round(wheel_force_limit(250 / 3.6, 110.3e3).value / 1e3, 1)
    180.0
    >>> round(wheel_force_limit(250 / 3.6, 80e3).value / 1e3, 1)
    170.0
    """
    static_load = check("static_load", static_load, "N", 0.0)
    speed, rows, index = _speed_rows("EN 14363", speed, "speed", np.inf)
    cap = _from_bands(rows, index, "vertical wheel-rail contact force")
    increment = next(r for r in LIMITS if r.rule == "EN 14363" and r.speed_band is None)
    value = np.minimum(increment.value + static_load, cap.value)
    return LimitValue(as_output(value), "N", "vertical wheel-rail contact force (EN 14363's Q)", "secondary",
                      increment.source, "90 kN + Q0, capped: " + cap.applies_to, (increment, *cap.rows))


def bane_nor_joint_dip_limit(speed):
    """Bane NOR's tolerance on the running-surface dip at insulated joints, 1 m base.

    ±0.5 mm for quality classes Q0–Q2 (V > 120 km/h), ±1.0 mm Q3 (80–120), ±1.2 mm Q4
    (40–80), ±2.0 mm Q5 (≤ 40 km/h).

    Parameters
    ----------
    speed : array_like
        Line speed, 0–300 km/h. [m/s]

    Returns
    -------
    LimitValue
        The tolerance (its magnitude), status "verified". [m]

    Notes
    -----
    A maintenance limit measured on unloaded track over a 1 m base. railnb compares it
    with the 1 m chord mid-ordinate of the dip (:func:`chord_midordinate` with
    ``chord=1.0``); that reading of "measuring base" is railnb's, not Bane NOR's text.

    Examples
    --------
    >>> round(bane_nor_joint_dip_limit(100 / 3.6).value * 1e3, 1)
    1.0
    """
    _, rows, index = _speed_rows("Bane NOR", speed, "speed", 300.0)
    return _from_bands(rows, index, rows[0].quantity)


# -- the dip in the limits' own quantities -----------------------------------------------------


def _dip(wavelength, sagitta):
    return (
        check("wavelength", wavelength, "m", 0.0, low_open=True),
        check("sagitta", sagitta, "m", 0.0),
    )


def _chord_factor(wavelength, chord):
    with np.errstate(divide="ignore"):
        return np.where(wavelength <= chord, 1.0, 0.5 * (1.0 - np.cos(np.pi * chord / wavelength)))


def chord_midordinate(wavelength, sagitta, chord=FRA_CHORDS["62 ft"]):
    """Largest mid-ordinate of a chord slid over a cosine dip in straight track.

    .. math:: \\max_x |m(x)| = \\begin{cases} \\alpha & \\lambda \\le L_c \\\\
              \\dfrac{\\alpha}{2}\\left(1 - \\cos\\dfrac{\\pi L_c}{\\lambda}\\right)
              & \\lambda > L_c \\end{cases}

    with m(x) = η(x) − [η(x − L_c/2) + η(x + L_c/2)]/2 the mid-ordinate of the chord
    whose middle is at x, η the dip (module docstring).

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ of the dip, > 0. [m]
    sagitta : array_like
        Sagitta (depth) α, ≥ 0. [m]
    chord : array_like, optional
        Chord length L_c, > 0; default 62 ft = 18.8976 m (FRA). [m]

    Returns
    -------
    float or ndarray
        The largest |m| over every chord position; the mid-ordinate there is downwards
        (positive in the sign of 49 CFR 213.65). [m]

    Notes
    -----
    Derivation. Write c = cos(πL_c/λ).

    * λ ≤ L_c: the three points x − L_c/2, x, x + L_c/2 are L_c/2 ≥ λ/2 apart, so the
      two ends cannot both lie inside the dip's open support, and when the middle is
      inside at most one end is. With the chord centred (x = λ/2) both ends are outside
      and m = η(λ/2) = α, the largest η; no position does better, since the end terms
      are ≥ 0. The smallest m, with the middle outside, is −η(end)/2 ≥ −α/2.
    * λ > L_c, all three points inside: m = −(α/2) cos(2πx/λ) (1 − c), largest with
      the chord centred (x = λ/2), (α/2)(1 − c). With an end outside (x < L_c/2 or
      x > λ − L_c/2), m = η(x) − η(x ± L_c/2)/2 lies between −(α/4)(1 − c) and the
      value at the edge of that range, which the all-inside formula already covers.

    So the centred chord gives the largest magnitude for every λ, the mid-ordinate is
    downwards there, and the two branches meet at λ = L_c (cos π = −1). ``tests/
    test_limits.py`` checks the formula against a chord slid over the sampled dip for
    random λ and L_c (hypothesis).

    Examples
    --------
    A 30 m, 10 mm dip under the FRA 62-ft chord, and a 10 m dip (shorter than the chord):

    >>> round(chord_midordinate(30.0, 0.010) * 1e3, 3)
    6.985
    >>> round(chord_midordinate(10.0, 0.010) * 1e3, 3)
    10.0
    """
    wavelength, sagitta = _dip(wavelength, sagitta)
    chord = check("chord", chord, "m", 0.0, low_open=True)
    return as_output(sagitta * _chord_factor(wavelength, chord))


def chord_allowable_sagitta(wavelength, limit, chord=FRA_CHORDS["62 ft"]):
    """The largest sagitta of a cosine dip whose chord mid-ordinate stays within a limit.

    .. math:: \\alpha_{max} = \\frac{m_{lim}}{f(\\lambda, L_c)}, \\qquad
              f = 1\\ (\\lambda \\le L_c), \\quad
              \\tfrac{1}{2}(1 - \\cos \\pi L_c/\\lambda)\\ (\\lambda > L_c)

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, > 0. [m]
    limit : array_like or LimitValue
        The mid-ordinate limit, ≥ 0. [m]
    chord : array_like, optional
        Chord length L_c, > 0. [m]

    Returns
    -------
    float or ndarray
        α_max. [m]

    Examples
    --------
    FRA class 4 (2 in on 62 ft) for a 40 m dip: the chord sees 46 % of the sagitta.

    >>> round(chord_allowable_sagitta(40.0, fra_surface_limit(4)) * 1e3, 1)
    111.2
    """
    value = limit.value if isinstance(limit, LimitValue) else limit
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    value = check("limit", value, "m", 0.0)
    chord = check("chord", chord, "m", 0.0, low_open=True)
    return as_output(value / _chord_factor(wavelength, chord))


_ORDER_HINT = "The Butterworth order per band edge must be an integer from 1 to 8."
_BAND_LAMBDA_MAX = 500.0


def _band(band):
    if isinstance(band, str):
        if band not in BANDS:
            raise ValueError(f"band must be one of {sorted(BANDS)} or a (shortest, longest) pair [m]; "
                             f"got {band!r}")
        return BANDS[band]
    try:
        short, long = (float(b) for b in band)
    except (TypeError, ValueError):
        raise ValueError(f"band must be one of {sorted(BANDS)} or a (shortest, longest) pair [m]; "
                         f"got {band!r}") from None
    if not (0.0 < short < long < np.inf):
        raise ValueError(f"band [m] must satisfy 0 < shortest < longest < inf; got {band!r}")
    return short, long


def _order(order):
    if isinstance(order, (bool, np.bool_)) or not isinstance(order, (int, np.integer)) or not 1 <= order <= 8:
        raise ValueError(f"order [-] must be an integer in [1, 8]; got {order!r}. {_ORDER_HINT}")
    return int(order)


def filtered_dip(x, wavelength, sagitta, band="D1", order=4):
    """The dip as a recording car reports it in a wavelength band: the filtered profile.

    .. math:: \\eta_f(x) = \\int_{-\\infty}^{\\infty} K(x - x')\\,\\eta(x')\\,dx', \\qquad
              \\hat K(\\nu) = \\frac{1}{1 + (\\nu_{long}/\\nu)^{2N}}\\;
              \\frac{1}{1 + (\\nu/\\nu_{short})^{2N}}

    with ν the spatial frequency (cycles per metre), ν_long = 1/λ_long and
    ν_short = 1/λ_short the band's edges, K the filter's kernel.

    Parameters
    ----------
    x : array_like
        Position along the track, the dip spanning 0 ≤ x ≤ λ (any x allowed). [m]
    wavelength : array_like
        Wavelength λ of the dip, 0 < λ ≤ 500 m. [m]
    sagitta : array_like
        Sagitta α, ≥ 0. [m]
    band : {"D1", "D2", "D3"} or (float, float), optional
        The band, by name (EN 13848-1: D1 3–25 m, D2 25–70 m, D3 70–150 m) or as
        (shortest, longest) wavelengths. [m]
    order : int, optional
        Butterworth order N of each edge, 1–8 (default 4). [-]

    Returns
    -------
    float or ndarray
        η_f, downwards positive like η. [m]

    Notes
    -----
    The filter exactly as implemented: a Butterworth high-pass of order N at the band's
    longest wavelength in cascade with a Butterworth low-pass of order N at its shortest,
    both applied forward and backward (zero phase, like ``scipy.signal.sosfiltfilt``),
    so the response is the product of the squared Butterworth magnitudes: −6 dB at each
    cut-off, no phase shift, H(0) = 0. It is evaluated in closed form (continuous
    filter, no sampling; :mod:`railnb._bandpass`). The standard's own filter was not
    read (secondary knowledge); a recording car's may differ in order and shape.

    Examples
    --------
    The middle of a 10 m, 10 mm dip in D1: 6.06 mm (the band removes its mean).

    >>> round(filtered_dip(5.0, 10.0, 0.010) * 1e3, 3)
    6.06
    """
    x = check("x", x, "m")
    wavelength = check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True)
    sagitta = check("sagitta", sagitta, "m", 0.0)
    short, long = _band(band)
    order = _order(order)
    x, wavelength, sagitta = np.broadcast_arrays(x, wavelength, sagitta)
    y = _bandpass.filtered_dip(x - wavelength / 2.0, wavelength, short, long, order)
    return as_output(sagitta * y)


def band_mean_to_peak(wavelength, sagitta, band="D1", order=4):
    """Mean-to-peak value of the dip in a wavelength band, as a recording car reports it.

    .. math:: D = \\max_x |\\eta_f(x) - \\bar\\eta_f|, \\qquad \\bar\\eta_f = 0

    with η_f the filtered dip of :func:`filtered_dip`.

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ of the dip, 0 < λ ≤ 500 m. [m]
    sagitta : array_like
        Sagitta α, ≥ 0. [m]
    band : {"D1", "D2", "D3"} or (float, float), optional
        See :func:`filtered_dip`. [m]
    order : int, optional
        Butterworth order per edge, 1–8 (default 4). [-]

    Returns
    -------
    float or ndarray
        D, broadcast over wavelength and sagitta. [m]

    Notes
    -----
    *The mean*: the band-pass removes the mean (H(0) = 0), so the mean of the filtered
    signal over the line is exactly zero and the value is measured from zero. A car that
    subtracts a running mean over a finite window gets the same value as long as the
    window holds the whole response (it decays within about three band-long
    wavelengths).

    *The peak*: the largest |η_f| over the whole line, found on a grid of λ_short/40 and
    refined by a golden-section search. For dips up to about 1.15 times the band's
    longest wavelength (order 4) it is the dip's middle, downwards; for longer dips the
    high-pass turns the flanks into upward lobes that are larger than the middle (for
    D1 from λ ≈ 28.7 m, for D2 from λ ≈ 81.5 m). Either way the magnitude is reported.

    Linear in α: D = α · D(λ, 1).

    Examples
    --------
    A 10 mm dip of 5, 10 and 40 m in D1:

    >>> [round(float(d) * 1e3, 2) for d in band_mean_to_peak([5.0, 10.0, 40.0], 0.010)]
    [7.76, 6.06, 0.44]
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True)
    sagitta = check("sagitta", sagitta, "m", 0.0)
    short, long = _band(band)
    order = _order(order)
    factor = _band_factor(wavelength, short, long, order)
    return as_output(sagitta * factor)


def _band_factor(wavelength, short, long, order):
    lam = np.asarray(wavelength, dtype=float)
    unique, inverse = np.unique(lam.ravel(), return_inverse=True)
    peak = _band_peak(unique.tobytes(), float(short), float(long), int(order))
    return peak[inverse].reshape(lam.shape)


@lru_cache(maxsize=512)
def _band_peak(wavelengths: bytes, short, long, order):
    """D(λ, α = 1) for the sorted unique wavelengths packed in ``wavelengths``, kept: a
    dashboard asks again for the same grid and the same defect (a search over the whole
    line, 10–20 ms for one λ, ~1 ms per λ for a grid of them)."""
    peak = _bandpass.peak(np.frombuffer(wavelengths, dtype=float), short, long, order)[0]
    peak.setflags(write=False)
    return peak


def d1_mean_to_peak(wavelength, sagitta, order=4):
    """Mean-to-peak value of the dip in band D1 (3–25 m): :func:`band_mean_to_peak`.

    Examples
    --------
    >>> round(d1_mean_to_peak(10.0, 0.010) * 1e3, 2)
    6.06
    """
    return band_mean_to_peak(wavelength, sagitta, "D1", order)


def d2_mean_to_peak(wavelength, sagitta, order=4):
    """Mean-to-peak value of the dip in band D2 (25–70 m): :func:`band_mean_to_peak`.

    Examples
    --------
    >>> round(d2_mean_to_peak(50.0, 0.010) * 1e3, 2)
    3.54
    """
    return band_mean_to_peak(wavelength, sagitta, "D2", order)


# -- the limits on the sagitta axis ------------------------------------------------------------


def fra_allowable_sagitta(wavelength, track_class, high_cant_deficiency=False):
    """Largest sagitta of a cosine dip that meets every FRA surface limit of a class.

    .. math:: \\alpha_{max}(\\lambda) = \\min_{L_c} \\frac{m_{lim}(L_c)}{f(\\lambda, L_c)}

    over the class's chords (:func:`chord_allowable_sagitta`).

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, > 0. [m]
    track_class : int
        FRA class 1–9.
    high_cant_deficiency : bool, optional
        See :func:`fra_surface_limits`.

    Returns
    -------
    LimitValue
        α_max with status "verified" and the chords that were considered. [m]

    Examples
    --------
    Class 7 for a 5 m and a 60 m dip: the 31-ft chord governs the first, the 124-ft
    chord the second.

    >>> [round(float(a) * 1e3, 1) for a in fra_allowable_sagitta([5.0, 60.0], 7).value]
    [25.4, 54.5]
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    limits = fra_surface_limits(track_class, high_cant_deficiency)
    allowed = np.min([chord_allowable_sagitta(wavelength, lim, FRA_CHORDS[name]) * np.ones_like(wavelength)
                      for name, lim in limits.items()], axis=0)
    rows = tuple(lim.rows[0] for lim in limits.values())
    return LimitValue(as_output(allowed), "m", "largest sagitta of a cosine dip", "verified", rows[0].source,
                      "; ".join(r.applies_to for r in rows), rows)


def en13848_allowable_sagitta(wavelength, speed, order=4):
    """Largest sagitta of a cosine dip whose D1 mean-to-peak value meets EN 13848-5.

    .. math:: \\alpha_{max}(\\lambda, V) = \\frac{D1_{IAL}(V)}{D1(\\lambda, \\alpha = 1)}

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, 0 < λ ≤ 500 m. [m]
    speed : array_like
        Line speed, 0–300 km/h; broadcasts with ``wavelength``. [m/s]
    order : int, optional
        Butterworth order of the D1 filter (:func:`band_mean_to_peak`). [-]

    Returns
    -------
    LimitValue
        α_max, status "secondary" (the limit is; the filter is railnb's). [m]

    Notes
    -----
    Outside the band the filter hides most of the dip, so the allowed sagitta grows fast
    for λ ≪ 3 m and λ ≫ 25 m: the geometry limit stops being the one that matters there.

    Examples
    --------
    A 10 m dip at 250 km/h: D1 sees 0.606 α, so α may reach 16/0.606 = 26.4 mm.

    >>> round(en13848_allowable_sagitta(10.0, 250 / 3.6).value * 1e3, 1)
    26.4
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True)
    limit = en13848_d1_limit(speed)
    factor = _band_factor(wavelength, *BANDS["D1"], _order(order))
    return LimitValue(as_output(limit.value / factor), "m", "largest sagitta of a cosine dip", limit.status,
                      limit.source, limit.applies_to, limit.rows)


def bane_nor_allowable_sagitta(wavelength, speed):
    """Largest sagitta whose 1 m chord mid-ordinate meets Bane NOR's joint-dip tolerance.

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, > 0. [m]
    speed : array_like
        Line speed, 0–300 km/h. [m/s]

    Returns
    -------
    LimitValue
        α_max, status "verified" (the reading of the 1 m base as a chord is railnb's). [m]

    Examples
    --------
    A 1 m dip at 100 km/h (Q3: ±1.0 mm): 1 mm; a 3 m dip: 4 mm.

    >>> [round(float(a) * 1e3, 2) for a in bane_nor_allowable_sagitta([1.0, 3.0], 100 / 3.6).value]
    [1.0, 4.0]
    """
    limit = bane_nor_joint_dip_limit(speed)
    value = chord_allowable_sagitta(wavelength, limit.value, 1.0)
    return LimitValue(value, "m", "largest sagitta of a cosine dip", limit.status, limit.source,
                      limit.applies_to, limit.rows)


# -- verdicts ---------------------------------------------------------------------------------


def compare(name, quantity, value, limit: LimitValue) -> Criterion:
    """One :class:`Criterion`: a value against a limit, with the margin and the verdict.

    Parameters
    ----------
    name : str
        The criterion's name, as shown.
    quantity : str
        What ``value`` is.
    value : array_like
        The defect's (or the load's) value, in the limit's unit.
    limit : LimitValue
        The limit.

    Returns
    -------
    Criterion
        margin = limit − value (in the limit's quantity), passes = value ≤ limit, and the
        limit's status and source.

    Examples
    --------
    >>> c = compare("FRA class 4", "62-ft chord mid-ordinate", 0.030, fra_surface_limit(4))
    >>> round(c.margin * 1e3, 1), bool(c.passes), c.status
    (20.8, True, 'verified')
    """
    value = as_output(np.asarray(value, dtype=float))
    margin = as_output(np.asarray(limit.value) - np.asarray(value))
    passes = np.asarray(value) <= np.asarray(limit.value)
    return Criterion(name, quantity, value, limit.value, margin, limit.unit,
                     bool(passes) if passes.ndim == 0 else passes, limit.status, limit.source, limit.applies_to)


def geometry_checks(wavelength, sagitta, speed, track_class=None, order=4):
    """The dip against every geometry limit that applies: EN 13848-5 D1, Bane NOR, FRA.

    Parameters
    ----------
    wavelength : float
        Wavelength λ of the dip, 0 < λ ≤ 500 m. [m]
    sagitta : float
        Sagitta α, ≥ 0. [m]
    speed : float
        Line speed, 0–300 km/h. [m/s]
    track_class : int, optional
        An FRA class (1–9) to check as well; None (default) skips FRA.
    order : int, optional
        Butterworth order of the D1 filter. [-]

    Returns
    -------
    tuple of Criterion
        One per criterion, each with value, limit, margin, verdict, status and source.

    Examples
    --------
    A 10 m, 10 mm dip at 160 km/h on FRA class 5 track:

    >>> for c in geometry_checks(10.0, 0.010, 160 / 3.6, track_class=5):
    ...     print(c.name, round(c.value * 1e3, 2), round(c.limit * 1e3, 2), c.passes, c.status)
    EN 13848-5 D1 immediate action limit 6.06 23.0 True secondary
    Bane NOR insulated-joint dip, 1 m base 0.24 0.5 True verified
    49 CFR 213.63 class 5, 62 ft chord 10.0 31.75 True verified
    """
    wavelength = float(check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True))
    sagitta = float(check("sagitta", sagitta, "m", 0.0))
    checks = [
        compare("EN 13848-5 D1 immediate action limit", "D1 mean-to-peak value",
                d1_mean_to_peak(wavelength, sagitta, order), en13848_d1_limit(speed)),
        compare("Bane NOR insulated-joint dip, 1 m base", "1 m chord mid-ordinate",
                chord_midordinate(wavelength, sagitta, 1.0), bane_nor_joint_dip_limit(speed)),
    ]
    if track_class is not None:
        limits = fra_surface_limits(track_class)
        for name, lim in limits.items():
            rule = lim.rows[0].rule
            checks.append(compare(f"{rule} class {int(track_class)}, {name} chord", f"{name} chord mid-ordinate",
                                  chord_midordinate(wavelength, sagitta, FRA_CHORDS[name]), lim))
    return tuple(checks)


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
    return force_limit.value if isinstance(force_limit, LimitValue) else force_limit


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
    force_limit : array_like or LimitValue
        The limit Q_lim on the total force Q + Q_I + increment, ≥ 0, e.g.
        :func:`wheel_force_limit`. [N]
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
    >>> a = allowable_sagitta(10.0, V, c.Q, c.h_track, c.m_nsm, c.m_track, wheel_force_limit(V, c.Q))
    >>> round(a.sagitta * 1e3, 1), round(a.lift_off * 1e3, 1), a.governed_by
    (25.1, 47.1, 'force limit')

    A tram (35 kN per wheel; limit 125 kN) over a 1 m dip at 80 km/h: the wheel lifts off
    at 6.3 mm, long before the contact force would reach the limit (at 17.9 mm):

    >>> t = presets.build_case(vehicle="tram")
    >>> V = 80 / 3.6
    >>> a = allowable_sagitta(1.0, V, t.Q, t.h_track, t.m_nsm, t.m_track, wheel_force_limit(V, t.Q))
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
    force_limit : array_like or LimitValue
        The limit for each speed (broadcast to ``speed``), ≥ 0, e.g.
        ``wheel_force_limit(speed, Q)``. [N]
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
    >>> k = allowable_sagitta_curves(V, c.Q, c.h_track, c.m_nsm, c.m_track, wheel_force_limit(V, c.Q))
    >>> k.sagitta.shape, np.isfinite(k.sagitta).sum(axis=1).tolist()
    ((2, 102), [87, 87])
    >>> i = int(np.nanargmin(np.abs(k.wavelength[1] - 10.0)))
    >>> lam = float(k.wavelength[1, i])
    >>> a = allowable_sagitta(lam, V[1], c.Q, c.h_track, c.m_nsm, c.m_track, wheel_force_limit(V[1], c.Q))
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
__all__ += ["WHEEL_FORCE", "LIFT_OFF", "ALLOWABLE", "Input"]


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
    criteria : tuple of Criterion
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

    def criterion(self, name) -> Criterion:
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
             "label": status_label(c.status), "source": c.source, "applies_to": c.applies_to}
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
    (:func:`railnb.shock_spectrum.force_spectrum`), Q_max,lim of :func:`wheel_force_limit`,
    α_allow of :func:`allowable_sagitta`, and the geometry limits of EN 13848-5, 49 CFR 213
    (FRA) and Bane NOR (:func:`en13848_d1_limit`, :func:`fra_surface_limits`,
    :func:`bane_nor_joint_dip_limit`).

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
    carries its label (:func:`status_label`) in :meth:`Assessment.table`.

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
    lam = float(check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True))
    alpha = float(check("sagitta", sagitta, "m", 0.0,
                        hint="The defect is a dip (downwards, α ≥ 0); a bump is beyond the model."))
    V = float(check("speed", speed, "m/s", 0.0, _SPEED_MAX_KMH * _KMH * (1 + 1e-12), low_open=True,
                    hint="assess compares the defect with EN 13848-5 and Bane NOR, whose tables end at 300 km/h, "
                         "and the dynamics need V > 0."))
    zeta = float(check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True))
    if track_class is not None:
        track_class = _track_class(track_class)
    order = _order(order)
    vehicle_name, Q, m_nsm, q_source, m_source = _vehicle(case, vehicle)
    semi, curve_values = _semi_static(Q, curve)
    h, m_track = case.h_track, case.m_track
    moving = m_nsm + m_track
    period = float(track.natural_period(h, m_nsm, m_track))
    n = float(_frequency_ratio(lam, V, period))
    scale = h * m_nsm / moving
    top, low, track_top = _point_spectrum(n, zeta, m_nsm / moving)
    p_max, p_min = alpha * scale * top, alpha * scale * low
    wheel = wheel_force_limit(V, Q)
    # allowable_sagitta(lam, V, Q, h, m_nsm, m_track, wheel, semi, zeta), from the spectrum at hand
    per, unloading = scale * top, -scale * low
    parts = _allowable(np.asarray(per), np.asarray(unloading), wheel.value - (Q + semi), Q + semi)
    allowed = AllowableSagitta(*(float(v) for v in parts[:3]), parts[3].item(), float(per), "contact")

    lift_limit = LimitValue(Q + semi, "N", "static and semi-static load Q + Q_I", "model", _LIFT_SOURCE,
                            "the contact force may fall by Q + Q_I at most")
    by_force = allowed.governed_by != GOVERNED_BY[1]
    allowed_limit = LimitValue(
        allowed.sagitta, "m", "allowable sagitta of the dip", wheel.status if by_force else "model",
        f"railnb.limits.allowable_sagitta, governed by {allowed.governed_by}: "
        + (wheel.source if by_force else _LIFT_SOURCE),
        f"λ = {lam:g} m at V = {V / _KMH:.4g} km/h; governed by {allowed.governed_by}")
    criteria = [
        compare(WHEEL_FORCE, "largest contact force over the passage, Q + Q_I + P_max", Q + semi + p_max, wheel),
        compare(LIFT_OFF, "largest fall of the contact force over the passage, −P_min", -p_min, lift_limit),
        compare(ALLOWABLE, "sagitta α", alpha, allowed_limit),
        compare("EN 13848-5 D1 immediate action limit", "D1 mean-to-peak value", d1_mean_to_peak(lam, alpha, order),
                en13848_d1_limit(V)),
    ]
    if track_class is not None:
        for name, lim in fra_surface_limits(track_class).items():
            criteria.append(compare(f"{lim.rows[0].rule} class {track_class}, {name} chord",
                                    f"{name} chord mid-ordinate", chord_midordinate(lam, alpha, FRA_CHORDS[name]), lim))
    if insulated_joint:
        criteria.append(compare("Bane NOR insulated-joint dip, 1 m base", "1 m chord mid-ordinate",
                                chord_midordinate(lam, alpha, 1.0), bane_nor_joint_dip_limit(V)))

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
    d2 = float(d2_mean_to_peak(lam, alpha, order))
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
