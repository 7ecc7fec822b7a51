r"""Compare screenings of one line over time: each defect matched across runs, its growth, when it reaches its limit.

A line recorded every few months shows its dips deepen. :func:`compare` takes two or more
screenings of the same line (:func:`railnb.recording.screen`), puts them on one chainage (the
first screening's, the **reference**: aligned by :func:`railnb.recording.align`, or given
their alignments), matches each defect across them, fits its sagitta's growth and forecasts the
date it reaches its allowable sagitta at the line speed: the maintenance list, soonest first.

Matching
--------
A defect of one run is the same as a defect of another when, on the reference's chainage, their
centres are within max(1 m, ¼ of the shorter wavelength) (:data:`MATCH_AT_LEAST`,
:data:`MATCH_WITHIN`), their wavelengths within a ratio of 1.5 or their ranges consistent with
the data overlapping (:data:`WAVELENGTH_RATIO`; as :func:`railnb.recording.find_defects` tells
one dip on two rails), and their rails the same or one of them ``"both"``. The runs are taken
in date order; a defect is compared with each row found so far at the mean of its centres. Where
a row has two candidates in a run, or a defect two rows, the match is **ambiguous**: nothing is
chosen, each defect of that run keeps a row of its own, and every row concerned says so
(``ambiguous``, ``note``).

Growth
------
Linear in time, by least squares over the dates t_i [years of 365.25 days] of the recordings
that show the defect (after its last drop, below):

.. math:: g = \frac{\sum_i (t_i - \bar t)(\alpha_i - \bar\alpha)}{S_{tt}}, \qquad
          S_{tt} = \sum_i (t_i - \bar t)^2, \qquad
          s_g = \sqrt{\frac{\sum_i r_i^2}{(n - 2)\, S_{tt}}} \quad (n \ge 3)

with r_i the residuals: ``growth`` g [m/year] and ``growth_std`` s_g, its standard error (from
three recordings on; NaN from two). A straight line through two or three points cannot show a
growth that accelerates: the forecast is that of the trend measured, no more.

The growth is **significant** when g > 2u, with u = max(s_g, σ_α/√S_tt): the residuals' standard
error, but never less than the one a fitted sagitta's scatter between runs σ_α
(``repeatability``, :data:`REPEATABILITY`, 0.5 mm) gives — three points can lie on a line by
chance, and two always do.

Status
------
* ``"maintained"``: the sagitta dropped between two recordings — by more than 30 % and more than
  3σ_α (:data:`DROP`), from a sighting whose searched signal was at least twice the threshold —
  or the defect vanished from a recording that covers it although its searched signal had been
  at least twice that recording's threshold (:data:`FOUND_AFTER_HALF`: it would have been found
  after any drop of less than half): tamped, or repaired. The growth is taken after the last
  drop only.
* ``"new"``: absent from the recording before its first sighting, which covers its place and
  would have found it at half the size it was first seen with (its searched signal then at least
  twice that recording's threshold).
* ``"growing"``: seen in at least two recordings since its last drop, with significant growth;
  ``"stable"``: every other defect, one seen once included.

An absence that tells nothing — a defect near the threshold, which a run's noise lets through or
not — makes a defect neither new nor maintained; the note says where it was not found. A
recording covers a place if the place, put on the recording's own chainage, lies within its
gap-free segments (given ``recordings``) or else its screening's 200 m sections (the first and
last cut to their share of the samples); a recording that does not cover a defect's place says
nothing of it.

Forecast
--------
Every criterion of the paper's model is linear in the sagitta, so the allowable sagitta α_allow
does not depend on α: it is the latest sighting's sagitta over its utilisation at the line speed
(the screening's verdict, :attr:`railnb.recording.Screening.defects`: read off
:class:`railnb.ranking.Ranking`'s tables where they are sure, from
:func:`railnb.assessment.assess` elsewhere), and its ``governed_by`` names the criterion. Where
the screening judged at the most unfavourable wavelength consistent with the data (λ not
resolved), α/u is the fitted sagitta's limit at that verdict. Where the beam model judges
(n < 2) the allowable sagitta depends on α a little (the contact's stiffness): α/u is its value
at the latest sagitta, the linearisation there. Then, with α and t the latest sighting's,

.. math:: t_{limit} = t + \frac{\alpha_{allow} - \alpha}{g}, \qquad
          t_{earliest,\ latest} = t + \frac{\alpha_{allow} - \alpha}{g \pm u}

(``limit_date``, ``limit_date_earliest``, ``limit_date_latest``, to the day; NaT for a latest
beyond reach, g − u ≤ 0, and for any date more than :data:`HORIZON` years ahead). A defect whose
growth is not significant gets no ``limit_date`` (NaT) but the earliest date g + u gives, and a
note that says so: an uncertain growth never hides behind a late date. A defect already over its
limit gets the date it crossed it — interpolated between the two recordings around the crossing,
or the first recording since its last drop that shows it over — as each of the three dates,
whatever its growth.

A defect seen once has no measured growth:

* new, seen once: it grew from under the threshold at the recording before (its sagitta then
  below α b_thr/P, with P its searched signal now and b_thr that recording's threshold) or from
  zero, so its growth lies between α(1 − b_thr/P)/Δt and α/Δt: ``growth`` is the faster,
  ``limit_date`` and ``limit_date_earliest`` from it, ``limit_date_latest`` from the slower;
* maintained, seen once since its drop: the growth it had before the drop (if it grew), ± its u;
* otherwise, after an absence that tells nothing: no date, and ``limit_date_earliest`` from the
  fastest growth from zero then, α/Δt.

The note says which.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import presets
from .._validation import check
from .alignment import Alignment, align
from .records import Recording, read_csv
from .screening import Screening, screen

__all__ = ["MATCH_AT_LEAST", "MATCH_WITHIN", "WAVELENGTH_RATIO", "REPEATABILITY", "DROP", "DROP_REPEATABILITY",
           "SIGNIFICANT", "FOUND_AFTER_HALF", "HORIZON", "GROWTH_UNITS", "Comparison", "compare", "compare_files"]

#: Two runs' defects match within at least this distance of their centres. [m]
MATCH_AT_LEAST = 1.0
#: ... or within this fraction of the shorter wavelength. [-]
MATCH_WITHIN = 0.25
#: ... with wavelengths within this ratio (or consistent ranges that overlap). [-]
WAVELENGTH_RATIO = 1.5
#: The scatter of a fitted sagitta between runs of one line, σ_α: on the shipped growth runs (four runs,
#: their own noise a fifth of the background's), the stable dips' fitted sagittas scattered by 0.3–0.5 mm. [m]
REPEATABILITY = 0.5e-3
#: A drop between two recordings is maintenance when the sagitta falls by more than this fraction ... [-]
DROP = 0.3
#: ... and by more than this many σ_α. [-]
DROP_REPEATABILITY = 3.0
#: Growth is significant above this many standard errors. [-]
SIGNIFICANT = 2.0
#: A vanished defect counts as maintained if its searched signal had been at least this many thresholds. [-]
FOUND_AFTER_HALF = 2.0
#: No date is forecast further than this many years after the latest recording. [year]
HORIZON = 100.0
_YEAR = np.timedelta64(int(365.25 * 86400), "s")

#: The unit of each column of :attr:`Comparison.defects` (and of each ``sagitta_<date>``: m).
GROWTH_UNITS = {"chainage": "m", "rail": "", "wavelength": "m", "sagitta": "m", "growth": "m/year",
                "growth_std": "m/year", "allowable_sagitta": "m", "governed_by": "", "limit_date": "date",
                "limit_date_earliest": "date", "limit_date_latest": "date", "status": "", "recordings": "-",
                "first_seen": "date", "last_seen": "date", "ambiguous": "", "note": ""}


@dataclass(frozen=True, eq=False)
class Comparison:
    """Screenings of one line compared over time (:func:`compare`).

    Attributes
    ----------
    defects : pandas.DataFrame
        One row per defect seen in any recording, sorted by ``limit_date``, soonest first (NaT
        last, then by ``limit_date_earliest``): ``chainage`` [m, the reference's, the mean of its
        sightings], ``rail``, ``wavelength`` [m, the latest sighting's fit], ``sagitta`` [m, in
        the latest recording; NaN if not found there], ``sagitta_<date>`` [m] per recording,
        ``growth`` [m/year], ``growth_std`` [m/year], ``allowable_sagitta`` [m], ``governed_by``,
        ``limit_date``, ``limit_date_earliest``, ``limit_date_latest``, ``status``
        ("growing", "stable", "new", "maintained"), ``recordings`` (how many show it),
        ``first_seen``, ``last_seen``, ``ambiguous``, ``note``. Units in ``attrs["units"]``.
    dates : tuple of pandas.Timestamp
        Each screening's date, in the order given.
    alignments : tuple
        Each screening's :class:`railnb.recording.Alignment` onto the reference (the first), None
        for the reference and for screenings taken as aligned.
    speed : float
        The line speed of the latest screening, whose verdicts the forecast uses. [m/s]
    repeatability : float
        σ_α, the scatter of a fitted sagitta between runs. [m]
    notes : tuple of str
        What the table does not say by itself.
    """

    defects: pd.DataFrame
    dates: tuple
    alignments: tuple
    speed: float
    repeatability: float
    notes: tuple = ()

    @property
    def maintenance(self) -> pd.DataFrame:
        """The defects that reach their limit on a forecast date (``limit_date`` not NaT), soonest first."""
        return self.defects[self.defects["limit_date"].notna()]

    def csv_text(self) -> str:
        """:attr:`defects` as CSV text with a row of units under the names (dates as YYYY-MM-DD, empty for
        none), SI, the maintenance list's order."""
        table = self.defects.copy()
        units = table.attrs.get("units", {})
        header = [units.get(c, "m" if c.startswith("sagitta_") else "") for c in table.columns]
        for c in table.columns:
            if pd.api.types.is_datetime64_any_dtype(table[c]):
                table[c] = table[c].dt.strftime("%Y-%m-%d")
        body = table.astype(object).where(table.notna(), "")
        return pd.concat([pd.DataFrame([header], columns=table.columns), body], ignore_index=True).to_csv(
            index=False, lineterminator="\n")

    def to_csv(self, path):
        """Write :meth:`csv_text` to ``path`` (UTF-8; parent folders are created). Returns the path."""
        from pathlib import Path

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.csv_text(), encoding="utf-8")
        return path


