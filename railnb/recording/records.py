r"""A track recording, read into railnb's conventions: the edge between a recording car's file and the models.

A recording car hands over longitudinal level along the line, one or two rails, as a file
whose shape is the car's, not railnb's — a units row under the header, ``;`` or tab with
decimal commas, a header in GBK or Latin-1, chainage as km and metres and decreasing, flag
and event columns, gaps (issue 25 lists the shapes seen in exports; the tests write a file
of each). This module reads it into a :class:`Recording` whose every quantity is stated:

* **chainage** [m], increasing along the record. A file whose chainage decreases (the car ran
  against the kilometre direction) is reversed, and the recording's notes say so; left and
  right stay as the file names them (a file does not say whether they refer to the direction
  of travel or to the kilometres, so railnb does not swap them).
* **longitudinal level** of each rail [m], **downward positive** — railnb's physics and FRA's
  profile ("down is positive", 49 CFR 213.65). A file positive upward is read with
  ``sign=-1``.
* **what was measured** (:class:`Measurement`): the profile itself (``"raw"``), a band-passed
  level (``"D1"``, ``"D2"``: EN 13848-1's bands, in railnb's stated reading of their filter,
  :class:`railnb._bandpass.Reading`), or a chord mid-ordinate (``("chord", L)``). The fit of a
  dip is made in that domain (:mod:`railnb.recording.measuring`).
* **the gap-free segments**: a recording is split wherever a sample is missing, and no
  filter runs across a gap.

Step, gaps and jumps
--------------------
The samples must lie on a regular grid of step h (the recording's, estimated from the file).
Between two consecutive samples the chainage advances by Δ, and with k = round(Δ/h):

.. math:: |\Delta - k\,h| \le 0.01\,h, \quad k = 1: \text{the next sample;} \qquad
          k \ge 2: \text{a gap of } k - 1 \text{ missing samples.}

Any other Δ is an error (a ``ValueError`` naming the column and the rows): Δ = 0 a repeated
chainage, Δ < 0 a chainage that goes back, Δ within 1.5 h a step that varies by more than
1 %, and a longer Δ that is not a whole number of steps a **jump** — a chainage that leaps by
a distance no sequence of missing samples explains (a milepost reset, two files joined). So a
gap is told from a jump by the grid: missing samples leave the grid in place; a jump moves it.
A row whose chainage or one of whose rails' level is empty is a gap as well (the row is
dropped and the signal split there, whatever Δ across it): one chainage holds both rails, so
a rail missing there splits the other too — read that rail alone (``left=`` only) to keep it.

h is the median of Δ, refined to the mean of the single steps (so that a grid written with
rounded chainage, e.g. 0.21 yd = 0.192024 m to the millimetre, keeps its step over long gaps).

References
----------
.. [1] 49 CFR 213.65, the sign convention of track surface: "down is positive" (read on
   lexfed.com/cfr/49/b/ii/213/c/213-65, as :mod:`railnb.limits` cites it).
"""

from __future__ import annotations

import codecs
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import constants

from .. import _bandpass
from .._validation import check, real_array

__all__ = ["LEVEL_UNITS", "STEP_TOLERANCE", "RAILS", "Measurement", "measurement", "Recording", "read_csv"]

#: The units a level column may be in, as metres per unit. [m]
LEVEL_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "in": constants.inch, "ft": constants.foot}
#: How far a step may stray from the recording's step, as a fraction of it. [-]
STEP_TOLERANCE = 0.01
#: The rails a recording may hold.
RAILS = ("left", "right")

_MEASURED_HINT = ('measured must be "raw" (the profile), "D1" or "D2" (EN 13848-1\'s bands, railnb\'s '
                  'reading of the filter: _bandpass.Reading()), ("D1", reading) or ("D2", reading) with a '
                  'railnb._bandpass.Reading, or ("chord", L) with the chord length L [m], e.g. ("chord", '
                  '18.8976) for FRA\'s 62 ft')


