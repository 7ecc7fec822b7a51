"""Smoke test of benchmarks/recording.py: it runs on 5 km, finds the dips it drew, and reports what it says.
Speed is reported by the benchmark, never asserted here."""

import math

from benchmarks import recording as bench


def test_bench_recording_quick():
    result = bench.bench_recording(quick=True, reps=1)
    assert result["rows"] == 20_000 and result["dips"] == 5 and result["found"] >= 4
    assert set(result["times"]) == {"pandas.read_csv, plain", "railnb read_csv, plain", "pandas.read_csv, export",
                                    "pandas.read_csv(skiprows=[1]), export", "railnb read_csv, export",
                                    "find_defects", "read_csv + find_defects, plain"}
    assert all(s["median"] > 0 and math.isfinite(s["median"]) for s in result["times"].values())
    assert result["arrays_bytes"] == 3 * 20_000 * 8 and result["read_peak_bytes"] > 0
    assert {"searched_signal", "_locate", "_fit_located"} <= set(result["stages"])
    assert "| find_defects |" in bench.markdown(result)
