"""Is this defect acceptable? The verdict of every criterion, and the allowable-defect chart.

One axes, log–log, built once: the allowable sagitta against wavelength
(:func:`railnb.assessment.allowable_sagitta_curves`, the paper's model, the unfiltered peak
of the contact force) for the speeds of :data:`CHART_SPEEDS_KMH` (thin) and the line speed
(thick), the inner wheel's lift-off sagitta at the line speed (dotted), the geometry limits
converted to the same sagitta axis — EN 13848-5 D1 at the line speed (the strictest reading of
its filter), the chosen FRA class (for a dip in both rails or in one), Bane NOR's joint dip at
an insulated joint — the wavelengths where the paper's model does not hold at the line speed
(n < :data:`railnb.assessment.PAPER_MODEL_FROM_N`, shaded: there the verdict is the beam
model's), the chosen defect (a ring, green if it passes every criterion, red if not) and the
verdict's own allowable sagitta at its wavelength (a cross). Beside it, the verdict table of
:func:`railnb.assessment.assess` (value, limit, margin, verdict, status, source, level of
each criterion) and a read-out.

The track and vehicle are chosen from the presets (:func:`railnb.presets.build_case`,
drop-downs); the sliders set the line speed, the defect, the cant deficiency of a curve and
the damping ratio. A click on the chart sets the defect's wavelength and sagitta.

What a move costs, and what waits for the release: the chart's spectrum is computed once per
track state (the grid of frequency ratios does not depend on the line speed), the geometry
limits' band filters once per process (:mod:`railnb.limits` keeps them), and the verdict of
the paper's model is exact at the chosen point on every move. Two results take seconds and
wait until the sliders rest (:mod:`._background`, in worker processes, never blocking a drag):
the beam model's verdict where the paper's model does not hold — meanwhile the table shows
the paper's model's verdict, faint, and says it is provisional — and the speed up to which
the dip is acceptable (:func:`railnb.assessment.allowable_speed`).
"""

from __future__ import annotations

import html
from functools import cached_property, lru_cache

import ipywidgets as widgets
import matplotlib
import numpy as np
from matplotlib.patches import Rectangle

from .. import assessment, design, limits, loads, presets, report, units
from ._background import Background
from ._base import Dashboard, choice, slider
from ._controls import fmt
from ._frontend import Download
from ._verdicts import ShowsVerdict, Verdict, verdict

__all__ = ["AcceptabilityDashboard", "CHART_SPEEDS_KMH", "CHART_WAVELENGTH", "CHART_SAGITTA_MM",
           "SPEED_RANGE_KMH", "FRA_CHOICES", "JOINT_CHOICES", "RAIL_CHOICES", "TRAFFIC_CHOICES"]

#: The speeds of the thin curves: the upper ends of EN 13848-5's speed bands, and 40 km/h. [km/h]
CHART_SPEEDS_KMH = (40.0, 80.0, 120.0, 160.0, 230.0, 300.0)
#: The line speed slider's range: EN 13848-5 and Bane NOR give limits up to 300 km/h. [km/h]
SPEED_RANGE_KMH = (20.0, 300.0)
#: The chart's wavelengths, and the wavelength slider's range: D1 and D2 of EN 13848-1. [m]
CHART_WAVELENGTH = (1.0, 70.0)
#: The chart's sagitta axis, fixed (a fixed log axis blits on every move). [mm]
CHART_SAGITTA_MM = (0.1, 1000.0)
#: The FRA classes offered: none, or 1–9 (49 CFR 213.63, 213.331); plain labels, read back by
#: :meth:`AcceptabilityDashboard.track_class`.
FRA_CHOICES = ("none", *(f"class {c}" for c in limits.FRA_CLASSES))
#: At an insulated joint or not (Bane NOR's tolerance applies there only).
JOINT_CHOICES = ("no", "yes: Bane NOR applies")
#: Where the dip is: in both rails, or in one (FRA's crosslevel rows apply as well).
RAIL_CHOICES = {"both rails": "both", "one rail (a crosslevel error too)": "one"}
#: Whose FRA class speed applies (49 CFR 213.9).
TRAFFIC_CHOICES = limits.TRAFFIC
#: Points of the geometry limits' curves (log-spaced over :data:`CHART_WAVELENGTH`).
GEOMETRY_POINTS = 160
_CASE_KINDS = ("rail", "sleeper", "pad", "ballast", "subgrade", "vehicle")


