"""The design-map dashboard, headless: the map, the resonance line and the loads are the physics."""

import matplotlib.pyplot
import numpy as np
import pytest

from railnb import design, export, loads, units, winkler
from railnb.dashboards.design_map import CONTACT_SPEEDS_KMH, DesignMapDashboard
from railnb.presets import CASE_STUDY, LAYER_NAMES


DASHBOARD = DesignMapDashboard  # conftest's `dash`: built once for the module


def physics_track(v):
    layers = [v[name] * 1e6 for name in LAYER_NAMES]  # kN/mm → N/m
    return design.track_properties(layers, v["m_nsm"] * 1e3, m0=v["m0"])


SETTINGS = [
    {},
    {"speed": 200.0, "wavelength": 12.0, "sagitta": 2.5, "ballast": 150.0, "m_nsm": 1.6},
    {"speed": 390.0, "wavelength": 1.5, "subgrade": 20.0, "rail_pad": 100.0, "m0": 400.0,
     "cant_deficiency": 130.0, "Q": 80.0},
]


def test_first_control_is_the_speed_and_map_is_big_enough(dash):
    first = next(iter(dash.controls.values()))
    assert "km/h" in first.description
    assert dash.percent.shape == (400, 400)
    assert dash.speed_kmh[[0, -1]].tolist() == [50.0, 400.0]
    assert dash.wavelength[[0, -1]].tolist() == [1.0, 60.0]


@pytest.mark.parametrize("values", SETTINGS)
def test_map_line_marker_and_loads_are_the_physics(dash, values):
    dash.set(**values)
    v = dash.values()
    trk = physics_track(v)
    V = dash.speed_kmh[None, :] / 3.6
    lam = dash.wavelength[:, None]
    alpha = v["sagitta"] * 1e-3
    Q = v["Q"] * 1e3
    fast = design.force_ratio(V, lam, alpha, Q, trk.h_track, v["m_nsm"] * 1e3, trk.m_track, "track", fast=True)
    np.testing.assert_allclose(dash.percent, 100 * fast, rtol=1e-10)
    # The fast map against the exact peak on a 20 × 20 subsample: the table's error.
    sub = (slice(None, None, 20), slice(None, None, 20))
    exact = design.force_ratio(V[:, ::20], lam[::20], alpha, Q, trk.h_track, v["m_nsm"] * 1e3, trk.m_track, "track")
    scale = alpha * trk.h_track * (v["m_nsm"] * 1e3) / (v["m_nsm"] * 1e3 + trk.m_track) / Q
    assert np.abs(dash.percent[sub] / 100 - exact).max() < 1e-5 * scale

    v_star = design.resonance_speed(dash.wavelength, trk.h_track, v["m_nsm"] * 1e3, trk.m_track) * 3.6
    np.testing.assert_allclose(dash.critical.get_xdata(), v_star, rtol=1e-12)
    assert dash.marker.get_xdata()[0] == v["speed"] and dash.marker.get_ydata()[0] == v["wavelength"]

    parts = design.total_wheel_load(dash.load_speed_kmh / 3.6, v["wavelength"], alpha, Q,
                                    trk.h_track, v["m_nsm"] * 1e3, trk.m_track,
                                    cant_deficiency=v["cant_deficiency"] * 1e-3, force="track")
    np.testing.assert_allclose(dash.total_line.get_ydata(), parts.total / 1e3, rtol=1e-12)
    np.testing.assert_allclose(dash.sleeper_line.get_ydata(),
                               trk.reaction_ratio * parts.total / 1e3, rtol=1e-12)
    contact = design.total_wheel_load(CONTACT_SPEEDS_KMH / 3.6, v["wavelength"], alpha, Q,
                                      trk.h_track, v["m_nsm"] * 1e3, trk.m_track,
                                      cant_deficiency=v["cant_deficiency"] * 1e-3, force="contact")
    np.testing.assert_allclose(dash.contact_line.get_ydata(), contact.total / 1e3, rtol=1e-12)
    semi_top = dash.semi_fill.get_paths()[0].vertices[:, 1].max()
    assert semi_top == pytest.approx((Q + parts.semi_static[0]) / 1e3)
    dyn_top = dash.dynamic_fill.get_paths()[0].vertices[:, 1].max()
    assert dyn_top == pytest.approx(parts.total.max() / 1e3)


