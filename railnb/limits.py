r"""Limits from the standards, as one table, and the geometry that compares a cosine dip with them.

An engineer who finds a dip asks whether it is acceptable at the line speed. This module
holds the limits as data — :data:`LIMITS`, one frozen row per value, each with its unit,
what it applies to, its source, where it was read and its status — and the geometry that
turns a cosine dip of wavelength λ and sagitta α into the quantities those limits are
written in: a chord mid-ordinate (FRA, Bane NOR) and a band-pass filtered
mean-to-peak value (EN 13848-5). Every function reads the table; every limit leaves the
module as a :class:`LimitValue` that carries its status and source.

Status
------
Every value carries one (:data:`STATUSES`), and it goes with the value wherever railnb shows
it (:func:`status_label`):

* ``"verified"`` — read in a public copy of the rule itself (the Code of Federal
  Regulations, Bane NOR's technical regulations).
* ``"secondary"`` — read in a named secondary source (title and address in the row's
  ``read_in``), not in the rule itself: check against the standard.
* ``"unsourced"`` — railnb has it from its own notes only; no copy of the rule and no
  secondary source was found that prints it: check against the standard before relying
  on it (today EN 13848-5's immediate action limits, EN 13848-1's wavelength bands and
  EN 14363's 90 kN + Q₀ with its caps).
* ``"illustrative"`` — a typical value chosen by railnb, not a rule's.
* ``"model"`` (criteria only, :data:`CRITERION_STATUSES`) — a bound railnb's model sets
  itself, such as the wheel lifting off the rail.

What "acceptable" means
-----------------------
Each rule limits at its own level (:attr:`Limit.level`): 49 CFR 213 is FRA's minimum safety
standard (beyond it the track owner must act, 213.5, or the segment is reclassified,
213.9(b)); EN 13848-5's values here are immediate action limits (beyond them measures such
as a speed restriction are taken at once; the definitions are those of TSI INF, Regulation
(EU) 1299/2014, Appendix S); Bane NOR's joint tolerance is a maintenance limit; EN 14363's
force limit is an acceptance limit of a vehicle's test run. A dip below all of them is
acceptable at those levels — not "needs no maintenance".

The dip and its sign
--------------------
The dip is the paper's cosine of full depth α (the sagitta) over one wavelength, in
otherwise straight track, downwards positive (symbols as in ``railnb/data/glossary.md``):

.. math:: \eta(x) = \frac{\alpha}{2}\left(1 - \cos\frac{2\pi x}{\lambda}\right),
          \quad 0 \le x \le \lambda, \qquad \eta = 0 \text{ elsewhere.}

Chord mid-ordinate
------------------
A chord of length L_c whose middle is at x measures the mid-ordinate

.. math:: m(x) = \eta(x) - \tfrac{1}{2}\left[\eta(x - L_c/2) + \eta(x + L_c/2)\right],

positive when the rail lies below the chord — the sign of 49 CFR 213.65, "profile
deviation ... (down is positive, up is negative)". Its largest magnitude over every
position of the chord (213.331 places "the midpoint of the specified chord at the point
of maximum measurement") is, derived in :func:`chord_midordinate`,

.. math:: \max_x |m| = \alpha \quad (\lambda \le L_c), \qquad
          \frac{\alpha}{2}\left(1 - \cos\frac{\pi L_c}{\lambda}\right) \quad (\lambda > L_c),

always reached with the chord centred on the dip, and always downwards.

Crosslevel: a dip on one rail
-----------------------------
A dip in one rail only tilts the track: the crosslevel there changes by the dip's depth,
whatever its wavelength, and two points a base L apart differ in crosslevel (warp) by
:func:`crosslevel_difference`, α for λ ≤ 2L and α sin(πL/λ) beyond. FRA limits both
(213.63(a), 213.331(a)): ``rails="one"`` checks them, ``rails="both"`` (the dip in both
rails, the paper's) the profile only.

Longitudinal level in a wavelength band
---------------------------------------
A recording car reports longitudinal level filtered to a band of EN 13848-1 — D1
3–25 m, D2 25–70 m — and EN 13848-5 limits the isolated defect as a mean-to-peak
value. How the band is filtered was not read anywhere: its order, the response at the
band's edges and whether it runs once (causal) or forward and backward (zero phase) are
railnb's reading (:class:`railnb._bandpass.Reading`). railnb's own reading, the closed form
of :func:`band_mean_to_peak`, is a zero-phase Butterworth of order 4 per edge, −6 dB at
the band's edges (:data:`RAILNB_READING`); the plausible readings (:data:`PLAUSIBLE_READINGS`:
orders 2–8, −3 or −6 dB at the edges, zero phase or causal) give D1 values that differ by
up to tens of per cent (a 20 m dip: 0.29–0.44 α; 25 m: 0.19–0.35 α; :func:`band_readings`).
Until the standard's filter is established from a source railnb can name, a verdict takes
the strictest of them (``convention="strictest"``, :func:`strictest_band_value`) and shows
the spread; every D1 value is labelled "railnb's reading of the filter".

What the table does not hold
----------------------------
* EN 13848-5 alert and intervention limits (ranges in an annex): no public copy found.
* The RSSB GMRT2141 P2 limit: the four values usually quoted with it (M_t = 245 kg,
  K_t = 150 MN/m, C_t = 55.5 kN·s/m, 2α = 0.02 rad for 322 kN) give 430–460 kN together in
  :func:`railnb.methods.jenkins_p2`: at least one is quoted wrong; not used until a source
  resolves it.
* 49 CFR 213.331(c) (three or more deviations within five chord lengths) and the footnotes
  on jointed track with staggered joints: rules for repeated defects, not for an isolated
  dip. 213.63(a)'s runoff at the end of a raise, and reverse elevation on curves (it needs
  the curve's superelevation, which railnb does not take): not checked.

References
----------
.. [1] 49 CFR 213.63 (track surface, classes 1–5), as amended at 78 FR 16101, Mar. 13,
   2013, https://www.ecfr.gov/current/title-49/subtitle-B/chapter-II/part-213/subpart-C/section-213.63,
   read in the eCFR text mirrored in the GitHub repository AlextheYounga/ecfr
   (``part-213-Track-Safety-Standards/subpart-C-Track-Geometry/section-213.63.md``).
.. [2] 49 CFR 213.9 (classes of track: operating speed limits, and reclassification in
   (b)), https://www.ecfr.gov/current/title-49/subtitle-B/chapter-II/part-213/subpart-A/section-213.9,
   read in the same mirror.
.. [3] 49 CFR 213.331 (track surface, classes 6–9), 78 FR 16106, Mar. 13, 2013, and 213.307
   (classes 6–9: operating speed limits),
   https://www.ecfr.gov/current/title-49/subtitle-B/chapter-II/part-213/subpart-G,
   read in the same mirror (``subpart-G-Train-Operations-Track-Classes-6-Higher/``).
.. [4] 49 CFR 213.65 (combined alinement and surface): the sign convention "down is
   positive", https://www.ecfr.gov/current/title-49/subtitle-B/chapter-II/part-213/subpart-C/section-213.65.
.. [5] EN 13848-5:2008+A1:2010, *Railway applications — Track — Track geometry quality —
   Part 5: Geometric quality levels*: the D1 immediate action limits (unsourced: neither
   the standard nor a secondary source that prints them was read). EN 13848-1, *Part 1:
   Characterisation of track geometry*: the wavelength bands D1 3–25 m, D2 25–70 m, D3
   70–150 m (unsourced, likewise).
.. [6] Commission Regulation (EU) No 1299/2014 (TSI "infrastructure"), Appendix S: the
   definitions of the alert, intervention and immediate action limits.
.. [7] EN 14363 / UIC 518: Q_max,lim = 90 kN + Q₀ with the speed-band caps (unsourced).
   That the vertical wheel force Q is evaluated low-passed at 20 Hz as the 99.85 % value
   of a test run: UIC 518's test table as reproduced on
   https://www.gensys.se/course/UIC518_tests.html (secondary).
.. [8] Bane NOR, Teknisk regelverk, "TABELL: Toleranser for høydefeil på kjøreflaten
   isolerte skjøter - målebasis = 1 m" (maintenance limits, unloaded track),
   https://trv.banenor.no/wiki/TABELL:Toleranser_for_høydefeil_på_kjøreflaten_isolerte_skjøter,
   and the quality classes Q0–Q5 of "Overbygning/Vedlikehold/Sporets geometri, beliggenhet
   og kvalitet", https://trv.banenor.no/wiki/531/4 (verified).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy import constants

from . import _bandpass
from ._bandpass import Reading
from ._validation import as_output, check

__all__ = [
    "Limit",
    "LimitValue",
    "Criterion",
    "LIMITS",
    "BANDS",
    "BAND_SOURCE",
    "FRA_CHORDS",
    "FRA_BASES",
    "FRA_CLASSES",
    "RAILS",
    "TRAFFIC",
    "STATUSES",
    "CRITERION_STATUSES",
    "LEVELS",
    "Reading",
    "RAILNB_READING",
    "PLAUSIBLE_READINGS",
    "limits_table",
    "fra_surface_limit",
    "fra_surface_limits",
    "fra_limits",
    "fra_class_speed",
    "fra_quantity",
    "highest_fra_class",
    "curve_cant_deficiency",
    "en13848_d1_limit",
    "wheel_force_limit",
    "bane_nor_joint_dip_limit",
    "chord_midordinate",
    "chord_allowable_sagitta",
    "crosslevel_difference",
    "filtered_dip",
    "band_mean_to_peak",
    "band_readings",
    "BandValue",
    "strictest_band_value",
    "d1_mean_to_peak",
    "d2_mean_to_peak",
    "D1_TABLE_FILE",
    "tabled_d1_factor",
    "fra_criterion_name",
    "fra_allowable_sagitta",
    "en13848_allowable_sagitta",
    "bane_nor_allowable_sagitta",
    "compare",
    "geometry_checks",
    "status_label",
    "check_track_class",
    "check_order",
    "check_rails",
    "check_traffic",
    "LONGEST_WAVELENGTH",
]

#: The statuses a limit can have (see the module docstring).
STATUSES = ("verified", "secondary", "unsourced", "illustrative")
#: The statuses a criterion of :func:`railnb.assessment.assess` can have: a limit's, or
#: ``"model"`` for a bound that railnb's model sets itself (the wheel lifting off the rail).
CRITERION_STATUSES = (*STATUSES, "model")
_LABELS = {
    "verified": "verified",
    "secondary": "secondary: check against the standard",
    "unsourced": "unsourced: railnb's notes only, no source found; check against the standard",
    "illustrative": "illustrative: a typical value, not a standard's",
    "model": "model: railnb's model, not a standard's limit",
}
_RANK = ("verified", "secondary", "illustrative", "unsourced")


def status_label(status) -> str:
    """The status as it must be shown beside a value: one that is not verified never goes without it.

    Examples
    --------
    >>> status_label("secondary")
    'secondary: check against the standard'
    >>> status_label("unsourced")
    "unsourced: railnb's notes only, no source found; check against the standard"
    """
    try:
        return _LABELS[status]
    except (KeyError, TypeError):
        raise ValueError(f"status must be one of {CRITERION_STATUSES}; got {status!r}") from None


def _weakest(statuses):
    """The least certain of ``statuses`` (verified < secondary < illustrative < unsourced)."""
    return max(statuses, key=_RANK.index)


_IN = constants.inch  # 0.0254 m
_FT = constants.foot  # 0.3048 m
_MPH = constants.mph  # 0.44704 m/s
_KMH = constants.kmh  # 1/3.6 m/s

#: The chords of 49 CFR 213.63 and 213.331: 31, 62 and 124 ft. [m]
FRA_CHORDS = {"31 ft": 31 * _FT, "62 ft": 62 * _FT, "124 ft": 124 * _FT}
#: The bases of FRA's crosslevel differences: the warp within 62 ft and the short warp
#: within 10 ft. [m]
FRA_BASES = {"62 ft": 62 * _FT, "10 ft": 10 * _FT}
#: FRA track classes with surface limits: 1–5 (213.63), 6–9 (213.331).
FRA_CLASSES = tuple(range(1, 10))
#: Where the dip is: in both rails (the paper's dip: the profile only) or in one rail (a
#: crosslevel error too).
RAILS = ("both", "one")
#: The traffic whose FRA class speed applies (49 CFR 213.9).
TRAFFIC = ("passenger", "freight")
#: The cant deficiency above which FRA's tables (b) apply: "a qualified cant deficiency,
#: Eu, of more than 5 inches". [m]
FRA_HIGH_CANT_DEFICIENCY = 5 * _IN

#: What passing a rule's limit means (:attr:`Limit.level`): each rule limits at its own level.
LEVELS = {
    "49 CFR 213": "FRA minimum safety standard: beyond it the track owner must act (213.5) or the "
                  "segment is reclassified (213.9(b))",
    "EN 13848-5": "immediate action limit (definition: TSI INF, Regulation (EU) 1299/2014, Appendix S)",
    "EN 14363": "acceptance limit of a vehicle's on-track test, applied to the model's force as a yardstick",
    "Bane NOR": "maintenance limit, unloaded track",
    "model": "the model's own bound: beyond it the model does not predict",
}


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
        Unit of ``value`` ("m", "N" or "m/s").
    status : str
        One of :data:`STATUSES`.
    source : str
        Document and section.
    read_in : str
        Where the value was read (for a secondary value: the secondary source, named).
    printed : str
        The value as the rule prints it ("2 1/4 in", "20 mm").
    track_class : int or None
        FRA class (1–9), if the row applies to one.
    chord : float or None
        Chord, measuring base or distance between two points the value applies to. [m]
    speed_band : tuple of float or None
        (low, high] speeds the row applies to, low exclusive (−inf for "up to"),
        high inclusive (inf for "above"). [m/s]
    band : str
        Wavelength band ("D1" ...), if any.
    condition : str
        A further condition ("" for the general case).
    note : str
        Anything a user must know to apply the value.
    level : str
        What passing the limit means (:data:`LEVELS`).
    reading : str
        How railnb applies the row where the rule's text leaves it open ("" if it does not).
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
    level: str = ""
    reading: str = ""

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
            parts.append(f"{self.chord:.4g} m chord" if self.quantity == _PROFILE
                         else f"{self.chord:.4g} m apart" if self.rule.startswith("49 CFR")
                         else f"{self.chord:g} m base")
        if self.band:
            parts.append(f"band {self.band}")
        if self.speed_band is not None:
            parts.append(_speed_band_text(self.speed_band))
        if self.condition:
            parts.append(self.condition)
        return ", ".join(parts)

    @property
    def label(self) -> str:
        """The status as shown beside the value, with railnb's reading where it has one."""
        return status_label(self.status) + (f"; {self.reading}" if self.reading else "")


