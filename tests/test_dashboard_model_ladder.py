"""The model-ladder dashboard of notebook 09, headless and on an event loop.

What is plotted is the physics functions' output (the paper's model, the Winkler rail, the beam
model's runs); every control changes what the dashboard shows or what the beam model is asked;
the busy state says what the beam curves are; a burst of slider moves in a running event loop
is computed once, after it, in the worker processes; and the shipped map is what its script
computes now. Beam-model runs are kept few and fast (high speeds, short dips): ~1 s each.
"""

import asyncio
import dataclasses
import math
import os
import re
import signal

import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import export, interaction, model_comparison, track, units, winkler
from railnb.dashboards import _background, _ladder_runs, model_ladder
from railnb.dashboards.model_ladder import ModelLadderDashboard
from railnb.presets import CASE_STUDY, LAYER_NAMES

SHIPPED_MAP = model_comparison.MAP_FILE
FAST = {"speed": 360.0, "wavelength": 2.5}  # a short run: ~2000 steps


@pytest.fixture(scope="module")
def dash():
    d = ModelLadderDashboard()
    yield d
    plt.close(d.fig)


def physics(v):
    """The track, wheel and the paper's model of slider values ``v``, built independently."""
    layers = tuple(units.kn_per_mm_to_n_per_m(v[name]) for name in LAYER_NAMES)
    t = interaction.DiscreteTrack.from_case(dataclasses.replace(CASE_STUDY, layers=layers, m0=v["m0"]))
    kw = {}
    if v["k1"] > 0:
        kw = dict(suspension_stiffness=v["k1"] * 1e6, suspension_damping=v["c1"] * 1e3,
                  sprung_mass=v["m1"] * 1e3)
    w = interaction.Wheel(v["m_nsm"] * 1e3, v["Q"] * 1e3, **kw)
    return t, w, model_comparison.equivalent_one_dof(t, w)


def live_data(d):
    return [np.asarray(a.get_ydata(), float).copy() for a in
            (d.paper_contact, d.paper_track, d.paper_seat, d.winkler_under, d.winkler_peak)] + [
        np.asarray(d.speed_line.get_xdata(), float).copy(), np.asarray(d.dip_line.get_ydata(), float).copy()]


def test_first_control_is_the_speed(dash):
    """(Units and bounds of every slider: tests/test_dashboards.py, as for every dashboard.)"""
    first = next(iter(dash.controls.values()))
    assert "km/h" in first.description
    # m₀ stays above the rail's own mass: from_case needs a positive sleeper mass
    assert dash.controls["m0"].min > interaction.UIC60_MASS


