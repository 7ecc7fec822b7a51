"""The paper's case study as one documented, frozen parameter set, and presets of real
track and vehicles to build a case of one's own.

Section 5 of the paper: a ballasted high-speed track with UIC60 rail, B70
sleepers, W14 fastenings, ballast fouled after two years, a subgrade for
high-speed lines; h_TRACK = 8539.6 t/m, m_TRACK = 0.426 t, m_NSM = 1 t,
Q_wheel = 112.5 kN and "T_n = 0.0307 s".

Each value carries its source in :data:`SOURCES`: ``"paper"`` (printed in the
paper), ``"derived"`` (computed here from printed values, with the formula), or
``"illustrative"`` (not in the paper; chosen to be typical and consistent).

The paper's numbers disagree with each other
--------------------------------------------
* Its z_static = 0.606 mm uses ρ = 85 396 N/mm, the *number* of h_TRACK. By
  Eq. (8), h_TRACK = 8539.6 t/m needs ρ_total ≈ 30.3 kN/mm (:attr:`CaseStudy.rho`),
  and then z_static = Q/h_TRACK ≈ 1.32 mm. Both are kept: :attr:`rho_zstatic`
  reproduces the print, :attr:`rho` is consistent.
* Its T_n = 0.0307 s is "calculated above" but nowhere computed; h_TRACK and
  m_NSM + m_TRACK give 0.0257 s (:attr:`natural_period`). Both are kept.
* m_TRACK = 0.426 t at the consistent ρ implies m₀ ≈ 252 kg/m (:attr:`m0`).

All values are SI: N, m, kg, s. The paper's 1 t = 10 kN is used to read its
h_TRACK (see :mod:`railnb.units`).

Presets
-------
:data:`RAILS` (49E1, 54E1, 60E1), :data:`SLEEPERS` (concrete mono-block, timber),
:data:`PADS` (soft, medium, stiff), :data:`BALLASTS` (good, fouled, poor),
:data:`SUBGRADES` (good, medium, poor) and :data:`VEHICLES` (a high-speed trainset, an
electric locomotive, a 22.5 t freight wagon, a tram) hold every value as a
:class:`Sourced` (value, unit, status, source); :func:`build_case` puts one of each
together into a :class:`Case` that any dashboard takes in place of :data:`CASE_STUDY`.
Statuses are those of :data:`PRESET_STATUSES`; what could not be read in a primary
document is "secondary" (with the reference that was read) or "illustrative".
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from . import track, units
from ._validation import check

__all__ = ["CaseStudy", "CASE_STUDY", "SOURCES", "LAYER_NAMES"]

_E = 210e9  # 210 000 N/mm², printed in the z_static calculation
_J = 3.06e-5  # 3.06e7 mm⁴, printed (UIC60 tables: 3055 cm⁴)
_SPACING = 0.6  # 600 mm, printed (B70 sleepers)
_H = units.tf_per_m_to_n_per_m(8539.6, "paper")
_M_TRACK = 426.0
_M_NSM = 1000.0

#: ρ_total that gives the printed h_TRACK by Eq. (8), inverted:
#: ρ = (h/(2√2))^(4/3) · (ℓ³/(E J))^(1/3).
_RHO = float((_H / (2.0 * np.sqrt(2.0))) ** (4.0 / 3.0) * (_SPACING**3 / (_E * _J)) ** (1.0 / 3.0))

#: Names of the stiffness layers, top to bottom.
LAYER_NAMES = ("rail_pad", "sleeper", "ballast", "subgrade")

# Illustrative layer stiffnesses per rail seat [N/m]: a W14 pad, a B70 sleeper,
# fouled ballast; the subgrade closes the series sum onto the consistent ρ.
_PAD, _SLEEPER, _BALLAST = 250e6, 2500e6, 90e6
_SUBGRADE = float(1.0 / (1.0 / _RHO - 1.0 / _PAD - 1.0 / _SLEEPER - 1.0 / _BALLAST))


@dataclass(frozen=True)
class CaseStudy:
    """The paper's high-speed case study (Section 5), in SI units.

    Attributes
    ----------
    E : float
        Young's modulus of the rail steel, 210 000 N/mm² (paper). [Pa]
    J : float
        Second moment of area of UIC60, 3.06e7 mm⁴ (paper). [m⁴]
    spacing : float
        Sleeper spacing of B70 sleepers, 600 mm (paper). [m]
    Q : float
        Static wheel load, 112 500 N (paper). [N]
    h_track : float
        Dynamic stiffness, 8539.6 t/m with 1 t = 10 kN (paper). [N/m]
    m_track : float
        Participating track mass, 0.426 t (paper). [kg]
    m_nsm : float
        Non-suspended mass per wheel, 1 t (paper). [kg]
    natural_period_paper : float
        The paper's T_n = 0.0307 s (paper, not derivable from the above). [s]
    rho_zstatic : float
        The ρ = 85 396 N/mm the paper puts into its z_static (paper). [N/m]
    rho : float
        ρ_total consistent with h_track by Eq. (8) (derived). [N/m]
    layers : tuple of float
        Rail pad, sleeper, ballast, subgrade stiffness per rail seat, whose series
        total is :attr:`rho` (illustrative; the paper prints none). [N/m]
    m0 : float
        Track mass per metre moving with the wheel that gives m_track at
        :attr:`rho` by Eq. (8) (derived). [kg/m]
    """

    E: float = _E
    J: float = _J
    spacing: float = _SPACING
    Q: float = 112.5e3
    h_track: float = _H
    m_track: float = _M_TRACK
    m_nsm: float = _M_NSM
    natural_period_paper: float = 0.0307
    rho_zstatic: float = 85.396e6
    rho: float = _RHO
    layers: tuple = (_PAD, _SLEEPER, _BALLAST, _SUBGRADE)
    m0: float = float(_M_TRACK / (2.0 * np.sqrt(2.0) * (_E * _J * _SPACING / _RHO) ** 0.25))

    @property
    def moving_mass(self) -> float:
        """m_NSM + m_TRACK (derived). [kg]"""
        return self.m_nsm + self.m_track

    @property
    def mass_ratio(self) -> float:
        """m_NSM / (m_NSM + m_TRACK), the factor between y and z/α (derived). [-]"""
        return self.m_nsm / self.moving_mass

    @property
    def natural_period(self) -> float:
        """T_n from h_track and the masses, ≈ 0.0257 s (derived). [s]"""
        return track.natural_period(self.h_track, self.m_nsm, self.m_track)

    @property
    def track_model(self) -> track.TrackModel:
        """The track of :attr:`layers`, the rail, :attr:`m0` and :attr:`m_nsm` through the one chain,
        :func:`railnb.track.track_model` (derived).

        For the paper's case study its h_track and m_track are the printed ones to rounding (ρ and
        m₀ were derived from them); for a :class:`Case` they are the case's own.

        Examples
        --------
        >>> t = CASE_STUDY.track_model
        >>> round(t.h_track / 1e4, 1), round(t.m_track, 1), abs(t.h_track / CASE_STUDY.h_track - 1) < 1e-12
        (8539.6, 426.0, True)
        """
        return track.track_model(self.layers, self.E, self.J, self.spacing, self.m0, self.m_nsm)

    @property
    def paper_extra_mass(self) -> float:
        """The moving mass the paper's T_n = 0.0307 s needs beyond m_NSM + m_TRACK at
        h_track, ≈ 613 kg (derived). [kg]

        The paper's T_n is "calculated above" but nowhere computed, and h_track with
        1.426 t gives 0.0257 s. Where railnb offers the paper's T_n, it is this extra
        participating (track) mass, kept as the sliders move, so that T_n still follows h and
        the masses — and is 0.0307 s at the case study — and the mass ratio m_NSM/M takes
        it in as well: T_n fixed at 0.0307 s whatever h would make ΔQ = h·z grow with h
        at fixed n, which no track does.
        """
        return self.h_track * (self.natural_period_paper / (2.0 * np.pi)) ** 2 - self.moving_mass

    @property
    def z_static_paper(self) -> float:
        """z_static as the paper computes it, with ρ = 85 396 N/mm: 0.606 mm. [m]"""
        return track.static_deflection(self.Q, self.E, self.J, self.rho_zstatic, self.spacing)

    @property
    def z_static(self) -> float:
        """z_static consistent with h_track: Q/h_TRACK ≈ 1.32 mm (derived). [m]"""
        return track.static_deflection(self.Q, self.E, self.J, self.rho, self.spacing)

    def as_dict(self) -> dict:
        """The stored values by name (properties excluded)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


