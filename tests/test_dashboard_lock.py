"""Every change a dashboard shows happens under its lock: a slider's, a set()'s, a slow result's arrival.

ipykernel may deliver the browser's messages on more than one thread (a slider's subshell, the canvas's):
an update drawn on one thread while another lays the figure out would tear it. These tests make the
dashboard's update itself check that the thread updating holds the lock."""

import threading

import matplotlib.pyplot as plt
import pytest


def _guard(dashboard):
    """Make ``dashboard.update`` record whether its thread holds the lock, and count the updates."""
    seen = []
    update = dashboard.update

    def checked():
        seen.append(dashboard.lock._is_owned())
        update()

    dashboard.update = checked
    return seen


def _step(control):
    """A value one step from the control's (up, or down at the top of its range)."""
    up = control.value + control.step
    return up if up <= control.max else control.value - control.step


def _first_slider(dashboard):
    name, control = next((n, c) for n, c in dashboard.controls.items() if hasattr(c, "step") and c.step)
    return name, _step(control)


def test_a_move_and_a_set_update_under_the_lock_once(any_dashboard):
    seen = _guard(any_dashboard)
    name, value = _first_slider(any_dashboard)
    any_dashboard.controls[name].value = value  # a slider moved (what the browser does)
    assert seen == [True]
    others = {n: c.value for n, c in any_dashboard.controls.items() if hasattr(c, "step") and c.step and n != name}
    moved = {n: _step(any_dashboard.controls[n]) for n in list(others)[:2]}
    any_dashboard.set(**moved)  # several controls: one update
    assert seen == [True, True]
    any_dashboard.set(**moved)  # the same values again: no update
    assert seen == [True, True]


def test_the_beam_models_result_is_shown_under_the_lock_while_a_slider_moves():
    from railnb.dashboards.model_ladder import ModelLadderDashboard

    d = ModelLadderDashboard(background=False)
    try:
        seen = _guard(d)
        result = d.compute_beam()  # the slow result, for the present settings
        seen.clear()
        name, value = _first_slider(d)
        thread = threading.Thread(target=lambda: d._accept_beam(result.job, result, result.seconds))
        with d.lock:  # the slider's move holds the lock: the result waits for it
            thread.start()
            thread.join(0.2)
            assert thread.is_alive()  # blocked on the lock, not drawing meanwhile
            d.controls[name].value = value
        thread.join(30)
        assert not thread.is_alive() and seen and all(seen)
    finally:
        plt.close(d.fig)


@pytest.mark.parametrize("name", ["AcceptabilityDashboard"])
def test_a_verdict_arriving_is_shown_under_the_lock(name):
    from railnb.dashboards.acceptability import AcceptabilityDashboard

    d = AcceptabilityDashboard(background=False)
    try:
        seen = _guard(d)
        key, args = d._job()
        from railnb.dashboards._verdicts import verdict

        d._accept_verdict(key, verdict(*args), 0.0)
        assert seen == [True]
    finally:
        plt.close(d.fig)
