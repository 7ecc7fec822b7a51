"""railnb.presets beyond the case study: rails, sleepers, pads, ballast, subgrade, vehicles, build_case."""

import dataclasses
import itertools

import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import presets, track, units
from railnb.presets import CASE_STUDY, build_case

TABLES = {"rail": presets.RAILS, "sleeper": presets.SLEEPERS, "pad": presets.PADS,
          "ballast": presets.BALLASTS, "subgrade": presets.SUBGRADES, "vehicle": presets.VEHICLES}
UNITS = {"E": "Pa", "J": "m^4", "mass": "kg/m", "spacing": "m", "stiffness": "N/m", "m_nsm": "kg", "Q": "N"}
ALL_COMBOS = list(itertools.product(*presets.preset_names().values()))


def sourced_values(item):
    return {f.name: getattr(item, f.name) for f in dataclasses.fields(item) if f.name != "name"}


def test_every_preset_value_has_unit_status_and_source():
    for kind, table in TABLES.items():
        assert tuple(table) == presets.preset_names()[kind]
        for name, item in table.items():
            assert item.name == name
            for field, v in sourced_values(item).items():
                assert isinstance(v, presets.Sourced), (kind, name, field)
                assert v.status in presets.PRESET_STATUSES and v.source
                assert np.isfinite(v.value) and v.value > 0
                unit = "kg" if (kind, field) == ("sleeper", "mass") else UNITS[field]
                assert v.unit == unit, (kind, name, field)


def test_the_named_presets_exist():
    assert presets.preset_names() == {
        "rail": ("49E1", "54E1", "60E1"),
        "sleeper": ("concrete mono-block", "timber"),
        "pad": ("soft", "medium", "stiff"),
        "ballast": ("good", "fouled", "poor"),
        "subgrade": ("good", "medium", "poor"),
        "vehicle": ("high-speed trainset", "electric locomotive", "22.5 t freight wagon", "tram"),
    }


def test_rails_are_ordered_as_their_names_say():
    rails = list(presets.RAILS.values())
    assert [r.mass.value for r in rails] == sorted(r.mass.value for r in rails)
    assert [r.J.value for r in rails] == sorted(r.J.value for r in rails)
    for r in rails:  # the name is the mass per metre, rounded down
        assert int(r.mass.value) == int(r.name[:2])
    # 60E1 is the successor of the paper's UIC60 (J = 3055 cm⁴): within 1 %
    assert presets.RAILS["60E1"].J.value == pytest.approx(3055e-8, rel=0.01)


def test_freight_wagon_is_a_22_5_t_axle():
    q = presets.VEHICLES["22.5 t freight wagon"].Q
    assert q.value == pytest.approx(22.5e3 * units.G / 2) and q.status == "derived"
    assert presets.SLEEPERS["concrete mono-block"].mass_per_seat == 140.0


@pytest.mark.parametrize("kind, bad", [("rail", "UIC60"), ("sleeper", "steel"), ("pad", "hard"),
                                       ("ballast", "clean"), ("subgrade", "fouled"), ("vehicle", "bus"),
                                       ("rail", None)])
def test_bad_preset_names_list_the_accepted_ones(kind, bad):
    accepted = ", ".join(repr(n) for n in presets.preset_names()[kind])
    with pytest.raises(ValueError, match=rf"^{kind} must be one of {accepted}; got {bad!r}$"):
        build_case(**{kind: bad})