@dataclass(frozen=True)
class Measurement:
    r"""What a recording system gives: the profile, a band-passed level, or a chord mid-ordinate.

    Build one with :func:`measurement`; :mod:`railnb.recording.measuring` applies its operator.

    Attributes
    ----------
    kind : {"raw", "band", "chord"}
        The operator: none, a band-pass, or a chord's mid-ordinate.
    name : str
        ``"raw"``, ``"D1"``, ``"D2"`` or ``"chord"``.
    band : tuple of float or None
        (shortest, longest) wavelength of the band. [m]
    reading : railnb._bandpass.Reading or None
        The band-pass's reading (order, level at the edges, phase).
    chord : float or None
        Chord length L. [m]
    """

    kind: str
    name: str
    band: tuple | None = None
    reading: _bandpass.Reading | None = None
    chord: float | None = None

    @property
    def label(self) -> str:
        """What was measured, in words."""
        if self.kind == "raw":
            return "the longitudinal level itself (raw profile)"
        if self.kind == "chord":
            return f"the mid-ordinate of a {self.chord:.6g} m chord"
        short, long = self.band
        return f"longitudinal level in band {self.name} ({short:g}–{long:g} m), {self.reading.label}"


def measurement(measured) -> Measurement:
    r"""The :class:`Measurement` that ``measured`` names, or a ValueError that says what is accepted.

    Parameters
    ----------
    measured : str, tuple or Measurement
        ``"raw"``; ``"D1"`` or ``"D2"`` (EN 13848-1's bands, 3–25 m and 25–70 m, read as
        ``railnb._bandpass.Reading()``: zero-phase Butterworth, order 4 per edge, −6 dB at
        the edges); ``("D1", reading)`` or ``("D2", reading)`` with another reading; or
        ``("chord", L)``, a chord of length L > 0. [-, m for L]

    Returns
    -------
    Measurement

    Examples
    --------
    >>> measurement(("chord", 18.8976)).label
    'the mid-ordinate of a 18.8976 m chord'
    >>> measurement("D1").band
    (3.0, 25.0)
    """
    if isinstance(measured, Measurement):
        return measured
    if isinstance(measured, str):
        if measured == "raw":
            return Measurement("raw", "raw")
        name, reading = measured, _bandpass.Reading()
    elif isinstance(measured, tuple) and len(measured) == 2 and isinstance(measured[0], str):
        name, value = measured
        if name == "chord":
            try:
                chord = float(check("chord length L", value, "m", 0.0, low_open=True))
            except TypeError:
                raise ValueError(f"{_MEASURED_HINT}; got {measured!r}") from None
            return Measurement("chord", "chord", chord=chord)
        reading = value
    else:
        raise ValueError(f"{_MEASURED_HINT}; got {measured!r}")
    from ..limits import BANDS  # EN 13848-1's bands: data held by railnb.limits

    if name not in ("D1", "D2"):
        raise ValueError(f"{_MEASURED_HINT}; got {measured!r}")
    return Measurement("band", name, band=tuple(float(b) for b in BANDS[name]),
                       reading=_bandpass.check_reading(reading))