@dataclass(frozen=True)
class LimitValue:
    """A limit as it leaves the module: the value with its unit, status, source and level.

    ``value`` is a float for scalar input and an array for array input. ``float()``
    works on scalars. A value that is not verified keeps its label: :attr:`label` says so.
    """

    value: object
    unit: str
    quantity: str
    status: str
    source: str
    applies_to: str
    rows: tuple = field(default=(), repr=False)
    level: str = ""
    reading: str = ""

    def __float__(self):
        return float(self.value)

    @property
    def label(self) -> str:
        """The status as shown beside the value ("secondary: check against the standard"),
        with railnb's reading where it has one."""
        return status_label(self.status) + (f"; {self.reading}" if self.reading else "")


class Criterion(NamedTuple):
    """One criterion checked: the value, its limit, the margin and the verdict, and on what."""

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
    #: One of :data:`CRITERION_STATUSES` (show it with :func:`status_label`).
    status: str
    #: Where the limit comes from.
    source: str
    #: What the limit applies to.
    applies_to: str
    #: What passing means: the rule's level (:data:`LEVELS`).
    level: str = ""
    #: How railnb read the rule, or computed the value, where that is railnb's choice.
    reading: str = ""
    #: The wheel the criterion is checked on, in a curve ("outer wheel", "inner wheel"; ""
    #: where it does not depend on the wheel).
    wheel: str = ""
    #: Which model gave the value, and why ("" for geometry).
    model: str = ""
    #: The sagitta at which this criterion reaches its limit, for this dip's wavelength and
    #: speed (NaN for a criterion that is not about the dip's depth). [m]
    allowable_sagitta: float = float("nan")

    @property
    def label(self) -> str:
        """The status as shown beside the value, with railnb's reading where it has one."""
        return status_label(self.status) + (f"; {self.reading}" if self.reading else "")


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
_FRA_9 = "49 CFR 213.9(a), classes of track: operating speed limits"
_FRA_307 = "49 CFR 213.307(a), classes of track 6–9: operating speed limits [78 FR 16104, Mar. 13, 2013]"
_ECFR = ("eCFR, www.ecfr.gov title 49 part 213, read in its text mirrored in GitHub AlextheYounga/ecfr "
         "(part-213 section files)")
_PROFILE = "deviation from uniform profile on either rail at the mid-ordinate of the chord"
_CROSSLEVEL = "deviation from zero crosslevel at any point on tangent"
_WARP = "difference in crosslevel between any two points less than the distance apart"
_SPEED = "maximum allowable operating speed"
_HIGH_EU = "qualified cant deficiency Eu > 5 in"
_EN = "EN 13848-5:2008+A1:2010, immediate action limit, longitudinal level, isolated defect, D1"
_EN_READ = ("unsourced: railnb's notes; neither the standard's table nor a secondary source that prints "
            "it was read")
