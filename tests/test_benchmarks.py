"""Smoke test of the benchmark suite (``python -m benchmarks.run``): fast, tiny sizes.

It checks that the suite runs, writes the table and the JSON with the expected keys, and
that every baseline computes the same numbers as railnb. It never asserts a speed: the
machines are shared and noisy; speed is what the suite reports, not what a test decides.
The browser benchmark is left out here (it needs minutes); its timing machinery has a
smoke test of its own among the browser tests (``tests/browser/test_benchmark_timing.py``).
"""

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from benchmarks import baselines, dashboards, run
from benchmarks.report import json_default
from railnb import defect
from railnb.dashboards._base import Dashboard

ROW_KEYS = {"benchmark", "case", "railnb", "baseline", "ratio", "accuracy", "goal", "met", "note"}
MACHINE_KEYS = {"cores", "cpu", "python", "numpy", "scipy", "matplotlib", "date"}
# Every benchmark but the browser's (minutes, and a browser).
NAMES = [name for name in run.NAMES if name != "browser"]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    result = run.run(NAMES, quick=True, out_dir=out, select=["static_load"], echo=False)
    return result, out


def test_writes_table_json_and_plot(report):
    result, out = report
    text = (out / "latest.md").read_text()
    data = json.loads((out / "latest.json").read_text())
    assert (out / "design_map_scaling.png").stat().st_size > 0
    assert "| benchmark | case | railnb | baseline | ratio |" in text
    assert "quick/partial run" in text
    assert MACHINE_KEYS <= set(data["machine"])
    assert data["machine"]["cores"] >= 1 and data["machine"]["cpu"]
    assert set(data["details"]) == set(NAMES)
    assert data["rows"] and all(set(r) == ROW_KEYS for r in data["rows"])
    assert {r["benchmark"].split()[1] for r in data["rows"]} >= {
        "peak_response", "passage", "dashboard", "design_map", "notebooks", "import"}
    assert data["complete"] is False and data["quick"] is True
    assert data == json.loads(json.dumps(result, default=json_default))


def test_dashboard_details(report):
    dashboards = report[0]["details"]["dashboards"]
    assert list(dashboards) == ["static_load.StaticLoadDashboard"]
    d = dashboards["static_load.StaticLoadDashboard"]
    assert d["redraw_hook"] and len(d["controls"]) == 2
    for c in d["controls"].values():
        assert {"median", "p95", "runs"} <= set(c["live_s"]) and c["live_s"]["runs"] == c["moves"]
        assert c["error"] is None and c["naive_s"]["runs"] >= 1 and c["ratio"] > 0


def test_reported_accuracy(report):
    details = report[0]["details"]
    for d in details["peak_response"].values():
        assert d["max_error_railnb_vs_minimize_scalar"] <= 1e-9
        assert d["max_error_grid_vs_railnb"] <= 1e-6
        assert d["max_error_grid_vs_minimize_scalar"] <= 1e-6
    for d in details["passage"].values():
        for f in d["solve_ivp"].values():
            assert f["tol"] is not None and f["max_error"] <= 1e-9


def test_brute_force_and_reference_agree_with_railnb():
    n = np.array([0.05, 0.5, 2.0 / 3.0, 0.999, 1.5, 2.5, 7.3, 42.0])
    peak, mu = defect.peak_response(n)
    grid, grid_mu = baselines.brute_peak(n, chunk_bytes=2**16)
    ref, ref_mu = baselines.reference_peak(n)
    np.testing.assert_allclose(grid, peak, rtol=0, atol=1e-6)
    np.testing.assert_allclose(ref, peak, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ref_mu, mu, rtol=0, atol=1e-6)
    np.testing.assert_allclose(grid_mu, mu, rtol=0, atol=2e-4)


@pytest.mark.parametrize("n, zeta", [(2.5, 0.1), (1.0, 0.01), (0.4, 0.0)])
def test_solve_ivp_agrees_with_passage(n, zeta):
    mu = np.linspace(0.0, 3.0, 301)
    y = baselines.passage_ivp(mu, n, zeta, 1e-10, 1e-10, "DOP853")
    np.testing.assert_allclose(y, defect.passage(mu, n, zeta), rtol=0, atol=1e-8)


