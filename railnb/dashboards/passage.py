"""Beyond the paper live: the damped passage over the defect and after it — the track
deflection and both forces — and the shock spectra of the deflection and of the contact force.

The track and the wheel come from the same sliders as every dashboard's: the layers give
ρ_total, h_TRACK and (with m₀) m_TRACK by Eq. (3) and (8), m_NSM the wheel, Q the static
wheel load; T_n follows them. The damping ratio ζ is **illustrative**: the paper has no
damping, and railnb has no measured value for the case-study track; the default 0.05 is a
light damping to show the ringing decay (notebook 06 says what Γ it means).
"""

from __future__ import annotations

import numpy as np

from .. import defect, shock_spectrum, units
from ..presets import CASE_STUDY
from ._base import Dashboard, Memo, slider
from ._controls import (
    fmt,
    layer_sliders,
    mass_sliders,
    sagitta_slider,
    speed_slider,
    track_state,
    wavelength_slider,
    wheel_load_slider,
)

__all__ = ["PassageDashboard", "SPECTRUM_N", "SPECTRUM_ZETAS", "PASSAGE_MU", "FORCE_MU", "FORCE_ON",
           "DEFAULT_DAMPING"]

#: μ along the passage: the defect (0–1) and two defect lengths after it.
PASSAGE_MU = np.linspace(0.0, 3.0, 601)
#: μ of the force panel: a quarter of a defect length before it (both forces 0), then
#: :data:`PASSAGE_MU` with μ = 0 and μ = 1 twice, so that the contact force's jumps there
#: (where the dip's curvature jumps) are drawn as the vertical steps they are.
FORCE_MU = np.concatenate((np.linspace(-0.25, 0.0, 26), PASSAGE_MU[PASSAGE_MU <= 1.0],
                           PASSAGE_MU[PASSAGE_MU >= 1.0]))
#: Where on :data:`FORCE_MU` the wheel has entered the dip (the first μ = 0 is still before it).
FORCE_ON = np.arange(FORCE_MU.size) >= 26
#: n on the spectra's axis (log-spaced). [-]
SPECTRUM_N = np.geomspace(0.1, 10.0, 300)
#: The damping ratios drawn as the fixed family of the deflection's spectra. [-]
SPECTRUM_ZETAS = (0.0, 0.1, 0.3)
#: The damping ratio the dashboard starts with: illustrative (module docstring). [-]
DEFAULT_DAMPING = 0.05
_EQ10_MU = PASSAGE_MU[PASSAGE_MU <= 1.0]
_ON = FORCE_ON
# The second μ = 1 of FORCE_MU: just after the defect, where the profile's curvature is 0.
_AFTER = np.flatnonzero(FORCE_MU == 1.0)[1]
_CONTACT_AXIS = (-30.0, 30.0)  # the contact-force spectrum's fixed y range (symlog), P/F₀


