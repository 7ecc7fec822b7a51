"""Smoke test of benchmarks/model_ladder.py: it runs and reports what it says. Speed is reported
by the benchmark, never asserted here."""

import math

from benchmarks import model_ladder as bench


def test_bench_model_ladder_quick(tmp_path):
    out = tmp_path / "model_ladder.md"
    result = bench.main(["--quick", "--out", str(out)])
    for key, _ in bench.ROWS:
        assert result[key] > 0 and math.isfinite(result[key]), key
    # a release shows the result no sooner than the release delay after the last move
    assert min(result["release_to_shown_all"]) > result["release_delay"]
    text = out.read_text(encoding="utf-8")
    assert text.startswith("# benchmarks/model_ladder.py") and "--quick" in text
    assert f"| {result['full_draw'] * 1e3:.1f} |" in text
