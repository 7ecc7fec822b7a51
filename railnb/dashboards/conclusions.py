"""Section 6 live: the conclusions as trends against speed, for three tracks built from layers.

One track, one vehicle: the layer sliders give the track "as set" (ρ_total by Eq. 3, then
h_TRACK and m_TRACK by Eq. 8 with the case study's rail, spacing and the m₀ slider). The
**softer** and the **stiffer** track divide and multiply the two layers of the track bed —
ballast and subgrade, what differs most from site to site (fouling, drainage, the
formation) — by the factor k of their slider, pad and sleeper as set; ρ_total, h_TRACK and
m_TRACK follow by Eq. (3) and (8) (a stiffer bed: larger h_TRACK, smaller m_TRACK).

Both forces are drawn: the **force into the track** F_max = h_TRACK·z_max (the paper's
dynamic load), which peaks at the defect resonance speed V* (n = n*) and falls beyond it,
and the **wheel–rail contact force** P_max, which has no worst speed: past V* it dips, then
grows like V² (:mod:`railnb.design`).
"""

from __future__ import annotations

import matplotlib.ticker
import numpy as np

from .. import defect, design, dynamics, shock_spectrum, units
from ..presets import CASE_STUDY
from ._base import Dashboard, Memo, slider
from ._controls import defect_sliders, layer_sliders, mass_sliders, track_state, wheel_load_slider

__all__ = ["ConclusionsDashboard", "VARIANTS", "BED_LAYERS", "SPEEDS_KMH", "CONTACT_SPEEDS_KMH",
           "variant_values"]

#: The three tracks drawn: the bed divided by f_bed, as set, multiplied by f_bed.
VARIANTS = ("softer", "as set", "stiffer")
#: The layers the softer and stiffer tracks change.
BED_LAYERS = ("ballast", "subgrade")
#: Speeds of the force into the track and the acceleration curves. [km/h]
SPEEDS_KMH = np.linspace(20.0, 400.0, 241)
#: Speeds of the contact-force curves (each point a search over the defect: fewer). [km/h]
CONTACT_SPEEDS_KMH = np.arange(20.0, 400.0 + 1e-9, 10.0)
_EXPONENT = {"softer": -1.0, "as set": 0.0, "stiffer": 1.0}


def variant_values(values, variant):
    """The slider values of one of the three tracks: ballast and subgrade ÷ or × ``bed_factor``.

    Parameters
    ----------
    values : dict
        The dashboard's slider values (layers in kN/mm, ``bed_factor`` [-]).
    variant : {"softer", "as set", "stiffer"}

    Returns
    -------
    dict
        ``values`` with the bed layers scaled, for :func:`railnb.dashboards._controls.track_state`.
    """
    scale = values["bed_factor"] ** _EXPONENT[variant]
    return {**values, **{name: values[name] * scale for name in BED_LAYERS}}


def _columns(tracks):
    """h_TRACK, m_NSM, m_TRACK, T_n and m_NSM/M of the tracks as columns (shape (3, 1)), to broadcast
    against the speeds."""
    return tuple(np.array([[getattr(t, k)] for t in tracks])
                 for k in ("h_track", "m_nsm", "m_track", "natural_period", "mass_ratio"))


