"""Smoke test of benchmarks/growth.py: it runs on 5 km, aligns the drifted run, matches the dips it drew, and reports
what it says. Speed is reported by the benchmark, never asserted here."""

import math

from benchmarks import growth as bench


def test_bench_growth_quick(tmp_path):
    result = bench.bench_growth(quick=True, reps=1)
    assert result["rows"] == 20_000 and result["dips"] == 5 and result["windows"] == 10
    assert set(result["times"]) == {"screen (one run)", "align, one offset", "align, window=500 m",
                                    "compare (given the alignment)", "align (500 m) + compare"}
    assert all(s["median"] > 0 and math.isfinite(s["median"]) for s in result["times"].values())
    assert result["offset_error"] < 0.1 and result["correlation"] > 0.9
    assert result["planted_matched"] == result["dips"]
    text = bench.markdown(result)
    assert "| align, window=500 m |" in text and "vs screen (one run)" in text