@pytest.mark.parametrize("values", SETTINGS)
def test_map_colours_are_matplotlibs_own(values):
    """The dashboard colours the map itself (RGBA bytes); the pixels must be those that
    Matplotlib draws from the percent values through the image's LogNorm and colour map,
    including cells below 0.01 %, above 100 %, zero and NaN."""
    d = DesignMapDashboard(cells=120)
    d.set(**values)
    percent = d.percent.copy()
    percent[0, :4] = [0.0, np.nan, 1e-9, 1e9]  # bad, bad, under, over
    percent[1, :3] = [1e-2, 1e2, 1.0]  # the ends of the scale and a decade
    np.testing.assert_array_equal(d._rgba(percent), d.image.to_rgba(percent, bytes=True))
    d.image.set_data(d._rgba(percent))
    d.fig.canvas.draw()
    ours = np.asarray(d.fig.canvas.buffer_rgba()).copy()
    d.image.set_data(percent)  # Matplotlib's own colouring
    d.fig.canvas.draw()
    np.testing.assert_array_equal(ours, np.asarray(d.fig.canvas.buffer_rgba()))
    matplotlib.pyplot.close(d.fig)


def test_resonance_line_is_where_the_map_peaks(dash):
    dash.set(**{name: units.n_per_m_to_kn_per_mm(x) for name, x in zip(LAYER_NAMES, CASE_STUDY.layers)},
             m_nsm=1.0, m0=CASE_STUDY.m0, sagitta=1.0, Q=112.5)
    img = dash.percent
    row = int(np.argmin(np.abs(dash.wavelength - 1.2)))  # λ ≈ 1.2 m: V* ≈ 250 km/h, on the map
    col = int(np.argmax(img[row]))
    assert dash.speed_kmh[col] == pytest.approx(dash.critical.get_xdata()[row], abs=1.0)


def test_export_table(dash, tmp_path):
    back = export.read_csv(export.write_csv(tmp_path / "map.csv", dash.export_table()))
    assert back["track_force_over_Q"][1].size == 400 * 400
    np.testing.assert_array_equal(back["track_force_over_Q"][1], dash.ratio_map().ravel())
    np.testing.assert_allclose(back["track_force_over_Q"][1], dash.percent.ravel() / 100, rtol=1e-15)
    assert back["track_total_load"][0] == "N" and back["contact_total_load"][0] == "N"
    np.testing.assert_allclose(back["contact_total_load"][1], dash.contact_line.get_ydata() * 1e3, rtol=1e-12)


def test_lift_off_warning_follows_the_contact_force_not_the_peak(dash):
    """The wheel lifts off where its contact force reaches 0 (on the dip or after it), which the
    dashboard warns of; a large positive increment alone is no lift-off. In the curve of the cant
    deficiency slider it is the inner wheel, Q − Q_I + P: at the default I = 100 mm, 300 km/h and
    λ = 1.5 m from 1.42 mm, against 1.69 mm on the straight (notebook 07)."""
    dash.set(speed=300.0, wavelength=1.5, sagitta=1.0, Q=112.5, m_nsm=1.0, m0=CASE_STUDY.m0, cant_deficiency=100.0,
             **{name: units.n_per_m_to_kn_per_mm(x) for name, x in zip(LAYER_NAMES, CASE_STUDY.layers)})
    track_ = (CASE_STUDY.h_track, 1000.0, CASE_STUDY.m_track)
    lift = design.contact_loss_sagitta(300 / 3.6, 1.5, 112.5e3, *track_)
    assert 1.0e-3 < lift < 2.0e-3  # 1.69 mm on the straight
    q_i = loads.semi_static_load(112.5e3, 0.1, 1.8, 1.5)
    inner = design.contact_loss_sagitta(300 / 3.6, 1.5, 112.5e3, *track_, semi_static_load=-q_i)
    assert dash.lift_off_sagitta() == pytest.approx(inner, rel=1e-9) and round(inner * 1e3, 2) == 1.42
    assert inner == pytest.approx(lift * (112.5e3 - q_i) / 112.5e3, rel=1e-12)  # linear in the wheel's load
    assert "lifts off" not in dash.message.value and "inner wheel (Q − Q_I) lifts off" in dash.readout.value
    dash.set(sagitta=1.5)  # between the two: the inner wheel lifts, the straight's would not
    assert "inner wheel lifts off" in dash.message.value and "1.4 mm" in dash.message.value
    dash.set(sagitta=2.0)
    assert "lifts off" in dash.message.value and "1.4 mm" in dash.message.value
    dash.set(cant_deficiency=0.0)  # on the straight both wheels carry Q
    assert "lifts off" in dash.message.value and "1.7 mm" in dash.message.value
    dash.set(sagitta=1.0, cant_deficiency=100.0)


