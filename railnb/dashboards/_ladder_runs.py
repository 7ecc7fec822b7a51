"""The beam model's runs behind the model-ladder dashboard, here or in a worker process.

A :class:`BeamJob` is plain data — the keywords of a :class:`railnb.interaction.DiscreteTrack`
and a :class:`railnb.interaction.Wheel`, the speed and the dip — so that it can be sent to a
worker process (a profile holds a closure and cannot be). :func:`run_part` makes one of the
two runs a comparison needs: the wheel over the cosine dip, or the same run on a perfect rail
(the reference from which the beam model's increment is measured, as
:func:`railnb.model_comparison.increment_ratio` measures it). Each process keeps the tracks
of its last few jobs, so that the Bloch modes are solved again only when the track changes,
not when only the speed, the defect or the wheel does.

:func:`compute` makes both runs of a job, into a :class:`BeamResult`: one after the other in
this process, or both at once in the worker processes of
:func:`railnb.dashboards._background.pool` (the dashboard's :class:`~._background.Background`
calls it so, from a thread, when the sliders rest: ``fan_out=True``).

This module imports no plotting or widget library: a worker process that runs it starts in
about as long as ``import railnb.interaction`` takes.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from .. import interaction

__all__ = ["BeamJob", "BeamResult", "compute", "run_part", "track_keywords", "wheel_keywords"]

#: The parameters of a :class:`railnb.interaction.DiscreteTrack` a job carries (the track's
#: other options keep their defaults: four elements a span, a ring of 60 characteristic
#: lengths, Euler–Bernoulli).
TRACK_FIELDS = ("E", "J", "rail_mass", "spacing", "pad_stiffness", "pad_damping", "sleeper_mass",
                "foundation_stiffness", "foundation_damping")
_CACHE_SIZE = 4


def track_keywords(track):
    """The constructor keywords of a default-option :class:`DiscreteTrack`, as sorted pairs."""
    return tuple((name, float(getattr(track, name))) for name in TRACK_FIELDS)


def wheel_keywords(wheel):
    """The constructor keywords of a :class:`Wheel`, as pairs (None: no primary suspension)."""
    return (("mass", wheel.mass), ("load", wheel.load), ("hertz_constant", wheel.hertz_constant),
            ("suspension_stiffness", wheel.suspension_stiffness),
            ("suspension_damping", wheel.suspension_damping), ("sprung_mass", wheel.sprung_mass))


@dataclass(frozen=True)
class BeamJob:
    """One comparison's beam-model input: track, wheel, speed [m/s], dip λ [m] and α [m],
    and the run-out after the dip [m]. Hashable: it is also the key of what is shown."""

    track: tuple
    wheel: tuple
    speed: float
    wavelength: float
    sagitta: float
    after: float = 3.0


@dataclass(frozen=True)
class BeamResult:
    """The beam model at one setting: the run over the dip, the same run on a perfect rail
    (the reference), the wall time [s] it took, or the reason it was refused."""

    job: BeamJob
    dip: interaction.RunResult | None
    flat: interaction.RunResult | None
    seconds: float
    error: str = ""


_tracks: OrderedDict = OrderedDict()


def _track(keywords):
    track = _tracks.pop(keywords, None)
    if track is None:
        track = interaction.DiscreteTrack(**dict(keywords))
    _tracks[keywords] = track  # the most recent last
    while len(_tracks) > _CACHE_SIZE:
        _tracks.popitem(last=False)
    return track


def run_part(job, part, time_step=None):
    """Run one part of ``job``: ``"dip"`` (the cosine dip) or ``"flat"`` (a perfect rail of the
    same length, the reference). A dip whose wheel is still in the air (or landing) when the
    run ends runs on, twice as long, up to :data:`_LONGER_RUNS` times. Returns (RunResult,
    seconds it took)."""
    start = time.perf_counter()
    track = _track(job.track)
    wheel = interaction.Wheel(**dict(job.wheel))
    if part == "dip":
        profile = interaction.cosine_dip(job.wavelength, job.sagitta)
    elif part == "flat":
        profile = interaction.flat(job.wavelength)
    else:
        raise ValueError(f"part must be 'dip' or 'flat'; got {part!r}")
    after = job.after
    for longer in range(_LONGER_RUNS + 1):
        try:
            result = interaction.run(track, wheel, job.speed, profile, after=after, time_step=time_step)
            break
        except interaction.RunTooShort:  # in the air, or landing, at the end: run on past it
            if longer == _LONGER_RUNS:
                raise
            after *= 2.0
    return result, time.perf_counter() - start


def compute(job, pool=None):
    """Both runs of ``job``: the dip, and the perfect rail at the dip's time step.

    Without ``pool``, one after the other in this process; with ``pool`` (an executor of
    worker processes, :func:`railnb.dashboards._background.pool`), both at once there, this
    thread waiting for them (the perfect rail again if the dip's shortest feature asked for a
    finer step).

    Returns
    -------
    BeamResult
        With the runs, or with the reason the model refused the settings (its ValueError; in
        the workers, any error, so that the dashboard's status line says what failed).

    Raises
    ------
    BrokenProcessPool, OSError
        If the worker processes cannot run: the caller computes without them.
    """
    start = time.perf_counter()
    try:
        if pool is None:
            dip, _ = run_part(job, "dip")
            flat, _ = run_part(job, "flat", dip.time_step)
        else:
            futures = [pool.submit(run_part, job, part) for part in ("dip", "flat")]
            (dip, _), (flat, _) = (f.result() for f in futures)
            if flat.time_step != dip.time_step:  # the dip's shortest feature asked for a finer step
                flat, _ = pool.submit(run_part, job, "flat", dip.time_step).result()
    except (BrokenProcessPool, OSError):
        raise
    except ValueError as exc:  # the model refuses settings it cannot resolve, and says why
        return BeamResult(job, None, None, time.perf_counter() - start, str(exc))
    except Exception as exc:  # in the workers: shown, never swallowed
        if pool is None:
            raise
        return BeamResult(job, None, None, time.perf_counter() - start, f"{type(exc).__name__}: {exc}")
    return BeamResult(job, dip, flat, time.perf_counter() - start)


#: How often a dip's run is made twice as long when its wheel has not landed, or its landing
#: force not peaked, by its end (the dashboard's window stays λ + ``after``; the landing force
#: is the whole run's).
_LONGER_RUNS = 3


#: How much lower a worker process's scheduling priority is than the kernel's (Unix ``nice``).
#: The beam model runs for about a second after the sliders rest; at the kernel's priority,
#: on a machine with as many cores as the browser, the server and the kernel keep busy, it
#: slowed the next slider step a person makes. Niced, it takes what they leave. [-]
NICENESS = 10


def worker_init():
    """A worker process's initializer: the kernel's interrupt (Ctrl-C, a notebook's ■) is for
    the kernel, not for a run in the background (the dashboard drops what it no longer
    needs); and the worker yields the processor to the kernel and the browser
    (:data:`NICENESS`, where the system has ``os.nice``)."""
    import os
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        os.nice(NICENESS)
    except (AttributeError, OSError):  # no os.nice (Windows), or not allowed: as it was
        pass
