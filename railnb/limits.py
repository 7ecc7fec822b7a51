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

from . import _bandpass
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
    "check_track_class",
    "check_order",
    "LONGEST_WAVELENGTH",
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


def check_track_class(track_class) -> int:
    """``track_class`` as an int, or a ValueError that lists the FRA classes.

    Examples
    --------
    >>> check_track_class(4)
    4
    """
    return _track_class(track_class)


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
#: The longest wavelength the band filters are evaluated for. [m]
LONGEST_WAVELENGTH = 500.0
_BAND_LAMBDA_MAX = LONGEST_WAVELENGTH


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


def check_order(order) -> int:
    """The Butterworth order per band edge, 1–8, or a ValueError.

    Examples
    --------
    >>> check_order(4)
    4
    """
    return _order(order)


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
