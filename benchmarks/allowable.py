"""The allowable-defect chart: one shock spectrum for every speed, against one per speed.

    python -m benchmarks.allowable [--out benchmarks/results/allowable.md]   # ~2 min on 2 cores
    python -m benchmarks.allowable --quick    # a smoke run

The chart of notebook 10 draws the allowable sagitta against wavelength for seven speeds
(:data:`railnb.dashboards.acceptability.CHART_SPEEDS_KMH` and the line speed). The obvious
code calls :func:`railnb.assessment.allowable_sagitta` per speed on a wavelength grid (1–70 m,
ratio 1.05 between neighbours: 87 points, 609 spectra); railnb's
:func:`railnb.assessment.allowable_sagitta_curves` computes one spectrum on a grid of frequency
ratios that serves every speed (145 values of n for 20–300 km/h), and keeps it, so that a
line-speed move computes nothing new (the third row). Medians of interleaved runs, ratios
side by side, undamped and damped; the verdict of one point (:func:`railnb.assessment.assess`)
for a new wavelength and for a new sagitta; and the verdict on a short dip, which the beam
model gives (n < 2): its root-finds on the sagitta run the beam model at one speed and
wavelength again and again, each run's set-up kept for the next (railnb) or computed anew.
Printed as a Markdown table.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402

from railnb import _interaction, assessment, limits, presets, units  # noqa: E402
from railnb.dashboards.acceptability import CHART_SPEEDS_KMH, CHART_WAVELENGTH, SPEED_RANGE_KMH  # noqa: E402

from .timing import interleaved, stats  # noqa: E402

LINE_SPEED_KMH = 250.0
RESULTS = Path(__file__).resolve().parent / "results" / "allowable.md"
#: A dip the beam model judges (n < 2): wavelength [m], speed [km/h], sagitta [m].
SHORT_DIP = (1.5, 160.0, 0.002)


def _without_kept_set_ups(fn):
    """``fn()`` with no run's set-up kept for the next (``railnb._interaction._SETUPS_KEPT = 0``)."""
    kept = _interaction._SETUPS_KEPT
    _interaction._SETUPS_KEPT = 0
    try:
        return fn()
    finally:
        _interaction._SETUPS_KEPT = kept


def chart_inputs(case):
    speeds = units.kmh_to_ms(np.array([*CHART_SPEEDS_KMH, LINE_SPEED_KMH]))
    return speeds, limits.wheel_force_limit(speeds, case.Q).value


def per_speed(case, zeta):
    """The obvious code: allowable_sagitta on a wavelength grid, one call per speed."""
    speeds, force_limits = chart_inputs(case)
    lam = np.geomspace(*CHART_WAVELENGTH, 87)
    return [assessment.allowable_sagitta(lam, v, case.Q, case.h_track, case.m_nsm, case.m_track, q, 0.0, zeta)
            for v, q in zip(speeds, force_limits)]


def shared(case, zeta, cached=False):
    """railnb's chart: one spectrum (computed anew unless ``cached``)."""
    if not cached:
        assessment._grid_increments.cache_clear()
    speeds, force_limits = chart_inputs(case)
    return assessment.allowable_sagitta_curves(speeds, case.Q, case.h_track, case.m_nsm, case.m_track, force_limits,
                                           0.0, zeta, speed_range=tuple(units.kmh_to_ms(np.array(SPEED_RANGE_KMH))))


def main(argv=None):
    from .report import load_average, machine, publish, summary

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one repetition: a smoke run, not a measurement")
    parser.add_argument("--out", type=Path, default=None,
                        help=f"write the Markdown there (a full run: {RESULTS.relative_to(RESULTS.parents[2])})")
    args = parser.parse_args(argv)
    reps = 1 if args.quick else 11
    m = machine()
    rows = measure(reps)
    m["load_average_end"] = load_average()
    publish(summary("allowable", args.quick, m, markdown(rows)), args.out)
    return rows


def measure(reps):
    """The rows (path, code, median [s], p95 [s], the path's first code's median ÷ this one's),
    from ``reps`` interleaved runs of each code."""
    case = presets.build_case()
    rows = []
    for zeta in (0.0, 0.1):
        shared(case, zeta)  # the same answer, point by point (tests/test_limits.py checks it)
        times = interleaved({
            "per speed": lambda: per_speed(case, zeta),
            "shared": lambda: shared(case, zeta),
            "shared, kept": lambda: shared(case, zeta, cached=True),
        }, reps)
        base = stats(times["per speed"])["median"]
        for name in ("per speed", "shared", "shared, kept"):
            s = stats(times[name])
            rows.append((f"chart, ζ = {zeta:g}", name, s["median"], s["p95"], base / s["median"]))
    lam = iter(10.0 + 0.01 * np.arange(1000))
    sag = iter(1e-3 * (5.0 + 0.01 * np.arange(1000)))
    V = units.kmh_to_ms(LINE_SPEED_KMH)
    times = interleaved({
        "new wavelength": lambda: assessment.assess(next(lam), 0.005, V, case, track_class=9),
        "new sagitta": lambda: assessment.assess(10.0, next(sag), V, case, track_class=9),
    }, reps * 3)
    for name in ("new wavelength", "new sagitta"):
        s = stats(times[name])
        rows.append(("assess, one point", name, s["median"], s["p95"], float("nan")))
    # A short dip, where the beam model gives the verdict: its root-finds on the sagitta run it
    # again and again at one speed and wavelength, sharing each run's set-up (kept) or not.
    short = iter(SHORT_DIP[0] + 0.01 * np.arange(1000))
    V_short = units.kmh_to_ms(SHORT_DIP[1])
    times = interleaved({
        "none kept": lambda: _without_kept_set_ups(
            lambda: assessment.assess(next(short), SHORT_DIP[2], V_short, case, track_class=6)),
        "set-ups kept": lambda: assessment.assess(next(short), SHORT_DIP[2], V_short, case, track_class=6),
    }, reps)
    base = stats(times["none kept"])["median"]
    for name in ("none kept", "set-ups kept"):
        s = stats(times[name])
        rows.append((f"assess, a {SHORT_DIP[0]:g} m dip at {SHORT_DIP[1]:g} km/h (the beam model)", name,
                     s["median"], s["p95"], base / s["median"]))
    return rows


def markdown(rows):
    """The rows as a Markdown table."""
    lines = ["| path | code | median [ms] | p95 [ms] | × the path's first code |", "|---|---|---|---|---|"]
    for path, name, median, p95, ratio in rows:
        shown = "—" if np.isnan(ratio) else f"{ratio:.1f}×"
        lines.append(f"| {path} | {name} | {1e3 * median:.1f} | {1e3 * p95:.1f} | {shown} |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