def test_naive_rebuild_draws_what_the_dashboard_shows():
    from railnb.dashboards.static_load import StaticLoadDashboard

    live, naive = StaticLoadDashboard(), StaticLoadDashboard()
    dashboards.detach(naive)
    try:
        name = next(iter(live.controls))
        value = dashboards.move_values(live.controls[name], 3)[1]
        live.controls[name].value = value
        naive.controls[name].value = value
        old = naive.fig
        baselines.naive_redraw(naive)
        assert naive.fig is not old

        def lines(fig):
            return [np.asarray(line.get_ydata(), dtype=float) for ax in fig.axes
                    for line in ax.get_lines()]

        a, b = lines(live.fig), lines(naive.fig)
        assert len(a) == len(b) and a
        for x, y in zip(a, b):
            np.testing.assert_allclose(x, y, rtol=1e-12, atol=0)
    finally:
        plt.close(live.fig)
        plt.close(naive.fig)
        plt.close(old)


def test_discovers_every_dashboard():
    found = dashboards.discover_dashboards()
    assert len(found) >= 8
    assert all(issubclass(cls, Dashboard) and not module.startswith("_") for module, cls in found)


def test_move_values_change_every_time():
    from ipywidgets import Dropdown, FloatSlider, IntSlider

    for control in (FloatSlider(value=0.0, min=0.0, max=1.0, step=0.1),
                    IntSlider(value=3, min=0, max=3), Dropdown(options=[1, 2, 3], value=3)):
        values = dashboards.move_values(control, 15)
        assert len(values) == (15 if isinstance(control, Dropdown) else 29)  # sliders: there and back
        if isinstance(control, FloatSlider):
            assert values[14] == control.max and values[-1] == control.min
        previous = control.value
        for v in values:
            assert v != previous
            previous = v


def test_render_writes_the_same_report_again(report):
    """``--render``: latest.md again from latest.json, measuring nothing, the same text."""
    _, out = report
    before = (out / "latest.md").read_text()
    run.render(out, echo=False)
    assert (out / "latest.md").read_text() == before


def _step(seconds, **extra):
    """One browser step as the benchmark's page probe reports it (only what the report reads)."""
    return {"time_s": seconds, "frames": 1, "late_frames": 0, "busy": False, "changed": True,
            "value": 1.0, "moved": True, "kernel_ms": 20.0, "kernel_cpu_ms": 10.0,
            "png_encode_ms": 8.0, "png_cpu_ms": 6.0, "png_bytes": 8000, "after_png_ms": 5.0,
            **extra}


def test_browser_report_scores_every_goal_per_slider():
    """The browser benchmark's verdicts, from samples made up to sit on either side of each goal."""
    from benchmarks import browser

    fast = [_step(t) for t in (0.050, 0.055, 0.060, 0.065, 0.070, 0.075, 0.080, 0.085)]
    slow = [_step(t) for t in (0.050, 0.060, 0.070, 0.080, 0.090, 0.100, 0.110, 0.400)]
    details = {"notebooks": {"01_x.ipynb": {
        "sliders": {"fast [m]": {"keys": fast, "drags": [_step(0.200)]},
                    "slow [m]": {"keys": slow, "drags": [_step(0.300)]}},
        "variants": {}, "baseline_keys": [_step(0.200)] * 4, "baseline_drags": [_step(0.5)],
        "cell_errors": 0}}, "viewport": {"width": 1600, "height": 1000}, "seconds": 1.0,
        "load_average": {"min_1min": 0.5, "max_1min": 0.7}, "quiet_ms": 150,
        "drag_quiet_ms": 500, "drag_quiet_steps": 3, "drag_moves": 25, "drag_hz": 60.0}
    rows = browser.summarize_run(details)
    sliders = details["notebooks"]["01_x.ipynb"]["sliders"]
    assert sliders["fast [m]"]["key_p95_met"] and sliders["fast [m]"]["drag_met"]
    assert sliders["fast [m]"]["ratio"] == pytest.approx(0.2 / 0.0675) and sliders["fast [m]"]["ratio_met"]
    assert not sliders["slow [m]"]["key_p95_met"] and not sliders["slow [m]"]["drag_met"]
    assert sliders["slow [m]"]["ratio_met"]  # its median, 85 ms, is 2.4× faster than 200 ms
    assert rows[0]["met"] is False and "key p95 missed: slow [m]" in rows[0]["note"]
    assert "drag missed: slow [m]" in rows[0]["note"] and "fast [m]" not in rows[0]["note"]
    text = "\n".join(browser.markdown_sections({"browser": details}))
    assert "| 01_x.ipynb | fast [m] | 8/8 | 67.5 ms |" in text
    assert "*ipympl figure, beside it*" in text