def _dates(dates, n):
    if isinstance(dates, (str, bytes)) or not hasattr(dates, "__len__"):
        raise ValueError(f"dates must be a sequence of dates, one per screening ({n}); got {dates!r:.80}")
    if len(dates) != n:
        raise ValueError(f"dates must hold one date per screening ({n}); got {len(dates)}")
    out = []
    for i, d in enumerate(dates):
        try:
            t = pd.Timestamp(d)
        except (TypeError, ValueError):
            raise ValueError(f"dates[{i}] must be a date (datetime64, ISO str, pandas.Timestamp, datetime); "
                             f"got {d!r}") from None
        if t is pd.NaT:
            raise ValueError(f"dates[{i}] must be a date; got {d!r}")
        out.append(t.tz_localize(None) if t.tzinfo is not None else t)
    if len(set(out)) != len(out):
        raise ValueError(f"dates must differ: one recording per date; got {[str(t) for t in out]}")
    return out


def _coverage(screening, recording):
    """The chainage intervals [a, b] the screening's recording holds, in its own chainage: its segments if the
    recording is given, else its 200 m sections (the first and last cut to their share of samples)."""
    if recording is not None:
        c = recording.chainage
        return [(float(c[a]), float(c[b - 1])) for a, b in recording.segments]
    sections = screening.sections
    if sections.empty:
        return []
    rows = sections.groupby("start", sort=True)["samples"].max()
    full = float(rows.median())
    starts = rows.index.to_numpy(dtype=float)
    length = float(sections["end"].iloc[0] - sections["start"].iloc[0])
    intervals = []
    for j, (s, count) in enumerate(zip(starts, rows.to_numpy(dtype=float))):
        a, b = s, s + length
        share = min(count / full, 1.0) * length if full > 0 else length
        if j == 0:
            a = b - share
        if j == len(starts) - 1:
            b = a + share if j > 0 else b
        if intervals and abs(intervals[-1][1] - a) < 1e-9:
            intervals[-1] = (intervals[-1][0], b)
        else:
            intervals.append((a, b))
    return intervals


