r"""Screen a recording: every isolated dip of a measured line found, fitted, loaded and judged, ranked.

A recording car hands an engineer kilometres of longitudinal level; what they must say is where
the line needs work first. :func:`screen` finds the isolated dips of each rail in the searched
signal (:func:`railnb.recording.measuring.find_defects`: D1 for a raw recording, the measured
channel otherwise), fits each with a cosine dip in the measured domain, and judges it with
:func:`railnb.assessment.assess` at the line speed — the outer wheel's contact force and the
inner wheel's lift-off of a curve, the model that holds at the dip's n, EN 14363's force read
the stricter way, EN 13848-5 D1 by the strictest reading of its filter, FRA's class (a dip in one
rail is a crosslevel error too) — and with :func:`railnb.assessment.allowable_speed` up to the
line speed: the speed restriction the dip calls for. Where :class:`railnb.ranking.Ranking`'s
tables decide a verdict for sure (the paper's model, more than 2 % from every limit, passing at
every speed below) it is read off them (``exact`` False); elsewhere assess computes it. The
defects come ranked by utilisation, largest first: the hotspot list.

.. math:: u = \frac{\alpha}{\min_c \alpha_{allow,c}(\lambda, V)}

the utilisation of a dip of sagitta α, over every criterion c on the sagitta axis
(:attr:`railnb.assessment.Assessment.utilisation`); u > 1 fails.

The threshold
-------------
A dip is searched for where the searched signal's magnitude exceeds a threshold. By default
(:func:`default_threshold`) it is ``report_from`` (½) of the smallest searched signal that a dip
reaching its allowable sagitta at the line speed makes, over the wavelengths the search covers:
so that every dip whose utilisation is at least ``report_from`` is found, whatever its
wavelength there. The forces in that bound are the paper's model's, raised where its force may
be low (by the low-pass overshoot, and below n = 2 by the map's lowest ratio): never a silent
constant, and the screening says what it took (:attr:`Screening.threshold_text`).

Short dips
----------
D1 barely shows a dip shorter than its band's short edge (a 2.2 m, 4 mm dip reads 2.3 mm), while
such a dip (a joint's, a weld's) loads the wheel hardest. A raw recording is therefore searched a
second time, in the mid-ordinate of a :data:`SHORT_CHORD` chord of its level, for the wavelengths
from the shortest its step resolves (four samples a wavelength) up to D1's short edge, from its own
threshold — the same promise, and at least :data:`SHORT_NOISE_SIGMAS` robust standard deviations of
the background's short waves, below which no dip can be told from them (the threshold's text then
says what utilisation may hide there). A short dip on the extent of a longer one found in D1 is that
one's curvature. A D1 or D2 recording holds no short dips to search: the notes say so.

Where the paper's model does not hold
-------------------------------------
Below n = 2 the verdict is the beam model's (:func:`railnb.assessment.assess`): seconds a dip. A
screening reads those verdicts off the tables with the paper's dynamic increment raised by the
shipped map's lowest ratio (``model`` "beam (provisional)"), and :meth:`Screening.assessment` runs
the beam model for the rows asked — or every row with ``beam_verdicts=True``.

When λ cannot be told
---------------------
Where the measuring system does not resolve a dip's wavelength (``identifiable`` False: below
D1's short edge, beyond its band), the wavelengths consistent with the data are each judged and
the most unfavourable one is used, and said (``wavelength_used``, ``note``).

Sections
--------
:attr:`Screening.sections`: the standard deviation of the searched (band-passed) level per
200 m section and rail, the quantity EN 13848-6 grades a line by (its quality classes are
unsourced here: railnb reports the number, not a class). Sections align to the chainage (at
multiples of 200 m), not to a chunk's start.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import constants

from .. import assessment, limits, presets, ranking, track
from .._validation import check
from .measuring import find_defects, searched_measurement, searched_signal, wavelength_bounds
from .records import Recording, measurement, read_csv

__all__ = ["SECTION_LENGTH", "REPORT_FROM", "SHORT_CHORD", "DEFECT_COLUMNS", "Screening", "default_threshold", "screen",
           "screen_files"]

_KMH = constants.kmh
#: The length of EN 13848-6's sections of a line. [m]
SECTION_LENGTH = 200.0
#: The utilisation from which the default threshold finds every dip. [-]
REPORT_FROM = 0.5
#: The columns of :attr:`Screening.defects`, with their units (the CSV's row of units).
DEFECT_COLUMNS = {
    "chainage": "m", "rail": "", "wavelength": "m", "sagitta": "m", "residual": "m", "identifiable": "",
    "wavelength_used": "m", "sagitta_used": "m", "contact_force": "N", "allowable_sagitta": "m",
    "allowable_speed": "m/s", "utilisation": "-", "governed_by": "", "acceptable": "", "model": "",
    "frequency_ratio": "-", "note": "", "exact": "",
}
_SECTION_STATUS = ("unsourced: the standard deviation of longitudinal level over 200 m sections is EN 13848-6's "
                   "quantity as railnb's notes have it; no quality class is given")


def _gain(m, wavelength):
    """The searched signal's peak per unit sagitta of a cosine dip, for the Measurement ``m``. [-]"""
    if m.kind == "chord":
        return limits.chord_midordinate(wavelength, 1.0, m.chord)
    reading = None if m.reading == limits.RAILNB_READING else m.reading
    return limits.band_mean_to_peak(wavelength, 1.0, m.band, reading=reading)


