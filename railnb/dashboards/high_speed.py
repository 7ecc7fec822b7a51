"""Section 5 live: the high-speed case — Figure 2 (Eq. 13), both forces, the case-study numbers.

One track, one vehicle: the layer sliders give ρ_total (Eq. 3), hence h_TRACK and m_TRACK
(Eq. 8, the case study's rail and sleeper spacing, the m₀ slider); with m_NSM they give the
natural period T_n = 2π√(M/h_TRACK), M = m_NSM + m_TRACK.

The paper's T_n
---------------
The paper states "T_n = 0.0307 s as calculated above"; nothing above computes it, and the
case study's h_TRACK with m_NSM + m_TRACK = 1.426 t gives 0.0257 s. Chosen here, the paper's
T_n is read as :attr:`railnb.presets.CaseStudy.paper_extra_mass` (≈ 613 kg) of extra
participating mass, kept as the sliders move (:func:`moving_masses`): T_n =
2π√((M + 613 kg)/h_TRACK) is 0.0307 s at the case study and still follows the layers and
the masses, and the mass ratio m_NSM/(M + 613 kg) takes the extra mass in, so every force
and deflection is that of one consistent track. (A T_n fixed at 0.0307 s whatever the track
would make the force into the track grow in proportion to h_TRACK at fixed V and λ.)
"""

from __future__ import annotations

import ipywidgets as widgets
import matplotlib
import numpy as np

from .. import defect, design, dynamics, shock_spectrum, units
from ..presets import CASE_STUDY
from ._base import Dashboard
from ._controls import defect_sliders, fmt, layer_sliders, mass_sliders, track_state, wheel_load_slider
from .isolated_defect import FIGURE_1_N

__all__ = ["HighSpeedDashboard", "PAPER", "COMPUTED", "moving_masses", "PAPER_924"]

PAPER = "paper: 0.0307 s"
COMPUTED = "computed"
#: The conclusion's "9,24 %" (not derivable from the paper's inputs; notebook 04). [%]
PAPER_924 = 9.24
_MU = np.linspace(0.0, 1.0, 401)


def moving_masses(ts, paper_period=False, case=CASE_STUDY):
    """The unsprung and the participating mass the model moves: (m_NSM, m_TRACK + extra).

    Parameters
    ----------
    ts : railnb.track.TrackModel
        The track from the sliders (:func:`railnb.dashboards._controls.track_state`).
    paper_period : bool
        True for the paper's T_n: add ``case.paper_extra_mass`` (≈ 613 kg) to the
        participating mass, so that T_n is 0.0307 s at the case study and follows the
        track elsewhere (module docstring).
    case : railnb.presets.CaseStudy
        Where the extra mass comes from.

    Returns
    -------
    m_nsm, m_moving : float
        m_NSM and the participating mass, m_TRACK (+ extra). [kg], [kg]
    """
    extra = case.paper_extra_mass if paper_period else 0.0
    return ts.m_nsm, ts.m_track + extra


