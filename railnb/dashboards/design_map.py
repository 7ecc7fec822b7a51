"""Beyond the paper live: the force into the track over speed × wavelength, the defect
resonance speed, the total load and the contact force.

The map shows the paper's dynamic load, the increment of the **force into the track**
F_max = h_TRACK·z_max, over Q. It has ``cells × cells`` values (400 × 400 by default) and
is recomputed on every slider move. It can be, in a few milliseconds, because F_max/Q
depends on (V, λ) only through n = λ/(V T_n) and the scale factor α h_TRACK (m_NSM/M)/Q
(:mod:`railnb.design`): the grid of λ/V is fixed, so an update divides it by T_n and looks
ŷ(n) up in the cached table of :func:`railnb.design.fast_peak_response` (absolute error
below 1e-5 in ŷ, i.e. below 1e-5·α h_TRACK (m_NSM/M)/Q in F_max/Q). The **wheel–rail
contact force** depends on the mass ratio as well; it is drawn against speed at the chosen
λ (exact, on :data:`CONTACT_SPEEDS_KMH`) and read out at the marker, with the sagitta at
which the wheel would lift off (:func:`railnb.design.contact_loss_sagitta`).

The loads against speed are the largest of the passage, on the defect or in the ringing after
it (:func:`railnb.design.total_wheel_load`, as notebook 10's verdict), on the **outer** wheel of
the curve the cant deficiency slider sets (Q + Q_I); the wheel that lifts off first is the
**inner** one, Q − Q_I, and the lift-off sagitta and its warning are that wheel's.
"""

from __future__ import annotations

import matplotlib
import matplotlib.colors as mcolors
import numpy as np

from .. import design, loads, units, winkler
from ..presets import CASE_STUDY
from ._base import Dashboard, Memo, slider
from ._controls import defect_sliders, fmt, layer_sliders, mass_sliders, track_state, wheel_load_slider
from ..export import grid_table

__all__ = ["DesignMapDashboard", "MAP_SPEED_KMH", "MAP_WAVELENGTH", "COLOUR_RANGE", "CONTACT_SPEEDS_KMH"]

#: Speed range of the map. [km/h]
MAP_SPEED_KMH = (50.0, 400.0)
#: Wavelength range of the map. [m]
MAP_WAVELENGTH = (1.0, 60.0)
#: The fixed colour range of the map: F_max/Q from 0.01 % to 100 % (four decades). A fixed
#: scale reads the same whatever the sliders say, and lets slider moves blit the image
#: instead of redrawing the colour bar. [%]
COLOUR_RANGE = (1e-2, 1e2)
#: Speeds at which the contact-force curve of the load panel is computed (exactly, each a
#: search over the defect: fewer points than the track-force curve's 400). [km/h]
CONTACT_SPEEDS_KMH = np.linspace(*MAP_SPEED_KMH, 71)


def _band(x, y1, y2):
    """The polygons of ``fill_between(x, y1, y2)``, for ``PolyCollection.set_verts``.

    One per run of finite points, in Matplotlib's order: (x₀, y2₀), along y1, (x₋₁, y2₋₁),
    back along y2 (``FillBetweenPolyCollection.set_data`` is Matplotlib ≥ 3.10 only)."""
    x, y1, y2 = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (x, y1, y2)))
    ok = np.isfinite(x) & np.isfinite(y1) & np.isfinite(y2)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], ok.astype(np.int8), [0]))))
    polygons = []
    for i0, i1 in zip(edges[::2], edges[1::2]):
        t, f1, f2 = x[i0:i1], y1[i0:i1], y2[i0:i1]
        n = len(t)
        pts = np.empty((2 * n + 2, 2))
        pts[0] = t[0], f2[0]
        pts[1:n + 1, 0], pts[1:n + 1, 1] = t, f1
        pts[n + 1] = t[-1], f2[-1]
        pts[n + 2:, 0], pts[n + 2:, 1] = t[::-1], f2[::-1]
        polygons.append(pts)
    return polygons


def _edges(axis):
    half = 0.5 * (axis[1] - axis[0])
    return (float(axis[0] - half), float(axis[-1] + half))


