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
  rails (``searched_signal``) and the fit of every group of marks; and read + find together;
* ``screen`` at 160 km/h on FRA class 6 track — found, fitted, judged (:mod:`railnb.ranking`'s tables,
  ``assess`` where they cannot decide), ranked, the 200 m sections — at the same 4 mm (about the issue's
  hundred defects) and at its own default threshold (every dip of utilisation ≥ ½: several hundred marks
  of the background too); and read + screen together, on each file.

A network: the same 100 km as eight files of 12.5 km, screened by ``screen_files`` one after the other,
on two local processes, and on a ``dask.distributed`` LocalCluster of two workers: the speed-up.

Memory: tracemalloc's peak during ``read_csv``, ``find_defects`` and ``screen``, against the file's
arrays (three columns of float64). Where the time goes: a run of find with each stage's time summed,
and a run of screen split into finding, judging and the sections.
Speed is reported here, never asserted in tests.
"""

from __future__ import annotations

import argparse
import collections
import tempfile
import time
import tracemalloc
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .timing import interleaved, stats

THRESHOLD = 0.004  # [m] in D1
SPEED = 160.0 / 3.6  # [m/s] the line speed of the screenings
TRACK_CLASS = 6
NETWORK_FILES = 8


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


@contextmanager
def timed_stages(module, names):
    """Within it, each of ``module``'s functions ``names`` is timed: the Counters yielded sum its
    seconds and its calls."""
    spent, calls = collections.Counter(), collections.Counter()
    saved = {name: getattr(module, name) for name in names}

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
            setattr(module, name, timed(name, f))
        yield spent, calls
    finally:
        for name, f in saved.items():
            setattr(module, name, f)


def stages(rec):
    """find_defects once with the time of each of its stages summed, [s]."""
    from railnb.recording import find_defects, measuring

    names = ("searched_signal", "_groups", "_locate", "_fit_located", "_polish", "_one_per_dip")
    with timed_stages(measuring, names) as (spent, calls):
        start = time.perf_counter()
        table = find_defects(rec, THRESHOLD)
        total = time.perf_counter() - start
    return total, dict(spent), dict(calls), len(table)


def peak_memory(f):
    tracemalloc.start()
    try:
        result = f()
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def screen_stages(rec, threshold=None):
    """screen once, split into finding, judging and the sections [s], and what it found."""
    from railnb.recording import screening

    with timed_stages(screening, ("_find", "_judge", "_sections")) as (spent, _):
        start = time.perf_counter()
        s = screening.screen(rec, SPEED, track_class=TRACK_CLASS, threshold=threshold)
        total = time.perf_counter() - start
    spent = dict(spent)
    return {"total": total, "stages": spent, "defects": len(s.defects), "by_assess": int(s.defects["exact"].sum()),
            "unexplained": len(s.unexplained), "threshold": s.threshold}


def bench_recording(quick=False, reps=None):
    import pandas as pd

    from railnb.recording import find_defects, read_csv, screen

    length = 5_000.0 if quick else 100_000.0
    reps = reps or (2 if quick else 11)
    slow_reps = 1 if quick else 3
    rec, dips = make_recording(length)
    with tempfile.TemporaryDirectory(prefix="railnb-recording-") as folder:
        plain, export = write_files(rec, folder)
        read = {"plain": lambda: read_csv(plain, chainage="chainage", left="left", right="right"),
                "export": lambda: read_csv(export, chainage="chainage", left="left", right="right")}
        got = read["export"]()
        screen(got, SPEED, track_class=TRACK_CLASS)  # the banks, the tables' nodes: once per process
        times = interleaved({
            "pandas.read_csv, plain": lambda: pd.read_csv(plain),
            "railnb read_csv, plain": read["plain"],
            "pandas.read_csv, export": lambda: pd.read_csv(export, low_memory=False),
            "pandas.read_csv(skiprows=[1]), export": lambda: pd.read_csv(export, skiprows=[1]),
            "railnb read_csv, export": read["export"],
            "find_defects": lambda: find_defects(got, THRESHOLD),
            "read_csv + find_defects, plain": lambda: find_defects(read["plain"](), THRESHOLD),
            "screen (4 mm)": lambda: screen(got, SPEED, track_class=TRACK_CLASS, threshold=THRESHOLD),
            "read_csv + screen (4 mm), plain": lambda: screen(read["plain"](), SPEED, track_class=TRACK_CLASS,
                                                              threshold=THRESHOLD),
            "read_csv + screen (4 mm), export": lambda: screen(read["export"](), SPEED, track_class=TRACK_CLASS,
                                                               threshold=THRESHOLD),
        }, reps)
        slow = interleaved({
            "pandas.read_csv, plain": lambda: pd.read_csv(plain),
            "read_csv + screen (default threshold), plain": lambda: screen(read["plain"](), SPEED,
                                                                           track_class=TRACK_CLASS),
        }, slow_reps, warmup=0)
        _, read_peak = peak_memory(read["plain"])
        _, find_peak = peak_memory(lambda: find_defects(got, THRESHOLD))
        _, screen_peak = peak_memory(lambda: screen(got, SPEED, track_class=TRACK_CLASS, threshold=THRESHOLD))
        sizes = {"plain": plain.stat().st_size, "export": export.stat().st_size}
    total, spent, calls, found = stages(got)
    screened = {"4 mm": screen_stages(got, THRESHOLD), "default": screen_stages(got)}
    arrays = 3 * len(rec) * 8
    return {"length": length, "rows": len(rec), "dips": len(dips), "found": found, "reps": reps,
            "slow_reps": slow_reps, "times": {name: stats(t) for name, t in times.items()},
            "slow_times": {name: stats(t) for name, t in slow.items()}, "file_bytes": sizes, "arrays_bytes": arrays,
            "read_peak_bytes": read_peak, "find_peak_bytes": find_peak, "screen_peak_bytes": screen_peak,
            "stages": spent, "stage_calls": calls, "stages_total": total, "screen": screened,
            "network": bench_network(rec, quick)}


def _warm():
    """Build a process's banks of measured dips and tables once: a small screening."""
    from railnb.recording import screen, synthetic

    screen(synthetic(1000.0, dips=[(500.0, 10.0, 0.01, "both")]), SPEED, track_class=TRACK_CLASS, threshold=THRESHOLD)