class HighSpeedDashboard(Dashboard):
    """Figure 2 — Eq. (13), the acceleration of the track deflection — and both forces.

    Left: (M/m_NSM)·z''/α in g per mm of sagitta, the acceleration of the **track
    deflection** z (what Eq. 13 and Figure 2 show), for Table 1's n (thin) and the live n
    (bold red); dashed, the **wheel's** acceleration (z'' + η''), the track's plus the dip's,
    in the same units. Right: along the defect, the dynamic increments of the **force into
    the track** F = h_TRACK·z (the paper's dynamic load) and of the **wheel–rail contact
    force** P = F + m_TRACK·z'' = −m_NSM(z'' + η''), in % of the wheel load Q, for the
    sagitta set. T_n is computed from the track and the masses, or the paper's 0.0307 s as
    an extra participating mass (module docstring).
    """

    title = "Section 5 — the high-speed case (Figure 2)"
    figsize = (8.4, 4.2)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            **defect_sliders(),
            "natural_period": widgets.ToggleButtons(
                options=[COMPUTED, PAPER], value=COMPUTED, description="T_n",
                style={"description_width": "initial", "button_width": "auto"},
                tooltips=["T_n from h_TRACK and m_NSM + m_TRACK",
                          f"the paper's T_n: {case.paper_extra_mass:.0f} kg of extra participating mass, "
                          "kept as the sliders move"],
            ),
            **layer_sliders(case),
            **mass_sliders(case),
            "Q": wheel_load_slider(case),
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
        (self.live,) = self.ax.plot(_MU, 0 * _MU, color="C3", lw=2.6, label="track z'', live n")
        (self.wheel,) = self.ax.plot(_MU, 0 * _MU, color="k", lw=1.6, ls="--",
                                     label="wheel z''+η'', live n")
        self.ax.axhline(0.0, color="0.6", lw=0.8)
        self.ax.set_xlabel("μ = x/λ")
        self.ax.set_ylabel("(M/m_NSM)·z''/α  [g per mm]  (Eq. 13)")
        self.ax.set_title("acceleration of the track deflection (Figure 2)", fontsize="small")
        self.ax.set_xlim(0, 1)
        self.ax.legend(fontsize="xx-small", ncol=2, loc="lower left")
        (self.load,) = self.ax_q.plot(_MU, 0 * _MU, color="C1", lw=2, label="into the track F = h·z")
        (self.contact,) = self.ax_q.plot(_MU, 0 * _MU, color="C3", lw=1.6, ls="--",
                                         label="wheel–rail contact P")
        self.ax_q.axhline(0.0, color="0.6", lw=0.8)
        self.ax_q.axhline(PAPER_924, color="0.4", lw=0.8, ls=":")
        self.ax_q.text(0.02, PAPER_924, "paper's 9.24 %", fontsize="x-small", va="bottom", color="0.3")
        self.ax_q.set_xlabel("μ = x/λ")
        self.ax_q.set_ylabel("dynamic force increment / Q [%]")
        self.ax_q.set_title("the two forces on the defect", fontsize="small")
        self.ax_q.set_xlim(0, 1)
        self.ax_q.legend(fontsize="xx-small", loc="lower left")

    def animated_artists(self):
        return [*self.family, self.live, self.wheel, self.load, self.contact]

    def state(self):
        """Everything the figure and the read-out show, in SI (accelerations in g per mm)."""
        v = self.values()
        ts = track_state(v, self.case)
        paper = v["natural_period"] == PAPER
        m_nsm, m_moving = moving_masses(ts, paper, self.case)
        M = m_nsm + m_moving
        Tn = 2 * np.pi * np.sqrt(M / ts.h_track)
        V = units.kmh_to_ms(v["speed"])
        lam = v["wavelength"]
        T1 = lam / V
        n = T1 / Tn
        alpha = units.mm_to_m(v["sagitta"])
        Q = units.kn_to_n(v["Q"])
        s = {"track": ts, "paper": paper, "m_nsm": m_nsm, "m_moving": m_moving, "M": M,
             "ratio": m_nsm / M, "Tn": Tn, "T1": T1, "n": n, "V": V, "wavelength": lam,
             "alpha": alpha, "Q": Q}
        # Figure 2's family: Eq. (13) for Table 1's n at this T_n, in g per mm of sagitta.
        s["family"] = [
            -(2 * np.pi / (k * Tn)) ** 2 / units.G * 1e-3 * defect.acceleration_factor(_MU, k)
            for k in FIGURE_1_N
        ]
        if n <= defect.N_MAX:
            t = _MU * T1
            track = (V, lam, 1e-3, ts.h_track, m_nsm, m_moving)  # per mm of sagitta
            per_mm = M / m_nsm / units.G  # (M/m_NSM)/g: Figure 2's scale
            s["accel"] = per_mm * dynamics.track_acceleration(t, *track)
            s["wheel_accel"] = per_mm * dynamics.wheel_acceleration(t, *track)
            at = (V, lam, alpha, ts.h_track, m_nsm, m_moving)
            s["load"] = 100 * dynamics.track_force_increment(t, *at) / Q
            s["contact"] = 100 * dynamics.contact_force_increment(t, *at) / Q
            s["peak"], s["mu_peak"] = defect.peak_response(n)
            s["z_end"] = float(dynamics.track_deflection(T1, *at))
            s["F_max"] = float(dynamics.peak_track_force_increment(*at))
            s["P_max"] = float(dynamics.peak_contact_force_increment(*at))
            s["lift"] = float(design.contact_loss_sagitta(V, lam, Q, ts.h_track, m_nsm, m_moving))
            # The largest accelerations on the defect for the sagitta set, exactly: the track's
            # α (m_NSM/M) ω₁² |f|max (Eq. 13) and the wheel's max |P|/m_NSM. [m/s²]
            w1 = 2 * np.pi / T1
            s["accel_max"] = alpha * s["ratio"] * w1**2 * float(defect.peak_acceleration_factor(n)[0])
            spectrum = shock_spectrum.force_spectrum(n, 0.0, s["ratio"])
            F0 = alpha * ts.h_track * s["ratio"]  # α m_NSM ω_n²
            s["wheel_accel_max"] = F0 * max(spectrum.primary_max, -spectrum.primary_min) / m_nsm
        return s

    def export_table(self):
        """Figure 2's curves, the wheel's acceleration and both forces along the defect (CSV)."""
        table = {"mu": ("-", _MU)}
        for n, line in zip(FIGURE_1_N, self.family):
            table[f"track_accel_n={n:g}"] = ("g/mm", line.get_ydata())
        table["track_accel_live"] = ("g/mm", self.live.get_ydata())
        table["wheel_accel_live"] = ("g/mm", self.wheel.get_ydata())
        table["track_force_over_Q"] = ("%", self.load.get_ydata())
        table["contact_force_over_Q"] = ("%", self.contact.get_ydata())
        return table

    def update(self):
        s = self.state()
        for line, data in zip(self.family, s["family"]):
            line.set_ydata(data)
        ts, c = s["track"], self.case
        common = [
            ("T_n", f"{1e3 * s['Tn']:.4g}\u2009ms ("
                    + (f"paper's: m_TRACK + {c.paper_extra_mass:.0f} kg" if s["paper"] else "computed")
                    + ")"),
            ("h_TRACK (Eq. 8, from the layers)", fmt(units.n_per_m_to_kn_per_mm(ts.h_track), "kN/mm")),
            ("m_TRACK (Eq. 8)", fmt(units.kg_to_tonne(ts.m_track), "t")
             + (f" + {units.kg_to_tonne(c.paper_extra_mass):.3f}\u2009t extra" if s["paper"] else "")),
            ("m_NSM/M", fmt(s["ratio"])),
        ]
        if "accel" not in s:
            for line in (self.live, self.wheel, self.load, self.contact):
                line.set_ydata(np.full_like(_MU, np.nan))
            self.warn(f"n = {s['n']:.0f} > {defect.N_MAX:g}: a quasi-static crossing, no dynamic "
                      "increment to speak of. Raise the speed or shorten the wavelength.")
            self.show_readout([("n = T₁/T_n", fmt(s["n"], "", 5)), *common])
            return
        self.live.set_ydata(s["accel"])
        self.wheel.set_ydata(s["wheel_accel"])
        self.load.set_ydata(s["load"])
        self.contact.set_ydata(s["contact"])
        top = float(np.max(np.abs(np.concatenate([s["accel"], s["wheel_accel"], *s["family"]]))))
        self.fit_limits(self.ax, -top, top)
        # Keep the paper's 9.24 % in view.
        q = max(float(np.max(np.abs(np.concatenate([s["load"], s["contact"]])))), 10.0)
        self.fit_limits(self.ax_q, -q, q)
        if s["alpha"] >= s["lift"]:
            self.warn(f"The wheel lifts off the rail: the contact force reaches −Q from a sagitta of "
                      f"{units.m_to_mm(s['lift']):.3g} mm on (on the dip or in the ringing after it); "
                      "the linear model cannot follow the wheel in the air (railnb.interaction, with "
                      "Hertz contact, can).")
        else:
            self.warn("")
        z_end = units.m_to_mm(abs(s["z_end"]))
        z_paper = units.m_to_mm(c.z_static_paper)
        z_cons = units.m_to_mm(s["Q"] / ts.h_track)
        accel, wheel = s["accel_max"] / units.G, s["wheel_accel_max"] / units.G
        self.show_readout(
            [
                ("n = T₁/T_n", fmt(s["n"], "", 5)),
                ("T₁ = λ/V", fmt(1e3 * s["T1"], "ms")),
                *common,
                ("frequencies V/λ | 1/T_n", f"{1 / s['T1']:.3g} | {1 / s['Tn']:.3g}\u2009Hz"),
                ("|z(μ = 1)| = α·(m_NSM/M)·|y(1, n)|", fmt(z_end, "mm")),
                ("  ÷ the paper's z_static 0.606 mm", fmt(100 * z_end / z_paper, "%")),
                ("  ÷ z_static = Q/h_TRACK", fmt(100 * z_end / z_cons, "%") + f" (of {z_cons:.3f} mm)"),
                ("ŷ = max y (Table 1)", fmt(s["peak"]) + f" at μ = {s['mu_peak']:.3f}"),
                ("force into the track F_max/Q", fmt(100 * s["F_max"] / s["Q"], "%", 3)),
                ("contact force P_max/Q", fmt(100 * s["P_max"] / s["Q"], "%", 3)),
                ("wheel lifts off from a sagitta of", fmt(units.m_to_mm(s["lift"]), "mm", 3)),
                ("max |z''| track  |  |z''+η''| wheel", f"{accel:.3g}  |  {wheel:.3g}\u2009g"),
            ]
        )