#: The case study of the paper's Section 5.
CASE_STUDY = CaseStudy()

#: Where each value of :class:`CaseStudy` comes from.
SOURCES = MappingProxyType(
    {
        "E": "paper: 210 000 N/mm² in the z_static calculation (Section 5)",
        "J": "paper: 3.06e7 mm⁴ in the z_static calculation (UIC60; tables give 3055 cm⁴)",
        "spacing": "paper: 600 mm in the z_static calculation (B70 sleepers)",
        "Q": "paper: Q_wheel = 112.500 N (Section 5)",
        "h_track": "paper: 8539.6 t/m (Section 5), read with 1 t = 10 kN",
        "m_track": "paper: 0.426 t (Section 5)",
        "m_nsm": "paper: 1 t (Section 5)",
        "natural_period_paper": "paper: 'T_n = 0,0307 sec as calculated above' (Section 5); "
        "computed nowhere, inconsistent with h_track and the masses",
        "rho_zstatic": "paper: 85.396 N/mm in the z_static calculation (the number of h_TRACK)",
        "rho": "derived: Eq. (8) inverted for the printed h_track, E, J, spacing",
        "layers": "illustrative: pad 250, sleeper 2500, ballast 90 kN/mm (typical values); "
        "subgrade chosen so that Eq. (3) gives rho",
        "m0": "derived: Eq. (8) inverted for the printed m_track at rho",
    }
)