class Recording:
    r"""Longitudinal level along a line, one or two rails, in railnb's conventions.

    Make one with :meth:`from_arrays` or :func:`read_csv`.

    Attributes
    ----------
    chainage : ndarray
        Position of each sample along the line, increasing. [m]
    left, right : ndarray or None
        Longitudinal level of each rail, downward positive; None for a rail not recorded. [m]
    step : float
        The step h between samples (module docstring). [m]
    measured : Measurement
        What the recording system gives (raw profile, band-passed level, chord mid-ordinate).
    segments : tuple of (int, int)
        The gap-free runs of samples, as index ranges ``start, stop`` (``stop`` excluded).
    notes : tuple of str
        What was done on reading (reversed, gaps split, rows dropped, units rows skipped).
    source : str
        The file read, or ``"arrays"``.
    """

    __slots__ = ("chainage", "left", "right", "step", "measured", "segments", "notes", "source")

    def __init__(self, chainage, left, right, step, measured, segments, notes, source):
        for name, value in (("chainage", chainage), ("left", left), ("right", right)):
            if value is not None:
                value.setflags(write=False)
            object.__setattr__(self, name, value)
        for name, value in (("step", step), ("measured", measured), ("segments", segments), ("notes", notes),
                            ("source", source)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"a Recording is read-only; make a new one with Recording.from_arrays (not {name})")

    @classmethod
    def from_arrays(cls, chainage, left=None, right=None, measured="raw", *, notes=(), source="arrays"):
        r"""A recording from arrays already in railnb's conventions.

        Parameters
        ----------
        chainage : array_like
            Position of each sample, increasing or decreasing (then reversed, and said); NaN
            marks a missing sample (a gap). [m]
        left, right : array_like, optional
            Longitudinal level of each rail, downward positive, of chainage's length; NaN marks
            a missing value (a gap); None for a rail not recorded (at least one is). [m]
        measured : str, tuple or Measurement, optional
            What the levels are (:func:`measurement`): ``"raw"`` (default), ``"D1"``, ``"D2"``,
            ``("chord", L)``. [-]
        notes : sequence of str, optional
            What was done to the arrays before (kept first in ``notes``). [-]
        source : str, optional
            Where the arrays come from (default ``"arrays"``). [-]

        Returns
        -------
        Recording

        Raises
        ------
        ValueError
            A step that varies by more than 1 %, a repeated chainage, a jump that is not a
            whole number of steps (module docstring), infinite values, arrays of different
            lengths, no rail.

        Examples
        --------
        A 10 m dip of 10 mm at chainage 100 m, sampled every 0.25 m, on the left rail:

        >>> x = np.arange(0.0, 200.0, 0.25)
        >>> dip = np.where(abs(x - 100.0) < 5.0, 0.005 * (1 + np.cos(2 * np.pi * (x - 100.0) / 10.0)), 0.0)
        >>> rec = Recording.from_arrays(x, left=dip)
        >>> rec.step, rec.rails, round(float(rec.left.max()) * 1e3, 3), rec.segments
        (0.25, ('left',), 10.0, ((0, 800),))
        """
        measured = measurement(measured)
        c = _finite_or_nan("chainage", chainage)
        if c.ndim != 1:
            raise ValueError(f"chainage must be 1-D; got shape {c.shape}")
        levels = {}
        for rail, value in (("left", left), ("right", right)):
            if value is None:
                continue
            arr = _finite_or_nan(rail, value)
            if arr.shape != c.shape:
                raise ValueError(f"{rail} must have chainage's shape {c.shape}; got {arr.shape}")
            levels[rail] = arr
        if not levels:
            raise ValueError("Recording.from_arrays needs a rail: pass left=..., right=... or both [m]")
        if isinstance(notes, str) or not all(isinstance(n, str) for n in notes):
            raise ValueError(f"notes must be a sequence of str; got {notes!r:.80}")
        columns = {"chainage": "'chainage'", **{rail: repr(rail) for rail in levels}}
        return _assemble(c, levels, measured, str(source), columns, lambda row: f"element {row}", list(notes))

    @property
    def rails(self) -> tuple:
        """The rails recorded, of ``("left", "right")``."""
        return tuple(rail for rail in RAILS if getattr(self, rail) is not None)

    def level(self, rail: str) -> np.ndarray:
        """The longitudinal level of ``rail`` ("left" or "right"), downward positive. [m]"""
        if rail not in self.rails:
            raise ValueError(f"rail must be one of the rails recorded, {self.rails}; got {rail!r}")
        return getattr(self, rail)

    @property
    def length(self) -> float:
        """From the first sample to the last, gaps included. [m]"""
        return float(self.chainage[-1] - self.chainage[0])

    def between(self, start, end):
        r"""The samples with chainage in [start, end), as a recording of their own (a chunk, a window).

        Parameters
        ----------
        start, end : float
            The chainage range, start < end. [m]

        Returns
        -------
        Recording
            Its segments are this recording's cut to the range; what was measured and the notes
            are kept, with the cut said. The arrays are views of this recording's (read-only).

        Examples
        --------
        >>> rec = Recording.from_arrays(np.arange(0.0, 100.0, 0.5), left=np.zeros(200))
        >>> part = rec.between(20.0, 30.0)
        >>> len(part), float(part.chainage[0]), part.segments, part.notes[-1]
        (20, 20.0, ((0, 20),), 'cut to chainage [20, 30) m')
        """
        start = float(check("start", start, "m"))
        end = float(check("end", end, "m", start, low_open=True, hint="end must exceed start."))
        a, b = (int(i) for i in np.searchsorted(self.chainage, [start, end]))
        if b - a < 1:
            raise ValueError(f"no sample of this recording ({self.chainage[0]:.6g}–{self.chainage[-1]:.6g} m) "
                             f"has a chainage in [{start:.6g}, {end:.6g}) m")
        segments = tuple((max(s, a) - a, min(e, b) - a) for s, e in self.segments if max(s, a) < min(e, b))
        cut = (self.chainage[a:b], *(None if v is None else v[a:b] for v in (self.left, self.right)))
        return Recording(*cut, self.step, self.measured, segments,
                         (*self.notes, f"cut to chainage [{start:g}, {end:g}) m"), self.source)

    def __len__(self):
        return self.chainage.size

    def __repr__(self):
        return (f"<Recording of {self.measured.name}, {'+'.join(self.rails)}: {len(self)} samples at "
                f"{self.step:.6g} m from {self.chainage[0]:.6g} to {self.chainage[-1]:.6g} m, "
                f"{len(self.segments)} segment{'s' if len(self.segments) != 1 else ''}>")

    def to_frame(self):
        """The samples as a pandas DataFrame: ``chainage`` and each rail recorded, in metres.

        Units are in ``DataFrame.attrs["units"]``; the segments follow from the chainage's gaps.
        """
        import pandas as pd

        frame = pd.DataFrame({"chainage": self.chainage, **{rail: self.level(rail) for rail in self.rails}})
        frame.attrs["units"] = {name: "m" for name in frame.columns}
        return frame