class DesignMapDashboard(Dashboard):
    """F_max/Q as a heat map over (V, λ), with V*(λ) and the chosen point; the total loads.

    Left: the increment of the force into the track, F_max/Q = α h_TRACK (m_NSM/M) ŷ(n)/Q
    in % (fixed log colour scale, 0.01–100 %), the defect resonance speed V* = λ/(n* T_n)
    (green) and the marker at the (V, λ) of the sliders. Right, against speed at the chosen
    λ: the load the track carries under the wheel, stacked — static Q, semi-static Q_I (cant
    deficiency I slider, h_CG = 1.8 m, e = 1.5 m, illustrative), the force into the track
    F_max; dashed, the sleeper reaction Ā·(Q + Q_I + F_max); and, red, the wheel–rail
    contact force Q + Q_I + P_max, which differs from the track's load by the force that
    accelerates the track mass — each the largest of the passage, on the outer wheel of
    the curve. The lift-off sagitta is the inner wheel's (Q − Q_I).

    The track follows the layer sliders (Eq. 3 → ρ_total → h_TRACK, m_TRACK by
    Eq. 8 with the case study's rail and m₀), m_NSM and the wheel load Q.
    """

    title = "Beyond the paper — design map and total load"
    figsize = (11.5, 4.6)

    def __init__(self, case=CASE_STUDY, cells=400):
        self.case = case
        self.cells = int(cells)
        self.speed_kmh = np.linspace(*MAP_SPEED_KMH, self.cells)
        self.wavelength = np.linspace(*MAP_WAVELENGTH, self.cells)
        # λ/V on the grid, rows = λ (imshow's y), columns = V. [s]
        self._ratio = self.wavelength[:, None] / units.kmh_to_ms(self.speed_kmh)[None, :]
        # the load curves' speeds: each point a search of the whole passage (the ringing after the
        # dip too), so 201 of them, 1.75 km/h apart
        self.load_speed_kmh = np.linspace(*MAP_SPEED_KMH, 201)
        self.controls = {
            **defect_sliders(),
            "cant_deficiency": slider("cant deficiency I [mm]", 1e3 * design.ILLUSTRATIVE_CURVE[
                "cant_deficiency"], 0.0, 150.0, 1.0, ".0f"),
            **layer_sliders(case),
            **mass_sliders(case),
            "Q": wheel_load_slider(case),
        }
        # The map and the load curves, by what they depend on: the speed moves neither, the
        # wavelength and the cant deficiency not the map.
        self._maps, self._loads, self._per_sagitta = Memo(size=4), Memo(size=4), Memo(size=8)
        super().__init__()

    # -- figure -------------------------------------------------------------------------
    def build(self):
        self.ax, self.load_ax = self.fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.15, 1.0]})
        ax = self.ax
        self.image = ax.imshow(
            np.ones((self.cells, self.cells)),
            origin="lower",
            aspect="auto",
            extent=_edges(self.speed_kmh) + _edges(self.wavelength),  # cell centres on the axes
            cmap=matplotlib.colormaps["magma"].with_extremes(over="white"),  # F_max > 100 % Q
            norm=mcolors.LogNorm(*COLOUR_RANGE),
            interpolation="nearest",
            interpolation_stage="rgba",  # coloured, then resampled: as the RGBA handed over below
        )
        self.colorbar = self.fig.colorbar(self.image, ax=ax, label="force into the track F_max/Q [%]",
                                          extend="both")
        # The map is coloured here, by the image's own norm and colour table, and handed over
        # as RGBA: Matplotlib's masked-array path through LogNorm costs twice the drawing.
        cmap = self.image.get_cmap()
        self._colours = np.concatenate([cmap(np.arange(cmap.N), bytes=True), cmap([-1], bytes=True),
                                        cmap([cmap.N], bytes=True), cmap([np.nan], bytes=True)])
        # N colours, then under, over and bad
        self.percent = np.ones((self.cells, self.cells))
        (self.critical,) = ax.plot([], [], color="C2", lw=2.2, label="defect resonance speed V*(λ)")
        (self.marker,) = ax.plot([0.0], [0.0], "o", ms=9, mfc="none", mec="c", mew=2.2,
                                 label="chosen (V, λ)")
        ax.set_xlim(*MAP_SPEED_KMH)
        ax.set_ylim(*MAP_WAVELENGTH)
        ax.set_xlabel("speed V [km/h]")
        ax.set_ylabel("wavelength λ [m]")
        ax.legend(loc="upper right", fontsize="x-small")

        la = self.load_ax
        x = self.load_speed_kmh
        zero = np.zeros_like(x)
        self.static_fill = la.fill_between(x, zero, zero, color="0.65", label="static Q")
        self.semi_fill = la.fill_between(x, zero, zero, color="C0", alpha=0.8,
                                         label="semi-static Q_I")
        self.dynamic_fill = la.fill_between(x, zero, zero, color="C1", alpha=0.85,
                                            label="force into the track F_max (passage)")
        (self.total_line,) = la.plot(x, zero, color="k", lw=1.2, label="load on the track (outer wheel)")
        (self.sleeper_line,) = la.plot(x, zero, "--", color="k", lw=1.2,
                                       label="sleeper reaction Ā·(Q + Q_I + F_max)")
        (self.contact_line,) = la.plot(CONTACT_SPEEDS_KMH, 0 * CONTACT_SPEEDS_KMH, color="C3", lw=1.8,
                                       label="wheel–rail contact Q + Q_I + P_max (outer wheel)")
        self.speed_line = la.axvline(0.0, color="c", lw=1.5)
        la.set_xlim(*MAP_SPEED_KMH)
        la.set_xlabel("speed V [km/h]")
        la.set_ylabel("load [kN]")
        la.legend(loc="lower right", fontsize="x-small", framealpha=0.9, ncol=2)  # under the sleeper line

    def animated_artists(self):
        return [self.image, self.critical, self.marker, self.static_fill, self.semi_fill,
                self.dynamic_fill, self.total_line, self.sleeper_line, self.contact_line, self.speed_line]

    # -- state ----------------------------------------------------------------------------
    def track(self):
        return track_state(self.values(), self.case)

    def ratio_map(self, ts=None):
        """F_max/Q, the force into the track, on the map's grid (rows λ, columns V), from the
        fast table. [-]"""
        ts = ts or self.track()
        v = self.values()
        n = self._ratio / ts.natural_period
        n = np.minimum(n, design.defect.N_MAX)  # beyond, ŷ < 1e-6: the table's envelope
        scale = units.mm_to_m(v["sagitta"]) * ts.h_track * ts.mass_ratio / units.kn_to_n(v["Q"])
        return scale * design.fast_peak_response(n)

    def total_load(self, ts=None, force="track"):
        """The load parts on the outer wheel, the largest of the passage
        (:func:`railnb.design.total_wheel_load`), against :attr:`load_speed_kmh`
        (force="track") or :data:`CONTACT_SPEEDS_KMH` (force="contact") at the chosen λ. [N]"""
        ts = ts or self.track()
        v = self.values()
        speeds = self.load_speed_kmh if force == "track" else CONTACT_SPEEDS_KMH
        # total_wheel_load's sum, with its one costly part, the passage's peaks per sagitta, kept by
        # the track and λ: the sagitta, Q and I only scale and shift it (the tests hold the two equal)
        per = self._per_sagitta((ts, v["wavelength"], force), lambda: design.passage_force_per_sagitta(
            units.kmh_to_ms(speeds), v["wavelength"], ts.h_track, ts.m_nsm, ts.m_track, force))
        Q = units.kn_to_n(v["Q"])
        semi = loads.semi_static_load(Q, units.mm_to_m(v["cant_deficiency"]), design.ILLUSTRATIVE_CURVE["h_cg"],
                                      design.ILLUSTRATIVE_CURVE["gauge"])
        static, semi, dyn = np.broadcast_arrays(Q, semi, units.mm_to_m(v["sagitta"]) * per)
        return design.TotalLoad(static, semi, dyn, static + semi + dyn, force)

    def _coloured_map(self, ts):
        """F_max/Q on the map [%] and its pixels (RGBA bytes)."""
        percent = 100.0 * self.ratio_map(ts)
        return percent, self._rgba(percent)

    def _rgba(self, percent):
        """The RGBA bytes Matplotlib would draw for ``percent`` with the image's LogNorm and
        colour map: the same arithmetic as ``LogNorm`` and ``Colormap.__call__``, in the same
        order, so the pixels are identical (``tests/test_dashboard_design_map.py``)."""
        N = self._colours.shape[0] - 3
        lo, hi = np.log10(COLOUR_RANGE)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (np.log10(percent) - lo) / (hi - lo) * N
        bad = ~(percent > 0)  # LogNorm masks what is not positive, and NaN
        x[bad] = 0.0
        x[x == N] = N - 1
        under, over = x < 0, x >= N
        index = np.clip(x, -1, N, out=x).astype(np.intp)
        index[under] = N
        index[over] = N + 1
        index[bad] = N + 2
        return self._colours[index]

    def critical_speed(self, ts):
        """The track critical speed c_cr of the rail on its foundation (:func:`railnb.winkler.critical_speed`),
        k = ρ_total/ℓ, with the track mass per metre m₀ of the slider as the beam's mass; ∞ for
        m₀ = 0. A property of the track alone, not of the defect: compare it with V*. [m/s]"""
        m0 = self.values()["m0"]
        if m0 <= 0.0:
            return np.inf
        return float(winkler.critical_speed(self.case.E, self.case.J, m0, ts.rho / self.case.spacing))

    def ratio_at(self, ts, force):
        """F_max/Q or P_max/Q on the dip at the marker (:func:`railnb.design.force_ratio`), the map's
        quantity. [-]"""
        v = self.values()
        return design.force_ratio(units.kmh_to_ms(v["speed"]), v["wavelength"], units.mm_to_m(v["sagitta"]),
                                  units.kn_to_n(v["Q"]), ts.h_track, ts.m_nsm, ts.m_track, force)

    def lift_off_sagitta(self, ts=None):
        """The sagitta from which the **inner** wheel of the curve, Q − Q_I, lifts off at the marker
        (:func:`railnb.design.contact_loss_sagitta` with ``semi_static_load=-Q_I``); on the
        straight (I = 0) both wheels' Q. [m]"""
        ts = ts or self.track()
        v = self.values()
        Q = units.kn_to_n(v["Q"])
        q_i = float(loads.semi_static_load(Q, units.mm_to_m(v["cant_deficiency"]), design.ILLUSTRATIVE_CURVE["h_cg"],
                                           design.ILLUSTRATIVE_CURVE["gauge"]))
        return float(design.contact_loss_sagitta(units.kmh_to_ms(v["speed"]), v["wavelength"], Q, ts.h_track, ts.m_nsm,
                                                 ts.m_track, semi_static_load=-q_i))

    def reaction_ratio(self, ts):
        return ts.rho / ts.h_track  # Ā = ρ/h_TRACK (Eq. 2 and 8)

    def update(self):
        v = self.values()
        ts = self.track()
        key = (ts, v["sagitta"], v["Q"])
        self.percent, rgba = self._maps(key, lambda: self._coloured_map(ts))
        self.image.set_data(rgba)

        lam = self.wavelength
        v_star = units.ms_to_kmh(design.resonance_speed(lam, ts.h_track, ts.m_nsm, ts.m_track))
        self.critical.set_data(v_star, lam)
        self.marker.set_data([v["speed"]], [v["wavelength"]])

        parts, contact = self._loads((*key, v["wavelength"], v["cant_deficiency"]),
                                     lambda: (self.total_load(ts), self.total_load(ts, "contact")))
        x = self.load_speed_kmh
        base = parts.static
        self.static_fill.set_verts(_band(x, np.zeros_like(x), base / 1e3))
        self.semi_fill.set_verts(_band(x, base / 1e3, (base + parts.semi_static) / 1e3))
        self.dynamic_fill.set_verts(_band(x, (base + parts.semi_static) / 1e3, parts.total / 1e3))
        self.total_line.set_ydata(parts.total / 1e3)
        A = self.reaction_ratio(ts)
        self.sleeper_line.set_ydata(design.sleeper_reaction(parts.total, A) / 1e3)
        self.contact_line.set_ydata(contact.total / 1e3)
        self.speed_line.set_xdata([v["speed"]] * 2)
        self.fit_limits(self.load_ax, 0.0, max(float(parts.total.max()), float(contact.total.max())) / 1e3)

        V = units.kmh_to_ms(v["speed"])
        alpha = units.mm_to_m(v["sagitta"])
        Q = units.kn_to_n(v["Q"])
        n = v["wavelength"] / (V * ts.natural_period)
        cant = units.mm_to_m(v["cant_deficiency"])
        point = design.total_wheel_load(V, v["wavelength"], alpha, Q, ts.h_track, ts.m_nsm, ts.m_track,
                                        cant_deficiency=cant, force="track")
        at_contact = design.total_wheel_load(V, v["wavelength"], alpha, Q, ts.h_track, ts.m_nsm, ts.m_track,
                                             cant_deficiency=cant, force="contact")
        lift = self.lift_off_sagitta(ts)
        at_vstar = units.ms_to_kmh(design.resonance_speed(v["wavelength"], ts.h_track, ts.m_nsm, ts.m_track))
        lam_star = design.worst_wavelength(V, ts.h_track, ts.m_nsm, ts.m_track)
        c_cr = self.critical_speed(ts)
        beam = float(winkler.dynamic_amplification(min(V / c_cr, 0.999), 0.0)) if np.isfinite(c_cr) else 1.0
        if alpha >= lift:
            self.warn(f"The inner wheel lifts off the rail: at this speed and wavelength its contact force "
                      f"Q − Q_I + P reaches 0 (Q_I = {point.semi_static / 1e3:.3g} kN at I = "
                      f"{v['cant_deficiency']:.0f} mm) from a sagitta of {units.m_to_mm(lift):.2g} mm on, on the dip "
                      "or in the ringing after it; the linear model (Eq. 5) cannot follow the wheel in the air "
                      "(see the beam model with Hertz contact, notebook 09).")
        elif beam > 1.05:
            self.warn(f"V is {100 * V / c_cr:.0f} % of the track critical speed c_cr = "
                      f"{units.ms_to_kmh(c_cr):.0f} km/h of this soft, heavy track: the moving load alone "
                      f"bends the rail {beam:.2f} times as far as at rest (Winkler beam, undamped), which "
                      "the one-spring model of the paper leaves out.")
        elif not MAP_SPEED_KMH[0] <= at_vstar <= MAP_SPEED_KMH[1]:
            self.warn(f"V* = {at_vstar:.0f} km/h for λ = {v['wavelength']:g} m is off the map: "
                      "long defects excite the track most only far above today's speeds.")
        else:
            self.warn("")
        self.show_readout([
            ("n = λ/(V T_n)", fmt(n, "", 5)),
            ("force into the track F_max/Q: on the dip (the map) / over the passage",
             f"{fmt(100 * float(self.ratio_at(ts, 'track')), '%')} / {fmt(100 * point.dynamic / Q, '%')}"),
            ("contact force P_max/Q: on the dip / over the passage",
             f"{fmt(100 * float(self.ratio_at(ts, 'contact')), '%')} / {fmt(100 * at_contact.dynamic / Q, '%')}"),
            ("defect resonance speed V* (this λ)", fmt(at_vstar, "km/h")),
            ("track critical speed c_cr (beam, m₀)", fmt(units.ms_to_kmh(self.critical_speed(ts)), "km/h")),
            ("worst wavelength λ* (this V)", fmt(lam_star, "m")),
            ("inner wheel (Q − Q_I) lifts off from a sagitta of", fmt(units.m_to_mm(lift), "mm")),
            ("outer wheel: load on the track Q + Q_I + F_max", fmt(point.total / 1e3, "kN")),
            ("outer wheel: contact force Q + Q_I + P_max", fmt(at_contact.total / 1e3, "kN")),
            ("sleeper reaction Ā·(Q + Q_I + F_max)", fmt(design.sleeper_reaction(point.total, A) / 1e3, "kN")),
            ("T_n", fmt(ts.natural_period * 1e3, "ms")),
            ("h_TRACK", fmt(units.n_per_m_to_kn_per_mm(ts.h_track), "kN/mm")),
            ("m_TRACK", fmt(units.kg_to_tonne(ts.m_track), "t")),
            ("Ā", fmt(A)),
        ])

    def export_table(self):
        ts = self.track()
        table = grid_table("speed", "km/h", self.speed_kmh, "wavelength", "m", self.wavelength,
                           "track_force_over_Q", "-", self.ratio_map(ts))
        parts = self.total_load(ts)
        table["load_speed"] = ("km/h", self.load_speed_kmh)
        for name in ("static", "semi_static", "dynamic", "total"):
            table[f"track_{name}_load"] = ("N", np.asarray(getattr(parts, name)))
        table["sleeper_reaction"] = ("N", design.sleeper_reaction(parts.total, self.reaction_ratio(ts)))
        contact = self.total_load(ts, "contact")
        table["contact_speed"] = ("km/h", CONTACT_SPEEDS_KMH)
        table["contact_total_load"] = ("N", np.asarray(contact.total))
        return table
