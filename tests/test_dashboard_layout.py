"""The dashboards' layout, headless: every widget shown, the figure fitted to its room, the blits
still exact after a resize, the figure never left stale, one lock for drawing.

How the layout looks in a browser is measured in ``tests/browser/`` (JupyterLab and Voilà at
1366 × 768 and 1920 × 1080); here the parts the kernel owns.
"""

import threading
import time

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb.dashboards import _controls
from railnb.dashboards._base import Dashboard, choice, slider
from railnb.dashboards._frontend import STYLE, Download, FigureFit
from railnb.dashboards.equation_of_motion import EquationOfMotionDashboard
from railnb.dashboards.isolated_defect import IsolatedDefectDashboard
from railnb.dashboards.passage import PassageDashboard

# -- every widget that a dashboard makes is shown ---------------------------------------------


def _reachable(root):
    """Every widget reachable from ``root`` through its synced traits (children, layout, style,
    …): what the browser renders when ``root`` is displayed."""
    seen, todo = {}, [root]
    while todo:
        item = todo.pop()
        if isinstance(item, widgets.Widget):
            if item.model_id in seen:
                continue
            seen[item.model_id] = item
            todo.extend(getattr(item, key) for key in item.keys)
        elif isinstance(item, (list, tuple)):
            todo.extend(item)
        elif isinstance(item, dict):
            todo.extend(item.values())
    return seen


def test_every_widget_a_dashboard_makes_is_in_its_displayed_tree(make_dashboard):
    made = []
    widgets.Widget.on_widget_constructed(made.append)
    try:
        d = make_dashboard()
        root = d.widget
    finally:
        widgets.Widget.on_widget_constructed(None)
    shown = _reachable(root)
    hidden = [w for w in made if w.model_id not in shown]
    assert not hidden, f"{type(d).__name__}: made but never shown: " + ", ".join(
        f"{type(w).__name__}({getattr(w, 'description', '')!r})" for w in hidden)
    assert all(c.model_id in shown for c in d.controls.values())  # the walk finds them


def test_the_walk_finds_a_widget_that_is_not_shown():
    """The check above can fail: a slider made beside a dashboard is not in its tree."""
    made = []
    widgets.Widget.on_widget_constructed(made.append)
    try:
        d = EquationOfMotionDashboard()
        stray = slider("stray [m]", 1.0, 0.0, 2.0, 0.1)
        root = d.widget
    finally:
        widgets.Widget.on_widget_constructed(None)
    shown = _reachable(root)
    hidden = {w.model_id for w in made if w.model_id not in shown}
    assert hidden == {stray.model_id, stray.style.model_id, stray.layout.model_id}
    plt.close(d.fig)


# -- the layout is the browser's: classes, no pixel widths on the controls ----------------------


def test_widget_tree_carries_the_layout_classes(any_dashboard_to_read):
    d = any_dashboard_to_read
    shown = _reachable(d.widget)
    classes = {c for w in shown.values() if isinstance(w, widgets.DOMWidget) for c in w._dom_classes}
    assert {"railnb-dashboard", "railnb-body", "railnb-panel", "railnb-controls", "railnb-readout",
            "railnb-figure", "railnb-message"} <= classes
    fits = [w for w in shown.values() if isinstance(w, FigureFit)]
    assert len(fits) == 1 and fits[0] is d.figure_fit
    assert fits[0].preferred == round(d.fig.get_figwidth() * d.fig.dpi)


def test_no_control_has_a_fixed_pixel_width(any_dashboard_to_read):
    """Widths come from the style sheet (the longest label, the room there is), not from
    pixel widths tuned to today's labels."""
    for name, control in any_dashboard_to_read.controls.items():
        assert control.layout.width in (None, ""), (name, control.layout.width)
        width = getattr(control.style, "description_width", "")
        assert not str(width).endswith("px"), (name, width)


def test_the_style_sheet_keeps_labels_and_readouts_whole():
    assert "text-overflow: clip" in STYLE  # a label is never cut with an ellipsis
    assert "var(--railnb-label" in STYLE  # labels as wide as the widest, measured
    assert "white-space: nowrap" in STYLE  # read-out cells never wrap
    assert "auto-fill" in STYLE and "flex-flow: row wrap" in STYLE  # columns and rows by room