@lru_cache(maxsize=64)
def _case(choices):
    return presets.build_case(**dict(choices))


class AcceptabilityDashboard(ShowsVerdict, Dashboard):
    """The allowable-defect chart and the verdict on the chosen defect, for a track and vehicle of presets.

    Parameters
    ----------
    rail, sleeper, pad, ballast, subgrade, vehicle : str, optional
        The presets (:func:`railnb.presets.build_case`).
    speed_kmh, wavelength, sagitta_mm : float, optional
        The line speed [km/h] and the defect [m, mm] the sliders start at.
    track_class : int or None, optional
        The FRA class the drop-down starts at (None: FRA not checked).
    background : bool, optional
        Compute the slow part of the verdict in worker processes when the sliders rest (in a
        running event loop); False: only on :meth:`compute_verdict`.
    """

    title = "Is this defect acceptable? — the allowable sagitta and every criterion"
    VERDICT_STATUS = {
        "current": "✓ verdict up to date (the model that holds, the allowable speed): computed in {seconds:.2f} s",
        "waiting": "… the beam model's verdict and the allowable speed: waiting for the sliders to rest",
        "computing": "⏳ computing the beam model's verdict and the allowable speed… (the chart follows live)",
        "stale": "the beam model's verdict and the allowable speed are out of date (no event loop schedules them "
                 "here: call compute_verdict())",
    }
    figsize = (9.8, 5.2)
    export_name = "acceptability"

    def __init__(self, rail="60E1", sleeper="concrete mono-block", pad="medium", ballast="good", subgrade="good",
                 vehicle="high-speed trainset", speed_kmh=300.0, wavelength=10.0, sagitta_mm=10.0, track_class=9,
                 *, background=True):
        names = presets.preset_names()
        self.controls = {
            "speed": slider("line speed V [km/h]", speed_kmh, *SPEED_RANGE_KMH, 1.0, ".0f"),
            "wavelength": slider("defect wavelength λ [m]", wavelength, *CHART_WAVELENGTH, 0.05, ".2f"),
            "sagitta": slider("defect sagitta α [mm]", sagitta_mm, 0.1, 50.0, 0.1, ".1f"),
            "cant_deficiency": slider("cant deficiency I [mm]", 0.0, 0.0, 150.0, 1.0, ".0f"),
            "damping_ratio": slider("damping ratio ζ [-]", 0.0, 0.0, 0.3, 0.01, ".2f",
                                    tooltip="the paper's model's; the beam model's track has its own damping"),
            "vehicle": choice("vehicle", names["vehicle"], vehicle),
            "rail": choice("rail", names["rail"], rail),
            "sleeper": choice("sleepers", names["sleeper"], sleeper),
            "pad": choice("rail pads", names["pad"], pad),
            "ballast": choice("ballast", names["ballast"], ballast),
            "subgrade": choice("subgrade", names["subgrade"], subgrade),
            "track_class": choice("FRA track class", FRA_CHOICES, f"class {track_class}" if track_class else "none"),
            "traffic": choice("traffic (FRA class speed)", TRAFFIC_CHOICES, TRAFFIC_CHOICES[0]),
            "rails": choice("dip in", list(RAIL_CHOICES), next(iter(RAIL_CHOICES))),
            "insulated_joint": choice("dip at an insulated joint", JOINT_CHOICES, JOINT_CHOICES[0]),
        }
        self.verdicts = widgets.HTML()
        self.verdicts.add_class("railnb-verdicts-live")  # the live table (a notebook may show others)
        self.status_line = widgets.HTML()
        self.status_line.add_class("railnb-verdict-status")
        self.note_button = widgets.Button(description="calculation note (HTML)", layout={"width": "auto"},
                                          tooltip="one printable page: inputs, equations, limits, results")
        self.note_link = Download()  # hands the page to the browser; a link to it stays
        self.note_button.on_click(self._on_note)
        self.geometry_wavelength = np.geomspace(*CHART_WAVELENGTH, GEOMETRY_POINTS)
        #: The slow part of the verdict (the beam model's, the allowable speed), for its settings.
        self.verdict = None
        self.background = Background(verdict, self._accept_verdict, self._show_status, background=background)
        super().__init__()
        self.fig.canvas.mpl_connect("button_press_event", self.on_click)

    # -- figure -------------------------------------------------------------------------
    def build(self):
        ax = self.ax = self.fig.add_subplot()
        ax.set_xscale("log")
        ax.set_yscale("log")
        colours = _speed_colours(len(CHART_SPEEDS_KMH))
        # The shaded wavelengths where the paper's model does not hold at the line speed
        self.beam_region = Rectangle((CHART_WAVELENGTH[0], 0.0), 0.0, 1.0, transform=ax.get_xaxis_transform(),
                                     facecolor="#f3e3c3", edgecolor="none", zorder=0.5,
                                     label=f"n < {assessment.PAPER_MODEL_FROM_N:g}: the paper's model does not hold;\n"
                                           "the verdict is the beam model's")
        ax.add_patch(self.beam_region)
        # The thin lines rest on EN 14363 too: its status once, on the first (the legend stays narrow).
        self.speed_lines = [ax.plot([], [], lw=1.1, color=c, label=f"allowable, V = {v:.0f} km/h"
                                    + (" (EN 14363, unsourced)" if j == 0 else ""))[0]
                            for j, (v, c) in enumerate(zip(CHART_SPEEDS_KMH, colours))]
        (self.line_speed,) = ax.plot([], [], color="k", lw=2.6, label="allowable at the line speed: EN 14363 contact\n"
                                     "force (unfiltered, outer wheel), lift-off (paper's model;\n"
                                     f"{limits.status_label('unsourced')})")
        (self.lift_line,) = ax.plot([], [], ":", color="k", lw=1.4,
                                    label="inner wheel lifts off, line speed (model)")
        (self.en_line,) = ax.plot([], [], "--", color="C3", lw=1.8,
                                  label="EN 13848-5 D1 IAL, line speed, strictest reading\nof the filter "
                                        f"({limits.status_label('unsourced')})")
        (self.fra_line,) = ax.plot([], [], "-.", color="C0", lw=1.8, label="FRA class chosen, 49 CFR 213 (verified)")
        (self.bane_line,) = ax.plot([], [], ls=(0, (1, 1.5)), color="C4", lw=2.0,
                                    label="Bane NOR joint dip, 1 m base, at insulated joints (verified)")
        (self.allowed_marker,) = ax.plot([], [], "x", ms=10, mew=2.4, color="k",
                                         label="the verdict's allowable sagitta here")
        (self.marker,) = ax.plot([], [], "o", ms=11, mfc="none", mec="C2", mew=2.6, label="the chosen defect")
        ax.set_xlim(*CHART_WAVELENGTH)
        ax.set_ylim(*CHART_SAGITTA_MM)
        ax.set_xlabel("wavelength λ [m]")
        ax.set_ylabel("sagitta α [mm]")
        ax.grid(True, which="major", color="0.88", lw=0.8)
        ax.grid(True, which="minor", color="0.95", lw=0.5)
        # A figure legend, beside the axes, kept as pixels over the blits like the axes legends
        self.legend = self.fig.legend(handles=[self.beam_region, *ax.get_lines()], loc="upper right",
                                      bbox_to_anchor=(0.99, 0.96), fontsize="x-small", borderaxespad=0.0)

    def layout(self):
        # Margins in pixels, for the labels' and the legend's fixed font size (fractions of the
        # figure cut them when it is fitted narrower than designed): the legend in a column of
        # its own measured width at the right, the axes up to it.
        w, h = self.fig.get_size_inches() * self.fig.dpi
        legend_w = self.legend.get_window_extent(self.fig.canvas.get_renderer()).width
        edge = 10.0  # [px] from the figure's right edge and between the legend and the axes
        self.legend.set_bbox_to_anchor((1 - edge / w, 1 - 21 / h))
        self.fig.subplots_adjust(left=84 / w, right=max(0.3, 1 - (legend_w + 3 * edge) / w),
                                 bottom=62 / h, top=1 - 21 / h)

    def animated_artists(self):
        return [self.beam_region, *self.speed_lines, self.line_speed, self.lift_line, self.en_line, self.fra_line,
                self.bane_line, self.allowed_marker, self.marker]

    # -- state ----------------------------------------------------------------------------
    def case(self):
        """The :class:`railnb.presets.Case` of the drop-downs."""
        return _case(self._choices())

    def _choices(self):
        v = self.values()
        return tuple((kind, v[kind]) for kind in _CASE_KINDS)

    def track_class(self):
        """The FRA class of the drop-down, 1–9, or None."""
        choice = self.values()["track_class"]
        return None if choice == FRA_CHOICES[0] else int(choice.split()[1])

    def insulated_joint(self):
        """True if the drop-down says the dip is at an insulated joint."""
        return self.values()["insulated_joint"] == JOINT_CHOICES[1]

    def rails(self):
        """"both" or "one": where the drop-down says the dip is."""
        return RAIL_CHOICES[self.values()["rails"]]

    def curve(self):
        """The curve of the cant deficiency slider, with the illustrative h_CG and e; None on straight track."""
        cant = units.mm_to_m(self.values()["cant_deficiency"])
        return None if cant == 0.0 else {**design.ILLUSTRATIVE_CURVE, "cant_deficiency": cant}

    def semi_static_load(self, case):
        curve = self.curve()
        return 0.0 if curve is None else float(loads.semi_static_load(case.Q, **curve))

    def curves(self, case=None):
        """The allowable-sagitta curves: :data:`CHART_SPEEDS_KMH` and the line speed, last (the
        paper's model, the unfiltered peak: cheap enough to follow a slider; the verdict at the
        chosen point takes the stricter reading and the model that holds)."""
        case = case or self.case()
        v = self.values()
        speeds = units.kmh_to_ms(np.array([*CHART_SPEEDS_KMH, v["speed"]]))
        return assessment.allowable_sagitta_curves(
            speeds, case.Q, case.h_track, case.m_nsm, case.m_track, limits.wheel_force_limit(speeds, case.Q),
            self.semi_static_load(case), v["damping_ratio"], "contact", CHART_WAVELENGTH,
            tuple(units.kmh_to_ms(np.array(SPEED_RANGE_KMH))), reading="unfiltered")

    def geometry(self):
        """The geometry limits on the sagitta axis at :attr:`geometry_wavelength`, {"en13848_d1", "fra",
        "bane_nor": LimitValue, or None where not chosen}."""
        v = self.values()
        V = units.kmh_to_ms(v["speed"])
        lam = self.geometry_wavelength
        fra = self.track_class()
        curve = self.curve()
        return {
            "en13848_d1": limits.en13848_allowable_sagitta(lam, V),
            "fra": limits.fra_allowable_sagitta(lam, fra, rails=self.rails(), curved=curve is not None,
                                                cant_deficiency=0.0 if curve is None else curve["cant_deficiency"])
            if fra else None,
            "bane_nor": limits.bane_nor_allowable_sagitta(lam, V) if self.insulated_joint() else None,
        }

    def _options(self):
        """The keywords of :func:`railnb.assessment.assess` the controls set, as (name, value) pairs."""
        v = self.values()
        curve = self.curve()
        return (("track_class", self.track_class()), ("traffic", v["traffic"]), ("rails", self.rails()),
                ("insulated_joint", self.insulated_joint()),
                ("curve", None if curve is None else tuple(sorted(curve.items()))),
                ("damping_ratio", float(v["damping_ratio"])))

    def _job(self):
        """(key, args) of the verdict the settings ask for (:func:`._verdicts.verdict`)."""
        v = self.values()
        args = (self._choices(), float(v["wavelength"]), float(units.mm_to_m(v["sagitta"])),
                float(units.kmh_to_ms(v["speed"])), self._options())
        return args, args

    def frequency_ratio(self, case=None):
        """n = λ/(V T_n) of the chosen defect. [-]"""
        case = case or self.case()
        v = self.values()
        return v["wavelength"] / (units.kmh_to_ms(v["speed"]) * case.natural_period)

    def assess(self, case=None, model="auto"):
        """The verdict on the chosen defect by ``model``: :func:`railnb.assessment.assess` (``"auto"``
        runs the beam model where the paper's does not hold: seconds)."""
        case = case or self.case()
        v = self.values()
        options = dict(self._options())
        if options["curve"] is not None:
            options["curve"] = dict(options["curve"])
        return assessment.assess(v["wavelength"], units.mm_to_m(v["sagitta"]), units.kmh_to_ms(v["speed"]), case,
                                 model=model, **options)

    def verdict_is_current(self) -> bool:
        """Whether :attr:`verdict` (the slow part: beam model, allowable speed) is for the present settings."""
        return self.verdict is not None and self.background.key == self._job()[0]

    def compute_verdict(self, workers=False):
        """Compute the slow part of the verdict at the present settings now (in this process, or
        waiting for the worker processes) and show it; return :attr:`verdict`."""
        key, args = self._job()
        self.background.compute_now(key, args, workers=workers)
        return self.verdict

    def update(self):
        v = self.values()
        case = self.case()
        # The chart depends on everything but the defect: a move of λ or α only moves the rings.
        chart = tuple(value for name, value in v.items() if name not in ("wavelength", "sagitta"))
        if chart != getattr(self, "_chart", None):
            self._chart = chart
            self._draw_chart(case)

        n = self.frequency_ratio(case)
        holds = n >= assessment.PAPER_MODEL_FROM_N
        current = self.verdict_is_current()
        if current and isinstance(self.verdict, Verdict):
            a = self.verdict.assessment
        else:  # live: the paper's model, exact where it holds, provisional where it does not
            a = self.assess(case, model="auto" if holds else "paper")
        self.assessment = a
        self.provisional = not holds and not current
        colour = "C2" if a.acceptable else "C3"
        self.marker.set_data([v["wavelength"]], [v["sagitta"]])
        self.marker.set_markeredgecolor(colour)
        self.marker.set_alpha(0.45 if self.provisional else 1.0)
        self.allowed_marker.set_data([v["wavelength"]], [units.m_to_mm(a.allowable.sagitta)])
        self.allowed_marker.set_alpha(0.35 if self.provisional else 1.0)
        self.verdicts.value = self._verdict_html(a, n)
        allowed = a.allowable
        if a.criterion(assessment.LIFT_OFF).passes:
            self.warn("")
        else:
            wheel = "inner wheel" if self.curve() is not None else "wheel"
            self.warn(f"The {wheel} lifts off the rail from a sagitta of {units.m_to_mm(allowed.lift_off):.3g} mm on "
                      f"(this dip: {v['sagitta']:.3g} mm)" + (": the linear model cannot follow it in the air; the "
                      "contact force shown beyond that is no prediction." if a.model == "paper" else
                      ": in the beam model it flies and lands again (the landing is in the force)."))
        speed = (self.verdict.speed if current and isinstance(self.verdict, Verdict) else None)
        governing = a.governing
        self.show_readout([
            ("track", ", ".join(f"{name}" for _, name in case.choices[:-1])),
            ("vehicle: Q, m_NSM", f"{units.n_to_kn(case.Q):.4g} kN, {units.kg_to_tonne(case.m_nsm):.3g} t"),
            ("h_TRACK, m_TRACK", f"{units.n_per_m_to_kn_per_mm(case.h_track):.4g} kN/mm, "
                                 f"{units.kg_to_tonne(case.m_track):.3g} t"),
            ("T_n; n = λ/(V T_n)", f"{a.value('natural period') * 1e3:.4g} ms; {n:.4g}"),
            ("model of the forces", ("paper's (n ≥ " if holds else "beam (n &lt; ")
             + f"{assessment.PAPER_MODEL_FROM_N:g})" + ("" if holds or current else ": computing…")),
            ("semi-static load Q_I", fmt(units.n_to_kn(a.value("semi-static load")), "kN")),
            ("allowable sagitta here", fmt(units.m_to_mm(allowed.sagitta), "mm")
             + f" ({allowed.governed_by}; {limits.status_label(a.criterion(assessment.ALLOWABLE).status)})"),
            ("inner wheel lifts off from" if self.curve() is not None else "wheel lifts off from",
             fmt(units.m_to_mm(allowed.lift_off), "mm")),
            ("least headroom", f"{html.escape(governing.name.split(':')[0])}: "
                               f"{fmt(units.m_to_mm(governing.allowable_sagitta), 'mm')}"),
            ("allowable speed", "when the sliders rest…" if speed is None else
             f"{fmt(units.ms_to_kmh(speed.speed), 'km/h')} ({html.escape(speed.governed_by.split(':')[0])})"),
        ])
        self._enable_controls()
        key, args = self._job()
        self.background.moved(key, args)

    def _enable_controls(self):
        """A control that does nothing at the present settings is disabled, and says why."""
        cls = self.track_class()
        traffic, rails = self.controls["traffic"], self.controls["rails"]
        traffic.disabled = cls is None or cls >= 6
        traffic.tooltip = ("no FRA class chosen: no class speed" if cls is None else
                           "FRA classes 6–9 have one speed for all trains (49 CFR 213.307)" if cls >= 6 else
                           "whose class speed applies (49 CFR 213.9: freight or passenger)")
        rails.disabled = cls is None
        rails.tooltip = ("no FRA class chosen: only FRA limits a dip in one rail as crosslevel" if cls is None else
                         "a dip in one rail is also a crosslevel error of its full depth (49 CFR 213)")

    def _draw_chart(self, case):
        k = self.curves(case)
        for line, row in zip([*self.speed_lines, self.line_speed], range(k.sagitta.shape[0])):
            ok = np.isfinite(k.sagitta[row])
            line.set_data(k.wavelength[row, ok], units.m_to_mm(k.sagitta[row, ok]))
        ok = np.isfinite(k.lift_off[-1])
        self.lift_line.set_data(k.wavelength[-1, ok], units.m_to_mm(k.lift_off[-1, ok]))
        lam = self.geometry_wavelength
        for line, limit in zip((self.en_line, self.fra_line, self.bane_line), self.geometry().values()):
            if limit is None:
                line.set_data([], [])
            else:
                line.set_data(lam, units.m_to_mm(np.asarray(limit.value)))
        V = units.kmh_to_ms(self.values()["speed"])
        border = assessment.PAPER_MODEL_FROM_N * V * case.natural_period  # λ where n = PAPER_MODEL_FROM_N
        self.beam_region.set_width(max(0.0, min(border, CHART_WAVELENGTH[1]) - CHART_WAVELENGTH[0]))

    def _verdict_html(self, a, n):
        if self.provisional:
            head = ("<b style='color:#8a6d00'>provisional: the paper's model, which does not hold here "
                    f"(n = {n:.3g} &lt; {assessment.PAPER_MODEL_FROM_N:g}); the beam model's verdict follows when the "
                    "sliders rest</b><br>")
        else:
            head = ""
        head += ("<b style='color:#0a6b0a'>acceptable: every criterion passes, each at its own level</b>"
                 if a.acceptable else
                 "<b style='color:#b00000'>not acceptable: fails " + html.escape("; ".join(a.failing)) + "</b>")
        notes = "".join(f"<li>{html.escape(note)}</li>" for note in a.notes)
        style = "font-size:90%" + (";opacity:0.55" if self.provisional else "")
        return (f"<div style='{style}'>{head}{report.verdict_table_html(a, compact=True)}"
                f"<ul style='margin:0.3em 0;color:#444'>{notes}</ul></div>")

    # -- interaction ----------------------------------------------------------------------
    def on_click(self, event):
        """A click on the chart (left button, no zoom or pan active) sets the defect's λ and α."""
        mode = getattr(getattr(event.canvas, "toolbar", None), "mode", "")
        if event.inaxes is not self.ax or event.xdata is None or event.ydata is None or mode or event.button != 1:
            return
        for name, value in (("wavelength", event.xdata), ("sagitta", event.ydata)):
            control = self.controls[name]
            steps = round((min(max(value, control.min), control.max) - control.min) / control.step)
            self.set(**{name: min(control.min + steps * control.step, control.max)})

    def calculation_note(self, path=None):
        """The calculation note of the chosen defect, with the chart: :func:`railnb.report.calculation_note`
        of the full verdict (the model that holds, the allowable speed: computed here if the sliders have
        not rested since they moved)."""
        full = self.assess()
        return report.calculation_note(full, path, figure=self.fig)

    def _on_note(self, _button):
        with self.lock:  # the note draws the figure into it
            page = self.calculation_note().encode("utf-8")
        self.note_link.send_file("calculation_note.html", page, "text/html")

    @cached_property
    def widget(self):
        body = super().widget
        return widgets.VBox([self.status_line, body, self.verdicts, widgets.HBox([self.note_button, self.note_link])])

    def export_table(self):
        k = self.curves()
        table = {}
        for row, speed in enumerate(units.ms_to_kmh(k.speed)):
            ok = np.isfinite(k.sagitta[row])
            tag = "line_speed" if row == len(CHART_SPEEDS_KMH) else f"{speed:.0f}kmh"
            table[f"wavelength_{tag}"] = ("m", k.wavelength[row, ok])
            table[f"allowable_sagitta_{tag}"] = ("m", k.sagitta[row, ok])
            table[f"force_limited_sagitta_{tag}"] = ("m", k.force_limited[row, ok])
            table[f"lift_off_sagitta_{tag}"] = ("m", k.lift_off[row, ok])
        table["geometry_wavelength"] = ("m", self.geometry_wavelength)
        for name, limit in self.geometry().items():
            if limit is not None:
                table[f"{name}_allowable_sagitta"] = ("m", np.asarray(limit.value, dtype=float))
        return table


def _speed_colours(count):
    """``count`` colours from the viridis map, slow speeds light, fast dark."""
    return matplotlib.colormaps["viridis"](np.linspace(0.85, 0.1, count))
