"""Screen a recording: the whole line with its hotspots ranked at a line speed, and one defect's verdict.

Three axes, built once. Above, the whole line: the searched signal of each rail (D1 of a raw
recording, the measured channel otherwise) against chainage — decimated to each bin's least and
largest value when the view holds more samples than :data:`EXACT_FROM` (every peak stays), every
sample when zoomed in (ipympl's toolbar, or :meth:`ScreeningDashboard.view`) — the threshold it
was searched with, and every defect found as a dot at its peak, coloured by its utilisation at
the line speed (:data:`UTILISATION_RANGE`; hollow where the tables cannot decide: below n = 2,
where the beam model gives the verdict, or within :data:`railnb.ranking.BAND` of a limit).
Below, the chosen defect: the measured signal beside its fitted dip in the recording's measured
domain (:func:`railnb.recording.dip_view`), and the dip's wheel–rail contact force over the
passage at the line speed (the paper's model; said where it does not hold). Beside the figure
the ten worst defects at the line speed, and under it the verdict table of the chosen one.

What a move costs: the line-speed slider re-ranks every defect off the tables
(:class:`railnb.ranking.Ranking`: every criterion is linear in the sagitta wherever the paper's
model holds, so no fit is repeated — microseconds per defect). The chosen defect's verdict is
:func:`railnb.assessment.assess` at once where the paper's model holds; where it does not, the
beam model's verdict and the allowable speed wait until the sliders rest (:mod:`._background`,
in worker processes). The hotspot list at the line speed downloads as CSV, decision-grade
(:meth:`railnb.recording.Screening.at`: assess wherever the tables cannot decide), and so does
the calculation note of the line (:func:`railnb.report.line_note`).
"""

from __future__ import annotations

import html
from functools import cached_property

import ipywidgets as widgets
import matplotlib
import numpy as np

from .. import assessment, defect, limits, ranking, report, units
from ..recording import Recording, Screening, default_threshold, dip_view, searched_measurement, searched_signal
from ._background import Background
from ._base import Dashboard, Memo, choice, picked, slider
from ._controls import fmt
from ._frontend import Download
from ._verdicts import ShowsVerdict, Verdict, defect_verdict

__all__ = ["ScreeningDashboard", "SPEED_RANGE_KMH", "EXACT_FROM", "OVERVIEW_BINS", "UTILISATION_RANGE",
           "HOTSPOT_ROWS"]

#: The line speed slider's range: EN 13848-5's tables end at 300 km/h. [km/h]
SPEED_RANGE_KMH = (20.0, 300.0)
#: Fewer samples than this in view: the overview draws every one; more: each bin's extremes. [-]
EXACT_FROM = 4000
#: The bins of the decimated overview (a least and a largest value each). [-]
OVERVIEW_BINS = 1500
#: The colour scale of the hotspots' utilisation: 0 to 1.2, red from 1 (fails). [-]
UTILISATION_RANGE = (0.0, 1.2)
#: The rows of the hotspot list beside the figure. [-]
HOTSPOT_ROWS = 10
_RAIL_COLOURS = {"left": "#4a7bb7", "right": "#b77a4a"}
_PASSAGE_MU = np.linspace(-0.25, 3.0, 400)  # x/λ from a quarter wavelength before the dip to two after it


def _decimated(x, y, lo, hi):
    """The samples of (x, y) within [lo, hi]: all of them if fewer than EXACT_FROM, else each of
    OVERVIEW_BINS bins' least and largest value, one above the other (a gap's NaN is skipped)."""
    a, b = np.searchsorted(x, [lo, hi])
    a, b = max(a - 1, 0), min(b + 1, x.size)
    xs, ys = x[a:b], y[a:b]
    if xs.size <= EXACT_FROM:
        return xs, ys, True
    per = int(np.ceil(xs.size / OVERVIEW_BINS))
    starts = np.arange(0, xs.size, per)
    low, high = np.fmin.reduceat(ys, starts), np.fmax.reduceat(ys, starts)
    centre = 0.5 * (xs[starts] + xs[np.minimum(starts + per - 1, xs.size - 1)])
    return np.repeat(centre, 2), np.column_stack([low, high]).ravel(), False