def test_loads_are_the_passages_largest_on_the_outer_wheel(dash):
    """The load curves are design.total_wheel_load's: the largest of the passage, 28 % above the dip's
    own peak for the contact force at 300 km/h over 1.5 m; the read-out gives both."""
    dash.set(speed=300.0, wavelength=1.5, sagitta=1.0, Q=112.5, m_nsm=1.0, m0=CASE_STUDY.m0, cant_deficiency=100.0,
             **{name: units.n_per_m_to_kn_per_mm(x) for name, x in zip(LAYER_NAMES, CASE_STUDY.layers)})
    ts = dash.track()
    on_dip = float(dash.ratio_at(ts, "contact")) * 112.5e3
    passage = design.total_wheel_load(300 / 3.6, 1.5, 1e-3, 112.5e3, ts.h_track, ts.m_nsm, ts.m_track,
                                      cant_deficiency=0.1).dynamic
    assert round(1 - on_dip / passage, 2) == 0.28
    assert "on the dip (the map) / over the passage" in dash.readout.value and "outer wheel" in dash.readout.value


@pytest.mark.parametrize("cells", [400, 1000])
def test_update_and_draw_time_is_measured(cells):
    d = DesignMapDashboard(cells=cells)
    for name, value in [("speed", 200.0), ("sagitta", 2.0), ("ballast", 150.0), ("m_nsm", 1.5),
                        ("subgrade", 50.0), ("wavelength", 30.0), ("cant_deficiency", 50.0)]:
        d.set(**{name: value})
    assert len(d.timings) == 7
    print(f"\ndesign map {cells}x{cells} update+draw [ms]: {[round(1e3 * t, 1) for t in d.timings]}")


def test_load_bands_are_matplotlibs_fill_between():
    """The stacked load bands are updated with set_verts (FillBetweenPolyCollection.set_data
    is Matplotlib ≥ 3.10): the polygons must be those fill_between makes, gaps included."""
    from railnb.dashboards.design_map import _band

    fig, ax = matplotlib.pyplot.subplots()
    x = np.linspace(0.0, 3.0, 13)
    y1, y2 = np.sin(x), 2.0 + np.cos(x)
    y2[[0, 5, 6, 11]] = np.nan  # a gap in the middle, and lone points at both ends
    want = [p.vertices for p in ax.fill_between(x, y1, y2).get_paths()]
    band = ax.fill_between(x, 0 * x, 0 * x)
    band.set_verts(_band(x, y1, y2))
    got = [p.vertices for p in band.get_paths()]
    assert len(got) == len(want) == 3
    for a, b in zip(got, want):
        np.testing.assert_array_equal(a, b)
    matplotlib.pyplot.close(fig)


def test_track_critical_speed_is_the_beams_and_far_above_the_case_study(dash):
    """The read-out's c_cr is railnb.winkler's for the rail on the layers (k = ρ/ℓ) with m₀ as
    the beam's mass; on the case study it is far above the map, on a soft heavy corner it is
    not, and the dashboard says what that leaves out."""
    dash.set(**{name: units.n_per_m_to_kn_per_mm(x) for name, x in zip(LAYER_NAMES, CASE_STUDY.layers)},
             m_nsm=1.0, m0=CASE_STUDY.m0, sagitta=1.0, Q=112.5, speed=300.0, wavelength=5.35)
    ts = dash.track()
    c_cr = winkler.critical_speed(CASE_STUDY.E, CASE_STUDY.J, CASE_STUDY.m0, ts.rho / CASE_STUDY.spacing)
    assert dash.critical_speed(ts) == pytest.approx(c_cr, rel=1e-12)
    assert 370.0 < c_cr < 390.0  # m/s: 1361 km/h, 3.4 times the map's fastest speed
    assert "track critical speed c_cr" in dash.readout.value and "1361" in dash.readout.value
    assert "critical speed c_cr =" not in dash.message.value
    dash.set(rail_pad=20.0, sleeper=200.0, ballast=10.0, subgrade=5.0, m0=1000.0, speed=350.0)
    c_soft = dash.critical_speed(dash.track())
    assert c_soft * 3.6 < 400.0
    assert "track critical speed" in dash.message.value
    dash.set(**{name: units.n_per_m_to_kn_per_mm(x) for name, x in zip(LAYER_NAMES, CASE_STUDY.layers)},
             m0=CASE_STUDY.m0, speed=300.0)


def test_no_control_is_decorative():
    d = DesignMapDashboard(cells=60)

    def snapshot():
        lines = [np.array(data, dtype=float).copy() for ax in d.fig.axes for line in ax.get_lines()
                 for data in (line.get_xdata(), line.get_ydata())]
        return lines + [d.percent.copy()]

    for name, control in d.controls.items():
        before = snapshot()
        original = control.value
        d.set(**{name: control.min + 0.37 * (control.max - control.min)})
        changed = any(not np.allclose(a, b, equal_nan=True) for a, b in zip(before, snapshot()))
        assert changed, f"control {name!r} changes no line and not the map"
        d.set(**{name: original})
    matplotlib.pyplot.close(d.fig)