def _finite_or_nan(name, value):
    arr = real_array(name, value)
    if np.isinf(arr).any():
        i = int(np.flatnonzero(np.isinf(arr).ravel())[0])
        raise ValueError(f"{name} [m] must be finite (NaN marks a missing sample); got {arr.ravel()[i]} "
                         f"(element {i})")
    return arr


def _assemble(c, levels, measured, source, columns, where, notes):
    """The recording of chainage ``c`` [m] and ``levels`` {rail: [m]} (NaN: empty cells), checked.

    ``columns`` names each quantity's column for messages, ``where(row)`` says where data row
    ``row`` (0-based) is in the source, ``notes`` what reading did before.
    """
    n = c.size
    empty = np.isnan(c)
    reasons = [(empty, f"an empty chainage ({columns['chainage']})")]
    for rail, values in levels.items():
        blank = np.isnan(values)
        reasons.append((blank & ~empty, f"an empty {rail} level ({columns[rail]})"))
        empty = empty | blank
    if empty.any():
        rows = np.flatnonzero(~empty)
        if rows.size < 2:
            raise ValueError(f"{source}: a recording needs at least 2 samples with a chainage and every rail's "
                             f"level; got {rows.size} of {n} rows")
        c = c[rows]
        levels = {rail: values[rows] for rail, values in levels.items()}
        dropped = np.diff(rows) > 1  # a row was dropped between these two
    else:  # every row whole (the common case): no copies
        if n < 2:
            raise ValueError(f"{source}: a recording needs at least 2 samples; got {n}")
        rows = np.arange(n)
        dropped = np.zeros(n - 1, dtype=bool)
    notes = list(notes)
    for mask, what in reasons:
        count = int(mask.sum())
        if count:
            first = int(np.flatnonzero(mask)[0])
            notes.append(f"{count} row{'s' if count > 1 else ''} with {what}, the first at {where(first)}: "
                         "dropped, the signal split there (a gap)")
    d = np.diff(c)
    if np.median(d) < 0:
        c, rows, dropped, d = c[::-1], rows[::-1], dropped[::-1], -d[::-1]
        levels = {rail: values[::-1] for rail, values in levels.items()}
        notes.append(f"chainage decreasing in the file ({columns['chainage']}): reversed, so that it increases "
                     "(left and right kept as the file names them)")
    h0 = float(np.median(d))
    if not h0 > 0.0:  # most steps repeat a chainage: name the first
        _step_error(d, int(np.flatnonzero(d <= 0.0)[0]), h0, c, rows, columns, where)
    single = np.abs(d - h0) <= STEP_TOLERANCE * h0
    h = float(np.mean(d[single]))
    k = np.rint(d / h)
    on_grid = (k >= 1) & (np.abs(d - k * h) <= STEP_TOLERANCE * h)
    if not on_grid.all():
        _step_error(d, int(np.flatnonzero(~on_grid)[0]), h, c, rows, columns, where)
    missing = k >= 2
    unsaid = missing & ~dropped  # the dropped rows are said above
    if unsaid.any():
        samples = int((k[unsaid] - 1).sum())
        first = int(np.flatnonzero(unsaid)[0])
        notes.append(f"{int(unsaid.sum())} gap{'s' if unsaid.sum() > 1 else ''} of missing samples ({samples} "
                     f"samples, {samples * h:.6g} m), the first from {c[first]:.6g} to {c[first + 1]:.6g} m: "
                     "the signal split there")
    cuts = np.flatnonzero(missing | dropped) + 1
    bounds = np.concatenate([[0], cuts, [c.size]])
    segments = tuple((int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:]))
    h = float(f"{h:.12g}")  # 0.25, not 0.25000000000000006 from the rounding of a long sum
    return Recording(np.ascontiguousarray(c), *(np.ascontiguousarray(levels[r]) if r in levels else None
                                                for r in RAILS), h, measured, segments, tuple(notes), source)


