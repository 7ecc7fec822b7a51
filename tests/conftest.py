"""What the tests share: the markers, the headless Agg backend, the dashboards they drive and
the discrete track of the case study.

The markers of pyproject.toml are put on the tests here, by where a test lives (``slow`` by
the list :data:`SLOW`), so that ``-m`` can leave groups out; a marker deselects, it never
skips. Matplotlib is put on Agg before any test module imports pyplot, so no test needs its
own ``matplotlib.use``; the dashboards are fixtures here, so no test module imports another's
helpers. Each fixture closes its figure afterwards.
"""

import os
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
# One BLAS thread, here and in every process a test starts (kernels, servers, workers), unless
# you set another: on 2 cores shared with a kernel, a browser or another test process, OpenBLAS'
# second thread spins waiting for a core, and the discrete track's solves took several times
# longer (the commit that set this says how much). Set before numpy loads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

TESTS = Path(__file__).resolve().parent

#: The tests that take several seconds each, marked ``slow``: a test's node id, or its name
#: for all its parameters. Found with ``pytest --durations=100``: 2 s or more, in one of two runs
#: on 2 cores shared with other work. tests/test_repository.py checks that each names a test.
SLOW = {
    "tests/test_assessment.py::test_allowable_sagitta_curves_are_the_pointwise_function_and_cover_the_range",
    "tests/test_assessment.py::test_the_low_pass_overshoot_stays_within_the_bound_a_speed_scan_relies_on",
    "tests/test_dashboard_acceptability.py::"
    "test_on_an_event_loop_the_slow_verdict_waits_for_the_release_and_runs_in_the_workers",
    "tests/test_dashboard_acceptability.py::"
    "test_where_the_paper_model_does_not_hold_the_verdict_is_provisional_until_the_beam_model_s",
    "tests/test_dashboard_layout.py::test_blits_stay_exact_after_a_resize[AcceptabilityDashboard]",
    "tests/test_dashboard_layout.py::test_blits_stay_exact_after_a_resize[HighSpeedDashboard]",
    "tests/test_dashboard_layout.py::test_blits_stay_exact_after_a_resize[PassageDashboard]",
    "tests/test_dashboard_layout.py::test_blits_stay_exact_after_a_resize[RandomTrackDashboard]",
    "tests/test_dashboard_model_ladder.py::test_frames_equal_a_full_draw_and_faint_curves_blit",
    "tests/test_dashboard_model_ladder.py::test_no_control_is_decorative",
    "tests/test_dashboard_model_ladder.py::test_plotted_data_is_the_physics",
    "tests/test_dashboard_model_ladder.py::test_slider_corners_update_and_the_beam_model_runs_or_says_why",
    "tests/test_dashboard_passage.py::test_no_control_is_decorative",
    "tests/test_dashboard_random_track.py::test_no_control_is_decorative",
    "tests/test_dashboards.py::test_a_dashboard_moved_about_shows_what_a_new_one_shows[PassageDashboard]",
    "tests/test_dashboards.py::test_blit_shows_exactly_what_a_full_draw_shows",
    "tests/test_dashboards.py::test_extreme_slider_values_never_show_silent_nan[ConclusionsDashboard]",
    "tests/test_dashboards.py::test_extreme_slider_values_never_show_silent_nan[DesignMapDashboard]",
    "tests/test_dashboards.py::test_extreme_slider_values_never_show_silent_nan[HighSpeedDashboard]",
    "tests/test_dashboards.py::test_extreme_slider_values_never_show_silent_nan[PassageDashboard]",
    "tests/test_dashboards.py::test_extreme_slider_values_never_show_silent_nan[RandomTrackDashboard]",
    "tests/test_frames.py::test_a_canvas_without_the_frame_state_keeps_matplotlibs_frames",
    "tests/test_interaction.py::test_sleeper_passing_ripple_is_converged_at_the_default_elements",
    "tests/test_interaction.py::test_static_deflection_between_the_nodes_does_not_depend_on_the_elements",
    "tests/test_interaction.py::test_timoshenko_rail_gets_elements_that_its_shear_leaves_quasi_static",
    "tests/test_limits.py::test_only_the_readings_with_their_edges_at_minus_3_db_are_ever_the_strictest",
    "tests/test_model_comparison.py::test_increment_map_local_processes_equal_serial",
    "tests/test_model_comparison.py::test_increment_map_marks_refused_cells",
    "tests/test_model_comparison.py::test_increment_map_on_a_dask_cluster",
    "tests/test_model_comparison.py::test_long_dip_at_moderate_speed_agrees_with_the_paper[100-10.0]",
    "tests/test_passage.py::test_evenly_spaced_path_equals_the_general_closed_form",
    "tests/test_recording_line.py::test_every_planted_dip_the_threshold_promises_is_found",
    "tests/test_recording_screening.py::test_many_files_on_a_dask_cluster_give_the_same_table",
    "tests/test_blit_savefig.py::test_a_savefig_is_matplotlibs_own[AcceptabilityDashboard]",
    "tests/test_dashboards.py::test_without_the_legends_pixels_the_picture_is_the_same",
    "tests/test_dashboards.py::test_extreme_slider_values_never_show_silent_nan[ModelLadderDashboard]",
    "tests/test_design.py::test_total_load_parts",
    "tests/test_recording_growth.py::test_a_network_on_a_dask_cluster_gives_the_same_table",
}


