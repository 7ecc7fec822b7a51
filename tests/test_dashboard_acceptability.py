"""The acceptability dashboard, headless: the chart's lines and the verdict table are the physics."""

import asyncio
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import assessment, design, export, limits, loads, presets, units
from railnb.dashboards.acceptability import (
    CHART_SPEEDS_KMH,
    CHART_WAVELENGTH,
    JOINT_CHOICES,
    SPEED_RANGE_KMH,
    AcceptabilityDashboard,
)

KMH = 1 / 3.6


DASHBOARD = AcceptabilityDashboard  # conftest's `dash`: built once for the module


SETTINGS = [
    {},
    {"speed": 120.0, "wavelength": 4.0, "sagitta": 3.0, "vehicle": "22.5 t freight wagon", "ballast": "fouled",
     "cant_deficiency": 100.0, "track_class": "class 4"},
    {"speed": 80.0, "wavelength": 1.5, "sagitta": 12.0, "vehicle": "tram", "pad": "soft", "subgrade": "poor",
     "damping_ratio": 0.1, "insulated_joint": JOINT_CHOICES[1], "track_class": "none"},
]


def the_case(v):
    return presets.build_case(**{k: v[k] for k in ("rail", "sleeper", "pad", "ballast", "subgrade", "vehicle")})


def restore(dash):
    dash.set(speed=300.0, wavelength=10.0, sagitta=10.0, cant_deficiency=0.0, damping_ratio=0.0,
             vehicle="high-speed trainset", rail="60E1", sleeper="concrete mono-block", pad="medium",
             ballast="good", subgrade="good", track_class="class 9", insulated_joint=JOINT_CHOICES[0])


@pytest.mark.parametrize("values", SETTINGS)
def test_chart_lines_are_the_allowable_sagitta_and_the_geometry_limits(dash, values):
    dash.set(**values)
    v = dash.values()
    case = the_case(v)
    curve = None if not v["cant_deficiency"] else {**design.ILLUSTRATIVE_CURVE,
                                                   "cant_deficiency": v["cant_deficiency"] * 1e-3}
    semi = 0.0 if curve is None else float(loads.semi_static_load(case.Q, **curve))
    speeds = [*CHART_SPEEDS_KMH, v["speed"]]
    for line, kmh in zip([*dash.speed_lines, dash.line_speed], speeds):
        lam, alpha_mm = (np.asarray(a) for a in line.get_data())
        assert lam.size > 50 and lam.min() < CHART_WAVELENGTH[0] * 1.05 and lam.max() > CHART_WAVELENGTH[1] / 1.05
        V = kmh * KMH
        exact = assessment.allowable_sagitta(lam, V, case.Q, case.h_track, case.m_nsm, case.m_track,
                                             limits.wheel_force_limit(V, case.Q), semi, v["damping_ratio"],
                                             reading="unfiltered")
        np.testing.assert_allclose(alpha_mm, exact.sagitta * 1e3, rtol=1e-9)
    lam, lift_mm = (np.asarray(a) for a in dash.lift_line.get_data())
    # the inner wheel's: Q − Q_I to lose
    exact = design.contact_loss_sagitta(v["speed"] * KMH, lam, case.Q, case.h_track, case.m_nsm, case.m_track,
                                        v["damping_ratio"], -semi)
    np.testing.assert_allclose(lift_mm, exact * 1e3, rtol=1e-9)
    grid = dash.geometry_wavelength
    en = limits.en13848_allowable_sagitta(grid, v["speed"] * KMH).value
    np.testing.assert_allclose(dash.en_line.get_ydata(), en * 1e3, rtol=1e-12)
    fra = dash.fra_line.get_ydata()
    if v["track_class"] != "none":
        assert dash.track_class() == int(v["track_class"][-1])
        expected = limits.fra_allowable_sagitta(grid, dash.track_class(), rails=dash.rails(), curved=curve is not None,
                                                cant_deficiency=0.0 if curve is None else curve["cant_deficiency"])
        np.testing.assert_allclose(fra, expected.value * 1e3, rtol=1e-12)
    else:
        assert len(fra) == 0
    bane = dash.bane_line.get_ydata()
    if v["insulated_joint"] == JOINT_CHOICES[1]:
        np.testing.assert_allclose(bane, limits.bane_nor_allowable_sagitta(grid, v["speed"] * KMH).value * 1e3,
                                   rtol=1e-12)
    else:
        assert len(bane) == 0
    assert list(dash.marker.get_data()[0]) == [v["wavelength"]] and list(dash.marker.get_data()[1]) == [v["sagitta"]]
    restore(dash)