def _step_error(d, j, h, c, rows, columns, where):
    """Raise the ValueError for the step d[j] between samples j and j + 1."""
    delta = float(d[j])
    between = f"between {where(int(min(rows[j], rows[j + 1])))} and {where(int(max(rows[j], rows[j + 1])))}"
    rule = (f"the step [m] between samples must be the recording's step h = {h:.6g} m within 1 % "
            f"([{h * (1 - STEP_TOLERANCE):.6g}, {h * (1 + STEP_TOLERANCE):.6g}] m), or a whole number k ≥ 2 of "
            "steps within 1 % of h (a gap of k − 1 missing samples)")
    if delta == 0.0:
        what = f"repeated chainage {c[j]:.6g} m"
    elif delta < 0.0:
        what = f"chainage going back by {-delta:.6g} m (from {c[j]:.6g} to {c[j + 1]:.6g} m)"
    elif h <= 0.0:
        what = f"a step of {delta:.6g} m where most steps repeat a chainage"
    elif delta < 1.5 * h:
        what = f"a step of {delta:.6g} m ({(delta / h - 1) * 100:+.3g} % of h)"
    else:
        what = (f"a jump of {delta:.6g} m = {delta / h:.4g} steps, not a whole number (from {c[j]:.6g} to "
                f"{c[j + 1]:.6g} m)")
    raise ValueError(f"chainage column {columns['chainage']}: {rule}; got {what} {between}. Resample the "
                     "recording to a regular grid, or split it at the jump, before reading it.")


# -- reading a file --------------------------------------------------------------------------------

_SNIFF_BYTES = 1 << 16
_SNIFF_LINES = 60
_SEPARATORS = ("\t", ";", ",", "|")
_NUMBER = re.compile(r"^[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?$")
_COMMA_DECIMAL = re.compile(r"^[+-]?\d*,\d+([eE][+-]?\d+)?$")
_UNIT_IN_NAME = re.compile(r"[\(\[]\s*([A-Za-z]+)\s*[\)\]]\s*$")
_CHAINAGE_UNITS = ("m", "km")


def _cells(line, sep):
    return [cell.strip().strip('"').strip() for cell in line.split(sep)]


def _unit_word(text):
    """The unit a units-row cell or a column name's bracket names, lower case, or ''."""
    text = text.strip()
    match = _UNIT_IN_NAME.search(text)
    if match:
        text = match.group(1)
    text = text.strip("[]() ").lower()
    return {"metre": "m", "meter": "m", "metres": "m", "meters": "m", "inch": "in", "inches": "in",
            "kilometre": "km", "kilometer": "km"}.get(text, text)