def test_build_case_follows_eq_3_and_eq_8():
    c = build_case("54E1", "timber", "stiff", "fouled", "medium", "electric locomotive", sleeper_share=0.5)
    rail, sleeper = presets.RAILS["54E1"], presets.SLEEPERS["timber"]
    layers = (presets.PADS["stiff"].stiffness.value, sleeper.stiffness.value,
              presets.BALLASTS["fouled"].stiffness.value, presets.SUBGRADES["medium"].stiffness.value)
    assert c.layers == layers
    assert c.rho == pytest.approx(1 / sum(1 / k for k in layers), rel=1e-14)
    assert (c.E, c.J, c.spacing) == (rail.E.value, rail.J.value, sleeper.spacing.value)
    assert c.m0 == pytest.approx(rail.mass.value + 0.5 * sleeper.mass.value / 2 / sleeper.spacing.value)
    assert c.h_track == pytest.approx(track.dynamic_stiffness(c.E, c.J, c.rho, c.spacing), rel=1e-14)
    assert c.m_track == pytest.approx(track.participating_mass(c.m0, c.E, c.J, c.rho, c.spacing), rel=1e-14)
    loco = presets.VEHICLES["electric locomotive"]
    assert (c.Q, c.m_nsm) == (loco.Q.value, loco.m_nsm.value)
    assert c.natural_period == pytest.approx(track.natural_period(c.h_track, c.m_nsm, c.m_track))
    assert c.natural_period_paper == c.natural_period and c.rho_zstatic == c.rho
    assert c.z_static == c.z_static_paper == pytest.approx(c.Q / c.h_track, rel=1e-12)  # h = ρ/Ā
    assert dict(c.choices) == {"rail": "54E1", "sleeper": "timber", "pad": "stiff", "ballast": "fouled",
                               "subgrade": "medium", "vehicle": "electric locomotive"}


def test_a_built_case_is_a_case_study_with_a_source_for_every_value():
    c = build_case()
    assert isinstance(c, presets.CaseStudy) and not isinstance(CASE_STUDY, presets.Case)
    assert set(c.as_dict()) == set(CASE_STUDY.as_dict()) == set(c.sources)
    for name, text in c.sources.items():
        assert text.split(":")[0] in presets.PRESET_STATUSES, name
    assert c.sources["layers"].startswith("illustrative: rail_pad secondary: 138.98 kN/mm")
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.h_track = 1.0
    assert build_case() == c  # built the same way, the same case


def test_a_built_cases_track_is_derived_from_its_layers_never_given():
    """One chain: a Case's rho, h_track and m_track are its track_model's, and a case with other
    layers derives them again; the paper's case study keeps its printed h_track and m_track."""
    c = build_case(ballast="poor", vehicle="tram")
    t = c.track_model
    assert isinstance(t, track.TrackModel)
    assert (c.rho, c.h_track, c.m_track, c.natural_period_paper) == (t.rho, t.h_track, t.m_track, t.natural_period)
    assert c.natural_period == t.natural_period and c.mass_ratio == t.mass_ratio
    with pytest.raises(TypeError):
        presets.Case(h_track=1.0)  # derived, not a parameter
    softer = dataclasses.replace(c, layers=(*c.layers[:3], 20e6))
    assert softer.h_track == softer.track_model.h_track < c.h_track and softer.rho < c.rho
    # the printed values stay as printed; the layers' chain gives them to rounding
    assert CASE_STUDY.h_track == units.tf_per_m_to_n_per_m(8539.6, "paper") and CASE_STUDY.m_track == 426.0
    assert CASE_STUDY.track_model.h_track == pytest.approx(CASE_STUDY.h_track, rel=1e-12)


def test_sleeper_share_bounds_m0():
    rail = presets.RAILS["60E1"].mass.value
    assert build_case(sleeper_share=0.0).m0 == rail
    assert build_case(sleeper_share=1.0).m0 == pytest.approx(rail + 140.0 / 0.6)
    with pytest.raises(ValueError, match=r"sleeper_share \[-\] must be a finite number in \[0, 1\]; got 1.5"):
        build_case(sleeper_share=1.5)