def _covering(intervals, alignment):
    """Whether a reference chainage x lies within ``intervals`` of a recording's own chainage."""
    def covers(x):
        own = x if alignment is None else alignment.from_reference(x)
        return any(a <= own <= b for a, b in intervals)
    return covers


def _similar(lam1, range1, lam2, range2):
    ratio = max(lam1, lam2) / min(lam1, lam2) <= WAVELENGTH_RATIO
    overlap = range1[0] <= range2[1] and range2[0] <= range1[1]
    return ratio or overlap


def _rails_match(r1, r2):
    return r1 == r2 or "both" in (r1, r2)


class _Row:
    """One defect followed across the recordings: its sightings {recording: (reference chainage, table row)}."""

    def __init__(self, k, x, row, ambiguous_note=""):
        self.seen = {k: (x, row)}
        self.latest = k  # the recordings come in date order: the last one added is the latest
        self._sum = x
        self.skipped = {}  # recording -> why (an ambiguous match)
        self.born_ambiguous = bool(ambiguous_note)
        self.notes = [ambiguous_note] if ambiguous_note else []

    @property
    def chainage(self):
        return self._sum / len(self.seen)

    def add(self, k, x, row):
        self.seen[k] = (x, row)
        self.latest = k
        self._sum += x

    @property
    def last(self):
        return self.seen[self.latest][1]

    def matches(self, x, row):
        last = self.last
        lam1, lam2 = float(last["wavelength"]), float(row["wavelength"])
        within = max(MATCH_AT_LEAST, MATCH_WITHIN * min(lam1, lam2))
        return (abs(self.chainage - x) <= within and _rails_match(last["rail"], row["rail"])
                and _similar(lam1, (last["wavelength_low"], last["wavelength_high"]), lam2,
                             (row["wavelength_low"], row["wavelength_high"])))


