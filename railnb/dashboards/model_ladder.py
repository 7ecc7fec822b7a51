"""Where the paper's model holds: three models of one track side by side (notebook 09).

For the track of the layer and mass sliders, the wheel of the mass, load and suspension
sliders, and the speed and dip of the defect sliders:

1. **the paper's model** (Sections 3–4): the unsprung mass on the track's participating mass
   and stiffness, with the damping of the same track's pads and ballast
   (:func:`railnb.model_comparison.equivalent_one_dof`). Its wheel–rail **contact force**
   Q + P, P = h·z + Γż + m_TRACK·z̈ (:func:`~railnb.model_comparison.one_dof_contact_force`),
   and its **force into the track** Q + F, F = h·z + Γż (``one_dof_track_force``), and of
   that the share Ā·(Q + F) on the sleeper under the wheel (Eq. 2). Closed form: redrawn on
   every slider move.
2. **a constant load moving on an infinite rail on a Winkler foundation**
   (:mod:`railnb.winkler`; k = ρ_total/ℓ, the rail with its sleepers' mass spread along it,
   m₀ = m_r + m_s/ℓ, the same damping per metre of rail as the paper's model has under the
   wheel, c = Γ·Ā/ℓ): the rail's deflection under the load and its largest deflection, over
   the static one, against V/c_cr — c_cr the **track critical speed** of the beam on its
   foundation (:attr:`railnb.interaction.DiscreteTrack.critical_speed`), not the defect
   resonance speed. Closed form: live.
3. **the wheel on a rail on discrete sleepers with Hertz contact** (:mod:`railnb.interaction`,
   the track of :meth:`~railnb.interaction.DiscreteTrack.from_case`): its contact force,
   exactly 0 while the wheel is in the air, and the force on the rail seat of the sleeper
   nearest the wheel. A time-domain run of about a second: recomputed when the sliders
   come to rest.

How the beam model follows the sliders
--------------------------------------
ipywidgets does not tell the kernel when a slider is released: while it is dragged the
browser sends every value, and at the release nothing more. So a release is taken to be
what it looks like from the kernel: no control has moved for :data:`RELEASE_DELAY`
seconds (a timer on the kernel's event loop, re-armed by every move). Then the beam
model's two runs — over the dip, and on a perfect rail, the reference its increment is
measured from — go to two worker processes (:data:`WORKERS`, started on first use, at a
lower priority than the kernel: :data:`._ladder_runs.NICENESS`), so that the kernel keeps
redrawing the paper's curve while they run. That machinery is the dashboards' shared one,
:class:`._background.Background` and its pool (the runs themselves:
:func:`._ladder_runs.compute`, both at once: ``fan_out``). Meanwhile
:attr:`ModelLadderDashboard.beam_status` says so and the beam curves are drawn faint;
a result for settings that have moved on is dropped, and the settings shown when the
sliders next rest are computed. Without a running event loop (a script, the tests)
nothing is scheduled and :meth:`ModelLadderDashboard.compute_beam` computes in this
process; notebook cells call it too, to read the beam model at the settings they set.

The map
-------
The map of the ratio of the paper's peak contact-force increment to the beam model's over
wavelength × speed is data, in the core: :func:`railnb.model_comparison.compute_increment_map`
computes it (in parallel), ``scripts/increment_map.py`` writes it to
``railnb/data/increment_map.csv`` (:func:`railnb.model_comparison.write_increment_map`, a CSV
with a row of units, shipped as package data: :data:`railnb.model_comparison.MAP_FILE`), which
notebook 09 reads (:func:`railnb.model_comparison.read_increment_map`), draws here
(:func:`plot_increment_map`, the ±10 % region outlined) and puts into words
(:func:`railnb.model_comparison.trusted_wavelengths`); the verdict reads its border
(:func:`railnb.model_comparison.paper_model_border`).
"""

from __future__ import annotations

import dataclasses
import math
from functools import cached_property

import ipywidgets as widgets
import numpy as np
from matplotlib.collections import PolyCollection

from .. import design, interaction, model_comparison, track, units, winkler
from ..presets import CASE_STUDY, LAYER_NAMES
from . import _background, _ladder_runs
from ._background import Background
from ._base import Dashboard, Memo, slider
from ._controls import defect_sliders, fmt, layer_sliders, m_nsm_slider, wheel_load_slider

__all__ = [
    "ModelLadderDashboard",
    "BeamResult",
    "RELEASE_DELAY",
    "WORKERS",
    "WINKLER_SPEED_RATIO",
    "WINKLER_FAMILY",
    "SHOWN_BEFORE",
    "AFTER",
    "plot_increment_map",
    "plot_contact_loss",
    "plot_dipped_joint",
    "plot_sleeper_ripple",
]

