"""Section 3 live: the damped wheel under a cosine profile, Eq. (4)–(6)."""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import MultipleLocator

from .. import motion, units
from ..presets import CASE_STUDY
from ._base import Dashboard, slider
from ._controls import defect_sliders, fmt, layer_sliders, mass_sliders, track_state

__all__ = ["EquationOfMotionDashboard"]

_PERIODS = 3.0  # forcing periods shown
_MU = np.linspace(0.0, _PERIODS, 1201)


class EquationOfMotionDashboard(Dashboard):
    """Transient, steady state and their sum (Eq. 6) for a cosine profile, from rest.

    The equation is M z'' + Γ z' + h_TRACK z = −m_NSM η'' (the free bodies of wheel and
    track mass added, :mod:`railnb.defect`), z the track deflection under the wheel
    (positive: pressed further down). The profile is the isolated defect's cosine dip of
    depth α repeated, η = a(1 − cos ωt) downward with a = α/2 (Eq. 4's a·cos ωt is the
    same surface counted upward; a constant forces nothing). The x axis is t/T₁, the
    number of forcing periods since the wheel met the profile at rest.

    The track is the one of notebooks 01 and 03: h_TRACK and m_TRACK come from the
    layer and mass sliders (Eq. 3 and 8, :func:`._controls.track_state`), not set
    directly. The wheel load Q is not a control: nothing shown here depends on it (the
    model is linear; Q only sets the static deflection the motion starts from).

    The read-out has the steady state's B and φ, and the transient's own amplitude A and
    phase ψ (:func:`railnb.motion.transient_constants`): Eq. (6) prints φ in the transient,
    an erratum.
    """

    title = "Section 3 — the equation of motion"
    figsize = (7.2, 4.2)

    def __init__(self, case=CASE_STUDY):
        self.case = case
        self.controls = {
            **defect_sliders(),
            "damping_ratio": slider("damping ratio ζ [-]", 0.05, 0.0, 0.5, 0.005, ".3f"),
            **layer_sliders(case),
            **mass_sliders(case),
        }
        super().__init__()

    def build(self):
        self.ax = self.fig.subplots()
        zeros = np.zeros_like(_MU)
        (self.steady,) = self.ax.plot(_MU, zeros, "--", color="C0", lw=1.3,
                                      label="steady state a·B·cos(ωt − φ)")
        (self.transient,) = self.ax.plot(_MU, zeros, ":", color="C3", lw=1.5,
                                         label="transient A·e^(−ζω_n t)·sin(ω_d t − ψ)")
        (self.total,) = self.ax.plot(_MU, zeros, color="k", lw=2.0, label="sum: z(t) from rest")
        self.ax.axhline(0.0, color="0.7", lw=0.8)
        self.ax.set_xlabel("t / T₁ (forcing periods)")
        self.ax.set_ylabel("track deflection z [mm] (down +)")
        self.ax.set_xlim(0.0, _PERIODS)
        self.ax.xaxis.set_major_locator(MultipleLocator(1.0))  # one tick per forcing period
        self.ax.legend(loc="upper right", fontsize="small")

    def animated_artists(self):
        return [self.steady, self.transient, self.total]

    def track(self):
        """The track under the wheel from the layer and mass sliders (:class:`railnb.track.TrackModel`)."""
        return track_state(self.values(), self.case)

    def args(self):
        """The SI arguments of the railnb.motion functions for the current sliders:
        (V, λ, a, ζ, h_TRACK, m_NSM, m_TRACK)."""
        v = self.values()
        ts = self.track()
        return (
            units.kmh_to_ms(v["speed"]),
            v["wavelength"],
            units.mm_to_m(v["sagitta"]) / 2.0,  # a = α/2
            v["damping_ratio"],
            ts.h_track,
            ts.m_nsm,
            ts.m_track,
        )

    def export_table(self):
        """The three curves against t/T₁ (CSV export)."""
        return {
            "t_over_T1": ("-", _MU),
            "steady_state_z": ("mm", self.steady.get_ydata()),
            "transient_z": ("mm", self.transient.get_ydata()),
            "track_deflection_z": ("mm", self.total.get_ydata()),
        }

    def update(self):
        V, lam, a, zeta, h, m_nsm, m_track = self.args()
        t = _MU * lam / V
        total = units.m_to_mm(motion.forced_response(t, V, lam, a, zeta, h, m_nsm, m_track))
        M = m_nsm + m_track
        Tn = 2 * np.pi * np.sqrt(M / h)
        T1 = lam / V
        n = T1 / Tn  # ω_n/ω
        try:
            steady = units.m_to_mm(motion.steady_state(t, V, lam, a, zeta, h, m_nsm, m_track))
            trans = units.m_to_mm(motion.transient(t, V, lam, a, zeta, h, m_nsm, m_track))
            A, psi = motion.transient_constants(n, zeta, m_nsm / M)
            self.warn("")
        except ValueError:  # exactly at resonance without damping
            steady = trans = np.full_like(t, np.nan)
            A = psi = np.nan
            self.warn(
                "Exactly at resonance without damping: the steady state and the transient are "
                "unbounded, only their sum exists (it grows linearly). Add damping or move the speed."
            )
        self.total.set_ydata(total)
        self.steady.set_ydata(steady)
        self.transient.set_ydata(trans)
        finite = [np.nanmax(np.abs(x)) for x in (total, steady, trans) if np.isfinite(x).any()]
        top = max(finite) if max(finite) > 0 else 1.0
        self.fit_limits(self.ax, -top, top)
        B = motion.magnification(n, zeta, m_nsm / M)
        a_mm = units.m_to_mm(a)
        self.show_readout(
            [
                ("T₁ = λ/V", fmt(T1 * 1e3, "ms")),
                ("T_n = 2π√(M/h_TRACK)", fmt(Tn * 1e3, "ms")),
                ("n = T₁/T_n = ω_n/ω", fmt(n, "", 4)),
                ("h_TRACK | m_TRACK (Eq. 8)",
                 f"{fmt(units.n_per_m_to_kn_per_mm(h), 'kN/mm')} | {fmt(units.kg_to_tonne(m_track), 't')}"),
                ("steady state a·|B|  (B)", f"{fmt(a_mm * abs(B), 'mm')}  ({fmt(B, '', 4)})"),
                ("transient A (from rest)", fmt(a_mm * A, "mm")),
                ("phase φ steady | ψ transient",
                 f"{fmt(np.degrees(motion.phase(n, zeta)), '°', 4)} | {fmt(np.degrees(psi), '°', 4)}"),
                ("transient left after 1 period", fmt(100 * np.exp(-2 * np.pi * zeta * n), "%", 3)),
                ("Γ = 2ζ√(h_TRACK·M)", fmt(2 * zeta * np.sqrt(h * M) * 1e-3, "kN·s/m")),
                ("max |z| shown", fmt(float(np.max(np.abs(total))), "mm")),
            ]
        )
