"""What the tests share: the headless Agg backend, and the dashboards they drive.

Matplotlib is put on Agg before any test module imports pyplot, so no test needs its own
``matplotlib.use``; the dashboards are fixtures here, so no test module imports another's
helpers. Each fixture closes its figure afterwards.
"""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402


def _paper_dashboards():
    """The dashboards of notebooks 01–05, which follow the paper."""
    from railnb.dashboards.conclusions import ConclusionsDashboard
    from railnb.dashboards.equation_of_motion import EquationOfMotionDashboard
    from railnb.dashboards.high_speed import HighSpeedDashboard
    from railnb.dashboards.isolated_defect import IsolatedDefectDashboard
    from railnb.dashboards.static_load import StaticLoadDashboard

    return [StaticLoadDashboard, EquationOfMotionDashboard, IsolatedDefectDashboard, HighSpeedDashboard,
            ConclusionsDashboard]


def _every_dashboard():
    """Every dashboard of the notebooks, as (name, maker); the design map on a small grid."""
    from railnb.dashboards.acceptability import AcceptabilityDashboard
    from railnb.dashboards.design_map import DesignMapDashboard
    from railnb.dashboards.passage import PassageDashboard
    from railnb.dashboards.random_track import RandomTrackDashboard

    makers = [(cls.__name__, cls) for cls in _paper_dashboards()]
    makers += [("DesignMapDashboard", lambda: DesignMapDashboard(cells=120)),
               ("PassageDashboard", PassageDashboard), ("RandomTrackDashboard", RandomTrackDashboard),
               ("AcceptabilityDashboard", AcceptabilityDashboard)]
    return makers


PAPER_DASHBOARDS = [cls.__name__ for cls in _paper_dashboards()]
EVERY_DASHBOARD = [name for name, _ in _every_dashboard()]


@pytest.fixture(params=PAPER_DASHBOARDS)
def dashboard(request):
    """Each dashboard of notebooks 01–05, freshly built."""
    d = dict((cls.__name__, cls) for cls in _paper_dashboards())[request.param]()
    yield d
    plt.close(d.fig)


@pytest.fixture(params=EVERY_DASHBOARD)
def any_dashboard(request):
    """Each dashboard of notebooks 01–08 and 10, freshly built."""
    d = dict(_every_dashboard())[request.param]()
    yield d
    plt.close(d.fig)


@pytest.fixture(params=EVERY_DASHBOARD)
def make_dashboard(request):
    """A maker of each dashboard of notebooks 01–08, for a test that must watch it being built;
    the figures it made are closed afterwards."""
    made = []

    def make():
        d = dict(_every_dashboard())[request.param]()
        made.append(d)
        return d

    yield make
    for d in made:
        plt.close(d.fig)


@pytest.fixture
def tiny_dashboard():
    """A dashboard class with one slider ``a`` [m] and one line, whose export table is the
    line's data: for the export machinery, apart from any physics."""
    from railnb.dashboards._base import Dashboard, slider

    class Tiny(Dashboard):
        def __init__(self):
            self.controls = {"a": slider("a [m]", 1.0, 0.0, 2.0, 0.1)}
            super().__init__()

        def build(self):
            (self.line,) = self.fig.subplots().plot([0, 1], [0, 0])

        def update(self):
            self.line.set_ydata([0, self.values()["a"]])

        def export_table(self):
            return {"x": ("m", self.line.get_xdata()), "y": ("m", self.line.get_ydata())}

    return Tiny


@pytest.fixture(autouse=True)
def _close_new_figures():
    """Close the figures a test opened (a module's shared dashboard, made before, stays):
    pyplot keeps every figure until closed, and past 20 it warns, which fails the test that
    happens to open the 21st."""
    before = set(plt.get_fignums())
    yield
    for number in set(plt.get_fignums()) - before:
        plt.close(number)