@pytest.hookimpl(tryfirst=True)  # before -m and -k deselect: every collected test is seen
def pytest_collection_modifyitems(config, items):
    """``browser`` on tests/browser/, ``notebooks`` on the notebooks' cells (nbval),
    ``benchmark`` on tests/test_benchmarks*.py, ``slow`` on :data:`SLOW`; and the group each
    test runs in (:func:`_worker_group`).

    The entries of :data:`SLOW` that name no test of a file collected whole (a test renamed or
    removed) are kept in ``config.railnb_stale_slow``, for tests/test_repository.py.
    """
    found, files = set(), set()
    for item in items:
        path = Path(item.path)
        files.add(item.nodeid.split("::")[0])
        if path.suffix == ".ipynb":
            item.add_marker(pytest.mark.notebooks)
        elif TESTS / "browser" in path.parents:
            item.add_marker(pytest.mark.browser)
        elif path.parent == TESTS and path.name.startswith("test_benchmarks"):
            item.add_marker(pytest.mark.benchmark)
        item.add_marker(pytest.mark.xdist_group(_worker_group(item)))
        for name in (item.nodeid, item.nodeid.split("[")[0]):
            if name in SLOW:
                item.add_marker(pytest.mark.slow)
                found.add(name)
    items.sort(key=_run_first)  # stable: in each group the order of collection
    whole = all("::" not in arg for arg in config.args)  # no single test asked for
    config.railnb_stale_slow = sorted(n for n in SLOW - found if whole and n.split("::")[0] in files)


#: The browser test files that run each notebook once for all their tests of it (a module-scoped
#: fixture per notebook): each notebook's tests are a group of their own, so that pytest-xdist
#: shares the notebooks out among the workers instead of running the whole file on one (400 s).
PER_NOTEBOOK = {"tests/browser/test_lab.py", "tests/browser/test_voila.py"}


def _worker_group(item):
    """The tests pytest-xdist runs together, on one worker, in order (``--dist loadgroup``): a
    file's (a notebook's cells in its kernel, a module's shared fixtures built once), or in the
    files of :data:`PER_NOTEBOOK` a notebook's."""
    file = item.nodeid.split("::")[0]
    callspec = getattr(item, "callspec", None)
    if file in PER_NOTEBOOK and callspec is not None:
        notebook = next((v for v in callspec.params.values() if str(v).endswith(".ipynb")), None)
        if notebook is not None:
            # No "]" in a group's name: pytest-xdist reads a name after the last "]" of the
            # test's id only, and would make each test a group of its own (the notebook then
            # opened and run again for every test of it that came after another notebook's).
            return f"{file}::{notebook}"
    return file


#: The groups that take longest, handed out first (pytest-xdist gives each worker the next group in
#: this order as it comes free, ``--no-loadscope-reorder``): the browser's notebooks, JupyterLab's
#: before Voilà's, then tests/test_dashboards.py (one group of over 2 minutes: handed out in the
#: order of collection, it came late and ran on alone at the end), then the notebooks under nbval;
#: the many short groups then fill in to the end.
RUN_FIRST = ("tests/browser/test_lab.py", "tests/browser/", "tests/test_dashboards.py", "notebooks/")