def default_threshold(measured, speed, case=presets.CASE_STUDY, vehicle=None, *, track_class=None, curve=None,
                      damping_ratio=0.0, report_from=REPORT_FROM, wavelengths=None, step=0.25, searched=None):
    r"""The searched signal's magnitude from which every dip of utilisation ≥ ``report_from`` is found. [m]

    .. math:: b_{thr} = u_{rep}\, \min_{\lambda}\ \alpha^*(\lambda)\, G(\lambda)

    with α*(λ) the smallest allowable sagitta of the criteria at the line speed
    (:meth:`railnb.ranking.Ranking.allowable`: the paper's allowable sagitta of the contact force
    by the stricter reading and of the inner wheel's lift-off — below
    n = :data:`railnb.assessment.PAPER_MODEL_FROM_N` divided by the shipped map's lowest ratio,
    where the beam model's force may be higher —, EN 13848-5 D1 by the strictest reading, FRA's
    class for a dip in one rail) and G(λ) the
    searched signal's peak per unit sagitta (:func:`railnb.limits.band_mean_to_peak` of the
    band, or the chord's factor), over 48 wavelengths log-spaced over the range the searched signal
    shows a dip in: the band's (D1: 3–25 m), or up to twice a chord. A dip outside it is found
    only if its signal exceeds the threshold all the same (a 1 m dip barely shows in D1).

    Parameters
    ----------
    measured : str, tuple or Measurement
        What the recording holds (:func:`railnb.recording.measurement`). [-]
    speed : float
        Line speed, 0 < V ≤ 300 km/h. [m/s]
    case, vehicle, track_class, curve, damping_ratio
        As in :func:`railnb.assessment.assess`.
    report_from : float, optional
        The utilisation from which every dip must be found, in (0, 1]. [-]
    wavelengths : (float, float), optional
        The range (default: the band's, or up to twice the chord). [m]
    step : float, optional
        The recording's step (for the default range). [m]
    searched : str, tuple or Measurement, optional
        Another operator a raw recording is searched in (:func:`railnb.recording.searched_signal`),
        e.g. the short chord of the short-wave search, with ``wavelengths`` its range. [-]

    Returns
    -------
    (float, str)
        The threshold [m, in the searched signal's quantity] and what it is, in words.

    Examples
    --------
    A raw recording at 160 km/h on the case study:

    >>> thr, why = default_threshold("raw", 160 / 3.6)
    >>> round(thr * 1e3, 2), why.split(":")[0]
    (4.11, 'half of the smallest D1 level a dip reaching its allowable sagitta at 160 km/h makes')
    """
    V = float(check("speed", speed, "m/s", 0.0, 300.0 * _KMH * (1 + 1e-12), low_open=True))
    u = float(check("report_from", report_from, "-", 0.0, 1.0, low_open=True))
    m = searched_measurement(measured) if searched is None else measurement(searched)
    if wavelengths is None:  # where the searched signal shows a dip: the band, or up to twice the chord
        lo, hi = wavelength_bounds(measured, step)
        lo, hi = (max(lo, m.band[0]), min(hi, m.band[1])) if m.kind == "band" else (lo, min(hi, 2.0 * m.chord))
    else:
        lo, hi = (float(w) for w in wavelengths)
    lam = np.geomspace(lo, hi, 48)
    period = float(track.natural_period(case.h_track, assessment.wheel_loads(case, vehicle, curve).m_nsm,
                                        case.m_track))
    lam = lam[(lam / (V * period) <= 1000.0) & (lam >= limits.D1_TABLE_RANGE[0])]
    r = ranking.Ranking(lam, "one" if track_class is not None else "both", case, vehicle, track_class=track_class,
                        curve=curve, damping_ratio=damping_ratio)
    criteria, _, _ = r.allowable(V)
    smallest = np.min(np.vstack(list(criteria.values())), axis=0) * np.asarray(_gain(m, lam))
    k = int(np.argmin(smallest))
    fraction = "half" if u == 0.5 else f"{u:g} times"
    what = (f"{fraction} of the smallest {m.name} {'level' if m.kind == 'band' else 'mid-ordinate'} a dip reaching its "
            f"allowable sagitta at {V / _KMH:.0f} km/h makes: {smallest[k] * 1e3:.3g} mm, for a {lam[k]:.3g} m dip "
            f"(wavelengths {lo:.3g}–{hi:.3g} m searched); every dip of utilisation ≥ {u:g} there is found")
    return float(u * smallest[k]), what


