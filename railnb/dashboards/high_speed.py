"""Section 5 live: the high-speed case — Figure 2 (Eq. 13) and the case-study numbers."""

from __future__ import annotations

import ipywidgets as widgets
import matplotlib
import numpy as np

from .. import defect, units
from ..presets import CASE_STUDY
from ._base import Dashboard
from ._controls import defect_sliders, fmt, stiffness_mass_sliders
from .isolated_defect import FIGURE_1_N

__all__ = ["HighSpeedDashboard", "PAPER", "COMPUTED"]

PAPER = "paper: T_n = 0.0307 s"
COMPUTED = "computed: 2π√(M/h)"
_MU = np.linspace(0.0, 1.0, 401)


class HighSpeedDashboard(Dashboard):
    """Figure 2 — Eq. (13), the wheel's acceleration per mm of sagitta in g — and ΔQ/Q.

    Left: (M/m_NSM)·z''/α in g per mm of sagitta for Table 1's n (thin) and the live
    n (bold). Right: the dynamic load increment ΔQ = h_TRACK·z along the defect, in %
    of the static wheel load, for the sagitta set. The natural period is the paper's
    0.0307 s or the one computed from h_TRACK and the masses (0.0257 s for the case
    study): pick one.
    """

    title = "Section 5 — the high-speed case (Figure 2)"
    figsize = (8.4, 4.2)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            **defect_sliders(),
            "natural_period": widgets.ToggleButtons(
                options=[COMPUTED, PAPER], value=COMPUTED, description="T_n",
                style={"button_width": "150px"},
            ),
            **stiffness_mass_sliders(case),
        }
        super().__init__()

    def build(self):
        self.ax, self.ax_q = self.fig.subplots(1, 2)
        cmap = matplotlib.colormaps["viridis"]
        self.family = [
            self.ax.plot(_MU, 0 * _MU, color=cmap(i / len(FIGURE_1_N)), lw=1, alpha=0.75,
                         label=f"n = {n:g}")[0]
            for i, n in enumerate(FIGURE_1_N)
        ]
        (self.live,) = self.ax.plot(_MU, 0 * _MU, color="C3", lw=2.6, label="live n")
        self.ax.axhline(0.0, color="0.6", lw=0.8)
        self.ax.set_xlabel("μ = x/λ")
        self.ax.set_ylabel("(M/m_NSM)·z''/α  [g per mm]  (Eq. 13)")
        self.ax.set_xlim(0, 1)
        self.ax.legend(fontsize="xx-small", ncol=2, loc="lower left")
        (self.load,) = self.ax_q.plot(_MU, 0 * _MU, color="C3", lw=2)
        self.ax_q.axhline(0.0, color="0.6", lw=0.8)
        self.ax_q.axhline(9.24, color="0.4", lw=0.8, ls="--")
        self.ax_q.text(0.02, 9.24, "paper's 9.24 %", fontsize="x-small", va="bottom", color="0.3")
        self.ax_q.set_xlabel("μ = x/λ")
        self.ax_q.set_ylabel("ΔQ/Q = h_TRACK·z/Q [%]")
        self.ax_q.set_xlim(0, 1)

    def animated_artists(self):
        return [*self.family, self.live, self.load]

    def state(self):
        v = self.values()
        h = units.kn_per_mm_to_n_per_m(v["h"])
        m_nsm, m_track = units.tonne_to_kg(v["m_nsm"]), units.tonne_to_kg(v["m_track"])
        M = m_nsm + m_track
        Tn = self.case.natural_period_paper if v["natural_period"] == PAPER else 2 * np.pi * np.sqrt(M / h)
        V = units.kmh_to_ms(v["speed"])
        T1 = v["wavelength"] / V
        n = T1 / Tn
        alpha = units.mm_to_m(v["sagitta"])
        ratio = m_nsm / M
        s = {"h": h, "M": M, "ratio": ratio, "Tn": Tn, "T1": T1, "n": n, "alpha": alpha, "V": V}
        s["family"] = [
            -(2 * np.pi / (k * Tn)) ** 2 / units.G * 1e-3 * defect.acceleration_factor(_MU, k)
            for k in FIGURE_1_N
        ]
        if n <= defect.N_MAX:
            s["accel"] = -(2 * np.pi / T1) ** 2 / units.G * 1e-3 * defect.acceleration_factor(_MU, n)
            y = defect.response(_MU, n)
            s["load"] = 100 * h * alpha * ratio * y / self.case.Q
            s["peak"], s["mu_peak"] = defect.peak_response(n)
            s["y_end"] = y[-1]
        return s

    def export_table(self):
        """Figure 2's curves and ΔQ/Q along the defect (CSV export)."""
        table = {"mu": ("-", _MU)}
        for n, line in zip(FIGURE_1_N, self.family):
            table[f"accel_n={n:g}"] = ("g/mm", line.get_ydata())
        table["accel_live"] = ("g/mm", self.live.get_ydata())
        table["dQ_over_Q"] = ("%", self.load.get_ydata())
        return table

    def update(self):
        s = self.state()
        for line, data in zip(self.family, s["family"]):
            line.set_ydata(data)
        if "accel" not in s:
            self.live.set_ydata(np.full_like(_MU, np.nan))
            self.load.set_ydata(np.full_like(_MU, np.nan))
            self.warn(f"n = {s['n']:.0f} > {defect.N_MAX:g}: a quasi-static crossing, no dynamic "
                      "increment to speak of. Raise the speed or shorten the wavelength.")
            return
        self.warn("")
        self.live.set_ydata(s["accel"])
        self.load.set_ydata(s["load"])
        top = float(np.max(np.abs(np.concatenate([s["accel"], *s["family"]]))))
        self.fit_limits(self.ax, -top, top)
        q = max(float(np.max(np.abs(s["load"]))), 10.0)  # keep the paper's 9.24 % in view
        self.fit_limits(self.ax_q, -q, q)
        c = self.case
        z_end = units.m_to_mm(s["alpha"] * s["ratio"] * abs(s["y_end"]))
        z_paper = units.m_to_mm(c.z_static_paper)
        z_cons = units.m_to_mm(c.Q / s["h"])
        self.show_readout(
            [
                ("n = T₁/T_n", fmt(s["n"])),
                ("T₁ = λ/V  |  T_n used", f"{1e3 * s['T1']:.4g} ms  |  {1e3 * s['Tn']:.4g} ms"),
                ("|z(μ = 1)| = α·(m/M)·|y(1, n)|", fmt(z_end, "mm")),
                ("  ÷ z_static as printed (0.606 mm)", fmt(100 * z_end / z_paper, "%", 3)),
                ("  ÷ z_static = Q/h_TRACK", fmt(100 * z_end / z_cons, "%", 3) + f" (of {z_cons:.3f} mm)"),
                ("max y (Table 1)", fmt(s["peak"]) + f" at μ = {s['mu_peak']:.3f}"),
                ("max ΔQ/Q on the defect", fmt(100 * s["h"] * s["alpha"] * s["ratio"] * s["peak"] / c.Q, "%", 3)),
                ("max |z''|", fmt(float(np.max(np.abs(s["accel"]))) * units.m_to_mm(s["alpha"]) * s["ratio"], "g")),
            ]
        )
