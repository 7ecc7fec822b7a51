"""Section 2 live: the rail on its layers, the static load, and the load in a curve."""

from __future__ import annotations

import numpy as np

from .. import loads, track, units
from ..design import ILLUSTRATIVE_CURVE
from ..presets import CASE_STUDY
from ._base import Dashboard, slider
from ._controls import fmt, layer_sliders, mass_sliders, track_state, wheel_load_slider

__all__ = ["StaticLoadDashboard"]

_SLEEPERS = np.arange(-12, 13)  # sleepers shown either side of the wheel
_X = np.linspace(-7.0, 7.0, 561)  # m along the rail


class StaticLoadDashboard(Dashboard):
    """Zimmermann beam (Eq. 1–2), layers in series (Eq. 3), h_TRACK, m_TRACK (Eq. 8), Q_I.

    Top: the rail's static deflection line w(x) under the wheel load Q [mm], downward
    positive (drawn down); bottom: the reaction R_k = ρ·w(kℓ) of each sleeper [kN]. The
    read-out shows ρ_total, Ā, R_stat, z_static = w(0), L, h_TRACK, m_TRACK and T_n (with
    the unsprung mass m_NSM: the track that notebooks 02–03 put under the wheel, from the
    same layer and mass sliders), and the semi-static load Q_I of a curve with cant
    deficiency I (defaults: :data:`railnb.design.ILLUSTRATIVE_CURVE`).
    """

    title = "Section 2 — static load on the track"
    figsize = (7.2, 5.2)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        curve = ILLUSTRATIVE_CURVE
        self.controls = {
            **layer_sliders(case),
            "E": slider("rail E [GPa]", case.E * 1e-9, 150.0, 230.0, 1.0, ".0f"),
            "J": slider("rail J [cm⁴]", case.J * 1e8, 1000.0, 5000.0, 5.0, ".0f"),
            "spacing": slider("sleeper spacing ℓ [m]", case.spacing, 0.5, 0.8, 0.01, ".2f"),
            "Q": wheel_load_slider(case),
            **mass_sliders(case),
            "cant_deficiency": slider("cant deficiency I [mm]", units.m_to_mm(curve["cant_deficiency"]),
                                      0.0, 200.0, 1.0, ".0f"),
            "h_cg": slider("centre of gravity h_CG [m]", curve["h_cg"], 0.5, 2.5, 0.05, ".2f"),
            "gauge": slider("contact distance e [m]", curve["gauge"], 0.9, 1.8, 0.005, ".3f"),
        }
        super().__init__()

    def build(self):
        self.ax_y, self.ax_r = self.fig.subplots(2, 1, sharex=True)
        (self.line,) = self.ax_y.plot(_X, np.zeros_like(_X), color="C0", lw=2)
        self.ax_y.axhline(0.0, color="0.6", lw=0.8)
        self.ax_y.set_ylabel("rail deflection w(x) [mm]")
        self.ax_y.invert_yaxis()  # down is down
        self.stems = self.ax_r.vlines(_SLEEPERS * 0.6, 0.0, 0.0, color="C1", lw=4)
        (self.tops,) = self.ax_r.plot(_SLEEPERS * 0.6, 0 * _SLEEPERS, "o", color="C1", ms=4)
        self.ax_r.axhline(0.0, color="0.6", lw=0.8)
        self.ax_r.set_ylabel("sleeper reaction ρ·w(kℓ) [kN]")
        self.ax_r.set_xlabel("distance from the wheel x [m]")
        self.ax_r.set_xlim(_X[0], _X[-1])

    def animated_artists(self):
        return [self.line, self.stems, self.tops]

    def state(self):
        """Everything the dashboard shows, in SI, from the current slider values.

        Keys: ``rho``, ``A`` (Ā), ``L``, ``z_static``, ``h``, ``m_track``, ``m_nsm``, ``Tn``,
        ``Q``, ``Q_I``, ``x``, ``w`` (the deflection line at ``x``), ``x_sleepers`` and
        ``reactions`` (ρ·w at each sleeper). [SI]
        """
        v = self.values()
        E, J, spacing, Q = v["E"] * 1e9, v["J"] * 1e-8, v["spacing"], units.kn_to_n(v["Q"])
        ts = track_state(v, self.case)
        x_sleepers = _SLEEPERS * spacing
        return {
            "rho": ts.rho,
            "A": track.static_reaction_ratio(E, J, ts.rho, spacing),
            "L": track.characteristic_length(E, J, ts.rho, spacing),
            "z_static": track.static_deflection(Q, E, J, ts.rho, spacing),
            "h": ts.h_track,
            "m_track": ts.m_track,
            "m_nsm": ts.m_nsm,
            "Tn": ts.natural_period,
            "Q": Q,
            "Q_I": loads.semi_static_load(Q, units.mm_to_m(v["cant_deficiency"]), v["h_cg"], v["gauge"]),
            "x": _X,
            "w": track.deflection_line(_X, Q, E, J, ts.rho, spacing),
            "x_sleepers": x_sleepers,
            "reactions": ts.rho * track.deflection_line(x_sleepers, Q, E, J, ts.rho, spacing),
        }

    def export_table(self):
        """The deflection line w(x) and the sleeper reactions (CSV export)."""
        s = self.state()
        return {
            "x": ("m", s["x"]),
            "rail_deflection_w": ("mm", units.m_to_mm(s["w"])),
            "x_sleeper": ("m", s["x_sleepers"]),
            "sleeper_reaction": ("kN", units.n_to_kn(s["reactions"])),
        }

    def update(self):
        s = self.state()
        w_mm = units.m_to_mm(s["w"])
        r_kn = units.n_to_kn(s["reactions"])
        self.line.set_ydata(w_mm)
        self.stems.set_segments([[(x, 0.0), (x, r)] for x, r in zip(s["x_sleepers"], r_kn)])
        self.tops.set_data(s["x_sleepers"], r_kn)
        self.fit_limits(self.ax_y, float(w_mm.min()), float(w_mm.max()))  # inverted: down is down
        self.fit_limits(self.ax_r, min(0.0, float(r_kn.min())), float(r_kn.max()))
        share = s["Q_I"] / s["Q"]
        self.warn(
            "Q_I exceeds the static wheel load: the inner wheel would unload completely "
            "(the linear formula no longer holds)." if share >= 1.0 else ""
        )
        self.show_readout(
            [
                ("ρ_total (Eq. 3)", fmt(units.n_per_m_to_kn_per_mm(s["rho"]), "kN/mm")),
                ("Ā = R_stat/Q (Eq. 2)", fmt(100 * s["A"], "%", 3)),
                ("R_stat = Ā·Q", fmt(units.n_to_kn(s["A"] * s["Q"]), "kN")),
                ("z_static = w(0) = Q/h_TRACK", fmt(units.m_to_mm(s["z_static"]), "mm")),
                ("L = (4EJℓ/ρ)^¼", fmt(s["L"], "m")),
                ("h_TRACK (Eq. 8)", fmt(units.n_per_m_to_kn_per_mm(s["h"]), "kN/mm")),
                ("  in t/m (1 t = 10 kN)", fmt(units.n_per_m_to_tf_per_m(s["h"], "paper"), "t/m", 5)),
                ("m_TRACK (Eq. 8)", fmt(units.kg_to_tonne(s["m_track"]), "t")),
                ("T_n = 2π√(M/h_TRACK)", fmt(1e3 * s["Tn"], "ms")),
                ("Q_I = (2 I h_CG/e²)·Q", fmt(units.n_to_kn(s["Q_I"]), f"kN ({100 * share:.1f} % of Q)")),
            ]
        )