@dataclass
class Screening:
    """The screening of one recording at one line speed (:func:`screen`).

    Attributes
    ----------
    defects : pandas.DataFrame
        One row per defect, sorted by utilisation, largest first (:data:`DEFECT_COLUMNS`):
        ``chainage`` [m, the dip's centre], ``rail`` ("left", "right", "both"), the fit
        (``wavelength``, ``sagitta``, ``residual`` [m], ``identifiable``), what the verdict used
        (``wavelength_used``, ``sagitta_used``: the most unfavourable consistent λ where λ is
        not resolved), ``contact_force`` [N, the outer wheel's largest Q + Q_I + P],
        ``allowable_sagitta`` [m, the smallest over every criterion], ``allowable_speed``
        [m/s, up to the line speed], ``utilisation``, ``governed_by``, ``acceptable``,
        ``model``, ``frequency_ratio``, ``note``.
    sections : pandas.DataFrame
        ``start``, ``end`` [m], ``rail``, ``std`` [m]: the searched level's standard deviation
        per 200 m section (status in ``sections.attrs``).
    assessments : dict
        The :class:`railnb.assessment.Assessment` of each defect whose verdict assess computed
        (``exact``), by its row's label; :meth:`assessment` gives any row's.
    speed : float
        The line speed. [m/s]
    threshold : float
        The searched signal's threshold. [m]
    threshold_text : str
        What the threshold is.
    notes : tuple of str
        What the table does not say by itself.
    options : dict
        The case, vehicle and rules it was screened with (to screen again at another speed).
    unexplained : pandas.DataFrame
        Marks of the searched signal whose fitted cosine dip stays under half the threshold in
        the searched signal: no dip of that shape; not judged.
    found : pandas.DataFrame
        The defects as found and fitted (:func:`railnb.recording.find_defects`), before any
        verdict: what :meth:`at` judges again at another speed.
    measured, step
        What the recording measured and its step (for the threshold another speed needs).
    short_threshold, short_threshold_text
        The threshold of the short-wave search of a raw recording (the :data:`SHORT_CHORD` chord's
        mid-ordinate) and what it is; None where there was none.
    """

    defects: pd.DataFrame
    sections: pd.DataFrame
    assessments: dict
    speed: float
    threshold: float
    threshold_text: str
    notes: tuple = ()
    options: dict = field(default_factory=dict, repr=False)
    unexplained: pd.DataFrame = field(default_factory=pd.DataFrame, repr=False)
    found: pd.DataFrame = field(default_factory=pd.DataFrame, repr=False)
    measured: object = field(default=None, repr=False)
    step: float = field(default=0.25, repr=False)
    short_threshold: object = None
    short_threshold_text: str = ""

    def at(self, speed) -> "Screening":
        """The same defects judged at another line speed ``speed`` [m/s]: no search and no fit
        again, the verdicts only (tables, and assess where they cannot decide).

        The threshold stays the one the recording was searched with. At a higher speed a dip
        under it may reach a utilisation of ``report_from``: the notes then say so, with the
        threshold that speed would take — screen again there to be sure none is missed.
        """
        V = float(check("speed", speed, "m/s", 0.0, 300.0 * _KMH * (1 + 1e-12), low_open=True,
                        hint="The standards' tables railnb has end at 300 km/h."))
        o = self.options
        defects, assessments = _judge(self.found, V, o)
        notes = [n for n in self.notes if not n.startswith("Allowable speeds are searched up to")]
        notes.append(f"Allowable speeds are searched up to the line speed, {V / _KMH:.0f} km/h.")
        for searched, had, needed in self.thresholds_at(V):
            if needed < had * (1 - 1e-9):
                notes.append(f"Searched in {searched} at {self.speed / _KMH:.0f} km/h from {had * 1e3:.3g} mm; at "
                             f"{V / _KMH:.0f} km/h every dip of utilisation ≥ {o['report_from']:g} there needs "
                             f"{needed * 1e3:.3g} mm: screen again at this speed to be sure none is missed.")
        return Screening(defects, self.sections, assessments, V, self.threshold, self.threshold_text, tuple(notes),
                         o, self.unexplained, self.found, self.measured, self.step, self.short_threshold,
                         self.short_threshold_text)

    def assessment(self, index) -> assessment.Assessment:
        """The full verdict of the defect in row ``index`` of :attr:`defects` (its label): every
        criterion with its value, limit, status and source — :func:`railnb.assessment.assess` of the
        wavelength and sagitta the verdict used, computed when first asked for a row whose verdict
        was read off the tables (``exact`` False), and kept."""
        if index in self.assessments:
            return self.assessments[index]
        try:
            row = self.defects.loc[index]
        except KeyError:
            raise ValueError(f"index must be a row label of Screening.defects (0–{len(self.defects) - 1} as "
                             f"rows are found); got {index!r}") from None
        o = self.options
        if not np.isfinite(row["utilisation"]):
            raise ValueError(f"index: the defect at {row['chainage']:.1f} m was not judged ({row['note']})")
        a = assessment.assess(float(row["wavelength_used"]), float(row["sagitta_used"]), self.speed, o["case"],
                              o["vehicle"], track_class=o["track_class"], traffic=o["traffic"],
                              rails="both" if row["rail"] == "both" else "one", curve=o["curve"],
                              damping_ratio=o["damping_ratio"])
        self.assessments[index] = a
        return a

    @property
    def failing(self) -> pd.DataFrame:
        """The defects that are not acceptable, worst first."""
        return self.defects[~self.defects["acceptable"]]

    def thresholds_at(self, speed):
        """[(what was searched, its threshold, the one ``speed`` [m/s] would take)] for each search
        (D1, and the short chord's for a raw recording): where the last is lower, a dip of utilisation
        ``report_from`` at that speed may have gone unseen. Empty if the recording is unknown."""
        if self.measured is None:
            return []
        o = self.options
        kwargs = dict(track_class=o["track_class"], curve=o["curve"], damping_ratio=o["damping_ratio"],
                      report_from=o["report_from"], step=self.step)
        out = [(searched_measurement(self.measured).name, self.threshold,
                default_threshold(self.measured, speed, o["case"], o["vehicle"], **kwargs)[0])]
        if self.short_threshold is not None:
            low = wavelength_bounds(self.measured, self.step)[0]
            out.append((f"the {SHORT_CHORD:g} m chord", self.short_threshold,
                        default_threshold(self.measured, speed, o["case"], o["vehicle"], wavelengths=(low, SHORT_CHORD),
                                          searched=("chord", SHORT_CHORD), **kwargs)[0]))
        return out

    def csv_text(self) -> str:
        """:attr:`defects` as CSV text with a row of units (:func:`railnb.export.write_csv`'s layout:
        names, units, data), SI, the hotspot list's order."""
        table = self.defects[list(DEFECT_COLUMNS)]
        header = pd.DataFrame([list(DEFECT_COLUMNS.values())], columns=list(DEFECT_COLUMNS))
        body = table.astype({"identifiable": str, "acceptable": str, "exact": str})
        return pd.concat([header, body.astype(object)], ignore_index=True).to_csv(index=False, lineterminator="\n")

    def to_csv(self, path):
        """Write :meth:`csv_text` to ``path`` (UTF-8; parent folders are created). Returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.csv_text(), encoding="utf-8")
        return path


def _verdict(row, speed, case, vehicle, options):
    """(the assessment, the wavelength and sagitta it used, the allowable speed, a note) of one defect."""
    rails = "both" if row["rail"] == "both" else "one"
    kwargs = dict(track_class=options["track_class"], traffic=options["traffic"], rails=rails,
                  curve=options["curve"], damping_ratio=options["damping_ratio"])
    candidates = [(float(row["wavelength"]), float(row["sagitta"]))]
    note = str(row.get("note") or "")
    if not bool(row["identifiable"]):
        consistent = np.asarray(row["consistent"], dtype=float)
        if consistent.size:
            candidates += [(float(lam), float(alpha)) for lam, alpha in consistent.T]
    best = None
    if len(candidates) == 1:
        order = candidates
    else:  # the worst of the consistent λ: bounded by the paper's model first, the beam model only where it can win
        order = _by_bound(candidates, speed, case, vehicle, kwargs)
    for bound, (lam, alpha) in order if len(candidates) > 1 else ((math.inf, c) for c in order):
        if best is not None and best[0] is not None and best[0].utilisation >= bound:
            break  # no candidate left can be worse than the worst found
        lam = min(max(lam, 1e-3), limits.LONGEST_WAVELENGTH)
        try:
            a = assessment.assess(lam, alpha, speed, case, vehicle, **kwargs)
        except ValueError as exc:  # a dip the models refuse: said, never dropped
            if best is None:
                best = (None, lam, alpha, str(exc))
            continue
        if best is None or best[0] is None or a.utilisation > best[0].utilisation:
            best = (a, lam, alpha, "")
    a, lam, alpha, error = best
    if error:
        return None, lam, alpha, math.nan, (note + "; " if note else "") + f"not judged: {error}"
    if len(candidates) > 1:
        note = ((note + "; ") if note else "") + (f"λ not resolved: judged at the most unfavourable consistent λ, "
                                                  f"{lam:.3g} m ({len(candidates) - 1} considered)")
    low = min(5.0 * _KMH, 0.5 * speed)
    allowed = assessment.allowable_speed(lam, alpha, case, vehicle, speed_range=(low, speed), **kwargs)
    return a, lam, alpha, allowed.speed, note


#: How far below the beam model's the paper's force can be where it does not hold, at most, for
#: ranking candidate wavelengths only (the shipped map's lowest ratio is 0.65; half, kept). [-]
_PAPER_LOW = 0.5


def _by_bound(candidates, speed, case, vehicle, kwargs):
    """The candidates (λ, α) with an upper bound of their utilisation, largest first: the paper's
    model's utilisation, divided by :data:`_PAPER_LOW` where the paper's model does not hold."""
    bounded = []
    for lam, alpha in candidates:
        lam = min(max(lam, 1e-3), limits.LONGEST_WAVELENGTH)
        try:
            a = assessment.assess(lam, alpha, speed, case, vehicle, model="paper", **kwargs)
        except ValueError:
            bounded.append((math.inf, (lam, alpha)))
            continue
        n = a.value("frequency ratio")
        bounded.append((a.utilisation / (_PAPER_LOW if n < assessment.PAPER_MODEL_FROM_N else 1.0), (lam, alpha)))
    return sorted(bounded, key=lambda item: -item[0])


def _sections(rec, signals):
    """The searched level's standard deviation (population: ddof 0) per 200 m section and rail."""
    rows = []
    key = np.floor(rec.chainage / SECTION_LENGTH).astype(np.int64)
    for rail, values in signals.items():
        ok = np.isfinite(values)
        k, v = key[ok], np.asarray(values, dtype=float)[ok]
        first = k.min(initial=0)
        count = np.bincount(k - first)
        total = np.bincount(k - first, v)
        mean = np.divide(total, count, out=np.zeros(count.size), where=count > 0)
        square = np.bincount(k - first, (v - mean[k - first]) ** 2)
        for j in np.flatnonzero(count >= 2):
            s0 = float(first + j) * SECTION_LENGTH
            rows.append((s0, s0 + SECTION_LENGTH, rail, float(np.sqrt(square[j] / count[j])), int(count[j])))
    sections = pd.DataFrame(rows, columns=["start", "end", "rail", "std", "samples"])
    sections.attrs.update(units={"start": "m", "end": "m", "rail": "", "std": "m", "samples": "-"},
                          status=_SECTION_STATUS)
    return sections