def test_readout_cells_do_not_wrap(any_dashboard_to_read):
    text = any_dashboard_to_read.readout.value
    assert text.count("<td") == 2 * text.count("<tr>") > 0
    assert text.count("white-space:nowrap") == text.count("<td")


def test_choice_is_a_dropdown_with_the_dashboards_label_style():
    c = choice("force shown", {"contact force P": "P", "force into the track h·z": "hz"}, "hz")
    assert isinstance(c, widgets.Dropdown) and c.value == "hz"
    assert [label for label, _ in c.options] == ["contact force P", "force into the track h·z"]
    assert c.style.description_width == "initial"


# -- the figure follows its room ------------------------------------------------------------------


def _pixels(canvas):
    return np.asarray(canvas.buffer_rgba()).copy()


def _full_draw(any_dashboard):
    """The reference: a full draw with every legend drawn afresh."""
    any_dashboard.blit.legend_cache.clear()
    any_dashboard.fig.canvas.draw()
    return _pixels(any_dashboard.fig.canvas)


def test_fit_figure_keeps_proportions_within_bounds():
    d = PassageDashboard()
    w0, h0 = d.fig.get_size_inches() * d.fig.dpi  # as designed, in px at 100 dpi
    assert w0 == pytest.approx(1100.0)  # the numbers below are for a figure 1100 px wide
    d.widget
    slack = Dashboard.SLACK
    r = h0 / w0
    assert d.fit_figure(824) == pytest.approx((800.0, 800.0 * r))  # the room less the slack
    assert d.fig.get_size_inches() == pytest.approx((8.0, 8.0 * r), abs=1e-4)
    assert d.fit_figure(5000) == pytest.approx((w0, h0))  # never wider than designed
    assert d.fit_figure(1100) == pytest.approx((w0, h0))  # designed width, if it fits
    assert d.fit_figure(10) == pytest.approx((550.0, 550.0 * r))  # never narrower than MIN_SCALE
    d.figure_fit.width = 990 + slack  # what the browser reports
    assert d.fig.get_size_inches() == pytest.approx((9.9, 9.9 * r), abs=1e-4)
    assert d.figure_fit.fitted == 990 + slack  # and what the browser is told back
    plt.close(d.fig)


def test_small_changes_of_the_room_keep_the_figure():
    """A read-out whose numbers change width moves the figure's room by a few pixels: the
    figure stays as it is (a resize is a full draw) while it fits and the room is within
    twice the slack; beyond that, and whenever it no longer fits, it is fitted again."""
    d = PassageDashboard()
    slack = Dashboard.SLACK
    d.fit_figure(900)
    assert d._css_size()[0] == pytest.approx(900 - slack)
    for room in (900 - slack, 899, 905, 876 + 2 * slack):
        assert d.fit_figure(room)[0] == pytest.approx(900 - slack), room
    assert d.fit_figure(876 + 2 * slack + 2)[0] == pytest.approx(876 + slack + 2)  # room to gain
    assert d.fit_figure(870)[0] == pytest.approx(870 - slack)  # no longer fits: fitted again
    plt.close(d.fig)


@pytest.mark.parametrize("scale", [Dashboard.BESIDE_SCALE, 0.9])
def test_a_fitted_figure_keeps_every_text_inside(any_dashboard, scale):
    """Laid out again at the new size, no tick label, axis label, title or legend of the figure
    reaches past its edge (scales down to the narrowest the figure takes beside the controls)."""
    design = any_dashboard.fig.get_figwidth() * any_dashboard.fig.dpi
    any_dashboard.fit_figure(scale * design)
    canvas = any_dashboard.fig.canvas
    canvas.draw()
    renderer = canvas.get_renderer()
    box = any_dashboard.fig.bbox
    for artist in [*any_dashboard.fig.axes, *any_dashboard.fig.legends]:
        extent = artist.get_tightbbox(renderer)  # all it draws: ticks, labels, titles, legend
        assert (extent.x0 >= box.x0 - 0.5 and extent.x1 <= box.x1 + 0.5
                and extent.y0 >= box.y0 - 0.5 and extent.y1 <= box.y1 + 0.5), (
            f"{type(any_dashboard).__name__} at {scale:.0%}: {artist} draws at {extent.bounds}, "
            f"outside the figure {box.bounds}")


