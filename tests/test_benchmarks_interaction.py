"""Smoke test of benchmarks/interaction.py: it runs, reports what it says, and its baseline
(a Newmark finite track, a method independent of railnb's Bloch modes) reproduces
railnb's peak contact force from the same static start. Speed is reported, not asserted."""

import math

from benchmarks import interaction as bench

KEYS = {"case", "run_cold", "run_cold_all", "run_warm", "one_dof", "railnb_static", "baseline",
        "ratio", "peak_increment", "peak_static_start", "peak_baseline", "peak_difference",
        "steps", "time_step", "repeats"}


def test_bench_interaction_quick():
    result = bench.bench_interaction(quick=True)
    assert set(result) == KEYS
    for key in ("run_cold", "run_warm", "one_dof", "railnb_static", "baseline"):
        assert result[key] > 0 and math.isfinite(result[key])
    # the independent method agrees: a finite track with free ends, Newmark, sparse LU
    assert result["peak_difference"] < 0.01
    assert result["peak_increment"] > 5e3
