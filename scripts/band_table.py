"""Make the shipped table of the strictest D1 factor: railnb/data/d1_strictest.csv.

    python -m scripts.band_table              # the table (seconds)
    python -m scripts.band_table --check 5    # recompute 5 rows of the file and compare

Each row is a wavelength λ_k = 1.01^k over 0.5–500 m and the largest D1(λ, α = 1) over
railnb.limits.PLAUSIBLE_READINGS (railnb.limits.band_readings: one FFT per wavelength for the
28 readings, a few ms). railnb.limits.tabled_d1_factor reads it off for a ranking of many dips
(railnb.ranking); tests/test_limits.py recomputes rows of the shipped file, so that it cannot go
stale unnoticed.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from railnb import export, limits


def check(path=limits.D1_TABLE_FILE, rows=5, seed=0):
    """Recompute ``rows`` random rows of the table; return the largest relative difference."""
    t = export.read_csv(path)
    lam, factor = t["wavelength"][1], t["d1_per_sagitta"][1]
    pick = np.random.default_rng(seed).choice(lam.size, rows, replace=False)
    again = limits.band_readings(lam[pick]).max(axis=0)
    return float(np.max(np.abs(again / factor[pick] - 1.0)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", type=int, metavar="ROWS", help="recompute ROWS rows of the file instead")
    args = parser.parse_args(argv)
    if args.check:
        worst = check(rows=args.check)
        print(f"largest relative difference: {worst:.2e}")
        return 0 if worst < 1e-9 else 1
    start = time.perf_counter()
    path = limits.write_d1_table()
    print(f"{path}: {limits.d1_table_wavelengths().size} wavelengths in {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