def _components(n_rows, n_defects, pairs):
    """Connected components of the bipartite graph of candidate pairs (row, defect): lists of (rows, defects)."""
    parent = list(range(n_rows + n_defects))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for r, d in pairs:
        parent[find(r)] = find(n_rows + d)
    groups = {}
    for r, d in pairs:
        groups.setdefault(find(r), (set(), set()))
        groups[find(r)][0].add(r)
        groups[find(r)][1].add(d)
    return list(groups.values())


def _match(tables, order, dates):
    """Follow every defect across the recordings, in date order (module docstring). Returns the rows."""
    rows = []
    for k in order:
        table = tables[k]
        xs = table["_x"].to_numpy(dtype=float)
        centres = np.array([r.chainage for r in rows]) if rows else np.zeros(0)
        sort = np.argsort(centres)
        sorted_centres = centres[sort]
        pairs = []
        records = table.to_dict("records")  # plain dicts: a pandas row per access cost most of the matching
        for d, (x, row) in enumerate(zip(xs, records)):
            reach = max(MATCH_AT_LEAST, MATCH_WITHIN * float(row["wavelength"]))
            lo, hi = np.searchsorted(sorted_centres, [x - reach, x + reach + 1e-9])
            pairs += [(int(sort[j]), d) for j in range(lo, hi) if rows[int(sort[j])].matches(x, row)]
        matched = set()
        for members, defects in _components(len(rows), len(table), pairs):
            if len(members) == 1 and len(defects) == 1:
                r, d = next(iter(members)), next(iter(defects))
                rows[r].add(k, float(xs[d]), records[d])
                matched.add(d)
                continue
            near = ", ".join(f"{rows[r].chainage:.1f} m" for r in sorted(members))
            found = ", ".join(f"{xs[d]:.1f} m" for d in sorted(defects))
            note = (f"ambiguous on {dates[k]:%Y-%m-%d}: defects at {found} and rows at {near} within the matching "
                    "tolerance; not matched")
            for r in members:
                rows[r].skipped[k] = note
                rows[r].notes.append(note)
            for d in defects:
                rows.append(_Row(k, float(xs[d]), records[d], note))
                matched.add(d)
        for d in range(len(table)):
            if d not in matched:
                rows.append(_Row(k, float(xs[d]), records[d]))
    return rows


def _least_squares(t, alpha):
    """(g, s_g or NaN, S_tt) of the straight line through (t, α)."""
    t, alpha = np.asarray(t, dtype=float), np.asarray(alpha, dtype=float)
    tt = t - t.mean()
    stt = float(np.sum(tt * tt))
    g = float(np.sum(tt * (alpha - alpha.mean())) / stt)
    if t.size < 3:
        return g, math.nan, stt
    residual = alpha - alpha.mean() - g * tt
    return g, float(np.sqrt(np.sum(residual ** 2) / ((t.size - 2) * stt))), stt


def _date(t0, years):
    """t0 + years, to the day."""
    return (t0 + pd.to_timedelta(years * 365.25, unit="D")).normalize()


def _history(row, order, covered, thresholds, repeatability):
    """The row's sightings in date order, its drops, where its growth series starts, and its absences."""
    sightings, drops, start = [], [], 0
    before_first, quiet = [], []  # absences before the first sighting; absences that tell nothing
    last, gone = None, False
    for k in order:
        if k in row.seen:
            now = row.seen[k][1]
            if last is not None and not gone:
                before = row.seen[last][1]
                a0, a1 = float(before["sagitta"]), float(now["sagitta"])
                clear = float(before["peak"]) >= FOUND_AFTER_HALF * thresholds[k]
                if clear and a0 - a1 > max(DROP * a0, DROP_REPEATABILITY * repeatability):
                    drops.append((last, k, "drop"))
                    start = len(sightings)
            sightings.append(k)
            last, gone = k, False
        elif k in row.skipped or not covered[k](row.chainage):
            continue
        elif last is None:
            before_first.append(k)
        elif not gone and float(row.seen[last][1]["peak"]) >= FOUND_AFTER_HALF * thresholds[k]:
            drops.append((last, k, "vanished"))  # it would have been found after any drop of less than half
            start, gone = len(sightings), True
        elif not gone:
            quiet.append(k)
    return sightings, drops, start, before_first, quiet


