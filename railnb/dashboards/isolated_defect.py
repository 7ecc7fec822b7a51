"""Section 4 live: Figure 1, the normalised track deflection on the defect, Eq. (10)."""

from __future__ import annotations

import ipywidgets as widgets
import matplotlib
import numpy as np

from .. import defect, design, dynamics, units
from ..presets import CASE_STUDY
from ._base import Dashboard
from ._controls import defect_sliders, fmt, layer_sliders, mass_sliders, track_state

__all__ = ["IsolatedDefectDashboard", "FIGURE_1_N", "TRACK_ONLY", "WITH_WHEEL"]

#: The frequency ratios n = T₁/T_n drawn as Figure 1's family (Table 1's columns).
FIGURE_1_N = tuple(row[0] for row in defect.TABLE_1)
#: The choices of the ``curves`` control: Figure 1's y alone, or with the wheel's displacement.
TRACK_ONLY = "track y"
WITH_WHEEL = "y + wheel z + η"
_MU = np.linspace(0.0, 1.0, 401)


class IsolatedDefectDashboard(Dashboard):
    """Figure 1: y(μ, n) for Table 1's n (thin), and the live n from the sliders (bold).

    y = (M/m_NSM)·z/α is the normalised **track deflection** z under the wheel (positive:
    the track pressed further down). The live n = T₁/T_n follows speed and wavelength
    (T₁ = λ/V) and the track: the layers give ρ_total (Eq. 3), hence h_TRACK and m_TRACK
    (Eq. 8) with the rail and spacing of the case study; with m_NSM they give T_n — the
    same track as notebooks 01 and 02. The ``curves`` control adds the **wheel
    displacement** z + η (η the dip under the wheel) in the same units,
    (M/m_NSM)·(z + η)/α, dashed. The read-out turns y into millimetres of track deflection
    for the sagitta set (z = α·(m_NSM/M)·y) and gives the wheel's displacement in mm too,
    the forcing and natural frequencies, and the defect resonance speed of the wavelength
    (:func:`railnb.design.resonance_speed`, not the track critical speed). The wheel load Q
    is not a control: nothing shown depends on it.
    """

    title = "Section 4 — the isolated defect (Figure 1)"
    figsize = (7.2, 4.4)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            **defect_sliders(),
            **layer_sliders(case),
            **mass_sliders(case),
            "curves": widgets.ToggleButtons(
                options=[TRACK_ONLY, WITH_WHEEL], value=TRACK_ONLY, description="curves",
                style={"description_width": "initial", "button_width": "auto"},
            ),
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
        (self.wheel,) = self.ax.plot([], [], "--", color="C3", lw=1.6)
        self.wheel_label = self.ax.text(0.5, 0.0, "wheel (M/m_NSM)·(z + η)/α", color="C3",
                                        fontsize="small", ha="center", va="bottom")
        self.ax.axhline(0.0, color="0.6", lw=0.8)
        self.ax.set_xlabel("μ = x/λ (position on the defect)")
        self.ax.set_ylabel("y = (M/m_NSM)·z/α (Eq. 10)\nz the track deflection")
        self.ax.set_xlim(0.0, 1.0)
        self.ax.set_ylim(-1.6, 1.6)
        self.ax.legend(loc="lower left", fontsize="x-small", ncol=3)

    def animated_artists(self):
        return [self.live, self.peak, self.wheel, self.wheel_label]

    def state(self):
        """The live curve and what the read-out shows, in SI and normalised units.

        Keys: ``track`` (:class:`railnb.track.TrackModel`), ``V``, ``T1``, ``n``, ``alpha``;
        on the defect (n ≤ :data:`railnb.defect.N_MAX`) also ``y`` (Eq. 10 at ``_MU``),
        ``peak`` and ``mu_peak`` (Table 1's ŷ and where), ``wheel`` (z + η at ``_MU``, [m]).
        """
        v = self.values()
        ts = track_state(v, self.case)
        V = units.kmh_to_ms(v["speed"])
        T1 = v["wavelength"] / V
        n = T1 / ts.natural_period
        alpha = units.mm_to_m(v["sagitta"])
        s = {"track": ts, "V": V, "wavelength": v["wavelength"], "T1": T1, "n": n, "alpha": alpha}
        if n > defect.N_MAX:
            return {**s, "y": None}
        peak, mu = defect.peak_response(n)
        wheel = dynamics.wheel_displacement(_MU * T1, V, v["wavelength"], alpha, ts.h_track, ts.m_nsm, ts.m_track)
        return {**s, "y": defect.response(_MU, n), "peak": peak, "mu_peak": mu, "wheel": wheel}

    def export_table(self):
        """Figure 1's curves: y(μ) for Table 1's n and the live n, and the wheel (CSV export)."""
        table = {"mu": ("-", _MU)}
        for n in FIGURE_1_N:
            table[f"y_n={n:g}"] = ("-", defect.response(_MU, n))
        table["y_live"] = ("-", self.live.get_ydata())
        s = self.state()
        wheel = s.get("wheel")
        table["wheel_displacement"] = ("mm", units.m_to_mm(wheel) if wheel is not None else np.full_like(_MU, np.nan))
        return table

    def update(self):
        s = self.state()
        ts = s["track"]
        scale = units.m_to_mm(s["alpha"]) * ts.mass_ratio  # mm of z per unit y
        show_wheel = self.controls["curves"].value == WITH_WHEEL
        if s["y"] is None:
            self.live.set_ydata(np.full_like(_MU, np.nan))
            self.wheel.set_data([], [])
            self.wheel_label.set_visible(False)
            self.warn(f"n = {s['n']:.0f} is beyond {defect.N_MAX:g}: the wheel follows the slow "
                      "defect quasi-statically (y ≈ 0). Raise the speed or shorten the wavelength.")
            rows = [("n = T₁/T_n", fmt(s["n"], "", 5))]
        else:
            self.warn("")
            self.live.set_ydata(s["y"])
            self.peak.set_data([s["mu_peak"]], [s["peak"]])
            wheel_mm = units.m_to_mm(s["wheel"])
            k = int(np.argmax(wheel_mm))
            if show_wheel:
                wheel_y = wheel_mm / scale if scale > 0 else np.full_like(_MU, np.nan)
                self.wheel.set_data(_MU, wheel_y)
                self.wheel_label.set_position((_MU[k], wheel_y[k]))
                self.wheel_label.set_visible(True)
                low = min(float(np.min(s["y"])), float(np.min(wheel_y)), -1.6)
                high = max(float(np.max(wheel_y)), 1.6)
                self.fit_limits(self.ax, low, high)
            else:
                self.wheel.set_data([], [])
                self.wheel_label.set_visible(False)
                self.ax.set_ylim(-1.6, 1.6)  # Figure 1's frame
            rows = [
                ("n = T₁/T_n", fmt(s["n"], "", 5)),
                ("max y (Table 1)", fmt(s["peak"]) + f" at μ = {s['mu_peak']:.3f}"),
                ("track z_max = α·(m_NSM/M)·max y", fmt(scale * s["peak"], "mm")),
                ("y(μ = 1)  |  track z(μ = 1)", f"{s['y'][-1]:.4g}  |  {scale * s['y'][-1]:.4g}\u2009mm"),
                ("wheel z + η, largest", fmt(float(wheel_mm[k]), "mm") + f" at μ = {_MU[k]:.3f}"),
            ]
        M = ts.m_nsm + ts.m_track
        v_star = design.resonance_speed(s["wavelength"], ts.h_track, ts.m_nsm, ts.m_track)
        self.show_readout(
            rows
            + [
                ("T₁ = λ/V  |  T_n", f"{fmt(s['T1'] * 1e3, 'ms')}  |  {fmt(ts.natural_period * 1e3, 'ms')}"),
                ("f₁ = V/λ  |  f_n = 1/T_n", f"{fmt(1 / s['T1'], 'Hz', 3)}  |  {fmt(1 / ts.natural_period, 'Hz', 3)}"),
                ("defect resonance speed V*", fmt(units.ms_to_kmh(v_star), "km/h", 4)),
                ("ρ_total (Eq. 3)", fmt(units.n_per_m_to_kn_per_mm(ts.rho), "kN/mm")),
                ("h_TRACK | m_TRACK (Eq. 8)",
                 f"{fmt(units.n_per_m_to_kn_per_mm(ts.h_track), 'kN/mm')} | {fmt(units.kg_to_tonne(ts.m_track), 't')}"),
                ("m_NSM/M", fmt(ts.m_nsm / M)),
            ]
        )