@pytest.mark.parametrize("values", [
    {},
    {**FAST, "sagitta": 2.0, "ballast": 60.0, "m_nsm": 1.5, "Q": 90.0},
    {**FAST, "rail_pad": 150.0, "m0": 300.0, "k1": 1.5, "c1": 20.0, "m1": 2.0},
])
def test_plotted_data_is_the_physics(dash, values):
    dash.set(**values)
    beam = dash.compute_beam()
    v = dash.values()
    t, w, one = physics(v)
    V, lam, alpha, Q = units.kmh_to_ms(v["speed"]), v["wavelength"], v["sagitta"] * 1e-3, v["Q"] * 1e3
    # the paper's model, on the dashboard's own s grid
    s = dash.paper_contact.get_xdata()
    assert s[0] == -model_ladder.SHOWN_BEFORE and s[-1] == pytest.approx(lam + model_ladder.AFTER)
    P = model_comparison.one_dof_contact_force(one, V, lam, alpha, s)
    F = model_comparison.one_dof_track_force(one, V, lam, alpha, s)
    A = track.static_reaction_ratio(t.E, t.J, t.rho_total, t.spacing)
    np.testing.assert_allclose(dash.paper_contact.get_ydata(), (Q + P) / 1e3, rtol=1e-12)
    np.testing.assert_allclose(dash.paper_track.get_ydata(), (Q + F) / 1e3, rtol=1e-12)
    np.testing.assert_allclose(dash.paper_seat.get_ydata(), A * (Q + F) / 1e3, rtol=1e-12)
    assert A == pytest.approx(t.rho_total / one.h_track, rel=1e-12)  # Ā = ρ/h_TRACK, Eq. (2), (8)
    # the beam model: the same run, made here
    run = interaction.run(t, w, V, interaction.cosine_dip(lam, alpha), after=model_ladder.AFTER)
    np.testing.assert_array_equal(dash.beam_contact.get_xdata(), run.s)
    np.testing.assert_allclose(dash.beam_contact.get_ydata(), run.contact_force / 1e3, rtol=1e-9)
    np.testing.assert_allclose(dash.beam_seat.get_ydata(), run.rail_seat_force / 1e3, rtol=1e-9)
    assert beam.dip.time_step == beam.flat.time_step == run.time_step
    # its ratio is model_comparison's, from the same two runs
    ratio = model_comparison.increment_ratio(t, w, V, lam, alpha, after=model_ladder.AFTER)
    assert dash.comparison["ratio"] == pytest.approx(ratio, rel=1e-9)
    assert f"{ratio:.3g}" in dash.readout.value
    # the Winkler rail: k = ρ/ℓ, the paper's damping per metre, against V/c_cr
    k = t.rho_total / t.spacing
    c = 2 * one.damping_ratio * math.sqrt(one.h_track * (one.m_nsm + one.m_track)) * A / t.spacing
    # the rail with its sleepers' mass spread along it: one track critical speed per track
    c_cr = winkler.critical_speed(t.E, t.J, t.rail_mass + t.sleeper_mass / t.spacing, k)
    assert c_cr == pytest.approx(t.critical_speed, rel=1e-12)
    x = model_ladder.WINKLER_SPEED_RATIO
    rail = (t.E, t.J, t.rail_mass + t.sleeper_mass / t.spacing, k, c)
    np.testing.assert_allclose(dash.winkler_under.get_ydata(),
                               winkler.deflection(0.0, x * c_cr, 1.0, *rail) / winkler.deflection(0.0, 0.0, 1.0, *rail),
                               rtol=1e-12)
    zeta = c / (2 * math.sqrt(k * (t.rail_mass + t.sleeper_mass / t.spacing)))
    np.testing.assert_allclose(dash.winkler_peak.get_ydata(), winkler.dynamic_amplification(x, zeta), rtol=1e-12)
    # the Winkler rail's damping ratio is ζ_W (railnb/data/glossary.md): ζ alone is the one-spring model's
    assert "Winkler ζ_W" in dash.readout.value and "Winkler ζ<" not in dash.readout.value
    assert {a.get_text() for a in dash.winkler_ax.texts} >= {f"ζ_W = {z:g}" for z in model_ladder.WINKLER_FAMILY}
    assert dash.speed_line.get_xdata()[0] == pytest.approx(V / c_cr, rel=1e-12)
    dash.set(**{name: c.value for name, c in ModelLadderDashboard().controls.items()})  # back to defaults


def test_no_control_is_decorative(dash):
    """Every control changes the paper's curves or the Winkler panel, or — the primary
    suspension, which the paper's model has not — what the beam model is asked and computes."""
    dash.set(**FAST)
    dash.compute_beam()
    base = dash.beam
    beam_only = {"k1", "c1", "m1"}
    for name, control in dash.controls.items():
        if name in ("c1", "m1"):
            dash.set(k1=1.0)  # a damper and a mass above a spring: only with the spring
            dash.compute_beam()
        before, job, beam = live_data(dash), dash.job(), dash.beam
        original = control.value
        dash.set(**{name: control.min + 0.37 * (control.max - control.min)})
        after = live_data(dash)
        live = any(a.shape != b.shape or not np.allclose(a, b, equal_nan=True) for a, b in zip(before, after))
        assert dash.job() != job, f"{name} does not reach the beam model"
        if name in beam_only:
            assert not live, f"{name} moved the paper's curves: the paper's model has no suspension"
            new = dash.compute_beam()
            assert not np.allclose(new.dip.contact_force, beam.dip.contact_force, rtol=0, atol=1.0), name
        else:
            assert live, f"{name} changes nothing live"
        dash.set(**{name: original})
        if name in ("c1", "m1"):
            dash.set(k1=0.0)
    assert dash.job() == base.job