def test_browser_report_says_where_the_slow_key_steps_went():
    """slow_steps: the key steps over 100 ms, by notebook group, split into kernel, browser
    after the PNG and the rest; those whose kernel was quick counted apart."""
    from benchmarks import browser

    light = [_step(0.060), _step(0.070), _step(0.150, kernel_ms=30.0, after_png_ms=70.0),
             _step(0.130, kernel_ms=90.0, after_png_ms=20.0)]
    heavy = [_step(0.120, kernel_ms=80.0, after_png_ms=25.0), _step(0.090, moved=False)]
    common = {"variants": {}, "baseline_keys": [_step(0.2)] * 2, "baseline_drags": [_step(0.5)]}
    details = {"notebooks": {
        "02_x.ipynb": {"sliders": {"a [m]": {"keys": light, "drags": [_step(0.2)]}}, **common},
        "07_y.ipynb": {"sliders": {"b [m]": {"keys": heavy, "drags": [_step(0.2)]}}, **common}},
        "viewport": {"width": 1600, "height": 1000}, "seconds": 1.0,
        "load_average": {"min_1min": 0.5, "max_1min": 0.7}, "quiet_ms": 150,
        "drag_quiet_ms": 500, "drag_quiet_steps": 3, "drag_moves": 25, "drag_hz": 60.0}
    browser.summarize_run(details)
    light_group, heavy_group = details["slow_steps"]["01–04"], details["slow_steps"]["05–10"]
    assert (light_group["steps"], light_group["slow"], light_group["slow_quick_kernel"]) == (4, 2, 1)
    assert light_group["slow_parts"] == {"kernel_ms": 60.0, "after_png_ms": 45.0, "rest_ms": 35.0}
    assert (heavy_group["steps"], heavy_group["slow"], heavy_group["slow_quick_kernel"]) == (1, 1, 0)
    text = "\n".join(browser.markdown_sections({"browser": details}))
    assert "notebooks 01–04: 2 of 4 key steps took over 100 ms, 1 of them with the kernel done within 40 ms" in text


def test_allowable_chart_benchmark_runs_and_compares_the_same_curves(capsys):
    """benchmarks/allowable.py (quick): its rows, and the two codes it times give one chart."""
    from benchmarks import allowable

    rows = allowable.main(["--quick"])
    assert [r[:2] for r in rows] == [
        (f"chart, ζ = {z:g}", code) for z in (0.0, 0.1) for code in ("per speed", "shared", "shared, kept")
    ] + [("assess, one point", "new wavelength"), ("assess, one point", "new sagitta")] + [
        ("assess, a 1.5 m dip at 160 km/h (the beam model)", code) for code in ("none kept", "set-ups kept")]
    assert all(r[2] > 0 and r[3] >= r[2] for r in rows)
    assert "| path | code | median [ms]" in capsys.readouterr().out
    case = allowable.presets.build_case()
    # the short dip is one the beam model judges (that its kept set-ups change no bit of a run:
    # tests/test_interaction.py)
    lam, kmh, _ = allowable.SHORT_DIP
    assert lam / (allowable.units.kmh_to_ms(kmh) * case.natural_period) < allowable.assessment.PAPER_MODEL_FROM_N
    curves = allowable.shared(case, 0.0)
    speeds, force_limits = allowable.chart_inputs(case)
    for j, (v, q) in enumerate(zip(speeds, force_limits)):  # the obvious code at the chart's wavelengths
        ok = np.isfinite(curves.sagitta[j])
        one = allowable.assessment.allowable_sagitta(curves.wavelength[j, ok], v, case.Q, case.h_track, case.m_nsm,
                                                 case.m_track, q)
        np.testing.assert_allclose(curves.sagitta[j, ok], one.sagitta, rtol=1e-9)