#: Seconds without a slider move after which the sliders count as released: the dashboards'
#: :data:`._background.RELEASE_DELAY`. [s]
RELEASE_DELAY = _background.RELEASE_DELAY
#: Worker processes for the beam model's two runs (the dip, the perfect rail): the dashboards'
#: shared pool, :data:`._background.WORKERS`. [-]
WORKERS = _background.WORKERS
#: V/c_cr on the Winkler panel's axis. [-]
WINKLER_SPEED_RATIO = np.linspace(0.0, 1.5, 301)
#: Damping ratios of the fixed family of the Winkler panel (Frýba's figure). [-]
WINKLER_FAMILY = (0.05, 0.1, 0.3)
#: How much of the run-in is shown before the dip, and how far the runs go after it. [m]
SHOWN_BEFORE, AFTER = 1.0, 3.0
#: Points of the paper's curves before, on and after the dip. [-]
_POINTS = (60, 600, 240)

_FLIGHT = "#f4c2c2"


#: The beam model at one setting (:func:`._ladder_runs.compute`).
BeamResult = _ladder_runs.BeamResult


def _faint(text):
    """A read-out value of the beam model's last result, shown while it is out of date."""
    return f"<span class='railnb-last-result' style='opacity:0.45' title='the last result'>{text}</span>"


def _flights(run):
    """(s at lift-off, s at landing) of each loss of contact of ``run``, a flight still on at the
    run's end closed there. [m]"""
    return [(a, run.s[-1] if math.isnan(b) else b) for a, b in run.flights]


# ------------------------------------------------------------------------------------------
# The dashboard
# ------------------------------------------------------------------------------------------


#: The tooltip of c₁ and m₁ while the primary spring k₁ is 0 (they are disabled then).
SUSPENSION_OFF = "acts only with a primary spring: set k₁ above 0 first"


