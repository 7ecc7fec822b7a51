"""The redraw cache of the dashboards: axes extents by their limits.

It exists for speed alone, so it must give exactly what Matplotlib gives without it.
"""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb.dashboards._extents import AxesExtents


@pytest.fixture
def figure():
    fig = plt.figure(figsize=(4.0, 3.0), dpi=100)
    ax = fig.add_subplot()
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel("speed V [km/h]")
    ax.set_ylabel("ΔQ [kN]")
    ax.set_title("a title with $\\sqrt{x^2}$ (mathtext)")
    ax.text(0.3, 0.5, "rotated text", rotation=33.0)
    yield fig, ax
    plt.close(fig)


def _pixels(canvas):
    return np.asarray(canvas.buffer_rgba()).copy()


def test_extents_equal_matplotlibs(any_dashboard):
    """The cached extent is Matplotlib's get_tightbbox, at every end of every slider (and
    back)."""
    dashboard = any_dashboard
    canvas = dashboard.fig.canvas
    renderer = canvas.get_renderer()
    extents = AxesExtents()
    size = tuple(dashboard.fig.bbox.bounds)
    for name, control in dashboard.controls.items():
        if not hasattr(control, "min"):
            continue
        start = control.value
        for value in (control.min, control.max, start):
            dashboard.set(**{name: value})
            for ax in dashboard.fig.axes:
                limits = (ax.get_xlim(), ax.get_ylim())
                np.testing.assert_allclose(extents.get(ax, limits, renderer, size).extents,
                                           ax.get_tightbbox(renderer).extents, atol=1e-9,
                                           err_msg=f"{type(dashboard).__name__}.{name} = {value}")


@pytest.mark.parametrize("title_y", [None, 1.0], ids=["placed by Matplotlib", "put at y = 1"])
def test_extents_of_other_limits_leave_the_axes_as_they_were(figure, title_y):
    fig, ax = figure
    ax.set_title("a title", y=title_y)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ax.set_ylim(0, 1)
    extents = AxesExtents()
    size = tuple(fig.bbox.bounds)
    wide = extents.get(ax, (ax.get_xlim(), (-1000.0, 1000.0)), renderer, size)
    assert ax.get_ylim() == (0.0, 1.0) and not ax.get_autoscaley_on()
    ax.set_ylim(-1000.0, 1000.0)
    np.testing.assert_allclose(wide.extents, ax.get_tightbbox(renderer).extents, atol=1e-9)


def test_a_savefig_at_the_screen_dpi_is_not_taken_as_the_background():
    """savefig(transparent=True) draws on the canvas's own renderer; the next blit must still
    show the figure as on screen."""
    import io

    from railnb.dashboards.equation_of_motion import EquationOfMotionDashboard

    dashboard = EquationOfMotionDashboard()
    canvas = dashboard.fig.canvas
    canvas.draw()
    dashboard.fig.savefig(io.BytesIO(), format="png", transparent=True)
    dashboard.set(damping_ratio=dashboard.controls["damping_ratio"].value + 0.01)
    assert dashboard.redraws["blit"] == 1
    shown = _pixels(canvas)
    canvas.draw()
    np.testing.assert_array_equal(shown, _pixels(canvas))
    plt.close(dashboard.fig)


def test_a_savefig_is_matplotlibs_own(any_dashboard):
    """An export draws every artist once, in z-order, as Matplotlib alone exports the same
    figure: railnb's blitting must add nothing (its animated artists were drawn a second
    time over Matplotlib's, darkening the translucent bands; before Matplotlib 3.11 an
    animated image draws itself only for railnb and in a savefig)."""
    import io

    def exported(fig):
        buffer = io.BytesIO()
        fig.savefig(buffer, format="rgba", dpi=fig.dpi)
        return np.frombuffer(buffer.getvalue(), dtype=np.uint8)

    d = any_dashboard
    d.fig.canvas.draw()
    ours = exported(d.fig)
    for artist in d.blit.animated + d.blit.legends:  # the same figure, without railnb's blitting
        artist.set_animated(False)
        vars(artist).pop("draw", None)
    d.blit.animated, d.blit.legends = [], []
    np.testing.assert_array_equal(ours, exported(d.fig))


def test_extents_follow_tick_marks_and_aligned_labels():
    """Tick marks out of view stick out of the box or not as Matplotlib says; a label aligned
    with another axes' follows that axes' tick labels, so its extent does too."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(4.0, 5.0))  # one column: y labels align
    a1.tick_params(right=True, top=True, length=10)
    a1.set_xticks([0, 10])
    a1.set_yticks([0, 10])
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    extents, size = AxesExtents(), tuple(fig.bbox.bounds)
    for limits in (((2.0, 3.0), (2.0, 3.0)), ((0.0, 10.0), (0.0, 10.0))):  # no tick in view, then two
        got = extents.get(a1, limits, renderer, size)
        a1.set_xlim(limits[0])
        a1.set_ylim(limits[1])
        np.testing.assert_allclose(got.extents, a1.get_tightbbox(renderer).extents, atol=1e-9)
    fig.align_ylabels([a1, a2])
    a2.set_ylabel("aligned")
    a1.set_ylabel("label")
    before = extents.get(a1, (a1.get_xlim(), a1.get_ylim()), renderer, size)
    a2.set_ylim(0, 1e6)  # wider tick labels on a2 move a1's label too
    after = extents.get(a1, (a1.get_xlim(), a1.get_ylim()), renderer, size)
    assert after.x0 < before.x0 - 1.0
    np.testing.assert_allclose(after.extents, a1.get_tightbbox(renderer).extents, atol=1e-9)
    plt.close(fig)