# -- presets to build a case of one's own --------------------------------------------------------

__all__ += [
    "Sourced",
    "Rail",
    "Sleeper",
    "Layer",
    "Vehicle",
    "Case",
    "RAILS",
    "SLEEPERS",
    "PADS",
    "BALLASTS",
    "SUBGRADES",
    "VEHICLES",
    "PRESET_STATUSES",
    "preset_names",
    "build_case",
]

#: Statuses a preset value can have: read in a primary document ("verified"), in a
#: secondary one (a catalogue copy, a paper that quotes it: "secondary"), printed in the
#: paper ("paper"), computed from other values ("derived"), or chosen to be typical with
#: the best reference found ("illustrative").
PRESET_STATUSES = ("verified", "secondary", "paper", "derived", "illustrative")


class Sourced(NamedTuple):
    """A preset value with its unit, status and source."""

    value: float
    unit: str
    status: str
    source: str

    def describe(self) -> str:
        """"status: source", the form :data:`SOURCES` uses."""
        return f"{self.status}: {self.source}"


@dataclass(frozen=True)
class Rail:
    """A rail profile: E [Pa], J about the horizontal axis [m⁴], mass per metre [kg/m]."""

    name: str
    E: Sourced
    J: Sourced
    mass: Sourced


@dataclass(frozen=True)
class Sleeper:
    """A sleeper: spacing [m], mass of the whole sleeper [kg], and its stiffness per rail
    seat as a layer of Eq. (3) [N/m]."""

    name: str
    spacing: Sourced
    mass: Sourced
    stiffness: Sourced

    @property
    def mass_per_seat(self) -> float:
        """Mass per rail seat: half a sleeper. [kg]"""
        return self.mass.value / 2.0


@dataclass(frozen=True)
class Layer:
    """A stiffness layer of Eq. (3) (rail pad, ballast, subgrade), per rail seat [N/m]."""

    name: str
    stiffness: Sourced


@dataclass(frozen=True)
class Vehicle:
    """A vehicle seen by the rail: unsprung mass per wheel [kg], static wheel load [N]."""

    name: str
    m_nsm: Sourced
    Q: Sourced


_E_STEEL = Sourced(210e9, "Pa", "paper", "210 000 N/mm² in the paper's z_static calculation (rail steel)")
_BRITISH_STEEL = ("British Steel rail catalogue for BS EN 13674-1, as tabulated in the GitHub repository "
                  "xcfem/xc (materials/sections/structural_shapes/aux/bs_en_13674-1_rail_sections.json)")

#: Rails of EN 13674-1. E of rail steel; J about the horizontal (bending) axis.
RAILS = MappingProxyType({
    "49E1": Rail(
        "49E1",
        _E_STEEL,
        Sourced(1819e-8, "m^4", "illustrative", "1819 cm⁴, the value commonly quoted for S49/49E1; "
                "not found in a public copy of EN 13674-1: check against the standard"),
        Sourced(49.39, "kg/m", "secondary", "S49 49.39 kg/m, harterhund.de/schienenformen.html"),
    ),
    "54E1": Rail(
        "54E1",
        _E_STEEL,
        Sourced(2338e-8, "m^4", "secondary", f"2338 cm⁴, {_BRITISH_STEEL}"),
        Sourced(54.77, "kg/m", "secondary", f"54.77 kg/m, {_BRITISH_STEEL}"),
    ),
    "60E1": Rail(
        "60E1",
        _E_STEEL,
        Sourced(3038e-8, "m^4", "secondary", f"3038 cm⁴, {_BRITISH_STEEL} (UIC60: 3055 cm⁴)"),
        Sourced(60.21, "kg/m", "secondary", f"60.21 kg/m, {_BRITISH_STEEL}"),
    ),
})