class ModelLadderDashboard(Dashboard):
    """The paper's model, the Winkler rail and the beam on discrete sleepers, for one case.

    Left, against the wheel's position x from the dip's start (the dip's shape in grey): top,
    the wheel–rail contact force of the paper's model (blue) and of the beam model (red;
    pink where the wheel is in the air), and the paper's force into the track (blue,
    dashed); bottom, the force on the sleeper under the wheel: the paper's Ā·(Q + F)
    (blue) and the beam model's rail-seat force of the nearest sleeper (red, dots where
    the wheel is right above a sleeper). Right: the Winkler rail's deflection under the
    moving load (solid) and its largest deflection (dashed) over the static one against
    V/c_cr, for this track's damping (black) and for a fixed family (grey); the paper's
    model keeps Q/h_TRACK at every speed (blue); the beam model's mean deflection under
    the wheel on the perfect rail (red dot); the sliders' speed range (band) and speed
    (line).

    The beam model is recomputed when the sliders come to rest (module docstring);
    :attr:`beam_status` says whether it is up to date, waiting or computing.

    Parameters
    ----------
    case : railnb.presets.CaseStudy, optional
        The rail (E, J, rail preset), sleeper spacing and the sliders' starting values.
    release_delay : float, optional
        :data:`RELEASE_DELAY`. [s]
    background : bool, optional
        Compute the beam model in worker processes when the sliders rest (in a running
        event loop); False: only on :meth:`compute_beam`.
    """

    title = "Where the paper's model holds — three models of one track"
    figsize = (12.0, 7.0)

    def __init__(self, case=CASE_STUDY, *, release_delay=RELEASE_DELAY, background=True):
        self.case = case
        self.release_delay = float(release_delay)
        rail = interaction.DiscreteTrack.from_case(case).rail_mass
        self.controls = {
            **defect_sliders(),
            **layer_sliders(case),
            "m_nsm": m_nsm_slider(case),
            # m₀ above the rail's own mass: the rest is the sleeper's share (from_case)
            "m0": slider("track mass m₀ [kg/m]", case.m0, math.ceil(rail) + 5.0, 1000.0, 1.0, ".0f"),
            "Q": wheel_load_slider(case),
            "k1": slider("primary spring k₁ [MN/m]", 0.0, 0.0, 4.0, 0.05, ".2f",
                         tooltip="0: no primary suspension, as in the paper"),
            "c1": slider("primary damper c₁ [kN·s/m]", 10.0, 0.0, 50.0, 0.5, ".1f"),
            "m1": slider("sprung mass m₁ [t]", 1.0, 0.1, 4.0, 0.05, ".2f"),
        }
        self.beam_status = widgets.HTML()
        self.beam_status.add_class("railnb-beam-status")
        #: Wall time of every beam recompute shown. [s]
        self.beam_timings: list[float] = []
        #: When the beam model is computed, and where: the dashboards' shared machinery, both runs
        #: at once in its worker processes (``fan_out``).
        self.background = Background(_ladder_runs.compute, self._accept_beam, self._show_status,
                                     delay=self.release_delay, background=background, fan_out=True)
        # the last track, job and Winkler curves, by what they depend on
        self._tracks, self._jobs, self._winkler = Memo(size=1), Memo(size=1), Memo(size=1)
        self._beam_drawn = None  # (the result drawn, whether it was current)
        self.beam = self.comparison = None
        job = self.job()
        self._set_beam(_ladder_runs.compute(job))  # before the figure: its first draw shows it
        self.background.key = job
        super().__init__()
        self._show_suspension_controls()
        self.background.moved(job, (job,))  # current: the status line says so

    # -- the case -------------------------------------------------------------------------
    def track(self):
        """The :class:`~railnb.interaction.DiscreteTrack` of the layer and m₀ sliders."""
        v = self.values()
        layers = tuple(float(units.kn_per_mm_to_n_per_m(v[name])) for name in LAYER_NAMES)
        return self._tracks((layers, v["m0"]), lambda: interaction.DiscreteTrack.from_case(
            dataclasses.replace(self.case, layers=layers, m0=v["m0"])))

    def wheel(self):
        """The :class:`~railnb.interaction.Wheel` of the mass, load and suspension sliders."""
        v = self.values()
        mass, load = units.tonne_to_kg(v["m_nsm"]), units.kn_to_n(v["Q"])
        if v["k1"] <= 0:
            return interaction.Wheel(mass, load)
        return interaction.Wheel(mass, load, suspension_stiffness=v["k1"] * 1e6,
                                 suspension_damping=v["c1"] * 1e3, sprung_mass=units.tonne_to_kg(v["m1"]))

    def job(self):
        """What the beam model is asked at the sliders' settings (the key of what is shown)."""
        v = self.values()
        return self._jobs(tuple(v.values()), lambda: _ladder_runs.BeamJob(
            _ladder_runs.track_keywords(self.track()), _ladder_runs.wheel_keywords(self.wheel()),
            float(units.kmh_to_ms(v["speed"])), float(v["wavelength"]),
            float(units.mm_to_m(v["sagitta"])), AFTER))

    def state(self):
        """Everything drawn and read out, in SI (the paper's model and the Winkler rail)."""
        v = self.values()
        t, w = self.track(), self.wheel()
        one = model_comparison.equivalent_one_dof(t, w)
        V, lam, alpha, Q = (float(units.kmh_to_ms(v["speed"])), float(v["wavelength"]),
                            float(units.mm_to_m(v["sagitta"])), w.load)
        s = np.concatenate([np.linspace(-SHOWN_BEFORE, 0.0, _POINTS[0], endpoint=False),
                            np.linspace(0.0, lam, _POINTS[1]),
                            np.linspace(lam, lam + AFTER, _POINTS[2] + 1)[1:]])
        s[_POINTS[0] + _POINTS[1]] = np.nextafter(lam, np.inf)  # just after the dip: the jump
        P = model_comparison.one_dof_contact_force(one, V, lam, alpha, s)
        F = model_comparison.one_dof_track_force(one, V, lam, alpha, s)
        reaction = float(track.static_reaction_ratio(t.E, t.J, t.rho_total, t.spacing))  # Ā, Eq. (2)
        k = t.rho_total / t.spacing  # Winkler modulus per metre of rail
        c = one.damping * reaction / t.spacing  # the same damping per metre of rail: c_eq = Γ·Ā per seat
        m = t.smeared_mass  # the rail and its sleepers per metre, m₀: the track critical speed's mass
        c_cr = t.critical_speed
        zeta_w = c / (2 * math.sqrt(k * m))
        rail = (t.E, t.J, m, k, c)
        w_static = winkler.deflection(0.0, 0.0, 1.0, *rail)
        under, peak = self._winkler(zeta_w, lambda: (  # the curves over V/c_cr depend on ζ_W alone
            winkler.deflection(0.0, WINKLER_SPEED_RATIO * c_cr, 1.0, *rail) / w_static,
            winkler.dynamic_amplification(WINKLER_SPEED_RATIO, zeta_w)))
        return {
            "values": v, "track": t, "wheel": w, "one_dof": one, "speed": V, "wavelength": lam,
            "sagitta": alpha, "load": Q, "n": lam / (V * one.natural_period), "s": s,
            "contact": Q + P, "track_force": Q + F,
            # R = Ā·(load on the track), Eq. (2) (design.sleeper_reaction, which refuses the
            # negative loads the linear model reaches where a real wheel would lift off)
            "sleeper": reaction * (Q + F), "reaction_ratio": reaction,
            "winkler_damping": c, "winkler_damping_ratio": zeta_w, "critical_speed": c_cr,
            "speed_ratio": V / c_cr, "winkler_under": under, "winkler_peak": peak,
            "winkler_at_speed": float(winkler.deflection(0.0, V, 1.0, *rail) / w_static),
            "slider_speeds": units.kmh_to_ms(np.array([self.controls["speed"].min,
                                                        self.controls["speed"].max])) / c_cr,
        }

    # -- the beam model -------------------------------------------------------------------
    def beam_is_current(self) -> bool:
        """Whether :attr:`beam` is for the sliders' present settings."""
        return self.beam is not None and self.beam.job == self.job()

    def beam_comparison(self, beam=None):
        """The beam model's numbers beside the paper's, as :func:`model_comparison.increment_ratio`
        computes them (window 0 ≤ s ≤ λ + after; the increment from the perfect rail's run,
        and from Q); None if the model refused the settings. For :attr:`beam` it is
        :attr:`comparison`, computed once per result."""
        beam = beam or self.beam
        if beam is None or beam.dip is None:
            return None
        job, dip, flat = beam.job, beam.dip, beam.flat
        n = min(dip.s.size, flat.s.size)  # the dip's run goes on where its wheel had not landed
        s, contact = dip.s[:n], dip.contact_force[:n]
        window = (s >= 0) & (s <= job.wavelength + job.after)
        one = model_comparison.equivalent_one_dof(interaction.DiscreteTrack(**dict(job.track)),
                                                  interaction.Wheel(**dict(job.wheel)))
        paper = float(model_comparison.one_dof_contact_force(one, job.speed, job.wavelength, job.sagitta,
                                                             s[window]).max())
        from_flat = float((contact - flat.contact_force[:n])[window].max())
        from_load = float((contact - dip.load)[window].max())
        mean_deflection = float(np.mean(flat.rail_deflection))
        return {
            "paper": paper, "beam": from_flat, "beam_from_load": from_load,
            "ratio": paper / from_flat if from_flat > 0 else float("nan"),
            "ratio_from_load": paper / from_load if from_load > 0 else float("nan"),
            "lost_contact": bool(dip.lost_contact.any()),
            "flight": float(dip.lost_contact.sum() * dip.speed * dip.time_step),
            "landing": max(dip.landing_forces) if dip.landing_forces else float("nan"),
            "rail_seat_max": float(dip.rail_seat_force[:n][window].max()),
            "ripple": float(np.ptp(flat.contact_force[flat.s < 0])),
            "deflection_ratio": mean_deflection / interaction.DiscreteTrack(**dict(job.track)).smeared_deflection(
                dip.load),
        }

    def compute_beam(self, workers=False):
        """Compute the beam model at the present settings now, show it, and return :attr:`beam`.

        In this process, one run after the other; or, with ``workers=True``, both at once in
        the worker processes that a release uses (started on first use), this process waiting
        for them. Cancels a pending scheduled recompute; does nothing if :attr:`beam` is current.
        """
        job = self.job()
        self.background.compute_now(job, (job,), workers=workers)
        return self.beam

    async def settled(self, timeout=120.0):
        """Wait (in a running event loop) until the beam model shows the present settings.

        For scripts and tests that run their own event loop. In a notebook cell call
        :meth:`compute_beam` instead: with JupyterLab 4.6 and ipykernel 7.4 a cell's top-level
        ``await`` was seen to stop the widgets' messages reaching the kernel afterwards.
        """
        await self.background.settled(timeout)
        return self.beam

    def _show_suspension_controls(self):
        """The damper c₁ and the sprung mass m₁ sit above the primary spring: while k₁ is 0 they act
        on nothing, so they are disabled, and their tooltip says why."""
        off = self.controls["k1"].value <= 0
        for name in ("c1", "m1"):
            self.controls[name].disabled = off
            self.controls[name].tooltip = SUSPENSION_OFF if off else ""

    def after_update(self):
        """After each move (under the lock): c₁ and m₁ enabled with k₁; the beam model is current,
        or scheduled for the release."""
        self._show_suspension_controls()
        job = self.job()
        self.background.moved(job, (job,))

    def _set_beam(self, result):
        self.beam = result
        self.comparison = self.beam_comparison(result)
        self.beam_timings.append(result.seconds)

    def _accept_beam(self, job, result, seconds):
        """Show the beam model's ``result`` for ``job`` (the background's accept, under the lock: it
        draws): the beam curves, the read-out, the limits; redraw what changed."""
        if not isinstance(result, BeamResult):  # the work itself failed: shown, never swallowed
            result = BeamResult(job, None, None, seconds, f"{type(result).__name__}: {result}")
        with self.lock:
            self._set_beam(result)
            before = self._limits()
            self.update()
            self._redraw_changed(before)

    def _show_status(self, what=None):
        """The status line: ``what`` is the background's state; "current" (or None) is told apart
        from "refused" and "stale" by the result shown."""
        if what in (None, "current"):
            if self.beam is not None and self.beam.error and self.beam_is_current():
                what = "refused"
            else:
                what = "current" if self.beam_is_current() else "stale"
        b = self.beam
        text = {
            "current": f"✓ beam model up to date: computed in {b.seconds:.2f} s" if b else "",
            "refused": f"⚠ the beam model refuses these settings: {b.error}" if b else "",
            "waiting": "… beam model: waiting for the sliders to come to rest (faint: the last result)",
            "computing": "⏳ computing the beam model… (faint: the last result; the paper's curve follows live)",
            "stale": "beam model out of date (no event loop schedules it here: call compute_beam())",
        }[what]
        colour = {"current": "#1a7f37", "refused": "#a15c00"}.get(what, "#8a6d00")
        self.beam_state = what
        self.beam_status.value = f'<div style="color:{colour};font-weight:bold">{text}</div>'

    # -- the figure -----------------------------------------------------------------------
    def build(self):
        grid = self.fig.add_gridspec(2, 2, width_ratios=[1.55, 1.0], height_ratios=[1.25, 1.0])
        self.ax = self.fig.add_subplot(grid[0, 0])
        self.sleeper_ax = self.fig.add_subplot(grid[1, 0], sharex=self.ax)
        self.winkler_ax = self.fig.add_subplot(grid[:, 1])
        ax, sa, wa = self.ax, self.sleeper_ax, self.winkler_ax
        # the dip's shape along the bottom of the top axes (not to scale), its ends below
        (self.dip_line,) = ax.plot([np.nan], [np.nan], color="0.55", lw=1.2,
                                   transform=ax.get_xaxis_transform(), label="the dip η(x) (shape)")
        # the dip's two ends, full height: where it starts (0) and ends (λ)
        self.dip_ends = [sa.axvline(0.0, ls=":", color="0.55", lw=1.0) for _ in range(2)]
        nan = np.full(2, np.nan)
        # the beam model's flights, full height: one rectangle per flight (a PolyCollection,
        # whose vertices every Matplotlib from 3.8 lets one set)
        self.flight = PolyCollection([], facecolors=_FLIGHT, edgecolors="none", zorder=0.5,
                                     transform=ax.get_xaxis_transform(), label="beam: wheel in the air (P = 0)")
        ax.add_collection(self.flight, autolim=False)
        (self.beam_contact,) = ax.plot(nan, nan, color="C3", lw=1.4, label="beam model: contact force")
        (self.paper_contact,) = ax.plot(nan, nan, color="C0", lw=2.0,
                                        label="paper: contact force Q + h·z + Γż + m_TRACK·z̈")
        (self.paper_track,) = ax.plot(nan, nan, "--", color="C0", lw=1.3,
                                      label="paper: force into the track Q + h·z + Γż")
        ax.set_ylabel("force [kN]")
        ax.set_title("contact force Q + P and force into the track Q + F", fontsize="medium")
        # one column: in two, at a laptop's width with the file browser open, it reached past the axes
        ax.legend(loc="upper left", fontsize="x-small", framealpha=0.9)
        ax.tick_params(labelbottom=False)

        (self.beam_seat,) = sa.plot(nan, nan, color="C3", lw=1.2,
                                    label="beam: rail seat of the nearest sleeper")
        (self.beam_seat_dots,) = sa.plot(nan, nan, "o", color="C3", ms=3.5,
                                         label="beam: wheel above a sleeper")
        (self.paper_seat,) = sa.plot(nan, nan, color="C0", lw=2.0, label="paper: Ā·(Q + F), Eq. (2)")
        sa.set_xlabel("wheel position x from the dip's start [m]")
        sa.set_ylabel("force [kN]")
        sa.set_title("force on the sleeper under the wheel", fontsize="medium")
        sa.legend(loc="upper left", fontsize="x-small", framealpha=0.9, ncol=2)

        v = WINKLER_SPEED_RATIO
        for zeta in WINKLER_FAMILY:
            wa.plot(v, winkler.dynamic_amplification(v, zeta), color="0.7", lw=0.9)
            wa.annotate(f"ζ_W = {zeta:g}", (1.0, float(winkler.dynamic_amplification(1.0, zeta))),
                        xytext=(4, 0), textcoords="offset points", fontsize="x-small", color="0.45",
                        va="center")
        # the sliders' speed range, as a bar along the bottom (a line: cheaper to blit than a patch)
        (self.speed_band,) = wa.plot([0.0, 0.1], [0.012, 0.012], color="C0", alpha=0.35, lw=7,
                                     solid_capstyle="butt", transform=wa.get_xaxis_transform(),
                                     label="the speed slider's range")
        self.speed_line = wa.axvline(0.0, color="C0", lw=1.2)
        wa.axhline(1.0, color="C0", lw=2.0, label="paper: Q/h_TRACK at every V")
        (self.winkler_under,) = wa.plot(v, 0 * v, color="k", lw=1.8, label="Winkler: under the load")
        (self.winkler_peak,) = wa.plot(v, 0 * v, "--", color="k", lw=1.3, label="Winkler: largest")
        (self.beam_deflection,) = wa.plot([np.nan], [np.nan], "o", color="C3", ms=7,
                                          label="beam: mean under the wheel, perfect rail")
        wa.set_xlim(v[0], v[-1])
        wa.set_ylim(0.0, 5.0)  # room above ζ_W = 0.05's peak (3.8) for the legend
        wa.set_xlabel("V / c_cr (c_cr: the track critical speed)")
        wa.set_ylabel("rail deflection / static")
        wa.set_title("a load moving on the Winkler rail", fontsize="medium")
        wa.legend(loc="upper left", fontsize="x-small", framealpha=0.9)

    def layout(self):
        self.fig.tight_layout(h_pad=0.6, w_pad=1.0)

    def animated_artists(self):
        # The beam model's curves too, although they change only with a result (and between
        # current and faint): static, they would need the whole figure drawn again on the first
        # key step after every rest, many times a blit's cost (`python -m benchmarks.model_ladder`:
        # benchmarks/results/model_ladder.md, full_draw against blit_only).
        return [self.flight, self.beam_contact, self.beam_seat, self.beam_seat_dots,
                self.dip_line, *self.dip_ends, self.paper_contact, self.paper_track, self.paper_seat, self.speed_band,
                self.speed_line,
                self.winkler_under, self.winkler_peak, self.beam_deflection]

    def update(self):
        st = self.state()
        lam, s = st["wavelength"], st["s"]
        shape = np.where((s >= 0) & (s <= lam), 0.5 * (1 - np.cos(2 * np.pi * s / lam)), 0.0)  # η/α
        self.dip_line.set_data(s, 0.17 - 0.14 * shape)
        for end, x in zip(self.dip_ends, (0.0, lam)):
            end.set_xdata([x, x])
        self.paper_contact.set_data(s, st["contact"] / 1e3)
        self.paper_track.set_data(s, st["track_force"] / 1e3)
        self.paper_seat.set_data(s, st["sleeper"] / 1e3)
        # x from 1 m before the dip to 3 m after it, with hysteresis: a wavelength move then
        # mostly blits (a change of the limits draws the whole figure)
        self.fit_limits(self.ax, -SHOWN_BEFORE, lam + AFTER, axis="x", pad=0.0, slack=0.6, headroom=0.3)

        beam, current = self.beam, self.beam_is_current()
        cmp = self.comparison if current else None
        forces, seats = [st["contact"], st["track_force"]], [st["sleeper"]]
        self._draw_beam(beam, current)
        if current and beam.dip is not None:
            d = beam.dip
            shown = (d.s >= -SHOWN_BEFORE) & (d.s <= lam + AFTER)
            forces.append(d.contact_force[shown])
            seats.append(d.rail_seat_force[shown])
        for axes, data, room in ((self.ax, forces, 0.75), (self.sleeper_ax, seats, 0.45)):
            low = min(float(np.min(f)) for f in data) / 1e3
            high = max(float(np.max(f)) for f in data) / 1e3
            low -= 0.25 * room * (high - low)  # room for the dip's shape below, the legend above
            self.fit_limits(axes, low, high + room * (high - low), slack=0.25)

        self.speed_band.set_xdata(st["slider_speeds"])
        self.speed_line.set_xdata([st["speed_ratio"]] * 2)
        self.winkler_under.set_ydata(st["winkler_under"])
        self.winkler_peak.set_ydata(st["winkler_peak"])
        if cmp is not None:
            self.beam_deflection.set_data([st["speed_ratio"]], [cmp["deflection_ratio"]])
        else:
            self.beam_deflection.set_data([], [])  # no current result: nothing to show
        self._warn(st, cmp)
        self._readout(st, cmp)

    def _draw_beam(self, beam, current):
        """Put the beam model's result into its curves, full or faint; only when that changes."""
        if self._beam_drawn == (beam, current):
            return
        self._beam_drawn = (beam, current)
        if beam is not None and beam.dip is not None:
            d = beam.dip
            self.beam_contact.set_data(d.s, d.contact_force / 1e3)
            self.flight.set_verts([[(a, 0.0), (b, 0.0), (b, 1.0), (a, 1.0)] for a, b in _flights(d)])
            self.beam_seat.set_data(d.s, d.rail_seat_force / 1e3)
            inside = d.sleepers[(d.sleepers >= d.s[0]) & (d.sleepers <= d.s[-1])]
            self.beam_seat_dots.set_data(inside, np.interp(inside, d.s, d.rail_seat_force) / 1e3)
        else:
            for line in (self.beam_contact, self.beam_seat, self.beam_seat_dots):
                line.set_data([], [])
            self.flight.set_verts([])
        alpha = 1.0 if current else 0.3
        for line in (self.beam_contact, self.beam_seat, self.beam_seat_dots):
            line.set_alpha(alpha)
        self.flight.set_alpha(0.8 * alpha)

    def _warn(self, st, cmp):
        texts = []
        if float(np.min(st["contact"])) < 0:
            texts.append("the paper's contact force falls below zero: its wheel would need the rail to pull "
                         "it down — a real wheel leaves the rail")
        if cmp is not None and cmp["lost_contact"]:
            texts.append(f"in the beam model the wheel flies {cmp['flight'] * 1e3:.0f} mm in all and lands "
                         f"with {cmp['landing'] / 1e3:.0f} kN")
        if self.beam is not None and self.beam.error and self.beam_is_current():
            texts.append("the beam model refuses these settings (see above)")
        text = "; ".join(texts)
        self.warn(text[:1].upper() + text[1:] + "." if text else "")

    def _readout(self, st, cmp):
        one, w = st["one_dof"], st["wheel"]
        rows = [
            ("n = λ/(V T_n); f₁ = V/λ", f"{fmt(st['n'], '', 5)}; {fmt(st['speed'] / st['wavelength'], 'Hz')}"),
            ("h_TRACK; m_TRACK", f"{fmt(units.n_per_m_to_kn_per_mm(one.h_track), 'kN/mm')}; "
                                 f"{fmt(units.kg_to_tonne(one.m_track), 't')}"),
            ("T_n; ζ (pads, ballast)", f"{fmt(one.natural_period * 1e3, 'ms')}; {fmt(one.damping_ratio, '', 3)}"),
            ("Hertz k_H; k_H/h_TRACK", f"{fmt(units.n_per_m_to_kn_per_mm(w.contact_stiffness), 'kN/mm')}; "
                                       f"{fmt(w.contact_stiffness / one.h_track, '', 3)}"),
            ("c_cr (track critical speed)", f"{fmt(units.ms_to_kmh(st['critical_speed']), 'km/h')}"),
            ("V/c_cr; Winkler ζ_W", f"{fmt(st['speed_ratio'], '', 3)}; {fmt(st['winkler_damping_ratio'], '', 3)}"),
            ("Winkler w(0) at V / static", fmt(st["winkler_at_speed"], "", 5)),
            ("paper: peak P", fmt((float(np.max(st["contact"])) - st["load"]) / 1e3, "kN")),
        ]
        # Out of date, the beam model's rows show its last result, faint like its curves: the
        # read-out keeps its rows and its width, so that the figure beside it keeps its room
        # (a read-out that lost its widest rows on the first key step after a rest made the
        # browser resize the figure: a full draw, twice, as the rows went and came back).
        last = cmp if cmp is not None else self.comparison
        if last is not None and not (cmp is None and self.beam is not None and self.beam.error):
            beam = (lambda text: text) if cmp is not None else _faint
            rows += [
                ("beam: peak P (from its perfect-rail run)", beam(fmt(last["beam"] / 1e3, "kN"))),
                ("ratio paper/beam", beam(fmt(last["ratio"], "", 3))),
                ("beam: peak P (from Q: ripple in)", beam(fmt(last["beam_from_load"] / 1e3, "kN"))),
                ("beam: sleeper-passing ripple", beam(fmt(last["ripple"] / 1e3, "kN p-p"))),
                ("rail seat max: paper; beam", f"{fmt(float(np.max(st['sleeper'])) / 1e3, 'kN')}; "
                                               + beam(fmt(last["rail_seat_max"] / 1e3, "kN"))),
                ("beam: wheel in the air", beam(f"{fmt(last['flight'] * 1e3, 'mm')}, lands at "
                                                f"{fmt(last['landing'] / 1e3, 'kN')}" if last["lost_contact"] else "no")),
            ]
        else:
            rows.append(("beam model", "out of date" if self.beam is None or not self.beam.error else "refused"))
        self.show_readout(rows)

    @cached_property
    def widget(self):
        """The dashboard with the beam model's status line above it."""
        return widgets.VBox([self.beam_status, Dashboard.widget.func(self)])

    def export_table(self):
        st = self.state()
        table = {
            "s_paper": ("m", st["s"]),
            "paper_contact_force": ("N", st["contact"]),
            "paper_track_force": ("N", st["track_force"]),
            "paper_sleeper_force": ("N", st["sleeper"]),
            "winkler_speed_ratio": ("-", WINKLER_SPEED_RATIO),
            "winkler_under_load": ("-", st["winkler_under"]),
            "winkler_largest": ("-", st["winkler_peak"]),
        }
        if self.beam_is_current() and self.beam.dip is not None:
            d = self.beam.dip
            table.update({"s_beam": ("m", d.s), "beam_contact_force": ("N", d.contact_force),
                          "beam_rail_seat_force": ("N", d.rail_seat_force),
                          "beam_lost_contact": ("-", d.lost_contact.astype(float))})
        return table


