"""Reading a track recording and finding its dips, against pandas.read_csv on the same file.

    python -m benchmarks.recording            # 100 km of two rails at 0.25 m: ~1 min on 2 cores
    python -m benchmarks.recording --quick    # 5 km: a smoke run, not a measurement

The recording is :func:`railnb.recording.synthetic`'s: 100 km of two rails on German
low-disturbance background, 0.25 m apart (400 000 rows, 800 000 samples), with 100 cosine dips
of 3–25 m and 10–30 mm at random places and rails (seed 0), written as the millimetres of a
recording car's export to three decimals. Two files of it: ``plain.csv`` (a header, then the
numbers: pandas' best case) and ``export.csv`` (a units row under the header, as exports have:
``pandas.read_csv`` alone then reads the columns as text).

Timed side by side, interleaved, medians of the repeats (:mod:`benchmarks.timing`):

* ``pandas.read_csv(path)`` — the baseline of issue 25's goal (read and screen in ≤ 3× it);
* ``pandas.read_csv(path, skiprows=[1])`` on the export — what a user who knows the units row types;
* ``railnb.recording.read_csv`` — sniffing, one pass of pandas' C parser on the three columns,
  the grid's checks (a gap told from a jump), the Recording;
* ``find_defects`` at a D1 threshold of 4 mm (4.4 σ of the background's D1) — the D1 band-pass of both
  rails (``searched_signal``) and the fit of every group of marks; and read + find together.

Memory: tracemalloc's peak during ``read_csv`` and during ``find_defects``, against the file's
arrays (three columns of float64). Where find's time goes: a run with each stage's time summed.
Speed is reported here, never asserted in tests.
"""

from __future__ import annotations

import argparse
import collections
import os
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from .timing import interleaved, stats

THRESHOLD = 0.004  # [m] in D1


def make_recording(length):
    from railnb.recording import synthetic

    rng = np.random.default_rng(0)
    n = max(int(round(length / 1000.0)), 1)
    centres = np.sort(rng.uniform(200.0, length - 200.0, n))
    dips = [(c, rng.uniform(3.0, 25.0), rng.uniform(0.01, 0.03), rng.choice(["left", "right", "both"]))
            for c in centres]
    return synthetic(length, 0.25, dips=dips, seed=1), dips


def write_files(rec, folder):
    lines = np.column_stack([rec.chainage, rec.left * 1e3, rec.right * 1e3])
    body = "\n".join(f"{s:.2f},{a:.3f},{b:.3f}" for s, a, b in lines) + "\n"
    plain, export = Path(folder) / "plain.csv", Path(folder) / "export.csv"
    plain.write_text("chainage,left,right\n" + body)
    export.write_text("chainage,left,right\nm,mm,mm\n" + body)
    return plain, export


def stages(rec):
    """find_defects once with the time of each of its stages summed, [s]."""
    from railnb.recording import find_defects, measuring

    spent, calls = collections.Counter(), collections.Counter()
    names = ("searched_signal", "_groups", "_locate", "_fit_located", "_polish", "_one_per_dip")
    saved = {name: getattr(measuring, name) for name in names}

    def timed(name, f):
        def g(*args, **kwargs):
            start = time.perf_counter()
            try:
                return f(*args, **kwargs)
            finally:
                spent[name] += time.perf_counter() - start
                calls[name] += 1
        return g

    try:
        for name, f in saved.items():
            setattr(measuring, name, timed(name, f))
        start = time.perf_counter()
        table = find_defects(rec, THRESHOLD)
        total = time.perf_counter() - start
    finally:
        for name, f in saved.items():
            setattr(measuring, name, f)
    return total, dict(spent), dict(calls), len(table)