def _forecast(row, order, dates, years, covered, thresholds, repeatability):
    """(status, the growth and forecast columns, notes) of one row (module docstring)."""
    sightings, drops, start, before_first, quiet = _history(row, order, covered, thresholds, repeatability)
    notes = list(row.notes)
    first, last_k = sightings[0], sightings[-1]
    last = row.seen[last_k][1]
    out = dict(growth=math.nan, growth_std=math.nan, allowable_sagitta=math.nan, governed_by=str(last["governed_by"]),
               limit_date=pd.NaT, limit_date_earliest=pd.NaT, limit_date_latest=pd.NaT)
    # new: absent from a covering recording before, where it would have been found at half the size first seen
    absent = before_first[-1] if before_first else None
    new = absent is not None and not row.born_ambiguous and \
        float(row.seen[first][1]["peak"]) >= FOUND_AFTER_HALF * thresholds[absent]
    if absent is not None and not new and not row.born_ambiguous:
        notes.append(f"not found on {dates[absent]:%Y-%m-%d}, when it may have been just under the threshold")
    if quiet:
        notes.append("not found on " + ", ".join(f"{dates[k]:%Y-%m-%d}" for k in quiet)
                     + " (near the threshold: not taken for a drop)")
    for k_before, k_after, how in drops:
        notes.append(f"{'dropped' if how == 'drop' else 'vanished'} between {dates[k_before]:%Y-%m-%d} and "
                     f"{dates[k_after]:%Y-%m-%d} (maintained?): growth taken after it")
    series = sightings[start:]
    if drops and drops[-1][2] == "vanished" and start == len(sightings):
        notes.append(f"not found since {dates[drops[-1][1]]:%Y-%m-%d} although it would have been after any drop of "
                     "less than half: repaired?")
        return "maintained", out, notes
    t = [years[k] for k in series]
    alpha = [float(row.seen[k][1]["sagitta"]) for k in series]
    g = u = g_low = math.nan
    dated = False  # the growth gives the dates (a measured trend, or the bounds of a new dip)
    if len(series) >= 2:
        g, s_g, stt = _least_squares(t, alpha)
        u = repeatability / math.sqrt(stt) if not np.isfinite(s_g) else max(s_g, repeatability / math.sqrt(stt))
        out.update(growth=g, growth_std=s_g)
        dated = g > SIGNIFICANT * u
        g_low = g - u
    elif new and start == 0:  # seen once since it appeared: between the bounds its absence sets
        dt = years[first] - years[absent]
        peak = float(row.seen[first][1]["peak"])
        g, g_low = alpha[0] / dt, alpha[0] * (1.0 - thresholds[absent] / peak) / dt
        u = 0.0
        out.update(growth=g)
        dated = True
        notes.append(f"new since {dates[absent]:%Y-%m-%d} and seen once: growth between {g_low * 1e3:.3g} mm/year "
                     f"(from under the threshold then) and {g * 1e3:.3g} mm/year (from zero then), the faster taken")
    elif drops and start > 0 and len(sightings[:start]) >= 2:  # seen once since its drop: as before it
        prior = sightings[:start]
        g, s_g, stt = _least_squares([years[k] for k in prior], [float(row.seen[k][1]["sagitta"]) for k in prior])
        u = repeatability / math.sqrt(stt) if not np.isfinite(s_g) else max(s_g, repeatability / math.sqrt(stt))
        g_low = g - u
        if g > 0.0:
            out.update(growth=g)
            dated = True
            notes.append(f"seen once since the drop: growth taken as before it, {g * 1e3:.3g} mm/year")
        else:
            g = math.nan
            notes.append("seen once since the drop, and not growing before it: no growth measured, no date")
    elif absent is not None:  # seen once, near the threshold before: the fastest growth from zero then
        dt = years[first] - years[absent]
        g, u = alpha[0] / dt, 0.0
        notes.append(f"seen once: no growth measured; from zero on {dates[absent]:%Y-%m-%d} it would grow "
                     f"{g * 1e3:.3g} mm/year at most")
        g_low = math.nan
    else:
        notes.append("seen once: no growth measured, no date")
    status = "maintained" if drops else "new" if new else "growing" if len(series) >= 2 and dated else "stable"
    u_last, a_last = float(last["utilisation"]), float(last["sagitta"])
    if not (np.isfinite(u_last) and u_last > 0.0 and a_last > 0.0):
        notes.append(f"not judged on {dates[last_k]:%Y-%m-%d}: no forecast")
        return status, out, notes
    allow = a_last / u_last  # linear in the sagitta (module docstring)
    out.update(allowable_sagitta=allow)
    over = [j for j, a in enumerate(alpha) if a >= allow]
    if over:  # over its limit: the crossing, measured
        j = over[0]
        if j == 0:
            when = dates[series[0]].normalize()
            notes.append(f"over its limit when seen on {when:%Y-%m-%d}")
        else:
            f = (allow - alpha[j - 1]) / (alpha[j] - alpha[j - 1])
            when = _date(dates[series[j - 1]], f * (t[j] - t[j - 1]))
            notes.append(f"over its limit since {when:%Y-%m-%d} (interpolated between the recordings)")
        out.update(limit_date=when, limit_date_earliest=when, limit_date_latest=when)
        return status, out, notes
    room, t_last = allow - a_last, dates[last_k]

    def ahead(rate):
        return _date(t_last, room / rate) if rate > 0.0 and room / rate <= HORIZON else pd.NaT

    spread = u if np.isfinite(u) else 0.0
    if dated:
        out.update(limit_date=ahead(g), limit_date_earliest=ahead(g + spread),
                   limit_date_latest=ahead(g_low) if np.isfinite(g_low) else pd.NaT)
        if pd.isna(out["limit_date"]):
            notes.append(f"reaches its limit more than {HORIZON:g} years ahead at this growth")
    elif np.isfinite(g):
        out.update(limit_date_earliest=ahead(g + spread))
        if len(series) >= 2:
            bound = (f"at +1 standard error it would reach its limit on {out['limit_date_earliest']:%Y-%m-%d}"
                     if pd.notna(out["limit_date_earliest"]) else "not at +1 standard error either")
            notes.append(f"growth not significant ({g * 1e3:+.2g} ± {spread * 1e3:.2g} mm/year): no date; {bound}")
    return status, out, notes