def test_busy_state_headless(dash):
    """Out of date after a move (faint curves, the beam's numbers of its last result faint, the
    read-out's rows the same), current after compute_beam; moving back to what was computed is
    current again without a run."""
    dash.set(**FAST)
    dash.compute_beam()
    assert dash.beam_state == "current" and "up to date" in dash.beam_status.value
    assert dash.beam_contact.get_alpha() == 1.0 and "ratio paper/beam" in dash.readout.value
    computed = dash.beam
    dash.set(speed=FAST["speed"] - 10)
    assert dash.beam_state == "stale" and "out of date" in dash.beam_status.value
    assert dash.beam_contact.get_alpha() < 0.5
    stale_rows = dash.readout_rows()
    assert "railnb-last-result" in dash.readout.value
    dash.set(speed=FAST["speed"])
    current_rows = dash.readout_rows()
    assert "railnb-last-result" not in dash.readout.value
    assert list(stale_rows) == list(current_rows)  # the same rows: the read-out keeps its width
    assert stale_rows["ratio paper/beam"] == current_rows["ratio paper/beam"]  # the last result's
    dash.set(speed=FAST["speed"] - 10)
    dash.set(speed=FAST["speed"])
    assert dash.beam is computed and dash.beam_state == "current"
    assert dash.beam_contact.get_alpha() == 1.0


def test_frames_equal_a_full_draw_and_faint_curves_blit(dash):
    """Slider moves blit the paper's curves and the beam curves over the background; when these
    turn faint or current, that too is a blit unless the limits change. Either way the pixels
    equal a full redraw."""
    canvas = dash.fig.canvas
    dash.set(**FAST)
    dash.compute_beam()
    canvas.draw()
    for values in ({"speed": 350.0}, {"speed": 340.0}, {"sagitta": 1.5}, {"wavelength": 2.6}, None):
        before = dict(dash.redraws)
        if values is None:
            dash.compute_beam()
        else:
            dash.set(**values)
        shown = np.asarray(canvas.buffer_rgba()).copy()
        dash.blit.legend_cache.clear()
        canvas.draw()
        np.testing.assert_array_equal(shown, np.asarray(canvas.buffer_rgba()), err_msg=str(values))
        if values == {"speed": 340.0}:  # already faint: nothing but the paper's curves moved
            assert dash.redraws["blit"] == before["blit"] + 1
    # faint again, without moving the limits: a blit, not a redraw of the two axes
    dash.set(sagitta=dash.controls["sagitta"].value + dash.controls["sagitta"].step)
    assert dash.beam_state != "current" and dash.beam_contact.get_alpha() < 0.5
    before = dict(dash.redraws)
    dash.compute_beam()  # current again: the curves change, the limits may
    after_result = dict(dash.redraws)
    dash.set(sagitta=dash.controls["sagitta"].value + dash.controls["sagitta"].step)  # faint
    assert dash.redraws["blit"] == after_result["blit"] + 1, (before, after_result, dash.redraws)
    shown = np.asarray(canvas.buffer_rgba()).copy()
    dash.blit.legend_cache.clear()
    canvas.draw()
    np.testing.assert_array_equal(shown, np.asarray(canvas.buffer_rgba()))


def test_refused_settings_are_shown_with_the_reason(monkeypatch):
    def refuse(job, part, time_step=None):
        raise ValueError("time_step [s] must be in (0, 1e-05]; got 1.0.")

    monkeypatch.setattr(_ladder_runs, "run_part", refuse)
    d = ModelLadderDashboard()
    assert d.beam_state == "refused" and "time_step [s] must be" in d.beam_status.value
    assert np.isnan(d.beam_contact.get_ydata()).all()
    assert "refuses" in d.message.value
    plt.close(d.fig)


def test_slider_corners_update_and_the_beam_model_runs_or_says_why(dash):
    for corner in ("min", "max"):
        dash.set(**{name: getattr(c, corner) for name, c in dash.controls.items()})
        for data in live_data(dash):
            assert np.isfinite(data).all()
        beam = dash.compute_beam()
        assert beam.error or np.isfinite(beam.dip.contact_force).all()
        assert (beam.dip.contact_force >= 0).all()
        assert not re.search(r"\bnan\b", dash.readout.value.lower())
    dash.set(**{name: c.value for name, c in ModelLadderDashboard().controls.items()})
    dash.compute_beam()



