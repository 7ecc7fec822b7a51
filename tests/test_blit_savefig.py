"""The blit engine against Matplotlib's own drawing: an export or a savefig on the canvas's own
renderer is Matplotlib's, never taken for the background of the next blit.
"""

import matplotlib.pyplot as plt
import numpy as np


def _pixels(canvas):
    return np.asarray(canvas.buffer_rgba()).copy()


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