@pytest.mark.parametrize("values", SETTINGS)
def test_verdict_table_is_assess_and_follows_the_sliders(dash, values):
    dash.set(**values)
    v = dash.values()
    case = the_case(v)
    curve = None if not v["cant_deficiency"] else {**design.ILLUSTRATIVE_CURVE,
                                                   "cant_deficiency": v["cant_deficiency"] * 1e-3}
    a = assessment.assess(v["wavelength"], v["sagitta"] * 1e-3, v["speed"] * KMH, case,
                      track_class=None if v["track_class"] == "none" else int(v["track_class"].split()[1]),
                      insulated_joint=v["insulated_joint"] == JOINT_CHOICES[1], curve=curve,
                      damping_ratio=v["damping_ratio"])
    assert [c.value for c in dash.assessment.criteria] == pytest.approx([c.value for c in a.criteria], rel=1e-12)
    html = dash.verdicts.value
    for c in a.criteria:
        assert c.name in html
    assert html.count(">pass<") + html.count(">fail<") == len(a.criteria)
    assert html.count("check against the standard") >= sum(c.status == "secondary" for c in a.criteria)
    colour = dash.marker.get_markeredgecolor()
    assert colour == ("C2" if a.acceptable else "C3")
    restore(dash)


def test_a_slider_move_turns_a_verdict(dash):
    dash.set(wavelength=10.0, speed=300.0)
    allowed = dash.assessment.allowable.sagitta * 1e3
    dash.set(sagitta=round(0.9 * allowed, 1))
    assert "acceptable: every criterion passes" in dash.verdicts.value or not dash.assessment.acceptable
    passes = dash.assessment.criterion(assessment.ALLOWABLE).passes
    dash.set(sagitta=round(1.1 * allowed, 1))
    assert passes and not dash.assessment.criterion(assessment.ALLOWABLE).passes
    assert "not acceptable: fails" in dash.verdicts.value
    restore(dash)


def test_lift_off_is_said_above_the_chart(dash):
    dash.set(vehicle="tram", speed=80.0, wavelength=1.0)
    lift = dash.assessment.allowable.lift_off * 1e3
    dash.set(sagitta=round(lift + 1.0, 1))
    assert "lifts off" in dash.message.value and f"{lift:.3g} mm" in dash.message.value
    dash.set(sagitta=round(lift - 1.0, 1))
    assert dash.message.value == ""
    restore(dash)


def test_every_control_changes_the_chart_or_the_verdict(dash):
    def state():
        lines = [np.asarray(line.get_ydata(), dtype=float).copy() for line in dash.ax.get_lines()]
        return lines, dash.verdicts.value, dash.readout.value

    for name, control in dash.controls.items():
        if control.disabled:  # does nothing here, and says why
            assert control.tooltip, name
            continue
        before = state()
        original = control.value
        if hasattr(control, "options"):
            new = [o for o in control.options if o != original][0]
        else:
            new = control.min + 0.37 * (control.max - control.min)
        dash.set(**{name: new})
        after = state()
        lines_changed = any(a.shape != b.shape or not np.allclose(a, b) for a, b in zip(before[0], after[0]))
        assert lines_changed or before[1:] != after[1:], f"control {name!r} changes nothing"
        dash.set(**{name: original})


def test_a_defect_move_reads_the_chart_it_has(dash):
    lines = [line.get_ydata() for line in dash.speed_lines]
    before = assessment._grid_increments.cache_info()
    dash.set(wavelength=20.0, sagitta=5.0)
    assert [line.get_ydata() for line in dash.speed_lines] == lines  # the very same arrays
    dash.set(speed=250.0)  # another line speed: the same spectrum, read again
    after = assessment._grid_increments.cache_info()
    assert after.misses == before.misses
    restore(dash)