def test_release_in_an_event_loop_computes_once_in_the_workers():
    """On a running event loop (a kernel's), a burst of moves arms the release timer; when the
    sliders rest the beam model is computed in the worker processes, once, for the last setting;
    a setting changed while it computes is computed after it, and only that one is shown."""

    async def scenario():
        d = ModelLadderDashboard(release_delay=0.05)
        try:
            d.set(**FAST)
            for kmh in (355.0, 350.0, 345.0):
                d.set(speed=kmh)
            assert d.beam_state == "waiting" and "waiting" in d.beam_status.value
            shown_before = len(d.beam_timings)
            while d.beam_state != "computing":
                await asyncio.sleep(0.01)
            assert "computing the beam model" in d.beam_status.value
            d.set(speed=340.0)  # while it computes: supersedes it
            beam = await d.settled()
            assert beam.job == d.job() and beam.job.speed == pytest.approx(340 / 3.6)
            assert len(d.beam_timings) == shown_before + 1  # the superseded result was dropped
            assert d.beam_state == "current" and "up to date" in d.beam_status.value
            assert d.beam_contact.get_alpha() == 1.0
            here = _ladder_runs.compute(beam.job)
            # to rounding: the workers' BLAS may run on another number of threads
            np.testing.assert_allclose(beam.dip.contact_force, here.dip.contact_force, rtol=1e-12)
            np.testing.assert_allclose(beam.flat.contact_force, here.flat.contact_force, rtol=1e-12)
        finally:
            plt.close(d.fig)

    asyncio.run(scenario())


def test_compute_in_the_workers_is_the_same_as_here(dash):
    dash.set(**FAST, sagitta=1.2)
    beam = dash.compute_beam(workers=True)
    assert beam.job == dash.job() and dash.beam_state == "current"
    here = _ladder_runs.compute(beam.job)
    np.testing.assert_allclose(beam.dip.contact_force, here.dip.contact_force, rtol=1e-12)
    np.testing.assert_allclose(beam.flat.rail_seat_force, here.flat.rail_seat_force, rtol=1e-12)
    dash.set(sagitta=1.0)


def test_trusted_wavelengths():
    ratio = np.array([[0.5, 0.7, 0.95],
                      [0.95, 1.2, 0.99],
                      [1.0, 0.98, np.nan],
                      [1.02, 1.0, 1.0]])
    data = model_comparison.IncrementMap(np.array([100.0, 200.0, 300.0]), np.array([1.0, 2.0, 4.0, 8.0]), ratio,
                                     1e-3, 1000.0, 112.5e3)
    np.testing.assert_array_equal(model_comparison.trusted_wavelengths(data), [2.0, 4.0, 8.0])
    data = data._replace(ratio=np.where(np.arange(4)[:, None] == 3, 0.5, ratio))
    assert np.isnan(model_comparison.trusted_wavelengths(data)).all()


def test_map_round_trip_and_plot(tmp_path):
    data = model_comparison.IncrementMap(np.array([100.0, 200.0, 300.0]), np.array([1.0, 2.0]),
                                     np.array([[0.5, 0.9, 1.1], [1.0, 1.05, np.nan]]), 1e-3, 1000.0, 112.5e3)
    path = model_comparison.write_increment_map(tmp_path / "m.csv", data)
    assert export.read_csv(path)["ratio"][0] == "-"
    back = model_comparison.read_increment_map(path)
    for a, b in zip(back, data):
        np.testing.assert_array_equal(a, b)
    ax = model_ladder.plot_increment_map(back, h_track=CASE_STUDY.h_track, m_nsm=CASE_STUDY.m_nsm,
                                         m_track=CASE_STUDY.m_track, marker=(300.0, 1.5))
    assert ax.get_yscale() == "log"
    plt.close(ax.figure)


@pytest.mark.skipif(not SHIPPED_MAP.is_file(), reason="the map is made by scripts/increment_map.py")
def test_shipped_map_is_what_its_script_computes_now():
    """The grid, the case and a few cells of railnb/data/increment_map.csv, recomputed."""
    data = model_comparison.read_increment_map(SHIPPED_MAP)
    np.testing.assert_array_equal(data.speed_kmh, model_comparison.MAP_SPEEDS_KMH)
    np.testing.assert_array_equal(data.wavelength, model_comparison.MAP_WAVELENGTHS)
    assert (data.sagitta, data.wheel_mass, data.wheel_load) == (model_comparison.MAP_SAGITTA, CASE_STUDY.m_nsm,
                                                                CASE_STUDY.Q)
    assert np.isfinite(data.ratio).all()
    cells = [(-1, 0), (-1, 3), (-3, 5)]  # the fastest runs: 400, 325 km/h at short dips
    speeds = [data.speed_kmh[j] for j, _ in cells]
    lams = [data.wavelength[i] for _, i in cells]
    for (j, i), V, lam in zip(cells, speeds, lams):
        again = model_comparison.compute_increment_map([V], [lam], data.sagitta, max_workers=1).ratio[0, 0]
        assert again == pytest.approx(data.ratio[i, j], rel=1e-6), (V, lam)