# ------------------------------------------------------------------------------------------
# The map over wavelength × speed, drawn (the data: railnb.model_comparison)
# ------------------------------------------------------------------------------------------


def plot_increment_map(data, ax=None, *, tolerance=0.1, h_track=None, m_nsm=None, m_track=None, marker=None):
    """Draw the map: the ratio in colour (1 white), the ±``tolerance`` region outlined, and,
    given the paper's h_TRACK [N/m], m_NSM and m_TRACK [kg], its defect resonance speed V*(λ).

    Returns the Matplotlib axes.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import TwoSlopeNorm

    if ax is None:
        with plt.ioff():
            _, ax = plt.subplots(figsize=(7.0, 4.6))
    V, lam, r = data.speed_kmh, data.wavelength, data.ratio
    mesh = ax.pcolormesh(V, lam, r, shading="nearest", cmap="RdBu", norm=TwoSlopeNorm(1.0, 0.4, 1.6))
    ax.figure.colorbar(mesh, ax=ax, label="paper's peak P / beam model's", extend="both")
    contours = ax.contour(V, lam, r, levels=[1 - tolerance, 1 + tolerance], colors="k",
                          linewidths=[1.6, 1.6], linestyles=["-", "--"])
    ax.clabel(contours, fmt={1 - tolerance: f"{1 - tolerance:g}", 1 + tolerance: f"{1 + tolerance:g}"},
              fontsize="x-small")
    if h_track is not None:
        v_star = units.ms_to_kmh(design.resonance_speed(lam, h_track, m_nsm, m_track))
        ax.plot(v_star, lam, color="C2", lw=1.8, label="defect resonance speed V*(λ)")
    if marker is not None:
        ax.plot(*marker, "o", ms=9, mfc="none", mec="k", mew=2, label="the dashboard's (V, λ)")
    ax.set_yscale("log")
    ax.set_xlim(V[0] - 12.5, V[-1] + 12.5)
    ax.set_ylim(lam[0] / 1.15, lam[-1] * 1.15)
    ax.set_xlabel("speed V [km/h]")
    ax.set_ylabel("wavelength λ [m]")
    ax.set_title(f"ratio, sagitta {data.sagitta * 1e3:g} mm: inside the solid line ≥ {1 - tolerance:g}",
                 fontsize="medium")
    if h_track is not None or marker is not None:
        ax.legend(loc="upper right", fontsize="x-small")
    return ax


# ------------------------------------------------------------------------------------------
# Still figures of notebook 09: what the paper's model cannot show
# ------------------------------------------------------------------------------------------


def _axes(ax, figsize):
    if ax is None:
        from matplotlib.figure import Figure

        ax = Figure(figsize=figsize).subplots()  # a still picture: no live canvas
    return ax


def plot_contact_loss(run, paper_contact, ax=None, *, xlim=(-0.5, 3.0)):
    """The beam model's contact force where its wheel flies, beside the paper's Q + P.

    Parameters
    ----------
    run : railnb.interaction.RunResult
        The beam model over the dip (its flights shaded).
    paper_contact : array_like
        The paper's model's total contact force Q + P at ``run.s``. [N]
    ax : matplotlib.axes.Axes, optional
        Where to draw; by default a new figure's.
    xlim : (float, float), optional
        The wheel positions shown. [m]

    Returns the Matplotlib axes.
    """
    ax = _axes(ax, (7.6, 3.1))
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.fill_between(run.s, 0, 1, where=run.lost_contact, color=_FLIGHT, transform=ax.get_xaxis_transform(),
                    label="beam: wheel in the air")
    ax.plot(run.s, run.contact_force / 1e3, color="C3", label="beam model: contact force")
    ax.plot(run.s, np.asarray(paper_contact) / 1e3, color="C0", label="paper's model: Q + P")
    ax.set_xlim(*xlim)
    ax.set_xlabel("wheel position x from the dip's start [m]")
    ax.set_ylabel("contact force [kN]")
    ax.legend(fontsize="x-small", loc="upper right")
    return ax


def plot_dipped_joint(joint, ax=None, *, xlim=(-5.0, 40.0)):
    """Both models after a dipped joint's kink (:func:`railnb.model_comparison.dipped_joint_forces`).

    The beam model's contact-force increment with its P1 marked and the window where P2 is
    sought; the paper's model's contact force and force into the track; Jenkins' P2 − Q, a
    force into the track, beside the latter.

    Returns the Matplotlib axes.
    """
    ax = _axes(ax, (7.6, 3.3))
    ms = 1e3
    p = joint.beam_peaks
    ax.axvspan(ms * joint.natural_period / 8, ms * joint.natural_period / 2, color="0.93", zorder=0,
               label="where P2 is sought: T_n/8 to T_n/2")
    ax.plot(ms * joint.time, joint.beam / 1e3, color="C3", label="beam model: contact force − its run on a perfect rail")
    ax.plot(ms * p.p1_time, p.p1 / 1e3, "v", color="k", label="P1 − Q: the beam model's first peak")
    after = joint.paper_time > 0  # the paper's contact force takes the kink as an impulse: not drawn
    ax.plot(ms * joint.paper_time[after], joint.paper_contact[after] / 1e3, color="C0",
            label="paper's model: contact force P")
    ax.plot(ms * joint.paper_time, joint.paper_track / 1e3, "--", color="C0",
            label="paper's model: force into the track F")
    ax.axhline(joint.jenkins_p2 / 1e3, color="C2", ls=":", lw=1.6, label="Jenkins: P2 − Q (into the track)")
    ax.set_xlim(*xlim)
    ax.set_xlabel("time since the wheel passed the kink [ms]")
    ax.set_ylabel("force increment [kN]")
    ax.legend(fontsize="x-small", loc="upper right")
    return ax


def plot_sleeper_ripple(ripples, load, ax=None):
    """The beam model's contact force on a perfect rail at several speeds, beside the paper's Q.

    Parameters
    ----------
    ripples : dict
        {speed [km/h]: :class:`railnb.model_comparison.SleeperRipple`}.
    load : float
        Q, the paper's model's contact force on a perfect rail. [N]
    ax : matplotlib.axes.Axes, optional

    Returns the Matplotlib axes.
    """
    ax = _axes(ax, (7.6, 2.9))
    ripple = None
    for (kmh, ripple), colour in zip(ripples.items(), ("C1", "C3", "C4", "C5")):
        ax.plot(ripple.s, ripple.contact_force / 1e3, color=colour, label=f"beam model, {kmh:.0f} km/h")
    if ripple is not None:
        ax.plot(ripple.s, np.full(ripple.s.shape, load / 1e3), color="C0", lw=2, label="paper's model: Q")
        for x in ripple.sleepers:
            ax.axvline(x, color="0.85", lw=0.8, zorder=0)
    ax.set_xlabel("wheel position x [m] (grey: sleepers)")
    ax.set_ylabel("contact force [kN]")
    ax.legend(fontsize="x-small", loc="lower right")
    return ax