class PassageDashboard(Dashboard):
    """The passage against μ — track deflection, force into the track, contact force — and the
    shock spectra of the deflection and of the contact force against n.

    Top left: the normalised track deflection y = (M/m_NSM)·z/α of the damped passage
    :func:`railnb.defect.passage` for μ from 0 to 3 (bold), the paper's undamped Eq. (10)
    on the defect (dashed), primary (▼) and residual (○) peaks (:mod:`railnb.shock_spectrum`).
    Bottom left: the two forces in kN (:func:`railnb.defect.track_force`,
    :func:`railnb.defect.contact_force`, times F₀ = α·h_TRACK·m_NSM/M): the force into the
    track F = h_TRACK·z + Γ·ż and the wheel–rail contact force P, which jumps at μ = 0 and 1;
    the dotted line is P = −Q, where the wheel would lift off. Top right: the deflection's
    spectrum for the fixed ζ of :data:`SPECTRUM_ZETAS` (colours) and the live ζ (black):
    primary (dashed), residual (dotted), overall (solid) maxima above zero, the overall
    minimum below. Bottom right: the contact force's spectrum P/F₀ for the live ζ and
    mass ratio (:func:`railnb.shock_spectrum.force_spectrum`), and the lift-off level −Q/F₀.
    The vertical lines are the live n = T₁/T_n.
    """

    title = "Beyond the paper — damping and the whole passage"
    figsize = (11.0, 6.6)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            "speed": speed_slider(),
            "wavelength": wavelength_slider(),
            "sagitta": sagitta_slider(),
            "damping": slider("damping ζ (illustrative) [-]", DEFAULT_DAMPING, 0.0, 0.5, 0.005, ".3f"),
            "Q": wheel_load_slider(case),
            **layer_sliders(case),
            **mass_sliders(case),
        }
        self._spectra = Memo()
        self._shapes = Memo()  # the normalised results by (n, ζ, m_NSM/M)
        super().__init__()

    # -- figure -------------------------------------------------------------------------
    def build(self):
        grid = self._grid = self.fig.add_gridspec(2, 2, width_ratios=(1.1, 1.0), hspace=0.12)
        self.ax = self.fig.add_subplot(grid[0, 0])
        self.force_ax = self.fig.add_subplot(grid[1, 0], sharex=self.ax)
        self.spec = self.fig.add_subplot(grid[0, 1])
        self.contact_spec = self.fig.add_subplot(grid[1, 1], sharex=self.spec)
        ax = self.ax
        for a in (ax, self.force_ax):
            a.axvspan(0.0, 1.0, color="0.93", zorder=0)
            a.axhline(0.0, color="0.6", lw=0.8)
        (self.eq10,) = ax.plot(_EQ10_MU, 0 * _EQ10_MU, "--", color="C0", lw=1.6,
                               label="paper, Eq. (10), ζ = 0")
        (self.line,) = ax.plot(PASSAGE_MU, 0 * PASSAGE_MU, color="C3", lw=2.2,
                               label="passage, live ζ")
        (self.primary,) = ax.plot([0.0], [0.0], "v", color="k", ms=8, label="primary peak")
        (self.residual,) = ax.plot([0.0], [0.0], "o", color="k", ms=7, mfc="none",
                                   label="residual peak")
        ax.set_xlim(FORCE_MU[0], PASSAGE_MU[-1])
        ax.set_ylim(-1.8, 1.8)
        ax.set_ylabel("track deflection y [-]")
        ax.tick_params(labelbottom=False)
        ax.legend(loc="upper left", fontsize="x-small", ncol=2)

        fa = self.force_ax
        zero = np.zeros_like(FORCE_MU)
        (self.track_line,) = fa.plot(FORCE_MU, zero, color="C1", lw=1.8,
                                     label="force into the track F = h·z + Γ·z'")
        (self.contact_line,) = fa.plot(FORCE_MU, zero, color="C4", lw=1.8,
                                       label="wheel–rail contact force P")
        self.lift_line = fa.axhline(-1.0, color="C4", lw=1.0, ls=":", label="P = −Q: lift-off")
        fa.set_xlabel("μ = x/λ = t/T₁   (defect: 0–1, then free vibration)")
        fa.set_ylabel("force increment [kN]")
        fa.legend(loc="upper right", fontsize="x-small")  # the largest peaks are on the dip, left

        sp = self.spec
        sp.axhline(0.0, color="0.6", lw=0.8)
        for i, zeta in enumerate(SPECTRUM_ZETAS):
            s = shock_spectrum.shock_spectrum(SPECTRUM_N, zeta)
            color = f"C{i}"
            sp.plot(SPECTRUM_N, s.primary_max, "--", color=color, lw=0.9)
            sp.plot(SPECTRUM_N, s.residual_max, ":", color=color, lw=0.9)
            sp.plot(SPECTRUM_N, s.overall_max, "-", color=color, lw=1.0, label=f"ζ = {zeta:g}")
            sp.plot(SPECTRUM_N, s.overall_min, "-", color=color, lw=1.0)
        nan = np.full_like(SPECTRUM_N, np.nan)
        (self.live_primary,) = sp.plot(SPECTRUM_N, nan, "--", color="k", lw=1.4, label="primary")
        (self.live_residual,) = sp.plot(SPECTRUM_N, nan, ":", color="k", lw=1.6, label="residual")
        (self.live_overall,) = sp.plot(SPECTRUM_N, nan, "-", color="k", lw=2.0,
                                       label="overall, live ζ")
        (self.live_overall_min,) = sp.plot(SPECTRUM_N, nan, "-", color="k", lw=2.0)
        self.n_line = sp.axvline(1.0, color="C3", lw=1.2)
        sp.set_xscale("log")
        sp.set_xlim(SPECTRUM_N[0], SPECTRUM_N[-1])
        sp.set_ylim(-1.8, 1.8)
        sp.set_ylabel("peak y (deflection)")
        sp.tick_params(labelbottom=False)
        sp.legend(loc="upper right", fontsize="x-small", ncol=2)

        cs = self.contact_spec
        cs.axhline(0.0, color="0.6", lw=0.8)
        (self.contact_primary,) = cs.plot(SPECTRUM_N, nan, "--", color="C4", lw=1.2, label="primary")
        (self.contact_residual,) = cs.plot(SPECTRUM_N, nan, ":", color="C4", lw=1.4, label="residual")
        (self.contact_overall,) = cs.plot(SPECTRUM_N, nan, "-", color="C4", lw=2.0,
                                          label="overall max / min")
        (self.contact_overall_min,) = cs.plot(SPECTRUM_N, nan, "-", color="C4", lw=2.0)
        self.contact_lift = cs.axhline(-1.0, color="C4", lw=1.0, ls=":", label="−Q/F₀: lift-off")
        self.contact_n_line = cs.axvline(1.0, color="C3", lw=1.2)
        cs.set_xscale("log")
        # Linear within ±1, logarithmic beyond: the contact force's extremes grow like 1/n² for
        # short, fast dips (the track mass follows the dip's curvature).
        cs.set_yscale("symlog", linthresh=1.0, linscale=1.0)
        cs.set_xlim(SPECTRUM_N[0], SPECTRUM_N[-1])
        cs.set_ylim(*_CONTACT_AXIS)
        ticks = [-30, -10, -3, -1, 0, 1, 3, 10, 30]
        cs.set_yticks(ticks, [f"{t:g}" for t in ticks])
        cs.set_xlabel("n = T₁/T_n")
        cs.set_ylabel("peak contact force P/F₀")
        cs.legend(loc="upper right", fontsize="x-small", ncol=2)

    def layout(self):
        # margins in pixels, for the labels' fixed font size (fixed fractions of the figure cut
        # them when it is fitted narrower than designed)
        w, h = self.fig.get_size_inches() * self.fig.dpi
        left, right, gap = 70, 16, 90  # [px]; gap: the right column's tick and axis labels
        mean_width = (w - left - right - gap) / 2
        self._grid.update(left=left / w, right=1 - right / w, top=1 - 13 / h, bottom=48 / h,
                          wspace=gap / mean_width)

    def animated_artists(self):
        return [self.eq10, self.line, self.primary, self.residual, self.track_line, self.contact_line,
                self.lift_line, self.live_primary, self.live_residual, self.live_overall,
                self.live_overall_min, self.n_line, self.contact_primary, self.contact_residual,
                self.contact_overall, self.contact_overall_min, self.contact_lift, self.contact_n_line]

    # -- state ----------------------------------------------------------------------------
    def track(self):
        """The track and the wheel of the sliders (:func:`._controls.track_state`)."""
        return track_state(self.values(), self.case)

    def state(self):
        """Everything the figure and the read-out show, from the physics functions (SI)."""
        v = self.values()
        ts = self.track()
        V = units.kmh_to_ms(v["speed"])
        lam = v["wavelength"]
        alpha = units.mm_to_m(v["sagitta"])
        Q = units.kn_to_n(v["Q"])
        n = lam / V / ts.natural_period
        zeta = v["damping"]
        r = ts.mass_ratio
        M = ts.m_nsm + ts.m_track
        out = {"n": n, "zeta": zeta, "T1": lam / V, "Tn": ts.natural_period, "track": ts, "Q": Q,
               "alpha": alpha, "mass_ratio": r, "gamma": 2.0 * zeta * np.sqrt(ts.h_track * M),
               "F0": alpha * ts.h_track * r, "speed": V, "wavelength": lam}
        if n > defect.N_MAX:
            return out
        shape = self._shapes((n, zeta, r), lambda: self._normalised(n, zeta, r))
        out.update(shape)
        out["track_force"] = out["F0"] * shape["track_force"]
        out["contact_force"] = out["F0"] * shape["contact_force"]
        # The jump of P where the dip's curvature jumps: (m_TRACK/M)·F₀/(2n²).
        out["jump"] = (1.0 - r) / (2.0 * n * n) * out["F0"]
        # design.contact_loss_sagitta, from the spectrum just computed (the tests check the two agree):
        # the wheel lifts off where α·h_TRACK·(m_NSM/M)·|min P/F₀| reaches Q.
        low = float(out["contact_spectrum_here"].overall_min)
        out["lift_sagitta"] = Q / (ts.h_track * r * -low) if low < 0.0 else np.inf
        return out

    @staticmethod
    def _normalised(n, zeta, r):
        """What :meth:`state` shows in the normalised units, which only n, ζ and m_NSM/M set
        (the sagitta and the wheel load only scale it): y, Eq. (10), the peaks, both forces
        per F₀ and their spectra at n."""
        mu = FORCE_MU[_ON]
        track_force = np.zeros(FORCE_MU.size)
        contact = np.zeros(FORCE_MU.size)
        track_force[_ON] = defect.track_force(mu, n, zeta)
        contact[_ON] = defect.contact_force(mu, n, r, zeta)  # μ = 1 on the defect...
        contact[_AFTER] = defect.contact_force(np.nextafter(1.0, 2.0), n, r, zeta)  # ...and just after
        return {
            "y": defect.passage(PASSAGE_MU, n, zeta),
            "eq10": defect.response(_EQ10_MU, n),
            "primary": shock_spectrum.primary_peaks(n, zeta),
            "residual": shock_spectrum.residual_peaks(n, zeta),
            "table_1": defect.peak_response(n)[0],
            "track_force": track_force,
            "contact_force": contact,
            "contact_spectrum_here": shock_spectrum.force_spectrum(n, zeta, r),
            "track_spectrum_here": shock_spectrum.force_spectrum(n, zeta, force="track"),
        }

    def live_spectrum(self, zeta):
        """The deflection's spectrum on :data:`SPECTRUM_N` for ζ (cached)."""
        return self._spectra(("y", zeta), lambda: shock_spectrum.shock_spectrum(SPECTRUM_N, zeta))

    def contact_spectrum(self, zeta, mass_ratio):
        """The contact force's spectrum P/F₀ on :data:`SPECTRUM_N` for ζ and m_NSM/M (cached)."""
        return self._spectra(("P", zeta, mass_ratio),
                            lambda: shock_spectrum.force_spectrum(SPECTRUM_N, zeta, mass_ratio))

    def update(self):
        s = self.state()
        ts = s["track"]
        n_shown = min(max(s["n"], SPECTRUM_N[0]), SPECTRUM_N[-1])
        self.n_line.set_xdata([n_shown] * 2)
        self.contact_n_line.set_xdata([n_shown] * 2)
        spec = self.live_spectrum(s["zeta"])
        self.live_primary.set_ydata(spec.primary_max)
        self.live_residual.set_ydata(spec.residual_max)
        self.live_overall.set_ydata(spec.overall_max)
        self.live_overall_min.set_ydata(spec.overall_min)
        cspec = self.contact_spectrum(s["zeta"], s["mass_ratio"])
        self.contact_primary.set_ydata(cspec.primary_max)
        self.contact_residual.set_ydata(cspec.residual_max)
        self.contact_overall.set_ydata(cspec.overall_max)
        self.contact_overall_min.set_ydata(cspec.overall_min)
        self.contact_lift.set_ydata([-s["Q"] / s["F0"]] * 2)
        self.lift_line.set_ydata([-s["Q"] / 1e3] * 2)
        rows = [("n = T₁/T_n", fmt(s["n"], "", 5)), ("T₁ = λ/V", fmt(s["T1"] * 1e3, "ms")),
                ("forcing 1/T₁, natural 1/T_n", f"{fmt(1 / s['T1'], 'Hz')}, {fmt(1 / s['Tn'], 'Hz')}"),
                ("T_n", fmt(s["Tn"] * 1e3, "ms")),
                ("h_TRACK", fmt(units.n_per_m_to_kn_per_mm(ts.h_track), "kN/mm")),
                ("m_TRACK", fmt(units.kg_to_tonne(ts.m_track), "t")),
                ("Γ = 2ζ√(h_TRACK M)", fmt(s["gamma"] / 1e3, "kN·s/m")),
                ("F₀ = α·h_TRACK·m_NSM/M", fmt(s["F0"] / 1e3, "kN"))]
        if "y" not in s:
            nan = np.full_like(PASSAGE_MU, np.nan)
            self.line.set_ydata(nan)
            self.eq10.set_ydata(nan[: _EQ10_MU.size])
            self.track_line.set_ydata(np.full(FORCE_MU.size, np.nan))
            self.contact_line.set_ydata(np.full(FORCE_MU.size, np.nan))
            self.warn(f"n = {s['n']:.0f} is beyond {defect.N_MAX:g}: the wheel follows the slow "
                      "defect quasi-statically (y ≈ 0). Raise the speed or shorten the wavelength.")
            self.show_readout(rows)
            return
        p, r = s["primary"], s["residual"]
        self.line.set_ydata(s["y"])
        self.eq10.set_ydata(s["eq10"])
        self.primary.set_data([p.mu_max], [p.max])
        self.residual.set_data([r.mu_max], [r.max])
        self.track_line.set_ydata(s["track_force"] / 1e3)
        self.contact_line.set_ydata(s["contact_force"] / 1e3)
        both = np.concatenate((s["track_force"], s["contact_force"])) / 1e3
        self.fit_limits(self.force_ax, float(both.min()), float(both.max()))
        excess = r.max - s["table_1"]
        c, t = s["contact_spectrum_here"], s["track_spectrum_here"]
        F0 = s["F0"]
        lift = s["lift_sagitta"]
        rows += [
            ("y: primary max / min", f"{fmt(p.max)} / {fmt(p.min)}"),
            ("y: residual max / min", f"{fmt(r.max)} / {fmt(r.min)}"),
            ("Table 1 peak (ζ = 0, exact)", fmt(s["table_1"])),
            ("residual − Table 1 peak",
             f"{excess:+.4f} ({100 * excess / s['table_1']:+.1f} %)" if s["table_1"] > 0 else "—"),
            ("force into the track F: max / min", f"{fmt(t.overall_max * F0 / 1e3, 'kN')} / "
                                                  f"{fmt(t.overall_min * F0 / 1e3, 'kN')}"),
            ("contact force P: max / min", f"{fmt(c.overall_max * F0 / 1e3, 'kN')} / "
                                           f"{fmt(c.overall_min * F0 / 1e3, 'kN')}"),
            ("jump of P at μ = 0 and 1", fmt(s["jump"] / 1e3, "kN")),
            ("wheel lifts off from a sagitta of", fmt(units.m_to_mm(lift), "mm")),
        ]
        notes = []
        if s["alpha"] >= lift:
            notes.append(f"The wheel lifts off: the contact force reaches −Q = −{s['Q'] / 1e3:.4g} kN "
                         f"from a sagitta of {units.m_to_mm(lift):.3g} mm on (on the dip or in the "
                         "ringing after it); the linear model cannot follow the wheel in the air.")
        if s["n"] > SPECTRUM_N[-1]:
            notes.append(f"n = {s['n']:.3g} is right of the spectra's axis (n ≤ 10).")
        if c.overall_min < _CONTACT_AXIS[0]:
            notes.append(f"The contact force's minimum, {c.overall_min:.3g}·F₀, is below the "
                         "spectrum's axis (short, fast dips: it grows like 1/n²).")
        self.warn(" ".join(notes))
        self.show_readout(rows)

    def export_table(self):
        s = self.state()
        spec = self.live_spectrum(s["zeta"])
        cspec = self.contact_spectrum(s["zeta"], s["mass_ratio"])
        table = {"mu": ("-", PASSAGE_MU)}
        if "y" in s:
            table["y_passage"] = ("-", s["y"])
            table["y_eq10"] = ("-", s["eq10"])
            table["mu_forces"] = ("-", FORCE_MU)
            table["force_into_track_F"] = ("N", s["track_force"])
            table["contact_force_P"] = ("N", s["contact_force"])
        table["n"] = ("-", SPECTRUM_N)
        for name in spec._fields:
            table[f"y_{name}"] = ("-", getattr(spec, name))
        for name in cspec._fields:
            table[f"contact_{name}_over_F0"] = ("-", getattr(cspec, name))
        return table