def _sniff(path, names, encoding):
    """(header line, separator, header cells, units rows, decimal, units named, encoding to use) from the
    file's first lines."""
    with open(path, "rb") as f:
        head = f.read(_SNIFF_BYTES)
        more = bool(f.read(1))
    if encoding.lower().replace("_", "-") in ("utf-8", "utf8") and head.startswith(codecs.BOM_UTF8):
        encoding = "utf-8-sig"
    try:
        text = head.decode(encoding)
    except UnicodeDecodeError as exc:
        if not (more and exc.start >= len(head) - 4):  # not merely a character cut by the sniff's end
            raise ValueError(f"{path}: the file is not {encoding}: byte {head[exc.start]:#04x} at offset "
                             f"{exc.start} cannot be decoded. Pass the file's encoding, e.g. encoding='gbk' "
                             "(a Chinese export), 'latin-1' or 'cp1252'.") from None
        text = head[:exc.start].decode(encoding)
    except LookupError:
        raise ValueError(f"encoding must be a Python codec name such as 'utf-8', 'gbk' or 'latin-1'; "
                         f"got {encoding!r}") from None
    lines = text.splitlines()
    if more and lines:
        lines = lines[:-1]  # the last may be cut
    lines = lines[:_SNIFF_LINES]
    for i, line in enumerate(lines):
        for sep in _SEPARATORS:
            cells = _cells(line, sep)
            if all(name in cells for name in names):
                twice = [name for name in names if cells.count(name) > 1]
                if twice:
                    raise ValueError(f"{path}: column {twice[0]!r} appears twice in the header (line {i + 1}); "
                                     "rename one of them")
                return (i, sep, cells, *_units_and_decimal(lines, i, sep, cells, names), encoding)
    widest = max(lines, key=lambda s: max(len(_cells(s, sep)) for sep in _SEPARATORS), default="")
    sep = max(_SEPARATORS, key=lambda s: len(_cells(widest, s)))
    missing = [name for name in names if name not in _cells(widest, sep)]
    raise ValueError(f"{path}: column {missing[0]!r} is not in the file's header; its widest line of the first "
                     f"{len(lines)} (line {lines.index(widest) + 1 if widest else 0}) names "
                     f"{_cells(widest, sep)}. Pass the names as written there; if they look garbled, pass the "
                     "file's encoding (e.g. encoding='gbk' or 'latin-1').")


def _units_and_decimal(lines, header, sep, header_cells, names):
    """The units rows under the header (file line indices), the decimal mark, and the units named.

    A units row is a line under the header, before any data, whose cells asked for hold no number.
    The decimal mark is a comma if a number is written with one (and the separator is not a comma),
    a point if one is written with a point; with neither in the lines read, a comma under ``;``.
    """
    index = [header_cells.index(name) for name in names]
    units_rows, units = [], {}
    comma = point = data_seen = False
    for j in range(header + 1, len(lines)):
        cells = _cells(lines[j], sep)
        picked = [cells[i] if i < len(cells) else "" for i in index]
        if not any(picked):
            continue
        if not data_seen and not any(_NUMBER.match(p) for p in picked if p):
            if len(units_rows) == 3:
                break
            units_rows.append(j)
            for name, p in zip(names, picked):
                if p:
                    units.setdefault(name, p)
            continue
        data_seen = True
        comma = comma or any(_COMMA_DECIMAL.match(p) for p in picked if p)
        point = point or any("." in p and _NUMBER.match(p) for p in picked if p)
    decimal = "," if sep != "," and (comma or (sep == ";" and not point)) else "."
    for name in names:
        if name not in units and _UNIT_IN_NAME.search(name):
            units[name] = name
    return units_rows, decimal, units