def _find(rec, threshold, chunk_length, overlap, **search):
    """find_defects over the whole recording or chunk by chunk (the same defects)."""
    if chunk_length is None or chunk_length >= rec.length:
        return find_defects(rec, threshold, **search)
    parts = []
    first, last = float(rec.chainage[0]), float(rec.chainage[-1])
    start = first
    while start <= last:
        end = start + chunk_length
        piece = rec.between(max(first, start - overlap), min(last, end + overlap))
        found = find_defects(piece, threshold, **search)
        parts.append(found[(found["chainage"] >= start) & (found["chainage"] < end)])
        start = end
    table = pd.concat(parts, ignore_index=True)
    table.attrs = parts[0].attrs if parts else {}
    return table.sort_values("chainage", ignore_index=True)


#: The chord whose mid-ordinate searches a raw recording for the dips shorter than D1's band: it sees
#: every dip up to its own length at its full depth, and the long waves hardly. [m]
SHORT_CHORD = 3.0
#: The short-wave search's threshold is at least this many robust standard deviations (1.4826 × the
#: median absolute deviation) of the short chord's signal: below it a dip cannot be told from the
#: background's short waves, and the notes say which utilisation may hide there. [-]
SHORT_NOISE_SIGMAS = 4.0


def _short_search(rec):
    """(searched operator, wavelengths) of the short-wave search of a raw recording, or None: dips from
    the shortest the step resolves up to D1's short edge (:data:`SHORT_CHORD`), fitted up to twice it."""
    if rec.measured.kind != "raw":
        return None
    low = wavelength_bounds(rec.measured, rec.step)[0]
    if low >= limits.BANDS["D1"][0]:
        return None
    return measurement(("chord", SHORT_CHORD)), (low, 2.0 * SHORT_CHORD)