#: Sleepers: spacing, mass of the sleeper, stiffness of the sleeper layer per rail seat.
SLEEPERS = MappingProxyType({
    "concrete mono-block": Sleeper(
        "concrete mono-block",
        Sourced(0.60, "m", "paper", "600 mm for the B70 sleepers of the paper's case study"),
        Sourced(280.0, "kg", "secondary", "B70 prestressed concrete sleeper, 'just 280 kilograms' "
                "(weckenmann.de, RAIL.ONE production of the B70, 2018)"),
        Sourced(2500e6, "N/m", "illustrative", "2500 kN/mm, the case study's sleeper layer"),
    ),
    "timber": Sleeper(
        "timber",
        Sourced(0.65, "m", "illustrative", "650 mm, a common spacing of timber sleepers"),
        Sourced(80.0, "kg", "secondary", "oak 150–180 lb (68–82 kg), beech 170–200 lb (77–91 kg) for a "
                "2.6 m sleeper (railwaysleeper.com, 'railway sleepers - what size and weight are they?')"),
        Sourced(1000e6, "N/m", "illustrative", "1000 kN/mm: softer than concrete in compression under the "
                "rail seat"),
    ),
})

_PAD_PAPER = ("M. I. H. Othman et al., 'Assessing the nonlinear static stiffness of rail pad using finite "
              "element method', Vibroengineering Procedia (extrica.com/article/22293), 2022: static "
              "stiffness at 20 °C of an EPDM ('soft'), a TPE ('medium') and an EVA ('hard') pad")
#: Rail pads by stiffness per rail seat.
PADS = MappingProxyType({
    "soft": Layer("soft", Sourced(85.42e6, "N/m", "secondary", f"85.42 kN/mm, EPDM; {_PAD_PAPER}")),
    "medium": Layer("medium", Sourced(138.98e6, "N/m", "secondary", f"138.98 kN/mm, TPE; {_PAD_PAPER}")),
    "stiff": Layer("stiff", Sourced(303.70e6, "N/m", "secondary", f"303.70 kN/mm, EVA; {_PAD_PAPER}")),
})

#: Ballast by condition, stiffness per rail seat (illustrative: no source found that
#: tabulates it by condition).
BALLASTS = MappingProxyType({
    "good": Layer("good", Sourced(200e6, "N/m", "illustrative", "200 kN/mm, clean well-compacted ballast")),
    "fouled": Layer("fouled", Sourced(90e6, "N/m", "illustrative",
                                      "90 kN/mm, the case study's fouled ballast")),
    "poor": Layer("poor", Sourced(40e6, "N/m", "illustrative", "40 kN/mm, loose or heavily fouled ballast")),
})

#: Subgrade by quality, stiffness per rail seat (illustrative, as for ballast).
SUBGRADES = MappingProxyType({
    "good": Layer("good", Sourced(150e6, "N/m", "illustrative", "150 kN/mm, a formation for high-speed lines")),
    "medium": Layer("medium", Sourced(60e6, "N/m", "illustrative",
                                      "60 kN/mm, close to the case study's (57 kN/mm, derived)")),
    "poor": Layer("poor", Sourced(25e6, "N/m", "illustrative", "25 kN/mm, a soft or wet formation")),
})

_ESVELD = ("C. Esveld, Modern Railway Track, 2nd ed., 2001, Table 4.1 'Number of axles and weight per axle "
           "of several rolling stock types' (read in a copy of chapter 4 on scribd.com)")