@pytest.mark.skipif(not hasattr(os, "nice"), reason="os.nice is Unix's (the initializer skips it elsewhere)")
def test_workers_ignore_interrupts_and_yield_to_the_kernel():
    """The beam model's worker processes leave Ctrl-C to the kernel and run at a lower
    priority (a slider step a person makes comes first)."""
    pool = _background.pool()
    assert pool.submit(os.nice, 0).result(timeout=120) == min(os.nice(0) + _ladder_runs.NICENESS, 19)
    assert pool.submit(signal.getsignal, signal.SIGINT).result(timeout=120) is signal.SIG_IGN


def test_a_wheel_still_flying_at_the_runs_end_runs_on_until_it_lands(dash):
    """400 km/h over a 3 m, 10 mm dip (a corner of the sliders): 3 m after the dip the wheel is
    still in the air, which interaction.run refuses; the dashboard's dip run goes on, twice as
    long at a time, until it has landed, and the comparison keeps its window."""
    dash.set(speed=400.0, wavelength=3.0, sagitta=10.0)
    try:
        beam = _ladder_runs.compute(dash.job())
        assert beam.dip is not None and beam.dip.s[-1] > beam.flat.s[-1]
        assert not beam.dip.lost_contact[-1] and len(beam.dip.landing_forces) == len(beam.dip.flights)
        cmp = dash.beam_comparison(beam)
        assert np.isfinite(cmp["beam"]) and cmp["landing"] > 3 * beam.dip.load
    finally:
        dash.set(**FAST, sagitta=1.0)


def test_notebook_09_still_figures_draw_the_physics():
    """plot_contact_loss, plot_dipped_joint and plot_sleeper_ripple draw what railnb computed,
    line for line (notebook 09's three still figures)."""
    t, w = model_comparison.map_track_and_wheel()
    V = 300 / 3.6
    run = interaction.run(t, w, V, interaction.cosine_dip(1.0, 4e-3))
    Q = w.load
    paper = Q + model_comparison.one_dof_contact_force(model_comparison.equivalent_one_dof(t, w), V, 1.0, 4e-3, run.s)
    ax = model_ladder.plot_contact_loss(run, paper)
    beam, one = ax.lines[1], ax.lines[2]
    np.testing.assert_array_equal(beam.get_ydata(), run.contact_force / 1e3)
    np.testing.assert_array_equal(one.get_ydata(), paper / 1e3)
    joint = model_comparison.dipped_joint_forces(t, w, 100 / 3.6, 5e-3)
    ax = model_ladder.plot_dipped_joint(joint)
    lines = {line.get_label(): line for line in ax.lines}
    np.testing.assert_array_equal(lines["beam model: contact force − its run on a perfect rail"].get_ydata(),
                                  joint.beam / 1e3)
    np.testing.assert_array_equal(lines["paper's model: force into the track F"].get_ydata(), joint.paper_track / 1e3)
    assert lines["Jenkins: P2 − Q (into the track)"].get_ydata()[0] == joint.jenkins_p2 / 1e3
    assert lines["P1 − Q: the beam model's first peak"].get_xdata()[0] == 1e3 * joint.beam_peaks.p1_time
    ripples = {kmh: model_comparison.sleeper_ripple(t, w, kmh / 3.6) for kmh in (90.0, 300.0)}
    ax = model_ladder.plot_sleeper_ripple(ripples, Q)
    for line, r in zip(ax.lines, ripples.values()):
        np.testing.assert_array_equal(line.get_ydata(), r.contact_force / 1e3)
    assert (ax.lines[2].get_ydata() == Q / 1e3).all()


def test_the_damper_and_the_sprung_mass_are_disabled_without_the_primary_spring(dash):
    """c₁ and m₁ act only through k₁: at k₁ = 0 (the paper's wheel) they are disabled and say why;
    with a spring they are live again."""
    try:
        dash.set(k1=0.0)
        for name in ("c1", "m1"):
            assert dash.controls[name].disabled and "k₁" in dash.controls[name].tooltip
        dash.set(k1=1.0)
        for name in ("c1", "m1"):
            assert not dash.controls[name].disabled and dash.controls[name].tooltip == ""
    finally:
        dash.set(k1=0.0)
