"""The recordings railnb ships, as they were made: the answer key a screening is checked against.

``notebooks/data/`` holds two synthetic recordings, written by ``python -m scripts.recordings``
from what is defined here (seeded: the same bytes every time); the notebooks and tests that read
them take what was planted from here, so that the key and the files cannot part.

The 20 km line (:func:`line_20km`, notebook 11) is a raw recording of both rails at 0.5 m (FRA
213.333 asks at most 2 ft): a random background of the German "low disturbance" spectrum
(:mod:`railnb.irregularity`) and 24 cosine dips at known places, wavelengths, sagittas and
rails (:data:`LINE_DIPS`).

The growth runs (:func:`growth_run`, notebook 12) are four recordings of one 6 km line over two
years (:data:`GROWTH_DATES`), raw, both rails at 0.5 m: the same background (seed
:data:`GROWTH_SEED`) in every run, and dips whose sagitta changes with time at known rates
(:data:`GROWTH_DIPS`: some fast enough to reach their allowable sagitta at 160 km/h within two
years of the last run, some stable, one tamped between the second and the third run, one that
appears between them). Each run has its own location drift (:data:`GROWTH_DRIFTS`, as
:func:`railnb.recording.synthetic`'s ``drift``: the file's chainage of a point at true chainage
x is x + e(x); the first run's is the line's) and its own noise: an independent draw of the same
spectrum at :data:`GROWTH_NOISE` of its amplitude (the track's background changes a little
between runs, and the car measures it with its own error).

No public recording comes with a licence to ship: these are railnb's own.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .records import Recording
from .synthetic import synthetic

__all__ = [
    "GROWTH_DATES",
    "GROWTH_DIPS",
    "GROWTH_DRIFTS",
    "GROWTH_LENGTH",
    "GROWTH_NOISE",
    "GROWTH_NOISE_SEEDS",
    "GROWTH_SEED",
    "GROWTH_STEP",
    "LINE_DIPS",
    "LINE_LENGTH",
    "LINE_SEED",
    "LINE_SPECTRUM",
    "LINE_STEP",
    "GrowingDip",
    "growth_run",
    "growth_years",
    "line_20km",
]

#: The 20 km line: its length [m], sampling step [m], the seed of its background.
LINE_LENGTH, LINE_STEP, LINE_SEED = 20_000.0, 0.5, 25
LINE_SPECTRUM = "German low disturbance"

#: (chainage of the centre [m], wavelength [m], sagitta [m], rail) of the 20 km line's dips.
LINE_DIPS = (
    (640.0, 12.0, 0.009, "both"), (1_450.0, 6.0, 0.011, "left"), (2_310.0, 2.2, 0.004, "right"),
    (3_120.0, 18.0, 0.016, "both"), (3_900.0, 9.0, 0.007, "right"), (4_700.0, 4.0, 0.012, "left"),
    (5_520.0, 25.0, 0.022, "both"), (6_380.0, 3.0, 0.006, "both"), (7_150.0, 14.0, 0.013, "left"),
    (7_960.0, 7.5, 0.018, "both"), (8_800.0, 1.8, 0.003, "left"), (9_630.0, 11.0, 0.010, "right"),
    (10_410.0, 20.0, 0.012, "left"), (11_260.0, 5.0, 0.015, "both"), (12_090.0, 16.0, 0.025, "both"),
    (12_940.0, 8.0, 0.008, "left"), (13_700.0, 30.0, 0.030, "both"), (14_560.0, 3.5, 0.009, "right"),
    (15_330.0, 10.0, 0.020, "left"), (16_200.0, 6.5, 0.006, "both"), (17_050.0, 22.0, 0.014, "right"),
    (17_880.0, 2.6, 0.007, "both"), (18_700.0, 13.0, 0.017, "both"), (19_480.0, 9.5, 0.011, "left"),
)


def line_20km():
    """The 20 km line as a :class:`railnb.recording.Recording` (chainage increasing)."""
    return synthetic(LINE_LENGTH, LINE_STEP, spectrum=LINE_SPECTRUM, dips=LINE_DIPS, seed=LINE_SEED)


#: The growth runs: a 6 km line, both rails at 0.5 m, its background's seed.
GROWTH_LENGTH, GROWTH_STEP, GROWTH_SEED = 6_000.0, 0.5, 26
#: The dates of the four runs (ISO), about eight months apart.
GROWTH_DATES = ("2025-01-14", "2025-08-19", "2026-03-24", "2026-11-10")
#: Each run's location drift (synthetic's ``drift``): none, an offset and a stretch, a slip that builds up.
GROWTH_DRIFTS = (None, (3.6, 4e-4), (-2.8, -3e-4), ((0.0, 5.1), (3_000.0, 4.2), (6_000.0, 6.3)))
#: Each run's own noise: an independent draw of the background's spectrum at this fraction of its amplitude. [-]
GROWTH_NOISE = 0.2
#: The seed of each run's noise.
GROWTH_NOISE_SEEDS = (261, 262, 263, 264)


class GrowingDip(NamedTuple):
    """A dip of the growth runs: its sagitta at a time t [years after the first run] is
    ``sagitta + growth·t``; a tamped dip's is ``after + growth·(t − tamped)`` from ``tamped`` on; a dip that
    ``appears`` is absent before that time and ``sagitta + growth·(t − appears)`` after."""

    #: True chainage of the centre (the first run's). [m]
    chainage: float
    #: Wavelength. [m]
    wavelength: float
    #: "left", "right" or "both". [-]
    rail: str
    #: Sagitta at the first run (or when it appears). [m]
    sagitta: float
    #: Growth of the sagitta. [m/year]
    growth: float
    #: When it was tamped, in years after the first run (None: never). [year]
    tamped: float | None = None
    #: The sagitta the tamping left. [m]
    after: float = 0.0
    #: When it appeared, in years after the first run (None: there from the start). [year]
    appears: float | None = None

    def sagitta_at(self, t):
        """The sagitta at time ``t`` [years after the first run]. [m]"""
        if self.appears is not None:
            return 0.0 if t < self.appears else self.sagitta + self.growth * (t - self.appears)
        if self.tamped is not None and t >= self.tamped:
            return self.after + self.growth * (t - self.tamped)
        return self.sagitta + self.growth * t


#: The growth runs' dips: growing, stable, one already over its limit by the last run, one tamped, one new.
GROWTH_DIPS = (
    GrowingDip(300.0, 5.0, "both", 0.007, 0.0),                      # stable
    GrowingDip(650.0, 10.0, "both", 0.012, 0.005),                   # reaches its limit in 2027
    GrowingDip(1_400.0, 6.0, "left", 0.009, 0.006),                  # reaches its limit in 2027
    GrowingDip(1_800.0, 7.0, "both", 0.020, 0.004),                  # over its limit by the last run
    GrowingDip(2_150.0, 15.0, "both", 0.014, 0.0),                   # stable
    GrowingDip(2_900.0, 12.0, "right", 0.008, 0.0025),               # slow
    GrowingDip(3_600.0, 8.0, "both", 0.016, 0.004, tamped=0.9, after=0.006),  # tamped between runs 2 and 3
    GrowingDip(4_300.0, 20.0, "both", 0.011, 0.0),                   # stable
    GrowingDip(4_950.0, 9.0, "left", 0.012, 0.006, appears=1.0),     # new between runs 2 and 3
    GrowingDip(5_500.0, 4.0, "right", 0.010, 0.0035),                # reaches its limit in 2028
)


def growth_years(date):
    """Years (of 365.25 days) from the first growth run to ``date`` (ISO). [year]"""
    return float((np.datetime64(date, "D") - np.datetime64(GROWTH_DATES[0], "D")) / np.timedelta64(1, "D")) / 365.25


def growth_run(k):
    """The k-th growth run (0–3) as a :class:`railnb.recording.Recording` (chainage increasing)."""
    t = growth_years(GROWTH_DATES[k])
    dips = [(d.chainage, d.wavelength, d.sagitta_at(t), d.rail) for d in GROWTH_DIPS if d.sagitta_at(t) > 0.0]
    rec = synthetic(GROWTH_LENGTH, GROWTH_STEP, spectrum=LINE_SPECTRUM, dips=dips, seed=GROWTH_SEED,
                    drift=GROWTH_DRIFTS[k])
    noise = synthetic(GROWTH_LENGTH, GROWTH_STEP, spectrum=LINE_SPECTRUM, seed=GROWTH_NOISE_SEEDS[k])
    said = (f"run {k + 1} of 4, {GROWTH_DATES[k]}: plus an independent draw (seed {GROWTH_NOISE_SEEDS[k]}) at "
            f"{GROWTH_NOISE:g} of its amplitude")
    return Recording.from_arrays(rec.chainage, rec.left + GROWTH_NOISE * noise.left,
                                 rec.right + GROWTH_NOISE * noise.right, notes=(*rec.notes, said), source="synthetic")