def compare(screenings, dates, *, alignments=None, recordings=None, max_offset=50.0, window=None,
            repeatability=REPEATABILITY) -> Comparison:
    r"""Two or more screenings of one line compared: every defect matched, its growth, when it reaches its limit.

    .. math:: t_{limit} = t + \frac{\alpha_{allow} - \alpha}{g}, \qquad
              g = \frac{\sum (t_i - \bar t)(\alpha_i - \bar\alpha)}{\sum (t_i - \bar t)^2}

    (module docstring: matching, growth, status, forecast).

    Parameters
    ----------
    screenings : sequence of Screening
        The screenings of one line (:func:`railnb.recording.screen`), at least two; the first
        is the reference, on whose chainage the table is. [-]
    dates : sequence of date
        Each screening's recording date (numpy.datetime64, ISO str, pandas.Timestamp,
        datetime), all different; any order. [-]
    alignments : sequence of Alignment or None, optional
        ``alignments[i]`` maps screening i's chainage onto the reference's
        (:func:`railnb.recording.align`); None for the reference (``alignments[0]``) and for a
        screening taken as aligned. [-]
    recordings : sequence of Recording, optional
        The screenings' recordings: aligned onto the first with :func:`railnb.recording.align`
        (``max_offset``, ``window``) where ``alignments`` is not given, and telling exactly
        where each covers the line (else each screening's 200 m sections tell it). Without
        ``alignments`` or ``recordings`` the chainages are taken as aligned. [-]
    max_offset, window : float, optional
        As in :func:`railnb.recording.align`. [m]
    repeatability : float, optional
        σ_α, the scatter of a fitted sagitta between runs, > 0 (default :data:`REPEATABILITY`,
        0.5 mm). [m]

    Returns
    -------
    Comparison
        ``defects`` sorted by ``limit_date``, soonest first (:class:`Comparison`).

    Raises
    ------
    ValueError
        Fewer than two screenings; dates not one per screening, not dates, or repeated;
        alignments or recordings not one per screening; an alignment refused
        (:func:`railnb.recording.align`).

    Examples
    --------
    A 2 km line recorded three times, a year apart: a 10 m dip in both rails deepening by
    3 mm a year, another that stays at 9 mm, the runs' chainage a few metres off. The growth
    comes back at 2.95 mm/year, its standard error 0.01 mm/year; the dates' range is that of
    the larger σ_α/√S_tt = 0.5/√2 = 0.35 mm/year:

    >>> from railnb.recording import screen, synthetic
    >>> def run(year, drift):
    ...     dips = [(600.0, 10.0, 0.012 + 0.003 * year, "both"), (1400.0, 12.0, 0.009, "both")]
    ...     return synthetic(2000.0, 0.5, dips=dips, seed=4, drift=drift)
    >>> runs = [run(0, None), run(1, (3.0, 0.0)), run(2, (-2.0, 0.0))]
    >>> screenings = [screen(r, 160 / 3.6, track_class=6) for r in runs]
    >>> c = compare(screenings, ["2024-05-01", "2025-05-01", "2026-05-01"], recordings=runs)
    >>> [round(a.offset, 1) for a in c.alignments[1:]]
    [-3.0, 2.0]
    >>> table = c.defects.set_index(c.defects["chainage"].round(0))
    >>> row = table.loc[600.0]
    >>> row["status"], round(float(row["growth"]) * 1e3, 2), round(float(row["growth_std"]) * 1e3, 2)
    ('growing', 2.95, 0.01)
    >>> round(float(row["allowable_sagitta"]) * 1e3, 1), row["governed_by"]
    (25.4, '49 CFR 213.331 class 6, 62 ft chord')
    >>> str(row["limit_date"].date()), str(row["limit_date_earliest"].date()), str(row["limit_date_latest"].date())
    ('2029-02-27', '2028-11-08', '2029-07-18')
    >>> table.loc[1400.0, "status"], table.loc[1400.0, "limit_date"]
    ('stable', NaT)
    """
    screenings = list(screenings) if not isinstance(screenings, Screening) else [screenings]
    if len(screenings) < 2:
        raise ValueError(f"screenings must hold at least two screenings of one line to compare; got {len(screenings)}")
    for i, s in enumerate(screenings):
        if not isinstance(s, Screening):
            raise ValueError(f"screenings[{i}] must be a railnb.recording.Screening (railnb.recording.screen); got "
                             f"{type(s).__name__}")
    n = len(screenings)
    when = _dates(dates, n)
    repeatability = float(check("repeatability", repeatability, "m", 0.0, low_open=True))
    if recordings is not None:
        recordings = list(recordings)
        if len(recordings) != n or not all(isinstance(r, Recording) for r in recordings):
            raise ValueError(f"recordings must hold one railnb.recording.Recording per screening ({n}); got "
                             f"{[type(r).__name__ for r in recordings]}")
    notes = []
    if alignments is not None:
        alignments = list(alignments)
        if len(alignments) != n or not all(a is None or isinstance(a, Alignment) for a in alignments):
            raise ValueError(f"alignments must hold one railnb.recording.Alignment or None per screening ({n}); got "
                             f"{[type(a).__name__ for a in alignments]}")
        if alignments[0] is not None:
            raise ValueError("alignments[0] must be None: the first screening is the reference the others are "
                             f"aligned onto; got an Alignment of offset {alignments[0].offset:+.3g} m")
    elif recordings is not None:
        alignments = [None] + [align(recordings[0], r, max_offset=max_offset, window=window) for r in recordings[1:]]
    else:
        alignments = [None] * n
        notes.append("No alignments or recordings given: the screenings' chainages are taken as aligned.")
    order = sorted(range(n), key=lambda i: when[i])
    t0 = when[order[0]]
    years = {i: float((when[i] - t0) / pd.Timedelta(days=365.25)) for i in range(n)}
    tables, covered = {}, {}
    for i, s in enumerate(screenings):
        table = s.defects.reset_index(drop=True)
        a = alignments[i]
        table["_x"] = table["chainage"].to_numpy(dtype=float) if a is None else \
            np.atleast_1d(a.to_reference(table["chainage"].to_numpy(dtype=float)))
        tables[i] = table
        intervals = _coverage(s, None if recordings is None else recordings[i])
        covered[i] = _covering(intervals, a)
    rows = _match(tables, order, when)
    thresholds = {i: s.threshold for i, s in enumerate(screenings)}
    latest = order[-1]
    labels = {i: f"sagitta_{when[i]:%Y-%m-%d}" for i in order}
    if len(set(labels.values())) < n:
        labels = {i: f"sagitta_{when[i].isoformat()}" for i in order}
    records = []
    for row in rows:
        status, out, row_notes = _forecast(row, order, when, years, covered, thresholds, repeatability)
        last = row.seen[max(row.seen, key=order.index)][1]
        record = {"chainage": row.chainage, "rail": last["rail"], "wavelength": float(last["wavelength"]),
                  "sagitta": float(row.seen[latest][1]["sagitta"]) if latest in row.seen else math.nan}
        for i in order:
            record[labels[i]] = float(row.seen[i][1]["sagitta"]) if i in row.seen else math.nan
        seen_dates = sorted(when[k] for k in row.seen)
        record.update(out)
        record.update(status=status, recordings=len(row.seen), first_seen=seen_dates[0], last_seen=seen_dates[-1],
                      ambiguous=bool(row.skipped) or row.born_ambiguous, note="; ".join(dict.fromkeys(row_notes)))
        records.append(record)
    columns = ["chainage", "rail", "wavelength", "sagitta", *[labels[i] for i in order], "growth", "growth_std",
               "allowable_sagitta", "governed_by", "limit_date", "limit_date_earliest", "limit_date_latest", "status",
               "recordings", "first_seen", "last_seen", "ambiguous", "note"]
    table = pd.DataFrame.from_records(records, columns=columns)
    for name in ("limit_date", "limit_date_earliest", "limit_date_latest", "first_seen", "last_seen"):
        table[name] = pd.to_datetime(table[name])
    table = table.sort_values(["limit_date", "limit_date_earliest", "chainage"], na_position="last", kind="stable",
                              ignore_index=True)
    units = {**GROWTH_UNITS, **{labels[i]: "m" for i in order}}
    table.attrs.update(units={c: units[c] for c in columns}, reference=0, repeatability=repeatability)
    speeds = {round(s.speed, 9) for s in screenings}
    if len(speeds) > 1:
        notes.append(f"The screenings were made at different line speeds; the forecast uses each defect's latest "
                     f"verdict (the latest screening's speed {screenings[latest].speed * 3.6:.0f} km/h).")
    notes += [("Growth is linear in time (least squares over the recordings since the last drop): it cannot see a "
               "growth that accelerates."),
              ("The allowable sagitta is the latest verdict's: the sagitta over its utilisation at the line speed "
               "(linear in the sagitta for the paper's model; the beam model's linearised at the latest sagitta).")]
    return Comparison(table, tuple(when), tuple(alignments), float(screenings[latest].speed), repeatability,
                      tuple(notes))