def _outside_long(short, long):
    """The rows of ``short`` (the short-wave search's) that are short dips of their own: a fitted λ up to
    the D1 band's short edge, and not on the extent of a dip the D1 search found on that rail (a long dip's
    curvature shows in a short chord too)."""
    if short.empty:
        return short
    keep = short["wavelength"].to_numpy() <= limits.BANDS["D1"][0] * (1 + 1e-9)
    for i, (c, rail) in enumerate(zip(short["chainage"], short["rail"])):
        if not keep[i] or long.empty:
            continue
        same = long[(long["rail"] == rail) | (long["rail"] == "both") | (rail == "both")]
        keep[i] = not bool(np.any(np.abs(same["chainage"] - c) <= 0.5 * same["wavelength"] + 0.25 * SHORT_CHORD))
    return short[keep]


def screen(rec, speed, case=presets.CASE_STUDY, vehicle=None, *, track_class=None, traffic="passenger", curve=None,
           damping_ratio=0.0, chunk_length=None, threshold=None, report_from=REPORT_FROM, short_waves=True,
           short_threshold=None, beam_verdicts=False) -> Screening:
    r"""Every isolated dip of a recording found, fitted, loaded, judged at the line speed and ranked.

    A raw recording is searched twice: in D1 (3–25 m), and — for the dips shorter than D1's band,
    which it barely shows (a joint's, a weld's) — in the mid-ordinate of a :data:`SHORT_CHORD` chord
    of the same level, each with its own threshold; a short dip on the extent of a longer one found
    in D1 is that one's curvature, not a dip of its own.

    Parameters
    ----------
    rec : Recording
        The recording (:func:`railnb.recording.read_csv`, :meth:`Recording.from_arrays`,
        :func:`railnb.recording.synthetic`). [-]
    speed : float
        The line speed, 0 < V ≤ 300 km/h. [m/s]
    case : CaseStudy, optional
        The track and its vehicle (:func:`railnb.presets.build_case`). [-]
    vehicle : str or Vehicle, optional
        Another vehicle on the case's track. [-]
    track_class : int, optional
        An FRA class (1–9) to check. [-]
    traffic : {"passenger", "freight"}, optional
        Whose FRA class speed applies. [-]
    curve : mapping, optional
        A curve for the whole recording (as :func:`railnb.assessment.assess`); None: straight. [-]
    damping_ratio : float, optional
        ζ of the paper's model. [-]
    chunk_length : float, optional
        Screen the recording in chunks of this length [m], each with its neighbours' context
        (an overlap of at least three times the longest cut-off wavelength, and 2.5 times the
        longest wavelength searched): the same defects as in one piece. [m]
    threshold : float, optional
        The searched signal's magnitude that marks a defect [m]; default
        :func:`default_threshold`. [m]
    report_from : float, optional
        The default threshold's utilisation, in (0, 1]. [-]
    short_waves : bool, optional
        Search a raw recording for the dips shorter than D1's band too (default True). [-]
    short_threshold : float, optional
        The short chord's mid-ordinate that marks a defect [m]; default :func:`default_threshold`
        over the wavelengths from the shortest the step resolves to D1's short edge, and at least
        :data:`SHORT_NOISE_SIGMAS` robust standard deviations of the background's short waves. [m]
    beam_verdicts : bool, optional
        Run the beam model for every dip where the paper's model does not hold (n < 2: seconds
        each). Default False: their verdict is read off the tables with the paper's dynamic
        increment raised by the shipped map's lowest ratio, ``model`` "beam (provisional)", and
        :meth:`Screening.assessment` runs the beam model for the rows asked. [-]

    Returns
    -------
    Screening
        ``defects`` ranked by utilisation, ``sections``, ``assessments``, the thresholds and what
        they are, notes.

    Notes
    -----
    The recording car measures loaded track, the standards' limits are on track as measured,
    and the models are of the unloaded track under a wheel (say so beside a verdict). Bane NOR's
    joint tolerance is not checked: a recording does not say where the insulated joints are.

    Examples
    --------
    A synthetic 2 km line with two dips, raw, at 160 km/h on FRA class 4 track:

    A synthetic 2 km line, its rails a little uneven, with a 14 mm dip of 8 m in the left rail and a
    12 mm dip of 15 m in both, raw, at 120 km/h on FRA class 4 track: the one-rail dip ranks first,
    held to crosslevel; the background's largest feature, at 1791 m, is found too.

    >>> from railnb.recording import synthetic
    >>> rec = synthetic(2000.0, dips=[(600.0, 8.0, 0.014, "left"), (1400.0, 15.0, 0.012, "both")], seed=3)
    >>> s = screen(rec, 120 / 3.6, track_class=4)
    >>> s.defects[["chainage", "rail"]].round(0).values.tolist()
    [[600.0, 'left'], [1791.0, 'left'], [1400.0, 'both'], [1261.0, 'left']]
    >>> s.defects["governed_by"].iloc[0], bool(s.defects["utilisation"].is_monotonic_decreasing)
    ('49 CFR 213.63 class 4, crosslevel on tangent', True)
    """
    if not isinstance(rec, Recording):
        raise ValueError(f"rec must be a railnb.recording.Recording; got {type(rec).__name__}")
    V = float(check("speed", speed, "m/s", 0.0, 300.0 * _KMH * (1 + 1e-12), low_open=True,
                    hint="The standards' tables railnb has end at 300 km/h."))
    if track_class is not None:
        track_class = limits.check_track_class(track_class)
    traffic = limits.check_traffic(traffic)
    m = searched_measurement(rec.measured)
    if threshold is None:
        threshold, why = default_threshold(rec.measured, V, case, vehicle, track_class=track_class, curve=curve,
                                           damping_ratio=damping_ratio, report_from=report_from, step=rec.step)
    else:
        threshold = float(check("threshold", threshold, "m", 0.0, low_open=True))
        why = f"given: {threshold * 1e3:.3g} mm of the searched {m.name} signal"
    reach = 3.0 * (m.band[1] if m.kind == "band" else m.chord)
    overlap = max(reach, 2.5 * wavelength_bounds(rec.measured, rec.step)[1])
    if chunk_length is not None:
        chunk_length = float(check("chunk_length", chunk_length, "m", 2.0 * overlap, low_open=True,
                                   hint=f"A chunk needs at least twice its overlap ({overlap:.4g} m) to be worth it."))
    found, unexplained = _explained(_find(rec, threshold, chunk_length, overlap), m, threshold)
    humps = found.attrs.get("humps_left_out", 0)
    short = _short_search(rec) if short_waves else None
    short_text = ""
    if short is not None:
        chord, span = short
        if short_threshold is None:
            short_threshold, short_text = default_threshold(
                rec.measured, V, case, vehicle, track_class=track_class, curve=curve, damping_ratio=damping_ratio,
                report_from=report_from, wavelengths=(span[0], SHORT_CHORD), step=rec.step, searched=chord)
            floor = SHORT_NOISE_SIGMAS * max(_robust_std(v) for v in searched_signal(rec, chord).values())
            if floor > short_threshold:
                hidden = report_from * floor / short_threshold
                short_text += (f"; raised to {floor * 1e3:.3g} mm, {SHORT_NOISE_SIGMAS:g} robust standard deviations of "
                               f"the background's short waves, which a dip under it cannot be told from: a dip "
                               f"shorter than {SHORT_CHORD:g} m of utilisation up to {hidden:.2g} may hide there")
                short_threshold = floor
        else:
            short_threshold = float(check("short_threshold", short_threshold, "m", 0.0, low_open=True))
            short_text = f"given: {short_threshold * 1e3:.3g} mm of the {SHORT_CHORD:g} m chord's mid-ordinate"
        more, apart = _explained(_find(rec, short_threshold, chunk_length, overlap, searched=chord, wavelengths=span),
                                 chord, short_threshold)
        humps += more.attrs.get("humps_left_out", 0)
        more = _outside_long(more, found).copy()
        more["note"] = [("; " if n else "").join([n, f"found by the short-wave search ({SHORT_CHORD:g} m chord)"])
                        for n in more["note"]]
        attrs = found.attrs
        found = pd.concat([found, more], ignore_index=True).sort_values("chainage", kind="stable", ignore_index=True)
        found.attrs = attrs
        unexplained = pd.concat([unexplained, apart], ignore_index=True)
    else:
        short_threshold = None
    # words as objects, whatever pandas infers (its string dtype for some frames, object for an empty one)
    found = found.astype({c: object for c in ("rail", "fitted_on", "note") if c in found.columns})
    options = dict(case=case, vehicle=vehicle, track_class=track_class, traffic=traffic, curve=curve,
                   damping_ratio=float(damping_ratio), report_from=report_from, short_waves=bool(short_waves),
                   beam_verdicts=bool(beam_verdicts))
    defects, assessments = _judge(found, V, options)
    notes = [
        "The recording car measures loaded track; the limits apply to the track as measured, and the models are of "
        "the track under one wheel: read a verdict with that in mind.",
        "Filters differ between recording systems: the D1 verdict takes the strictest of railnb's plausible readings "
        "of EN 13848-1's filter; the fit is made in the recording's own measured domain "
        f"({rec.measured.label}).",
        "A fit is only as good as its residual: the table gives each defect's rms misfit.",
        "Bane NOR's joint tolerance is not checked: a recording does not say where the insulated joints are.",
        f"Allowable speeds are searched up to the line speed, {V / _KMH:.0f} km/h.",
    ]
    if len(unexplained):
        notes.append(f"{len(unexplained)} marks of the searched signal are not explained by a cosine dip (the fitted "
                     "dip's own signal stays under half the threshold): listed apart (Screening.unexplained), not "
                     "judged.")
    if humps:
        notes.append(f"{humps} humps (upward features) were found and left out: railnb judges dips.")
    provisional = int((defects["model"] == "beam (provisional)").sum()) if len(defects) else 0
    if provisional:
        notes.append(f"{provisional} defects lie where the paper's model does not hold (n < "
                     f"{assessment.PAPER_MODEL_FROM_N:g}): their verdict is provisional, the paper's increment raised by "
                     "the shipped map's lowest ratio; Screening.assessment(i) runs the beam model for one, "
                     "screen(..., beam_verdicts=True) for all.")
    low = wavelength_bounds(rec.measured, rec.step)[0]
    notes.append(f"At this recording's step ({rec.step:g} m) the fit resolves dips from {low:.3g} m on (four samples "
                 "a wavelength): a shorter dip is not seen.")
    if short is not None:
        notes.append(f"Dips shorter than D1's band were searched in the mid-ordinate of a {SHORT_CHORD:g} m chord of "
                     f"the raw level from {short_threshold * 1e3:.3g} mm: {short_text}.")
    elif rec.measured.kind == "band":
        notes.append(f"A {rec.measured.name} recording barely holds dips shorter than its band's short edge "
                     f"({rec.measured.band[0]:g} m): such dips (joints, welds) are not screened here.")
    sections = _sections(rec, searched_signal(rec))
    return Screening(defects, sections, assessments, V, float(threshold), why, tuple(notes), options, unexplained, found,
                     rec.measured, rec.step, short_threshold, short_text)


