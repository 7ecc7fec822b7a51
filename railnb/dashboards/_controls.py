"""The sliders the dashboards share, in engineering units, bounded to physical ranges.

Each builder returns a dict name → slider with the preset's value; :func:`track_state`
turns the values of the layer and mass sliders into the SI track that the physics
functions take (:class:`railnb.track.TrackModel`). Ranges:

* speed 20–400 km/h (from a shunting yard to beyond today's fastest service);
* wavelength 1–60 m (the paper's "long-wavelength" defects are metres to tens of m);
* sagitta 0.1–10 mm (a depth of the dip; track-geometry limits are a few mm);
* rail pad 20–2000, sleeper 200–10 000, ballast 10–500, subgrade 5–500 kN/mm per
  rail seat (soft pads and subgrades to very stiff ones);
* m_NSM 0.3–3 t per wheel (light rail to a heavy locomotive), m₀ 0–1000 kg/m.
"""

from __future__ import annotations

import numpy as np

from .. import track, units
from ..presets import CASE_STUDY, LAYER_NAMES
from ._base import slider

__all__ = [
    "DEFAULT_SPEED_KMH",
    "DEFAULT_WAVELENGTH",
    "speed_slider",
    "wavelength_slider",
    "sagitta_slider",
    "defect_sliders",
    "layer_sliders",
    "mass_sliders",
    "m_nsm_slider",
    "wheel_load_slider",
    "m0_slider",
    "stiffness_mass_sliders",
    "track_state",
]

#: Default speed of the dashboards: a high-speed line. [km/h]
DEFAULT_SPEED_KMH = 300.0
#: Default wavelength: the one that gives the paper's n = T₁/T_n = 2.5 at 300 km/h
#: on the case-study track (T_n computed from h_TRACK and the masses). [m]
DEFAULT_WAVELENGTH = round(2.5 * CASE_STUDY.natural_period * units.kmh_to_ms(DEFAULT_SPEED_KMH), 2)

_LAYER_RANGES = {  # kN/mm: low, high, step
    "rail_pad": (20.0, 2000.0, 5.0),
    "sleeper": (200.0, 10000.0, 50.0),
    "ballast": (10.0, 500.0, 1.0),
    "subgrade": (5.0, 500.0, 0.5),
}
_LAYER_LABELS = {
    "rail_pad": "rail pad ρ₁ [kN/mm]",
    "sleeper": "sleeper ρ₂ [kN/mm]",
    "ballast": "ballast ρ₃ [kN/mm]",
    "subgrade": "subgrade ρ₄ [kN/mm]",
}


def speed_slider(value=DEFAULT_SPEED_KMH):
    return slider("speed V [km/h]", value, 20.0, 400.0, 1.0, ".0f")


def wavelength_slider(value=DEFAULT_WAVELENGTH):
    return slider("wavelength λ [m]", value, 1.0, 60.0, 0.05, ".2f")


def sagitta_slider(value=1.0):
    return slider("sagitta α [mm]", value, 0.1, 10.0, 0.1, ".1f")


def defect_sliders():
    """Speed [km/h], wavelength [m] and sagitta [mm]: the defect and how fast it is crossed."""
    return {"speed": speed_slider(), "wavelength": wavelength_slider(), "sagitta": sagitta_slider()}


def layer_sliders(case=CASE_STUDY):
    """One slider per stiffness layer (rail pad, sleeper, ballast, subgrade) [kN/mm]."""
    out = {}
    for name, value in zip(LAYER_NAMES, case.layers):
        low, high, step = _LAYER_RANGES[name]
        out[name] = slider(_LAYER_LABELS[name], units.n_per_m_to_kn_per_mm(value), low, high, step, ".1f")
    return out


def stiffness_mass_sliders(case=CASE_STUDY):
    """h_TRACK [kN/mm], m_NSM [t] and m_TRACK [t] set directly (not through the layers)."""
    return {
        "h": slider(
            "track stiffness h_TRACK [kN/mm]",
            units.n_per_m_to_kn_per_mm(case.h_track), 10.0, 300.0, 0.5, ".1f",
        ),
        "m_nsm": slider("unsprung mass m_NSM [t]", units.kg_to_tonne(case.m_nsm), 0.3, 3.0, 0.01, ".2f"),
        "m_track": slider("track mass m_TRACK [t]", units.kg_to_tonne(case.m_track), 0.0, 1.5, 0.01, ".3f"),
    }


def wheel_load_slider(case=CASE_STUDY):
    """The static wheel load Q [kN]: a tram's 40 kN to a 25 t axle load's 125 kN and more."""
    return slider("wheel load Q [kN]", units.n_to_kn(case.Q), 40.0, 200.0, 0.5, ".1f")


def m0_slider(case=CASE_STUDY):
    """The track mass per metre m₀ [kg/m]."""
    return slider("track mass m₀ [kg/m]", case.m0, 0.0, 1000.0, 1.0, ".0f")


def m_nsm_slider(case=CASE_STUDY):
    """The non-suspended mass m_NSM [t]."""
    return slider("unsprung mass m_NSM [t]", units.kg_to_tonne(case.m_nsm), 0.3, 3.0, 0.01, ".2f")


def mass_sliders(case=CASE_STUDY):
    """The non-suspended mass [t] and the track mass per metre m₀ [kg/m]."""
    return {"m_nsm": m_nsm_slider(case), "m0": m0_slider(case)}


def track_state(values, case=CASE_STUDY):
    """The track of the layer and mass slider values: :func:`railnb.track.track_model` in SI.

    The layers come in kN/mm, m_NSM in t (the case's if ``values`` has none), m₀ in kg/m; the
    rail (E, J) and sleeper spacing are the case's unless ``values`` has ``E`` [GPa], ``J``
    [cm⁴] or ``spacing`` [m]. Returns :class:`railnb.track.TrackModel`.
    """
    E = values.get("E", case.E * 1e-9) * 1e9
    J = values.get("J", case.J * 1e8) * 1e-8
    spacing = values.get("spacing", case.spacing)
    layers = [units.kn_per_mm_to_n_per_m(values[name]) for name in LAYER_NAMES]
    m_nsm = units.tonne_to_kg(values.get("m_nsm", units.kg_to_tonne(case.m_nsm)))
    return track.track_model(layers, E, J, spacing, values["m0"], m_nsm)


def fmt(value, unit="", digits=4):
    """A number for a read-out: ``digits`` significant digits, trailing zeros kept (so that a
    read-out does not change its precision as a slider moves), thin space, unit."""
    if not np.isfinite(value):
        return "—"
    value = float(value) + 0.0  # no "-0.000"
    if 10.0 ** digits - 0.5 <= abs(value) < 1e9:  # a whole number, not 1.000e+04
        return f"{value:.0f}\u2009{unit}".rstrip()
    text = f"{value:#.{digits}g}"
    mantissa, e, exponent = text.partition("e")
    return f"{mantissa.rstrip('.')}{e}{exponent}\u2009{unit}".rstrip()