def test_a_click_on_the_chart_sets_the_defect(dash):
    renderer = dash.fig.canvas.get_renderer()
    assert renderer is not None
    event = SimpleNamespace(inaxes=dash.ax, xdata=23.456, ydata=4.321, button=1, canvas=dash.fig.canvas)
    dash.on_click(event)
    assert dash.values()["wavelength"] == pytest.approx(23.45) and dash.values()["sagitta"] == pytest.approx(4.3)
    assert dash.marker.get_xdata()[0] == pytest.approx(23.45)
    # beyond the sliders' ranges: clipped to them; other buttons, other axes, zoom mode: nothing
    dash.on_click(SimpleNamespace(inaxes=dash.ax, xdata=500.0, ydata=1e4, button=1, canvas=dash.fig.canvas))
    assert dash.values()["wavelength"] == CHART_WAVELENGTH[1] and dash.values()["sagitta"] == 50.0
    for event in (SimpleNamespace(inaxes=dash.ax, xdata=3.0, ydata=2.0, button=3, canvas=dash.fig.canvas),
                  SimpleNamespace(inaxes=None, xdata=3.0, ydata=2.0, button=1, canvas=dash.fig.canvas),
                  SimpleNamespace(inaxes=dash.ax, xdata=3.0, ydata=2.0, button=1,
                                  canvas=SimpleNamespace(toolbar=SimpleNamespace(mode="zoom rect")))):
        dash.on_click(event)
        assert dash.values()["wavelength"] == CHART_WAVELENGTH[1]
    restore(dash)


def test_calculation_note_from_the_function_and_the_button(dash, tmp_path):
    path = tmp_path / "notes" / "note.html"
    page = dash.calculation_note(path)
    assert path.read_text(encoding="utf-8") == page
    assert "railnb 0.1.0" in page and "data:image/png;base64," in page
    for c in dash.assessment.criteria:
        assert c.name in page
    sent = []
    dash.note_link.send = lambda content, buffers=None: sent.append((content, buffers))
    dash.note_button.click()
    [(content, [data])] = sent
    assert content == {"type": "download", "name": "calculation_note.html", "mime": "text/html"}
    downloaded = bytes(data).decode("utf-8")
    assert "Equations used" in downloaded and "unsourced: railnb" in downloaded


def test_widget_holds_the_controls_the_figure_the_verdicts_and_the_note(dash):
    widget = dash.widget

    def walk(w):
        yield w
        for child in getattr(w, "children", ()):
            yield from walk(child)

    found = list(walk(widget))
    assert dash.verdicts in found and dash.note_button in found and dash.note_link in found
    assert all(c in found for c in dash.controls.values())


def test_export_table_round_trips_and_names_its_units(dash, tmp_path):
    table = dash.export_table()
    (path,) = export.export_dashboard(dash, tmp_path, ("csv",))
    assert path.name == "acceptability.csv"
    back = export.read_csv(path)
    assert list(back) == list(table)
    for name, (unit, values) in table.items():
        assert unit == "m" and back[name][0] == "m"
        np.testing.assert_array_equal(back[name][1], np.asarray(values, dtype=float))
    np.testing.assert_allclose(table["allowable_sagitta_line_speed"][1], dash.line_speed.get_ydata() * 1e-3,
                               rtol=1e-12)
    assert "en13848_d1_allowable_sagitta" in table and "fra_allowable_sagitta" in table


def test_secondary_limits_carry_their_label_in_the_legend(dash):
    (legend,) = dash.fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    unsourced = limits.status_label("unsourced")
    assert any("EN 13848-5" in t and unsourced in t and "strictest reading" in t for t in labels)
    assert any(t.startswith("allowable at the line speed") and unsourced in t and "outer wheel" in t
               for t in labels)
    assert any(t.startswith("inner wheel lifts off") for t in labels)
    assert any("the paper's model does not hold" in t for t in labels)
    # the thin lines rest on EN 14363 as well: the first of them says so, for all
    thin = [t for t in labels if t.startswith("allowable, V =")]
    assert len(thin) == len(CHART_SPEEDS_KMH) and thin[0].endswith("(EN 14363, unsourced)")
    assert any("FRA" in t and "(verified)" in t for t in labels)


