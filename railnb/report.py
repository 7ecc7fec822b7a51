"""Calculation notes: one printable HTML page for the verdict on one defect, or on a screened line.

:func:`calculation_note` turns an :class:`railnb.assessment.Assessment` (what
:func:`railnb.assessment.assess` returns) into a self-contained HTML page: the inputs with
their sources, the equations used, every criterion's value, limit, margin and verdict
with the status and source of its limit, the notes, optionally the chart, and the
versions of railnb, numpy and scipy that computed it. No script, no external file: it
prints as it shows (A4, one column), and a browser saves it as PDF if one is needed.

:func:`line_note` does the same for a screened line (:func:`railnb.recording.screen`): what was
searched and why, the hotspot list, and the worst defects' verdicts in full.

:func:`verdict_table_html` is the criteria table alone, in engineering units, the one the
acceptability dashboard updates live. A secondary value is never shown without its label
(:func:`railnb.limits.status_label`).
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import io
from pathlib import Path

import numpy as np
import scipy

from . import __version__, limits, units
from .assessment import ALLOWABLE, Assessment

__all__ = ["verdict_table_html", "calculation_note", "line_note", "EQUATIONS"]

#: The equations a verdict uses, as (what, formula, where it comes from).
EQUATIONS = (
    ("frequency ratio and natural period", "n = λ/(V T_n),  T_n = 2π √((m_NSM + m_TRACK)/h_TRACK)",
     "the paper, Section 4 (railnb.track.natural_period)"),
    ("force scale", "F₀ = α m_NSM ω_n² = α h_TRACK m_NSM/M,  M = m_NSM + m_TRACK",
     "railnb.defect (the paper's Eq. 10 in forces)"),
    ("wheel–rail contact force, the paper's model", "P/F₀ = (m_NSM/M)(y + ζ y′/(π n)) − (m_TRACK/M) c(μ)/(2 n²),  "
     "c = cos 2πμ on the dip, 0 after it", "railnb.defect.contact_force; y the damped passage, on the dip and after it"),
    ("extremes over the whole passage", "P_max = F₀ max_μ≥0 P/F₀,  P_min = F₀ min_μ≥0 P/F₀",
     "railnb.shock_spectrum.force_spectrum (overall_max, overall_min)"),
    ("wheel–rail contact force, the beam model", "m_w ü_w = Q − P,  P = C_H δ^{3/2} (δ > 0), 0 in the air; the rail "
     "on discrete sleepers", "railnb.interaction.run, where n < 2 (railnb.assessment.PAPER_MODEL_FROM_N)"),
    ("EN 14363's reading of the force", "the larger of the unfiltered peak and the force low-passed at 20 Hz "
     "(Butterworth order 4, forward and backward)", "railnb.shock_spectrum.lowpassed_force_extremes (railnb's reading)"),
    ("semi-static load in a curve", "Q_I = (2 I h_CG/e²) Q: outer wheel Q + Q_I, inner wheel Q − Q_I",
     "the paper, Section 2 (railnb.loads.semi_static_load)"),
    ("wheel-force criterion, outer wheel", "Q + Q_I + P_max ≤ Q_max,lim = min(90 kN + Q, Q_cap(V))",
     "EN 14363 / UIC 518 (unsourced; railnb.limits.wheel_force_limit)"),
    ("lift-off criterion, inner wheel", "Q − Q_I + P_min > 0", "railnb's model: the wheel keeps contact"),
    ("allowable sagitta", "α_allow = min(α_F, α_lift),  α_F = (Q_max,lim − Q − Q_I)/(m_NSM ω_n² max P/F₀),  "
     "α_lift = (Q − Q_I)/(m_NSM ω_n² |min P/F₀|); the beam model: root-finds on its runs",
     "railnb.assessment.allowable_sagitta"),
    ("longitudinal level in band D1", "D1 = max_x |η_f(x)|,  η_f the dip through a 3–25 m band-pass: the strictest of "
     "28 readings (Butterworth orders 2–8, −3/−6 dB at the edges, zero phase or causal)",
     "EN 13848-1/-5 (unsourced; railnb.limits.strictest_band_value)"),
    ("chord mid-ordinate", "max_x |m| = α (λ ≤ L_c),  (α/2)(1 − cos πL_c/λ) (λ > L_c)",
     "49 CFR 213.63/213.331, Bane NOR 1 m base (railnb.limits.chord_midordinate)"),
    ("crosslevel of a dip in one rail", "α on tangent;  within a base L: α (λ ≤ 2L), α sin(πL/λ) (λ > 2L)",
     "49 CFR 213.63/213.331 (railnb.limits.crosslevel_difference)"),
    ("allowable speed", "the highest V such that every criterion passes at every speed up to V; FRA: the class "
     "speed of the highest class whose limits the dip meets (213.9(b))", "railnb.assessment.allowable_speed"),
)

_CSS = """
body { font-family: "DejaVu Sans", Arial, sans-serif; font-size: 10.5pt; margin: 1.5em auto; max-width: 60em;
       color: #111; }
h1 { font-size: 16pt; margin-bottom: 0.2em; } h2 { font-size: 12.5pt; margin-top: 1.4em; }
table { border-collapse: collapse; width: 100%; margin: 0.4em 0; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.45em; text-align: left; vertical-align: top; }
th { background: #eee; } td.num { text-align: right; white-space: nowrap; }
.pass { color: #0a6b0a; font-weight: bold; } .fail { color: #b00000; font-weight: bold; }
.label { font-size: 9pt; color: #6a4a00; } .small { font-size: 9pt; color: #444; }
.verdict { font-size: 13pt; font-weight: bold; padding: 0.4em 0.6em; border: 2px solid; display: inline-block; }
img { max-width: 100%; }
@page { size: A4; margin: 15mm; }
@media print { body { margin: 0; max-width: none; } h2 { break-after: avoid; } tr { break-inside: avoid; } }
"""


#: Inputs shown in metres, not millimetres (lengths along or across the track, heights).
_IN_METRES = ("wavelength", "height of the centre of gravity", "distance of the contact points")


def _number(value, unit, metres=False):
    """A value in engineering units: N → kN, m → mm (unless ``metres``), m/s → km/h, s → ms
    (4 significant digits)."""
    if isinstance(value, str):
        return html.escape(value), ""
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value)), ""
    v = float(value)
    if unit == "-":
        unit = ""
    if unit == "N":
        v, unit = units.n_to_kn(v), "kN"
    elif unit == "m" and not metres:
        v, unit = units.m_to_mm(v), "mm"
    elif unit == "N/m":
        v, unit = units.n_per_m_to_kn_per_mm(v), "kN/mm"
    elif unit == "m/s":
        v, unit = units.ms_to_kmh(v), "km/h"
    elif unit == "s":
        v, unit = 1e3 * v, "ms"
    if not np.isfinite(v):
        return "∞" if v > 0 else "—", unit
    return f"{v:.4g}", unit


_TD = "border:1px solid #bbb;padding:2px 6px;vertical-align:top;text-align:left"
_NUM = _TD.replace("text-align:left", "text-align:right;white-space:nowrap")
_TH = _TD + ";background:#eee"
_SMALL = "font-size:85%;color:#444"
_LABEL = "font-size:85%;color:#6a4a00"
_VERDICT = {"pass": "color:#0a6b0a;font-weight:bold", "fail": "color:#b00000;font-weight:bold"}


def _cell(value, unit, name=""):
    text, shown = _number(value, unit, metres=name in _IN_METRES)
    return f"<td style='{_NUM}'>{text}\u2009{html.escape(shown)}</td>" if shown else f"<td style='{_NUM}'>{text}</td>"


def verdict_table_html(assessment, compact=False) -> str:
    """The criteria of an assessment as an HTML table, in kN and mm, with verdict and status label.

    Parameters
    ----------
    assessment : railnb.assessment.Assessment
        What :func:`railnb.assessment.assess` returned.
    compact : bool, optional
        For a dashboard's live read-out: the table's cells short and never wrapped (number,
        criterion, value, limit, margin, verdict, status), and under it one numbered line per
        criterion with its quantity, status label, source and what it applies to. [-]

    Returns
    -------
    str
        A ``<table>`` with inline styles (it shows the same in a notebook's widget and in
        the calculation note): criterion, value, limit, margin (limit − value, in the
        limit's quantity), verdict, status (its label: "secondary: check against the
        standard"), source.

    Examples
    --------
    >>> from railnb import limits
    >>> from railnb.assessment import assess
    >>> page = verdict_table_html(assess(10.0, 0.010, 300 / 3.6))
    >>> page.count("<tr>"), "check against the standard" in page
    (5, True)
    """
    if compact:
        return _compact_table(assessment)
    rows = []
    for row in assessment.table():
        verdict = row["verdict"]
        rows.append(
            "<tr>"
            f"<td style='{_TD}'>{html.escape(row['criterion'])}<br>"
            f"<span style='{_SMALL}'>{html.escape(row['quantity'])}{_on(row)}</span></td>"
            + _cell(row["value"], row["unit"]) + _cell(row["limit"], row["unit"]) + _cell(row["margin"], row["unit"])
            + f"<td style='{_TD};{_VERDICT[verdict]}'>{verdict}</td>"
            f"<td style='{_TD}'><span style='{_LABEL}'>{html.escape(_label(row))}</span></td>"
            f"<td style='{_TD};{_SMALL}'>{html.escape(row['source'])}<br><i>{html.escape(row['applies_to'])}</i>"
            f"<br>level: {html.escape(row['level'])}</td>"
            "</tr>"
        )
    head = "".join(f"<th style='{_TH}'>{h}</th>" for h in
                   ("criterion", "value", "limit", "margin", "verdict", "status", "source, applies to, level"))
    return (f"<table class='railnb-verdicts' style='border-collapse:collapse'><tr>{head}</tr>"
            f"{''.join(rows)}</table>")


def _on(row) -> str:
    """What a criterion was judged on, in words: the wheel, the model (its reason in the notes)."""
    parts = [row["wheel"]] if row["wheel"] else []
    if row["model"]:
        parts.append(row["model"].split(":")[0].split(" — ")[0].split(", as asked")[0])
    return "".join(f"; {html.escape(p)}" for p in parts)


def _label(row) -> str:
    """The status's label, with railnb's reading where it has one."""
    return row["label"] + (f"; {row['reading']}" if row["reading"] else "")


def _compact_table(assessment) -> str:
    nowrap = _TD + ";white-space:nowrap"
    rows, notes = [], []
    for k, row in enumerate(assessment.table(), start=1):
        verdict = row["verdict"]
        rows.append(
            "<tr>"
            f"<td style='{_NUM}'>{k}</td><td style='{nowrap}'>{html.escape(row['criterion'])}</td>"
            + _cell(row["value"], row["unit"]) + _cell(row["limit"], row["unit"]) + _cell(row["margin"], row["unit"])
            + f"<td style='{nowrap};{_VERDICT[verdict]}'>{verdict}</td>"
            f"<td style='{nowrap}'><span style='{_LABEL}'>{html.escape(row['status'])}</span></td>"
            "</tr>"
        )
        notes.append(f"<li>{html.escape(row['quantity'])}{_on(row)}; <span style='{_LABEL}'>{html.escape(_label(row))}"
                     f"</span>; {html.escape(row['source'])}; <i>{html.escape(row['applies_to'])}</i>; level: "
                     f"{html.escape(row['level'])}</li>")
    head = "".join(f"<th style='{_TH};white-space:nowrap'>{h}</th>" for h in
                   ("", "criterion", "value", "limit", "margin", "verdict", "status"))
    return (f"<table class='railnb-verdicts' style='border-collapse:collapse'><tr>{head}</tr>"
            f"{''.join(rows)}</table><ol style='{_SMALL};margin:0.3em 0;padding-left:1.6em'>{''.join(notes)}</ol>")


def _speed_paragraph(speed) -> str:
    """The allowable speed, in words (None: the assessment was made by hand)."""
    if speed is None:
        return "<p>Allowable speed: not computed (the assessment was not made by railnb.assessment.assess).</p>"
    return (f"<p>Allowable speed for this dip: <b>{_number(speed.speed, 'm/s')[0]} km/h</b>, set by "
            f"<b>{html.escape(speed.governed_by)}</b> (the speed up to which every criterion passes at every speed; "
            f"searched every {_number(speed.resolution[0], 'm/s')[0]} km/h where the paper's model holds, every "
            f"{_number(speed.resolution[1], 'm/s')[0]} km/h where the beam model is run).</p>")


def _figure_png(figure) -> str:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def calculation_note(assessment, path=None, *, figure=None, title="Is this defect acceptable?") -> str:
    """One printable HTML page: inputs, equations, each limit's source and status, results, railnb's version.

    Parameters
    ----------
    assessment : railnb.assessment.Assessment
        What :func:`railnb.assessment.assess` returned.
    path : str or path-like, optional
        Also write the page there (UTF-8; parent folders are created). [-]
    figure : matplotlib.figure.Figure, optional
        A chart to embed (as a PNG inside the page), e.g. the acceptability dashboard's.
    title : str, optional
        The page's heading.

    Returns
    -------
    str
        The HTML page, self-contained (no script, no external file).

    Examples
    --------
    >>> from railnb import limits
    >>> from railnb.assessment import assess
    >>> page = calculation_note(assess(10.0, 0.010, 300 / 3.6, track_class=9))
    >>> "railnb 0.1.0" in page, "49 CFR 213.331" in page, "unsourced: railnb&#x27;s notes only" in page
    (True, True, True)
    >>> "Allowable speed for this dip" in page, "outer wheel" in page
    (True, True)
    """
    if not isinstance(assessment, Assessment):
        raise ValueError("assessment must be what railnb.assessment.assess returns (an Assessment); "
                         f"got {type(assessment).__name__}")
    esc = html.escape
    verdict = ("<span class='verdict pass'>acceptable: every criterion passes</span>" if assessment.acceptable
               else "<span class='verdict fail'>not acceptable: fails "
               + esc("; ".join(assessment.failing)) + "</span>")
    inputs = "".join(
        f"<tr><td>{esc(i.name)}</td><td>{esc(i.symbol)}</td>{_cell(i.value, i.unit, i.name)}"
        f"<td class='small'>{esc(str(i.source))}</td></tr>" for i in assessment.inputs)
    equations = "".join(f"<tr><td>{esc(what)}</td><td>{esc(formula)}</td><td class='small'>{esc(where)}</td></tr>"
                        for what, formula, where in EQUATIONS)
    seen = {}
    for c in assessment.criteria:
        seen.setdefault((c.source, c.status), c.name)
    sources = "".join(f"<tr><td>{esc(name)}</td><td class='label'>{esc(limits.status_label(status))}</td>"
                      f"<td class='small'>{esc(source)}</td></tr>" for (source, status), name in seen.items())
    notes = "".join(f"<li>{esc(note)}</li>" for note in assessment.notes)
    allowed = assessment.allowable
    speed = assessment.allowable_speed if assessment.request else None
    speed_notes = "".join(f"<li>{esc(note)}</li>" for note in (speed.notes if speed else ()))
    # The headline's value carries the status of its criterion (it rests on EN 14363's limit: secondary).
    governing = next(c.status for c in assessment.criteria if c.name == ALLOWABLE)
    picture = (f"<h2>Chart</h2><img alt='allowable sagitta against wavelength' "
               f"src='data:image/png;base64,{_figure_png(figure)}'>" if figure is not None else "")
    now = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{esc(title)} — railnb calculation note</title>
<style>{_CSS}</style></head><body>
<h1>{esc(title)}</h1>
<p class="small">Calculation note of railnb {esc(__version__)} — the dynamic load of a wheel on an isolated cosine dip
(the paper "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form" and beyond it). {esc(now)}.</p>
<p>{verdict}</p>
<p>Allowable sagitta at this wavelength and speed: <b>{_number(allowed.sagitta, 'm')[0]} mm</b>, governed by
<b>{esc(allowed.governed_by)}</b> <span class='label'>({esc(limits.status_label(governing))})</span> (the contact force
of the outer wheel reaches the limit at {_number(allowed.force_limited, 'm')[0]} mm; the inner wheel lifts off at
{_number(allowed.lift_off, 'm')[0]} mm), by {esc(assessment.model_text)}. Of every criterion, the one with the least
headroom on the sagitta axis is <b>{esc(assessment.governing.name)}</b>, at {_number(assessment.governing.allowable_sagitta, 'm')[0]} mm
(this dip: {_number(assessment.value('sagitta'), 'm')[0]} mm, utilisation {assessment.utilisation:.3g}).</p>
{_speed_paragraph(speed)}
<h2>Results</h2>
{verdict_table_html(assessment)}
<h2>Inputs</h2>
<table><tr><th>input</th><th>symbol</th><th>value</th><th>source</th></tr>{inputs}</table>
<h2>Equations used</h2>
<table><tr><th>what</th><th>equation</th><th>from</th></tr>{equations}</table>
<h2>Limits: source and status</h2>
<p class="small">Verified: read in a public copy of the rule. Secondary: read in a named secondary source, not in the
standard itself — check against the standard. Unsourced: railnb's notes only, no source found — check against the
standard. Illustrative: a typical value, not a standard's. Model: a bound of railnb's model, not a standard. Each rule
limits at its own level: passing is "below FRA's minimum safety standard, EN 13848-5's immediate action limit, Bane
NOR's maintenance limit", not "needs no maintenance".</p>
<table><tr><th>criterion</th><th>status</th><th>source</th></tr>{sources}</table>
<h2>Notes</h2>
<ul>{notes}{speed_notes}</ul>
{picture}
<p class="small">Computed by railnb {esc(__version__)} with numpy {esc(np.__version__)} and scipy
{esc(scipy.__version__)}. SI inside; shown in kN, mm, km/h. Symbols as in railnb's railnb/data/glossary.md.</p>
</body></html>
"""
    return _written(page, path)


def _hotspot_rows(defects, rows):
    esc = html.escape
    out = []
    for rank, (_, d) in enumerate(defects.head(rows).iterrows(), start=1):
        verdict = "pass" if d["acceptable"] else "fail"
        out.append(
            f"<tr><td class='num'>{rank}</td><td class='num'>{d['chainage'] / 1000:.3f}</td><td>{esc(str(d['rail']))}</td>"
            f"<td class='num'>{d['wavelength_used']:.3g}</td><td class='num'>{units.m_to_mm(d['sagitta_used']):.3g}</td>"
            f"<td class='num'>{units.m_to_mm(d['allowable_sagitta']):.3g}</td><td class='num'>{d['utilisation']:.3g}</td>"
            f"<td class='{verdict}'>{verdict}</td><td class='num'>{units.ms_to_kmh(d['allowable_speed']):.0f}</td>"
            f"<td class='small'>{esc(str(d['governed_by']))}</td>"
            f"<td class='small'>{'assess' if d['exact'] else 'tables'}</td></tr>")
    return "".join(out)


def line_note(screening, top=5, path=None, *, figure=None, rows=30, title="Screening of a recorded line") -> str:
    """One printable HTML page for a screened line: what was searched, the hotspot list, the worst verdicts.

    Parameters
    ----------
    screening : railnb.recording.Screening
        What :func:`railnb.recording.screen` (or :meth:`~railnb.recording.Screening.at`) returned.
    top : int, optional
        The worst defects whose full verdict follows (each criterion, its source and status), ≥ 0. [-]
    path : str or path-like, optional
        Also write the page there (UTF-8; parent folders are created). [-]
    figure : matplotlib.figure.Figure, optional
        A chart to embed, e.g. the screening dashboard's.
    rows : int, optional
        Rows of the hotspot list shown, ≥ 1. [-]
    title : str, optional
        The page's heading.

    Returns
    -------
    str
        The HTML page, self-contained.

    Examples
    --------
    >>> from railnb.recording import screen, synthetic
    >>> s = screen(synthetic(1500.0, dips=[(500.0, 8.0, 0.016, "left"), (1000.0, 15.0, 0.012, "both")], seed=3),
    ...            120 / 3.6, track_class=4)
    >>> page = line_note(s, top=1)
    >>> "Hotspot list" in page, page.count("<h3>"), "49 CFR 213.63" in page
    (True, 1, True)
    """
    from ._validation import check

    top = int(check("top", top, "-", 0.0))
    rows = int(check("rows", rows, "-", 1.0))
    esc = html.escape
    d = screening.defects
    judged = d[np.isfinite(d["utilisation"])]
    failing = judged[~judged["acceptable"]]
    o = screening.options
    case = o["case"]
    case_name = ("the paper's case study (Section 5)" if not hasattr(case, "choices")
                 else "; ".join(f"{kind} {name}" for kind, name in case.choices))
    rules = (f"FRA class {o['track_class']} ({o['traffic']})" if o["track_class"] is not None else "FRA not checked")
    curve = "straight track" if o["curve"] is None else (
        f"a curve of cant deficiency {units.m_to_mm(o['curve']['cant_deficiency']):.0f} mm (outer wheel Q + Q_I, "
        "inner wheel Q − Q_I)")
    notes = "".join(f"<li>{esc(n)}</li>" for n in screening.notes)
    s = screening.sections
    sections = ""
    if len(s):
        parts = []
        for rail, group in s.groupby("rail", sort=True):
            worst = group.loc[group["std"].idxmax()]
            parts.append(f"{esc(str(rail))}: median {units.m_to_mm(group['std'].median()):.3g} mm, largest "
                         f"{units.m_to_mm(worst['std']):.3g} mm at {worst['start'] / 1000:.1f}–{worst['end'] / 1000:.1f} km")
        sections = (f"<p>Standard deviation of the searched level per {s['end'].iloc[0] - s['start'].iloc[0]:.0f} m "
                    f"section — {'; '.join(parts)} <span class='label'>({esc(s.attrs.get('status', ''))})</span>.</p>")
    hotspots = _hotspot_rows(judged, rows)
    verdicts = []
    for rank, (label, row) in enumerate(judged.head(top).iterrows(), start=1):
        a = screening.assessment(label)
        verdicts.append(f"<h3>{rank}. {row['chainage'] / 1000:.3f} km, {esc(str(row['rail']))}: λ "
                        f"{row['wavelength_used']:.3g} m, α {units.m_to_mm(row['sagitta_used']):.3g} mm — "
                        f"{'acceptable' if a.acceptable else 'not acceptable'}</h3>"
                        + (f"<p class='small'>{esc(str(row['note']))}</p>" if row["note"] else "")
                        + f"<p>Allowable speed (searched up to the line speed): "
                          f"<b>{units.ms_to_kmh(row['allowable_speed']):.0f} km/h</b>.</p>"
                        + verdict_table_html(a))
    picture = (f"<h2>Chart</h2><img alt='the screened line' src='data:image/png;base64,{_figure_png(figure)}'>"
               if figure is not None else "")
    now = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{esc(title)} — railnb calculation note</title>
<style>{_CSS}</style></head><body>
<h1>{esc(title)}</h1>
<p class="small">Calculation note of railnb {esc(__version__)} — every isolated dip of a recording found, fitted in the
recording's measured domain, loaded and judged. {esc(now)}.</p>
<p><b>{len(judged)}</b> defects judged at the line speed <b>{units.ms_to_kmh(screening.speed):.0f} km/h</b>, of which
<b class='{'fail' if len(failing) else 'pass'}'>{len(failing)} not acceptable</b>; {len(screening.unexplained)} marks of the
searched signal no cosine dip explains were left out. Track and vehicle: {esc(case_name)}; {esc(rules)}; {esc(curve)};
damping ratio ζ = {o['damping_ratio']:g}.</p>
<p>Searched where the searched signal exceeds {units.m_to_mm(screening.threshold):.3g} mm: {esc(screening.threshold_text)}.</p>
{sections}
<h2>Hotspot list</h2>
<p class="small">Worst first, by utilisation u = α/α_allow (the largest over the criteria on the sagitta axis; u > 1
fails). "tables": read off railnb.ranking's tables (within 1 %, more than 2 % from every limit: the verdict cannot
turn); "assess": railnb.assessment.assess (near a limit, failing, or where the beam model gives the verdict).</p>
<table><tr><th>#</th><th>km</th><th>rail</th><th>λ [m]</th><th>α [mm]</th><th>allowable α [mm]</th><th>u</th>
<th>verdict</th><th>allowable speed [km/h]</th><th>governed by</th><th>from</th></tr>{hotspots}</table>
<p class="small">{min(rows, len(judged))} of {len(judged)} rows shown; the whole list downloads as CSV.</p>
<h2>The worst {min(top, len(judged))} defects: every criterion</h2>
{''.join(verdicts)}
<h2>Notes</h2>
<ul>{notes}</ul>
{picture}
<p class="small">Computed by railnb {esc(__version__)} with numpy {esc(np.__version__)} and scipy
{esc(scipy.__version__)}. SI inside; shown in kN, mm, km/h.</p>
</body></html>
"""
    return _written(page, path)


def _written(page, path):
    """``page``, written to ``path`` first (its folder made) unless ``path`` is None."""
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(page, encoding="utf-8")
    return page
