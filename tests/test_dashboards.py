"""The dashboards of notebooks 01–05, driven headless: set sliders, read the artists back."""

import re

import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import defect, motion, track, units
from railnb.dashboards import _controls
from railnb.dashboards.equation_of_motion import EquationOfMotionDashboard
from railnb.dashboards.isolated_defect import FIGURE_1_N, IsolatedDefectDashboard
from railnb.dashboards.static_load import StaticLoadDashboard
from railnb.presets import CASE_STUDY as CS

def snapshot(fig):
    return [np.array(line.get_ydata(), dtype=float).copy() for ax in fig.axes for line in ax.get_lines()]


def test_no_slider_is_decorative(dashboard):
    """Every control changes what is shown: a plotted line or the read-out."""
    for name, control in dashboard.controls.items():
        before, text = snapshot(dashboard.fig), dashboard.readout.value
        original = control.value
        if hasattr(control, "options"):
            new = [o for o in control.options if o != original][0]
        else:
            new = control.min + 0.37 * (control.max - control.min)
        dashboard.set(**{name: new})
        after = snapshot(dashboard.fig)
        changed = any(
            a.shape != b.shape or not np.allclose(a, b, equal_nan=True) for a, b in zip(before, after)
        ) or dashboard.readout.value != text
        assert changed, f"{type(dashboard).__name__}: control {name!r} changes nothing"
        dashboard.set(**{name: original})


def test_sliders_bounded_with_units(any_dashboard_to_read):
    for name, control in any_dashboard_to_read.controls.items():
        if hasattr(control, "min"):
            assert control.min < control.max and control.min <= control.value <= control.max
            if name not in ("damping_ratio",):
                assert "[" in control.description, f"{name} has no unit"


def test_every_update_is_timed(dashboard):
    """Each slider move records how long its update and redraw took (``Dashboard.timings``);
    how fast that is, the benchmarks measure (benchmarks/dashboards.py), not a test."""
    name, control = next((k, c) for k, c in dashboard.controls.items() if hasattr(c, "min"))
    for frac in np.linspace(0.1, 0.9, 9):
        dashboard.set(**{name: control.min + frac * (control.max - control.min)})
    assert len(dashboard.timings) == 9
    assert all(0 < t < float("inf") for t in dashboard.timings)


def test_extreme_slider_values_never_show_silent_nan(any_dashboard):
    """Every corner of the slider box (all at min, all at max, and each alone at either end)
    updates without an exception, and NaN is plotted only with a message."""
    dashboard = any_dashboard
    for name, control in dashboard.controls.items():
        if hasattr(control, "min"):
            start = control.value
            dashboard.set(**{name: control.min})
            dashboard.set(**{name: control.max})
            dashboard.set(**{name: start})
    for corner in ("min", "max"):
        for name, control in dashboard.controls.items():
            if hasattr(control, corner):
                dashboard.set(**{name: getattr(control, corner)})
        for data in snapshot(dashboard.fig):
            if np.isnan(data).any():
                assert dashboard.message.value, "NaN plotted without a message"
        assert not re.search(r"\bnan\b", dashboard.readout.value.lower())  # "resonance" is no NaN


def test_static_load_lines_equal_physics():
    d = StaticLoadDashboard()
    d.set(ballast=40.0, Q=150.0, spacing=0.65, cant_deficiency=120.0)
    rho = track.total_stiffness([units.kn_per_mm_to_n_per_m(d.controls[k].value)
                                 for k in ("rail_pad", "sleeper", "ballast", "subgrade")])
    x, y = d.line.get_data()
    expected = units.m_to_mm(track.deflection_line(x, 150e3, CS.E, CS.J, rho, 0.65))
    np.testing.assert_allclose(y, expected, rtol=1e-12)
    xs, r = d.tops.get_data()
    np.testing.assert_allclose(xs, np.arange(-12, 13) * 0.65)
    np.testing.assert_allclose(r, rho * track.deflection_line(xs, 150e3, CS.E, CS.J, rho, 0.65) * 1e-3)
    z = units.m_to_mm(track.static_deflection(150e3, CS.E, CS.J, rho, 0.65))
    assert f"{z:.4g}" in d.readout.value