class ScreeningDashboard(ShowsVerdict, Dashboard):
    """The screening of a recording, re-ranked at any line speed, and the verdict on one of its defects.

    Parameters
    ----------
    screening : railnb.recording.Screening
        What :func:`railnb.recording.screen` returned for ``recording``.
    recording : railnb.recording.Recording
        The recording it screened (for the signal shown).
    background : bool, optional
        Compute the slow part of the chosen defect's verdict (the beam model's, the allowable
        speed) in worker processes when the sliders rest (in a running event loop); False: only
        on :meth:`compute_verdict`.
    """

    title = "Screen a recording — every isolated dip found, fitted, loaded, judged and ranked"
    VERDICT_STATUS = {
        "current": "✓ the chosen defect's verdict is up to date (the model that holds, the allowable speed): "
                   "computed in {seconds:.2f} s",
        "waiting": "… the chosen defect's beam-model verdict and allowable speed: waiting for the sliders to rest",
        "computing": "⏳ computing the chosen defect's full verdict… (the line follows live)",
        "stale": "the chosen defect's allowable speed is out of date (no event loop schedules it here: call "
                 "compute_verdict())",
    }
    figsize = (10.0, 6.6)
    export_name = "screening"

    def __init__(self, screening, recording, *, background=True):
        if not isinstance(screening, Screening):
            raise ValueError(f"screening must be what railnb.recording.screen returns; got {type(screening).__name__}")
        if not isinstance(recording, Recording):
            raise ValueError(f"recording must be a railnb.recording.Recording; got {type(recording).__name__}")
        d = screening.defects
        table = d[np.isfinite(d["utilisation"].to_numpy(dtype=float))] if len(d) else d
        if table.empty:
            raise ValueError("screening: no defect was judged (none found above the threshold); lower the threshold "
                             "(railnb.recording.screen(..., threshold=...)) to see the line")
        self.screening, self.recording = screening, recording
        self.table = table
        o = screening.options
        self.ranking = ranking.Ranking(np.clip(table["wavelength_used"].to_numpy(float), *limits.D1_TABLE_RANGE),
                                       np.where(table["rail"] == "both", "both", "one"), o["case"], o["vehicle"],
                                       track_class=o["track_class"], traffic=o["traffic"], curve=o["curve"],
                                       damping_ratio=o["damping_ratio"])
        self.alpha = table["sagitta_used"].to_numpy(float)
        self.km = table["chainage"].to_numpy(float) / 1000.0
        self.peak = table["peak"].to_numpy(float)
        self.searched = searched_signal(recording)
        self.searched_name = searched_measurement(recording.measured).name
        self._views = Memo(32)
        self._thresholds = Memo(64)
        self.controls = {
            "speed": slider("line speed V [km/h]", units.ms_to_kmh(screening.speed), *SPEED_RANGE_KMH, 1.0, ".0f"),
            "defect": choice("defect", self._defect_options(), table.index[0],
                             tooltip="ranked at the screening's line speed; click a dot on the line to choose one"),
        }
        self.hotspots = widgets.HTML()
        self.hotspots.add_class("railnb-hotspots")
        self.verdicts = widgets.HTML()
        self.verdicts.add_class("railnb-verdicts-live")
        self.status_line = widgets.HTML()
        self.csv_button = widgets.Button(description="hotspot list (CSV)", layout={"width": "auto"},
                                         tooltip="every defect judged at the line speed, worst first, with a row of "
                                                 "units (assess wherever the tables cannot decide)")
        self.note_button = widgets.Button(description="calculation note of the line (HTML)", layout={"width": "auto"},
                                          tooltip="one printable page: the screening, the hotspot list, the worst "
                                                  "defects' verdicts")
        self.download = Download()
        self.csv_button.on_click(self._on_csv)
        self.note_button.on_click(self._on_note)
        self.verdict = None
        self.background = Background(defect_verdict, self._accept_verdict, self._show_status, background=background)
        super().__init__()
        self.fig.canvas.mpl_connect("button_press_event", self.on_click)
        self.ax_line.callbacks.connect("xlim_changed", self._on_view)

    # -- figure -------------------------------------------------------------------------
    def build(self):
        fig = self.fig
        grid = fig.add_gridspec(2, 2, height_ratios=(1.0, 1.15), hspace=0.42, wspace=0.26)
        ax = self.ax_line = fig.add_subplot(grid[0, :])
        self.ax_fit = fig.add_subplot(grid[1, 0])
        self.ax_force = fig.add_subplot(grid[1, 1])
        x = self.recording.chainage / 1000.0
        self.lines = {}
        for rail in self.recording.rails:
            (self.lines[rail],) = ax.plot([], [], lw=0.6, color=_RAIL_COLOURS[rail], label=f"{rail} rail")
        thr = units.m_to_mm(self.screening.threshold)
        ax.axhline(thr, color="0.35", lw=0.8, ls="--", label=f"threshold ±{thr:.3g} mm")
        ax.axhline(-thr, color="0.35", lw=0.8, ls="--")
        self.norm = matplotlib.colors.Normalize(*UTILISATION_RANGE)
        self.cmap = matplotlib.colormaps["RdYlGn_r"]
        # colours set per point by update() (no colour array: a collection with one recolours itself at each draw)
        self.dots = ax.scatter(self.km, units.m_to_mm(self.peak), s=30, facecolors=self.cmap(np.zeros(self.km.size)),
                               edgecolors="k", linewidths=0.6, zorder=3, label="defects, coloured by utilisation")
        (self.ring,) = ax.plot([], [], "o", ms=14, mfc="none", mec="k", mew=2.0, zorder=4, label="the chosen defect")
        ax.set_xlim(x[0], x[-1])
        self._full_xlim = (float(x[0]), float(x[-1]))
        signal = np.concatenate([units.m_to_mm(v) for v in self.searched.values()])
        top = max(float(np.nanmax(signal)), float(units.m_to_mm(self.peak).max()), thr)
        bottom = min(float(np.nanmin(signal)), -thr)
        ax.set_ylim(bottom - 0.08 * (top - bottom), top + 0.12 * (top - bottom))
        ax.set_xlabel("chainage [km]")
        ax.set_ylabel(f"{self.searched_name} level [mm], down +")
        self.colorbar = fig.colorbar(matplotlib.cm.ScalarMappable(self.norm, self.cmap), ax=ax, pad=0.01,
                                     fraction=0.03)
        self.colorbar.set_label("utilisation u")
        self.legend = ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), fontsize="x-small", ncols=5,
                                frameon=False, borderaxespad=0.2)
        self.view_text = ax.text(0.995, 0.03, "", transform=ax.transAxes, ha="right", va="bottom", fontsize="x-small",
                                 color="0.3", bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1.5})
        f = self.ax_fit
        (self.measured_line,) = f.plot([], [], color="0.25", lw=1.0, label="measured")
        (self.fitted_line,) = f.plot([], [], color="C3", lw=1.8, label="fitted cosine dip")
        (self.over_line,) = f.plot([], [], color="C3", lw=5, alpha=0.15, solid_capstyle="butt", label="fitted over")
        f.set_xlabel("chainage [m]")
        f.set_ylabel("level [mm], down +")
        f.legend(loc="lower left", fontsize="x-small", framealpha=1.0)
        self.fit_title = f.set_title("", fontsize="small")
        g = self.ax_force
        (self.force_line,) = g.plot([], [], color="C0", lw=1.6, label="contact force Q + Q_I + P")
        (self.limit_line,) = g.plot([], [], color="C3", lw=1.2, ls="--", label="EN 14363 limit (unsourced)")
        (self.static_line,) = g.plot([], [], color="0.5", lw=0.9, ls=":", label="static, outer wheel")
        g.axhline(0.0, color="k", lw=0.6)
        g.set_xlabel("distance from the dip's start [m]")
        g.set_ylabel("contact force [kN]")
        g.legend(loc="lower right", fontsize="x-small", framealpha=1.0)
        self.force_title = g.set_title("", fontsize="small")

    def layout(self):
        w, h = self.fig.get_size_inches() * self.fig.dpi
        self.fig.subplots_adjust(left=64 / w, right=1 - 14 / w, bottom=48 / h, top=1 - 30 / h)

    def animated_artists(self):
        # the line's signal and its note change with the view only (its limits: a full draw), not with a move
        return [self.dots, self.ring, self.measured_line, self.fitted_line, self.over_line, self.force_line,
                self.limit_line, self.static_line, self.fit_title, self.force_title]

    # -- state ----------------------------------------------------------------------------
    def _defect_options(self):
        rows = []
        for rank, (label, row) in enumerate(self.table.iterrows(), start=1):
            rows.append((f"{rank}. {row['chainage'] / 1000:.3f} km, {row['rail']}, λ {row['wavelength_used']:.3g} m, "
                         f"α {units.m_to_mm(row['sagitta_used']):.3g} mm", label))
        return rows

    def speed(self):
        """The line speed of the slider. [m/s]"""
        return float(units.kmh_to_ms(self.values()["speed"]))

    def judgement(self, speed=None) -> ranking.Judgement:
        """Every defect's verdict at the line speed (the slider's by default), off the tables."""
        return self.ranking.judge(self.alpha, self.speed() if speed is None else speed)

    def chosen(self):
        """(position in :attr:`table`, its row) of the chosen defect."""
        label = self.values()["defect"]
        return int(self.table.index.get_loc(label)), self.table.loc[label]

    def view(self, start_km=None, end_km=None):
        """Show the line between two chainages [km] (None: its ends), as the toolbar's zoom does."""
        lo = self._full_xlim[0] if start_km is None else float(start_km)
        hi = self._full_xlim[1] if end_km is None else float(end_km)
        if not hi > lo:
            raise ValueError(f"end_km [km] must be above start_km ({lo:g} km); got {hi!r}")
        with self.lock:
            self.ax_line.set_xlim(lo, hi)  # _on_view draws the samples of the new view
            self.redraw(full=True)

    def _on_view(self, ax):
        lo, hi = ax.get_xlim()
        x = self.recording.chainage / 1000.0
        exact = True
        for rail, line in self.lines.items():
            xs, ys, every = _decimated(x, units.m_to_mm(self.searched[rail]), lo, hi)
            line.set_data(xs, ys)
            exact &= every
        self.overview_exact = exact
        self.view_text.set_text("every sample" if exact else
                                f"each bin's extremes ({OVERVIEW_BINS} bins): zoom in for every sample")

    def _threshold_needed(self, speed):
        s, o = self.screening, self.screening.options
        return self._thresholds(round(speed, 6), lambda: default_threshold(
            s.measured, speed, o["case"], o["vehicle"], track_class=o["track_class"], curve=o["curve"],
            damping_ratio=o["damping_ratio"], report_from=o["report_from"], step=s.step)[0])

    def _options(self):
        o = self.screening.options
        curve = o["curve"]
        return (("track_class", o["track_class"]), ("traffic", o["traffic"]),
                ("curve", None if curve is None else tuple(sorted(curve.items()))),
                ("damping_ratio", float(o["damping_ratio"])))

    def _job(self):
        _, row = self.chosen()
        V = self.speed()
        rails = "both" if row["rail"] == "both" else "one"
        args = (self.screening.options["case"], self.screening.options["vehicle"], float(row["wavelength_used"]),
                float(row["sagitta_used"]), V, (*self._options(), ("rails", rails)),
                (min(5.0 * units.kmh_to_ms(1.0), 0.5 * V), V))
        return (self.values()["defect"], round(V, 9)), args

    def verdict_is_current(self) -> bool:
        """Whether :attr:`verdict` (the slow part: beam model, allowable speed) is for the present settings."""
        return self.verdict is not None and self.background.key == self._job()[0]

    def compute_verdict(self, workers=False):
        """Compute the chosen defect's full verdict now (in this process, or waiting for the workers)."""
        key, args = self._job()
        self.background.compute_now(key, args, workers=workers)
        return self.verdict

    def assess(self, model="auto"):
        """The chosen defect's verdict at the line speed: :func:`railnb.assessment.assess`."""
        _, row = self.chosen()
        o = dict(self._options())
        if o["curve"] is not None:
            o["curve"] = dict(o["curve"])
        return assessment.assess(float(row["wavelength_used"]), float(row["sagitta_used"]), self.speed(),
                                 self.screening.options["case"], self.screening.options["vehicle"], model=model,
                                 rails="both" if row["rail"] == "both" else "one", **o)

    # -- update ---------------------------------------------------------------------------
    def update(self):
        V = self.speed()
        j = self.judgement(V)
        self.current = j
        colours = self.cmap(self.norm(np.minimum(j.utilisation, UTILISATION_RANGE[1])))
        colours[~j.sure, 3] = 0.35
        self.dots.set_facecolors(colours)
        self.dots.set_edgecolors(np.where(j.sure[:, None], [[0.0, 0.0, 0.0, 1.0]], [[0.45, 0.45, 0.45, 1.0]]))
        self.dots.set_sizes(18.0 + 70.0 * np.minimum(j.utilisation, 1.5))
        if not hasattr(self, "overview_exact"):
            self._on_view(self.ax_line)
        i, row = self.chosen()
        self.ring.set_data([self.km[i]], [units.m_to_mm(self.peak[i])])
        self._draw_fit(row)
        n = float(j.frequency_ratio[i])
        holds = n >= assessment.PAPER_MODEL_FROM_N
        self._draw_force(row, V, n, holds)
        current = self.verdict_is_current()
        a = self.verdict.assessment if current and isinstance(self.verdict, Verdict) else \
            self.assess(model="auto" if holds else "paper")
        self.assessment = a
        self.provisional = not holds and not current
        self.verdicts.value = self._verdict_html(a, n, row)
        self.hotspots.value = self._hotspots_html(j)
        failing = ~j.acceptable
        needed = self._threshold_needed(V)
        if needed < self.screening.threshold * (1 - 1e-9):
            self.warn(f"Searched at {units.ms_to_kmh(self.screening.speed):.0f} km/h with a threshold of "
                      f"{units.m_to_mm(self.screening.threshold):.3g} mm: at {units.ms_to_kmh(V):.0f} km/h every dip of "
                      f"utilisation ≥ {self.screening.options['report_from']:g} needs {units.m_to_mm(needed):.3g} mm — "
                      "screen again at this speed to be sure none is missed.")
        else:
            self.warn("")
        speed = self.verdict.speed if current and isinstance(self.verdict, Verdict) else None
        worst = int(np.argmax(j.utilisation))
        self.show_readout([
            ("line speed", f"{units.ms_to_kmh(V):.0f} km/h (screened at {units.ms_to_kmh(self.screening.speed):.0f})"),
            ("defects judged", f"{len(self.table)} ({len(self.screening.unexplained)} marks left unexplained)"),
            ("not acceptable at this speed", f"{int(failing.sum())} ({int((failing & ~j.sure).sum())} provisional)"
             + ("" if self.ranking.class_speed is None or V <= float(self.ranking.class_speed[1].value) * (1 + 1e-12)
                else f": all, above FRA class {self.ranking.track_class}'s "
                     f"{units.ms_to_kmh(float(self.ranking.class_speed[1].value)):.0f} km/h")),
            ("worst", f"{self.km[worst]:.3f} km, u = {j.utilisation[worst]:.3g}"),
            ("chosen: u, governed by", f"{a.utilisation:.3g}, {html.escape(a.governing.name.split(':')[0])}"),
            ("chosen: n = λ/(V T_n), model", f"{n:.3g}, " + ("paper's" if holds else "beam" +
                                                              ("" if current else ": when the sliders rest…"))),
            ("chosen: allowable speed", "when the sliders rest…" if speed is None else
             f"{fmt(units.ms_to_kmh(speed.speed), 'km/h')} ({html.escape(speed.governed_by.split(':')[0])})"),
        ])
        key, args = self._job()
        self.background.moved(key, args)

    def _draw_fit(self, row):
        label = row.name
        rail = row["fitted_on"] if row["rail"] == "both" else row["rail"]
        v = self._views(label, lambda: dip_view(self.recording, rail, float(row["chainage"]), float(row["wavelength"]),
                                                float(row["sagitta"])))
        self.measured_line.set_data(v.chainage, units.m_to_mm(v.measured))
        self.fitted_line.set_data(v.chainage, units.m_to_mm(v.fitted))
        over = np.where(v.fitted_over, units.m_to_mm(v.fitted), np.nan)
        self.over_line.set_data(v.chainage, over)
        self.fit_title.set_text(f"{row['rail']} rail{'s' if row['rail'] == 'both' else ''} at "
                                f"{row['chainage'] / 1000:.3f} km ({rail}'s fit): λ {row['wavelength']:.3g} m, "
                                f"α {units.m_to_mm(row['sagitta']):.3g} mm, rms misfit "
                                f"{units.m_to_mm(v.residual):.2g} mm")
        self.ax_fit.set_xlim(v.chainage[0], v.chainage[-1])
        both = np.concatenate([v.measured, v.fitted])
        self.fit_limits(self.ax_fit, units.m_to_mm(np.nanmin(both)), units.m_to_mm(np.nanmax(both)), slack=0.6)

    def _draw_force(self, row, V, n, holds):
        r = self.ranking
        lam, alpha = float(row["wavelength_used"]), float(row["sagitta_used"])
        x = _PASSAGE_MU * lam
        if n <= defect.N_MAX:
            p = np.where(_PASSAGE_MU < 0.0, 0.0,
                         defect.contact_force(np.maximum(_PASSAGE_MU, 0.0), n, r.mass_ratio, r.zeta))
        else:  # quasi-static
            p = np.zeros_like(_PASSAGE_MU)
        force = r.wheel.outer + alpha * r.scale * p
        limit = float(limits.wheel_force_limit(V, r.wheel.Q).value)
        self.force_line.set_data(x, units.n_to_kn(force))
        self.limit_line.set_data(x[[0, -1]], units.n_to_kn([limit, limit]))
        self.static_line.set_data(x[[0, -1]], units.n_to_kn([r.wheel.outer, r.wheel.outer]))
        self.force_line.set_alpha(1.0 if holds else 0.45)
        self.force_title.set_text(f"at {units.ms_to_kmh(V):.0f} km/h, n = {n:.3g}: the paper's model, unfiltered"
                                  + ("" if holds else f" — it does not hold (n < {assessment.PAPER_MODEL_FROM_N:g}): "
                                     "the verdict is the beam model's"))
        self.ax_force.set_xlim(x[0], x[-1])
        self.fit_limits(self.ax_force, min(0.0, units.n_to_kn(force.min())),
                        max(units.n_to_kn(limit), units.n_to_kn(force.max())), slack=0.5)

    def _hotspots_html(self, j):
        order = np.argsort(-j.utilisation, kind="stable")[:HOTSPOT_ROWS]
        rows = []
        for rank, i in enumerate(order, start=1):
            row = self.table.iloc[i]
            u = j.utilisation[i]
            style = "color:#b00000;font-weight:bold" if not j.acceptable[i] else ""
            mark = "" if j.sure[i] else " <span title='provisional: the tables cannot decide here'>*</span>"
            rows.append(f"<tr style='{style}'><td>{rank}</td><td>{row['chainage'] / 1000:.3f}</td><td>{row['rail']}</td>"
                        f"<td>{row['wavelength_used']:.3g}</td><td>{units.m_to_mm(row['sagitta_used']):.3g}</td>"
                        f"<td>{u:.3g}{mark}</td><td>{units.m_to_mm(j.allowable_sagitta[i]):.3g}</td>"
                        f"<td>{html.escape(str(j.governed_by[i]).split(':')[0])}</td></tr>")
        head = ("<tr><th>#</th><th>km</th><th>rail</th><th>λ [m]</th><th>α [mm]</th><th>u</th>"
                "<th>allowable α [mm]</th><th>governed by</th></tr>")
        return (f"<div style='font-size:85%'><b>The worst {len(order)} at {units.ms_to_kmh(self.speed()):.0f} km/h</b> "
                "(read off railnb.ranking's tables; * provisional)"
                f"<table class='railnb-hotspot-table'>{head}{''.join(rows)}</table></div>")

    def _verdict_html(self, a, n, row):
        head = ""
        if self.provisional:
            head = ("<b style='color:#8a6d00'>provisional: the paper's model, which does not hold here "
                    f"(n = {n:.3g} &lt; {assessment.PAPER_MODEL_FROM_N:g}); the beam model's verdict follows when the "
                    "sliders rest</b><br>")
        head += ("<b style='color:#0a6b0a'>acceptable: every criterion passes, each at its own level</b>"
                 if a.acceptable else
                 "<b style='color:#b00000'>not acceptable: fails " + html.escape("; ".join(a.failing)) + "</b>")
        note = str(row["note"]) if row["note"] else ""
        if a.model == "beam" and note.startswith("provisional"):  # the screen's note, now answered
            note = "judged by the beam model" + note[len("provisional"):].split(";")[0]
        where = (f"The defect at {row['chainage'] / 1000:.3f} km ({row['rail']}), judged at λ = "
                 f"{row['wavelength_used']:.3g} m" + (f" ({html.escape(note)})" if note else ""))
        style = "font-size:90%" + (";opacity:0.55" if self.provisional else "")
        return (f"<div style='{style}'><p style='margin:0.2em 0'>{where}</p>{head}"
                f"{report.verdict_table_html(a, compact=True)}</div>")

    # -- interaction ----------------------------------------------------------------------
    def on_click(self, event):
        """A click on the line (left button, no zoom or pan active) chooses the nearest defect within 12 px."""
        i = picked(event, self.ax_line, self.km, units.m_to_mm(self.peak))
        if i is not None:
            self.set(defect=self.table.index[i])

    def screening_at_speed(self):
        """The screening's defects judged at the slider's line speed, decision-grade
        (:meth:`railnb.recording.Screening.at`)."""
        return self.screening.at(self.speed())

    def _on_csv(self, _button):
        s = self.screening_at_speed()
        self.download.send_file(f"hotspots_{units.ms_to_kmh(s.speed):.0f}kmh.csv", s.csv_text().encode("utf-8"),
                                "text/csv")

    def line_note(self, top=5):
        """The calculation note of the line at the slider's speed (:func:`railnb.report.line_note`)."""
        with self.lock:  # the note draws the figure into it
            return report.line_note(self.screening_at_speed(), top=top, figure=self.fig)

    def _on_note(self, _button):
        page = self.line_note().encode("utf-8")
        self.download.send_file(f"line_note_{self.values()['speed']:.0f}kmh.html", page, "text/html")

    @cached_property
    def widget(self):
        body = super().widget
        return widgets.VBox([self.status_line, body, widgets.HBox([self.hotspots]), self.verdicts,
                             widgets.HBox([self.csv_button, self.note_button, self.download])])

    def export_table(self):
        j = getattr(self, "current", None) or self.judgement()
        return {"chainage": ("m", self.table["chainage"].to_numpy(float)),
                "wavelength": ("m", self.table["wavelength_used"].to_numpy(float)),
                "sagitta": ("m", self.alpha),
                "utilisation": ("-", j.utilisation),
                "allowable_sagitta": ("m", j.allowable_sagitta),
                "contact_force": ("N", j.contact_force)}
