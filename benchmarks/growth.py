"""Aligning two runs of a line and comparing their screenings, against screening one of them.

    python -m benchmarks.growth                # two 100 km runs at 0.25 m: a few minutes on 2 cores
    python -m benchmarks.growth --quick        # 5 km: a smoke run, not a measurement
    python -m benchmarks.growth --out benchmarks/results/growth.md

The runs are :func:`railnb.recording.synthetic`'s, as :mod:`benchmarks.recording` draws its
line: 100 km of two rails on German low-disturbance background, 0.25 m apart, with 100 cosine
dips of 3–25 m and 10–30 mm at random places and rails (seed 0). The second run is the same
line a year later: every dip 2 mm deeper, its chainage drifting (an offset of 4.2 m and a
stretch of 0.3 ‰: 34 m at the far end), and its own noise, an independent draw of the
spectrum at a fifth of its amplitude.

Timed side by side, interleaved, medians of the repeats (:mod:`benchmarks.timing`):

* ``screen`` of one run at 160 km/h, FRA class 6, the default threshold — the baseline: what
  a comparison must not cost much more than;
* ``align``, one offset (``window=None``; on the first run offset by 4.2 m with its own noise, as
  one offset cannot follow the stretch: it is refused there), and ``align, window=500 m`` (an
  offset per window, ±50 m searched, on the drifting run), each with the searched signals of
  both runs;
* ``compare`` of the two screenings, given the alignment (matching, growth, forecast);
* ``align (500 m) + compare`` together.

The alignment's accuracy is reported with it: the largest difference between the windows'
offsets and the drift's (−e at their centroids). Speed is reported here, never asserted in tests.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import time
from pathlib import Path

import numpy as np

from .timing import interleaved, stats

SPEED = 160.0 / 3.6
TRACK_CLASS = 6
DRIFT = (4.2, 3e-4)
DATES = ("2025-06-02", "2026-06-01")


def make_runs(length):
    """The two runs (module docstring), the first offset by 4.2 m with its own noise (no stretch: one offset
    aligns it), and the dips of the first."""
    from railnb.recording import Recording, synthetic

    rng = np.random.default_rng(0)
    n = max(round(length / 1000.0), 1)
    centres = np.sort(rng.uniform(200.0, length - 200.0, n))
    dips = [(c, rng.uniform(3.0, 25.0), rng.uniform(0.01, 0.03), rng.choice(["left", "right", "both"]))
            for c in centres]
    first = synthetic(length, 0.25, dips=dips, seed=1)
    later = [(c, lam, alpha + 0.002, rail) for c, lam, alpha, rail in dips]
    second = synthetic(length, 0.25, dips=later, seed=1, drift=DRIFT)
    noise = synthetic(length, 0.25, seed=2)
    second = Recording.from_arrays(second.chainage, second.left + 0.2 * noise.left, second.right + 0.2 * noise.right)
    shifted = Recording.from_arrays(first.chainage + DRIFT[0], first.left + 0.2 * noise.left,
                                    first.right + 0.2 * noise.right)  # an offset alone: one offset aligns it
    return first, second, shifted, dips


def bench_growth(quick=False, reps=None):
    from railnb.recording import align, compare, screen

    length = 5_000.0 if quick else 100_000.0
    reps = reps or (2 if quick else 5)
    first, second, shifted, dips = make_runs(length)
    kwargs = {"track_class": TRACK_CLASS}
    screened = [screen(first, SPEED, **kwargs), screen(second, SPEED, **kwargs)]  # the tables' caches: once
    windowed = align(first, second, max_offset=50.0, window=500.0)
    times = interleaved({
        "screen (one run)": lambda: screen(first, SPEED, **kwargs),
        "align, one offset": lambda: align(first, shifted, max_offset=50.0),
        "align, window=500 m": lambda: align(first, second, max_offset=50.0, window=500.0),
        "compare (given the alignment)": lambda: compare(screened, DATES, alignments=[None, windowed]),
        "align (500 m) + compare": lambda: compare(screened, DATES, recordings=[first, second], max_offset=50.0,
                                                   window=500.0),
    }, reps)
    truth = -(DRIFT[0] + DRIFT[1] * windowed.chainage)  # s_ref = s_other − e(x), x ≈ s_ref
    c = compare(screened, DATES, alignments=[None, windowed])
    table = c.defects
    both = table[table["recordings"] == 2]
    planted = np.array([d[0] for d in dips])
    matched = sum(np.min(np.abs(both["chainage"].to_numpy() - x)) < 1.0 for x in planted) if len(both) else 0
    return {"length": length, "rows": len(first), "dips": len(dips), "reps": reps,
            "times": {name: stats(t) for name, t in times.items()},
            "windows": int(windowed.offsets.size), "offset_error": float(np.max(np.abs(windowed.offsets - truth))),
            "correlation": float(windowed.correlation), "defects": [len(s.defects) for s in screened],
            "rows_compared": len(table), "matched_rows": len(both), "planted_matched": int(matched)}


def markdown(result):
    t = {name: s["median"] for name, s in result["times"].items()}
    base = t["screen (one run)"]
    lines = [(f"Two runs of {result['length'] / 1000:g} km of two rails at 0.25 m ({result['rows']} rows each), "
              f"{result['dips']} dips drawn; the second a year later, 2 mm deeper, drifting "
              f"(e = {DRIFT[0]:g} m + {DRIFT[1]:g} x) with its own noise. Screened at {SPEED * 3.6:.0f} km/h, FRA "
              f"class {TRACK_CLASS}: {result['defects'][0]} and {result['defects'][1]} defects; medians of "
              f"{result['reps']} interleaved runs"), "",
             "| path | median [ms] | p95 [ms] | vs screen (one run) |", "|---|---|---|---|"]
    for name, s in result["times"].items():
        lines.append(f"| {name} | {1e3 * s['median']:.0f} | {1e3 * s['p95']:.0f} | {s['median'] / base:.2f}× |")
    lines += ["", (f"Alignment with 500 m windows: {result['windows']} windows, the weakest ρ = "
                   f"{result['correlation']:.3f}, the offsets within {1e3 * result['offset_error']:.0f} mm of the "
                   f"drift's. Compared: {result['rows_compared']} rows, {result['matched_rows']} seen in both runs, "
                   f"{result['planted_matched']} of the {result['dips']} drawn dips among them.")]
    return "\n".join(lines)


def _header():
    import numpy
    import pandas
    import scipy

    try:
        commit = subprocess.run(["git", "log", "-1", "--format=%h (\"%s\")"], capture_output=True, text=True,
                                check=True, cwd=Path(__file__).resolve().parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "an unknown commit"
    when = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    return (f"`python -m benchmarks.growth` on the code of {commit}, {when}, {os.cpu_count()} cores (shared with "
            f"other sessions), Python {platform.python_version()}, pandas {pandas.__version__}, numpy "
            f"{numpy.__version__}, scipy {scipy.__version__}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 km, two repetitions: a smoke run")
    parser.add_argument("--out", type=Path, help="write the results (with the machine's header) to this file")
    args = parser.parse_args(argv)
    start = f"{os.cpu_count()} cores, load average at start {' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    print(("quick run: " if args.quick else "") + start)
    result = bench_growth(args.quick)
    end = f"load average at end {' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    text = markdown(result)
    print(text + "\n\n" + end)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(f"# benchmarks/growth.py\n\n{_header()}\n\n{start}\n\n{text}\n\n{end}\n", encoding="utf-8")
    return result


if __name__ == "__main__":
    main()