#: Vehicles: unsprung mass per wheel and static wheel load (half the axle load).
VEHICLES = MappingProxyType({
    "high-speed trainset": Vehicle(
        "high-speed trainset",
        Sourced(1000.0, "kg", "paper", "m_NSM = 1 t, the paper's high-speed case study"),
        Sourced(85e3, "N", "secondary", f"170 kN per axle, passenger motor coach, loaded; {_ESVELD}"),
    ),
    "electric locomotive": Vehicle(
        "electric locomotive",
        Sourced(1500.0, "kg", "illustrative", "1.5 t per wheel: a wheelset with axle boxes and part of a "
                "nose-suspended traction motor"),
        Sourced(107.5e3, "N", "secondary", f"215 kN per axle, locomotive; {_ESVELD}"),
    ),
    "22.5 t freight wagon": Vehicle(
        "22.5 t freight wagon",
        Sourced(700.0, "kg", "illustrative", "0.7 t per wheel: a freight wheelset (920 mm wheels) with its "
                "axle boxes"),
        Sourced(22.5e3 * units.G / 2.0, "N", "derived", "22.5 t axle load × 9.80665 m/s² / 2 (EN 15528 "
                f"category D; {_ESVELD} gives 225 kN per axle, i.e. 1 t = 10 kN as in the paper)"),
    ),
    "tram": Vehicle(
        "tram",
        Sourced(400.0, "kg", "illustrative", "0.4 t per wheel: small wheels on a resilient-wheel bogie"),
        Sourced(35e3, "N", "secondary", f"70 kN per axle, tram, loaded; {_ESVELD}"),
    ),
})

_KINDS = {
    "rail": RAILS,
    "sleeper": SLEEPERS,
    "pad": PADS,
    "ballast": BALLASTS,
    "subgrade": SUBGRADES,
    "vehicle": VEHICLES,
}


def preset_names() -> dict:
    """The accepted names for each choice of :func:`build_case` (for dropdowns).

    Examples
    --------
    >>> preset_names()["rail"]
    ('49E1', '54E1', '60E1')
    """
    return {kind: tuple(table) for kind, table in _KINDS.items()}


def _pick(kind, name):
    table = _KINDS[kind]
    try:
        return table[name]
    except (KeyError, TypeError):
        accepted = ", ".join(repr(n) for n in table)
        raise ValueError(f"{kind} must be one of {accepted}; got {name!r}") from None


@dataclass(frozen=True)
class Case(CaseStudy):
    """A case built from presets (:func:`build_case`): the attributes of :class:`CaseStudy`.

    E, J, spacing, Q, m_nsm, layers and m0 come from the choices; rho, h_track and m_track
    are not given but derived, once, from them through the one chain
    (:attr:`track_model`: the layers in series, Eq. 3, then Eq. 8), so that no value of a
    case can disagree with its layers (``dataclasses.replace`` of the layers derives them
    again). The properties moving_mass, mass_ratio, natural_period and z_static follow as
    for the case study. There is no printed value here: natural_period_paper is the
    computed T_n and rho_zstatic is rho, so a dashboard's "paper" choice and z_static_paper
    coincide with the consistent ones. :attr:`choices` names the presets, :attr:`sources`
    gives the status and source of every stored value.
    """

    # derived in __post_init__ from the fields above, never given
    h_track: float = field(init=False)
    m_track: float = field(init=False)
    natural_period_paper: float = field(init=False)
    rho_zstatic: float = field(init=False)
    rho: float = field(init=False)
    choices: tuple = ()
    sources: MappingProxyType = field(default_factory=lambda: MappingProxyType({}), compare=False)
    sleeper_share: float = 1.0

    def __post_init__(self):
        t = self.track_model
        derived = {"rho": t.rho, "rho_zstatic": t.rho, "h_track": t.h_track, "m_track": t.m_track,
                   "natural_period_paper": t.natural_period}
        for name, value in derived.items():
            object.__setattr__(self, name, float(value))

    def as_dict(self) -> dict:
        """The stored values of the case, by the names of :class:`CaseStudy`."""
        return {f.name: getattr(self, f.name) for f in fields(CaseStudy)}