def test_the_track_responds_to_the_choices_as_it_should():
    base = dict(rail="60E1", sleeper="concrete mono-block", pad="medium", ballast="good", subgrade="good")
    h = {p: build_case(**{**base, "pad": p}).h_track for p in ("soft", "medium", "stiff")}
    assert h["soft"] < h["medium"] < h["stiff"]
    rails = [build_case(**{**base, "rail": r}) for r in ("49E1", "54E1", "60E1")]
    assert rails[0].h_track < rails[1].h_track < rails[2].h_track  # h ∝ J^(1/4)
    ballast = [build_case(**{**base, "ballast": b}).natural_period for b in ("good", "fouled", "poor")]
    assert ballast[0] < ballast[1] < ballast[2]  # softer ballast, longer T_n


def test_every_built_case_fits_the_dashboards_sliders():
    from railnb.dashboards import _controls

    sliders = {**_controls.layer_sliders(), **_controls.mass_sliders(), **_controls.stiffness_mass_sliders()}
    for combo in ALL_COMBOS:
        c = build_case(*combo)
        expected = {name: units.n_per_m_to_kn_per_mm(k) for name, k in zip(presets.LAYER_NAMES, c.layers)}
        expected.update(m_nsm=c.m_nsm / 1e3, m0=c.m0, h=units.n_per_m_to_kn_per_mm(c.h_track),
                        m_track=c.m_track / 1e3)
        for name, value in expected.items():
            s = sliders[name]  # the ranges are fixed; the value is the case's
            assert s.min <= value <= s.max, (combo, name, value, s.min, s.max)


def _dashboards():
    """Every dashboard class of the notebooks (conftest's fixtures build them on CASE_STUDY)."""
    from railnb.dashboards.conclusions import ConclusionsDashboard
    from railnb.dashboards.design_map import DesignMapDashboard
    from railnb.dashboards.equation_of_motion import EquationOfMotionDashboard
    from railnb.dashboards.high_speed import HighSpeedDashboard
    from railnb.dashboards.isolated_defect import IsolatedDefectDashboard
    from railnb.dashboards.passage import PassageDashboard
    from railnb.dashboards.random_track import RandomTrackDashboard
    from railnb.dashboards.static_load import StaticLoadDashboard

    return [StaticLoadDashboard, EquationOfMotionDashboard, IsolatedDefectDashboard, HighSpeedDashboard,
            ConclusionsDashboard, PassageDashboard, DesignMapDashboard, RandomTrackDashboard]


@pytest.mark.parametrize("cls", _dashboards(), ids=lambda c: c.__name__)
def test_every_dashboard_starts_from_a_built_case(cls):
    from railnb.dashboards import _controls

    c = build_case("49E1", "timber", "soft", "poor", "poor", "tram")
    d = cls(case=c, cells=120) if cls.__name__ == "DesignMapDashboard" else cls(case=c)
    try:
        v = {name: control.value for name, control in d.controls.items()}
        if "rail_pad" in v:  # the layers and m0 are the case's, and give its track back
            state = _controls.track_state(v, c)
            assert state.rho == pytest.approx(c.rho, rel=1e-9)
            assert state.h_track == pytest.approx(c.h_track, rel=1e-9)
            assert state.m_track == pytest.approx(c.m_track, rel=1e-9)
        if "h" in v:
            assert v["h"] == pytest.approx(units.n_per_m_to_kn_per_mm(c.h_track))
        if "m_nsm" in v:
            assert v["m_nsm"] == pytest.approx(0.4)
    finally:
        plt.close(d.fig)


def test_derived_values_carry_the_weakest_status_of_their_inputs():
    # h_TRACK, m_TRACK and rho come from the layers (illustrative ballast and subgrade among them)
    c = presets.build_case()
    for name in ("h_track", "m_track", "rho"):
        assert c.sources[name].startswith("illustrative: derived"), name
    # with every layer at least secondary, rho is secondary too: pads are (Othman et al.), but the
    # sleeper layer and the ballast are illustrative in every preset, so rho stays illustrative
    statuses = {v.stiffness.status for table in (presets.PADS, presets.BALLASTS, presets.SUBGRADES) for v in table.values()}
    assert "illustrative" in statuses and presets.build_case(pad="stiff").sources["rho"].startswith("illustrative")
