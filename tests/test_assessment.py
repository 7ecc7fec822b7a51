"""railnb.assessment: the allowable sagitta of a wheel-force limit, and every criterion of one dip."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from railnb import assessment, defect, design, limits, loads, model_comparison, presets, shock_spectrum, track

KMH = 1 / 3.6


# -- the allowable sagitta of a wheel-force limit --------------------------------------------------

CS = presets.CASE_STUDY
TRAM = presets.build_case(vehicle="tram")
FREIGHT = presets.build_case(rail="54E1", sleeper="timber", pad="soft", ballast="fouled", subgrade="poor",
                             vehicle="22.5 t freight wagon")


def track_of(case):
    return case.Q, case.h_track, case.m_nsm, case.m_track


def brute_allowable(lam, V, Q, h, m_nsm, m_track, limit, semi=0.0, zeta=0.0, force="contact"):
    """Bisection on α of a dense sampling of the passage: the largest α for which the sampled
    Q + Q_I + α·(force increment) of the outer wheel stays ≤ the limit and the inner wheel's
    Q − Q_I + α·P ≥ 0 everywhere."""
    M = m_nsm + m_track
    n = lam / (V * 2 * np.pi * np.sqrt(M / h))
    r, scale = m_nsm / M, h * m_nsm / M
    on = np.linspace(0.0, 1.0, 20001)  # the defect, μ = 1 included (taken on it)
    after = 1.0 + np.linspace(0.0, 3.0 / n, 30001)[1:]  # three free periods: the ringing's crests
    mu = np.concatenate([on, after])
    P = scale * defect.contact_force(mu, n, r, zeta)
    X = P if force == "contact" else scale * defect.track_force(mu, n, zeta)

    def ok(alpha):
        return np.all(Q + semi + alpha * X <= limit) and np.all(Q - semi + alpha * P >= 0.0)

    lo, hi = 0.0, 1e-4
    while ok(hi):
        lo, hi = hi, 2 * hi
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


BRUTE_CASES = [
    # (case, λ [m], V [km/h], ζ, force, I [m]): force governed, lift-off governed, damped, into the track
    (CS, 10.0, 300.0, 0.0, "contact", 0.0),
    (CS, 2.0, 300.0, 0.0, "contact", 0.0),
    (CS, 5.35, 250.0, 0.1, "contact", 0.1),
    (TRAM, 1.0, 80.0, 0.0, "contact", 0.0),
    (TRAM, 3.0, 60.0, 0.05, "contact", 0.0),
    (FREIGHT, 8.0, 120.0, 0.0, "track", 0.1),
    (FREIGHT, 1.5, 100.0, 0.2, "track", 0.0),
]


@pytest.mark.parametrize("case, lam, v_kmh, zeta, force, cant", BRUTE_CASES)
def test_allowable_sagitta_equals_bisection_on_a_dense_sampling_of_the_passage(case, lam, v_kmh, zeta, force, cant):
    V = v_kmh * KMH
    Q, h, m_nsm, m_track = track_of(case)
    semi = float(loads.semi_static_load(Q, cant, 1.8, 1.5))
    limit = limits.wheel_force_limit(V, Q).value
    a = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, limit, semi, zeta, force, reading="unfiltered")
    brute = brute_allowable(lam, V, Q, h, m_nsm, m_track, limit, semi, zeta, force)
    # the sampled extremes are never beyond the exact ones: the brute force allows as much or a
    # little more, by the sampling's error
    assert a.sagitta <= brute * (1 + 1e-9)
    assert brute == pytest.approx(a.sagitta, rel=2e-5)
    assert a.sagitta == min(a.force_limited, a.lift_off) and a.force == force


def test_lift_off_governs_where_it_comes_first_and_both_candidates_are_returned():
    V = 80 * KMH
    Q, h, m_nsm, m_track = track_of(TRAM)
    a = assessment.allowable_sagitta(1.0, V, Q, h, m_nsm, m_track, limits.wheel_force_limit(V, Q))
    assert a.governed_by == "lift-off" and a.sagitta == a.lift_off < a.force_limited
    b = assessment.allowable_sagitta(10.0, 300 * KMH, *track_of(CS)[:1], *track_of(CS)[1:], 170e3)
    assert b.governed_by == "force limit" and b.sagitta == b.force_limited < b.lift_off
    # the lift-off sagitta is design's contact-loss sagitta, and it does not depend on the limit
    for lam, v in ((1.0, V), (4.0, 40 * KMH)):
        loss = design.contact_loss_sagitta(v, lam, Q, h, m_nsm, m_track)
        for limit in (40e3, 125e3, 1e6):
            assert assessment.allowable_sagitta(lam, v, Q, h, m_nsm, m_track, limit).lift_off == pytest.approx(
                loss, rel=1e-12)


def test_allowable_sagitta_puts_the_force_exactly_at_the_limit():
    V, lam = 250 * KMH, 7.0
    Q, h, m_nsm, m_track = track_of(CS)
    M = m_nsm + m_track
    limit = limits.wheel_force_limit(V, Q).value
    for force in ("contact", "track"):
        a = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, limit, force=force, damping_ratio=0.05,
                                         reading="unfiltered")
        assert a.governed_by == "force limit"
        n = lam / (V * track.natural_period(h, m_nsm, m_track))
        peak = shock_spectrum.force_spectrum(n, 0.05, m_nsm / M, force).overall_max
        assert Q + a.sagitta * h * m_nsm / M * peak == pytest.approx(limit, rel=1e-12)
        assert a.increment_per_sagitta == pytest.approx(h * m_nsm / M * peak, rel=1e-12)



@settings(max_examples=40, deadline=None)
@given(lam=st.floats(1.0, 70.0), v_kmh=st.floats(20.0, 300.0), low=st.floats(0.0, 3e5), extra=st.floats(0.0, 2e5),
       k=st.floats(0.1, 10.0), zeta=st.sampled_from([0.0, 0.05]))
def test_allowable_sagitta_is_monotone_in_the_limit_and_scales_with_the_loads(lam, v_kmh, low, extra, k, zeta):
    V = v_kmh * KMH
    Q, h, m_nsm, m_track = track_of(CS)
    a = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, low, damping_ratio=zeta)
    b = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, low + extra, damping_ratio=zeta)
    assert b.sagitta >= a.sagitta and b.force_limited >= a.force_limited and b.lift_off == a.lift_off
    if low <= Q:
        assert a.sagitta == 0.0 and a.governed_by == "static loads"
    else:  # the room above the static load, linear in α
        assert a.force_limited == pytest.approx((low - Q) / a.increment_per_sagitta, rel=1e-12)
    # every load and the limit k times larger: every sagitta k times larger
    c = assessment.allowable_sagitta(lam, V, k * Q, h, m_nsm, m_track, k * (low + extra), damping_ratio=zeta)
    for x, y in zip(c[:3], b[:3]):
        assert x == pytest.approx(k * y, rel=1e-12)
    assert c.governed_by == b.governed_by or np.isclose(b.force_limited, b.lift_off, rtol=1e-9)


def test_allowable_sagitta_broadcasts_and_returns_text_per_point():
    lam = np.array([1.0, 5.0, 30.0])[:, None]
    V = np.array([40.0, 120.0, 200.0, 300.0]) * KMH
    Q, h, m_nsm, m_track = track_of(TRAM)
    a = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, limits.wheel_force_limit(V, Q))
    assert all(np.shape(v) == (3, 4) for v in (*a[:3], a.governed_by, a.increment_per_sagitta))
    assert set(np.unique(a.governed_by)) <= set(assessment.GOVERNED_BY)
    for i in range(3):
        for j in range(4):
            one = assessment.allowable_sagitta(lam[i, 0], V[j], Q, h, m_nsm, m_track,
                                           limits.wheel_force_limit(V[j], Q))
            assert one.sagitta == pytest.approx(a.sagitta[i, j], rel=1e-12)
            assert one.governed_by == a.governed_by[i, j] and isinstance(one.governed_by, str)
    # Q_I from a curve: less room for the force on the outer wheel, less static load to lose on
    # the inner one: both sagittas fall
    semi = assessment.allowable_sagitta(5.0, 120 * KMH, Q, h, m_nsm, m_track, 125e3, semi_static_load=10e3)
    flat = assessment.allowable_sagitta(5.0, 120 * KMH, Q, h, m_nsm, m_track, 125e3)
    assert semi.force_limited < flat.force_limited and semi.lift_off < flat.lift_off
    assert semi.lift_off == pytest.approx(flat.lift_off * (Q - 10e3) / Q, rel=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    ({"force": "wheel"}, r"force must be 'contact'.*'track'.*got 'wheel'"),
    ({"force_limit": -1.0}, r"force_limit \[N\] must be .*\[0, inf\); got -1.0"),
    ({"damping_ratio": 1.0}, r"damping_ratio \[-\] .*\[0, 1\); got 1.0"),
    ({"wavelength": 400.0, "speed": 5.0}, r"wavelength/\(speed\*T_n\) \[-\] must be at most 1000.*model's domain"),
    ({"speed": 0.0}, r"speed \[m/s\] must be .*\(0, inf\); got 0.0"),
    ({"m_nsm": 0.0}, r"m_nsm \[kg\]"),
])
def test_allowable_sagitta_refuses_bad_input_with_what_it_accepts(kwargs, match):
    args = {"wavelength": 10.0, "speed": 50.0, "Q": CS.Q, "h": CS.h_track, "m_nsm": CS.m_nsm,
            "m_track": CS.m_track, "force_limit": 170e3, **kwargs}
    with pytest.raises(ValueError, match=match):
        assessment.allowable_sagitta(**args)


def test_allowable_sagitta_curves_are_the_pointwise_function_and_cover_the_range():
    V = np.array([40.0, 120.0, 230.0, 300.0]) * KMH
    for case, zeta, force in ((CS, 0.0, "contact"), (FREIGHT, 0.1, "track")):
        Q, h, m_nsm, m_track = track_of(case)
        lim = limits.wheel_force_limit(V, Q)
        k = assessment.allowable_sagitta_curves(V, Q, h, m_nsm, m_track, lim, 5e3, zeta, force, (1.0, 70.0),
                                            (20 * KMH, 300 * KMH))
        assert k.wavelength.shape == k.sagitta.shape == (4, k.frequency_ratio.size)
        np.testing.assert_allclose(np.diff(np.log(k.frequency_ratio)), np.log(1.05), rtol=1e-12)
        inside = np.isfinite(k.sagitta)
        assert np.all((k.wavelength[inside] >= 1.0 - 1e-9) & (k.wavelength[inside] <= 70.0 + 1e-9))
        assert np.all(~inside | (k.governed_by != "")) and np.all(inside | (k.governed_by == ""))
        for j in range(4):
            row = inside[j]
            lam = k.wavelength[j, row]
            assert lam.min() < 1.05 and lam.max() > 70.0 / 1.05  # the range is covered
            one = assessment.allowable_sagitta(lam, V[j], Q, h, m_nsm, m_track, lim.value[j], 5e3, zeta, force)
            np.testing.assert_allclose(k.sagitta[j, row], one.sagitta, rtol=1e-9)
            np.testing.assert_allclose(k.lift_off[j, row], one.lift_off, rtol=1e-9)
            assert list(k.governed_by[j, row]) == list(one.governed_by)


def test_allowable_sagitta_curves_keep_the_spectrum_for_a_track_and_check_their_ranges():
    V = np.array([80.0, 160.0]) * KMH
    args = (CS.Q, CS.h_track, CS.m_nsm, CS.m_track, 170e3)
    assessment._grid_increments.cache_clear()
    a = assessment.allowable_sagitta_curves(V, *args, speed_range=(20 * KMH, 300 * KMH))
    b = assessment.allowable_sagitta_curves(V * 1.5, *args, speed_range=(20 * KMH, 300 * KMH))
    info = assessment._grid_increments.cache_info()
    assert info.misses == 1 and info.hits == 1  # another line speed, the same track: no new spectrum
    np.testing.assert_array_equal(a.frequency_ratio, b.frequency_ratio)
    np.testing.assert_allclose(b.wavelength, 1.5 * a.wavelength, rtol=1e-12)
    with pytest.raises(ValueError, match=r"speed_range \[m/s\] must hold every speed"):
        assessment.allowable_sagitta_curves(V, *args, speed_range=(30 * KMH, 100 * KMH))
    with pytest.raises(ValueError, match=r"wavelength_range \[m\] must satisfy 0 < shortest < longest"):
        assessment.allowable_sagitta_curves(V, *args, wavelength_range=(5.0, 1.0))
    with pytest.raises(ValueError, match=r"speed \[m/s\] must be 1-D"):
        assessment.allowable_sagitta_curves(np.ones((2, 2)), *args)


# -- assess: one defect, every criterion ------------------------------------------------------------


def test_assess_lists_every_criterion_with_value_limit_margin_verdict_and_source():
    a = assessment.assess(10.0, 0.010, 300 * KMH, track_class=9, insulated_joint=True)
    names = [c.name for c in a.criteria]
    assert names[:4] == [assessment.WHEEL_FORCE, assessment.LIFT_OFF, assessment.ALLOWABLE, "EN 13848-5 D1 immediate action limit"]
    # FRA's chords, and crosslevel for a dip in one rail (the default at a joint), the class speed
    assert len(names) == 4 + 3 + 2 + 1 + 1 and names[-1].startswith("Bane NOR")
    assert names[-2].startswith(assessment.CLASS_SPEED)
    for c in a.criteria:
        assert c.status in limits.CRITERION_STATUSES and c.source and c.applies_to
        assert c.margin == pytest.approx(c.limit - c.value, abs=1e-12)
        assert c.passes == (c.value <= c.limit)
    rows = a.table()
    assert all(r["label"] == limits.status_label(r["status"]) for r in rows)
    assert all("check against the standard" in r["label"] for r in rows if r["status"] in ("secondary", "unsourced"))
    assert {r["status"] for r in rows} == {"verified", "unsourced", "model"}
    assert all(r["level"] for r in rows)
    # the numbers are the functions'
    Q, h, m_nsm, m_track = track_of(CS)
    limit = limits.wheel_force_limit(300 * KMH, Q)
    allowed = assessment.allowable_sagitta(10.0, 300 * KMH, Q, h, m_nsm, m_track, limit)
    for field in ("sagitta", "force_limited", "lift_off", "increment_per_sagitta"):
        assert getattr(a.allowable, field) == pytest.approx(getattr(allowed, field), rel=1e-12)
    assert a.allowable.governed_by == allowed.governed_by
    wheel = a.criterion(assessment.WHEEL_FORCE)
    assert wheel.value == pytest.approx(Q + 0.010 * allowed.increment_per_sagitta, rel=1e-12)
    assert wheel.limit == limit.value and wheel.unit == "N" and wheel.status == "unsourced"
    lift = a.criterion(assessment.LIFT_OFF)
    assert lift.limit == Q and lift.value == pytest.approx(Q * 0.010 / allowed.lift_off, rel=1e-12)
    assert lift.status == "model"
    d1 = a.criterion("EN 13848-5")
    assert d1.value == pytest.approx(limits.d1_mean_to_peak(10.0, 0.010, convention="strictest"))
    assert d1.status == "unsourced" and "railnb's reading of the filter" in d1.reading
    assert a.value("frequency ratio") == pytest.approx(10.0 / (300 * KMH * CS.natural_period))


def test_assess_flips_at_the_allowable_sagitta_and_at_lift_off():
    for case, lam, v_kmh in ((CS, 10.0, 300.0), (TRAM, 1.0, 80.0), (FREIGHT, 6.0, 120.0)):
        V = v_kmh * KMH
        allowed = assessment.assess(lam, 0.001, V, case).allowable
        below = assessment.assess(lam, 0.999 * allowed.sagitta, V, case)
        above = assessment.assess(lam, 1.001 * allowed.sagitta, V, case)
        assert below.criterion(assessment.ALLOWABLE).passes and not above.criterion(assessment.ALLOWABLE).passes
        governs = assessment.WHEEL_FORCE if allowed.governed_by == "force limit" else assessment.LIFT_OFF
        assert below.criterion(governs).passes and not above.criterion(governs).passes
        lifted = assessment.assess(lam, 1.001 * allowed.lift_off, V, case)
        assert not lifted.criterion(assessment.LIFT_OFF).passes and not lifted.acceptable
        assert any("lifts off" in note for note in lifted.notes)
        assert not any("lifts off" in note for note in below.notes)
        assert below.criterion(assessment.ALLOWABLE).status == (
            "unsourced" if allowed.governed_by == "force limit" else "model")


def test_assess_vehicle_replaces_the_cases_and_a_curve_adds_q_i():
    own = assessment.assess(5.0, 0.004, 120 * KMH, TRAM)
    swapped = assessment.assess(5.0, 0.004, 120 * KMH, presets.build_case(), vehicle="tram")
    assert [c.value for c in own.criteria] == pytest.approx([c.value for c in swapped.criteria], rel=1e-12)
    assert own.value("vehicle") == "tram" and own.value("static wheel load") == presets.VEHICLES["tram"].Q.value
    curved = assessment.assess(5.0, 0.004, 120 * KMH, TRAM, curve=design.ILLUSTRATIVE_CURVE)
    semi = float(loads.semi_static_load(TRAM.Q, **design.ILLUSTRATIVE_CURVE))
    assert curved.value("semi-static load") == pytest.approx(semi)
    assert curved.criterion(assessment.WHEEL_FORCE).value == pytest.approx(
        own.criterion(assessment.WHEEL_FORCE).value + semi, rel=1e-12)
    # lift-off on the inner wheel, which has Q − Q_I to lose
    assert curved.criterion(assessment.LIFT_OFF).limit == pytest.approx(TRAM.Q - semi)
    assert curved.criterion(assessment.LIFT_OFF).wheel.startswith("inner wheel")
    assert curved.criterion(assessment.WHEEL_FORCE).wheel.startswith("outer wheel")


@pytest.mark.parametrize("kwargs, match", [
    ({"vehicle": "bus"}, r"vehicle must be None.*'high-speed trainset'.*'tram'; got 'bus'"),
    ({"track_class": 10}, r"track_class must be an FRA track class, one of 1, 2, 3, 4, 5.*got 10"),
    ({"track_class": "5"}, r"track_class must be an FRA track class.*got '5'"),
    ({"speed": 320 * KMH}, r"speed \[m/s\] must be a finite number in \(0, 83.3+\d*\]; got 88.8.*300 km/h"),
    ({"speed": 0.0}, r"speed \[m/s\] .*got 0.0"),
    ({"sagitta": -0.001}, r"sagitta \[m\] .*got -0.001.*a bump is beyond the model"),
    ({"wavelength": 600.0}, r"wavelength \[m\] must be a finite number in \(0, 500\]; got 600.0"),
    ({"wavelength": 400.0, "speed": 5.0}, r"wavelength/\(speed\*T_n\) \[-\] must be at most 1000"),
    ({"case": {"h_track": 1e8}}, r"case must be railnb.presets.CASE_STUDY or a railnb.presets.build_case"),
    ({"curve": {"cant_deficiency": 0.1}}, r"curve must be None .*keys \('cant_deficiency', 'h_cg', 'gauge'\)"),
    ({"curve": {"cant_deficiency": 0.5, "h_cg": 3.0, "gauge": 1.5}}, r"Q_I = .* reaches the static wheel load"),
    ({"damping_ratio": 1.5}, r"damping_ratio \[-\] .*got 1.5"),
])
def test_assess_refuses_bad_input_naming_what_it_got_and_accepts(kwargs, match):
    args = {"wavelength": 10.0, "sagitta": 0.005, "speed": 200 * KMH, **kwargs}
    with pytest.raises(ValueError, match=match):
        assessment.assess(**args)


def test_unknown_preset_names_what_is_accepted():
    with pytest.raises(ValueError, match=r"rail must be one of '49E1', '54E1', '60E1'; got 'UIC54'"):
        assessment.assess(10.0, 0.005, 50.0, presets.build_case(rail="UIC54"))


# -- issue 23: the right wheel, the model that holds, the standards as written --------------------------

TRAINSET = presets.build_case()  # the acceptability dashboard's default track and vehicle


@pytest.mark.parametrize("cant, old, inner", [(0.10, 7.30, 5.28), (0.15, 7.80, 4.78)])
def test_lift_off_is_checked_on_the_inner_wheel_in_a_curve(cant, old, inner):
    # the case: a tram, a 1 m dip at 80 km/h; railnb allowed the outer wheel's lift-off
    V, curve = 80 * KMH, {**design.ILLUSTRATIVE_CURVE, "cant_deficiency": cant}
    a = assessment.assess(1.0, 0.001, V, TRAM, curve=curve)
    assert round(a.allowable.lift_off * 1e3, 2) == inner and a.allowable.governed_by == "lift-off"
    semi = float(loads.semi_static_load(TRAM.Q, cant, 1.8, 1.5))
    outer_lift = a.allowable.lift_off * (TRAM.Q + semi) / (TRAM.Q - semi)
    assert round(outer_lift * 1e3, 2) == old  # what railnb allowed before: the outer wheel's
    # cant deficiency now lowers the allowable dip: it never raises it
    straight = assessment.assess(1.0, 0.001, V, TRAM).allowable
    assert a.allowable.sagitta < straight.sagitta
    assert not assessment.assess(1.0, 1.01 * a.allowable.lift_off, V, TRAM, curve=curve).acceptable


def test_auto_uses_the_beam_model_where_the_paper_model_does_not_hold():
    # the case: the trainset at 300 km/h over a 1 m dip (n = 0.57)
    V = 300 * KMH
    paper = assessment.assess(1.0, 0.90e-3, V, TRAINSET, model="paper")
    auto = assessment.assess(1.0, 0.90e-3, V, TRAINSET)
    assert paper.acceptable and not auto.acceptable
    assert paper.model == "paper" and auto.model == "beam"
    assert "does not hold here" in paper.criterion(assessment.WHEEL_FORCE).model  # the caveat
    assert "does not hold" in auto.criterion(assessment.WHEEL_FORCE).model and auto.notes[0].startswith("Forces from")
    force = auto.criterion(assessment.WHEEL_FORCE)
    assert 190e3 < force.value < 200e3 and force.limit == 170e3  # 196 kN against 170 kN
    # the beam model's allowable sagitta: a root-find on the beam model, where its force is the limit
    allowed = auto.allowable
    assert allowed.model == "beam" and 0.66e-3 < allowed.sagitta < 0.72e-3 and allowed.governed_by == "force limit"
    at = assessment._beam_passage(TRAINSET, TRAINSET.Q, TRAINSET.m_nsm, V, 1.0, allowed.force_limited)
    assert max(at.peak, at.peak_filtered) == pytest.approx(170e3, rel=2e-3)
    assert assessment.assess(1.0, 0.99 * allowed.sagitta, V, TRAINSET).acceptable
    # where the paper's model holds, auto is the paper's model
    long = assessment.assess(10.0, 0.005, V, TRAINSET)
    assert long.model == "paper" and long.value("frequency ratio") >= assessment.PAPER_MODEL_FROM_N


def test_the_border_of_auto_has_a_margin_over_the_map():
    border = model_comparison.paper_model_border()
    assert 1.25 * border.frequency_ratio <= assessment.PAPER_MODEL_FROM_N
    # notebook 09's exercise 1: the locomotive's wheel at n = 1.51 is outside ±10 % after all
    assert assessment.PAPER_MODEL_FROM_N > 1.51
    with pytest.raises(ValueError, match=r"model must be one of \('auto', 'paper', 'beam'\).*got 'fem'"):
        assessment.assess(10.0, 0.005, 50.0, model="fem")


def test_the_beam_model_judges_lift_off_by_its_own_flight():
    V = 300 * KMH
    flying = assessment.assess(1.0, 3e-3, V, TRAINSET, model="beam")
    lift = flying.criterion(assessment.LIFT_OFF)
    assert not lift.passes and any("leaves the rail" in note for note in flying.notes)
    assert flying.allowable.lift_off < 3e-3
    assert not assessment._beam_passage(TRAINSET, TRAINSET.Q, TRAINSET.m_nsm, V, 1.0,
                                        0.99 * flying.allowable.lift_off).lost
    assert assessment._beam_passage(TRAINSET, TRAINSET.Q, TRAINSET.m_nsm, V, 1.0, flying.allowable.lift_off).lost


def test_the_stricter_reading_of_en14363_is_compared_and_named():
    # a damped track near n = 5: the 20 Hz low-pass overshoots the unfiltered peak
    Q, h, m_nsm, m_track = track_of(CS)
    V = 100 * KMH
    lam = 5.0 * V * CS.natural_period
    kwargs = dict(damping_ratio=0.2)
    unfiltered = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, 200e3, reading="unfiltered", **kwargs)
    filtered = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, 200e3, reading="filtered", **kwargs)
    strictest = assessment.allowable_sagitta(lam, V, Q, h, m_nsm, m_track, 200e3, **kwargs)
    assert filtered.force_limited < unfiltered.force_limited  # the low-passed peak is the higher here
    assert strictest.force_limited == filtered.force_limited and strictest.reading == "filtered"
    a = assessment.assess(lam, 0.01, V, damping_ratio=0.2)
    force = a.criterion(assessment.WHEEL_FORCE)
    assert "low-passed at 20 Hz" in force.reading and "stricter" in force.reading
    # and where the unfiltered peak is the higher one (most places), that is compared
    b = assessment.assess(10.0, 0.01, 300 * KMH)
    assert b.allowable.reading == "unfiltered" and b.criterion(assessment.WHEEL_FORCE).reading.startswith(
        "the unfiltered peak of the single event: the stricter")
    with pytest.raises(ValueError, match=r"force_reading must be one of \('strictest', 'unfiltered', 'filtered'\)"):
        assessment.assess(10.0, 0.01, 50.0, force_reading="peak")


def test_the_low_pass_overshoot_stays_within_the_bound_a_speed_scan_relies_on():
    worst = 0.0
    for zeta in (0.0, 0.05, 0.2, 0.5):
        for r in (0.4, 0.7, 1.0):
            for c in (0.25, 0.5, 1.0):
                n = np.geomspace(0.3, 60.0, 40)
                top = shock_spectrum.force_spectrum(n, zeta, r).overall_max
                low_passed = shock_spectrum.lowpassed_force_extremes(n, zeta, r, c)[0]
                worst = max(worst, float(np.max(low_passed / top)))
    assert 1.05 < worst < assessment.LOWPASS_OVERSHOOT


def test_fra_as_its_text_reads_in_the_verdict():
    # a dip in one rail (the default at a joint) is held to crosslevel
    one = assessment.assess(40.0, 0.046, 60 * KMH, track_class=4, insulated_joint=True)
    assert one.value("dip in") == "one rail"
    assert not one.criterion("49 CFR 213.63 class 4, crosslevel on tangent").passes
    both = assessment.assess(40.0, 0.046, 60 * KMH, track_class=4)
    assert all(c.passes for c in both.criteria if c.name.startswith("49 CFR 213.63"))
    # the curve's cant deficiency above 5 in: 213.63(b)'s 1 in on the 62-ft chord of class 5
    curve = {**design.ILLUSTRATIVE_CURVE, "cant_deficiency": 0.14}
    high = assessment.assess(10.0, 0.028, 120 * KMH, track_class=5, curve=curve)
    assert high.criterion("49 CFR 213.63 class 5, 62 ft chord").limit == pytest.approx(0.0254)
    # the class's maximum speed: freight at 100 km/h on class 4 (60 mph) fails
    freight = assessment.assess(5.0, 0.002, 100 * KMH, presets.build_case(vehicle="22.5 t freight wagon"),
                                track_class=4, traffic="freight")
    speed = freight.criterion(assessment.CLASS_SPEED)
    assert not speed.passes and speed.limit == pytest.approx(60 * 0.44704) and freight.failing == (speed.name,)


def test_every_criterion_has_its_own_allowable_sagitta_and_the_utilisation_is_the_largest():
    for alpha in (0.012, 0.03):
        a = assessment.assess(20.0, alpha, 160 * KMH, track_class=6)
        for c in a.criteria:
            if np.isfinite(c.allowable_sagitta):
                at = assessment.assess(20.0, c.allowable_sagitta * (1 + 1e-6), 160 * KMH, track_class=6)
                assert not at.criterion(c.name).passes
        governing = a.governing
        assert a.utilisation == pytest.approx(alpha / governing.allowable_sagitta)
        assert (a.utilisation <= 1) == a.acceptable
    # a speed above the class's is no matter of the dip's depth: it fails the verdict, not the utilisation
    fast = assessment.assess(20.0, 0.012, 250 * KMH, track_class=6)
    assert fast.utilisation < 1 and fast.failing == (fast.criterion(assessment.CLASS_SPEED).name,)


def test_allowable_speed_is_the_speed_up_to_which_every_criterion_passes():
    s = assessment.allowable_speed(5.0, 0.012)
    assert s.governed_by == assessment._DYNAMICS
    assert assessment.assess(5.0, 0.012, s.speed).acceptable
    assert not assessment.assess(5.0, 0.012, s.speed + 0.2 * KMH).acceptable
    grid = np.arange(5.0, s.speed / KMH, 7.0) * KMH
    assert all(assessment.assess(5.0, 0.012, v).acceptable for v in grid)
    # the assessment carries it
    assert assessment.assess(5.0, 0.012, 200 * KMH).allowable_speed.speed == s.speed


def test_allowable_speed_of_the_geometry_bands_and_fra_reclassification():
    # D1: 12 mm at 20 m (strictest reading) fails 230-300 km/h's 16 mm? its band's top
    lam, alpha = 20.0, 0.045
    d1 = float(limits.d1_mean_to_peak(lam, alpha, convention="strictest"))
    s = assessment.allowable_speed(lam, alpha)
    expected = max((r.speed_band[1] for r in limits.LIMITS if r.rule == "EN 13848-5" and r.value >= d1), default=0.0)
    assert s.limits[limits.D1_CRITERION] == pytest.approx(expected)
    # FRA: reclassified to the highest class whose limits the dip meets (213.9(b))
    f = assessment.allowable_speed(40.0, 0.046, track_class=4, rails="one")
    assert limits.highest_fra_class(40.0, 0.046, 4, rails="one") == 2
    assert f.speed == pytest.approx(limits.fra_class_speed(2).value) and "213.9(b)" in f.governed_by
    assert any("reclassified from class 4 to class 2" in note for note in f.notes)


def test_allowable_speed_reports_a_window_above_it_not_offers_it():
    # a 3 m dip of 4 mm on the trainset's track: the force fails near 250 km/h and passes again
    # a little faster, where the beam model takes over
    s = assessment.allowable_speed(3.0, 0.004, TRAINSET)
    assert s.windows and all(a > s.speed for a, _ in s.windows)
    assert any("pass again" in note for note in s.notes)
    a, b = s.windows[0]
    assert assessment.assess(3.0, 0.004, 0.5 * (a + b), TRAINSET).acceptable


def test_the_spectrum_table_a_speed_scan_reads_is_within_its_band():
    # the table's log-log interpolation against the exact spectrum, between its nodes
    rng = np.random.default_rng(5)
    for zeta, r in ((0.0, 0.7), (0.1, 0.5), (0.3, 1.0)):
        n = np.exp(rng.uniform(np.log(0.02), np.log(900.0), 400))
        top, low = assessment._from_table(n, zeta, r)
        exact = shock_spectrum.force_spectrum(n, zeta, r)
        assert np.max(np.abs(top / exact.overall_max - 1)) < 0.01 <= 0.5 * assessment._TABLE_BAND
        assert np.max(np.abs(low / exact.overall_min - 1)) < 0.01


def test_a_speed_scan_through_the_table_gives_the_exact_scan_s_speed():
    # the table only decides speeds far from a limit: the allowable speed is the exact one's
    for lam, alpha, zeta in ((5.0, 0.012, 0.0), (8.0, 0.02, 0.1), (2.5, 0.003, 0.05)):
        fast = assessment.allowable_speed(lam, alpha, damping_ratio=zeta, model="paper")
        band = assessment._TABLE_BAND
        try:
            assessment._TABLE_BAND = np.inf  # every speed evaluated exactly
            exact = assessment.allowable_speed(lam, alpha, damping_ratio=zeta, model="paper")
        finally:
            assessment._TABLE_BAND = band
        assert fast.speed == exact.speed and fast.governed_by == exact.governed_by
