"""Make notebook 09's map: where the paper's model holds, over wavelength × speed.

    python -m scripts.increment_map              # the full map -> railnb/data/increment_map.csv
    python -m scripts.increment_map --check 3    # recompute 3 cells of the file and compare

Each cell is the ratio of the paper's peak contact-force increment to the beam model's
(:func:`railnb.model_comparison.increment_ratio`: two runs of the wheel on the discrete track,
over the dip and on a perfect rail) for the case study's track and wheel and a 1 mm dip, on the
grid of :data:`railnb.model_comparison.MAP_SPEEDS_KMH` × ``MAP_WAVELENGTHS``. The cells
run in parallel on the machine's cores (:func:`railnb.model_comparison.compute_increment_map`); the full
map takes some minutes on 2 cores, most of it at low speed and long wavelength, where a run has
the most time steps. ``tests/test_dashboard_model_ladder.py`` recomputes a few cells of the
shipped file, so that it cannot go stale unnoticed.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from railnb import model_comparison

ROOT = Path(__file__).resolve().parents[1]
OUT = model_comparison.MAP_FILE


def progress_bar(stream=sys.stderr):
    """A text progress bar: (done, total) -> one line, rewritten, with the time taken."""
    start = time.perf_counter()

    def show(done, total):
        width = 40
        filled = int(width * done / total)
        elapsed = time.perf_counter() - start
        stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} cells, {elapsed:6.0f} s")
        if done == total:
            stream.write("\n")
        stream.flush()

    return show


def check(path, cells=3, seed=0):
    """Recompute ``cells`` random cells of the map in ``path``; return the largest relative
    difference from the file."""
    data = model_comparison.read_increment_map(path)
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(cells):
        i, j = rng.integers(data.wavelength.size), rng.integers(data.speed_kmh.size)
        again = model_comparison.compute_increment_map([data.speed_kmh[j]], [data.wavelength[i]], data.sagitta,
                                                       max_workers=1).ratio[0, 0]
        diff = abs(again - data.ratio[i, j]) / abs(data.ratio[i, j])
        print(f"V = {data.speed_kmh[j]:g} km/h, λ = {data.wavelength[i]:g} m: file {data.ratio[i, j]:.6f}, "
              f"now {again:.6f}")
        worst = max(worst, diff)
    return worst


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help="the CSV to write (default: %(default)s)")
    parser.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    parser.add_argument("--check", type=int, metavar="CELLS", help="recompute CELLS cells of --out instead")
    args = parser.parse_args(argv)
    if args.check:
        worst = check(args.out, args.check)
        print(f"largest relative difference: {worst:.2e}")
        return 0 if worst < 1e-6 else 1
    start = time.perf_counter()
    data = model_comparison.compute_increment_map(progress=progress_bar(), max_workers=args.workers)
    path = model_comparison.write_increment_map(args.out, data)
    refused = int(np.isnan(data.ratio).sum())
    print(f"{path}: {data.ratio.size} cells ({refused} refused) in {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
