"""When to repair: the defects of a line recorded several times, each one's growth and the date it reaches its limit.

Two axes, built once. Above, the line: each defect seen in any recording at its chainage (the
reference's) and its latest sagitta, coloured by the years left until it reaches its allowable
sagitta at the line speed (:data:`YEARS_RANGE`; grey where no date is forecast: a growth that is
not significant, or none). Below, the chosen defect's sagitta against time: each recording's fit,
the forecast from the latest sighting at the measured growth up to the allowable sagitta (the
limit date), the fan of the growth's uncertainty (the earliest and the latest date), the
allowable sagitta at the line speed, and the day of the latest recording. Beside the figure the
maintenance list at the line speed, soonest first.

The line-speed slider moves every date: a slower line raises the allowable sagittas (EN 13848-5's
speed bands, the dynamics) and buys time. Each speed's comparison is exact, not read off a
table: every screening judged again at that speed (:meth:`railnb.recording.Screening.at`, no
search or fit again) and compared with the alignments found once
(:func:`railnb.recording.compare`) — about 0.1 s for four runs of 6 km, kept per speed, so that a
speed met again costs nothing. The maintenance list at the slider's speed downloads as CSV.
"""

from __future__ import annotations

import html
from functools import cached_property

import ipywidgets as widgets
import matplotlib
import numpy as np
import pandas as pd

from .. import units
from ..recording import Comparison, Screening, compare
from ._base import Dashboard, Memo, choice, picked, slider
from ._frontend import Download

__all__ = ["GrowthDashboard", "SPEED_STEP_KMH", "YEARS_RANGE", "LIST_ROWS"]

#: The line speed slider's step: each speed's comparison is computed once and kept. [km/h]
SPEED_STEP_KMH = 5.0
#: The colour scale of the years left to a defect's limit date. [year]
YEARS_RANGE = (0.0, 10.0)
#: The rows of the maintenance list beside the figure. [-]
LIST_ROWS = 10
_YEAR_DAYS = 365.25


