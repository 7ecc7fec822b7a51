"""Smoke test of benchmarks/recording.py: it runs on 5 km, finds the dips it drew, and reports what it says.
Speed is reported by the benchmark, never asserted here."""

import math

from benchmarks import recording as bench


def test_bench_recording_quick():
    result = bench.bench_recording(quick=True, reps=1)
    assert result["rows"] == 20_000 and result["dips"] == 5 and result["found"] >= 4
    assert set(result["times"]) == {"pandas.read_csv, plain", "railnb read_csv, plain", "pandas.read_csv, export",
                                    "pandas.read_csv(skiprows=[1]), export", "railnb read_csv, export",
                                    "find_defects", "read_csv + find_defects, plain", "screen (4 mm)",
                                    "read_csv + screen (4 mm), plain", "read_csv + screen (4 mm), export"}
    assert set(result["slow_times"]) == {"pandas.read_csv, plain", "read_csv + screen (default threshold), plain"}
    for sc in result["screen"].values():
        assert sc["defects"] >= 4 and 0 <= sc["by_assess"] <= sc["defects"] and sc["total"] > 0
        assert {"_find", "_judge", "_sections"} <= set(sc["stages"])
    net = result["network"]
    assert net["files"] == 2 and net["same"] and net["defects"] >= 4
    assert all(s["median"] > 0 and math.isfinite(s["median"]) for s in result["times"].values())
    assert result["arrays_bytes"] == 3 * 20_000 * 8 and result["read_peak_bytes"] > 0
    assert {"searched_signal", "_locate", "_fit_located"} <= set(result["stages"])
    text = bench.markdown(result)
    assert "| find_defects |" in text and "| screen (4 mm) |" in text and "A network: 2 files" in text
