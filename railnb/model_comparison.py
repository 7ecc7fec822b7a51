r"""Where the paper's model holds: its contact force beside the beam model's, like with like.

The paper's model (Sections 3–4) is the unsprung mass m_NSM on the track's participating
mass m_TRACK and stiffness h_TRACK: the track obeys m_TRACK·z̈ + Γż + h·z = P and the
wheel m_NSM·(z̈ + η̈) = −P, with η the cosine dip and P the dynamic increment of the
wheel–rail **contact force** (not h·z, the force into the track). In railnb's normalised
form (:func:`railnb.defect.contact_force`; μ = s/λ, n = T₁/T_n, r = m_NSM/M,
M = m_NSM + m_TRACK, y from :func:`railnb.defect.passage`, y' = dy/dμ):

.. math:: \frac{P}{\alpha\, m_{NSM}\, \omega_n^2}
          = r \left(y + \frac{\zeta\, y'}{\pi n}\right)
          - (1 - r) \frac{c(\mu)}{2 n^2}, \qquad
          c = \cos 2\pi\mu \ (0 \le \mu \le 1), \ 0 \ \text{after}.

The beam model is :mod:`railnb.interaction` (rail on discrete sleepers, Hertz contact).
"The same track" maps the discrete track onto the paper's three numbers
(:func:`equivalent_one_dof`):

* h_TRACK by Eq. (8) from ρ_total = k_p k_b/(k_p + k_b) (:func:`railnb.track.dynamic_stiffness`);
* m_TRACK by Eq. (8) from m₀ = m_r + m_s/ℓ (:func:`railnb.track.participating_mass`);
* Γ from the pad and foundation dampers in series at ω_n: the series Kelvin elements
  k* = (k_p + iωc_p)(k_b + iωc_b)/(k_p + k_b + iω(c_p + c_b)) give c_eq = Im k*/ω per
  rail seat, spread over the participating length like the stiffness, Γ = c_eq/Ā
  (Ā of Eq. 2; the sleeper mass is neglected in this damping estimate).

What the beam model has and the paper's has not: the Hertz spring in series (k_H ≈ 1.5
GN/m, 17.5 × h_TRACK for the case study), the discreteness of the supports (the
sleeper-passing ripple on a perfect rail), the sleeper's own dynamics, the rail's
distributed mass instead of one lumped m_TRACK, and loss of contact.

References
----------
.. [1] "Railway Vehicle Modelling on an Isolated Track Defect of a Cosine Form",
   the paper railnb is built from (not part of this repository), Eq. (5)–(10).
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ProcessPoolExecutor
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import defect, export, interaction, track, units
from ._validation import check
from .presets import CASE_STUDY

__all__ = ["OneDof", "equivalent_one_dof", "with_track_mass", "one_dof_contact_force", "one_dof_track_force",
           "increment_ratio", "increment_map", "JointPeaks", "joint_peaks", "JointForces", "dipped_joint_forces",
           "SleeperRipple", "sleeper_ripple"]


#: The paper's model of a discrete track and wheel (:func:`equivalent_one_dof`): the one record of
#: the track under the wheel, :class:`railnb.track.TrackModel`, with the damping of the track's
#: pads and ballast.
OneDof = track.TrackModel


def equivalent_one_dof(track_, wheel):
    r"""The paper's h_TRACK, m_TRACK, ζ and T_n for a discrete track and a wheel.

    .. math:: h_{TRACK} = 2\sqrt{2} \left(\frac{E J \rho_{total}^3}{\ell^3}\right)^{1/4},
              \quad m_{TRACK} = 2 m_0 L, \quad
              \zeta = \frac{\mathrm{Im}\, k^*(\omega_n)/(\omega_n \bar A)}
              {2\sqrt{h_{TRACK} M}}

    Parameters
    ----------
    track_ : railnb.interaction.DiscreteTrack
        The track.
    wheel : railnb.interaction.Wheel
        The wheel; its mass is m_NSM.

    Returns
    -------
    OneDof

    Examples
    --------
    The case study's discrete track gives back the paper's h_TRACK and m_TRACK:

    >>> from railnb import interaction
    >>> from railnb.presets import CASE_STUDY
    >>> d = equivalent_one_dof(interaction.DiscreteTrack.from_case(CASE_STUDY),
    ...                        interaction.Wheel(1000.0, 112.5e3))
    >>> round(d.h_track / 1e4, 1), round(d.m_track, 1), round(d.damping_ratio, 3)
    (8539.6, 426.0, 0.17)
    """
    if not isinstance(track_, interaction.DiscreteTrack):
        raise TypeError(f"track must be a DiscreteTrack; got {type(track_).__name__}")
    if not isinstance(wheel, interaction.Wheel):
        raise TypeError(f"wheel must be a Wheel; got {type(wheel).__name__}")
    t = track_
    # the pad (and sleeper) and the foundation in series: ρ_total, Eq. (3)
    one = track.track_model([t.pad_stiffness, t.foundation_stiffness], t.E, t.J, t.spacing, t.smeared_mass,
                            wheel.mass)
    h, M = one.h_track, one.moving_mass
    w = math.sqrt(h / M)
    kp, kb = t.pad_stiffness + 1j * w * t.pad_damping, t.foundation_stiffness + 1j * w * t.foundation_damping
    c_eq = (kp * kb / (kp + kb)).imag / w
    gamma = c_eq / one.reaction_ratio
    return one._replace(damping_ratio=gamma / (2 * math.sqrt(h * M)))


def with_track_mass(one_dof, m_track):
    r"""The same paper's model with another participating mass: h_TRACK and Γ kept.

    The record's m₀ is scaled so that Eq. (8) gives ``m_track`` (ρ_total, the rail and the
    spacing, and so h_TRACK, unchanged); ζ is set so that Γ stays.

    .. math:: T_n = 2\pi\sqrt{\frac{m_{NSM} + m_{TRACK}}{h_{TRACK}}}, \qquad
              \zeta = \frac{\Gamma}{2\sqrt{h_{TRACK}(m_{NSM} + m_{TRACK})}}

    For asking what the gap between the models owes to the mass alone (notebook 09): the
    track's spring and dampers stay, T_n and ζ follow from the new mass.

    Parameters
    ----------
    one_dof : OneDof
        From :func:`equivalent_one_dof`.
    m_track : float
        The participating mass, ≥ 0. [kg]

    Returns
    -------
    OneDof

    Examples
    --------
    >>> from railnb.presets import CASE_STUDY
    >>> d = CASE_STUDY.track_model._replace(damping_ratio=0.17)
    >>> half = with_track_mass(d, 213.0)
    >>> round(half.natural_period * 1e3, 2), round(half.damping / d.damping, 12)
    (23.68, 1.0)
    """
    m_track = float(check("m_track", m_track, "kg", 0.0))
    d = one_dof
    m0 = m_track / track.participating_mass(1.0, d.E, d.J, d.rho, d.spacing)  # m_TRACK = 2 m₀ L, Eq. (8)
    M = d.m_nsm + m_track
    return d._replace(m0=m0, damping_ratio=d.damping / (2.0 * math.sqrt(d.h_track * M)))


def one_dof_contact_force(one_dof, speed, wavelength, sagitta, s):
    r"""The paper's model's contact-force increment P(s) over a cosine dip.

    .. math:: P = \alpha\, m_{NSM}\, \omega_n^2 \left[ r \left(y + \frac{\zeta y'}{\pi n}
              \right) - (1 - r) \frac{c(\mu)}{2 n^2} \right]

    Parameters
    ----------
    one_dof : OneDof
        From :func:`equivalent_one_dof`.
    speed : float
        V, > 0. [m/s]
    wavelength : float
        λ, > 0. [m]
    sagitta : float
        α, ≥ 0. [m]
    s : array_like
        Wheel position from the dip's start; 0 before it. [m]

    Returns
    -------
    ndarray
        P − Q of the paper's model. [N]

    Notes
    -----
    F₀ times :func:`railnb.defect.contact_force` (F₀ = α·m_NSM·ω_n²), checked against
    ``solve_ivp`` of the same model in the tests.

    Examples
    --------
    At the dip's start y = y' = 0: only the track mass's share of the wheel's inertia,
    P(0) = −(1 − r)·m_NSM·α·ω₁²/2 with ω₁ = 2πV/λ:

    >>> from railnb.presets import CASE_STUDY
    >>> d = CASE_STUDY.track_model
    >>> round(float(one_dof_contact_force(d, 10.0, 60.0, 1e-2, 0.0)), 2)
    -1.64
    """
    s, mu, n, f0 = _on_the_dip(one_dof, speed, wavelength, sagitta, s)
    r = one_dof.m_nsm / (one_dof.m_nsm + one_dof.m_track)
    out = f0 * defect.contact_force(mu, n, r, one_dof.damping_ratio)
    return np.where(s >= 0, out, 0.0)


def one_dof_track_force(one_dof, speed, wavelength, sagitta, s):
    r"""The paper's model's increment of the force into the track F(s) over a cosine dip.

    .. math:: F = h_{TRACK}\, z + \Gamma \dot z
              = \alpha\, m_{NSM}\, \omega_n^2 \left(y + \frac{\zeta y'}{\pi n}\right)

    the spring and damper force of the track under the wheel (the paper's "dynamic
    load" h·z, with the damping of :func:`equivalent_one_dof`): what the rail seats pass
    on to the sleepers and the ballast, and what :func:`one_dof_contact_force` differs
    from by the force that accelerates the track mass, P = F + m_TRACK·z̈.

    Parameters
    ----------
    one_dof : OneDof
        From :func:`equivalent_one_dof`.
    speed : float
        V, > 0. [m/s]
    wavelength : float
        λ, > 0. [m]
    sagitta : float
        α, ≥ 0. [m]
    s : array_like
        Wheel position from the dip's start; 0 before it. [m]

    Returns
    -------
    ndarray
        F of the paper's model. [N]

    Notes
    -----
    F₀ times :func:`railnb.defect.track_force` (F₀ = α·m_NSM·ω_n²); continuous at both
    ends of the dip, where the contact force jumps.

    Examples
    --------
    Undamped, at the end of a dip crossed at n = 2.5 (the paper's case) the force into
    the track is h_TRACK·z = F₀·y(1, 2.5) = −F₀/5.25, 11.4 kN up for a 1 mm dip:

    >>> import math
    >>> from railnb.presets import CASE_STUDY
    >>> d = CASE_STUDY.track_model
    >>> V = 300 / 3.6
    >>> lam = 2.5 * V * d.natural_period
    >>> F = float(one_dof_track_force(d, V, lam, 1e-3, lam))
    >>> f0 = 1e-3 * d.m_nsm * (2 * math.pi / d.natural_period) ** 2
    >>> round(F / 1e3, 2), round(F / f0 * 5.25, 9)
    (-11.41, -1.0)
    """
    s, mu, n, f0 = _on_the_dip(one_dof, speed, wavelength, sagitta, s)
    out = f0 * defect.track_force(mu, n, one_dof.damping_ratio)
    return np.where(s >= 0, out, 0.0)


def _on_the_dip(one_dof, speed, wavelength, sagitta, s):
    """The inputs checked, and what both forces of the paper's model are made of: the wheel's
    position s, μ = s/λ (0 before the dip), n = λ/(V·T_n) and F₀ = α·m_NSM·ω_n²."""
    V = float(check("speed", speed, "m/s", 0.0, low_open=True))
    lam = float(check("wavelength", wavelength, "m", 0.0, low_open=True))
    a = float(check("sagitta", sagitta, "m", 0.0))
    s = check("s", s, "m")
    n = lam / (V * one_dof.natural_period)
    mu = np.maximum(s / lam, 0.0)
    f0 = a * one_dof.m_nsm * (2 * np.pi / one_dof.natural_period) ** 2
    return s, mu, n, f0


def _dip_sagitta(sagitta):
    """The sagitta of a ratio of the two models' increments, > 0 (without a dip both are 0). [m]"""
    return float(check("sagitta", sagitta, "m", 0.0, 0.5, low_open=True,
                       hint="A ratio of the two models' increments needs a dip: without one both are 0."))


def increment_ratio(track_, wheel, speed, wavelength, sagitta, *, reference="flat", after=3.0,
                    one_dof=None, **run_options):
    r"""Peak contact-force increment of the paper's model over the beam model's.

    .. math:: \text{ratio} = \frac{\max_s P_{1DOF}(s)}{\max_s \left(P_{beam}(s) - P_{ref}(s)\right)},
              \quad 0 \le s \le \lambda + \text{after}

    Parameters
    ----------
    track_, wheel : DiscreteTrack, Wheel
        The beam model; the paper's is :func:`equivalent_one_dof` of them.
    speed : float
        [m/s]
    wavelength : float
        [m]
    sagitta : float
        > 0. [m]
    reference : {"flat", "static"}, optional
        What the beam model's increment is measured from: ``"flat"`` (default) the
        same run on a perfect rail, so that the increment is the defect's own (the
        paper's model has no sleepers, and the sleeper-passing ripple it lacks is
        taken out); ``"static"`` the wheel load Q, so that the ripple counts.
    after : float, optional
        How far after the dip the peaks are sought. [m]
    one_dof : OneDof, optional
        The paper's model to set beside the beam model; by default
        :func:`equivalent_one_dof` of ``track_`` and ``wheel`` (another, e.g. from
        :func:`with_track_mass`, to change one part of it alone).
    **run_options
        Passed to :func:`railnb.interaction.run` (time_step, sleeper_offset, …).

    Returns
    -------
    float
        The ratio: 1 where the paper's model is exact, < 1 where it underestimates. [-]

    Examples
    --------
    The paper's case at 300 km/h over its 5.35 m dip (n = 2.5):

    >>> from railnb import interaction
    >>> from railnb.presets import CASE_STUDY
    >>> t, w = interaction.DiscreteTrack.from_case(CASE_STUDY), interaction.Wheel(1000.0, 112.5e3)
    >>> round(increment_ratio(t, w, 300 / 3.6, 5.35, 1e-3), 3)
    1.0
    >>> round(increment_ratio(t, w, 300 / 3.6, 5.35, 1e-3, reference="static"), 3)
    0.885
    """
    if reference not in ("flat", "static"):
        raise ValueError(f"reference must be 'flat' or 'static'; got {reference!r}.")
    _dip_sagitta(sagitta)
    res = interaction.run(track_, wheel, speed, interaction.cosine_dip(wavelength, sagitta),
                          after=after, **run_options)
    window = (res.s >= 0) & (res.s <= wavelength + after)
    P = res.contact_force
    if reference == "flat":
        same = dict(run_options, time_step=res.time_step)  # the same grid, step by step
        ref = interaction.run(track_, wheel, speed, interaction.flat(wavelength), after=after,
                              **same).contact_force
        P = P - ref
    else:
        P = P - res.load
    beam = float(P[window].max())
    if one_dof is None:
        one_dof = equivalent_one_dof(track_, wheel)
    elif not isinstance(one_dof, OneDof):
        raise TypeError(f"one_dof must be a OneDof or None; got {type(one_dof).__name__}")
    one = float(one_dof_contact_force(one_dof, speed, wavelength, sagitta, res.s[window]).max())
    return one / beam


def _cell(args):
    track_, wheel, speed, wavelength, sagitta, options = args
    try:
        return increment_ratio(track_, wheel, speed, wavelength, sagitta, **options)
    except ValueError:
        return float("nan")


def increment_map(track_, wheel, speeds, wavelengths, sagitta, *, client=None, max_workers=None,
                  progress=None, **run_options):
    """The ratio of :func:`increment_ratio` over wavelength × speed, run in parallel.

    Rows are wavelengths and columns speeds, the orientation of :attr:`IncrementMap.ratio`
    and of the map's CSV (and of ``pcolormesh(speeds, wavelengths, ratio)``).
    :func:`compute_increment_map` calls it for a case and returns the map as data.

    Parameters
    ----------
    track_, wheel : DiscreteTrack, Wheel
        The beam model.
    speeds : array_like
        1-D, > 0. [m/s]
    wavelengths : array_like
        1-D, > 0. [m]
    sagitta : float
        α, > 0. [m]
    client : dask.distributed.Client, optional
        Run the cells on this cluster (``client.map``); by default a local
        ``ProcessPoolExecutor`` over the machine's cores.
    max_workers : int, optional
        Local processes; default ``os.cpu_count()``; 1 runs in this process.
    progress : callable, optional
        Called with (done, total) after each finished cell (a progress bar).
    **run_options
        Passed to :func:`railnb.interaction.run`.

    Returns
    -------
    ndarray
        ratio[i, j] at wavelengths[i], speeds[j]; NaN where the beam model refused
        the settings (its ValueError says why when run alone). [-]

    Notes
    -----
    Each cell is one independent run (~0.1–1 s), so the map is embarrassingly parallel;
    the same function runs the cells in local processes or, given a ``dask.distributed``
    client (an optional extra, ``pip install "dask[distributed]"``), on its workers.

    Examples
    --------
    >>> from railnb import interaction
    >>> from railnb.presets import CASE_STUDY
    >>> r = increment_map(interaction.DiscreteTrack.from_case(CASE_STUDY),
    ...                   interaction.Wheel(1000.0, 112.5e3), [30.0], [20.0], 5e-3,
    ...                   max_workers=1)
    >>> r.shape, bool(0.9 < r[0, 0] < 1.1)
    ((1, 1), True)
    """
    V = check("speeds", speeds, "m/s", 0.0, low_open=True)
    L = check("wavelengths", wavelengths, "m", 0.0, low_open=True)
    if V.ndim != 1 or L.ndim != 1:
        raise ValueError(f"speeds [m/s] and wavelengths [m] must be 1-D; got shapes {V.shape}, {L.shape}.")
    a = _dip_sagitta(sagitta)
    tasks = [(track_, wheel, float(v), float(lam), a, run_options) for v in V for lam in L]
    total = len(tasks)
    out = np.empty(total)
    if client is not None:
        from dask.distributed import as_completed

        futures = client.map(_cell, tasks, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for done, fut in enumerate(as_completed(futures), 1):
            out[index[fut.key]] = fut.result()
            if progress:
                progress(done, total)
    else:
        workers = max_workers or os.cpu_count() or 1
        if workers == 1 or total == 1:
            for i, task in enumerate(tasks):
                out[i] = _cell(task)
                if progress:
                    progress(i + 1, total)
        else:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                for i, value in enumerate(pool.map(_cell, tasks, chunksize=max(1, total // (8 * workers)))):
                    out[i] = value
                    if progress:
                        progress(i + 1, total)
    # the cells ran speed by speed (the slow ones, low speed and long dips, spread over the run);
    # the map's rows are wavelengths
    return np.ascontiguousarray(out.reshape(V.size, L.size).T)


# -- the map over speed × wavelength, as data -------------------------------------------------------

__all__ += ["IncrementMap", "MAP_FILE", "MAP_SPEEDS_KMH", "MAP_WAVELENGTHS", "MAP_SAGITTA", "MapBorder",
            "map_track_and_wheel", "compute_increment_map", "read_increment_map", "write_increment_map",
            "trusted_wavelengths", "paper_model_border"]

#: The shipped map of notebook 09 (package data): the case study's track and wheel, a 1 mm dip,
#: 50–400 km/h × 1–40 m, written by ``python -m scripts.increment_map``.
MAP_FILE = Path(__file__).resolve().parent / "data" / "increment_map.csv"
#: The shipped map's speeds. [km/h]
MAP_SPEEDS_KMH = np.arange(50.0, 401.0, 25.0)
#: Its wavelengths, log-spaced: the paper's model parts from the beam model at short dips. [m]
MAP_WAVELENGTHS = np.round(np.geomspace(1.0, 40.0, 14), 3)
#: Its sagitta: 1 mm, the default of notebook 09's sliders. [m]
MAP_SAGITTA = 1e-3


class IncrementMap(NamedTuple):
    """The ratio of the paper's peak contact-force increment to the beam model's."""

    speed_kmh: np.ndarray  #: the map's speeds, columns. [km/h]
    wavelength: np.ndarray  #: its wavelengths, rows. [m]
    ratio: np.ndarray  #: ratio[i, j] at wavelength[i], speed_kmh[j]; NaN: refused. [-]
    sagitta: float  #: [m]
    wheel_mass: float  #: [kg]
    wheel_load: float  #: [N]



def map_track_and_wheel(case=CASE_STUDY):
    """The track and wheel of a case's map: ``case``'s, as :meth:`DiscreteTrack.from_case
    <railnb.interaction.DiscreteTrack.from_case>` maps its layers, and its m_NSM and Q (no
    primary suspension).

    Examples
    --------
    >>> t, w = map_track_and_wheel()
    >>> round(t.rho_total / 1e6, 2), w.mass, w.load
    (30.34, 1000.0, 112500.0)
    """
    return interaction.DiscreteTrack.from_case(case), interaction.Wheel(case.m_nsm, case.Q)


def compute_increment_map(speeds_kmh=MAP_SPEEDS_KMH, wavelengths=MAP_WAVELENGTHS, sagitta=MAP_SAGITTA, *,
                          case=CASE_STUDY, progress=None, max_workers=None, client=None):
    """The map of a case as data: :func:`increment_map` on its track and wheel (:func:`map_track_and_wheel`).

    By default the shipped map's grid (:data:`MAP_SPEEDS_KMH` × :data:`MAP_WAVELENGTHS`,
    :data:`MAP_SAGITTA`) on the case study: what ``python -m scripts.increment_map`` writes to
    :data:`MAP_FILE`.

    Parameters
    ----------
    speeds_kmh : array_like
        1-D, > 0. [km/h]
    wavelengths : array_like
        1-D, > 0. [m]
    sagitta : float
        α, > 0. [m]
    case : railnb.presets.CaseStudy, optional
        Whose track and wheel; default the paper's case study.
    progress, max_workers, client
        As :func:`increment_map`.

    Returns
    -------
    IncrementMap
        ``ratio[i, j]`` at ``wavelength[i]``, ``speed_kmh[j]``, the speeds as given.
    """
    t, w = map_track_and_wheel(case)
    V = np.asarray(speeds_kmh, dtype=float)
    lam = np.asarray(wavelengths, dtype=float)
    ratio = increment_map(t, w, units.kmh_to_ms(V), lam, sagitta, progress=progress, max_workers=max_workers,
                          client=client)
    return IncrementMap(V, lam, ratio, float(sagitta), w.mass, w.load)


def write_increment_map(path, data):
    """Write an :class:`IncrementMap` as CSV with a row of units (:func:`railnb.export.write_csv`)."""
    table = export.grid_table("speed", "km/h", data.speed_kmh, "wavelength", "m", data.wavelength,
                              "ratio", "-", data.ratio)
    table.update({"sagitta": ("m", [data.sagitta]), "wheel_mass": ("kg", [data.wheel_mass]),
                  "wheel_load": ("N", [data.wheel_load])})
    return export.write_csv(path, table)


def read_increment_map(path=MAP_FILE):
    """Read the map :func:`write_increment_map` wrote. Returns :class:`IncrementMap`."""
    t = export.read_csv(path)
    for name, unit in (("speed", "km/h"), ("wavelength", "m"), ("ratio", "-"), ("sagitta", "m")):
        if t.get(name, (None,))[0] != unit:
            raise ValueError(f"{path}: column {name!r} [{unit}] missing or in another unit")
    V = np.unique(t["speed"][1])
    lam = np.unique(t["wavelength"][1])
    ratio = t["ratio"][1].reshape(lam.size, V.size)
    return IncrementMap(V, lam, ratio, float(t["sagitta"][1][0]), float(t["wheel_mass"][1][0]),
                        float(t["wheel_load"][1][0]))


def trusted_wavelengths(data, tolerance=0.1):
    """For each speed of the map, the shortest wavelength from which on the paper's model is
    within ±``tolerance`` of the beam model at every longer wavelength of the map.

    Returns
    -------
    ndarray
        One wavelength per speed, NaN where even the longest is outside. [m]

    Examples
    --------
    >>> m = IncrementMap(np.array([100.0, 300.0]), np.array([1.0, 2.0, 4.0]),
    ...                  np.array([[0.95, 0.7], [0.97, 0.85], [1.0, 0.99]]), 1e-3, 1000.0, 112.5e3)
    >>> trusted_wavelengths(m).tolist()
    [1.0, 4.0]
    """
    inside = np.abs(data.ratio - 1.0) <= tolerance  # NaN (refused) is outside
    out = np.full(data.speed_kmh.size, np.nan)
    for j in range(data.speed_kmh.size):
        outside = np.flatnonzero(~inside[:, j])
        first = 0 if outside.size == 0 else outside[-1] + 1
        if first < data.wavelength.size:
            out[j] = data.wavelength[first]
    return out


class MapBorder(NamedTuple):
    """Where the paper's model leaves ±tolerance of the beam model on a map (:func:`paper_model_border`)."""

    #: The largest frequency ratio n = λ/(V T_n) of a cell outside the tolerance. [-]
    frequency_ratio: float
    #: The smallest ratio of the map (the paper's model lowest against the beam model). [-]
    lowest_ratio: float
    #: The tolerance. [-]
    tolerance: float


@lru_cache(maxsize=8)
def _border(path, tolerance):
    data = read_increment_map(path)
    one = equivalent_one_dof(*_map_track_and_wheel(data))
    n = data.wavelength[:, None] / (data.speed_kmh[None, :] / 3.6 * one.natural_period)
    outside = ~(np.abs(data.ratio - 1.0) <= tolerance)  # NaN (refused) counts as outside
    return MapBorder(float(n[outside].max()), float(np.nanmin(data.ratio)), float(tolerance))


def _map_track_and_wheel(data):
    """The track and wheel a shipped map is for: the case study's, as the map's own wheel says."""
    return interaction.DiscreteTrack.from_case(CASE_STUDY), interaction.Wheel(data.wheel_mass, data.wheel_load)


def paper_model_border(path=MAP_FILE, tolerance=0.1):
    """Where the paper's model holds on a map: above which n every cell is within ±``tolerance``.

    Parameters
    ----------
    path : path-like, optional
        A map written by :func:`write_increment_map`; default the shipped one
        (:data:`MAP_FILE`, the case study's track and wheel). [-]
    tolerance : float, optional
        The band around 1 within which the paper's peak contact-force increment counts as the
        beam model's, > 0. [-]

    Returns
    -------
    MapBorder
        ``frequency_ratio``: the largest n = λ/(V T_n) of a cell outside the band (T_n of the
        paper's model of the map's track and wheel); ``lowest_ratio``; ``tolerance``.

    Examples
    --------
    The shipped map: outside ±10 % only below n = 1.49, down to 0.65 of the beam model.

    >>> b = paper_model_border()
    >>> round(b.frequency_ratio, 2), round(b.lowest_ratio, 2)
    (1.49, 0.65)
    """
    tolerance = float(check("tolerance", tolerance, "-", 0.0, low_open=True))
    return _border(str(path), tolerance)


# -- what the paper's model cannot show: the dipped joint's P1 and P2, the sleepers' ripple ---------------

#: Jenkins' window for P1 after the kink: the first peak within 0.5 ms (0.25–0.5 ms as commonly quoted). [s]
P1_WINDOW = 0.5e-3


class JointPeaks(NamedTuple):
    """The peaks of a contact-force increment after a dipped joint's kink (:func:`joint_peaks`)."""

    p1: float  #: P1 − Q: the largest increment within :data:`P1_WINDOW` of the kink. [N]
    p1_time: float  #: when, after the kink. [s]
    first_peak_time: float  #: the first local maximum after the kink (P1 is the first peak). [s]
    ringing: float  #: the largest peak of the ringing after P1, before P2 is sought (up to T_n/8). [N]
    ringing_time: float  #: [s]
    p2: float  #: P2 − Q: the largest increment between T_n/8 and T_n/2 (the unsprung mass on the track). [N]
    p2_time: float  #: [s]


def joint_peaks(time, increment, natural_period):
    """Jenkins' P1 and P2 in a force increment after a kink, by the windows railnb reads them in.

    * P1: the largest increment within :data:`P1_WINDOW` (0.5 ms) of the kink — the wheel and
      the rail bouncing on the contact spring;
    * the ringing after it, up to T_n/8;
    * P2: the largest increment between T_n/8 and T_n/2 — the unsprung mass on the track.

    Parameters
    ----------
    time : array_like
        Time since the wheel passed the kink, increasing. [s]
    increment : array_like
        The force's increment (over a run on a perfect rail, or over Q), same shape. [N]
    natural_period : float
        T_n of the paper's model of the track and wheel (:func:`equivalent_one_dof`), > 0. [s]

    Returns
    -------
    JointPeaks

    Examples
    --------
    A fast ring that dies out after the kink, on a slow hump that peaks at 6 ms:

    >>> import numpy as np
    >>> t = np.linspace(-2e-3, 20e-3, 22001)
    >>> f = np.where(t > 0, 30e3 * np.sin(2 * np.pi * t / 1.2e-3) * np.exp(-t / 0.5e-3)
    ...              + 25e3 * np.sin(np.pi * np.minimum(t, 12e-3) / 12e-3), 0.0)
    >>> p = joint_peaks(t, f, 25.7e-3)
    >>> round(p.p1_time * 1e3, 2), p.first_peak_time == p.p1_time, round(p.p2 / 1e3, 1), round(p.p2_time * 1e3, 1)
    (0.24, True, 25.0, 6.0)
    """
    t = check("time", time, "s")
    f = check("increment", increment, "N")
    if t.ndim != 1 or t.shape != f.shape or t.size < 3:
        raise ValueError(f"time [s] and increment [N] must be 1-D arrays of one length >= 3; got shapes "
                         f"{t.shape} and {f.shape}.")
    Tn = float(check("natural_period", natural_period, "s", 0.0, low_open=True))
    spans = {"P1": (t >= 0) & (t <= P1_WINDOW), "the ringing": (t > P1_WINDOW) & (t <= Tn / 8),
             "P2": (t > Tn / 8) & (t <= Tn / 2)}
    for name, inside in spans.items():
        if not inside.any():
            raise ValueError(f"time [s] must cover the window of {name} after the kink (0 to T_n/2 = "
                             f"{Tn / 2:.4g} s); got {float(t[0]):.4g} to {float(t[-1]):.4g}.")
    peaks = []
    for inside in spans.values():
        i = int(np.argmax(np.where(inside, f, -np.inf)))
        peaks += [float(f[i]), float(t[i])]
    local = np.flatnonzero((f[1:-1] >= f[:-2]) & (f[1:-1] > f[2:]) & (t[1:-1] >= 0)) + 1
    first = float(t[local[0]]) if local.size else float("nan")
    return JointPeaks(peaks[0], peaks[1], first, peaks[2], peaks[3], peaks[4], peaks[5])


class JointForces(NamedTuple):
    """The wheel over a dipped joint in both models (:func:`dipped_joint_forces`)."""

    time: np.ndarray  #: the beam model's time since the kink. [s]
    beam: np.ndarray  #: its contact-force increment over its run on a perfect rail. [N]
    beam_peaks: JointPeaks  #: P1, the ringing and P2 of ``beam``.
    paper_time: np.ndarray  #: the paper's model's time since the kink. [s]
    paper_contact: np.ndarray  #: its contact-force increment P. [N]
    paper_track: np.ndarray  #: its force into the track F = h·z + Γż. [N]
    paper_contact_p2: float  #: the largest P between T_n/8 and T_n/2. [N]
    paper_track_p2: float  #: the largest F there. [N]
    jenkins_p2: float  #: Jenkins' P2 − Q with the paper's m_TRACK, h_TRACK, Γ: a force into the track. [N]
    natural_period: float  #: T_n of the paper's model. [s]
    mass_ratio: float  #: m_NSM/M. [-]


def dipped_joint_forces(track_, wheel, speed, angle, *, length=6.0, after=1.0):
    """A dipped joint of total angle θ, crossed in the beam model and in the paper's model.

    The beam model (:func:`railnb.interaction.run` over :func:`railnb.interaction.dipped_joint`,
    less the same run on a perfect rail) gives the contact force's P1 and P2
    (:func:`joint_peaks`). The paper's model of the same track and wheel
    (:func:`equivalent_one_dof`, in the time domain from rest, :func:`railnb.irregularity.force_increment`
    on the joint's profile sampled every 0.5 mm with a sample at the kink) gives both its
    forces: after the kink its contact force is (m_NSM/M)·F, the track mass taking the
    rest, so its contact P2 is m_NSM/M of its force into the track's. Jenkins' formula
    (:func:`railnb.methods.jenkins_p2`) is the first peak of F, damped to first order in ζ:
    **a force into the track** — compare the beam model's contact P2 with ``paper_contact_p2``,
    and ``jenkins_p2`` with ``paper_track_p2``.

    Parameters
    ----------
    track_, wheel : railnb.interaction.DiscreteTrack, railnb.interaction.Wheel
        The beam model; the paper's is :func:`equivalent_one_dof` of them.
    speed : float
        V, > 0. [m/s]
    angle : float
        θ, the joint's total dip angle (Jenkins' 2α), in (0, 0.1]. [rad]
    length : float, optional
        Both ramps of the dipped zone (:func:`railnb.interaction.dipped_joint`). [m]
    after : float, optional
        Run-out after the dipped zone. [m]

    Returns
    -------
    JointForces

    Examples
    --------
    The case study at 100 km/h over a 5 mrad joint: the beam model's contact P2 is 1.28 times
    the paper's model's; Jenkins' formula is 0.88 of the paper's own force into the track:

    >>> from railnb import interaction
    >>> from railnb.presets import CASE_STUDY
    >>> j = dipped_joint_forces(interaction.DiscreteTrack.from_case(CASE_STUDY),
    ...                         interaction.Wheel(1000.0, 112.5e3), 100 / 3.6, 5e-3)
    >>> round(j.beam_peaks.p2 / j.paper_contact_p2, 2), round(j.jenkins_p2 / j.paper_track_p2, 2)
    (1.28, 0.88)
    """
    from . import irregularity, methods

    joint = interaction.dipped_joint(angle, length)
    res = interaction.run(track_, wheel, speed, joint, after=after)
    ref = interaction.run(track_, wheel, speed, interaction.flat(joint.end), after=after, time_step=res.time_step)
    kink = joint.end / 2
    one = equivalent_one_dof(track_, wheel)
    t = (res.s - kink) / speed
    beam = res.contact_force - ref.contact_force
    dx = kink / math.ceil(kink / 0.5e-3)  # a sample at the kink, where the slope turns
    x = np.arange(int(round((joint.end + after) / dx)) + 1) * dx
    F, P = irregularity.force_increment(joint(x), dx, speed, one.h_track, one.m_nsm, one.m_track,
                                        one.damping_ratio, force=("track", "contact"), from_rest=True)
    tp = (x - kink) / speed
    p2 = (tp > one.natural_period / 8) & (tp <= one.natural_period / 2)
    jenkins = float(methods.jenkins_p2(0.0, joint_angle(joint), speed, one.m_nsm, one.m_track, one.h_track,
                                       one.damping))
    return JointForces(t, beam, joint_peaks(t, beam, one.natural_period), tp, P, F, float(P[p2].max()),
                       float(F[p2].max()), jenkins, one.natural_period, one.m_nsm / (one.m_nsm + one.m_track))


def joint_angle(joint):
    """θ of a :func:`railnb.interaction.dipped_joint`: twice its ramps' slope. [rad]"""
    quarter = joint.end / 4
    return float(2 * joint(quarter) / quarter)


class SleeperRipple(NamedTuple):
    """The beam model's wheel on a perfect rail (:func:`sleeper_ripple`)."""

    s: np.ndarray  #: wheel position. [m]
    contact_force: np.ndarray  #: the contact force. [N]
    sleepers: np.ndarray  #: sleeper positions in the run. [m]
    peak_to_peak: float  #: the ripple, max − min of the contact force. [N]
    strongest_frequency: float  #: where its spectrum peaks. [Hz]
    passing_frequency: float  #: the sleeper-passing frequency V/ℓ. [Hz]


def sleeper_ripple(track_, wheel, speed, *, length=3.0, before=0.6):
    """The contact force of the beam model's wheel on a perfect rail: the sleeper-passing ripple.

    The rail is stiffer over a sleeper than between two, so the wheel is shaken at V/ℓ; the
    paper's model has no sleepers, and its contact force there is exactly Q.

    Parameters
    ----------
    track_, wheel : railnb.interaction.DiscreteTrack, railnb.interaction.Wheel
    speed : float
        V, > 0. [m/s]
    length : float, optional
        How far the ripple is read, > 0 (from the periodic steady state). [m]
    before : float, optional
        The run-in before it, ≥ 0. [m]

    Returns
    -------
    SleeperRipple

    Examples
    --------
    >>> from railnb import interaction
    >>> from railnb.presets import CASE_STUDY
    >>> r = sleeper_ripple(interaction.DiscreteTrack.from_case(CASE_STUDY),
    ...                    interaction.Wheel(1000.0, 112.5e3), 90 / 3.6)
    >>> round(r.peak_to_peak / 1e3, 2), round(r.strongest_frequency, 1), round(r.passing_frequency, 1)
    (1.72, 41.7, 41.7)
    """
    run = interaction.run(track_, wheel, speed, interaction.flat(length), before=before, after=0.0)
    P = run.contact_force
    spectrum = np.abs(np.fft.rfft(P - P.mean()))
    strongest = float(np.fft.rfftfreq(P.size, run.time_step)[np.argmax(spectrum)])
    return SleeperRipple(run.s, P, run.sleepers, float(np.ptp(P)), strongest, float(speed / track_.spacing))
