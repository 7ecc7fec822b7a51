"""Smoke test of benchmarks/model_ladder.py: it runs and reports what it says. Speed is reported
by the benchmark, never asserted here."""

import math

from benchmarks import model_ladder as bench


def test_bench_model_ladder_quick():
    result = bench.bench_model_ladder(quick=True)
    for key in ("move_blit", "move_faint", "beam_here", "beam_here_cold", "beam_workers", "release_to_shown"):
        assert result[key] > 0 and math.isfinite(result[key]), key
    # a release shows the result no sooner than the release delay after the last move
    assert min(result["release_to_shown_all"]) > result["release_delay"]
