"""The track as a beam on elastic supports: Section 2 and Eq. (8) of the paper [1]_.

The rail (modulus E, second moment of area J) rests on sleepers at spacing ℓ, each
support a spring of stiffness ρ (the "reaction coefficient" ρ = R/w, the layers
under the rail in series, Eq. 3). Zimmermann's solution of the beam equation (Eq. 1)
smears the supports into a Winkler foundation of modulus k = ρ/ℓ, with the
characteristic length L = (4 E J ℓ / ρ)^(1/4). Everything in this module follows
from it:

* the share of the wheel load taken by one sleeper, Ā = ℓ / (2L) (Eq. 2);
* the static deflection under the wheel, z = Q / (2 k L) = Q Ā / ρ;
* the track's dynamic stiffness h_TRACK = 2 k L = ρ / Ā (Eq. 8);
* the participating track mass m_TRACK = 2 m₀ L (Eq. 8);
* the natural period of the unsprung mass on them, T_n (Section 4).

:func:`track_model` runs the whole chain — layers → ρ_total (Eq. 3) → h_TRACK, m_TRACK
(Eq. 8) → T_n — and returns one :class:`TrackModel`, the one record of the track under the
wheel that the presets, the dashboards, the design functions and the model comparison read:
it stores what the track is made of, and derives the rest as properties.

Erratum
-------
The extracted paper prints Eq. (2) and the case-study z_static with a *square*
root. Both need the **fourth** root: only (ℓ³/(E J ρ³))^(1/4) gives the paper's own
1.524228617e-5 mm/N and z_static = 0.606 mm, and only the fourth root makes Eq. (2)
consistent with Eq. (8) (h_TRACK = ρ/Ā). See ``tests/test_track.py``.

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository); Eq. numbers as printed there.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._validation import as_output, check

__all__ = [
    "total_stiffness",
    "characteristic_length",
    "static_reaction_ratio",
    "static_deflection",
    "deflection_line",
    "dynamic_stiffness",
    "participating_mass",
    "natural_period",
    "TrackModel",
    "track_model",
]

_SQRT8 = 2.0 * np.sqrt(2.0)


def _beam(E, J, rho, spacing):
    """Validate the four track parameters shared by the Zimmermann formulas."""
    return (
        check("E", E, "Pa", 0.0, low_open=True),
        check("J", J, "m^4", 0.0, low_open=True),
        check("rho", rho, "N/m", 0.0, low_open=True),
        check("spacing", spacing, "m", 0.0, low_open=True),
    )


def total_stiffness(layers):
    r"""Static stiffness of the track's layers in series, Eq. (3).

    .. math:: \frac{1}{\rho_{total}} = \sum_{i=1}^{v} \frac{1}{\rho_i}

    Parameters
    ----------
    layers : sequence of array_like
        Stiffness of each layer under one rail seat (rail pad, sleeper, ballast,
        subgrade, …), in any order; the layers run along the first axis and may
        themselves be arrays that broadcast together (for sweeps). [N/m]

    Returns
    -------
    float or ndarray
        ρ_total. [N/m]

    Notes
    -----
    Valid for any positive finite stiffnesses; the total is always below the softest
    layer. An empty list raises ``ValueError``.

    Examples
    --------
    Two 100 kN/mm layers in series make 50 kN/mm:

    >>> total_stiffness([100e6, 100e6])
    50000000.0
    """
    if isinstance(layers, (str, bytes)):
        raise TypeError(f"layers must be a sequence of stiffnesses [N/m]; got {layers!r}")
    try:
        items = list(layers)
    except TypeError:
        items = [layers]
    if not items:
        raise ValueError(
            "layers [N/m] must hold at least one layer stiffness in (0, inf); got an empty list."
        )
    compliances = [
        1.0 / check(f"layers[{i}]", layer, "N/m", 0.0, low_open=True)
        for i, layer in enumerate(items)
    ]
    return as_output(1.0 / sum(np.broadcast_arrays(*compliances)))


def characteristic_length(E, J, rho, spacing):
    r"""Zimmermann's characteristic length of the rail on its supports.

    .. math:: L = \left(\frac{4 E J \ell}{\rho}\right)^{1/4}

    Parameters
    ----------
    E : array_like
        Young's modulus of the rail. [Pa]
    J : array_like
        Second moment of area of the rail. [m⁴]
    rho : array_like
        Support stiffness ρ_total of one rail seat, Eq. (3). [N/m]
    spacing : array_like
        Sleeper spacing ℓ. [m]

    Returns
    -------
    float or ndarray
        L. [m]

    Examples
    --------
    >>> round(characteristic_length(210e9, 3.06e-5, 85.396e6, 0.6), 4)
    0.6519
    """
    E, J, rho, spacing = _beam(E, J, rho, spacing)
    return as_output(_length(E, J, rho, spacing))


def _length(E, J, rho, spacing):
    return (4.0 * E * J * spacing / rho) ** 0.25


def static_reaction_ratio(E, J, rho, spacing):
    r"""Share of the wheel load carried by the sleeper under the wheel, Eq. (2).

    .. math:: \bar{A} = \frac{R_{stat}}{Q_{wheel}}
              = \frac{1}{2\sqrt{2}} \left(\frac{\ell^3 \rho}{E J}\right)^{1/4}
              = \frac{\ell}{2 L}

    Parameters
    ----------
    E : array_like
        Young's modulus of the rail. [Pa]
    J : array_like
        Second moment of area of the rail. [m⁴]
    rho : array_like
        Support stiffness ρ_total of one rail seat. [N/m]
    spacing : array_like
        Sleeper spacing ℓ. [m]

    Returns
    -------
    float or ndarray
        Ā. [-]

    Notes
    -----
    **Erratum:** the extracted paper prints a square root; the fourth root is the
    one that reproduces its numbers (module docstring). Meaningful while Ā < 1
    (the sleeper under the wheel cannot carry more than the wheel).

    Examples
    --------
    The paper's case study (ρ = 85 396 N/mm): the sleeper under the wheel takes 46 %.

    >>> round(static_reaction_ratio(210e9, 3.06e-5, 85.396e6, 0.6), 4)
    0.4602
    """
    E, J, rho, spacing = _beam(E, J, rho, spacing)
    return as_output(_ratio(E, J, rho, spacing))


def _ratio(E, J, rho, spacing):
    return (spacing**3 * rho / (E * J)) ** 0.25 / _SQRT8


def static_deflection(Q, E, J, rho, spacing):
    r"""Static deflection of the rail under the wheel (the case study's z_static).

    .. math:: z_{static} = \frac{Q_{wheel}}{2\sqrt{2}}
              \left(\frac{\ell^3}{E J \rho^3}\right)^{1/4}
              = \frac{\bar{A}\, Q_{wheel}}{\rho} = \frac{Q_{wheel}}{h_{TRACK}}

    Parameters
    ----------
    Q : array_like
        Static wheel load. [N]
    E, J, rho, spacing : array_like
        As in :func:`static_reaction_ratio`. [Pa], [m⁴], [N/m], [m]

    Returns
    -------
    float or ndarray
        z_static. [m]

    Notes
    -----
    **Erratum:** printed with a square root; the fourth root gives the paper's
    1.524228617e-5 mm/N and 0.606 mm. The paper uses ρ = 85 396 N/mm here, the
    *number* of its h_TRACK (8539.6 t/m); the ρ that gives that h_TRACK by Eq. (8)
    is about 30.4 kN/mm, and then z_static = Q/h_TRACK ≈ 1.32 mm (see
    :mod:`railnb.presets`).

    Examples
    --------
    >>> round(static_deflection(112.5e3, 210e9, 3.06e-5, 85.396e6, 0.6) * 1e3, 3)
    0.606
    """
    Q = check("Q", Q, "N", 0.0)
    E, J, rho, spacing = _beam(E, J, rho, spacing)
    return as_output(Q * _ratio(E, J, rho, spacing) / rho)


def deflection_line(x, Q, E, J, rho, spacing):
    r"""Deflection of the rail along the track under one wheel (Zimmermann, Eq. 1).

    The solution of Eq. (1) for a point load on a Winkler foundation k = ρ/ℓ:

    .. math:: w(x) = z_{static}\, e^{-|x|/L}
              \left(\cos\frac{|x|}{L} + \sin\frac{|x|}{L}\right)

    The reaction of a sleeper at x is ρ·w(x); at x = 0 it is Ā·Q (Eq. 2). (The paper
    writes y for this line; railnb keeps y for the normalised deflection of Eq. 10.)

    Parameters
    ----------
    x : array_like
        Distance from the wheel along the rail. [m]
    Q : array_like
        Static wheel load. [N]
    E, J, rho, spacing : array_like
        As in :func:`static_reaction_ratio`. [Pa], [m⁴], [N/m], [m]

    Returns
    -------
    float or ndarray
        Deflection w(x), positive downwards. [m]

    Notes
    -----
    The rail lifts (w < 0) beyond x = 3πL/4, by at most 4.3 % of z_static.

    Examples
    --------
    Under the wheel it equals :func:`static_deflection`:

    >>> round(deflection_line(0.0, 112.5e3, 210e9, 3.06e-5, 85.396e6, 0.6) * 1e3, 3)
    0.606
    """
    x = check("x", x, "m")
    Q = check("Q", Q, "N", 0.0)
    E, J, rho, spacing = _beam(E, J, rho, spacing)
    L = _length(E, J, rho, spacing)
    s = np.abs(x) / L
    z0 = Q * _ratio(E, J, rho, spacing) / rho
    return as_output(z0 * np.exp(-s) * (np.cos(s) + np.sin(s)))


def dynamic_stiffness(E, J, rho, spacing):
    r"""Dynamic stiffness of the track under the wheel, h_TRACK, Eq. (8).

    .. math:: h_{TRACK} = 2\sqrt{2}\,
              \left(\frac{E J \rho_{total}^3}{\ell^3}\right)^{1/4}
              = \frac{\rho_{total}}{\bar{A}} = 2 k L

    Parameters
    ----------
    E, J, rho, spacing : array_like
        As in :func:`static_reaction_ratio`. [Pa], [m⁴], [N/m], [m]

    Returns
    -------
    float or ndarray
        h_TRACK, the wheel load per unit deflection under the wheel. [N/m]

    Examples
    --------
    The ρ that reproduces the paper's h_TRACK = 8539.6 t/m (1 t = 10 kN):

    >>> round(dynamic_stiffness(210e9, 3.06e-5, 30.3408e6, 0.6) / 1e4, 1)
    8539.6
    """
    E, J, rho, spacing = _beam(E, J, rho, spacing)
    return as_output(_SQRT8 * (E * J * rho**3 / spacing**3) ** 0.25)


def participating_mass(m0, E, J, rho, spacing):
    r"""Track mass that moves with the wheel, m_TRACK, Eq. (8).

    .. math:: m_{TRACK} = 2\sqrt{2}\, m_0
              \left(\frac{E J \ell}{\rho_{total}}\right)^{1/4} = 2 m_0 L

    Parameters
    ----------
    m0 : array_like
        Track mass per unit length taking part in the motion (rail, share of
        sleepers and ballast). [kg/m]
    E, J, rho, spacing : array_like
        As in :func:`static_reaction_ratio`. [Pa], [m⁴], [N/m], [m]

    Returns
    -------
    float or ndarray
        m_TRACK. [kg]

    Notes
    -----
    The paper gives m_TRACK = 0.426 t for its case study but not m₀; with the ρ
    that matches its h_TRACK that implies m₀ ≈ 252 kg/m (see :mod:`railnb.presets`).

    Examples
    --------
    >>> round(participating_mass(252.26, 210e9, 3.06e-5, 30.3408e6, 0.6), 1)
    426.0
    """
    m0 = check("m0", m0, "kg/m", 0.0)
    E, J, rho, spacing = _beam(E, J, rho, spacing)
    return as_output(_SQRT8 * m0 * (E * J * spacing / rho) ** 0.25)


def natural_period(h, m_nsm, m_track):
    r"""Natural period of the unsprung mass on the track, T_n (Section 4).

    .. math:: T_n = 2\pi \sqrt{\frac{m_{NSM} + m_{TRACK}}{h_{TRACK}}}

    Parameters
    ----------
    h : array_like
        Dynamic stiffness h_TRACK. [N/m]
    m_nsm : array_like
        Non-suspended (unsprung) mass on the wheel. [kg]
    m_track : array_like
        Participating track mass m_TRACK. [kg]

    Returns
    -------
    float or ndarray
        T_n. [s]

    Notes
    -----
    The paper uses "T_n = 0.0307 s as calculated above" but computes it nowhere;
    its own h_TRACK = 8539.6 t/m (1 t = 10 kN) and 1.426 t give 0.0257 s, and
    0.0307 s would need a moving mass of about 2.0 t.

    Examples
    --------
    >>> round(natural_period(85.396e6, 1000.0, 426.0), 4)
    0.0257
    """
    h = check("h", h, "N/m", 0.0, low_open=True)
    m_nsm = check("m_nsm", m_nsm, "kg", 0.0, low_open=True)
    m_track = check("m_track", m_track, "kg", 0.0)
    return as_output(2.0 * np.pi * np.sqrt((m_nsm + m_track) / h))


class TrackModel(NamedTuple):
    """The track under the wheel as the paper models it: what it is made of, and what follows.

    Stores ρ_total, the rail (E, J), the sleeper spacing ℓ, the track mass per metre m₀,
    the unsprung mass m_NSM and the damping ratio ζ; h_TRACK, m_TRACK, Ā, T_n and the masses
    are derived from them on every read (properties), so that they cannot disagree. Built
    by :func:`track_model` from the layers; scalars in, floats out; arrays broadcast.
    """

    #: ρ_total, the layers in series (Eq. 3). [N/m]
    rho: object
    #: Young's modulus of the rail. [Pa]
    E: object
    #: Second moment of area of the rail. [m⁴]
    J: object
    #: Sleeper spacing ℓ. [m]
    spacing: object
    #: Track mass per metre taking part in the motion. [kg/m]
    m0: object
    #: Non-suspended (unsprung) mass on the wheel. [kg]
    m_nsm: object
    #: ζ = Γ / (2√(h_TRACK M)), Eq. (5); 0 in the paper. [-]
    damping_ratio: object = 0.0

    @property
    def h_track(self):
        """h_TRACK by Eq. (8), :func:`dynamic_stiffness`. [N/m]"""
        return dynamic_stiffness(self.E, self.J, self.rho, self.spacing)

    @property
    def m_track(self):
        """m_TRACK by Eq. (8), :func:`participating_mass`. [kg]"""
        return participating_mass(self.m0, self.E, self.J, self.rho, self.spacing)

    @property
    def reaction_ratio(self):
        """Ā, the share of the wheel load on the sleeper under the wheel (Eq. 2). [-]"""
        return static_reaction_ratio(self.E, self.J, self.rho, self.spacing)

    @property
    def characteristic_length(self):
        """Zimmermann's L, :func:`characteristic_length`. [m]"""
        return characteristic_length(self.E, self.J, self.rho, self.spacing)

    @property
    def moving_mass(self):
        """M = m_NSM + m_TRACK. [kg]"""
        return self.m_nsm + self.m_track

    @property
    def mass_ratio(self):
        """m_NSM / M, the factor between y and z/α (Eq. 10). [-]"""
        return self.m_nsm / self.moving_mass

    @property
    def natural_period(self):
        """T_n, :func:`natural_period`. [s]"""
        return natural_period(self.h_track, self.m_nsm, self.m_track)

    @property
    def damping(self):
        """Γ = 2ζ√(h_TRACK M). [N·s/m]"""
        return as_output(2.0 * self.damping_ratio * np.sqrt(self.h_track * self.moving_mass))


def track_model(layers, E, J, spacing, m0, m_nsm, damping_ratio=0.0):
    r"""The track under the wheel from its layers: ρ_total, h_TRACK, m_TRACK and T_n.

    .. math:: \frac{1}{\rho_{total}} = \sum_i \frac{1}{\rho_i}, \quad
              h_{TRACK} = 2\sqrt{2}\left(\frac{E J \rho_{total}^3}{\ell^3}\right)^{1/4}, \quad
              m_{TRACK} = 2\sqrt{2}\, m_0 \left(\frac{E J \ell}{\rho_{total}}\right)^{1/4}, \quad
              T_n = 2\pi \sqrt{\frac{m_{NSM} + m_{TRACK}}{h_{TRACK}}}

    Parameters
    ----------
    layers : sequence of array_like
        Layer stiffnesses per rail seat, in series (Eq. 3, :func:`total_stiffness`). [N/m]
    E : array_like
        Young's modulus of the rail. [Pa]
    J : array_like
        Second moment of area of the rail. [m⁴]
    spacing : array_like
        Sleeper spacing ℓ. [m]
    m0 : array_like
        Track mass per metre taking part in the motion. [kg/m]
    m_nsm : array_like
        Non-suspended (unsprung) mass on the wheel. [kg]
    damping_ratio : array_like, optional
        ζ of the track under the wheel, ≥ 0; 0 (default) in the paper. [-]

    Returns
    -------
    TrackModel
        ``rho``, ``E``, ``J``, ``spacing``, ``m0``, ``m_nsm``, ``damping_ratio`` as given
        (ρ from the layers); ``h_track`` [N/m], ``m_track`` [kg], ``reaction_ratio`` [-],
        ``natural_period`` [s], ``moving_mass`` [kg], ``mass_ratio`` [-] derived.

    Examples
    --------
    Two layers that put ρ_total at the value matching the paper's h_TRACK = 8539.6 t/m
    (1 t = 10 kN), with m₀ = 252.26 kg/m and m_NSM = 1 t:

    >>> t = track_model([60.6816e6, 60.6816e6], 210e9, 3.06e-5, 0.6, 252.26, 1000.0)
    >>> round(t.rho / 1e6, 4), round(t.h_track / 1e4, 1), round(t.m_track, 1), round(t.natural_period, 4)
    (30.3408, 8539.6, 426.0, 0.0257)
    """
    rho = total_stiffness(layers)
    E, J, _, spacing = _beam(E, J, rho, spacing)
    m0 = check("m0", m0, "kg/m", 0.0)
    m_nsm = check("m_nsm", m_nsm, "kg", 0.0, low_open=True)
    damping_ratio = check("damping_ratio", damping_ratio, "-", 0.0)
    return TrackModel(rho, as_output(E), as_output(J), as_output(spacing), as_output(m0), as_output(m_nsm),
                      as_output(damping_ratio))