def peak_memory(f):
    tracemalloc.start()
    try:
        result = f()
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def bench_recording(quick=False, reps=None):
    import pandas as pd

    from railnb.recording import find_defects, read_csv

    length = 5_000.0 if quick else 100_000.0
    reps = reps or (2 if quick else 11)
    rec, dips = make_recording(length)
    with tempfile.TemporaryDirectory(prefix="railnb-recording-") as folder:
        plain, export = write_files(rec, folder)
        read = {"plain": lambda: read_csv(plain, chainage="chainage", left="left", right="right"),
                "export": lambda: read_csv(export, chainage="chainage", left="left", right="right")}
        got = read["export"]()
        find_defects(got, THRESHOLD)  # the banks of measured dips and their resolution: once per process
        times = interleaved({
            "pandas.read_csv, plain": lambda: pd.read_csv(plain),
            "railnb read_csv, plain": read["plain"],
            "pandas.read_csv, export": lambda: pd.read_csv(export, low_memory=False),
            "pandas.read_csv(skiprows=[1]), export": lambda: pd.read_csv(export, skiprows=[1]),
            "railnb read_csv, export": read["export"],
            "find_defects": lambda: find_defects(got, THRESHOLD),
            "read_csv + find_defects, plain": lambda: find_defects(read["plain"](), THRESHOLD),
        }, reps)
        _, read_peak = peak_memory(read["plain"])
        _, find_peak = peak_memory(lambda: find_defects(got, THRESHOLD))
        sizes = {"plain": plain.stat().st_size, "export": export.stat().st_size}
    total, spent, calls, found = stages(got)
    arrays = 3 * len(rec) * 8
    return {"length": length, "rows": len(rec), "dips": len(dips), "found": found, "reps": reps,
            "times": {name: stats(t) for name, t in times.items()}, "file_bytes": sizes, "arrays_bytes": arrays,
            "read_peak_bytes": read_peak, "find_peak_bytes": find_peak, "stages": spent, "stage_calls": calls,
            "stages_total": total}


def markdown(result):
    t = {name: s["median"] for name, s in result["times"].items()}
    base = t["pandas.read_csv, plain"]
    lines = [f"{result['length'] / 1000:g} km of two rails at 0.25 m: {result['rows']} rows, "
             f"{2 * result['rows']} samples, {result['dips']} dips drawn, {result['found']} defects found at a D1 "
             f"threshold of {THRESHOLD * 1e3:g} mm; files {result['file_bytes']['plain'] / 1e6:.1f} MB (plain), "
             f"{result['file_bytes']['export'] / 1e6:.1f} MB (with a units row); medians of {result['reps']} "
             "interleaved runs", "",
             "| path | median [ms] | p95 [ms] | vs pandas.read_csv, plain |", "|---|---|---|---|"]
    for name, s in result["times"].items():
        lines.append(f"| {name} | {1e3 * s['median']:.0f} | {1e3 * s['p95']:.0f} | {s['median'] / base:.2f}× |")
    lines += ["", f"Memory: read_csv's peak {result['read_peak_bytes'] / 1e6:.1f} MB, find_defects' "
              f"{result['find_peak_bytes'] / 1e6:.1f} MB, against the file's arrays "
              f"{result['arrays_bytes'] / 1e6:.1f} MB ({result['read_peak_bytes'] / result['arrays_bytes']:.1f}× and "
              f"{result['find_peak_bytes'] / result['arrays_bytes']:.1f}×).", "",
              f"Where find_defects' {1e3 * result['stages_total']:.0f} ms went (one run, each stage's time summed; "
              "the fit's polish is inside the fit, the fit inside its group):", "",
              "| stage | ms | calls | µs per call |", "|---|---|---|---|"]
    for name, value in sorted(result["stages"].items(), key=lambda item: -item[1]):
        n = result["stage_calls"][name]
        lines.append(f"| {name} | {1e3 * value:.0f} | {n} | {1e6 * value / n:.0f} |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 km, two repetitions: a smoke run")
    args = parser.parse_args(argv)
    print(f"{'quick run: ' if args.quick else ''}{os.cpu_count()} cores, load average at start "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    result = bench_recording(args.quick)
    print(markdown(result))
    print(f"\nload average at end {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return result


if __name__ == "__main__":
    main()
