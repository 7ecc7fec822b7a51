"""Beyond the paper live: the wheel on a random rail surface, both forces, the wavelength band,
and the engineers' methods.

Five axes, built once:

* the random profile η(x) drawn from the chosen spectrum over the chosen wavelength band
  (first 200 m of 1000 m);
* the two forces of the wheel running over it, in the time domain
  (:func:`railnb.irregularity.force_increment`): the force into the track
  F = h_TRACK·z + Γ·ż and the wheel–rail contact force P, with ±k_σ·σ of each;
* the histograms of F/σ_F and P/σ_P over the whole profile, against the Gaussian of the
  frequency-domain σ (:func:`railnb.irregularity.load_std`), ±1σ, ±2σ, ±3σ marked;
* σ_F and σ_P against the band's short end: the σ over [λ, λ_max] for every λ, from the
  variance densities (:func:`railnb.irregularity.load_density`), the band the sliders keep
  left clear, the resonance wavelength V·T_n marked — the contact force's density does not
  fall off at short waves, so the band decides σ_P;
* against speed, for the chosen track: railnb's isolated dip (F_max and P_max,
  :mod:`railnb.dynamics`), the random-track design values k_σ·σ_F and k_σ·σ_P, Eisenmann's
  k_σ·q·χ(V)·Q (a wheel load: compare it with P) and Jenkins' P2 − P0 with the cosine dip
  mapped to a dip angle (:mod:`railnb.methods`; the peak of the force into the track after
  a kink: compare it with F).

The track and the wheel follow the same sliders as every dashboard's (layers, m_NSM, m₀:
:func:`._controls.track_state`), and Q. The damping ratio is **illustrative**: the paper
has none, and without damping a continuous spectrum gives an infinite variance.

What does not depend on a slider is computed once: the profiles (one per spectrum and
band, cached, fixed seed), the speed grid. A speed change moves markers and redoes the
time-domain run; the speed sweeps are redone only when the track, the band or the defect
changes.
"""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import MaxNLocator
from matplotlib.patches import Rectangle
from scipy.integrate import cumulative_trapezoid

from .. import dynamics, irregularity, methods, units
from ..presets import CASE_STUDY
from ._base import Dashboard, Memo, choice, slider
from ._controls import fmt, layer_sliders, mass_sliders, speed_slider, track_state, wheel_load_slider

__all__ = [
    "RandomTrackDashboard",
    "PROFILE_LENGTH",
    "PROFILE_SPACING",
    "PROFILE_SEED",
    "SPEED_GRID_KMH",
    "BAND_POINTS",
    "DEFAULT_DAMPING",
]

#: Length of the random profiles. [m]
PROFILE_LENGTH = 1000.0
#: Their sample spacing: ≥ 10 samples per shortest wavelength (0.5 m). [m]
PROFILE_SPACING = 0.05
#: Seed of the profiles (same picture every run). [-]
PROFILE_SEED = 2024
#: Speeds of the sweep on the speed axes. [km/h]
SPEED_GRID_KMH = np.linspace(20.0, 400.0, 96)
#: Points of the band panel's σ-against-λ curves (log-spaced in Ω). [-]
BAND_POINTS = 801
#: Window of the profile and force pictures. [m]
WINDOW = 200.0
#: The histogram: bins over ±_HIST_SPAN σ.
_HIST_SPAN, _HIST_BINS = 4.5, 60
#: Damping ratio used by default: illustrative, the paper has none. [-]
DEFAULT_DAMPING = 0.1
#: Default spectrum: the case study is a high-speed line.
DEFAULT_SPECTRUM = "German low disturbance"
#: The band sliders: the short end up to this, the long end down to this. [m]
_BAND_SHORT_TOP, _BAND_LONG_BOTTOM = 10.0, 12.0  # apart, so that the band is never empty
_BAND_STEPS = (0.01, 0.5)  # [m]


