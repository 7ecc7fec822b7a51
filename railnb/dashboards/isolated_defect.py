"""Section 4 live: Figure 1, the normalised response on the defect, Eq. (10)."""

from __future__ import annotations

import matplotlib
import numpy as np

from .. import defect, units
from ..presets import CASE_STUDY
from ._base import Dashboard
from ._controls import defect_sliders, fmt, layer_sliders, mass_sliders, track_state

__all__ = ["IsolatedDefectDashboard", "FIGURE_1_N"]

#: The frequency ratios n = T₁/T_n drawn as Figure 1's family (Table 1's columns).
FIGURE_1_N = tuple(row[0] for row in defect.TABLE_1)
_MU = np.linspace(0.0, 1.0, 401)


class IsolatedDefectDashboard(Dashboard):
    """Figure 1: y(μ, n) for Table 1's n (thin), and the live n from the sliders (bold).

    The live n = T₁/T_n follows speed and wavelength (T₁ = λ/V) and the track: the
    layers give ρ_total (Eq. 3), hence h_TRACK and m_TRACK (Eq. 8) with the rail and
    spacing of the case study; with m_NSM they give T_n. The sagitta scales y back to
    millimetres in the read-out (z = α·m_NSM/M·y).
    """

    title = "Section 4 — the isolated defect (Figure 1)"
    figsize = (7.2, 4.4)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            **defect_sliders(),
            **layer_sliders(case),
            **mass_sliders(case),
        }
        super().__init__()

    def build(self):
        self.ax = self.fig.subplots()
        cmap = matplotlib.colormaps["viridis"]
        for i, n in enumerate(FIGURE_1_N):
            self.ax.plot(_MU, defect.response(_MU, n), color=cmap(i / len(FIGURE_1_N)), lw=1,
                         alpha=0.75, label=f"n = {n:g}")
        (self.live,) = self.ax.plot(_MU, 0 * _MU, color="C3", lw=2.6, label="live n")
        (self.peak,) = self.ax.plot([0.0], [0.0], "v", color="C3", ms=9)
        self.ax.axhline(0.0, color="0.6", lw=0.8)
        self.ax.set_xlabel("μ = x/λ (position on the defect)")
        self.ax.set_ylabel("y = (M/m_NSM)·z/α   (Eq. 10)")
        self.ax.set_xlim(0.0, 1.0)
        self.ax.set_ylim(-1.6, 1.6)
        self.ax.legend(loc="lower left", fontsize="x-small", ncol=3)

    def animated_artists(self):
        return [self.live, self.peak]

    def state(self):
        v = self.values()
        ts = track_state(v, self.case)
        V = units.kmh_to_ms(v["speed"])
        T1 = v["wavelength"] / V
        n = T1 / ts.natural_period
        alpha = units.mm_to_m(v["sagitta"])
        if n > defect.N_MAX:
            return {"track": ts, "T1": T1, "n": n, "alpha": alpha, "y": None}
        peak, mu = defect.peak_response(n)
        return {
            "track": ts, "T1": T1, "n": n, "alpha": alpha,
            "y": defect.response(_MU, n), "peak": peak, "mu_peak": mu,
        }

    def export_table(self):
        """Figure 1's curves: y(μ) for Table 1's n and the live n (CSV export)."""
        table = {"mu": ("-", _MU)}
        for n in FIGURE_1_N:
            table[f"y_n={n:g}"] = ("-", defect.response(_MU, n))
        table["y_live"] = ("-", self.live.get_ydata())
        return table

    def update(self):
        s = self.state()
        ts = s["track"]
        scale = units.m_to_mm(s["alpha"]) * ts.mass_ratio  # mm of z per unit y
        if s["y"] is None:
            self.live.set_ydata(np.full_like(_MU, np.nan))
            self.warn(f"n = {s['n']:.0f} is beyond {defect.N_MAX:g}: the wheel follows the slow "
                      "defect quasi-statically (y ≈ 0). Raise the speed or shorten the wavelength.")
            rows = [("n = T₁/T_n", fmt(s["n"]))]
        else:
            self.warn("")
            self.live.set_ydata(s["y"])
            self.peak.set_data([s["mu_peak"]], [s["peak"]])
            rows = [
                ("n = T₁/T_n", fmt(s["n"])),
                ("max y (Table 1)", fmt(s["peak"]) + f" at μ = {s['mu_peak']:.3f}"),
                ("z_max = α·(m/M)·max y", fmt(scale * s["peak"], "mm")),
                ("y(μ = 1)  |  z(μ = 1)", f"{s['y'][-1]:.4g}  |  {scale * s['y'][-1]:.4g}\u2009mm"),
            ]
        self.show_readout(
            rows
            + [
                ("T₁ = λ/V", fmt(s["T1"] * 1e3, "ms")),
                ("T_n", fmt(ts.natural_period * 1e3, "ms")),
                ("ρ_total (Eq. 3)", fmt(units.n_per_m_to_kn_per_mm(ts.rho), "kN/mm")),
                ("h_TRACK (Eq. 8)", fmt(units.n_per_m_to_kn_per_mm(ts.h), "kN/mm")),
                ("m_TRACK (Eq. 8)", fmt(units.kg_to_tonne(ts.m_track), "t")),
                ("m_NSM/(m_NSM + m_TRACK)", fmt(ts.mass_ratio)),
            ]
        )