def bench_network(rec, quick=False):
    """The recording cut into files, screened serially, on two local processes and on a two-worker
    LocalCluster: seconds of each (one run each), and the defects found (the same in all three). The main
    process and the cluster's workers have built their banks before (a long-lived cluster has); the local
    processes are a fresh pool, as ``screen_files`` starts one per call, and each builds its own."""
    from railnb.recording import screen_files

    files = 2 if quick else NETWORK_FILES
    piece = len(rec) // files
    out = {"files": files, "file_length": piece * rec.step}
    with tempfile.TemporaryDirectory(prefix="railnb-network-") as folder:
        paths = []
        for k in range(files):
            part = slice(k * piece, (k + 1) * piece)
            path = Path(folder) / f"line_{k}.csv"
            lines = np.column_stack([rec.chainage[part], rec.left[part] * 1e3, rec.right[part] * 1e3])
            path.write_text("chainage,left,right\n" + "\n".join(f"{s:.2f},{a:.3f},{b:.3f}" for s, a, b in lines) + "\n")
            paths.append(path)
        read = {"chainage": "chainage", "left": "left", "right": "right"}
        kwargs = dict(read=read, track_class=TRACK_CLASS)  # the default threshold: what a user gets
        tables = {}
        start = time.perf_counter()
        tables["serial"] = screen_files(paths, SPEED, max_workers=1, **kwargs)[0]
        out["serial"] = time.perf_counter() - start
        start = time.perf_counter()
        tables["processes"] = screen_files(paths, SPEED, max_workers=2, **kwargs)[0]
        out["processes"] = time.perf_counter() - start
        try:
            from dask import distributed
        except ImportError:  # pragma: no cover - dask is in environment.txt
            out["dask"] = None
        else:
            with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                          dashboard_address=":0") as cluster, distributed.Client(cluster) as client:
                client.run(_warm)  # each worker's imports and banks, once (as the main process's are): not timed
                screen_files(paths[:2], SPEED, client=client, **kwargs)  # and the task's own first call: not timed
                start = time.perf_counter()
                tables["dask"] = screen_files(paths, SPEED, client=client, **kwargs)[0]
                out["dask"] = time.perf_counter() - start
    keep = ["file", "chainage", "rail", "utilisation"]
    out["same"] = all(t[keep].equals(tables["serial"][keep]) for t in tables.values())
    out["defects"] = len(tables["serial"])
    return out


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
    for name, s in result["slow_times"].items():
        if name.startswith("read_csv + screen"):
            slow_base = result["slow_times"]["pandas.read_csv, plain"]["median"]
            lines.append(f"| {name} ({result['slow_reps']} runs, beside pandas' {1e3 * slow_base:.0f} ms) | "
                         f"{1e3 * s['median']:.0f} | {1e3 * s['p95']:.0f} | {s['median'] / slow_base:.2f}× |")
    arrays = result["arrays_bytes"]
    lines += ["", f"Memory: read_csv's peak {result['read_peak_bytes'] / 1e6:.1f} MB, find_defects' "
              f"{result['find_peak_bytes'] / 1e6:.1f} MB, screen's (4 mm) {result['screen_peak_bytes'] / 1e6:.1f} MB, "
              f"against the file's arrays {arrays / 1e6:.1f} MB ({result['read_peak_bytes'] / arrays:.1f}×, "
              f"{result['find_peak_bytes'] / arrays:.1f}× and {result['screen_peak_bytes'] / arrays:.1f}×).", "",
              "Where screen's time goes (one run each):", "",
              "| threshold | defects judged | by assess | marks left unexplained | find [ms] | judge [ms] | "
              "sections [ms] | total [ms] |", "|---|---|---|---|---|---|---|---|"]
    for name, sc in result["screen"].items():
        st = sc["stages"]
        lines.append(f"| {name} ({sc['threshold'] * 1e3:.2f} mm) | {sc['defects']} | {sc['by_assess']} | "
                     f"{sc['unexplained']} | {1e3 * st.get('_find', 0):.0f} | {1e3 * st.get('_judge', 0):.0f} | "
                     f"{1e3 * st.get('_sections', 0):.0f} | {1e3 * sc['total']:.0f} |")
    net = result["network"]
    dask_text = "dask not installed" if net["dask"] is None else (
        f"a two-worker dask LocalCluster, its workers warm, {net['dask']:.2f} s ({net['serial'] / net['dask']:.2f}×)")
    lines += ["", f"A network: {net['files']} files of {net['file_length'] / 1000:g} km at 4 mm, {net['defects']} "
              f"defects: one after the other {net['serial']:.2f} s, on two fresh local processes {net['processes']:.2f} s "
              f"({net['serial'] / net['processes']:.2f}×), {dask_text}; the same table from all: {net['same']}.", "",
              f"Where find_defects' {1e3 * result['stages_total']:.0f} ms went (one run, each stage's time summed; "
              "the fit's polish is inside the fit, the fit inside its group):", "",
              "| stage | ms | calls | µs per call |", "|---|---|---|---|"]
    for name, value in sorted(result["stages"].items(), key=lambda item: -item[1]):
        n = result["stage_calls"][name]
        lines.append(f"| {name} | {1e3 * value:.0f} | {n} | {1e6 * value / n:.0f} |")
    return "\n".join(lines)


RESULTS = Path(__file__).resolve().parent / "results" / "recording.md"


def main(argv=None):
    from .report import load_average, machine, publish, summary

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 km, two repetitions: a smoke run")
    parser.add_argument("--out", type=Path, default=None,
                        help=f"write the Markdown there (a full run: {RESULTS.relative_to(RESULTS.parents[2])})")
    args = parser.parse_args(argv)
    m = machine()
    result = bench_recording(args.quick)
    m["load_average_end"] = load_average()
    import pandas as pd

    publish(summary("recording", args.quick, m, markdown(result), f"; pandas {pd.__version__}"), args.out)
    return result


if __name__ == "__main__":
    main()