def read_csv(path, *, chainage, left=None, right=None, level_unit="mm", encoding="utf-8", sign=1.0,
             measured="raw"):
    r"""Read a recording from a delimited text file (CSV, tab, ``;`` with decimal commas).

    The file's shape is found from its first lines: the header is the first line that holds
    every column asked for; a separator of tab, ``;``, ``,`` or ``|``; lines under the header
    whose chainage is not a number are units rows (skipped, their units checked against
    ``level_unit``); a decimal comma where the separator is not a comma and the numbers are
    written so. Then pandas' C parser reads the columns asked for in one pass; the other
    columns (flags, events, other channels) are not read.

    .. math:: s = 1000\,\mathrm{km} + \mathrm{m} \ \text{(a km and a metres column)}, \qquad
              z = \mathrm{sign} \cdot u \cdot v

    with v the file's level, u the metres per ``level_unit`` and z railnb's level [m],
    downward positive.

    Parameters
    ----------
    path : str or path-like
        The file. [-]
    chainage : str or (str, str or None)
        The chainage column, in metres; or a pair (km column, metres column), the chainage
        being 1000·km + metres; ``(km column, None)`` for a column in km alone. [-]
    left, right : str, optional
        The level column of each rail (at least one). [-]
    level_unit : {"mm", "m", "cm", "in", "ft"}, optional
        The unit of the level columns (default mm). A units row or a unit in brackets at the
        end of a column's name (``左高程(mm)``) that names another is an error. [-]
    encoding : str, optional
        The file's text encoding: "utf-8" (default; a byte-order mark is skipped), "gbk",
        "latin-1", ... [-]
    sign : {1, -1}, optional
        +1 (default) if the file's levels are positive downward (railnb's convention and
        FRA's, 49 CFR 213.65), −1 if positive upward. [-]
    measured : str, tuple or Measurement, optional
        What the levels are (:func:`measurement`): "raw" (default), "D1", "D2", ("chord", L). [-]

    Returns
    -------
    Recording
        With ``notes`` saying what was found and done (separator, decimal, units rows,
        columns not read, reversal, gaps).

    Raises
    ------
    ValueError
        A column not in the header (its names shown), a file not in ``encoding``, a level
        cell that is not a number (column, row, line of the file and value named), a step
        that varies by more than 1 %, a repeated or jumping chainage (module docstring), a
        units row that contradicts ``level_unit``.

    Notes
    -----
    Empty cells (and pandas' NA words: ``NA``, ``NaN``, ``null``, ...) are missing values:
    the row is dropped and the signal split there. Blank lines are rows of empty cells.
    Flags and events are not interpreted: a row the car flagged invalid is read as data
    unless its cells are empty.

    Examples
    --------
    A semicolon-separated export with decimal commas, a units row and a flag column:

    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "run.csv"
    >>> lines = ["Chainage;Flags;Left", "m;-;mm"]
    >>> lines += [f"{i * 0.25:.2f};0;{0.5 * (i % 3):.1f}".replace(".", ",") for i in range(400)]
    >>> _ = path.write_text("\n".join(lines) + "\n")
    >>> rec = read_csv(path, chainage="Chainage", left="Left")
    >>> rec.step, len(rec), float(rec.left[2])
    (0.25, 400, 0.001)
    >>> print(rec.notes[0])
    separator ';', decimal ','; 1 units row under the header skipped (line 2); columns not read: Flags
    """
    path = Path(path)
    if isinstance(chainage, str):
        km_name, m_name = None, chainage
    elif isinstance(chainage, (tuple, list)) and len(chainage) == 2 and isinstance(chainage[0], str) \
            and (chainage[1] is None or isinstance(chainage[1], str)):
        km_name, m_name = chainage
    else:
        raise ValueError("chainage must be a column name (in metres) or a pair (km column, metres column), "
                         f"e.g. ('里程', 'Meters'); got {chainage!r}")
    rails = {rail: name for rail, name in (("left", left), ("right", right)) if name is not None}
    for rail, name in rails.items():
        if not isinstance(name, str):
            raise ValueError(f"{rail} must be a column name (str) or None; got {name!r}")
    if not rails:
        raise ValueError("read_csv needs a level column: pass left='...', right='...' or both")
    if level_unit not in LEVEL_UNITS:
        raise ValueError(f"level_unit must be one of {sorted(LEVEL_UNITS)}; got {level_unit!r}")
    if isinstance(sign, (bool, np.bool_)) or sign not in (1, -1):
        raise ValueError("sign [-] must be +1 (the file's levels positive downward, railnb's and FRA's "
                         f"convention) or -1 (positive upward); got {sign!r}")
    measured = measurement(measured)
    if not isinstance(encoding, str):
        raise ValueError(f"encoding must be a codec name such as 'utf-8', 'gbk' or 'latin-1'; got {encoding!r}")
    chain_names = [name for name in (km_name, m_name) if name is not None]
    names = chain_names + list(rails.values())
    header, sep, header_cells, units_rows, decimal, units, encoding = _sniff(path, names, encoding)
    _check_units(path, units, km_name, m_name, rails, level_unit)

    import pandas as pd

    skip = list(range(header)) + units_rows
    options = {"sep": sep, "decimal": decimal, "encoding": encoding, "header": 0, "skiprows": skip,
               "usecols": names, "engine": "c", "skip_blank_lines": False, "skipinitialspace": True,
               "index_col": False}
    first_line = header + len(units_rows) + 2  # the file line (1-based) of data row 0

    def where(row):
        return f"row {row + 1} (line {first_line + row} of the file)"

    try:
        frame = pd.read_csv(path, dtype={name: "float64" for name in names}, **options)
    except ValueError:
        _not_numeric(pd, path, options, names, decimal, where, km_name, m_name, rails, level_unit)
        raise
    chain = frame[m_name].to_numpy(dtype=float) if m_name is not None else 0.0
    if km_name is not None:
        chain = 1000.0 * frame[km_name].to_numpy(dtype=float) + chain
    scale = float(sign) * LEVEL_UNITS[level_unit]
    levels = {rail: frame[name].to_numpy(dtype=float) * scale for rail, name in rails.items()}
    del frame
    how = [f"separator {sep!r}, decimal {decimal!r}"]
    if units_rows:
        how.append(f"{len(units_rows)} units row{'s' if len(units_rows) > 1 else ''} under the header skipped "
                   f"(line{'s' if len(units_rows) > 1 else ''} {', '.join(str(j + 1) for j in units_rows)})")
    others = [cell for cell in header_cells if cell and cell not in names]
    if others:
        how.append(f"columns not read: {', '.join(others)}")
    if header:
        how.append(f"{header} line{'s' if header > 1 else ''} above the header skipped")
    columns = {"chainage": f"{km_name!r} (km) + {m_name!r} (m)" if km_name and m_name else
               f"{km_name!r} (km)" if km_name else repr(m_name),
               **{rail: repr(name) for rail, name in rails.items()}}
    return _assemble(np.asarray(chain, dtype=float), levels, measured, str(path), columns, where,
                     ["; ".join(how)])