class GrowthDashboard(Dashboard):
    """A line's defects compared over its recordings, forecast at any line speed.

    Parameters
    ----------
    comparison : railnb.recording.Comparison
        What :func:`railnb.recording.compare` returned for ``screenings``.
    screenings : sequence of railnb.recording.Screening
        The screenings it compared, in its order (the reference first).
    recordings : sequence of railnb.recording.Recording, optional
        The recordings they screened, as given to ``compare`` (the coverage of each run).
    speed_range_kmh : (float, float), optional
        The line speed slider's range. [km/h]
    """

    title = "When to repair — each defect's growth and the date it reaches its limit"
    figsize = (10.0, 6.2)
    export_name = "growth"

    def __init__(self, comparison, screenings, recordings=None, *, speed_range_kmh=(40.0, 250.0)):
        if not isinstance(comparison, Comparison):
            raise ValueError(f"comparison must be what railnb.recording.compare returns; got "
                             f"{type(comparison).__name__}")
        screenings = list(screenings)
        if len(screenings) != len(comparison.dates) or not all(isinstance(s, Screening) for s in screenings):
            raise ValueError(f"screenings must be the {len(comparison.dates)} railnb.recording.Screening compared, in "
                             f"its order; got {len(screenings)} of types {sorted({type(s).__name__ for s in screenings})}")
        if comparison.defects.empty:
            raise ValueError("comparison: no defect was seen in any recording; nothing to forecast")
        self.comparison, self.screenings, self.recordings = comparison, screenings, recordings
        self.dates = [pd.Timestamp(d) for d in comparison.dates]
        self.latest = max(self.dates)
        self._at = Memo(64)
        self._thresholds = Memo(64)
        lo, hi = (float(v) for v in speed_range_kmh)
        start = units.ms_to_kmh(comparison.speed)
        self.controls = {
            "speed": slider("line speed V [km/h]", start, lo, hi, SPEED_STEP_KMH, ".0f"),
            "defect": choice("defect", self._defect_options(comparison.defects), comparison.defects.index[0],
                             tooltip="the maintenance list at the comparison's line speed; click a dot to choose one"),
        }
        self.listing = widgets.HTML()
        self.csv_button = widgets.Button(description="maintenance list (CSV)", layout={"width": "auto"},
                                         tooltip="every defect at the slider's line speed, soonest first, a row of units")
        self.download = Download()
        self.csv_button.on_click(self._on_csv)
        super().__init__()
        self.fig.canvas.mpl_connect("button_press_event", self.on_click)

    # -- data -------------------------------------------------------------------------------
    @staticmethod
    def _defect_options(table):
        out = []
        for rank, (label, row) in enumerate(table.iterrows(), start=1):
            date = "no date" if pd.isna(row["limit_date"]) else f"{row['limit_date']:%Y-%m}"
            out.append((f"{rank}. {row['chainage'] / 1000:.3f} km, {row['rail']}, {row['status']}, {date}", label))
        return out

    def speed(self):
        """The line speed of the slider. [m/s]"""
        return float(units.kmh_to_ms(self.values()["speed"]))

    def comparison_at(self, speed=None) -> Comparison:
        """The comparison with every screening judged at ``speed`` [m/s] (the slider's by default)."""
        V = self.speed() if speed is None else float(speed)
        if abs(V - self.comparison.speed) < 1e-9:
            return self.comparison
        return self._at(round(V, 6), lambda: compare([s.at(V) for s in self.screenings], self.comparison.dates,
                                                     alignments=list(self.comparison.alignments),
                                                     recordings=self.recordings,
                                                     repeatability=self.comparison.repeatability))

    def _rows(self, table):
        """``table``'s rows in the order of the comparison's own table (the dots, the drop-down's labels)."""
        key = table[["chainage", "rail"]].round({"chainage": 6})
        index = pd.MultiIndex.from_frame(key)
        mine = pd.MultiIndex.from_frame(self.comparison.defects[["chainage", "rail"]].round({"chainage": 6}))
        where = index.get_indexer(mine)
        if (where < 0).any():
            raise ValueError("the comparison at another speed lost a defect; its rows no longer match")
        return table.iloc[where].set_axis(self.comparison.defects.index)

    # -- figure -----------------------------------------------------------------------------
    def build(self):
        fig = self.fig
        grid = fig.add_gridspec(2, 1, height_ratios=(1.0, 1.25), hspace=0.38)
        ax = self.ax_line = fig.add_subplot(grid[0])
        d = self.comparison.defects
        self.km = d["chainage"].to_numpy(float) / 1000.0
        self.depth = units.m_to_mm(d["sagitta"].fillna(d[[c for c in d.columns if c.startswith("sagitta_")]]
                                                       .max(axis=1)).to_numpy(float))
        self.norm = matplotlib.colors.Normalize(*YEARS_RANGE)
        self.cmap = matplotlib.colormaps["RdYlGn"]
        self.dots = ax.scatter(self.km, self.depth, s=40, facecolors=self.cmap(np.ones(self.km.size)),
                               edgecolors="k", linewidths=0.6, zorder=3)
        (self.ring,) = ax.plot([], [], "o", ms=15, mfc="none", mec="k", mew=2.0, zorder=4)
        ax.set_xlim(0.0, max(self.km.max() * 1.02, 0.1))
        ax.set_ylim(0.0, max(self.depth.max(), 1.0) * 1.25)
        ax.set_xlabel("chainage [km] (the reference run's)")
        ax.set_ylabel("sagitta, latest run [mm]")
        self.colorbar = fig.colorbar(matplotlib.cm.ScalarMappable(self.norm, self.cmap), ax=ax, pad=0.01,
                                     fraction=0.03)
        self.colorbar.set_label("years to the limit")
        self.line_text = ax.text(0.005, 0.96, "", transform=ax.transAxes, va="top", fontsize="x-small", color="0.25")
        g = self.ax_time = fig.add_subplot(grid[1])
        (self.points,) = g.plot([], [], "o", color="k", ms=6, label="each run's fit")
        (self.forecast,) = g.plot([], [], "-", color="C3", lw=1.8, label="forecast at the measured growth")
        (self.fan_low,) = g.plot([], [], "--", color="C3", lw=0.9, alpha=0.7, label="growth ± its uncertainty")
        (self.fan_high,) = g.plot([], [], "--", color="C3", lw=0.9, alpha=0.7)
        (self.allowed,) = g.plot([], [], "-", color="C0", lw=1.4, label="allowable sagitta at the line speed")
        (self.limit_marker,) = g.plot([], [], "v", color="C3", ms=10, label="the limit date")
        self.today = g.axvline(self.latest, color="0.5", lw=0.8, ls=":", label="latest run")
        g.set_ylabel("sagitta [mm]")
        g.legend(loc="upper left", fontsize="x-small", ncols=2, framealpha=1.0)
        self.time_title = g.set_title("", fontsize="small")
        g.xaxis_date()

    def layout(self):
        w, h = self.fig.get_size_inches() * self.fig.dpi
        self.fig.subplots_adjust(left=62 / w, right=1 - 14 / w, bottom=40 / h, top=1 - 24 / h)

    def animated_artists(self):
        return [self.dots, self.ring, self.line_text, self.points, self.forecast, self.fan_low, self.fan_high,
                self.allowed, self.limit_marker, self.time_title]

    # -- update -----------------------------------------------------------------------------
    def update(self):
        V = self.speed()
        table = self._rows(self.comparison_at(V).defects)
        self.current = table
        years = (table["limit_date"] - self.latest).dt.days.to_numpy(float) / _YEAR_DAYS
        colours = self.cmap(self.norm(np.clip(np.nan_to_num(years, nan=YEARS_RANGE[1]), *YEARS_RANGE)))
        colours[np.isnan(years)] = (0.75, 0.75, 0.75, 1.0)
        self.dots.set_facecolors(colours)
        label = self.values()["defect"]
        i = int(self.comparison.defects.index.get_loc(label))
        self.ring.set_data([self.km[i]], [self.depth[i]])
        row = table.loc[label]
        self._draw_history(row)
        dated = table["limit_date"].notna()
        soonest = table.loc[dated, "limit_date"].min() if dated.any() else None
        self.line_text.set_text(f"{int(dated.sum())} of {len(table)} defects reach their limit on a forecast date at "
                                f"{units.ms_to_kmh(V):.0f} km/h" + ("" if soonest is None else
                                                                    f"; the first on {soonest:%Y-%m-%d}"))
        self.listing.value = self._list_html(table)
        short = self._thresholds(round(V, 6), lambda: [
            (k, what, had, needed) for k, sc in enumerate(self.screenings)
            for what, had, needed in sc.thresholds_at(V) if needed < had * (1 - 1e-9)])
        if short:
            k, what, had, needed = short[0]
            self.warn(f"Run {k + 1} was searched in {what} from {units.m_to_mm(had):.3g} mm; at "
                      f"{units.ms_to_kmh(V):.0f} km/h every dip of utilisation ≥ ½ needs {units.m_to_mm(needed):.3g} mm: "
                      "a dip found at neither threshold may be missing from this list — screen again at this speed.")
        else:
            self.warn("")
        u = row["growth_std"]
        self.show_readout([
            ("line speed", f"{units.ms_to_kmh(V):.0f} km/h (compared at {units.ms_to_kmh(self.comparison.speed):.0f})"),
            ("chosen", f"{row['chainage'] / 1000:.3f} km, {html.escape(str(row['rail']))}, λ {row['wavelength']:.3g} m"),
            ("status", html.escape(str(row["status"]))),
            ("growth", f"{units.m_to_mm(row['growth']):.2f} mm/year" + ("" if pd.isna(u) else
                                                                     f" ± {units.m_to_mm(u):.2f}")),
            ("allowable sagitta", f"{units.m_to_mm(row['allowable_sagitta']):.3g} mm "
                                  f"({html.escape(str(row['governed_by']).split(':')[0])})"),
            ("limit date", _date_range(row)),
        ])

    def _draw_history(self, row):
        columns = [f"sagitta_{d:%Y-%m-%d}" for d in self.dates]
        seen = [(d, row[c]) for d, c in zip(self.dates, columns) if pd.notna(row[c])]
        t = [d for d, _ in seen]
        a = [units.m_to_mm(v) for _, v in seen]
        self.points.set_data(t, a)
        allow = units.m_to_mm(row["allowable_sagitta"])
        end = max([row[c] for c in ("limit_date", "limit_date_earliest", "limit_date_latest") if pd.notna(row[c])] +
                  [self.latest + pd.Timedelta(days=3 * 365)])
        end = min(end, self.latest + pd.Timedelta(days=30 * 365))
        start = min(self.dates) - pd.Timedelta(days=60)
        self.allowed.set_data([start, end], [allow, allow])
        last_t, last_a = (t[-1], a[-1]) if t else (self.latest, 0.0)
        if pd.notna(row["limit_date"]):
            self.forecast.set_data([last_t, row["limit_date"]], [last_a, allow])
            self.limit_marker.set_data([row["limit_date"]], [allow])
        else:
            self.forecast.set_data([], [])
            self.limit_marker.set_data([], [])
        for line, key in ((self.fan_low, "limit_date_earliest"), (self.fan_high, "limit_date_latest")):
            if pd.notna(row[key]):
                line.set_data([last_t, row[key]], [last_a, allow])
            else:
                line.set_data([], [])
        self.time_title.set_text(f"{row['chainage'] / 1000:.3f} km: {row['status']}; " + html.unescape(_date_range(row)))
        g = self.ax_time
        g.set_xlim(start, end + pd.Timedelta(days=60))
        self.fit_limits(g, 0.0, max(max(a, default=0.0), allow), slack=0.4)

    def _list_html(self, table):
        shown = table.sort_values(["limit_date", "limit_date_earliest"], kind="stable").head(LIST_ROWS)
        rows = []
        for rank, (_, r) in enumerate(shown.iterrows(), start=1):
            rows.append(f"<tr><td>{rank}</td><td>{r['chainage'] / 1000:.3f}</td><td>{html.escape(str(r['rail']))}</td>"
                        f"<td>{html.escape(str(r['status']))}</td><td>{units.m_to_mm(r['sagitta']):.3g}</td>"
                        f"<td>{units.m_to_mm(r['growth']):.2g}</td><td>{units.m_to_mm(r['allowable_sagitta']):.3g}</td>"
                        f"<td>{_date_range(r)}</td></tr>")
        head = ("<tr><th>#</th><th>km</th><th>rail</th><th>status</th><th>α [mm]</th><th>growth [mm/yr]</th>"
                "<th>allowable α [mm]</th><th>limit date (earliest–latest)</th></tr>")
        return (f"<div style='font-size:85%'><b>The maintenance list at {units.ms_to_kmh(self.speed()):.0f} km/h</b>"
                f"<table class='railnb-maintenance-table'>{head}{''.join(rows)}</table></div>")

    # -- interaction --------------------------------------------------------------------------
    def on_click(self, event):
        """A click on the line (left button, no zoom or pan active) chooses the nearest defect within 12 px."""
        i = picked(event, self.ax_line, self.km, self.depth)
        if i is not None:
            self.set(defect=self.comparison.defects.index[i])

    def maintenance_csv(self) -> bytes:
        """The comparison at the slider's speed as CSV with a row of units, soonest first
        (:meth:`railnb.recording.Comparison.csv_text`)."""
        return self.comparison_at().csv_text().encode("utf-8")

    def _on_csv(self, _button):
        self.download.send_file(f"maintenance_{self.values()['speed']:.0f}kmh.csv", self.maintenance_csv(), "text/csv")

    @cached_property
    def widget(self):
        body = super().widget
        return widgets.VBox([body, widgets.HBox([self.listing]), widgets.HBox([self.csv_button, self.download])])

    def export_table(self):
        t = getattr(self, "current", None)
        t = self.comparison.defects if t is None else t
        years = (t["limit_date"] - self.latest).dt.days.to_numpy(float) / _YEAR_DAYS
        return {"chainage": ("m", t["chainage"].to_numpy(float)), "growth": ("m/year", t["growth"].to_numpy(float)),
                "allowable_sagitta": ("m", t["allowable_sagitta"].to_numpy(float)),
                "years_to_limit": ("year", years)}


def _date_range(row) -> str:
    """The limit date and its range, in words (HTML-escaped)."""
    fmt = "%Y-%m-%d"
    if pd.notna(row["limit_date"]):
        low = "" if pd.isna(row["limit_date_earliest"]) else f"{row['limit_date_earliest']:{fmt}}"
        high = "beyond reach" if pd.isna(row["limit_date_latest"]) else f"{row['limit_date_latest']:{fmt}}"
        return f"{row['limit_date']:{fmt}} ({low} – {high})"
    if pd.notna(row["limit_date_earliest"]):
        return f"no date (growth not significant); not before {row['limit_date_earliest']:{fmt}}"
    return "no date"