def _run_first(item):
    """Where an item's group comes in :data:`RUN_FIRST`'s order (the rest after it)."""
    return next((k for k, prefix in enumerate(RUN_FIRST) if item.nodeid.startswith(prefix)), len(RUN_FIRST))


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
    from railnb.dashboards.model_ladder import ModelLadderDashboard
    from railnb.dashboards.passage import PassageDashboard
    from railnb.dashboards.random_track import RandomTrackDashboard

    makers = [(cls.__name__, cls) for cls in _paper_dashboards()]
    makers += [("DesignMapDashboard", lambda: DesignMapDashboard(cells=120)),
               ("PassageDashboard", PassageDashboard), ("RandomTrackDashboard", RandomTrackDashboard),
               ("ModelLadderDashboard", ModelLadderDashboard), ("AcceptabilityDashboard", AcceptabilityDashboard)]
    return makers


PAPER_DASHBOARDS = [cls.__name__ for cls in _paper_dashboards()]
EVERY_DASHBOARD = [name for name, _ in _every_dashboard()]


def _built(make):
    """A dashboard from ``make()``, yielded, and its figure closed afterwards."""
    d = make()
    yield d
    plt.close(d.fig)


@pytest.fixture(params=PAPER_DASHBOARDS)
def dashboard(request):
    """Each dashboard of notebooks 01–05, freshly built: for a test that moves its controls."""
    yield from _built(dict((cls.__name__, cls) for cls in _paper_dashboards())[request.param])


@pytest.fixture(scope="module", params=PAPER_DASHBOARDS)
def dashboard_to_read(request):
    """Each dashboard of notebooks 01–05, built once per module, for tests that only read it
    (a test that sets a control takes ``dashboard``)."""
    yield from _built(dict((cls.__name__, cls) for cls in _paper_dashboards())[request.param])


@pytest.fixture(params=EVERY_DASHBOARD)
def any_dashboard(request):
    """Each dashboard of notebooks 01–10, freshly built: for a test that moves its
    controls or resizes it."""
    yield from _built(dict(_every_dashboard())[request.param])


@pytest.fixture(scope="module", params=EVERY_DASHBOARD)
def any_dashboard_to_read(request):
    """Each dashboard of notebooks 01–10, built once per module, for tests that only
    read it (a test that sets a control or resizes the figure takes ``any_dashboard``)."""
    yield from _built(dict(_every_dashboard())[request.param])


@pytest.fixture(params=EVERY_DASHBOARD)
def make_dashboard(request):
    """A maker of each dashboard of notebooks 01–10, for a test that must watch it being built;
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
def d(request):
    """The test module's dashboard (its ``DASHBOARD`` class), freshly built for each test."""
    yield from _built(request.module.DASHBOARD)


@pytest.fixture(scope="module")
def dash(request):
    """The test module's dashboard (its ``DASHBOARD`` class), built once for all its tests:
    each test sets the controls whose effect it checks."""
    yield from _built(request.module.DASHBOARD)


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


@pytest.fixture(scope="module", autouse=True)
def _close_the_widgets_of_a_module():
    """Close every widget when a test module is done. ipywidgets keeps each widget until it is
    closed, and through its observers each dashboard a test made, with its figure: by the end
    of the suite a million objects that every full garbage collection walks again."""
    yield
    import ipywidgets

    ipywidgets.Widget.close_all()


@pytest.fixture(autouse=True)
def _close_new_figures():
    """Close the figures a test opened (a module's shared dashboard, made before, stays):
    pyplot keeps every figure until closed, and past 20 it warns, which fails the test that
    happens to open the 21st."""
    before = set(plt.get_fignums())
    yield
    for number in set(plt.get_fignums()) - before:
        plt.close(number)


# --------------------------------------------------------------------------------------------
# The discrete track of the case study (railnb.interaction), for tests/test_interaction.py
# and tests/test_model_comparison.py
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def case_track():
    """The case study's rail on discrete sleepers (``DiscreteTrack.from_case(CASE_STUDY)``)."""
    from railnb import interaction
    from railnb.presets import CASE_STUDY

    return interaction.DiscreteTrack.from_case(CASE_STUDY)


@pytest.fixture(scope="module")
def wheel():
    """A 1000 kg wheel under the case study's static wheel load Q, no suspension."""
    from railnb import interaction
    from railnb.presets import CASE_STUDY

    return interaction.Wheel(1000.0, CASE_STUDY.Q)