def test_static_load_defaults_reproduce_case_study():
    d = StaticLoadDashboard()
    s = d.state()
    assert s["h"] == pytest.approx(CS.h_track, rel=1e-9)
    assert s["m_track"] == pytest.approx(CS.m_track, rel=1e-9)
    assert s["z_static"] == pytest.approx(CS.z_static, rel=1e-9)


def test_equation_of_motion_parts_sum_and_match_physics():
    d = EquationOfMotionDashboard()
    d.set(speed=150.0, wavelength=12.0, damping_ratio=0.1, sagitta=2.0)
    args = d.args()
    x, total = d.total.get_data()
    t = x * args[1] / args[0]
    np.testing.assert_allclose(total, units.m_to_mm(motion.forced_response(t, *args)), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(d.steady.get_ydata() + d.transient.get_ydata(), total, atol=1e-12)


def _exact_resonance_wavelength(d):
    """The wavelength nearest V·T_n at which railnb.motion refuses the undamped steady state:
    exact resonance in floating point (searched over the floats next to V·T_n)."""
    V, _, a, _, h, m_nsm, m_track = d.args()
    start = float(V * d.track().natural_period)
    for steps in range(64):
        for direction in (np.inf, -np.inf):
            lam = start
            for _ in range(steps):
                lam = float(np.nextafter(lam, direction))
            try:
                motion.steady_state(0.0, V, lam, a, 0.0, h, m_nsm, m_track)
            except ValueError:
                return lam
    raise AssertionError(f"no wavelength within 64 floats of V·T_n = {start!r} m is exact resonance")


def test_equation_of_motion_exact_resonance_shows_message():
    """Undamped at exact resonance (T₁ = T_n to the last bit), the steady state and the transient
    are unbounded: the dashboard says so, and still plots their sum, which is finite."""
    d = EquationOfMotionDashboard()
    d.set(damping_ratio=0.0, speed=200.0)
    lam = _exact_resonance_wavelength(d)
    d.set(wavelength=lam)
    assert d.args()[1] == lam  # the slider kept the wavelength to the last bit
    assert "resonance" in d.message.value
    assert np.all(np.isfinite(d.total.get_ydata()))


def test_isolated_defect_live_curve_is_eq10():
    d = IsolatedDefectDashboard()
    d.set(speed=200.0, wavelength=7.0, ballast=60.0, m_nsm=1.5)
    ts = _controls.track_state(d.values())
    n = 7.0 / units.kmh_to_ms(200.0) / ts.natural_period
    x, y = d.live.get_data()
    np.testing.assert_allclose(y, defect.response(x, n), rtol=1e-12, atol=1e-15)
    assert len(d.ax.get_lines()) >= len(FIGURE_1_N) + 1


def test_isolated_defect_defaults_give_the_papers_n_25():
    d = IsolatedDefectDashboard()
    assert d.state()["n"] == pytest.approx(2.5, abs=0.001)


# HighSpeedDashboard and ConclusionsDashboard: tests/test_dashboard_high_speed.py, _conclusions.py.


def test_export_round_trip(dashboard_to_read, tmp_path):
    from railnb import export

    table = dashboard_to_read.export_table()
    assert table
    (path,) = export.export_dashboard(dashboard_to_read, tmp_path, ("csv",))
    back = export.read_csv(path)
    assert list(back) == list(table)
    for name, (unit, values) in table.items():
        assert back[name][0] == unit
        np.testing.assert_array_equal(back[name][1], np.asarray(values, dtype=float))


def test_blit_shows_exactly_what_a_full_draw_shows(any_dashboard):
    """Slider moves are blitted, or redraw only the axes whose limits changed (all of the
    figure when they all did); either way the pixels must equal a full redraw with every
    legend drawn afresh."""
    _moves_show_full_draws(any_dashboard)


def test_an_animated_image_in_a_full_draw():
    """Whether a full draw paints an animated image is what the dashboards assume of the
    running Matplotlib (before 3.11 it did)."""
    from railnb.dashboards._blit import _drawn_although_animated

    fig, ax = plt.subplots(figsize=(4.0, 3.0))
    image = ax.imshow(np.zeros((4, 4)), cmap="gray", vmin=0.0, vmax=1.0, aspect="auto")
    image.set_animated(True)
    fig.canvas.draw()
    pixels = np.asarray(fig.canvas.buffer_rgba())
    x0, y0, x1, y1 = ax.get_window_extent().extents
    middle = pixels[pixels.shape[0] - int((y0 + y1) / 2), int((x0 + x1) / 2), :3]
    drawn = bool((middle < 10).all())  # black: the image; white: the axes behind it
    assert drawn or (middle > 245).all()
    assert _drawn_although_animated(image) == drawn
    assert not _drawn_although_animated(ax.plot([0, 1])[0])
    plt.close(fig)


def _moves_show_full_draws(dashboard):
    """Move every control (three steps, both ends, back) and check each frame against a full
    draw with no legend reused; returns how many were blitted and drawn whole."""
    canvas = dashboard.fig.canvas
    canvas.draw()
    expected = {"blit": 0, "full": 0}
    for name, control in dashboard.controls.items():
        start = control.value
        if hasattr(control, "min"):
            values = (*(start + step * control.step for step in (1, 2, 3)), control.max, control.min, start)
            values = [min(control.max, v) for v in values]
        else:  # a choice: two others, then back
            options = list(control.options)
            values = [o for o in options if o != start][:2] + [start]
        for value in values:
            before = dashboard._limits()
            moved = value != control.value  # a control set to its own value sends no event: no redraw
            dashboard.set(**{name: value})
            expected["full" if dashboard._limits() != before else "blit"] += moved
            shown = np.asarray(canvas.buffer_rgba()).copy()
            dashboard.blit.legend_cache.clear()
            canvas.draw()
            np.testing.assert_array_equal(shown, np.asarray(canvas.buffer_rgba()),
                                          err_msg=f"{type(dashboard).__name__}.{name} = {value}")
    assert expected["blit"] > 0, "no slider move was blitted"
    assert dashboard.redraws == expected
    return expected


def test_without_the_legends_pixels_the_picture_is_the_same(monkeypatch):
    """The browser benchmark's variant ``plain-legends`` draws the legends again over every
    blit instead of pasting their pixels: it must show what the shipped engine shows, and
    keep no pixels."""
    from railnb.dashboards.conclusions import ConclusionsDashboard

    shipped = ConclusionsDashboard()
    monkeypatch.setenv("RAILNB_PLAIN_LEGENDS", "1")
    plain = ConclusionsDashboard()
    assert shipped.blit.legends_as_pixels and not plain.blit.legends_as_pixels and plain.blit.legends
    done, shipped_done = _moves_show_full_draws(plain), _moves_show_full_draws(shipped)
    assert plain.blit.legend_pixels == [] and shipped.blit.legend_pixels and done == shipped_done
    # The same moves (the limits' hysteresis remembers them), then both drawn whole: one picture,
    # but for the legends' rim: pasted legend pixels keep the 1-2 px around a frame as the
    # background had them, where a legend drawn on top lets the curves show through.
    a, b = np.asarray(shipped.fig.canvas.buffer_rgba()), np.asarray(plain.fig.canvas.buffer_rgba())
    rows, cols = np.nonzero((a != b).any(axis=2))
    rim = np.zeros(a.shape[:2], bool)
    renderer = plain.fig.canvas.get_renderer()
    for legend in plain.blit.legends:
        box = legend.get_window_extent(renderer).padded(4.0)
        rim[max(0, a.shape[0] - int(box.y1)):a.shape[0] - int(box.y0), max(0, int(box.x0)):int(box.x1)] = True
    assert rim[rows, cols].all(), f"{(~rim[rows, cols]).sum()} pixels differ away from the legends"


def test_legend_frames_are_whole(any_dashboard_to_read):
    """The legends are kept as pixels over the blitted artists: their frame must survive
    whole, the edge stroked half outside the legend's box included (it once lost its
    right edge)."""
    dashboard = any_dashboard_to_read
    canvas = dashboard.fig.canvas
    canvas.draw()
    pixels = np.asarray(canvas.buffer_rgba())
    height = pixels.shape[0]
    renderer = canvas.get_renderer()
    for legend in dashboard.blit.legends:
        box = legend.get_window_extent(renderer)
        row = height - int(round(0.5 * (box.y0 + box.y1)))  # the middle of the legend
        for x in (box.x0, box.x1):  # the left and right edges: frame grey, not background
            near = pixels[row, int(np.floor(x)) - 1:int(np.ceil(x)) + 1, :3].astype(int)
            assert (near.sum(axis=1) < 3 * 235).any(), (type(dashboard).__name__, x, near.tolist())


def test_random_track_long_stiff_light_corner_regression():
    """wavelength 60 m, the stiffest layers, m_NSM 0.3 t and no track mass: the 20 km/h end of
    the speed sweep has n > 1000, which peak_response used to refuse, crashing the dashboard."""
    from railnb.dashboards.random_track import RandomTrackDashboard

    d = RandomTrackDashboard()
    d.set(wavelength=60.0, rail_pad=2000.0, sleeper=10000.0, ballast=500.0, subgrade=500.0, m_nsm=0.3, m0=0.0)
    assert 60.0 / (20 / 3.6) / d.state()["track"].natural_period > 1000
    assert np.all(np.isfinite(d.sweep_defect.get_ydata()))
    plt.close(d.fig)


def test_errata_table_links_every_notebook_that_exists():
    from pathlib import Path

    from railnb import errata
    from railnb.teaching import errata_html, table_1_html

    text = errata_html()
    root = Path(__file__).resolve().parents[1] / "notebooks"
    for e in errata.errata():
        assert f'href="{e.notebook}.ipynb"' in text
        assert (root / f"{e.notebook}.ipynb").is_file(), e.notebook
    assert table_1_html().count("<tr>") == 9  # header + Table 1's eight columns


def _shown(dashboard):
    """What a dashboard shows, apart from its axis limits (which depend on the way there):
    the read-out, the warning, and the data of every line, image and filled area."""
    data = []
    for ax in dashboard.fig.axes:
        data += [np.asarray(line.get_xydata(), dtype=float) for line in ax.get_lines()]
        data += [np.asarray(image.get_array()) for image in ax.get_images()]
        data += [path.vertices for coll in ax.collections for path in coll.get_paths()]
    return dashboard.readout.value, dashboard.message.value, data


def test_a_dashboard_moved_about_shows_what_a_new_one_shows(make_dashboard):
    """The results a dashboard keeps between moves (its memos, by what they depend on) never
    show a stale value: after every slider has moved, and some back, it shows what a new
    dashboard set to the same values shows."""
    moved = make_dashboard()
    sliders = [(name, c) for name, c in moved.controls.items() if getattr(c, "step", None)]
    for name, control in sliders:
        control.value = min(control.value + 3 * control.step, control.max)
    for name, control in sliders[::2]:
        control.value = max(control.value - control.step, control.min)
    fresh = make_dashboard()
    fresh.set(**moved.values())
    text, warning, data = _shown(moved)
    text_new, warning_new, data_new = _shown(fresh)
    assert text == text_new and warning == warning_new
    assert len(data) == len(data_new)
    for a, b in zip(data, data_new):
        np.testing.assert_array_equal(a, b)


def test_a_memo_computes_once_per_key_and_forgets_when_full():
    from railnb.dashboards._base import Memo

    calls = []
    memo = Memo(size=2)
    compute = lambda k: memo(k, lambda: calls.append(k) or k * 10)  # noqa: E731
    assert [compute(1), compute(1), compute(2), compute(1)] == [10, 10, 20, 10]
    assert calls == [1, 2]
    compute(3)  # full: forgets 1 and 2
    compute(1)
    assert calls == [1, 2, 3, 1]


def test_readout_numbers_keep_their_digits():
    """A read-out keeps its significant digits as a slider moves (trailing zeros stay), shows
    whole numbers from 10^digits up without an exponent, never "-0" or a trailing point."""
    from railnb.dashboards._controls import fmt

    assert fmt(0.069, "mm") == "0.06900\u2009mm" and fmt(0.0693, "mm") == "0.06930\u2009mm"
    assert [fmt(v) for v in (64.2, 1123.0, 9999.5, 12345.6, 1e7)] == ["64.20", "1123", "10000", "12346", "10000000"]
    assert [fmt(v) for v in (-0.0, 1e-7, float("nan"), float("inf"))] == ["0.000", "1.000e-07", "—", "—"]
    assert fmt(2.500426, "", 5) == "2.5004" and not fmt(100.0).endswith(".")