def _check_units(path, units, km_name, m_name, rails, level_unit):
    """A units row or a bracketed unit that contradicts what the call says is an error."""
    for rail, name in rails.items():
        word = _unit_word(units.get(name, ""))
        if word in LEVEL_UNITS and word != level_unit:
            raise ValueError(f"{path}: column {name!r} ({rail} level) is in {word!r} by the file's units row or "
                             f"its name, but level_unit is {level_unit!r}: pass level_unit={word!r}")
    for name, expected in ((m_name, "m"), (km_name, "km")):
        word = _unit_word(units.get(name, "")) if name is not None else ""
        if word in _CHAINAGE_UNITS and word != expected:
            fix = (f"chainage=({name!r}, None) reads a column in km alone" if word == "km"
                   else f"pass it as the metres column: chainage=(km column, {name!r}) or chainage={name!r}")
            raise ValueError(f"{path}: chainage column {name!r} is in {word!r} by the file's units row or its "
                             f"name, but it was passed as the {'km' if expected == 'km' else 'metres'} column: "
                             f"{fix}")


def _not_numeric(pd, path, options, names, decimal, where, km_name, m_name, rails, level_unit):
    """Find the first cell of ``names`` that is not a number and raise a ValueError naming it."""
    frame = pd.read_csv(path, dtype=str, **options)
    units = {name: "m" for name in (m_name,) if name is not None}
    if km_name is not None:
        units[km_name] = "km"
    units.update({name: level_unit for name in rails.values()})
    for name in names:
        cells = frame[name]
        text = cells.str.replace(",", ".", regex=False) if decimal == "," else cells
        bad = pd.to_numeric(text, errors="coerce").isna() & cells.notna()
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            what = "chainage" if name in (km_name, m_name) else \
                next(f"{rail} level" for rail, n in rails.items() if n == name)
            raise ValueError(f"{path}: column {name!r} ({what}) [{units[name]}] must hold numbers (any finite "
                             f"value; an empty cell is a gap); {where(row)} holds {cells.iloc[row]!r}") from None