_EN14363 = "EN 14363 / UIC 518, maximum vertical wheel force Q_max,lim = 90 kN + Q0, capped by speed"
_EN14363_READ = ("unsourced: railnb's notes; neither the standard nor a secondary source that prints the "
                 "values was read")
_BANE = ("Bane NOR Teknisk regelverk, TABELL: Toleranser for høydefeil på kjøreflaten "
         "isolerte skjøter - målebasis = 1 m (vedlikeholdsgrense)")
_BANE_READ = "https://trv.banenor.no/wiki/TABELL:Toleranser_for_høydefeil_på_kjøreflaten_isolerte_skjøter"
_BANE_READING = "railnb's reading: the 1 m measuring base taken as a 1 m chord mid-ordinate"
_FRA_LEVEL, _EN_LEVEL, _EN14363_LEVEL, _BANE_LEVEL = (LEVELS[k] for k in ("49 CFR 213", "EN 13848-5", "EN 14363",
                                                                          "Bane NOR"))


def _inches(printed):
    """'2 1/4' → 2.25."""
    whole, _, fraction = printed.partition(" ")
    if "/" in whole:
        whole, fraction = "0", whole
    value = float(whole)
    if fraction:
        top, bottom = fraction.split("/")
        value += int(top) / int(bottom)
    return value


_rows = []


def _fra(rows, rule, quantity, source, classes, printed, *, chord=None, condition="", note=""):
    """Append FRA rows of one quantity, one per class, from the inches as printed."""
    for cls, text in zip(classes, printed):
        rows.append(Limit(rule, quantity, _inches(text) * _IN, "m", "verified", source, _ECFR, f"{text} in",
                           track_class=cls, chord=chord, condition=condition, note=note, level=_FRA_LEVEL))


_C15, _C69 = (1, 2, 3, 4, 5), (6, 7, 8, 9)
_UNIFORMITY = "uniformity: the midpoint of the chord at the point of maximum measurement (213.331, footnote 1)"
# 213.63(a): profile on a 62-ft chord; crosslevel on tangent; difference in crosslevel within 62 ft.
_fra(_rows, "49 CFR 213.63", _PROFILE, _FRA_63, _C15, ("3", "2 3/4", "2 1/4", "2", "1 1/4"), chord=FRA_CHORDS["62 ft"])
_fra(_rows, "49 CFR 213.63", _CROSSLEVEL, _FRA_63, _C15, ("3", "2", "1 3/4", "1 1/4", "1"), condition="on tangent")
_fra(_rows, "49 CFR 213.63", _WARP, _FRA_63, _C15, ("3", "2 1/4", "2", "1 3/4", "1 1/2"), chord=FRA_BASES["62 ft"])
# 213.63(b), Eu > 5 in: 31-ft chord (classes 3–5); 62-ft chord; short warp within 10 ft.
_fra(_rows, "49 CFR 213.63", _PROFILE, _FRA_63B, (3, 4, 5), ("1", "1", "1"), chord=FRA_CHORDS["31 ft"], condition=_HIGH_EU)
_fra(_rows, "49 CFR 213.63", _PROFILE, _FRA_63B, _C15, ("2 1/4", "2 1/4", "1 3/4", "1 1/4", "1"), chord=FRA_CHORDS["62 ft"],
     condition=_HIGH_EU)
_fra(_rows, "49 CFR 213.63", _WARP, _FRA_63B, _C15, ("2", "2", "1 3/4", "1 3/4", "1 1/2"), chord=FRA_BASES["10 ft"],
     condition=_HIGH_EU, note="short warp")
# 213.331(a): profile on 31-, 62- and 124-ft chords; crosslevel on tangent; within 62 ft; short warp on curves.
for _name, _printed in (("31 ft", ("1", "1", "3/4", "1/2")), ("62 ft", ("1", "1", "1", "3/4")),
                        ("124 ft", ("1 3/4", "1 1/2", "1 1/4", "1"))):
    _fra(_rows, "49 CFR 213.331", _PROFILE, _FRA_331, _C69, _printed, chord=FRA_CHORDS[_name], note=_UNIFORMITY)
_fra(_rows, "49 CFR 213.331", _CROSSLEVEL, _FRA_331, _C69, ("1", "1", "1", "1"), condition="on tangent")
_fra(_rows, "49 CFR 213.331", _WARP, _FRA_331, _C69, ("1 1/2", "1 1/2", "1 1/4", "1"), chord=FRA_BASES["62 ft"])
_fra(_rows, "49 CFR 213.331", _WARP, _FRA_331, _C69, ("1 1/4", "1 1/8", "1", "3/4"), chord=FRA_BASES["10 ft"],
     condition="on curved track", note="short warp")
# 213.331(b), Eu > 5 in: short warp (class 8: 3/4 in above Eu = 7 in, footnote 1); 124-ft chord.
_fra(_rows, "49 CFR 213.331", _WARP, _FRA_331B, _C69, ("1 1/4", "1", "1", "3/4"), chord=FRA_BASES["10 ft"],
     condition=_HIGH_EU, note="short warp")
_fra(_rows, "49 CFR 213.331", _WARP, _FRA_331B, (8,), ("3/4",), chord=FRA_BASES["10 ft"],
     condition="qualified cant deficiency Eu > 7 in", note="short warp (213.331(b), footnote 1)")
_fra(_rows, "49 CFR 213.331", _PROFILE, _FRA_331B, _C69, ("1 1/2", "1 1/4", "1 1/4", "1"), chord=FRA_CHORDS["124 ft"],
     condition=_HIGH_EU, note=_UNIFORMITY)
# 213.9(a) and 213.307(a): the classes' maximum speeds.
for _cls, _freight, _passenger in zip(_C15, (10, 25, 40, 60, 80), (15, 30, 60, 80, 90)):
    for _traffic, _mph in (("freight", _freight), ("passenger", _passenger)):
        _rows.append(Limit("49 CFR 213.9", _SPEED, _mph * _MPH, "m/s", "verified", _FRA_9, _ECFR, f"{_mph} mph",
                           track_class=_cls, condition=f"{_traffic} trains", level=_FRA_LEVEL))
for _cls, _mph in zip(_C69, (110, 125, 160, 220)):
    _rows.append(Limit("49 CFR 213.307", _SPEED, _mph * _MPH, "m/s", "verified", _FRA_307, _ECFR, f"{_mph} mph",
                       track_class=_cls, condition="trains",
                       note="freight at passenger train speeds only under footnote 1's conditions; above 125 mph "
                            "only with FRA's regulatory approval (footnote 2)", level=_FRA_LEVEL))
# EN 13848-5, D1 immediate action limits, mean to peak.
for _low, _high, _mm in ((None, 80, 28), (80, 120, 26), (120, 160, 23), (160, 230, 20), (230, 300, 16)):
    _rows.append(Limit("EN 13848-5", "longitudinal level, isolated defect, mean to peak", _mm * 1e-3, "m",
                       "unsourced", _EN, _EN_READ, f"{_mm} mm", speed_band=_kmh_band(_low, _high), band="D1",
                       condition="immediate action limit",
                       note="D1 = 3 m < λ ≤ 25 m (EN 13848-1, unsourced); the filter is railnb's reading",
                       level=_EN_LEVEL))
# EN 14363 / UIC 518: 90 kN + Q0, capped at 200/190/180/170/160 kN.
_rows.append(Limit("EN 14363", "vertical wheel force Q, increment over the static load Q0", 90e3, "N",
                   "unsourced", _EN14363, _EN14363_READ, "90 kN + Q0",
                   note="Q low-passed at 20 Hz, 99.85 % value of a test run: UIC 518's test table as reproduced "
                        "on https://www.gensys.se/course/UIC518_tests.html (secondary)", level=_EN14363_LEVEL))
for _low, _high, _kn in ((None, 160, 200), (160, 200, 190), (200, 250, 180), (250, 300, 170), (300, None, 160)):
    _rows.append(Limit("EN 14363", "vertical wheel force Q, cap by speed", _kn * 1e3, "N", "unsourced",
                       _EN14363, _EN14363_READ, f"{_kn} kN", speed_band=_kmh_band(_low, _high),
                       level=_EN14363_LEVEL))
# Bane NOR: running-surface dip at insulated joints, 1 m base, by quality class.
for _q, _low, _high, _mm, _printed in (("Q0", 230, 300, 0.5, "± 0,5 mm"), ("Q1", 160, 230, 0.5, "± 0,5 mm"),
                                       ("Q2", 120, 160, 0.5, "± 0,5 mm"), ("Q3", 80, 120, 1.0, "± 1,0 mm"),
                                       ("Q4", 40, 80, 1.2, "± 1,2 mm"), ("Q5", None, 40, 2.0, "± 2,0 mm")):
    _rows.append(Limit("Bane NOR", "height error of the running surface at insulated joints", _mm * 1e-3,
                       "m", "verified", _BANE, _BANE_READ, _printed, chord=1.0,
                       speed_band=_kmh_band(_low, _high), condition=f"quality class {_q}",
                       note="maintenance limit, measured on unloaded track with a 1 m base", level=_BANE_LEVEL,
                       reading=_BANE_READING))