class ConclusionsDashboard(Dashboard):
    """Both forces and the track's acceleration against speed, for three tracks.

    Left: the largest dynamic increments on the defect, in % of the wheel load Q: the force
    into the track F_max = h_TRACK·z_max (solid) and the wheel–rail contact force P_max
    (dashed), for the softer (blue), as-set (black) and stiffer (red) track. Right: the
    largest acceleration of the track deflection on the defect, |z''|max (Figure 2's), log–log
    with a V² guide. The speed slider moves the markers and the read-out, which has the
    three tracks' layers, h_TRACK, m_TRACK, T_n and, at that speed, n, both forces and both
    accelerations (the wheel's is max |P|/m_NSM).
    """

    title = "Section 6 — the conclusions, live"
    figsize = (8.4, 4.0)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            **defect_sliders(),
            "bed_factor": slider("bed factor f_bed [-]", 2.0, 1.1, 4.0, 0.05, ".2f",
                                 tooltip="the softer and stiffer tracks: ballast and subgrade ÷f_bed and ×f_bed"),
            **layer_sliders(case),
            **mass_sliders(case),
            "Q": wheel_load_slider(case),
        }
        self._curves = Memo(size=4)
        super().__init__()

    def build(self):
        self.ax, self.ax_a = self.fig.subplots(1, 2)
        colors = {"softer": "C0", "as set": "k", "stiffer": "C3"}
        labels = {"softer": "softer bed (÷f_bed)", "as set": "as set", "stiffer": "stiffer bed (×f_bed)"}
        self.lines, self.contact_lines, self.acc_lines, self.markers = [], [], [], []
        x, xc = SPEEDS_KMH, CONTACT_SPEEDS_KMH
        for name in VARIANTS:
            color = colors[name]
            self.lines.append(self.ax.plot(x, 0 * x, color=color, label=labels[name])[0])
            self.contact_lines.append(self.ax.plot(xc, 0 * xc, color=color, ls="--", lw=1.1)[0])
            self.acc_lines.append(self.ax_a.plot(x, 1 + 0 * x, color=color)[0])
            self.markers.append(self.ax.plot([0], [0], "o", color=color, ms=6)[0])
        # Legend keys for the line styles (not data).
        self.ax.plot([], [], color="0.4", label="into the track F")
        self.ax.plot([], [], color="0.4", ls="--", lw=1.1, label="wheel–rail contact P")
        (self.guide,) = self.ax_a.plot(x, 1 + 0 * x, ":", color="0.5", label="∝ V²")
        self.vline = self.ax.axvline(0.0, color="0.5", lw=0.8)
        self.vline_a = self.ax_a.axvline(0.0, color="0.5", lw=0.8)
        self.ax.set_xlabel("speed V [km/h]")
        self.ax.set_ylabel("largest force increment\non the defect [% of Q]")
        self.ax.set_xlim(x[0], x[-1])
        self.ax.legend(fontsize="x-small", loc="upper left")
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
        self.ax_a.set_ylabel("track's acceleration |z''|max\non the defect [g]")
        self.ax_a.legend(fontsize="small", loc="upper left")

    def animated_artists(self):
        return [*self.lines, *self.contact_lines, *self.acc_lines, *self.markers, self.guide, self.vline,
                self.vline_a]

    # -- the physics --------------------------------------------------------------------------
    def tracks(self):
        """The three tracks (softer, as set, stiffer) as :class:`railnb.track.TrackModel`."""
        v = self.values()
        return [track_state(variant_values(v, name), self.case) for name in VARIANTS]

    def curves(self):
        """Per track: its state, n, F_max/Q and P_max/Q [%] and the track's |z''|max [g]
        against speed. Cached on everything but the speed, which only moves the markers."""
        v = self.values()
        key = tuple(v[k] for k in sorted(v) if k != "speed")
        return self._curves(key, lambda: self._compute_curves(v))

    def _compute_curves(self, v):
        lam, alpha, Q = v["wavelength"], units.mm_to_m(v["sagitta"]), units.kn_to_n(v["Q"])
        tracks = self.tracks()
        # The three tracks at once, as a column against the speeds (one search, not three).
        h, m_nsm, m_track, Tn, r = _columns(tracks)
        V = units.kmh_to_ms(SPEEDS_KMH)
        n = lam / (V * Tn)
        fmax, _ = defect.peak_acceleration_factor(n)
        load = 100 * dynamics.peak_track_force_increment(V, lam, alpha, h, m_nsm, m_track) / Q
        contact = 100 * dynamics.peak_contact_force_increment(
            units.kmh_to_ms(CONTACT_SPEEDS_KMH), lam, alpha, h, m_nsm, m_track) / Q
        accel = alpha * r * (2 * np.pi * V / lam) ** 2 * fmax / units.G
        return [{"track": t, "n": n[i], "load": load[i], "contact": contact[i], "accel": accel[i]}
                for i, t in enumerate(tracks)]

    def at_speed(self):
        """Per track, exactly at the speed slider: n, z_max [m], F_max/Q and P_max/Q [%], the
        track's and the wheel's largest accelerations [g], and V* [km/h]."""
        v = self.values()
        V, lam, alpha = units.kmh_to_ms(v["speed"]), v["wavelength"], units.mm_to_m(v["sagitta"])
        Q = units.kn_to_n(v["Q"])
        tracks = [c["track"] for c in self.curves()]
        h, m_nsm, m_track, Tn, r = (x[:, 0] for x in _columns(tracks))
        args = (V, lam, alpha, h, m_nsm, m_track)
        n = lam / (V * Tn)
        spectrum = shock_spectrum.force_spectrum(np.minimum(n, defect.N_MAX), 0.0, r)
        F0 = alpha * h * r  # α m_NSM ω_n²
        z = np.asarray(dynamics.peak_track_deflection(*args))
        values = {
            "n": n,
            "z": z,
            "load": 100 * h * z / Q,  # F_max = h_TRACK·z_max
            "contact": 100 * F0 * spectrum.primary_max / Q,  # = dynamics.peak_contact_force_increment
            "accel": alpha * r * (2 * np.pi * V / lam) ** 2 * defect.peak_acceleration_factor(n)[0] / units.G,
            "wheel_accel": F0 * np.maximum(spectrum.primary_max, -spectrum.primary_min) / m_nsm / units.G,
            "resonance": units.ms_to_kmh(design.resonance_speed(lam, h, m_nsm, m_track)),
        }
        return [{k: float(x[i]) for k, x in values.items()} for i in range(len(tracks))]

    def export_table(self):
        """Both forces and the track's |z''|max against speed for each track (CSV export)."""
        table = {"speed": ("km/h", SPEEDS_KMH)}
        curves = self.curves()
        for name, c in zip(VARIANTS, curves):
            key = name.replace(" ", "_")
            table[f"track_force_over_Q_{key}"] = ("%", c["load"])
            table[f"track_accel_max_{key}"] = ("g", c["accel"])
        table["contact_speed"] = ("km/h", CONTACT_SPEEDS_KMH)
        for name, c in zip(VARIANTS, curves):
            table[f"contact_force_over_Q_{name.replace(' ', '_')}"] = ("%", c["contact"])
        return table

    def update(self):
        v = self.values()
        curves = self.curves()
        here = self.at_speed()
        for line, contact, acc, marker, c, h in zip(self.lines, self.contact_lines, self.acc_lines, self.markers,
                                                    curves, here):
            line.set_ydata(c["load"])
            contact.set_ydata(c["contact"])
            acc.set_ydata(c["accel"])
            marker.set_data([v["speed"]], [h["load"]])
        ref = curves[VARIANTS.index("as set")]["accel"]
        self.guide.set_ydata(ref[-1] * (SPEEDS_KMH / SPEEDS_KMH[-1]) ** 2)
        self.vline.set_xdata([v["speed"]] * 2)
        self.vline_a.set_xdata([v["speed"]] * 2)
        top = max(max(float(np.max(c["load"])), float(np.max(c["contact"]))) for c in curves)
        self.fit_limits(self.ax, 0.0, top if top > 0 else 1.0)
        acc = np.concatenate([c["accel"] for c in curves])
        self.fit_limits(self.ax_a, float(acc[acc > 0].min()), float(acc.max()), log=True)

        def row(label, values, unit="", digits=3):
            return (label, " | ".join(f"{x:.{digits}g}" for x in values) + (f"\u2009{unit}" if unit else ""))

        tracks = [c["track"] for c in curves]
        k = v["bed_factor"]
        self.show_readout([
            ("track", "softer | as set | stiffer"),
            ("ballast and subgrade", f"÷{k:g} | as set | ×{k:g}"),
            *[(f"{name} ρ [kN/mm]", " | ".join(f"{variant_values(v, t)[name]:.4g}" for t in VARIANTS))
              for name in BED_LAYERS],
            row("ρ_total (Eq. 3)", [units.n_per_m_to_kn_per_mm(t.rho) for t in tracks], "kN/mm"),
            row("h_TRACK (Eq. 8)", [units.n_per_m_to_kn_per_mm(t.h_track) for t in tracks], "kN/mm"),
            row("m_TRACK (Eq. 8)", [units.kg_to_tonne(t.m_track) for t in tracks], "t"),
            row("T_n", [1e3 * t.natural_period for t in tracks], "ms"),
            row("defect resonance speed V*", [h["resonance"] for h in here], "km/h", 4),
            (f"at V = {v['speed']:.0f} km/h:", ""),
            row("  n = T₁/T_n", [h["n"] for h in here]),
            row("  z_max (supplementary sagitta)", [units.m_to_mm(h["z"]) for h in here], "mm"),
            row("  force into the track F_max/Q", [h["load"] for h in here], "%"),
            row("  contact force P_max/Q", [h["contact"] for h in here], "%"),
            row("  track |z''|max", [h["accel"] for h in here], "g"),
            row("  wheel |z''+η''|max", [h["wheel_accel"] for h in here], "g"),
        ])