def test_blits_stay_exact_after_a_resize(any_dashboard):
    """After the figure is resized (a new canvas size, a new layout), slider moves are still
    blitted or redraw their axes over a background of the new size, pixel for pixel what a
    full draw shows."""
    canvas = any_dashboard.fig.canvas
    canvas.draw()
    for width in (0.8, 0.65, 1.0):
        any_dashboard.fit_figure(width * any_dashboard._design_px[0])
        name, control = next((k, c) for k, c in any_dashboard.controls.items() if hasattr(c, "step"))
        before = dict(any_dashboard.redraws)
        for value in (control.value + control.step, control.value + 3 * control.step, control.min):
            any_dashboard.set(**{name: min(value, control.max)})
            shown = _pixels(canvas)
            assert shown.shape[:2] == (round(any_dashboard.fig.bbox.height), round(any_dashboard.fig.bbox.width))
            np.testing.assert_array_equal(shown, _full_draw(any_dashboard),
                                          err_msg=f"{type(any_dashboard).__name__} at {width:.0%}, {name}={value}")
        assert any_dashboard.redraws["blit"] > before["blit"]  # blitted over a background of the new size


def test_a_resize_saves_a_background_of_the_new_size():
    d = IsolatedDefectDashboard()
    canvas = d.fig.canvas
    canvas.draw()
    d.fit_figure(500)
    assert d.blit.background[1] == tuple(d.fig.bbox.bounds)  # Agg draws at once: saved already
    d.set(speed=d.controls["speed"].value + 1)
    assert d.redraws["blit"] == 1
    plt.close(d.fig)


# -- drawn once, never again on its own, and never from two threads at once ----------------------


def test_a_shown_figure_is_not_stale(any_dashboard):
    """In interactive mode pyplot draws every stale figure again after each message from the
    browser; the any_dashboard leaves none stale after a full draw, a blit or an axes redraw."""
    canvas = any_dashboard.fig.canvas
    assert any_dashboard.fig.stale_callback is None
    canvas.draw()
    assert not any_dashboard.fig.stale
    for name, control in any_dashboard.controls.items():
        if hasattr(control, "max"):
            for value in (control.max, control.min):
                any_dashboard.set(**{name: value})
                if any_dashboard.redraws["full"] == 0:  # blitted or the axes redrawn: shown at once
                    assert not any_dashboard.fig.stale, (name, value, any_dashboard.redraws)
                else:
                    canvas.draw()  # what the full draw that was asked for does
                    assert not any_dashboard.fig.stale
                any_dashboard.redraws["full"] = 0
            break


def test_the_canvas_draws_under_the_dashboards_lock():
    d = EquationOfMotionDashboard()
    done = threading.Event()
    with d.lock:  # an update in progress on one thread
        thread = threading.Thread(target=lambda: (d.fig.canvas.draw(), done.set()))
        thread.start()
        time.sleep(0.3)
        assert not done.is_set(), "the canvas drew while the dashboard was being updated"
    thread.join(10)
    assert done.is_set()
    plt.close(d.fig)


# -- the front-end widgets ------------------------------------------------------------------------


def test_download_sends_the_bytes_to_the_browser(monkeypatch):
    sent = []
    download = Download()
    monkeypatch.setattr(download, "send", lambda content, buffers=None: sent.append((content, buffers)))
    download.send_file("a.csv", b"x,y\n", "text/csv")
    assert sent == [({"type": "download", "name": "a.csv", "mime": "text/csv"}, [b"x,y\n"])]


def test_m0_slider_is_the_one_of_mass_sliders():
    a, b = _controls.m0_slider(), _controls.mass_sliders()["m0"]
    assert (a.description, a.value, a.min, a.max, a.step) == (b.description, b.value, b.min, b.max, b.step)