def build_case(rail="60E1", sleeper="concrete mono-block", pad="medium", ballast="good", subgrade="good",
               vehicle="high-speed trainset", sleeper_share=1.0):
    r"""Build a case from presets, with the attributes the dashboards read from CASE_STUDY.

    .. math:: \frac{1}{\rho} = \frac{1}{\rho_{pad}} + \frac{1}{\rho_{sleeper}}
              + \frac{1}{\rho_{ballast}} + \frac{1}{\rho_{subgrade}}, \qquad
              m_0 = m_{rail} + \mathrm{sleeper\ share}\cdot\frac{m_{sleeper}/2}{\ell},

    and h_TRACK, m_TRACK by Eq. (8) from ρ, E, J, ℓ and m₀ (:func:`railnb.track.track_model`, the
    one chain: :attr:`Case.track_model`).

    Parameters
    ----------
    rail : {"49E1", "54E1", "60E1"}
    sleeper : {"concrete mono-block", "timber"}
    pad : {"soft", "medium", "stiff"}
    ballast : {"good", "fouled", "poor"}
    subgrade : {"good", "medium", "poor"}
    vehicle : {"high-speed trainset", "electric locomotive", "22.5 t freight wagon", "tram"}
    sleeper_share : float, optional
        The sleeper share: the part of the sleeper mass per rail seat (half a sleeper)
        that moves with the rail, 0–1 (default 1: the whole half sleeper; ballast mass is
        not counted). Written out, with no letter: s is the wheel's position in
        ``railnb.interaction`` (``railnb/data/glossary.md``). [-]

    Returns
    -------
    Case
        A frozen :class:`Case` (a :class:`CaseStudy` with :attr:`Case.choices`,
        :attr:`Case.sources`).

    Raises
    ------
    ValueError
        For a name not in the presets; the message lists the accepted ones.

    Notes
    -----
    m₀ is the track mass per metre that moves with the wheel in Eq. (8). railnb takes
    the rail plus the sleeper share of the half sleeper under each rail seat, spread over
    the spacing. For the case study the paper's m_TRACK = 0.426 t implies m₀ ≈ 252 kg/m;
    60E1 with B70 sleepers and a sleeper share of 1 gives 60.21 + 140/0.6 = 293.5 kg/m.

    Examples
    --------
    >>> c = build_case()
    >>> round(c.rho / 1e6, 1), round(c.h_track / 1e6, 1), round(c.m_track), round(c.natural_period * 1e3, 2)
    (51.9, 127.5, 433, 21.06)
    >>> round(c.m0, 1), c.sources["J"].split(":")[0], c.sources["h_track"].split(":")[0]
    (293.5, 'secondary', 'illustrative')
    """
    r, s, p, b, g, v = (_pick(k, n) for k, n in zip(_KINDS, (rail, sleeper, pad, ballast, subgrade, vehicle)))
    share = float(_check_share(sleeper_share))
    layers = (p.stiffness.value, s.stiffness.value, b.stiffness.value, g.stiffness.value)
    E, J, spacing = r.E.value, r.J.value, s.spacing.value
    m0 = r.mass.value + share * s.mass_per_seat / spacing
    # a value derived from others is no more certain than the least certain of them
    layer_values = (p.stiffness, s.stiffness, b.stiffness, g.stiffness)
    stiff = (*layer_values, r.E, r.J, s.spacing)
    sources = {
        "E": r.E.describe(),
        "J": r.J.describe(),
        "spacing": s.spacing.describe(),
        "Q": v.Q.describe(),
        "h_track": f"{_weakest(stiff)}: derived by Eq. (8) from rho, E, J, spacing (the weakest status of its "
                   "inputs)",
        "m_track": f"{_weakest((*stiff, r.mass, s.mass))}: derived by Eq. (8) from m0, rho, E, J, spacing (the "
                   "weakest status of its inputs)",
        "m_nsm": v.m_nsm.describe(),
        "natural_period_paper": "derived: no printed value for a built case; the computed T_n",
        "rho_zstatic": "derived: equal to rho (no printed value for a built case)",
        "rho": f"{_weakest(layer_values)}: derived by Eq. (3), the four layers in series (the weakest status of "
               "the layers)",
        "layers": _weakest((p.stiffness, s.stiffness, b.stiffness, g.stiffness)) + ": " + "; ".join(
            f"{n} {x.describe()}" for n, x in zip(LAYER_NAMES, (p.stiffness, s.stiffness, b.stiffness,
                                                                 g.stiffness))),
        "m0": (f"derived: rail mass + {share:g} × sleeper mass per rail seat / spacing "
               f"({r.mass.value:g} + {share:g} × {s.mass_per_seat:g} / {spacing:g} kg/m); "
               f"rail mass {r.mass.describe()}; sleeper mass {s.mass.describe()}"),
    }
    return Case(
        E=E, J=J, spacing=spacing, Q=v.Q.value, m_nsm=v.m_nsm.value, layers=layers, m0=float(m0),
        choices=(("rail", r.name), ("sleeper", s.name), ("pad", p.name), ("ballast", b.name),
                 ("subgrade", g.name), ("vehicle", v.name)),
        sources=MappingProxyType(sources), sleeper_share=share,
    )


def _weakest(values) -> str:
    """The least certain status among ``values`` (verified < paper < secondary < derived <
    illustrative): the status of a value put together from them."""
    rank = ("verified", "paper", "secondary", "derived", "illustrative")
    return max((v.status for v in values), key=rank.index)


def _check_share(value):
    return check("sleeper_share", value, "-", 0.0, 1.0)