def _default_wavelength(case) -> float:
    """The wavelength that gives the paper's n = T₁/T_n = 2.5 at 300 km/h on ``case``. [m]"""
    return float(2.5 * case.natural_period * units.kmh_to_ms(300.0))


def _grid_low(value, low, step):
    """The lower bound, raised by less than one step, that puts ``value`` on low + k·step
    (as :func:`._base.slider` does for a preset)."""
    offset = (value - low) % step
    return low + offset if 1e-9 * step < offset < step * (1 - 1e-9) else low


def _band_range(spectrum, which):
    """(low, high) of a band slider for a spectrum's valid band. [m]"""
    lo, hi = spectrum.wavelength_band
    return (lo, min(_BAND_SHORT_TOP, hi)) if which == "short" else (max(_BAND_LONG_BOTTOM, lo), hi)


class RandomTrackDashboard(Dashboard):
    """The wheel on a random profile: both forces, their histograms, σ against the band,
    and four methods against speed."""

    title = "Beyond the paper — the random rail surface and the engineers' methods"
    figsize = (11.0, 7.6)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self._profiles = Memo(size=8)
        self._sweep_key = None
        # Small caches of what the sliders do not change, keyed by what they depend on.
        self._responses, self._sigma_sweeps, self._dip_forces = Memo(), Memo(), Memo()
        spectrum = irregularity.SPECTRA[DEFAULT_SPECTRUM]
        short, long_ = _band_range(spectrum, "short"), _band_range(spectrum, "long")
        lo, hi = spectrum.wavelength_band
        self.controls = {
            "speed": speed_slider(300.0),
            "spectrum": choice("spectrum", list(irregularity.SPECTRA), DEFAULT_SPECTRUM),
            "lambda_min": slider("band: shortest λ_min [m]", lo, *short, _BAND_STEPS[0], ".2f"),
            "lambda_max": slider("band: longest λ_max [m]", hi, *long_, _BAND_STEPS[1], ".1f"),
            "damping": slider("damping ζ (illustrative) [-]", DEFAULT_DAMPING, 0.02, 0.5, 0.01, ".2f"),
            "Q": wheel_load_slider(case),
            **layer_sliders(case),
            **mass_sliders(case),
            "sagitta": slider("dip: sagitta α [mm]", 1.0, 0.1, 10.0, 0.1, ".1f"),
            "wavelength": slider("dip: wavelength λ [m]", round(_default_wavelength(case), 2),
                                 1.0, 60.0, 0.05, ".2f"),
            "quality": choice("Eisenmann track quality q", list(methods.EISENMANN_QUALITY), "very good"),
            "coverage": choice("coverage factor k_σ", [1, 2, 3], 3),
        }
        self._band_spectrum = DEFAULT_SPECTRUM
        super().__init__()

    # -- several controls at once: the spectrum first ----------------------------------------------
    def set(self, **values):
        """Set controls by name (as :meth:`Dashboard.set`: one update and redraw), a new spectrum
        first, so that the band sliders take its range before any band value given with it."""
        with self.batch():
            if "spectrum" in values:
                super().set(spectrum=values.pop("spectrum"))
                self._sync_band()
            super().set(**values)
        return self

    def _sync_band(self):
        """After a change of spectrum: the band sliders take its valid band as their range and
        its ends as their values (each spectrum starts on its whole valid band)."""
        name = self.controls["spectrum"].value
        if name == self._band_spectrum:
            return
        spectrum = irregularity.SPECTRA[name]
        holding, self._holding = self._holding, True
        try:
            for key, which, step in (("lambda_min", "short", _BAND_STEPS[0]), ("lambda_max", "long", _BAND_STEPS[1])):
                control = self.controls[key]
                low, high = _band_range(spectrum, which)
                value = low if which == "short" else high
                low = _grid_low(value, low, step)
                control.min, control.max = min(control.min, low), max(control.max, high)  # widen first
                control.value = value
                control.min, control.max = low, high
        finally:
            self._holding = holding
        self._band_spectrum = name

    # -- what the sliders mean, in SI ------------------------------------------------------------
    def state(self) -> dict:
        """The controls in SI units, plus the derived quantities the plots use."""
        self._sync_band()
        v = self.values()
        ts = track_state(v, self.case)
        zeta = float(v["damping"])
        spectrum = irregularity.SPECTRA[v["spectrum"]]
        lo, hi = spectrum.wavelength_band
        lam_min = min(max(v["lambda_min"], lo), hi)
        lam_max = min(max(v["lambda_max"], lam_min), hi)
        M = ts.m_nsm + ts.m_track
        return {
            "speed": units.kmh_to_ms(v["speed"]),
            "spectrum": spectrum,
            "band_wavelengths": (lam_min, lam_max),
            "band": (2.0 * np.pi / lam_max, 2.0 * np.pi / lam_min),
            "sagitta": units.mm_to_m(v["sagitta"]),
            "wavelength": float(v["wavelength"]),
            "track": ts,
            "h": ts.h_track,
            "m_nsm": ts.m_nsm,
            "m_track": ts.m_track,
            "damping_ratio": zeta,
            "gamma": 2.0 * zeta * np.sqrt(ts.h_track * M),
            "q": methods.EISENMANN_QUALITY[v["quality"]],
            "coverage": int(v["coverage"]),
            "Q": units.kn_to_n(v["Q"]),
        }

    def profile(self, name: str | None = None, band=None) -> irregularity.Profile:
        """The (cached) random profile of a spectrum, by name, over a band (Ω_low, Ω_high)."""
        s = None
        if name is None or band is None:
            s = self.state()
        name = s["spectrum"].name if name is None else name
        band = s["band"] if band is None else band
        return self._profiles((name, band), lambda: irregularity.random_profile(
            irregularity.SPECTRA[name], PROFILE_LENGTH, PROFILE_SPACING, seed=PROFILE_SEED, band=band))

    # -- the figure, once ------------------------------------------------------------------------
    def build(self):
        grid = self.fig.add_gridspec(3, 3, height_ratios=(1, 1, 1.45), hspace=0.5, wspace=0.3,
                                     left=0.06, right=0.985, top=0.96, bottom=0.07)
        self.ax_profile = self.fig.add_subplot(grid[0, :])
        self.ax_load = self.fig.add_subplot(grid[1, :], sharex=self.ax_profile)
        self.ax_hist = self.fig.add_subplot(grid[2, 0])
        self.ax_band = self.fig.add_subplot(grid[2, 1])
        self.ax_speed = self.fig.add_subplot(grid[2, 2])
        self._n_window = int(round(WINDOW / PROFILE_SPACING))
        x = np.arange(self._n_window) * PROFILE_SPACING
        (self.profile_line,) = self.ax_profile.plot(x, 0 * x, color="0.25", lw=0.8)
        self.ax_profile.set_ylabel("η [mm]")
        # Titles at a fixed y = 1: left to itself, Matplotlib places each title again on every
        # draw, from the tick labels (a tenth of the cost of redrawing an axes).
        self.ax_profile.set_title("random vertical profile over the band (first 200 m of 1000 m)", fontsize=8,
                                  loc="left", y=1.0)
        (self.load_line,) = self.ax_load.plot(x, 0 * x, color="C1", lw=0.8, label="F")
        (self.contact_load_line,) = self.ax_load.plot(x, 0 * x, color="C4", lw=0.7, label="P")
        self.load_bands = [self.ax_load.axhline(0.0, color="C1", lw=0.9, ls=":") for _ in range(2)]
        self.contact_bands = [self.ax_load.axhline(0.0, color="C4", lw=0.9, ls=":") for _ in range(2)]
        self.ax_load.set_xlabel("x [m]")
        self.ax_load.set_ylabel("force [kN]")
        self.ax_load.set_xlim(0.0, WINDOW)
        self.ax_load.set_title("time domain: force into the track F = h·z + Γ·z' (orange), wheel–rail contact "
                               "force P (purple); dotted: ±k_σ·σ", fontsize=8, loc="left", y=1.0)

        # In units of σ (the frequency-domain σ of the read-out): the question this panel
        # answers is whether the time-domain force is Gaussian with that σ, and its axes then
        # stay put while the sliders change σ.
        edges = np.linspace(-_HIST_SPAN, _HIST_SPAN, _HIST_BINS + 1)
        self.hist = self.ax_hist.stairs(np.zeros(_HIST_BINS), edges, fill=True, color="C1", alpha=0.45)
        self.contact_hist = self.ax_hist.stairs(np.zeros(_HIST_BINS), edges, color="C4", lw=1.0)
        u = np.linspace(-_HIST_SPAN, _HIST_SPAN, 241)
        (self.gauss,) = self.ax_hist.plot(u, np.exp(-0.5 * u**2) / np.sqrt(2 * np.pi), color="k", lw=1.2)
        self.ax_hist.set_title("F/σ_F (filled), P/σ_P; black: Gaussian", fontsize=8, loc="left", y=1.0)
        styles = {1: ":", 2: "--", 3: "-"}
        self.sigma_lines = {
            (k, s): self.ax_hist.axvline(s * k, color="0.4", lw=0.8, ls=styles[k])
            for k in (1, 2, 3) for s in (-1, 1)
        }
        self.ax_hist.set_xlim(-_HIST_SPAN, _HIST_SPAN)
        self.ax_hist.set_xlabel("force / σ (frequency domain) [-]")
        self.ax_hist.set_ylabel("density [-]")

        ab = self.ax_band
        nan = np.full(BAND_POINTS, np.nan)
        (self.band_track,) = ab.plot(nan, nan, color="C1", lw=1.8, label="σ_F")
        (self.band_contact,) = ab.plot(nan, nan, color="C4", lw=1.8, label="σ_P")
        # The left-out wavelengths: full-height rectangles in data x, axes y (what axvspan makes
        # on Matplotlib ≥ 3.9; before, it made a polygon).
        self.band_short_shade, self.band_long_shade = (
            ab.add_patch(Rectangle((x0, 0.0), x0, 1.0, transform=ab.get_xaxis_transform(), color="0.85", zorder=0))
            for x0 in (0.1, 100.0))
        self.band_resonance = ab.axvline(1.0, color="k", lw=0.9, ls=":", label="V·T_n")
        (self.band_marks,) = ab.plot([], [], "o", color="0.2", ms=4)
        ab.set_xscale("log")
        ab.set_xlabel("band's short end λ [m] (grey: left out)")
        ab.set_ylabel("σ over [λ, λ_max] [kN]")
        ab.set_title("σ against the band", fontsize=8, loc="left", y=1.0)
        ab.legend(fontsize=6.5, loc="upper right")

        V = SPEED_GRID_KMH
        nan = np.full(V.size, np.nan)
        ax = self.ax_speed
        (self.sweep_defect,) = ax.plot(V, nan, color="C2", lw=1.8, label="isolated dip: F_max")
        (self.sweep_defect_contact,) = ax.plot(V, nan, color="C2", lw=1.2, ls="--", label="… P_max")
        (self.sweep_random,) = ax.plot(V, nan, color="C0", lw=1.8, label="random: k_σ·σ_F")
        (self.sweep_random_contact,) = ax.plot(V, nan, color="C0", lw=1.2, ls="--", label="… k_σ·σ_P")
        (self.sweep_eisenmann,) = ax.plot(V, nan, color="C3", lw=1.8, label="Eisenmann k_σ·q·χ·Q")
        (self.sweep_eisenmann_x,) = ax.plot(V, nan, color="C3", lw=1.0, ls=":", label="… > 200 km/h")
        (self.sweep_p2,) = ax.plot(V, nan, color="C5", lw=1.8, label="Jenkins P2 − P0")
        self.speed_marker = ax.axvline(300.0, color="0.4", lw=0.8)
        (self.speed_points,) = ax.plot([], [], "o", color="0.2", ms=4)
        ax.set_xlabel("speed [km/h]")
        ax.set_ylabel("dynamic increment [kN]")
        ax.legend(fontsize=5.8, loc="upper left", ncol=2, columnspacing=0.8, handlelength=1.6)
        ax.set_xlim(V[0], V[-1])
        # Fewer, smaller tick labels: text is most of the cost of a redraw.
        self.ax_profile.tick_params(labelbottom=False)
        for axis in (self.ax_profile, self.ax_load, self.ax_hist, self.ax_band, self.ax_speed):
            axis.tick_params(labelsize=7.5)
            if axis is not self.ax_band:
                axis.xaxis.set_major_locator(MaxNLocator(6))
            axis.yaxis.set_major_locator(MaxNLocator(4))
            axis.xaxis.label.set_size(8)
            axis.yaxis.label.set_size(8)

    def layout(self):
        """The grid of :meth:`build` is laid out by hand: nothing to do."""

    def animated_artists(self):
        return [self.profile_line, self.load_line, self.contact_load_line, *self.load_bands, *self.contact_bands,
                self.hist, self.contact_hist, self.band_track, self.band_contact, self.band_short_shade,
                self.band_long_shade, self.band_resonance, self.band_marks, self.sweep_defect,
                self.sweep_defect_contact, self.sweep_random, self.sweep_random_contact, self.sweep_eisenmann,
                self.sweep_eisenmann_x, self.sweep_p2, self.speed_marker, self.speed_points]

    # -- every change: artists only --------------------------------------------------------------
    def _track_args(self, s):
        return (s["h"], s["m_nsm"], s["m_track"], s["damping_ratio"])

    def compute(self) -> dict:
        """Everything the artists show, from the physics functions (used by the tests)."""
        s = self.state()
        p = self.profile(s["spectrum"].name, s["band"])
        track_args = self._track_args(s)
        # Flipping between spectra finds its earlier answers.
        key = (s["spectrum"].name, s["band"], s["speed"], *track_args)
        F, P, sigma, sigma_contact = self._responses(key, lambda: (
            *irregularity.force_increment(p.eta, PROFILE_SPACING, s["speed"], *track_args,
                                          force=("track", "contact")),
            irregularity.load_std(s["spectrum"], s["speed"], *track_args, band=s["band"]),
            irregularity.load_std(s["spectrum"], s["speed"], *track_args, band=s["band"], force="contact"),
        ))
        return {"state": s, "profile": p, "load": F, "contact_load": P, "sigma": sigma,
                "sigma_contact": sigma_contact,
                "design": irregularity.design_load_increment(sigma, s["coverage"]),
                "design_contact": irregularity.design_load_increment(sigma_contact, s["coverage"])}

    def band_curves(self, s: dict) -> dict:
        """σ_F and σ_P over [λ, λ_max] against the short end λ, on :data:`BAND_POINTS` λ from the
        spectrum's shortest valid wavelength to λ_max: the cumulative trapezoid of
        :func:`railnb.irregularity.load_density` in ln Ω on four times as many points, every
        fourth kept (relative error below 1e-4 against quadrature, tests). [m], [N]"""
        lo, hi = s["spectrum"].band
        omega = np.geomspace(s["band"][0], hi, 4 * (BAND_POINTS - 1) + 1)
        u = np.log(omega)
        out = {"wavelength": 2.0 * np.pi / omega[::4]}
        for force in irregularity.FORCES:
            density = irregularity.load_density(omega, s["spectrum"], s["speed"], *self._track_args(s), force)
            out[force] = np.sqrt(cumulative_trapezoid(density * omega, x=u, initial=0.0)[::4])
        return out

    def sweep(self, s: dict) -> dict:
        """The methods on :data:`SPEED_GRID_KMH` for the state ``s`` (SI). [N]

        Eisenmann's formula holds up to 200 km/h; beyond, it is kept apart as an
        extrapolation."""
        track_args = self._track_args(s)
        key = (s["spectrum"].name, s["band"], *track_args)
        V = units.kmh_to_ms(SPEED_GRID_KMH)
        # σ(V) depends on the spectrum, the band and the track, not on k_σ or the dip.
        sigma = self._sigma_sweeps(key, lambda: tuple(
            irregularity.load_std(s["spectrum"], V, *track_args, band=s["band"], force=force)
            for force in irregularity.FORCES))
        out = self._methods(s, V, sigma)
        eisenmann = out.pop("eisenmann")
        out["eisenmann"] = np.where(SPEED_GRID_KMH <= 200.0, eisenmann, np.nan)
        out["eisenmann_extrapolated"] = np.where(SPEED_GRID_KMH >= 200.0, eisenmann, np.nan)
        return out

    def _methods(self, s: dict, V, sigma=None) -> dict:
        """The isolated dip (both forces), the random track (k_σ·σ of both), Eisenmann and Jenkins
        P2 at speeds V. [N]

        ``sigma``: (σ_F, σ_P) at V, if already computed. [N]"""
        if sigma is None:
            sigma = tuple(irregularity.load_std(s["spectrum"], V, *self._track_args(s), band=s["band"], force=f)
                          for f in irregularity.FORCES)
        angle = methods.equivalent_dip_angle(s["sagitta"], s["wavelength"])
        dip = (V, s["wavelength"], s["sagitta"], s["h"], s["m_nsm"], s["m_track"])
        k = s["coverage"]
        # The isolated dip's forces (undamped) do not depend on the spectrum, its band, ζ or Q.
        key = (np.asarray(V).tobytes(), *dip[1:])
        defect, defect_contact = self._dip_forces(key, lambda: (
            dynamics.peak_track_force_increment(*dip), dynamics.peak_contact_force_increment(*dip)))
        return {
            "defect": defect,
            "defect_contact": defect_contact,
            "random": irregularity.design_load_increment(sigma[0], k),
            "random_contact": irregularity.design_load_increment(sigma[1], k),
            "eisenmann": k * s["q"] * methods.eisenmann_speed_factor(V, extrapolate=True) * s["Q"],
            "p2": methods.jenkins_p2(0.0, angle, V, s["m_nsm"], s["m_track"], s["h"], s["gamma"]),
        }

    _SWEEP_LINES = (("defect", "sweep_defect"), ("defect_contact", "sweep_defect_contact"),
                    ("random", "sweep_random"), ("random_contact", "sweep_random_contact"),
                    ("eisenmann", "sweep_eisenmann"), ("eisenmann_extrapolated", "sweep_eisenmann_x"),
                    ("p2", "sweep_p2"))

    def update(self):
        r = self.compute()
        s, p = r["state"], r["profile"]
        w = self._n_window
        self.profile_line.set_ydata(units.m_to_mm(p.eta[:w]))
        span = max(float(np.abs(units.m_to_mm(p.eta)).max()), 1e-6)
        self.fit_limits(self.ax_profile, -span, span)
        self.load_line.set_ydata(r["load"][:w] / 1e3)
        self.contact_load_line.set_ydata(r["contact_load"][:w] / 1e3)
        lim = max(float(np.abs(r["load"]).max()), float(np.abs(r["contact_load"]).max()),
                  3.0 * r["sigma"], 3.0 * r["sigma_contact"]) / 1e3
        self.fit_limits(self.ax_load, -lim, lim)
        for lines, value in ((self.load_bands, r["design"]), (self.contact_bands, r["design_contact"])):
            for line, sign in zip(lines, (-1, 1)):
                line.set_ydata([sign * value / 1e3] * 2)

        edges = self.hist.get_data().edges
        counts, _ = np.histogram(r["load"] / r["sigma"], bins=edges, density=True)
        contact_counts, _ = np.histogram(r["contact_load"] / r["sigma_contact"], bins=edges, density=True)
        self.hist.set_data(counts)
        self.contact_hist.set_data(contact_counts)
        # At least 0.55 tall (the Gaussian's peak is 0.40): a histogram a little peakier than
        # the Gaussian, as at low speed, fits without rescaling the axes.
        self.fit_limits(self.ax_hist, 0.0, max(float(counts.max()), float(contact_counts.max()), 0.55))

        band = self.band_curves(s)
        self._band = band
        self.band_track.set_data(band["wavelength"], band["track"] / 1e3)
        self.band_contact.set_data(band["wavelength"], band["contact"] / 1e3)
        lo, hi = s["spectrum"].wavelength_band
        lam_min, lam_max = s["band_wavelengths"]
        self._set_span(self.band_short_shade, lo, lam_min)
        self._set_span(self.band_long_shade, lam_max, hi)
        resonance = s["speed"] * s["track"].natural_period  # the wavelength the wheel resonates on [m]
        self.band_resonance.set_xdata([resonance] * 2)
        self.band_marks.set_data([lam_min] * 2, [r["sigma"] / 1e3, r["sigma_contact"] / 1e3])
        self.ax_band.set_xlim(lo, hi)
        self.fit_limits(self.ax_band, 0.0, max(float(band["track"][-1]), float(band["contact"][-1])) / 1e3)

        key = (s["spectrum"].name, s["band"], s["sagitta"], s["wavelength"], *self._track_args(s), s["q"],
               s["coverage"], s["Q"])
        if key != self._sweep_key:
            self._sweep = self.sweep(s)
            self._sweep_key = key
            for name, attribute in self._SWEEP_LINES:
                getattr(self, attribute).set_ydata(self._sweep[name] / 1e3)
            top = np.nanmax(np.concatenate([v for v in self._sweep.values()])) / 1e3
            self.fit_limits(self.ax_speed, 0.0, min(top, 3.0 * s["Q"] / 1e3))
        kmh = units.ms_to_kmh(s["speed"])
        self.speed_marker.set_xdata([kmh, kmh])
        here = self.at_speed(s, (r["sigma"], r["sigma_contact"]))
        self.speed_points.set_data([kmh] * len(here), [v / 1e3 for v in here.values()])
        self._readout(s, r, here, resonance)

    @staticmethod
    def _set_span(span, x0, x1):
        """Move a shade (a full-height rectangle) to [x0, x1] (empty when x1 ≤ x0)."""
        x1 = max(x1, x0)
        span.set_x(x0)
        span.set_width(x1 - x0)

    def export_table(self) -> dict:
        """The speed sweeps, the band curves and the histograms, ``{name: (unit, values)}`` (CSV)."""
        data = self.hist.get_data()
        table = {"speed": ("km/h", SPEED_GRID_KMH.copy())}
        for name, label in (("defect", "F_isolated_dip"), ("defect_contact", "P_isolated_dip"),
                            ("random", "F_random_k_sigma"), ("random_contact", "P_random_k_sigma"),
                            ("eisenmann", "eisenmann_wheel_load_increment"), ("p2", "jenkins_P2_minus_P0")):
            table[label] = ("kN", self._sweep[name] / 1e3)
        table["band_short_end"] = ("m", self._band["wavelength"])
        table["sigma_F_over_band"] = ("kN", self._band["track"] / 1e3)
        table["sigma_P_over_band"] = ("kN", self._band["contact"] / 1e3)
        table["histogram_edges_over_sigma"] = ("-", np.asarray(data.edges, dtype=float))
        table["histogram_density_F"] = ("-", np.asarray(data.values, dtype=float))
        table["histogram_density_P"] = ("-", np.asarray(self.contact_hist.get_data().values, dtype=float))
        return table

    def at_speed(self, s: dict, sigma=None) -> dict:
        """The methods at the current speed (``sigma``: (σ_F, σ_P) there, if known). [N]"""
        return self._methods(s, s["speed"], sigma)

    def _readout(self, s, r, here, resonance):
        ts = s["track"]
        n = s["wavelength"] / s["speed"] / ts.natural_period
        k = s["coverage"]
        kn = lambda v: f"{v / 1e3:.1f} kN ({100 * v / s['Q']:.1f} % of Q)"
        sigma_time = float(np.std(r["load"]))
        sigma_time_contact = float(np.std(r["contact_load"]))
        lam_min, lam_max = s["band_wavelengths"]
        lo, hi = s["spectrum"].wavelength_band
        self.show_readout([
            ("band kept (valid band)", f"{lam_min:.3g}–{lam_max:.4g} m ({lo:.4g}–{hi:.4g} m)"),
            ("profile σ_η over the band",
             f"{units.m_to_mm(np.sqrt(irregularity.profile_variance(s['spectrum'], s['band']))):.2f} mm"),
            ("σ_F, frequency / time domain", f"{kn(r['sigma'])} / {sigma_time / 1e3:.1f} kN"),
            ("σ_P, frequency / time domain", f"{kn(r['sigma_contact'])} / {sigma_time_contact / 1e3:.1f} kN"),
            (f"random track k_σ·σ_F, k_σ·σ_P ({100 * irregularity.confidence(k):.1f} %)",
             f"{here['random'] / 1e3:.1f} kN, {here['random_contact'] / 1e3:.1f} kN"),
            ("isolated dip F_max, P_max (ζ = 0)",
             f"{here['defect'] / 1e3:.1f} kN, {here['defect_contact'] / 1e3:.1f} kN"),
            (f"Eisenmann {k}·q·χ(V)·Q (wheel load)", kn(here["eisenmann"])),
            ("Jenkins P2 − P0 (into the track)", kn(here["p2"])),
            ("n = T₁/T_n of the dip", f"{n:.3f}"),
            ("resonance wavelength V·T_n", fmt(resonance, "m")),
            ("h_TRACK, m_TRACK, T_n", f"{fmt(units.n_per_m_to_kn_per_mm(ts.h_track), 'kN/mm')}, "
                                      f"{fmt(units.kg_to_tonne(ts.m_track), 't')}, "
                                      f"{fmt(ts.natural_period * 1e3, 'ms')}"),
            ("Γ = 2ζ√(h_TRACK M)", fmt(s["gamma"] / 1e3, "kN·s/m")),
        ])
        notes = []
        if units.ms_to_kmh(s["speed"]) > 200.0:
            notes.append("Eisenmann's formula is defined up to 200 km/h; beyond it is extrapolated.")
        if not 0.5 <= n <= 2.0:
            notes.append(f"n = {n:.2f}: the dip-angle mapping of P2 is poor outside 0.5 ≤ n ≤ 2.")
        if not lam_min <= resonance <= lam_max:
            notes.append(f"The band {lam_min:.3g}–{lam_max:.4g} m leaves out λ = V·T_n = {resonance:.2f} m, the "
                         "wavelength the wheel resonates on: σ here is what the band keeps, not the track's.")
        gap = sigma_time / r["sigma"] - 1.0
        if abs(gap) > 0.1:
            notes.append(
                f"The time-domain σ_F is {100 * gap:+.0f} % off the spectral one: the time domain "
                f"takes the profile linear between samples {100 * PROFILE_SPACING:.0f} cm apart, and at "
                f"this speed they pass only {resonance / PROFILE_SPACING:.1f} times per natural period "
                "T_n, so the wheel feels the kinks at the samples (a piecewise-linear profile's curvature "
                "comes in impulses), which make its response there smaller than the smooth "
                "profile's. The histogram is then narrower than the Gaussian."
                if resonance < 10 * PROFILE_SPACING else
                f"The time-domain σ_F is {100 * gap:+.0f} % off the spectral one: 1000 m of one "
                "random profile is a finite sample of the spectrum."
            )
        self.warn(" ".join(notes))
