r"""The wheel on a discretely supported rail with Hertz contact: the peers' model, fast.

The paper's model is the unsprung mass plus a participating track mass on one spring
h_TRACK. Here the rail is a beam on discrete sleepers and the wheel touches it through a
Hertz contact spring, as in ROSE, STEM, railFE and DIFF (TTB-2D has the rail, pads, sleepers
and ballast but no Hertz spring) — the model the paper's is an idealisation of, so that
:mod:`railnb.model_comparison` can say where it holds.

The equations
-------------
The rail, per rail, an Euler–Bernoulli beam (optionally Timoshenko, with shear
stiffness κGA and rotary inertia ρI) of bending stiffness EJ and mass m_r per metre,
deflection w(x, t) downward positive, loaded by the contact force P at the wheel x_w = Vt
and held at every sleeper x_j = jℓ by a rail pad (k_p, c_p) on a sleeper of mass m_s
(per rail seat) on a foundation (k_b, c_b: ballast and subgrade in series):

.. math::
    EJ\, w'''' + m_r \ddot w = P(t)\, \delta(x - Vt)
        - \sum_j R_j(t)\, \delta(x - x_j), \qquad
    R_j = k_p (w(x_j) - w_{s,j}) + c_p (\dot w(x_j) - \dot w_{s,j}),

.. math::
    m_s \ddot w_{s,j} + c_b \dot w_{s,j} + k_b w_{s,j} = R_j .

The wheel, of unsprung mass m_w under the static wheel load Q (and optionally a primary
suspension k₁, c₁ to a sprung mass m₁), rides on the rail surface w + η, with η(s) the
profile's dip under the wheel (downward positive; s the wheel's position from the
defect's start):

.. math::
    m_w \ddot u_w = Q - P, \qquad
    P = C_H\, \delta^{3/2}\ \text{for}\ \delta > 0,\quad P = 0\ \text{otherwise},
    \qquad \delta = u_w - w(x_w) - \eta(s).

P is the wheel–rail **contact force**; R_j the **rail-seat force** (the pad force on the
sleeper, what :attr:`RunResult.rail_seat_force` reports for the sleeper nearest the
wheel). The linearised option replaces Hertz' law by P = Q + k_H(δ − δ₀),
k_H = (3/2) C_H^{2/3} Q^{1/3}, still unable to pull (P ≥ 0).

Statically the track is the paper's Zimmermann beam with ρ_total = k_p k_b/(k_p + k_b)
(Eq. 3) and k = ρ_total/ℓ (:mod:`railnb.track`); the discreteness makes the deflection
under the wheel vary between the sleeper and mid-span (±0.33 % for the case study,
:attr:`DiscreteTrack.deflection_ripple`).

How it is solved
----------------
The track is linear and periodic; only the contact is not. The rail is a finite-element
ring of ``length/spacing`` spans in Bloch modes, integrated exactly between time steps,
with the contact solved implicitly per step (see :mod:`railnb._interaction`, which says
what was chosen and why); a run at 300 km/h over a 5.35 m dip is timed against a
plain Newmark finite track in ``benchmarks/interaction.py``.

Resolution is checked, not assumed: :func:`run` refuses a time step with fewer than
10 steps per pinned–pinned period or per contact period (default 20), fewer than 20
steps along the profile's shortest feature, fewer than 8 elements per bending wavelength
at the highest of those frequencies, or a ring shorter than 30 characteristic lengths
of the Zimmermann beam, for which waves that run round the ring come back to the wheel.

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Eq. (3) and (8).
.. [2] K. L. Knothe, S. L. Grassie, "Modelling of railway track and vehicle/track
   interaction at high frequencies", Vehicle System Dynamics 22 (1993) 209–262
   (not read; the standard formulation above is the one the peers code: ROSE, STEM, railFE).
.. [3] H. H. Jenkins et al., "The effect of track and vehicle parameters on wheel/rail
   vertical dynamic forces", Railway Engineering Journal 3 (1974) 2–16 (not read).
.. [4] Hertz: C_H ≈ 9.4e10 N/m^1.5 for a 0.46 m wheel on UIC60, a value common in the
   literature (railnb's notes; not checked against a primary source), which linearised at
   Q = 112.5 kN gives k_H ≈ 1.5 GN/m; C. Esveld, *Modern Railway Track*, 2nd ed., 2001, quotes
   1.4 GN/m (not read for this).
.. [5] Model parameters of a ballasted track, Mathematical Problems in Engineering
   2017, article 5872419, Table 1 (read): pad 225 kN/mm with loss factor 0.25, half
   sleeper 170 kg, ballast 20 kN/mm per half sleeper with loss factor 1.
.. [6] Z. Friedman, J. B. Kosmatka, "An improved two-node Timoshenko beam finite
   element", Computers & Structures 47 (1993) 473–481 (not read; the element's
   matrices reduce to the Euler–Bernoulli ones at zero shear flexibility, tested).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import _interaction as _engine
from . import presets as _presets
from . import track as _track
from ._validation import check

__all__ = [
    "DiscreteTrack",
    "Wheel",
    "Profile",
    "cosine_dip",
    "dipped_joint",
    "sampled_profile",
    "flat",
    "RunResult",
    "RunTooShort",
    "run",
    "moving_load",
    "UIC60_MASS",
    "UIC60_SHEAR_STIFFNESS",
    "STEEL_DENSITY",
    "PAD_LOSS_FACTOR",
    "PAD_DAMPING_FREQUENCY",
    "FOUNDATION_LOSS_FACTOR",
    "FOUNDATION_DAMPING_FREQUENCY",
]

#: Mass of a UIC60 (60E1) rail per metre, from :data:`railnb.presets.RAILS` (the paper
#: prints none). [kg/m]
UIC60_MASS = _presets.RAILS["60E1"].mass.value

#: Shear stiffness κGA of a UIC60 rail for a Timoshenko beam: κ ≈ 0.4, G = 81 GPa,
#: A = 7.67e-3 m² (typical values, not from a table of :mod:`railnb.presets`). [N]
UIC60_SHEAR_STIFFNESS = 0.4 * 81e9 * 7.67e-3
#: Density of rail steel, for the rotary inertia ρJ of a Timoshenko rail (typical). [kg/m³]
STEEL_DENSITY = 7850.0

#: Loss factor η_p of the rail pad in :meth:`DiscreteTrack.from_case`'s illustrative
#: damping, c_p = η_p k_p/(2π f_p): the pad's loss factor of [5]. [-]
PAD_LOSS_FACTOR = 0.25
#: The frequency f_p at which the pad's damping matches its loss factor. [Hz]
PAD_DAMPING_FREQUENCY = 300.0
#: Loss factor η_b of the foundation (ballast and subgrade), c_b = η_b k_b/(2π f_b):
#: the ballast's loss factor of [5]. [-]
FOUNDATION_LOSS_FACTOR = 1.0
#: The frequency f_b at which the foundation's damping matches its loss factor. [Hz]
FOUNDATION_DAMPING_FREQUENCY = 100.0

_MIN_PER_PERIOD = 10  # steps per pinned–pinned and per contact period: refused below
_DEFAULT_PER_PERIOD = 20
_MIN_PER_FEATURE = 20  # steps along the profile's shortest feature
_MIN_PER_WAVE = 8  # elements per bending wavelength at the highest resolved frequency
# A rail element's interior is taken quasi-statically (its share under the load, clamped at
# both ends, BlochTrack.interior_compliance): the clamped element's first mode must lie well
# above the highest frequency the model resolves. On the Euler–Bernoulli rail ℓ/4 puts it 9×
# above for the case study; a Timoshenko rail's shear lowers it (UIC60: ℓ/4 only 1.2×, and the
# contact force then converged slowly in the elements), so its elements follow from it.
_ELEMENT_OVER_CUT = 8  # a Timoshenko rail's default element: its clamped mode ≥ 8× the cut
_MIN_ELEMENT_OVER_CUT = 4  # refused below 4×
_MIN_RING = 30.0  # ring length in characteristic lengths L of the Zimmermann beam
_DEFAULT_RING = 60.0
_MAX_PER_SPAN = 20000  # steps per sleeper span: below ~1 m/s the coefficient tables grow too big


def _longest_element(track, omega):
    """The longest rail element whose first mode clamped at both ends is ≥ ``omega`` [rad/s]:
    by Dunkerley, 1/ω² = 1/ω_b² + 1/ω_s² with its bending ω_b = 22.37/h²·√(EJ/m_r) and its
    shear ω_s = π/h·√(κGA/m_r), the root of a h⁴ + b h² = 1/ω², a = m_r/(22.37² EJ),
    b = m_r/(π² κGA) (0 for Euler–Bernoulli). [m]"""
    m, shear = track.rail_mass, track.shear_stiffness
    a = m / (22.373**2 * track.E * track.J)
    b = 0.0 if shear is None else m / (math.pi**2 * shear)
    return math.sqrt((-b + math.sqrt(b * b + 4.0 * a / omega**2)) / (2.0 * a))


def _positive(name, value, unit):
    return _scalar(name, value, unit, 0.0, low_open=True)


def _nonneg(name, value, unit):
    return _scalar(name, value, unit, 0.0)


def _scalar(name, value, unit, low=None, high=None, **kw):
    arr = check(name, value, unit, low, high, **kw)
    if arr.ndim:
        raise ValueError(f"{name} [{unit}] must be a single number; got an array of shape {arr.shape}.")
    return float(arr)


class DiscreteTrack:
    r"""One rail on discrete sleepers: pad, sleeper mass, foundation, repeated every ℓ.

    .. math:: \rho_{total} = \frac{k_p k_b}{k_p + k_b}, \qquad
              c_{cr} = \left(\frac{4 k E J}{m_0^2}\right)^{1/4}, \quad
              k = \frac{\rho_{total}}{\ell}, \quad m_0 = m_r + \frac{m_s}{\ell}

    Parameters
    ----------
    E : float
        Young's modulus of the rail. [Pa]
    J : float
        Second moment of area of the rail. [m⁴]
    rail_mass : float
        Rail mass per metre. [kg/m]
    spacing : float
        Sleeper spacing ℓ. [m]
    pad_stiffness : float
        Rail pad stiffness k_p per rail seat. [N/m]
    pad_damping : float
        Rail pad damping c_p per rail seat. [N·s/m]
    sleeper_mass : float
        Sleeper mass per rail seat (half a sleeper). [kg]
    foundation_stiffness : float
        Foundation stiffness k_b per rail seat (ballast and subgrade in series). [N/m]
    foundation_damping : float
        Foundation damping c_b per rail seat. [N·s/m]
    shear_stiffness : float, optional
        κGA of the rail for a Timoshenko beam (UIC60: κ ≈ 0.4, G = 81 GPa,
        A = 7.67e-3 m² give about 2.5e8 N); None (default) for Euler–Bernoulli. [N]
    rotary_inertia : float, optional
        ρJ of the rail, the rotary inertia per metre (Timoshenko; 0 by default). [kg·m]
    element_size : float, optional
        Largest rail element; default ℓ/4, and for a Timoshenko rail the longest whose first
        mode, clamped at both ends, is 8× above the highest frequency the model resolves for
        the rail's f_pp (ℓ/27 for UIC60 at 0.6 m; :func:`run` refuses it below 4×). [m]
    length : float, optional
        Length of the ring of spans the track is modelled on; default 60
        characteristic lengths L = (4EJℓ/ρ_total)^¼ (51.6 m for the case study),
        rounded up to an even number of spans; refused below 30 L. [m]

    Notes
    -----
    :attr:`pinned_pinned_frequency` is the rail's own between rigid supports: 1425 Hz for
    the Euler–Bernoulli UIC60 at 0.6 m, 1070 Hz for the Timoshenko one (:meth:`with_shear`),
    near the ~1 kHz usually quoted. :attr:`critical_speed` is the track critical speed of
    the rail with its sleepers' mass spread along it (1361 km/h for the case study). The
    model is a ring: no ends to reflect waves; its length is checked
    against the decay of the static deflection line (at 15 L from the load, half the
    shortest ring, e^{-15}) and doubled in the tests (the peak force moves < 0.1 %). That
    holds with the pads' and the foundation's damping; without it the waves a wheel sends
    out run round the ring and come back, and the result depends a little on the ring's
    length (undamped, between the default ring and one twice as long: 0.3 % of the peak
    increment over a 2 m, 0.5 mm dip at 20 m/s, 0.4 % of a moving load's deflection at 50 m/s):
    for a lightly damped track, double ``length`` and compare.

    Examples
    --------
    The case study's layers (:meth:`from_case`): ρ_total is the paper's consistent
    ρ and the smeared deflection its z_static = Q/h_TRACK:

    >>> from railnb.presets import CASE_STUDY
    >>> t = DiscreteTrack.from_case(CASE_STUDY)
    >>> round(t.rho_total / 1e6, 3), round(t.smeared_deflection(112.5e3) * 1e3, 3)
    (30.341, 1.317)
    >>> round(t.pinned_pinned_frequency), round(t.length, 1), round(t.deflection_ripple * 100, 2)
    (1425, 51.6, 0.33)
    """

    def __init__(self, E, J, rail_mass, spacing, pad_stiffness, pad_damping, sleeper_mass,
                 foundation_stiffness, foundation_damping, *, shear_stiffness=None,
                 rotary_inertia=0.0, element_size=None, length=None):
        self.E = _positive("E", E, "Pa")
        self.J = _positive("J", J, "m^4")
        self.rail_mass = _positive("rail_mass", rail_mass, "kg/m")
        self.spacing = _positive("spacing", spacing, "m")
        self.pad_stiffness = _positive("pad_stiffness", pad_stiffness, "N/m")
        self.pad_damping = _nonneg("pad_damping", pad_damping, "N s/m")
        self.sleeper_mass = _positive("sleeper_mass", sleeper_mass, "kg")
        self.foundation_stiffness = _positive("foundation_stiffness", foundation_stiffness, "N/m")
        self.foundation_damping = _nonneg("foundation_damping", foundation_damping, "N s/m")
        self.shear_stiffness = None if shear_stiffness is None else _positive(
            "shear_stiffness", shear_stiffness, "N")
        self.rotary_inertia = _nonneg("rotary_inertia", rotary_inertia, "kg m")
        self._element_size = element_size  # as given: None follows the rail's default
        if element_size is None:
            self.elements_per_span = 4
            if self.shear_stiffness is not None:  # a Timoshenko rail: by its clamped element
                most = _longest_element(self, _ELEMENT_OVER_CUT * _cut(self))  # the cut for f_pp
                self.elements_per_span = max(4, int(math.ceil(self.spacing / most - 1e-9)))
        else:
            size = _scalar("element_size", element_size, "m", 0.0, self.spacing, low_open=True,
                           hint="An element cannot be longer than a span.")
            self.elements_per_span = int(math.ceil(self.spacing / size - 1e-9))
        L = self.characteristic_length
        if length is None:
            length = _DEFAULT_RING * L
        else:
            length = _scalar(
                "length", length, "m", _MIN_RING * L, None,
                hint=f"A ring shorter than {_MIN_RING:g} characteristic lengths "
                f"(L = {L:.4g} m) lets waves that run round it come back to the wheel; "
                "pass a longer track.")
        spans = int(math.ceil(length / self.spacing - 1e-9))
        self.spans = spans + (spans % 2)

    @classmethod
    def from_case(cls, case, *, rail_mass=None, pad_damping=None, foundation_damping=None,
                  **options):
        """The discrete track of a :class:`railnb.presets.CaseStudy`'s four layers.

        Mapping of Eq. (3)'s layers (rail pad, sleeper, ballast, subgrade in series):

        * k_p = pad and sleeper in series — the sleeper's bending stiffness is kept,
          in series with the pad it sits under, so that ρ_total = k_p k_b/(k_p + k_b)
          equals the case's ρ and the static track equals the paper's;
        * k_b = ballast and subgrade in series;
        * sleeper mass per rail seat m_s = (m₀ − m_r)·ℓ, so that the smeared mass
          m_r + m_s/ℓ is the case's m₀ and Eq. (8) gives the same m_TRACK (0.426 t):
          115 kg for the case study (a B70 sleeper weighs about 280 kg, 140 kg a seat,
          :data:`railnb.presets.SLEEPERS`; the paper's m_TRACK implies less), and half
          the preset sleeper for a :func:`railnb.presets.build_case` case;
        * damping (illustrative, the paper has none): c_p = η_p k_p/ω_p with the pad
          loss factor η_p = 0.25 at 300 Hz, c_b = η_b k_b/ω_b with η_b = 1 at 100 Hz,
          the loss factors of [5] (30 and 56 kN·s/m for the case study;
          :data:`PAD_LOSS_FACTOR`, :data:`FOUNDATION_LOSS_FACTOR` and their frequencies).

        Parameters
        ----------
        case : railnb.presets.CaseStudy
            The case (E, J, spacing, layers, m0).
        rail_mass : float, optional
            Rail mass per metre; by default that of the case's rail preset (a
            :func:`railnb.presets.build_case` case), else UIC60's, 60.21 kg/m. [kg/m]
        pad_damping, foundation_damping : float, optional
            Override the illustrative damping. [N·s/m]
        **options
            Keywords of :class:`DiscreteTrack` (element_size, length, shear_stiffness, …).

        Returns
        -------
        DiscreteTrack

        Examples
        --------
        >>> from railnb.presets import CASE_STUDY
        >>> t = DiscreteTrack.from_case(CASE_STUDY)
        >>> round(t.sleeper_mass), round(t.pad_damping / 1e3), round(t.foundation_damping / 1e3)
        (115, 30, 56)
        >>> from railnb.presets import build_case
        >>> b = DiscreteTrack.from_case(build_case(rail="54E1", sleeper="timber"))
        >>> round(b.rail_mass, 2), round(b.sleeper_mass), round(b.rho_total / 1e6, 1)
        (54.77, 40, 50.3)
        """
        if rail_mass is None:
            rail = dict(getattr(case, "choices", ())).get("rail", "60E1")
            rail_mass = _presets.RAILS[rail].mass.value
        pad, sleeper, ballast, subgrade = case.layers
        kp = 1.0 / (1.0 / pad + 1.0 / sleeper)
        kb = 1.0 / (1.0 / ballast + 1.0 / subgrade)
        ms = (case.m0 - rail_mass) * case.spacing
        if ms <= 0:
            raise ValueError(
                f"rail_mass [kg/m] must be below the case's m0 = {case.m0:.4g} kg/m for the "
                f"sleeper mass (m0 - rail_mass)·spacing to be positive; got {rail_mass!r}.")
        if pad_damping is None:
            pad_damping = PAD_LOSS_FACTOR * kp / (2 * np.pi * PAD_DAMPING_FREQUENCY)
        if foundation_damping is None:
            foundation_damping = FOUNDATION_LOSS_FACTOR * kb / (2 * np.pi * FOUNDATION_DAMPING_FREQUENCY)
        cp, cb = pad_damping, foundation_damping
        return cls(case.E, case.J, rail_mass, case.spacing, kp, cp, ms, kb, cb, **options)

    def replace(self, **changes):
        """A copy with some parameters changed (constructor names)."""
        kw = dict(E=self.E, J=self.J, rail_mass=self.rail_mass, spacing=self.spacing,
                  pad_stiffness=self.pad_stiffness, pad_damping=self.pad_damping,
                  sleeper_mass=self.sleeper_mass, foundation_stiffness=self.foundation_stiffness,
                  foundation_damping=self.foundation_damping, shear_stiffness=self.shear_stiffness,
                  rotary_inertia=self.rotary_inertia,
                  element_size=self._element_size,
                  length=self.spans * self.spacing)
        if "spacing" in changes and "element_size" not in changes and self._element_size is not None:
            kw["element_size"] = changes["spacing"] / self.elements_per_span
        if ("spacing" in changes or "pad_stiffness" in changes
                or "foundation_stiffness" in changes) and "length" not in changes:
            kw["length"] = None
        kw.update(changes)
        return DiscreteTrack(**kw)

    def __repr__(self):
        return (f"DiscreteTrack(E={self.E:g}, J={self.J:g}, rail_mass={self.rail_mass:g}, "
                f"spacing={self.spacing:g}, pad_stiffness={self.pad_stiffness:g}, "
                f"pad_damping={self.pad_damping:g}, sleeper_mass={self.sleeper_mass:g}, "
                f"foundation_stiffness={self.foundation_stiffness:g}, "
                f"foundation_damping={self.foundation_damping:g}, elements_per_span="
                f"{self.elements_per_span}, spans={self.spans})")

    # --- derived quantities ----------------------------------------------------------
    @property
    def rho_total(self) -> float:
        """Static support stiffness per rail seat, pad and foundation in series. [N/m]"""
        return 1.0 / (1.0 / self.pad_stiffness + 1.0 / self.foundation_stiffness)

    @property
    def characteristic_length(self) -> float:
        """Zimmermann's L = (4EJℓ/ρ_total)^¼. [m]"""
        return float(_track.characteristic_length(self.E, self.J, self.rho_total, self.spacing))

    @property
    def length(self) -> float:
        """Length of the modelled ring. [m]"""
        return self.spans * self.spacing

    @property
    def element_size(self) -> float:
        """Rail element length. [m]"""
        return self.spacing / self.elements_per_span

    @property
    def shear_length(self):
        """√(EJ/κGA) of a Timoshenko rail (0.16 m for UIC60), None for Euler–Bernoulli. [m]"""
        if self.shear_stiffness is None:
            return None
        return math.sqrt(self.E * self.J / self.shear_stiffness)

    @property
    def smeared_mass(self) -> float:
        """m₀ = m_r + m_s/ℓ: the rail and its sleepers per metre, the mass of Eq. (8). [kg/m]"""
        return self.rail_mass + self.sleeper_mass / self.spacing

    @property
    def critical_speed(self) -> float:
        r"""The track critical speed of this track: the rail with its sleepers' mass spread along it.

        .. math:: c_{cr} = \left(\frac{4 k E J}{m_0^2}\right)^{1/4}, \qquad
                  k = \frac{\rho_{total}}{\ell}, \quad m_0 = m_r + \frac{m_s}{\ell}

        :func:`railnb.winkler.critical_speed` of the smeared track: below the sleepers' own
        resonance on the pads (240 Hz for the case study) they move with the rail, so their
        mass counts. The rail's mass alone would give a speed twice as high (2786 against
        1361 km/h for the case study), one the discrete track never reaches: a load moving on
        it deflects it most near 280 m/s (:func:`run` refuses speeds above 0.9 c_cr). [m/s]

        Examples
        --------
        >>> from railnb.presets import CASE_STUDY
        >>> round(DiscreteTrack.from_case(CASE_STUDY).critical_speed * 3.6)
        1361
        """
        k = self.rho_total / self.spacing
        return (4.0 * k * self.E * self.J / self.smeared_mass**2) ** 0.25

    @property
    def pinned_pinned_frequency(self) -> float:
        r"""The rail's first pinned–pinned frequency: one span ℓ between rigid supports.

        .. math:: \frac{\rho J\, m_r}{\kappa G A}\,\omega^4
                  - \left(m_r + \rho J\, q^2 + \frac{E J\, q^2\, m_r}{\kappa G A}\right)\omega^2
                  + E J\, q^4 = 0, \qquad q = \frac{\pi}{\ell},

        the lower root, f_pp = ω/2π, with the rail's own shear stiffness κGA
        (``shear_stiffness``; none: 1/κGA = 0) and rotary inertia ρJ (``rotary_inertia``).
        For an Euler–Bernoulli rail it is π/(2ℓ²)·√(EJ/m_r). [Hz]

        Notes
        -----
        The simply supported Timoshenko beam's frequency equation (Timoshenko, 1921); the
        tests check it against the discrete track's own wave at the Brillouin-zone edge and
        its Euler–Bernoulli limit. :func:`run` picks its time step and the modes it keeps
        from the Euler–Bernoulli value, the higher, for either rail.

        Examples
        --------
        >>> from railnb.presets import CASE_STUDY
        >>> t = DiscreteTrack.from_case(CASE_STUDY)
        >>> round(t.pinned_pinned_frequency), round(t.with_shear().pinned_pinned_frequency)
        (1425, 1070)
        """
        q2 = (math.pi / self.spacing) ** 2
        EJ, m, rho_j = self.E * self.J, self.rail_mass, self.rotary_inertia
        s = 0.0 if self.shear_stiffness is None else 1.0 / self.shear_stiffness
        a, b, c = rho_j * m * s, m + rho_j * q2 + EJ * q2 * m * s, EJ * q2 * q2
        omega2 = 2.0 * c / (b + math.sqrt(b * b - 4.0 * a * c))  # the lower root, without cancellation
        return math.sqrt(omega2) / (2 * math.pi)

    def with_shear(self, shear_stiffness=UIC60_SHEAR_STIFFNESS, density=STEEL_DENSITY):
        """The same track with a Timoshenko rail: shear stiffness κGA and rotary inertia ρJ.

        Parameters
        ----------
        shear_stiffness : float, optional
            κGA; by default UIC60's (:data:`UIC60_SHEAR_STIFFNESS`). [N]
        density : float, optional
            ρ of the rail, for ρJ; by default steel's (:data:`STEEL_DENSITY`). [kg/m³]

        Returns
        -------
        DiscreteTrack
        """
        return self.replace(shear_stiffness=shear_stiffness,
                            rotary_inertia=_positive("density", density, "kg/m^3") * self.J)

    def smeared_deflection(self, load) -> float:
        """Zimmermann's deflection under a static load on the smeared support. [m]"""
        return float(_track.static_deflection(load, self.E, self.J, self.rho_total, self.spacing))

    def static_deflection(self, load, position):
        """Exact static deflection of this discrete track under a load at ``position``.

        Parameters
        ----------
        load : float
            Static load. [N]
        position : array_like
            Load position from a sleeper. [m]

        Returns
        -------
        ndarray
            Rail deflection under the load, downward positive. [m]
        """
        load = _nonneg("load", load, "N")
        x = check("position", position, "m")
        return self._bloch.static_compliance(np.atleast_1d(x).ravel()).reshape(x.shape) * load

    @property
    def deflection_ripple(self) -> float:
        """Half the difference of the static deflection at mid-span and on a sleeper,
        per the smeared (Zimmermann) deflection: what the discreteness explains. [-]"""
        z = self._bloch.static_compliance(np.array([0.0, self.spacing / 2]))
        return float(abs(z[1] - z[0]) / 2 / (self.smeared_deflection(1.0)))

    @cached_property
    def _bloch(self):
        return _engine.BlochTrack(
            self.E * self.J, self.rail_mass, self.spacing, self.pad_stiffness, self.pad_damping,
            self.sleeper_mass, self.foundation_stiffness, self.foundation_damping,
            self.elements_per_span, self.spans, self.shear_stiffness, self.rotary_inertia)

    def bending_wavelength(self, frequency) -> float:
        """Free bending wavelength of the rail at ``frequency``, 2π(EJ/(m ω²))^¼. [m]"""
        w = 2 * math.pi * frequency
        return 2 * math.pi * (self.E * self.J / (self.rail_mass * w * w)) ** 0.25


class Wheel:
    r"""The unsprung mass on the rail through a Hertz contact, optionally sprung above.

    .. math:: P = C_H\, \delta^{3/2}, \qquad
              k_H = \frac{dP}{d\delta}\Big|_Q = \frac{3}{2} C_H^{2/3} Q^{1/3}

    Parameters
    ----------
    mass : float
        Unsprung mass per wheel (the paper's m_NSM). [kg]
    load : float
        Static wheel load Q, > 0. [N]
    hertz_constant : float, optional
        C_H; 9.4e10 N/m^1.5 for a 0.46 m wheel on UIC60. [N/m^1.5]
    suspension_stiffness : float, optional
        Primary suspension stiffness k₁ to the sprung mass; None (default): no
        suspension. [N/m]
    suspension_damping : float, optional
        Primary suspension damping c₁. [N·s/m]
    sprung_mass : float, optional
        The mass above the primary suspension (bogie share per wheel); required with
        a suspension. [kg]

    Notes
    -----
    The static load is applied to the wheel, so the suspension carries no static
    force: the system is linear above the contact, and where a constant force acts
    does not change its dynamics.

    Examples
    --------
    >>> w = Wheel(1000.0, 112.5e3)
    >>> round(w.contact_stiffness / 1e9, 3), round(w.static_compression * 1e6, 1)
    (1.497, 112.7)
    """

    def __init__(self, mass, load, hertz_constant=9.4e10, *, suspension_stiffness=None,
                 suspension_damping=0.0, sprung_mass=None):
        self.mass = _positive("mass", mass, "kg")
        self.load = _positive("load", load, "N")
        self.hertz_constant = _positive("hertz_constant", hertz_constant, "N/m^1.5")
        if (suspension_stiffness is None) != (sprung_mass is None):
            raise ValueError(
                "suspension_stiffness [N/m] and sprung_mass [kg] go together: pass both for a "
                f"primary suspension, or neither; got {suspension_stiffness!r} and {sprung_mass!r}.")
        self.suspension_stiffness = None if suspension_stiffness is None else _positive(
            "suspension_stiffness", suspension_stiffness, "N/m")
        self.suspension_damping = _nonneg("suspension_damping", suspension_damping, "N s/m")
        self.sprung_mass = None if sprung_mass is None else _positive("sprung_mass", sprung_mass, "kg")

    @property
    def contact_stiffness(self) -> float:
        """Linearised Hertz stiffness at the static load, k_H. [N/m]"""
        return 1.5 * self.hertz_constant ** (2 / 3) * self.load ** (1 / 3)

    @property
    def static_compression(self) -> float:
        """Contact compression under the static load, δ₀ = (Q/C_H)^(2/3). [m]"""
        return (self.load / self.hertz_constant) ** (2 / 3)

    def _suspension(self):
        if self.suspension_stiffness is None:
            return None
        return (self.suspension_stiffness, self.suspension_damping, self.sprung_mass)


# ---------------------------------------------------------------------------------------
# Profiles
# ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Profile:
    """A rail-surface dip η(s) under the wheel, downward positive, zero outside
    [start, end] unless the samples say otherwise.

    Attributes
    ----------
    name : str
        What it is.
    start, end : float
        Where the defect begins and ends, from its start. [m]
    feature : float
        Its shortest feature (a wavelength, a ramp, a sample spacing), which the run's
        step along the track must resolve. [m]
    """

    name: str
    start: float
    end: float
    feature: float
    _fn: object = field(repr=False, compare=False)

    def __call__(self, s):
        """η(s). [m]"""
        return self._fn(np.asarray(s, dtype=float))


def cosine_dip(wavelength, sagitta):
    r"""The paper's isolated cosine dip.

    .. math:: \eta(s) = \frac{\alpha}{2}\left(1 - \cos\frac{2\pi s}{\lambda}\right),
              \quad 0 \le s \le \lambda

    Parameters
    ----------
    wavelength : float
        λ, > 0. [m]
    sagitta : float
        Full depth α, ≥ 0. [m]

    Returns
    -------
    Profile

    Examples
    --------
    >>> p = cosine_dip(5.35, 1e-3)
    >>> float(p(2.675)), float(p(-1.0)), float(p(6.0))
    (0.001, 0.0, 0.0)
    """
    lam = _scalar("wavelength", wavelength, "m", 0.0, low_open=True)
    a = _scalar("sagitta", sagitta, "m", 0.0, 0.5)

    def fn(s):
        inside = (s >= 0) & (s <= lam)
        return np.where(inside, 0.5 * a * (1 - np.cos(2 * np.pi * s / lam)), 0.0)

    return Profile(f"cosine dip, λ = {lam:g} m, α = {a * 1e3:g} mm", 0.0, lam, lam, fn)


def dipped_joint(angle, length=6.0):
    r"""A dipped rail joint: two straight ramps meeting at a kink of total angle θ.

    .. math:: \eta(s) = \frac{\theta}{2}\,\min(s, L - s), \quad 0 \le s \le L

    The rail falls at slope θ/2 over the first half, the joint at s = L/2 turns it by
    θ (Jenkins' kink of total angle 2α; railnb writes θ, ``railnb/data/glossary.md``), whose
    P1 and P2 :func:`railnb.methods.jenkins_p1` and ``jenkins_p2`` estimate, and it
    rises at slope θ/2 back to level at s = L.

    Parameters
    ----------
    angle : float
        Total dip angle θ at the joint, in (0, 0.1]. [rad]
    length : float, optional
        Length of the dipped zone, both ramps; 6 m by default: from 100 km/h up, the
        transient of the ramp's start (a kink of θ/2) has decayed to ~1 % before the joint. [m]

    Returns
    -------
    Profile

    Examples
    --------
    >>> p = dipped_joint(0.01, length=2.0)
    >>> round(float(p(1.0)) * 1e3, 6)
    5.0
    """
    ang = _scalar("angle", angle, "rad", 0.0, 0.1, low_open=True)
    L = _scalar("length", length, "m", 0.0, low_open=True)
    slope = ang / 2

    def fn(s):
        return np.where((s >= 0) & (s <= L), slope * np.minimum(s, L - s), 0.0)

    return Profile(f"dipped joint, θ = {ang * 1e3:g} mrad over {L:g} m", 0.0, L, L / 2, fn)


def sampled_profile(s, w, name="sampled profile"):
    """Any measured or designed dip, sampled: η by linear interpolation, 0 outside.

    The run then takes at least one time step per sample interval.

    Parameters
    ----------
    s : array_like
        Positions, strictly increasing, at least 2. [m]
    w : array_like
        Dip at those positions, downward positive. [m]
    name : str, optional
        A label.

    Returns
    -------
    Profile

    Examples
    --------
    >>> p = sampled_profile([0.0, 1.0, 2.0], [0.0, 1e-3, 0.0])
    >>> float(p(0.5))
    0.0005
    """
    s = check("s", s, "m")
    w = check("w", w, "m", -0.5, 0.5)
    if s.ndim != 1 or s.size < 2 or s.shape != w.shape:
        raise ValueError(
            f"s [m] and w [m] must be 1-D arrays of the same length >= 2; got shapes "
            f"{s.shape} and {w.shape}.")
    ds = np.diff(s)
    if not (ds > 0).all():
        raise ValueError(f"s [m] must be strictly increasing; got a step of {float(ds.min())!r}.")
    s0, s1 = float(s[0]), float(s[-1])

    def fn(x):
        return np.interp(x, s, w, left=0.0, right=0.0)

    # Linear interpolation has a kink at every sample: ask for at least one time step
    # per sample interval (the feature check wants 20 steps per feature).
    return Profile(name, s0, s1, _MIN_PER_FEATURE * float(ds.min()), fn)


def flat(length=1.0):
    """A perfect rail over ``length`` (a reference run: the sleeper-passing ripple). [m]"""
    L = _scalar("length", length, "m", 0.0, low_open=True)
    return Profile("flat rail", 0.0, L, np.inf, lambda s: np.zeros_like(s))


# ---------------------------------------------------------------------------------------
# Runs
# ---------------------------------------------------------------------------------------


class RunTooShort(ValueError):
    """:func:`run` refused: the run ends with the wheel in the air, or before its last landing's
    force has peaked, so that peak would be missed. A longer ``after`` is the remedy."""


@dataclass(frozen=True)
class RunResult:
    """One run of the wheel over a profile, sampled every time step.

    Attributes
    ----------
    s : ndarray
        Wheel position from the defect's start. [m]
    t : ndarray
        Time since the run's start. [s]
    contact_force : ndarray
        Wheel–rail contact force P, compressive positive; exactly 0 in the air. [N]
    lost_contact : ndarray of bool
        True where the wheel is clear of the rail.
    wheel_displacement : ndarray
        Wheel displacement, downward positive, from touching the unloaded perfect
        rail. [m]
    rail_deflection : ndarray
        Rail deflection under the wheel, downward positive. [m]
    rail_seat_force : ndarray
        Force in the rail pad of the sleeper nearest the wheel (the rail-seat force
        on the sleeper), compressive positive. [N]
    load : float
        Static wheel load Q. [N]
    speed : float
        [m/s]
    time_step : float
        [s]
    sleepers : ndarray
        Sleeper positions s within the run. [m]
    """

    s: np.ndarray
    t: np.ndarray
    contact_force: np.ndarray
    lost_contact: np.ndarray
    wheel_displacement: np.ndarray
    rail_deflection: np.ndarray
    rail_seat_force: np.ndarray
    load: float
    speed: float
    time_step: float
    sleepers: np.ndarray

    @property
    def dynamic_increment(self) -> np.ndarray:
        """P − Q. [N]"""
        return self.contact_force - self.load

    def peak_increment(self, start=None, end=None) -> float:
        """Largest P − Q with start ≤ s ≤ end (default: the whole run). [N]"""
        m = np.ones(self.s.size, bool)
        if start is not None:
            m &= self.s >= start
        if end is not None:
            m &= self.s <= end
        return float(self.dynamic_increment[m].max())

    @property
    def flights(self) -> list:
        """(s at lift-off, s at landing) of every loss of contact. [m]"""
        lost = self.lost_contact.astype(np.int8)
        edges = np.diff(lost)
        ups = np.flatnonzero(edges == 1) + 1
        downs = np.flatnonzero(edges == -1) + 1
        out = []
        for u in ups:
            after = downs[downs > u]
            out.append((float(self.s[u]), float(self.s[after[0]]) if after.size else float("nan")))
        return out

    @property
    def landing_forces(self) -> list:
        """Peak contact force after each landing, until the next lift-off or the end. [N]"""
        out = []
        lost = self.lost_contact
        edges = np.diff(lost.astype(np.int8))
        downs = np.flatnonzero(edges == -1) + 1
        ups = np.flatnonzero(edges == 1) + 1
        for d in downs:
            nxt = ups[ups > d]
            stop = nxt[0] if nxt.size else lost.size
            out.append(float(self.contact_force[d:stop].max()))
        return out


def _resolution(track, wheel, speed, profile, time_step):
    """Pick or check the time step; refuse what the model cannot resolve."""
    f_pp = _euler_bernoulli_pinned_pinned(track)
    m_e = track.rail_mass * track.spacing
    f_h = math.sqrt(wheel.contact_stiffness * (1 / wheel.mass + 1 / m_e)) / (2 * math.pi)
    t_short = 1.0 / max(f_pp, f_h)
    dt_feature = profile.feature / speed / _MIN_PER_FEATURE
    if time_step is None:
        dt = min(t_short / _DEFAULT_PER_PERIOD, dt_feature / 2)
    else:
        dt = _scalar("time_step", time_step, "s", 0.0, None, low_open=True)
        if dt > t_short / _MIN_PER_PERIOD:
            which = "pinned-pinned" if f_pp >= f_h else "wheel-rail contact"
            raise ValueError(
                f"time_step [s] must be in (0, {t_short / _MIN_PER_PERIOD:.4g}] to give at least "
                f"{_MIN_PER_PERIOD} steps per {which} period ({t_short * 1e3:.4g} ms, "
                f"f_pp = {f_pp:.0f} Hz, contact {f_h:.0f} Hz); got {dt!r}.")
        if dt > dt_feature:
            raise ValueError(
                f"time_step [s] must be in (0, {dt_feature:.4g}] to give at least "
                f"{_MIN_PER_FEATURE} steps along the profile's shortest feature "
                f"({profile.feature:g} m at {speed:g} m/s); got {dt!r}.")
    f_max = max(f_pp, f_h)
    wave = track.bending_wavelength(f_max)
    if track.element_size > wave / _MIN_PER_WAVE:
        raise ValueError(
            f"element_size [m] must be in (0, {wave / _MIN_PER_WAVE:.4g}] to give at least "
            f"{_MIN_PER_WAVE} elements per bending wavelength ({wave:.4g} m at {f_max:.0f} Hz); "
            f"got {track.element_size!r}.")
    if track.shear_stiffness is not None:
        cut = _cut(track, wheel)
        most = _longest_element(track, _MIN_ELEMENT_OVER_CUT * cut)
        if track.element_size > most * (1 + 1e-12):
            raise ValueError(
                f"element_size [m] must be in (0, {most:.4g}] for this Timoshenko rail: an element "
                f"clamped at both ends must vibrate at least {_MIN_ELEMENT_OVER_CUT}× above the "
                f"highest frequency the model resolves ({cut / (2 * math.pi):.0f} Hz), as its interior "
                f"is taken quasi-statically (the default puts it {_ELEMENT_OVER_CUT}× above); got "
                f"{track.element_size:.4g} (ℓ/{track.elements_per_span}).")
    return dt


def run(track, wheel, speed, profile, sleeper_offset=0.0, *, time_step=None, before=None,
        after=3.0, contact="hertz", start="steady"):
    r"""The wheel running over a profile on the discrete track: P(t) and the rest.

    .. math:: m_w \ddot u_w = Q - P, \quad
              P = C_H \langle u_w - w(Vt, t) - \eta(s) \rangle^{3/2}

    with the rail and sleepers of :class:`DiscreteTrack` (module docstring).

    Parameters
    ----------
    track : DiscreteTrack
        The track.
    wheel : Wheel
        The wheel.
    speed : float
        Running speed V, in (0, 0.9·V_s) with V_s = (4kEJ/(m_r + m_s/ℓ)²)^¼ the track
        critical speed, of the rail with its sleepers' mass spread along it
        (:attr:`DiscreteTrack.critical_speed`, 378 m/s for the case study). The rail's mass
        alone, (4kEJ/m_r²)^¼ = 774 m/s, would admit speeds past the discrete track's own
        resonance: a moving load deflects it most, 1.11× static, near 280 m/s. [m/s]
    profile : Profile
        The dip under the wheel (:func:`cosine_dip`, :func:`dipped_joint`,
        :func:`sampled_profile`, :func:`flat`).
    sleeper_offset : float, optional
        Sleepers stand at s = jℓ + sleeper_offset; 0 puts one under the defect's
        start. [m]
    time_step : float, optional
        Δt; by default 1/20 of the shorter of the pinned–pinned and contact periods
        and 1/40 of the time to cross the profile's shortest feature. Refused with
        fewer than 10 steps per period or 20 per feature. [s]
    before : float, optional
        Run-in before the defect's start; by default 2 m from the periodic steady
        state (``start="steady"``), max(2 m, 0.15 s · V) from static equilibrium
        (``start="static"``), after which its start-up transient has decayed to a few
        per cent. [m]
    after : float, optional
        Run-out after the defect's end, ≥ 0; 3 m by default. [m]
    contact : {"hertz", "linear"}, optional
        Hertz' law, or the linearised spring k_H about Q (still P ≥ 0).
    start : {"steady", "static"}, optional
        ``"steady"`` (default): the periodic steady state of the wheel running on the
        perfect rail, so that there is no start-up transient; ``"static"``: the static
        equilibrium under Q, from which the wheel rings for metres at speed (the
        moving load deflects the rail 1.4 % more at 300 km/h, and the sleepers pass).

    Returns
    -------
    RunResult

    Notes
    -----
    The run starts in equilibrium, not dropped onto the rail: by default in the
    periodic steady state of the wheel running on the perfect rail (harmonic balance
    over one span with the contact linearised about Q; the contact force then repeats
    from sleeper to sleeper within 1 % of its ripple from the first span on, from about
    10 m/s up; slower, where the ripple is a few newtons, the first span is off by a
    fraction of a newton: 0.6 N of 5 N at 2 m/s); far from the defect P equals Q up to
    the sleeper-passing ripple. A run that ends with the wheel in the air, or before its
    last landing's force has peaked, is refused (that peak would be missed): give it a
    longer ``after`` (:class:`RunTooShort`, a ``ValueError``).

    Examples
    --------
    The case study at 300 km/h over the paper's 5.35 m dip of 1 mm:

    >>> from railnb.presets import CASE_STUDY
    >>> r = run(DiscreteTrack.from_case(CASE_STUDY), Wheel(1000.0, 112.5e3), 300 / 3.6,
    ...         cosine_dip(5.35, 1e-3))
    >>> round(r.peak_increment(0.0, 8.35) / 1e3, 1)
    6.8
    """
    if not isinstance(track, DiscreteTrack):
        raise TypeError(f"track must be a DiscreteTrack; got {type(track).__name__}")
    if not isinstance(wheel, Wheel):
        raise TypeError(f"wheel must be a Wheel; got {type(wheel).__name__}")
    if not isinstance(profile, Profile):
        raise TypeError(f"profile must be a Profile; got {type(profile).__name__}")
    v_s = track.critical_speed  # V_s: the rail with its sleepers' mass spread along it
    V = _scalar("speed", speed, "m/s", 0.0, 0.9 * v_s, low_open=True,
                hint=f"The model is for speeds below V_s = {v_s:.4g} m/s, the critical speed of "
                f"the rail with its sleepers' mass spread along it (the discrete track deflects "
                f"most below it).")
    offset = _scalar("sleeper_offset", sleeper_offset, "m")
    after = _scalar("after", after, "m", 0.0)
    if contact not in ("hertz", "linear"):
        raise ValueError(f"contact must be 'hertz' or 'linear'; got {contact!r}.")
    if start not in ("steady", "static"):
        raise ValueError(f"start must be 'steady' or 'static'; got {start!r}.")
    if before is None:
        before = 2.0 if start == "steady" else max(2.0, 0.15 * V)
    else:
        before = _scalar("before", before, "m", 0.0)
    dt, per_span = _steps(track, V, _resolution(track, wheel, V, profile, time_step))
    # Steps along the shortest feature: at least _MIN_PER_FEATURE (twice that by default),
    # however fast: a span then takes at least this many steps at any speed.
    per_feature = _MIN_PER_FEATURE * (2 if time_step is None else 1)
    if track.spacing / profile.feature * per_feature > _MAX_PER_SPAN:
        shortest = track.spacing * per_feature / _MAX_PER_SPAN
        raise ValueError(
            f"the profile's shortest feature [m] (a dip's wavelength, a joint's ramp, "
            f"{_MIN_PER_FEATURE} sample intervals of a sampled profile) must be "
            f"at least {shortest:.3g} for this track{' and the default time step' if time_step is None else ''}: "
            f"the run takes {per_feature} steps along it and at most {_MAX_PER_SPAN} a sleeper span "
            f"({track.spacing:g} m), at any speed; got {profile.feature:.6g} ({profile.name}). "
            f"Resample the profile coarser.")
    if per_span > _MAX_PER_SPAN:
        raise ValueError(
            f"speed [m/s] must be at least {track.spacing / (_MAX_PER_SPAN * dt):.3g} for this "
            f"time step ({dt:.3g} s): slower, a span takes more than {_MAX_PER_SPAN} steps; got "
            f"{V!r}. At such speeds the track answers quasi-statically: see moving_load.")
    s0 = profile.start - before
    s1 = profile.end + after
    n = int(math.ceil((s1 - s0) / (V * dt) - 1e-9)) + 1
    t = np.arange(n) * dt
    s = s0 + V * t
    w = profile(s)
    out = _engine.simulate(track._bloch, (s0 - offset) % track.length, dt, per_span, n, w.tolist(),
                           wheel=(wheel.mass, wheel._suspension()), hertz=wheel.hertz_constant,
                           load=wheel.load, linear=(contact == "linear"), cut=_cut(track, wheel),
                           steady=(start == "steady"))
    lost = out["lost_contact"]
    if lost[-1]:
        touching = np.flatnonzero(~lost)
        lift = s[touching[-1] + 1] if touching.size else s[0]
        raise RunTooShort(
            f"after [m] must be longer than {after:g}: the wheel, in the air since s = {lift:.3f} m, "
            f"has not landed when the run ends at s = {s[-1]:.3f} m, and its landing (the largest "
            f"force) would be missed; got {after!r}.")
    if lost.any():  # the last landing's force must have peaked before the run ends
        landed = int(np.flatnonzero(np.diff(lost.astype(np.int8)) == -1)[-1]) + 1
        if int(np.argmax(out["contact_force"][landed:])) >= n - landed - 2:
            raise RunTooShort(
                f"after [m] must be longer than {after:g}: the wheel landed at s = {s[landed]:.3f} m "
                f"and its landing force was still rising when the run ends at s = {s[-1]:.3f} m; "
                f"its peak would be missed; got {after!r}.")
    j0, j1 = math.ceil((s0 - offset) / track.spacing), math.floor((s1 - offset) / track.spacing)
    sleepers = np.arange(j0, j1 + 1) * track.spacing + offset
    return RunResult(s=s, t=t, contact_force=out["contact_force"],
                     lost_contact=out["lost_contact"],
                     wheel_displacement=out["wheel_displacement"],
                     rail_deflection=out["rail_deflection"],
                     rail_seat_force=out["rail_seat_force"], load=wheel.load, speed=V,
                     time_step=dt, sleepers=sleepers)


def moving_load(track, load, speed, distance, *, time_step=None, sleeper_offset=0.0):
    r"""A constant load moving along the discrete track (no wheel, no contact).

    .. math:: EJ\, w'''' + m_r \ddot w = Q\, \delta(x - Vt) - \sum_j R_j\,\delta(x - x_j)

    from static equilibrium at s = 0, with sleepers at s = jℓ + sleeper_offset.

    Parameters
    ----------
    track : DiscreteTrack
    load : float
        The load Q, ≥ 0. [N]
    speed : float
        V, > 0. [m/s]
    distance : float
        How far the load travels, > 0. [m]
    time_step : float, optional
        Δt, at most (and by default) the time to travel 1/8 of an element: the modes are
        integrated exactly, so the step only has to sample the load's motion. [s]
    sleeper_offset : float, optional
        [m]

    Returns
    -------
    dict
        ``s`` [m], ``rail_deflection`` under the load [m], ``rail_seat_force`` of the
        nearest sleeper [N].

    Examples
    --------
    Slowly, the deflection under the load stays between its static values on a
    sleeper and at mid-span:

    >>> from railnb.presets import CASE_STUDY
    >>> r = moving_load(DiscreteTrack.from_case(CASE_STUDY), 112.5e3, 5.0, 0.6)
    >>> round(float(r["rail_deflection"].max()) * 1e3, 3)
    1.323
    """
    if not isinstance(track, DiscreteTrack):
        raise TypeError(f"track must be a DiscreteTrack; got {type(track).__name__}")
    Q = _scalar("load", load, "N", 0.0)
    V = _scalar("speed", speed, "m/s", 0.0, None, low_open=True)
    D = _scalar("distance", distance, "m", 0.0, None, low_open=True)
    offset = _scalar("sleeper_offset", sleeper_offset, "m")
    dt_max = track.element_size / V / 8
    dt_min = track.spacing / (V * _MAX_PER_SPAN)  # at most _MAX_PER_SPAN steps a span
    dt = dt_max if time_step is None else _scalar(
        "time_step", time_step, "s", dt_min, dt_max,
        hint=f"At {V:g} m/s a sleeper span takes more than {_MAX_PER_SPAN} steps below it.")
    dt, per_span = _steps(track, V, dt)
    n = int(math.ceil(D / (V * dt) - 1e-9)) + 1
    s = np.arange(n) * V * dt
    out = _engine.simulate(track._bloch, (-offset) % track.length, dt, per_span, n, [0.0] * n,
                           force=np.full(n, Q), cut=None)
    return {"s": s, "rail_deflection": out["rail_deflection"],
            "rail_seat_force": out["rail_seat_force"]}


_BLOCK = 32


def _steps(track, speed, dt):
    """The time step at or below ``dt`` that puts a whole number of blocks in a span."""
    per_span = _BLOCK * max(1, math.ceil(track.spacing / (speed * dt * _BLOCK) - 1e-9))
    return track.spacing / (speed * per_span), per_span


def _cut(track, wheel=None):
    """Modes kept in time: up to 4x the higher of the pinned–pinned and contact
    frequencies (without a wheel: the pinned–pinned alone); the rest are a static
    residual. [rad/s]"""
    f_h = 0.0
    if wheel is not None:
        m_e = track.rail_mass * track.spacing
        f_h = math.sqrt(wheel.contact_stiffness * (1 / wheel.mass + 1 / m_e)) / (2 * math.pi)
    return 2 * math.pi * 4 * max(_euler_bernoulli_pinned_pinned(track), f_h)


def _euler_bernoulli_pinned_pinned(track):
    """π/(2ℓ²)·√(EJ/m_r): the Euler–Bernoulli rail's pinned–pinned frequency, which sets the
    time step and the modes kept for either rail (a Timoshenko rail's own is lower, so it is
    resolved at least as finely). [Hz]"""
    return math.pi / (2 * track.spacing**2) * math.sqrt(track.E * track.J / track.rail_mass)