def _robust_std(values):
    """1.4826 × the median absolute deviation of the finite values: the standard deviation of a normal
    background, not raised by the dips in it."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(1.4826 * np.median(np.abs(v - np.median(v)))) if v.size else 0.0


def _explained(found, m, threshold):
    """(the marks a cosine dip explains, the others): a mark whose fitted dip does not reach half the
    threshold in the searched signal ``m`` is no dip of that shape (a hump's flank, a wave of the
    background) — kept apart, counted, not judged."""
    explained = np.asarray(found["sagitta"] * _gain(m, np.clip(found["wavelength"], 1e-3, 500.0))) >= 0.5 * threshold
    kept = found[explained]
    kept.attrs = found.attrs
    return kept, found[~explained].copy()


def _candidates(found):
    """(row label, λ, α) of every candidate of every defect: its fit, and where λ is not resolved each
    wavelength consistent with the data with its best sagitta."""
    rows, lams, alphas = [], [], []
    for label, lam, alpha, ok, consistent in zip(found.index, found["wavelength"], found["sagitta"],
                                                 found["identifiable"], found["consistent"]):
        pairs = [(float(lam), float(alpha))]
        if not bool(ok):
            c = np.asarray(consistent, dtype=float)
            if c.size:
                pairs += [(float(x), float(a)) for x, a in c.T]
        for x, a in pairs:
            rows.append(label)
            lams.append(x)
            alphas.append(a)
    return np.array(rows, dtype=object), np.array(lams), np.array(alphas)


def _tabled(found, speed, options):
    """The verdicts the tables give for sure (:class:`railnb.ranking.Ranking`), by row label: the rows
    whose every candidate the paper's model judges more than the band from every limit, that pass,
    and whose dynamics surely pass at every speed below (so that the allowable speed is the line
    speed's). Returns {label: (λ, α, contact force, allowable sagitta, utilisation, governed by, n)}."""
    if found.empty:
        return {}
    labels, lams, alphas = _candidates(found)
    rails = np.array(["both" if found.at[label, "rail"] == "both" else "one" for label in labels], dtype=object)
    inside = (lams >= limits.D1_TABLE_RANGE[0]) & (lams <= limits.D1_TABLE_RANGE[1])
    if not inside.any():
        return {}
    r = ranking.Ranking(lams[inside], rails[inside], options["case"], options["vehicle"],
                        track_class=options["track_class"], traffic=options["traffic"], curve=options["curve"],
                        damping_ratio=options["damping_ratio"])
    j = r.judge(alphas[inside], speed)
    low = min(5.0 * _KMH, 0.5 * speed)
    calm = r.surely_pass_below(alphas[inside], speed, low)
    good = np.zeros(lams.size, dtype=bool)
    good[inside] = j.sure & j.acceptable
    beam = np.zeros(lams.size, dtype=bool)
    beam[inside] = j.model == "beam"
    at = np.full(lams.size, -1)
    at[inside] = np.arange(inside.sum())
    out, provisional = {}, []
    for label in found.index:
        mine = np.flatnonzero(labels == label)
        if not inside[mine].all():
            continue
        k = mine[int(np.argmax(j.utilisation[at[mine]]))]  # the most unfavourable candidate
        i = at[k]
        if good[mine].all() and calm[i]:
            out[label] = (float(lams[k]), float(alphas[k]), float(j.contact_force[i]), float(j.allowable_sagitta[i]),
                          float(j.utilisation[i]), str(j.governed_by[i]), float(j.frequency_ratio[i]), mine.size - 1,
                          "paper", speed)
        elif beam[mine].any() and not options.get("beam_verdicts", False):
            provisional.append((label, k, i, mine.size - 1))
    if provisional:  # the beam model's ground, judged off the tables with the paper's increment raised
        idx = np.array([i for _, _, i, _ in provisional])
        allowed = ranking.Ranking(r.wavelengths[idx], r.rails[idx], options["case"], options["vehicle"],
                                  track_class=options["track_class"], traffic=options["traffic"],
                                  curve=options["curve"], damping_ratio=options["damping_ratio"]
                                  ).allowable_speeds(alphas[inside][idx], speed, low)
        for (label, k, i, others), v in zip(provisional, allowed):
            out[label] = (float(lams[k]), float(alphas[k]), float(j.contact_force[i]), float(j.allowable_sagitta[i]),
                          float(j.utilisation[i]), str(j.governed_by[i]), float(j.frequency_ratio[i]), others,
                          "beam (provisional)", float(v))
    return out


def _judge(found, speed, options):
    """The verdict of each defect found, as the table's columns; ranked by utilisation. Read off the
    tables where they are sure (:func:`_tabled`), from :func:`railnb.assessment.assess` elsewhere."""
    case, vehicle = options["case"], options["vehicle"]
    tabled = _tabled(found, speed, options)
    rows, assessments = [], {}
    for i, row in found.iterrows():
        if i in tabled:
            lam, alpha, force, allowed, u, governed, n, others, model, allowed_speed = tabled[i]
            note = str(row.get("note") or "")
            if others:
                note = ((note + "; ") if note else "") + (f"λ not resolved: judged at the most unfavourable "
                                                          f"consistent λ, {lam:.3g} m ({others} considered)")
            if model != "paper":
                note = ((note + "; ") if note else "") + (
                    f"provisional: n = {n:.3g} < {assessment.PAPER_MODEL_FROM_N:g}, where the beam model gives the "
                    "verdict; here the paper's increment raised by the shipped map's lowest ratio "
                    "(Screening.assessment runs the beam model)")
            rows.append((lam, alpha, force, allowed, allowed_speed, u, governed, bool(u <= 1.0 and allowed_speed >= speed
                                                                                     * (1 - 1e-12)),
                         model, n, note, False))
            continue
        a, lam, alpha, allowed_speed, note = _verdict(row, speed, case, vehicle, options)
        if a is None:
            rows.append((lam, alpha, math.nan, math.nan, allowed_speed, math.inf, "not judged", False, "", math.nan,
                         note, True))
            continue
        assessments[i] = a
        rows.append((lam, alpha, float(a.criterion(assessment.WHEEL_FORCE).value), float(a.governing.allowable_sagitta),
                     float(allowed_speed), float(a.utilisation), a.governing.name, bool(a.acceptable), a.model,
                     float(a.value("frequency ratio")), note, True))
    columns = ["wavelength_used", "sagitta_used", "contact_force", "allowable_sagitta", "allowable_speed",
               "utilisation", "governed_by", "acceptable", "model", "frequency_ratio", "note", "exact"]
    verdicts = pd.DataFrame(rows, columns=columns, index=found.index)
    table = pd.concat([found.drop(columns=[c for c in ("note",) if c in found.columns]), verdicts], axis=1)
    order = table.sort_values(["utilisation", "chainage"], ascending=[False, True]).index
    table = table.loc[order]
    assessments = {k: assessments[k] for k in order if k in assessments}
    table.attrs = {"units": dict(DEFECT_COLUMNS), **{k: v for k, v in found.attrs.items() if k != "units"}}
    return table, assessments


def _screen_file(path, speed, read, kwargs):
    rec = read_csv(path, **read)
    s = screen(rec, speed, **kwargs)
    table = s.defects.copy()
    table.insert(0, "file", str(path))
    return table, s.sections.assign(file=str(path))


def screen_files(paths, speed, case=presets.CASE_STUDY, vehicle=None, *, read=None, client=None, max_workers=None,
                 **options):
    """Screen many recordings (a network): one table of every defect, with a ``file`` column.

    Each file is read with :func:`railnb.recording.read_csv` (``read``: its keywords) and screened
    with :func:`screen` (``options``: its keywords), on local processes or on a
    ``dask.distributed`` client: one code path, the same table as one after the other.

    Parameters
    ----------
    paths : sequence of path-like
        The recordings. [-]
    speed : float
        The line speed (all the files'). [m/s]
    case, vehicle
        As in :func:`screen`.
    read : dict
        Keywords of :func:`railnb.recording.read_csv` (``chainage``, ``left``, ``right``, ...).
    client : dask.distributed.Client, optional
        Screen the files on this cluster; by default local processes.
    max_workers : int, optional
        Local processes (default the machine's cores; 1: in this process).
    **options
        Keywords of :func:`screen`.

    Returns
    -------
    (pandas.DataFrame, pandas.DataFrame)
        The defects of every file, ranked by utilisation, and the sections, each with ``file``.
    """
    if read is None or "chainage" not in read:
        raise ValueError("read must be a dict of railnb.recording.read_csv's keywords, with at least 'chainage'; "
                         f"got {read!r}")
    paths = [str(p) for p in paths]
    if not paths:
        raise ValueError("paths must hold at least one recording; got none")
    kwargs = dict(case=case, vehicle=vehicle, **options)
    tasks = [(p, speed, dict(read), kwargs) for p in paths]
    if client is not None:
        futures = client.map(_screen_file, *zip(*tasks), pure=False)
        results = client.gather(futures)
    else:
        workers = max_workers or os.cpu_count() or 1
        if workers == 1 or len(tasks) == 1:
            results = [_screen_file(*t) for t in tasks]
        else:
            with ProcessPoolExecutor(max_workers=min(workers, len(tasks))) as pool:
                results = list(pool.map(_screen_file, *zip(*tasks)))
    defects = pd.concat([r[0] for r in results], ignore_index=True)
    defects = defects.sort_values(["utilisation", "file", "chainage"], ascending=[False, True, True],
                                  ignore_index=True)
    sections = pd.concat([r[1] for r in results], ignore_index=True)
    return defects, sections
