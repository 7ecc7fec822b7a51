"""Section 6 live: the conclusions as trends against speed, for several track stiffnesses."""

from __future__ import annotations

import matplotlib.ticker
import numpy as np

from .. import defect, units
from ..presets import CASE_STUDY
from ._base import Dashboard
from ._controls import defect_sliders, stiffness_mass_sliders

__all__ = ["ConclusionsDashboard", "STIFFNESS_FACTORS"]

#: Track stiffnesses drawn, as multiples of the h_TRACK slider.
STIFFNESS_FACTORS = (0.5, 1.0, 2.0)
_SPEEDS_KMH = np.linspace(20.0, 400.0, 241)


class ConclusionsDashboard(Dashboard):
    """Dynamic increment and acceleration against speed, for h_TRACK × 0.5, 1, 2.

    Left: the largest dynamic load increment on the defect, ΔQ/Q = h_TRACK·z_max/Q [%].
    Right: the largest wheel acceleration on the defect, |z''|_max [g], on log–log axes
    with a V² guide: the load of the conclusion "grows with (ω₁)²". The speed slider
    moves the marker and the read-out.
    """

    title = "Section 6 — the conclusions, live"
    figsize = (8.4, 4.0)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            **defect_sliders(),
            **stiffness_mass_sliders(case),
        }
        super().__init__()

    def build(self):
        self.ax, self.ax_a = self.fig.subplots(1, 2)
        styles = {0.5: ("C0", "softer ×0.5"), 1.0: ("k", "h_TRACK"), 2.0: ("C3", "stiffer ×2")}
        self.lines, self.acc_lines, self.markers = [], [], []
        for k in STIFFNESS_FACTORS:
            color, label = styles[k]
            self.lines.append(self.ax.plot(_SPEEDS_KMH, 0 * _SPEEDS_KMH, color=color, label=label)[0])
            self.acc_lines.append(self.ax_a.plot(_SPEEDS_KMH, 1 + 0 * _SPEEDS_KMH, color=color)[0])
            self.markers.append(self.ax.plot([0], [0], "o", color=color, ms=6)[0])
        (self.guide,) = self.ax_a.plot(_SPEEDS_KMH, 1 + 0 * _SPEEDS_KMH, ":", color="0.5", label="∝ V²")
        self.vline = self.ax.axvline(0.0, color="0.5", lw=0.8)
        self.vline_a = self.ax_a.axvline(0.0, color="0.5", lw=0.8)
        self.ax.set_xlabel("speed V [km/h]")
        self.ax.set_ylabel("max ΔQ/Q on the defect [%]")
        self.ax.set_xlim(_SPEEDS_KMH[0], _SPEEDS_KMH[-1])
        self.ax.legend(fontsize="small", loc="upper left")
        self.ax_a.set_xscale("log")
        self.ax_a.set_yscale("log")
        self.ax_a.set_xticks([20, 50, 100, 200, 400])
        self.ax_a.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        self.ax_a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        # Plain decade labels (0.01, 0.1, 1 g): the default 10ˣ labels are mathtext, which
        # costs a third of the axes' redraw when a slider rescales it.
        self.ax_a.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        self.ax_a.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        # Minor ticks at 2 and 5 of each decade, none between the labelled speeds: each tick
        # on a log axis is transformed and drawn on every redraw (a quarter of this axes').
        self.ax_a.yaxis.set_minor_locator(matplotlib.ticker.LogLocator(subs=(2.0, 5.0)))
        self.ax_a.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        self.ax_a.set_xlabel("speed V [km/h]")
        self.ax_a.set_ylabel("max |z''| on the defect [g]")
        self.ax_a.legend(fontsize="small", loc="upper left")

    def animated_artists(self):
        return [*self.lines, *self.acc_lines, *self.markers, self.guide, self.vline, self.vline_a]

    def curves(self):
        """ΔQ/Q [%] and |z''|max [g] against speed for each stiffness factor, and n.

        Cached on everything but the speed, which only moves the marker.
        """
        v = self.values()
        key = tuple(v[k] for k in sorted(v) if k != "speed")
        if getattr(self, "_curves_key", None) != key:
            self._curves_key, self._curves = key, self._compute_curves(v)
        return self._curves

    def _compute_curves(self, v):
        lam, alpha = v["wavelength"], units.mm_to_m(v["sagitta"])
        m_nsm, m_track = units.tonne_to_kg(v["m_nsm"]), units.tonne_to_kg(v["m_track"])
        M = m_nsm + m_track
        V = units.kmh_to_ms(_SPEEDS_KMH)
        w1 = 2 * np.pi * V / lam
        hs = [k * units.kn_per_mm_to_n_per_m(v["h"]) for k in STIFFNESS_FACTORS]
        # One call for the three stiffnesses: the peaks depend on n alone.
        n = np.minimum(lam / V / (2 * np.pi * np.sqrt(M / np.array(hs)[:, None])), defect.N_MAX)
        peak, _ = defect.peak_response(n)
        fmax, _ = defect.peak_acceleration_factor(n)
        return [{
            "h": h,
            "n": n[i],
            "load": 100 * h * alpha * m_nsm / M * peak[i] / self.case.Q,
            "accel": alpha * m_nsm / M * w1**2 * fmax[i] / units.G,
        } for i, h in enumerate(hs)]

    def export_table(self):
        """ΔQ/Q and |z''|max against speed for each stiffness (CSV export)."""
        table = {"speed": ("km/h", _SPEEDS_KMH)}
        for k, c in zip(STIFFNESS_FACTORS, self.curves()):
            table[f"dQ_over_Q_h_x{k:g}"] = ("%", c["load"])
            table[f"accel_max_h_x{k:g}"] = ("g", c["accel"])
        return table

    def update(self):
        v = self.values()
        curves = self.curves()
        i = int(np.argmin(np.abs(_SPEEDS_KMH - v["speed"])))
        rows = []
        for line, acc, marker, c, k in zip(self.lines, self.acc_lines, self.markers, curves, STIFFNESS_FACTORS):
            line.set_ydata(c["load"])
            acc.set_ydata(c["accel"])
            marker.set_data([_SPEEDS_KMH[i]], [c["load"][i]])
            rows.append((f"h × {k:g}: n, ΔQ/Q, |z''|", f"{c['n'][i]:.3g}, {c['load'][i]:.3g} %, {c['accel'][i]:.3g} g"))
        ref = curves[STIFFNESS_FACTORS.index(1.0)]["accel"]
        self.guide.set_ydata(ref[-1] * (_SPEEDS_KMH / _SPEEDS_KMH[-1]) ** 2)
        self.vline.set_xdata([_SPEEDS_KMH[i]] * 2)
        self.vline_a.set_xdata([_SPEEDS_KMH[i]] * 2)
        top = max(float(np.max(c["load"])) for c in curves)
        self.fit_limits(self.ax, 0.0, top if top > 0 else 1.0)
        acc = np.concatenate([c["accel"] for c in curves])
        self.fit_limits(self.ax_a, float(acc[acc > 0].min()), float(acc.max()), log=True)
        self.show_readout([("at V", f"{_SPEEDS_KMH[i]:.0f} km/h")] + rows)