def test_sliders_are_bounded_with_units_and_start_on_the_case():
    d = AcceptabilityDashboard(vehicle="tram", speed_kmh=500.0, track_class=None)
    try:
        for name, control in d.controls.items():
            if hasattr(control, "min"):
                assert control.min <= control.value <= control.max and "[" in control.description, name
        assert d.values()["speed"] == SPEED_RANGE_KMH[1]  # clipped into the slider's range
        assert d.values()["vehicle"] == "tram" and d.case().Q == presets.VEHICLES["tram"].Q.value
        assert units.kmh_to_ms(d.values()["speed"]) == pytest.approx(300 * KMH)
        assert d.track_class() is None and d.values()["track_class"] == "none" and not d.insulated_joint()
    finally:
        plt.close(d.fig)


# -- issue 23: the model that holds, computed when the sliders rest; the controls that matter ------


def test_where_the_paper_model_does_not_hold_the_verdict_is_provisional_until_the_beam_model_s(dash):
    # the case: the trainset at 300 km/h over a 1 m dip of 0.9 mm (n = 0.57)
    dash.set(speed=300.0, wavelength=1.0, sagitta=0.9, track_class="none")
    assert dash.provisional and dash.assessment.model == "paper" and dash.assessment.acceptable
    assert "provisional" in dash.verdicts.value and dash.verdict_state == "stale"
    assert "computing" in dash.readout_rows()["model of the forces"]
    # the shaded region: where n < 2 at the line speed
    border = assessment.PAPER_MODEL_FROM_N * 300 * KMH * dash.case().natural_period
    assert dash.beam_region.get_width() == pytest.approx(border - CHART_WAVELENGTH[0], rel=1e-12)
    result = dash.compute_verdict()
    assert dash.verdict_is_current() and dash.verdict_state == "current" and not dash.provisional
    assert dash.assessment is result.assessment and dash.assessment.model == "beam"
    assert not dash.assessment.acceptable and "not acceptable" in dash.verdicts.value
    full = dash.assess()  # model="auto", in this process
    assert [c.value for c in dash.assessment.criteria] == pytest.approx([c.value for c in full.criteria], rel=1e-9)
    assert dash.allowed_marker.get_ydata()[0] == pytest.approx(full.allowable.sagitta * 1e3)
    assert dash.readout_rows()["allowable speed"].endswith(")") and "km/h" in dash.readout_rows()["allowable speed"]
    assert result.speed.speed == pytest.approx(full.allowable_speed.speed)
    dash.set(sagitta=1.0)  # moved on: the slow part is out of date again
    assert not dash.verdict_is_current() and dash.provisional
    restore(dash)


def test_controls_that_do_nothing_here_are_disabled_and_say_why(dash):
    dash.set(track_class="none")
    assert dash.controls["traffic"].disabled and dash.controls["rails"].disabled
    assert "no FRA class" in dash.controls["traffic"].tooltip
    dash.set(track_class="class 7")
    assert dash.controls["traffic"].disabled and "213.307" in dash.controls["traffic"].tooltip
    assert not dash.controls["rails"].disabled
    dash.set(track_class="class 4")
    assert not dash.controls["traffic"].disabled
    restore(dash)


def test_on_an_event_loop_the_slow_verdict_waits_for_the_release_and_runs_in_the_workers():
    async def scenario():
        d = AcceptabilityDashboard(track_class=None)
        d.background.delay = 0.05
        try:
            for sagitta in (0.8, 0.85, 0.9):
                d.set(speed=300.0, wavelength=1.0, sagitta=sagitta)
            assert d.verdict_state == "waiting" and d.provisional
            await d.background.settled(timeout=180.0)
            assert d.verdict_is_current() and d.verdict_state == "current" and "up to date" in d.status_line.value
            assert d.assessment.model == "beam" and not d.assessment.acceptable
            assert d.verdict.assessment.value("sagitta") == pytest.approx(0.9e-3)
        finally:
            plt.close(d.fig)

    asyncio.run(scenario())