#: Every limit railnb knows, one frozen row per value (:class:`Limit`).
LIMITS = tuple(_rows)
del _rows, _fra

#: The wavelength bands of EN 13848-1 for longitudinal level, (shortest, longest) [m]
#: (unsourced: :data:`BAND_SOURCE`).
BANDS = {"D1": (3.0, 25.0), "D2": (25.0, 70.0), "D3": (70.0, 150.0)}
#: Where :data:`BANDS` come from, and their status.
BAND_SOURCE = ("EN 13848-1, Part 1: Characterisation of track geometry: the wavelength bands of longitudinal "
               "level (unsourced: railnb's notes; neither the standard nor a secondary source was read)")


def limits_table(rule=None):
    """The rows of :data:`LIMITS`, all or one rule's, as a list of dicts (for a table or CSV).

    Parameters
    ----------
    rule : str, optional
        "49 CFR 213.63", "49 CFR 213.331", "49 CFR 213.9", "49 CFR 213.307", "EN 13848-5",
        "EN 14363" or "Bane NOR".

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
         "applies_to": r.applies_to, "status": r.status, "label": r.label, "source": r.source,
         "read_in": r.read_in, "level": r.level, "note": r.note}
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


def check_rails(rails) -> str:
    """``rails`` checked: "both" (the dip in both rails) or "one" (in one rail only).

    Examples
    --------
    >>> check_rails("one")
    'one'
    """
    if not isinstance(rails, str) or rails not in RAILS:
        raise ValueError(f"rails must be one of {RAILS} ('one': a dip in one rail is a crosslevel error too); "
                         f"got {rails!r}")
    return rails


def check_traffic(traffic) -> str:
    """``traffic`` checked: "passenger" or "freight" (49 CFR 213.9's two speed columns).

    Examples
    --------
    >>> check_traffic("freight")
    'freight'
    """
    if not isinstance(traffic, str) or traffic not in TRAFFIC:
        raise ValueError(f"traffic must be one of {TRAFFIC} (49 CFR 213.9 gives a class speed for each); "
                         f"got {traffic!r}")
    return traffic


def _chord_name(chord):
    for name, length in FRA_CHORDS.items():
        if abs(chord - length) < 1e-3:
            return name
    return None


_SURFACE = (_PROFILE, _CROSSLEVEL, _WARP)


def _fra_select(track_class, curved, cant_deficiency):
    """The FRA surface rows of a class that apply, {(quantity, chord or base): row}: the
    general rows of paragraph (a) (those "on tangent" off a curve, those "on curved track"
    on one), replaced by paragraph (b)'s where the cant deficiency exceeds 5 in (and 7 in)."""
    high = cant_deficiency > FRA_HIGH_CANT_DEFICIENCY * (1 + 1e-12)
    very_high = cant_deficiency > 7 * _IN * (1 + 1e-12)
    rank = {"": 0, "on tangent": 0 if not curved else None, "on curved track": 0 if curved else None,
            _HIGH_EU: 1 if high else None, "qualified cant deficiency Eu > 7 in": 2 if very_high else None}
    chosen, ranks = {}, {}
    for r in LIMITS:
        if r.track_class != track_class or r.quantity not in _SURFACE:
            continue
        level = rank[r.condition]
        if level is None:
            continue
        key = (r.quantity, None if r.chord is None else round(r.chord, 6))
        if key not in chosen or level > ranks[key]:
            chosen[key], ranks[key] = r, level
    return chosen


def _fra_name(row):
    if row.quantity == _PROFILE:
        return f"{_chord_name(row.chord)} chord"
    if row.quantity == _CROSSLEVEL:
        return "crosslevel on tangent"
    feet = round(row.chord / _FT)
    return "short warp, 10 ft" if feet == 10 else f"crosslevel difference, {feet} ft"


def _as_limit_value(row: Limit) -> LimitValue:
    return LimitValue(row.value, row.unit, row.quantity, row.status, row.source, row.applies_to, (row,),
                      row.level, row.reading)


def fra_limits(track_class, *, rails="both", curved=False, cant_deficiency=0.0):
    """Every FRA surface limit that applies to a dip, by what it limits.

    A dip in both rails is a profile deviation (213.63, 213.331: "on either rail at the
    mid-ordinate of a … chord"). A dip in **one** rail is also a crosslevel error of its
    full depth: the deviation from zero crosslevel on tangent, the difference in crosslevel
    between two points less than 62 ft apart and, where the rules give one, the short warp
    within 10 ft (:func:`crosslevel_difference`).

    Parameters
    ----------
    track_class : int
        FRA class 1–9.
    rails : {"both", "one"}, optional
        The dip in both rails (the profile only) or in one rail. [-]
    curved : bool, optional
        The dip is in a curve: the tangent crosslevel row does not apply, 213.331(a)'s short
        warp on curved track does. [-]
    cant_deficiency : float, optional
        The curve's (qualified) cant deficiency Eu, ≥ 0; above 5 in (0.127 m) paragraph (b)
        replaces (a) where it gives a value (and above 7 in, 213.331(b)'s footnote for
        class 8). [m]

    Returns
    -------
    dict
        Name ("31 ft chord", "62 ft chord", "124 ft chord", "crosslevel on tangent",
        "crosslevel difference, 62 ft", "short warp, 10 ft") → :class:`LimitValue` [m],
        status "verified".

    Examples
    --------
    Class 4, a dip in one rail on tangent: the profile's 2 in, and crosslevel's 1¼ in and
    1¾ in:

    >>> {k: round(v.value / 0.0254, 3) for k, v in fra_limits(4, rails="one").items()}
    {'62 ft chord': 2.0, 'crosslevel on tangent': 1.25, 'crosslevel difference, 62 ft': 1.75}
    """
    track_class = _track_class(track_class)
    rails = check_rails(rails)
    cant = float(check("cant_deficiency", cant_deficiency, "m", 0.0))
    chosen = _fra_select(track_class, bool(curved), cant)
    order = [(_PROFILE, FRA_CHORDS[n]) for n in FRA_CHORDS] + [(_CROSSLEVEL, None)] + \
            [(_WARP, FRA_BASES[n]) for n in FRA_BASES]
    out = {}
    for quantity, length in order:
        if rails == "both" and quantity != _PROFILE:
            continue
        row = chosen.get((quantity, None if length is None else round(length, 6)))
        if row is not None:
            out[_fra_name(row)] = _as_limit_value(row)
    return out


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
    cant = 6 * _IN if high_cant_deficiency else 0.0
    return {name.removesuffix(" chord"): value
            for name, value in fra_limits(track_class, curved=bool(high_cant_deficiency), cant_deficiency=cant).items()}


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
    rows = fra_surface_limits(track_class, high_cant_deficiency)
    name = _chord_name(chord)
    if name not in rows:
        accepted = ", ".join(f"{n} ({FRA_CHORDS[n]:.4f} m)" for n in rows)
        raise ValueError(
            f"chord [m]: FRA class {track_class} has a surface limit for the chord(s) {accepted}; "
            f"got {chord:.6g}"
        )
    return rows[name]


def fra_class_speed(track_class, traffic="passenger"):
    """The maximum allowable operating speed of an FRA track class (49 CFR 213.9, 213.307).

    ==========  ================  ===================
    class       freight [mph]     passenger [mph]
    ==========  ================  ===================
    1–5         10, 25, 40, 60,   15, 30, 60, 80, 90
                80
    6–9         110, 125, 160, 220 (trains: freight at passenger speeds only under
                213.307's footnote 1)
    ==========  ================  ===================

    Parameters
    ----------
    track_class : int
        FRA class 1–9.
    traffic : {"passenger", "freight"}, optional
        Whose column of 213.9 (classes 6–9 have one for all trains). [-]

    Returns
    -------
    LimitValue
        The speed, status "verified". [m/s]

    Notes
    -----
    A class's geometry limits say nothing about a train faster than its class allows, and a
    segment that fails its class's limits is reclassified to the highest class whose limits
    it meets (213.9(b), 213.307(b)): :func:`railnb.assessment.allowable_speed`.

    Examples
    --------
    Freight on class 4: 60 mph, 96.6 km/h.

    >>> round(fra_class_speed(4, "freight").value * 3.6, 1)
    96.6
    """
    track_class = _track_class(track_class)
    traffic = check_traffic(traffic)
    condition = "trains" if track_class >= 6 else f"{traffic} trains"
    row = next(r for r in LIMITS if r.quantity == _SPEED and r.track_class == track_class and r.condition == condition)
    return _as_limit_value(row)


def highest_fra_class(wavelength, sagitta, up_to, *, rails="both", curved=False, cant_deficiency=0.0):
    """The highest FRA class, up to ``up_to``, whose surface limits a dip meets: the class the
    segment is reclassified to (49 CFR 213.9(b), 213.307(b)); None if not even class 1's.

    Parameters
    ----------
    wavelength, sagitta : float
        The dip. [m]
    up_to : int
        The track's class, 1–9.
    rails, curved, cant_deficiency
        As in :func:`fra_limits`.

    Returns
    -------
    int or None

    Examples
    --------
    A 40 m dip of 80 mm in both rails: class 4 allows 111 mm on its 62-ft chord, class 5 69 mm.

    >>> highest_fra_class(40.0, 0.080, 5), highest_fra_class(40.0, 0.080, 4)
    (4, 4)
    """
    up_to = _track_class(up_to)
    wavelength = float(check("wavelength", wavelength, "m", 0.0, low_open=True))
    sagitta = float(check("sagitta", sagitta, "m", 0.0))
    for cls in range(up_to, 0, -1):
        found = fra_limits(cls, rails=rails, curved=curved, cant_deficiency=cant_deficiency)
        if all(float(fra_quantity(name, wavelength, sagitta)[0]) <= float(lim.value) * (1 + 1e-12)
               for name, lim in found.items()):
            return cls
    return None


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
    status = _weakest(r.status for r in used)
    return LimitValue(as_output(values), rows[0].unit, quantity, status, rows[0].source, applies, used,
                      rows[0].level, rows[0].reading)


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
        The limit, status "unsourced" (railnb's notes only: neither the standard nor a
        secondary source that prints it was read). [m]

    Notes
    -----
    Compare it with :func:`d1_mean_to_peak` of the dip, not with the sagitta: the band
    filter changes what a recording car sees. The limits railnb has end at 300 km/h; above
    it there is none here, and a ``ValueError`` says so. An immediate action limit: passing
    it is not "no maintenance needed" (:data:`LEVELS`).

    Examples
    --------
    >>> lim = en13848_d1_limit(250 / 3.6)
    >>> round(lim.value * 1e3), lim.status
    (16, 'unsourced')
    """
    _, rows, index = _speed_rows("EN 13848-5", speed, "speed", 300.0)
    return _from_bands(rows, index, rows[0].quantity)


def wheel_force_limit(speed, static_load):
    r"""The EN 14363 / UIC 518 limit of the vertical wheel force.

    .. math:: Q_{max,lim} = \min\left(90\ \text{kN} + Q_0,\; Q_{cap}(V)\right)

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
        Q_max,lim, status "unsourced", broadcast over speed and static load. [N]

    Notes
    -----
    The limit is on the **wheel–rail contact force** (EN 14363 calls the vertical wheel
    force Q; railnb's Q is the static wheel load, EN 14363's Q₀) as measured in an on-track test,
    not on the force into the track. The measurement (low-passed at 20 Hz, the 99.85 % value
    of a test run) is UIC 518's test table as reproduced on
    https://www.gensys.se/course/UIC518_tests.html (secondary); the values 90 kN + Q₀ and the
    caps are unsourced (railnb's notes only). An acceptance limit of a vehicle's test run,
    which railnb applies to its model's force as a yardstick (:data:`LEVELS`).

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
    return LimitValue(as_output(value), "N", "vertical wheel-rail contact force (EN 14363's Q)",
                      _weakest((increment.status, cap.status)), increment.source,
                      "90 kN + Q0, capped: " + cap.applies_to, (increment, *cap.rows), increment.level)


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
    r"""Largest mid-ordinate of a chord slid over a cosine dip in straight track.

    .. math:: \max_x |m(x)| = \begin{cases} \alpha & \lambda \le L_c \\
              \dfrac{\alpha}{2}\left(1 - \cos\dfrac{\pi L_c}{\lambda}\right)
              & \lambda > L_c \end{cases}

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
    r"""The largest sagitta of a cosine dip whose chord mid-ordinate stays within a limit.

    .. math:: \alpha_{max} = \frac{m_{lim}}{f(\lambda, L_c)}, \qquad
              f = 1\ (\lambda \le L_c), \quad
              \tfrac{1}{2}(1 - \cos \pi L_c/\lambda)\ (\lambda > L_c)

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


def _warp_factor(wavelength, base):
    with np.errstate(divide="ignore"):
        return np.where(wavelength <= 2.0 * base, 1.0, np.sin(np.pi * base / wavelength))


def crosslevel_difference(wavelength, sagitta, base=FRA_BASES["62 ft"]):
    r"""Largest difference in crosslevel between two points less than ``base`` apart, for a
    cosine dip in one rail.

    .. math:: \max_{|x_1 - x_2| < L} |\eta(x_1) - \eta(x_2)| = \begin{cases} \alpha &
              \lambda \le 2L \\ \alpha \sin\dfrac{\pi L}{\lambda} & \lambda > 2L \end{cases}

    with η the dip (module docstring): with one rail dipped and the other straight, the
    crosslevel is η itself.

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ of the dip, > 0. [m]
    sagitta : array_like
        Sagitta α, ≥ 0. [m]
    base : array_like, optional
        The distance L within which two points are compared, > 0; default 62 ft
        (49 CFR 213.63's and 213.331's "less than 62 feet apart"; their short warp: 10 ft). [m]

    Returns
    -------
    float or ndarray
        The largest crosslevel difference. [m]

    Notes
    -----
    Derivation. With both points on the dip, η(x) − η(x + L) =
    −α sin(π(2x + L)/λ) sin(πL/λ), at most α sin(πL/λ) in magnitude, reached at
    x = (λ/2 − L)/2, which lies on the dip when λ ≥ 2L. With one point off the dip the
    difference is η at the other, which lies within L of the dip's end: at most
    α sin²(πL/λ) ≤ α sin(πL/λ) for λ > 2L, and α (the middle, λ/2 ≤ L from the end) for
    λ ≤ 2L. The branches meet at λ = 2L. ``tests/test_limits.py`` checks it against two
    points slid over the sampled dip. The deviation from zero crosslevel itself is α at
    any wavelength.

    Examples
    --------
    An 80 m dip of 10 mm in one rail: within 62 ft the crosslevel changes by 6.76 mm; a
    20 m dip changes it by its full depth.

    >>> round(crosslevel_difference(80.0, 0.010) * 1e3, 2), round(crosslevel_difference(20.0, 0.010) * 1e3, 2)
    (6.76, 10.0)
    """
    wavelength, sagitta = _dip(wavelength, sagitta)
    base = check("base", base, "m", 0.0, low_open=True)
    return as_output(sagitta * _warp_factor(wavelength, base))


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
    r"""The dip as a recording car reports it in a wavelength band: the filtered profile.

    .. math:: \eta_f(x) = \int_{-\infty}^{\infty} K(x - x')\,\eta(x')\,dx', \qquad
              \hat K(\nu) = \frac{1}{1 + (\nu_{long}/\nu)^{2N}}\;
              \frac{1}{1 + (\nu/\nu_{short})^{2N}}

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


def band_mean_to_peak(wavelength, sagitta, band="D1", order=4, *, reading=None):
    r"""Mean-to-peak value of the dip in a wavelength band, as a recording car reports it.

    .. math:: D = \max_x |\eta_f(x) - \bar\eta_f|, \qquad \bar\eta_f = 0

    with η_f the filtered dip of :func:`filtered_dip` (or of ``reading``'s filter).

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ of the dip, 0 < λ ≤ 500 m. [m]
    sagitta : array_like
        Sagitta α, ≥ 0. [m]
    band : {"D1", "D2", "D3"} or (float, float), optional
        See :func:`filtered_dip`. [m]
    order : int, optional
        Butterworth order per edge of the zero-phase −6 dB reading, 1–8 (default 4:
        railnb's reading, :data:`RAILNB_READING`). [-]
    reading : railnb._bandpass.Reading, optional
        Another reading of the band's filter (order, level at the edges, zero phase or
        causal); it replaces ``order``. [-]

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

    *The peak*: the largest |η_f| over the whole line. A zero-phase reading is evaluated in
    closed form (:mod:`railnb._bandpass`), its peak found on a grid of λ_short/40 and
    refined by a golden-section search; a causal reading on the finely sampled dip
    (:func:`railnb._bandpass.sampled_peak`, within 2e-4). For dips up to about 1.15 times
    the band's longest wavelength (order 4, zero phase) it is the dip's middle, downwards;
    for longer dips the high-pass turns the flanks into upward lobes that are larger than
    the middle (for D1 from λ ≈ 28.7 m, for D2 from λ ≈ 81.5 m). Either way the magnitude
    is reported.

    Linear in α: D = α · D(λ, 1). The value is railnb's reading of the filter, never the
    standard's own (module docstring).

    Examples
    --------
    A 10 mm dip of 5, 10 and 40 m in D1, and the 20 m dip through a causal order-2 filter
    with its edges at −3 dB:

    >>> [round(float(d) * 1e3, 2) for d in band_mean_to_peak([5.0, 10.0, 40.0], 0.010)]
    [7.76, 6.06, 0.44]
    >>> round(band_mean_to_peak(20.0, 0.010, reading=Reading(2, "-3 dB", "causal")) * 1e3, 2)
    4.39
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True)
    sagitta = check("sagitta", sagitta, "m", 0.0)
    short, long = _band(band)
    reading = _reading(order, reading)
    return as_output(sagitta * _band_factor(wavelength, short, long, reading))


def _reading(order, reading):
    if reading is None:
        return Reading(_order(order), "-6 dB", "zero")
    return _bandpass.check_reading(reading)


def _band_factor(wavelength, short, long, reading):
    lam = np.asarray(wavelength, dtype=float)
    unique, inverse = np.unique(lam.ravel(), return_inverse=True)
    if reading.phase == "zero" and reading.edge == "-6 dB":  # the closed form: railnb's reading, any order
        peak = _band_peak(unique.tobytes(), float(short), float(long), reading.order)
    else:  # the dip through the filter in the frequency domain (railnb._bandpass.reading_peaks)
        peak = _readings_peak(unique.tobytes(), float(short), float(long), (reading,))[0]
    return peak[inverse].reshape(lam.shape)


@lru_cache(maxsize=512)
def _band_peak(wavelengths: bytes, short, long, order):
    """D(λ, α = 1) for the sorted unique wavelengths packed in ``wavelengths``, kept: a
    dashboard asks again for the same grid and the same defect (a search over the whole
    line, 10–20 ms for one λ, ~1 ms per λ for a grid of them)."""
    peak = _bandpass.peak(np.frombuffer(wavelengths, dtype=float), short, long, order)[0]
    peak.setflags(write=False)
    return peak


@lru_cache(maxsize=2048)
def _readings_peak(wavelengths: bytes, short, long, readings):
    """D(λ, α = 1) for each of ``readings`` (rows) and the unique wavelengths packed in
    ``wavelengths`` (columns), one FFT per wavelength for all readings, kept as above."""
    lam = np.frombuffer(wavelengths, dtype=float)
    peak = np.array([_bandpass.reading_peaks(x, short, long, readings) for x in lam]).T.reshape(len(readings),
                                                                                              lam.size)
    peak.setflags(write=False)
    return peak


#: railnb's own reading of a band's filter: zero phase, Butterworth order 4 per edge, −6 dB
#: at the band's edges — the closed form of :func:`band_mean_to_peak`.
RAILNB_READING = Reading(4, "-6 dB", "zero")
#: The readings of a band's filter a verdict considers until the standard's is established
#: from a source railnb can name: Butterworth orders 2–8 per edge, −6 or −3 dB at the edges,
#: zero phase or causal (28 in all).
PLAUSIBLE_READINGS = tuple(Reading(o, e, p) for p in _bandpass.PHASES for e in _bandpass.EDGES for o in range(2, 9))
_STRICTEST = "strictest"
_CONVENTION_HINT = ("convention must be 'strictest' (the largest value over railnb.limits.PLAUSIBLE_READINGS), "
                    "'railnb' (railnb.limits.RAILNB_READING) or a railnb._bandpass.Reading")


def band_readings(wavelength, band="D1", readings=PLAUSIBLE_READINGS):
    """D(λ, α = 1) of a cosine dip for each of ``readings`` of the band's filter. [-]

    All readings at once, in the frequency domain (:func:`railnb._bandpass.reading_peaks`: within
    2e-5 of a finely sampled dip, and of the closed form for railnb's own reading).

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, 0 < λ ≤ 500 m. [m]
    band : {"D1", "D2", "D3"} or (float, float), optional
        The band. [m]
    readings : sequence of railnb._bandpass.Reading, optional
        Default :data:`PLAUSIBLE_READINGS`. [-]

    Returns
    -------
    ndarray
        Shape (len(readings), *wavelength.shape): the mean-to-peak value per unit sagitta. [-]

    Examples
    --------
    A 20 m dip in D1: the plausible readings see 0.29–0.44 of its depth, railnb's 0.300.

    >>> d = band_readings(20.0)
    >>> round(float(d.min()), 2), round(float(d.max()), 2), round(float(band_mean_to_peak(20.0, 1.0)), 3)
    (0.29, 0.44, 0.3)
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True)
    short, long = _band(band)
    readings = tuple(_bandpass.check_reading(r) for r in readings)
    if not readings:
        raise ValueError("readings must hold at least one railnb._bandpass.Reading; got none")
    lam = np.asarray(wavelength, dtype=float)
    unique, inverse = np.unique(lam.ravel(), return_inverse=True)
    table = _readings_peak(unique.tobytes(), float(short), float(long), readings)
    return table[:, inverse].reshape((len(readings), *lam.shape))


class BandValue(NamedTuple):
    """A band's mean-to-peak value of a dip over several readings of its filter."""

    #: The largest value over the readings: the strictest. [m]
    value: object
    #: The reading that gives it (for array input: per point, an object array).
    reading: object
    #: The smallest value over the readings. [m]
    lowest: object
    #: railnb's own reading's value (:data:`RAILNB_READING`). [m]
    railnb: object
    #: How many readings were considered. [-]
    count: int

    @property
    def text(self) -> str:
        """The value in words, with the reading that gives it and the spread (scalar input)."""
        return (f"railnb's reading of the filter: the strictest of {self.count} plausible readings "
                f"({self.reading.label}); the readings give {float(self.lowest) * 1e3:.3g}–"
                f"{float(self.value) * 1e3:.3g} mm, railnb's own (zero-phase, order 4, −6 dB) "
                f"{float(self.railnb) * 1e3:.3g} mm")


def strictest_band_value(wavelength, sagitta, band="D1", readings=PLAUSIBLE_READINGS) -> BandValue:
    """The dip's mean-to-peak value in a band by the strictest of several readings of its filter.

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, 0 < λ ≤ 500 m. [m]
    sagitta : array_like
        Sagitta α, ≥ 0. [m]
    band : {"D1", "D2", "D3"} or (float, float), optional
        The band. [m]
    readings : sequence of railnb._bandpass.Reading, optional
        Default :data:`PLAUSIBLE_READINGS`. [-]

    Returns
    -------
    BandValue
        ``value`` (the largest), ``reading`` (which), ``lowest``, ``railnb``, ``count``. [m]

    Examples
    --------
    >>> b = strictest_band_value(25.0, 0.010)
    >>> round(b.value * 1e3, 2), b.reading.phase, round(b.railnb * 1e3, 2)
    (3.5, 'causal', 1.92)
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True)
    sagitta = check("sagitta", sagitta, "m", 0.0)
    readings = tuple(readings)
    factors = band_readings(wavelength, band, readings)
    if RAILNB_READING in readings:  # railnb's own reading is one of the rows (within 2e-5 of its closed form)
        own = factors[readings.index(RAILNB_READING)]
    else:
        short, long = _band(band)
        own = _band_factor(wavelength, short, long, RAILNB_READING)
    which = np.argmax(factors, axis=0)
    chosen = np.empty(which.shape, dtype=object)
    chosen.ravel()[:] = [readings[i] for i in which.ravel()]
    reading = chosen.item() if chosen.ndim == 0 else chosen
    return BandValue(as_output(sagitta * factors.max(axis=0)), reading, as_output(sagitta * factors.min(axis=0)),
                     as_output(sagitta * own), len(readings))


#: The shipped table of the strictest D1 factor (:func:`tabled_d1_factor`), made by
#: ``python -m scripts.band_table`` (:func:`write_d1_table`).
D1_TABLE_FILE = Path(__file__).resolve().parent / "data" / "d1_strictest.csv"
#: The ratio between neighbouring wavelengths of that table, and its range. [-], [m]
D1_TABLE_RATIO, D1_TABLE_RANGE = 1.01, (0.5, LONGEST_WAVELENGTH)


def d1_table_wavelengths():
    """The wavelengths of the strictest-D1 table: λ_k = 1.01^k over 0.5–500 m, whole k. [m]"""
    step = np.log(D1_TABLE_RATIO)
    k = np.arange(np.ceil(np.log(D1_TABLE_RANGE[0]) / step), np.floor(np.log(D1_TABLE_RANGE[1]) / step) + 1)
    return np.exp(k * step)


def write_d1_table(path=D1_TABLE_FILE):
    """Write the strictest D1 factor, max over :data:`PLAUSIBLE_READINGS` of D1(λ, α = 1), at
    :func:`d1_table_wavelengths` (CSV with a units row). Returns the path."""
    from . import export

    lam = d1_table_wavelengths()
    factor = band_readings(lam).max(axis=0)
    return export.write_csv(path, {"wavelength": ("m", lam), "d1_per_sagitta": ("-", factor)})


@lru_cache(maxsize=1)
def _d1_table():
    from . import export

    t = export.read_csv(D1_TABLE_FILE)
    if t.get("wavelength", (None,))[0] != "m" or t.get("d1_per_sagitta", (None,))[0] != "-":
        raise ValueError(f"{D1_TABLE_FILE}: columns 'wavelength' [m] and 'd1_per_sagitta' [-] expected; "
                         "remake it with python -m scripts.band_table")
    log_lam, log_d = np.log(t["wavelength"][1]), np.log(t["d1_per_sagitta"][1])
    for values in (log_lam, log_d):
        values.setflags(write=False)
    return log_lam, log_d


def tabled_d1_factor(wavelength):
    """The strictest D1 factor, max over :data:`PLAUSIBLE_READINGS` of D1(λ, α = 1), read off the shipped table. [-]

    Log–log interpolation between wavelengths 1 % apart: within 2e-4 of
    ``band_readings(λ).max(axis=0)`` (tested), in microseconds per dip instead of milliseconds
    — for ranking many dips (:mod:`railnb.ranking`); a verdict on one dip
    (:func:`geometry_checks`) computes it.

    Parameters
    ----------
    wavelength : array_like
        λ within the table, 0.5–500 m. [m]

    Examples
    --------
    >>> round(float(tabled_d1_factor(20.0)), 4), round(float(band_readings(20.0).max()), 4)
    (0.4391, 0.4391)
    """
    wavelength = check("wavelength", wavelength, "m", D1_TABLE_RANGE[0], D1_TABLE_RANGE[1],
                       hint="The shipped table of the strictest D1 factor covers 0.5–500 m; "
                            "railnb.limits.band_readings computes it anywhere.")
    log_lam, log_d = _d1_table()
    return as_output(np.exp(np.interp(np.log(np.asarray(wavelength, dtype=float)), log_lam, log_d)))


def fra_criterion_name(limit, track_class, name):
    """The name of an FRA row as a criterion: rule, class and what it limits.

    >>> lim = fra_limits(5)["62 ft chord"]
    >>> fra_criterion_name(lim, 5, "62 ft chord")
    '49 CFR 213.63 class 5, 62 ft chord'
    """
    return f"{limit.rows[0].rule} class {track_class}, {name}"


def _band_value(wavelength, sagitta, band, convention):
    """(D [m], the reading text) by ``convention`` ("strictest", "railnb" or a Reading)."""
    if isinstance(convention, str) and convention == _STRICTEST:
        b = strictest_band_value(wavelength, sagitta, band)
        return b.value, (b.text if np.ndim(b.value) == 0 else
                         f"railnb's reading of the filter: the strictest of {b.count} plausible readings")
    if isinstance(convention, str) and convention == "railnb":
        convention = RAILNB_READING
    if not isinstance(convention, Reading):
        raise ValueError(f"{_CONVENTION_HINT}; got {convention!r}")
    return (band_mean_to_peak(wavelength, sagitta, band, reading=convention),
            f"railnb's reading of the filter: {_bandpass.check_reading(convention).label}")


def d1_mean_to_peak(wavelength, sagitta, order=4, *, convention=None):
    """Mean-to-peak value of the dip in band D1 (3–25 m): :func:`band_mean_to_peak`.

    ``convention`` (optional) replaces ``order``: "strictest" (the largest over
    :data:`PLAUSIBLE_READINGS`), "railnb" or a :class:`railnb._bandpass.Reading`. Every value
    is railnb's reading of the filter (module docstring).

    Examples
    --------
    >>> round(d1_mean_to_peak(10.0, 0.010) * 1e3, 2), round(d1_mean_to_peak(10.0, 0.010, convention="strictest") * 1e3, 2)
    (6.06, 6.6)
    """
    if convention is None:
        return band_mean_to_peak(wavelength, sagitta, "D1", order)
    return _band_value(wavelength, sagitta, "D1", convention)[0]


def d2_mean_to_peak(wavelength, sagitta, order=4, *, convention=None):
    """Mean-to-peak value of the dip in band D2 (25–70 m): :func:`band_mean_to_peak`.

    ``convention`` as in :func:`d1_mean_to_peak`.

    Examples
    --------
    >>> round(d2_mean_to_peak(50.0, 0.010) * 1e3, 2)
    3.54
    """
    if convention is None:
        return band_mean_to_peak(wavelength, sagitta, "D2", order)
    return _band_value(wavelength, sagitta, "D2", convention)[0]


# -- the limits on the sagitta axis ------------------------------------------------------------


def _fra_factor(name, wavelength):
    """What the FRA quantity ``name`` (:func:`fra_limits`) sees of a unit sagitta."""
    if name.endswith(" chord"):
        return _chord_factor(wavelength, FRA_CHORDS[name.removesuffix(" chord")])
    if name == "crosslevel on tangent":
        return np.ones_like(wavelength)
    return _warp_factor(wavelength, FRA_BASES["10 ft" if name.startswith("short warp") else "62 ft"])


def fra_quantity(name, wavelength, sagitta):
    """The dip's value of the FRA quantity ``name`` (a key of :func:`fra_limits`), and that
    quantity in words. [m]

    Examples
    --------
    >>> value, quantity = fra_quantity("62 ft chord", 30.0, 0.010)
    >>> round(value * 1e3, 3), quantity
    (6.985, '62 ft chord mid-ordinate')
    """
    if name.endswith(" chord"):
        return chord_midordinate(wavelength, sagitta, FRA_CHORDS[name.removesuffix(" chord")]), \
            f"{name.removesuffix(' chord')} chord mid-ordinate"
    if name == "crosslevel on tangent":
        return as_output(np.asarray(sagitta, dtype=float) * 1.0), "crosslevel: the dip's depth in one rail"
    base = "10 ft" if name.startswith("short warp") else "62 ft"
    return crosslevel_difference(wavelength, sagitta, FRA_BASES[base]), \
        f"largest difference in crosslevel within {base} (dip in one rail)"


def fra_allowable_sagitta(wavelength, track_class, high_cant_deficiency=False, *, rails="both", curved=False,
                          cant_deficiency=None):
    r"""Largest sagitta of a cosine dip that meets every FRA surface limit of a class.

    .. math:: \alpha_{max}(\lambda) = \min_i \frac{m_{lim,i}}{f_i(\lambda)}

    over the limits that apply (:func:`fra_limits`): the profile's chords
    (:func:`chord_allowable_sagitta`) and, for a dip in one rail, crosslevel (f = 1) and the
    crosslevel differences (:func:`crosslevel_difference`).

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, > 0. [m]
    track_class : int
        FRA class 1–9.
    high_cant_deficiency : bool, optional
        Operations at a qualified cant deficiency Eu > 5 in (as ``cant_deficiency`` of 6 in
        on a curve). [-]
    rails : {"both", "one"}, optional
        See :func:`fra_limits`. [-]
    curved : bool, optional
        The dip is in a curve. [-]
    cant_deficiency : float, optional
        The curve's cant deficiency Eu, ≥ 0 (replaces ``high_cant_deficiency``). [m]

    Returns
    -------
    LimitValue
        α_max with status "verified" and the rows that were considered. [m]

    Examples
    --------
    Class 7 for a 5 m and a 60 m dip: the 31-ft chord governs the first, the 124-ft
    chord the second. Class 4, a 40 m dip in both rails and in one rail (crosslevel):

    >>> [round(float(a) * 1e3, 1) for a in fra_allowable_sagitta([5.0, 60.0], 7).value]
    [25.4, 54.5]
    >>> round(fra_allowable_sagitta(40.0, 4).value * 1e3, 1), round(fra_allowable_sagitta(40.0, 4, rails="one").value * 1e3, 2)
    (111.2, 31.75)
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, low_open=True)
    if cant_deficiency is None:
        cant_deficiency = 6 * _IN if high_cant_deficiency else 0.0
        curved = curved or bool(high_cant_deficiency)
    found = fra_limits(track_class, rails=rails, curved=curved, cant_deficiency=cant_deficiency)
    allowed = np.min([lim.value / _fra_factor(name, wavelength) * np.ones_like(wavelength)
                      for name, lim in found.items()], axis=0)
    rows = tuple(lim.rows[0] for lim in found.values())
    return LimitValue(as_output(allowed), "m", "largest sagitta of a cosine dip", "verified", rows[0].source,
                      "; ".join(f"{n}: {r.applies_to}" for n, r in zip(found, rows)), rows, rows[0].level)


def _convention(convention):
    if isinstance(convention, str) and convention in (_STRICTEST, "railnb"):
        return convention
    if isinstance(convention, Reading):
        return _bandpass.check_reading(convention)
    raise ValueError(f"{_CONVENTION_HINT}; got {convention!r}")


def en13848_allowable_sagitta(wavelength, speed, order=4, *, convention=_STRICTEST):
    r"""Largest sagitta of a cosine dip whose D1 mean-to-peak value meets EN 13848-5.

    .. math:: \alpha_{max}(\lambda, V) = \frac{D1_{IAL}(V)}{D1(\lambda, \alpha = 1)}

    Parameters
    ----------
    wavelength : array_like
        Wavelength λ, 0 < λ ≤ 500 m. [m]
    speed : array_like
        Line speed, 0–300 km/h; broadcasts with ``wavelength``. [m/s]
    order : int, optional
        Butterworth order of railnb's reading, with ``convention="railnb"``. [-]
    convention : {"strictest", "railnb"} or railnb._bandpass.Reading, optional
        Which reading of the D1 filter (:func:`d1_mean_to_peak`); default the strictest of
        :data:`PLAUSIBLE_READINGS`, the smallest allowable sagitta. [-]

    Returns
    -------
    LimitValue
        α_max, status "unsourced" (the limit is; the filter is railnb's reading, said in
        ``reading``). [m]

    Notes
    -----
    Outside the band the filter hides most of the dip, so the allowed sagitta grows fast
    for λ ≪ 3 m and λ ≫ 25 m: the geometry limit stops being the one that matters there.

    Examples
    --------
    A 10 m dip at 250 km/h: railnb's reading sees 0.606 α in D1, so α may reach
    16/0.606 = 26.4 mm; the strictest reading sees 0.660 α: 24.2 mm.

    >>> round(en13848_allowable_sagitta(10.0, 250 / 3.6, convention="railnb").value * 1e3, 1)
    26.4
    >>> round(en13848_allowable_sagitta(10.0, 250 / 3.6).value * 1e3, 1)
    24.2
    """
    wavelength = check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True)
    limit = en13848_d1_limit(speed)
    convention = _convention(convention)
    short, long = BANDS["D1"]
    if convention == _STRICTEST:
        factor = band_readings(wavelength).max(axis=0)
        reading = f"railnb's reading of the filter: the strictest of {len(PLAUSIBLE_READINGS)} plausible readings"
    else:
        chosen = Reading(_order(order), "-6 dB", "zero") if convention == "railnb" else convention
        factor = _band_factor(wavelength, short, long, chosen)
        reading = f"railnb's reading of the filter: {chosen.label}"
    return LimitValue(as_output(limit.value / factor), "m", "largest sagitta of a cosine dip", limit.status,
                      limit.source, limit.applies_to, limit.rows, limit.level, reading)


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
        α_max, status "verified" (the tolerance; reading the 1 m base as a chord is
        railnb's, said in ``reading``). [m]

    Examples
    --------
    A 1 m dip at 100 km/h (Q3: ±1.0 mm): 1 mm; a 3 m dip: 4 mm.

    >>> [round(float(a) * 1e3, 2) for a in bane_nor_allowable_sagitta([1.0, 3.0], 100 / 3.6).value]
    [1.0, 4.0]
    """
    limit = bane_nor_joint_dip_limit(speed)
    value = chord_allowable_sagitta(wavelength, limit.value, 1.0)
    return LimitValue(value, "m", "largest sagitta of a cosine dip", limit.status, limit.source,
                      limit.applies_to, limit.rows, limit.level, limit.reading)


# -- verdicts ---------------------------------------------------------------------------------


def compare(name, quantity, value, limit: LimitValue, *, wheel="", model="", reading=None,
            allowable_sagitta=float("nan")) -> Criterion:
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
    wheel : str, optional
        The wheel it is checked on ("outer wheel", "inner wheel"), where that matters.
    model : str, optional
        Which model gave the value, and why.
    reading : str, optional
        How railnb read the rule or computed the value (default: the limit's reading).
    allowable_sagitta : float, optional
        The sagitta at which the criterion reaches its limit for this dip. [m]

    Returns
    -------
    Criterion
        margin = limit − value (in the limit's quantity), passes = value ≤ limit, and the
        limit's status, source and level.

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
                     bool(passes) if passes.ndim == 0 else passes, limit.status, limit.source, limit.applies_to,
                     limit.level, limit.reading if reading is None else reading, wheel, model,
                     float(allowable_sagitta))


D1_CRITERION = "EN 13848-5 D1 immediate action limit"
BANE_NOR_CRITERION = "Bane NOR insulated-joint dip, 1 m base"


def curve_cant_deficiency(curve):
    """(curved, cant deficiency [m]) of a curve mapping with a ``cant_deficiency`` (None:
    straight track, (False, 0.0)).

    Examples
    --------
    >>> curve_cant_deficiency({"cant_deficiency": 0.1, "h_cg": 1.8, "gauge": 1.5})
    (True, 0.1)
    """
    if curve is None:
        return False, 0.0
    try:
        cant = curve["cant_deficiency"]
    except (KeyError, TypeError):
        raise ValueError(f"curve must be None (straight track) or a mapping with a 'cant_deficiency' [m]; "
                         f"got {curve!r}") from None
    return True, float(check("cant_deficiency", cant, "m", 0.0))


def geometry_checks(wavelength, sagitta, speed, track_class=None, *, rails="both", insulated_joint=False,
                    curve=None, convention=_STRICTEST):
    """The dip against every geometry limit that applies: EN 13848-5 D1, FRA, Bane NOR at a joint.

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
    rails : {"both", "one"}, optional
        The dip in both rails, or in one (FRA's crosslevel rows as well). [-]
    insulated_joint : bool, optional
        The dip is at an insulated rail joint: Bane NOR's joint-dip tolerance applies, and
        only there. [-]
    curve : mapping, optional
        A curve with its ``cant_deficiency`` [m] (None: straight track): FRA's tangent
        crosslevel row gives way to the curve's, and above 5 in its tables (b) apply.
    convention : {"strictest", "railnb"} or railnb._bandpass.Reading, optional
        Which reading of the D1 filter; default the strictest plausible one. [-]

    Returns
    -------
    tuple of Criterion
        One per criterion, each with value, limit, margin, verdict, status, source, level,
        railnb's reading where it has one, and the sagitta at which it would fail.

    Examples
    --------
    A 10 m, 10 mm dip at 140 km/h (within class 5's 90 mph for passenger trains, 49 CFR 213.9)
    on FRA class 5 track, at an insulated joint:

    >>> for c in geometry_checks(10.0, 0.010, 140 / 3.6, track_class=5, insulated_joint=True):
    ...     print(c.name, round(c.value * 1e3, 2), round(c.limit * 1e3, 2), c.passes, c.status)
    EN 13848-5 D1 immediate action limit 6.6 23.0 True unsourced
    49 CFR 213.63 class 5, 62 ft chord 10.0 31.75 True verified
    Bane NOR insulated-joint dip, 1 m base 0.24 0.5 True verified

    The class's speed is a criterion of :func:`railnb.assessment.assess`, not of the geometry.
    """
    wavelength = float(check("wavelength", wavelength, "m", 0.0, _BAND_LAMBDA_MAX, low_open=True))
    sagitta = float(check("sagitta", sagitta, "m", 0.0))
    rails = check_rails(rails)
    curved, cant = curve_cant_deficiency(curve)
    convention = _convention(convention)
    d1, reading = _band_value(wavelength, sagitta, "D1", convention)
    d1_limit = en13848_d1_limit(speed)
    per = float(d1) / sagitta if sagitta > 0 else float(_band_value(wavelength, 1.0, "D1", convention)[0])
    checks = [compare(D1_CRITERION, "D1 mean-to-peak value", d1, d1_limit, reading=reading,
                      allowable_sagitta=float(d1_limit.value) / per)]
    if track_class is not None:
        track_class = _track_class(track_class)
        for name, lim in fra_limits(track_class, rails=rails, curved=curved, cant_deficiency=cant).items():
            value, quantity = fra_quantity(name, wavelength, sagitta)
            checks.append(compare(fra_criterion_name(lim, track_class, name), quantity, value, lim,
                                  allowable_sagitta=float(lim.value) / float(_fra_factor(name, wavelength))))
    if insulated_joint:
        lim = bane_nor_joint_dip_limit(speed)
        checks.append(compare(BANE_NOR_CRITERION, "1 m chord mid-ordinate", chord_midordinate(wavelength, sagitta, 1.0),
                              lim, allowable_sagitta=float(chord_allowable_sagitta(wavelength, lim.value, 1.0))))
    return tuple(checks)