def _compare_line(name, items, speed, read, screen_options, align_options, repeatability):
    """One line's comparison: its files read, screened, aligned onto the first and compared."""
    dates = [d for d, _ in items]
    recordings = [read_csv(path, **read) for _, path in items]
    screenings = [screen(r, speed, **screen_options) for r in recordings]
    c = compare(screenings, dates, recordings=recordings, repeatability=repeatability, **align_options)
    table = c.defects.copy()
    table.insert(0, "line", str(name))
    return table, c


def compare_files(lines, speed, case=presets.CASE_STUDY, vehicle=None, *, read=None, client=None, max_workers=None,
                  max_offset=50.0, window=None, repeatability=REPEATABILITY, **options):
    """Compare the recordings of a network: per line, its files read, screened, aligned and compared.

    Each line is one task — its files read with :func:`railnb.recording.read_csv` (``read``),
    screened with :func:`railnb.recording.screen` (``options``), aligned onto its first file and
    compared (:func:`compare`) — on local processes or on a ``dask.distributed`` client: one
    code path, the same table as one after the other.

    Parameters
    ----------
    lines : mapping
        ``{line name: [(date, path), ...]}``, at least two files a line; the first of each
        line is its reference. [-]
    speed : float
        The line speed (all the lines'). [m/s]
    case, vehicle
        As in :func:`railnb.recording.screen`.
    read : dict
        Keywords of :func:`railnb.recording.read_csv`, with at least ``chainage``.
    client : dask.distributed.Client, optional
        Compare the lines on this cluster; by default local processes.
    max_workers : int, optional
        Local processes (default the machine's cores; 1: in this process).
    max_offset, window, repeatability
        As in :func:`compare`.
    **options
        Keywords of :func:`railnb.recording.screen`.

    Returns
    -------
    (pandas.DataFrame, dict)
        Every line's defects with a ``line`` column, sorted by ``limit_date`` (soonest first,
        then line and chainage; a line's ``sagitta_<date>`` columns NaN on the others), and
        ``{line name: Comparison}``.
    """
    if read is None or "chainage" not in read:
        raise ValueError("read must be a dict of railnb.recording.read_csv's keywords, with at least 'chainage'; "
                         f"got {read!r}")
    if not hasattr(lines, "items") or not lines:
        raise ValueError(f"lines must be a mapping {{line name: [(date, path), ...]}} with at least one line; got "
                         f"{lines!r:.80}")
    tasks = []
    for name, items in lines.items():
        items = [tuple(item) for item in items]
        if len(items) < 2 or any(len(item) != 2 for item in items):
            raise ValueError(f"lines[{name!r}] must hold at least two (date, path) pairs; got {items!r:.80}")
        tasks.append((name, [(d, str(p)) for d, p in items], speed, dict(read), dict(case=case, vehicle=vehicle,
                      **options), dict(max_offset=max_offset, window=window), repeatability))
    if client is not None:
        results = client.gather(client.map(_compare_line, *zip(*tasks), pure=False))
    else:
        workers = max_workers or os.cpu_count() or 1
        if workers == 1 or len(tasks) == 1:
            results = [_compare_line(*t) for t in tasks]
        else:
            with ProcessPoolExecutor(max_workers=min(workers, len(tasks))) as pool:
                results = list(pool.map(_compare_line, *zip(*tasks)))
    table = pd.concat([r[0] for r in results], ignore_index=True)
    table = table.sort_values(["limit_date", "limit_date_earliest", "line", "chainage"], na_position="last",
                              kind="stable", ignore_index=True)
    return table, {name: r[1] for name, r in zip(lines, results)}
