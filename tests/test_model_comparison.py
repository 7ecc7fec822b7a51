"""Tests of railnb.model_comparison: where the paper's 1-DOF model holds against the beam model.

The paper's contact force comes from railnb.defect.passage through the formula of the
module docstring; it is checked here against an independent solve_ivp of the same
1-DOF model. The beam model's increments are measured from the same run on a perfect
rail (the sleeper-passing ripple, which the paper's model lacks, taken out) unless a
test is about that ripple.
"""

import math
import os

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from railnb import interaction, model_comparison
from railnb.presets import CASE_STUDY

Q = CASE_STUDY.Q


@pytest.fixture(scope="module")
def one_dof(case_track, wheel):
    return model_comparison.equivalent_one_dof(case_track, wheel)


def _increments(case_track, wheel, one_dof, speed, wavelength, sagitta):
    res = interaction.run(case_track, wheel, speed, interaction.cosine_dip(wavelength, sagitta))
    ref = interaction.run(case_track, wheel, speed, interaction.flat(wavelength), time_step=res.time_step)
    w = (res.s >= 0) & (res.s <= wavelength + 3.0)
    beam = (res.contact_force - ref.contact_force)[w]
    paper = model_comparison.one_dof_contact_force(one_dof, speed, wavelength, sagitta, res.s[w])
    return res.s[w], beam, paper, res


def test_equivalent_one_dof_is_the_paper_case(one_dof):
    assert one_dof.h_track == pytest.approx(CASE_STUDY.h_track, rel=1e-9)
    assert one_dof.m_track == pytest.approx(CASE_STUDY.m_track, rel=1e-9)
    assert one_dof.natural_period == pytest.approx(CASE_STUDY.natural_period, rel=1e-9)
    assert 0.05 < one_dof.damping_ratio < 0.4


@pytest.mark.parametrize("zeta", [0.0, 0.17])
def test_one_dof_contact_force_against_solve_ivp(one_dof, zeta):
    """The formula with defect.passage against a direct integration of
    m_T z̈ + Γż + hz = P, m_N (z̈ + η̈) = −P."""
    d = one_dof._replace(damping_ratio=zeta)
    V, lam, a = 40.0, 8.0, 5e-3
    M = d.m_nsm + d.m_track
    gamma = 2 * zeta * math.sqrt(d.h_track * M)
    w1 = 2 * math.pi * V / lam

    def eta_dd(t):
        return a / 2 * w1**2 * math.cos(w1 * t) if t * V <= lam else 0.0

    def rhs(t, y):
        z, v = y
        return [v, (-d.h_track * z - gamma * v - d.m_nsm * eta_dd(t)) / M]

    t = np.linspace(0, (lam + 4.0) / V, 3001)
    sol = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-11, atol=1e-15, max_step=1e-3)
    z, v = sol.y
    acc = np.array([rhs(ti, yi)[1] for ti, yi in zip(t, sol.y.T)])
    P_ivp = d.h_track * z + gamma * v + d.m_track * acc
    P = model_comparison.one_dof_contact_force(d, V, lam, a, t * V)
    np.testing.assert_allclose(P, P_ivp, atol=1e-7 * abs(P_ivp).max())
    # the force into the track, h·z + Γż: P less what accelerates the track mass
    F = model_comparison.one_dof_track_force(d, V, lam, a, t * V)
    np.testing.assert_allclose(F, d.h_track * z + gamma * v, atol=1e-7 * abs(P_ivp).max())
    np.testing.assert_allclose(P - F, d.m_track * acc, atol=1e-7 * abs(P_ivp).max())
    assert (model_comparison.one_dof_track_force(d, V, lam, a, [-1.0, -1e-9]) == 0).all()


@pytest.mark.parametrize("speed_kmh, wavelength", [(100, 10.0), (160, 20.0)])
def test_long_dip_at_moderate_speed_agrees_with_the_paper(case_track, wheel, one_dof, speed_kmh,
                                                          wavelength):
    """λ ≥ 10 m at 100–160 km/h (n = 10–28): the peak increment of the contact force of
    the beam model and of the paper's model agree within 3 % (measured: 0.3–0.4 %).
    Why: the dip's frequency V/λ (3–2 Hz) is far below every resonance the beam model
    adds (wheel on track ~39 Hz, sleeper ~100 Hz, contact and pinned–pinned ~1 kHz), so
    both reduce to the unsprung mass following the dip on h_TRACK; their differences
    (the Hertz spring in series, the distributed rail mass, the sleepers' own motion)
    only show in the short transients where the dip's curvature starts and stops."""
    s, beam, paper, _ = _increments(case_track, wheel, one_dof, speed_kmh / 3.6, wavelength, 1e-2)
    assert beam.max() == pytest.approx(paper.max(), rel=0.03)
    assert beam.min() == pytest.approx(paper.min(), rel=0.10)  # the start's jump: see above
    middle = (s > wavelength / 4) & (s < wavelength)
    assert abs(beam - paper)[middle].max() < 0.03 * abs(paper).max()


def test_short_wavelength_at_high_speed_parts(case_track, wheel, one_dof):
    """λ = 1 m at 300 km/h (n = 0.47): the dip's frequency (83 Hz) reaches the track's
    and the contact's dynamics; the paper's model underestimates the peak by > 20 %."""
    _, beam, paper, _ = _increments(case_track, wheel, one_dof, 300 / 3.6, 1.0, 2e-4)
    assert paper.max() < 0.8 * beam.max()


def test_high_speed_parts(case_track, wheel):
    """The paper's 5.35 m dip: exact at its 300 km/h (n = 2.5), 6 % low at 500 km/h,
    where the dip's start and end excite the track as a short defect would."""
    at_300 = model_comparison.increment_ratio(case_track, wheel, 300 / 3.6, 5.35, 1e-3)
    at_500 = model_comparison.increment_ratio(case_track, wheel, 500 / 3.6, 5.35, 1e-3)
    assert at_300 == pytest.approx(1.0, abs=0.02)
    assert at_500 < 0.95


def test_sleeper_passing_is_what_the_paper_cannot_show(case_track, wheel, one_dof):
    """On a perfect rail the paper's model has P = Q; the beam model's contact force
    ripples at V/ℓ. On a long shallow dip the ripple outweighs the defect, and measured
    from Q the paper's increment is less than half the beam model's."""
    flat = interaction.run(case_track, wheel, 100 / 3.6, interaction.flat(3.0))
    paper_flat = model_comparison.one_dof_contact_force(one_dof, 100 / 3.6, 3.0, 0.0, flat.s)
    assert (paper_flat == 0).all()
    ripple = flat.contact_force - Q
    assert ripple.max() > 500.0 and ripple.min() < -500.0
    # dominant frequency = sleeper passing
    spectrum = abs(np.fft.rfft(ripple - ripple.mean()))
    f = np.fft.rfftfreq(ripple.size, flat.time_step)
    assert f[spectrum.argmax()] == pytest.approx(flat.speed / case_track.spacing, rel=0.05)
    ratio = model_comparison.increment_ratio(case_track, wheel, 100 / 3.6, 20.0, 1e-2,
                                             reference="static")
    assert ratio < 0.5


def test_contact_loss_is_what_the_paper_cannot_show(case_track, wheel, one_dof):
    """A deep, short dip at speed: the paper's contact force goes below −Q (the rail
    would have to pull the wheel down); the beam model's wheel flies, P = 0, and lands
    with several times Q."""
    V, lam, a = 300 / 3.6, 1.0, 8e-3
    res = interaction.run(case_track, wheel, V, interaction.cosine_dip(lam, a))
    paper = model_comparison.one_dof_contact_force(one_dof, V, lam, a, res.s)
    assert (Q + paper).min() < -Q
    assert res.lost_contact.any() and res.contact_force.min() == 0.0
    assert max(res.landing_forces) > 3 * Q


def test_increment_map_local_processes_equal_serial(case_track, wheel):
    speeds, lams = [300 / 3.6], [5.35, 12.0]
    serial = model_comparison.increment_map(case_track, wheel, speeds, lams, 1e-3, max_workers=1)
    seen = []
    parallel = model_comparison.increment_map(case_track, wheel, speeds, lams, 1e-3, max_workers=2,
                                              progress=lambda done, total: seen.append((done, total)))
    np.testing.assert_allclose(parallel, serial, rtol=1e-9)
    assert serial.shape == (2, 1) and np.isfinite(serial).all()  # rows: wavelengths, columns: speeds
    assert seen[-1] == (2, 2)
    assert serial[0, 0] == pytest.approx(
        model_comparison.increment_ratio(case_track, wheel, 300 / 3.6, 5.35, 1e-3))


def test_increment_map_on_a_dask_cluster(case_track, wheel):
    """The same code path on a dask.distributed LocalCluster (the optional extra)."""
    from dask import distributed  # an optional extra of railnb, pinned in environment.txt

    speeds, lams = [300 / 3.6], [5.35, 12.0]
    serial = model_comparison.increment_map(case_track, wheel, speeds, lams, 1e-3, max_workers=1)
    environ = dict(os.environ)  # the cluster leaves OPENBLAS_NUM_THREADS=1 and others set here
    try:
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, \
                distributed.Client(cluster) as client:
            on_cluster = model_comparison.increment_map(case_track, wheel, speeds, lams, 1e-3,
                                                        client=client)
    finally:  # for the processes later tests start
        os.environ.clear()
        os.environ.update(environ)
    np.testing.assert_allclose(on_cluster, serial, rtol=1e-9)  # other processes' BLAS threads


def test_increment_map_marks_refused_cells(case_track, wheel):
    out = model_comparison.increment_map(case_track, wheel, [30.0, 900.0], [10.0], 1e-3, max_workers=1)
    assert np.isfinite(out[0, 0]) and np.isnan(out[0, 1])  # out[wavelength, speed]


def test_bad_input(case_track, wheel):
    with pytest.raises(ValueError, match=r"speeds \[m/s\] must be a finite number in \(0, inf\); got -1\.0"):
        model_comparison.increment_map(case_track, wheel, [-1.0], [10.0], 1e-3)
    with pytest.raises(ValueError, match=r"reference must be 'flat' or 'static'"):
        model_comparison.increment_ratio(case_track, wheel, 30.0, 10.0, 1e-3, reference="zero")
    with pytest.raises(TypeError):
        model_comparison.equivalent_one_dof("track", wheel)
    with pytest.raises(ValueError, match=r"wavelength \[m\] must be a finite number in \(0, inf\)"):
        model_comparison.one_dof_track_force(model_comparison.equivalent_one_dof(case_track, wheel),
                                             30.0, 0.0, 1e-3, [0.0])
    for sagitta_zero in (lambda: model_comparison.increment_ratio(case_track, wheel, 83.3, 5.35, 0.0),
                         lambda: model_comparison.increment_map(case_track, wheel, [83.3], [5.35], 0.0)):
        with pytest.raises(ValueError, match=r"sagitta \[m\] must be a finite number in \(0, 0\.5\]; "
                                             r"got 0\.0\. A ratio .* needs a dip"):
            sagitta_zero()
    with pytest.raises(ValueError, match=r"sagitta \[m\]"):
        model_comparison.one_dof_contact_force(model_comparison.equivalent_one_dof(case_track, wheel),
                                               30.0, 10.0, -1.0, [0.0])


def test_the_shipped_map_says_where_the_paper_model_holds():
    # the border the verdict reads (railnb.assessment): every cell above it within ±10 %
    from railnb import units

    data = model_comparison.read_increment_map()
    border = model_comparison.paper_model_border()
    one = model_comparison.equivalent_one_dof(*model_comparison._map_track_and_wheel(data))
    n = data.wavelength[:, None] / (units.kmh_to_ms(data.speed_kmh)[None, :] * one.natural_period)
    assert np.all(np.abs(data.ratio[n > border.frequency_ratio] - 1) <= 0.1)
    assert np.any(np.abs(data.ratio[n >= border.frequency_ratio] - 1) > 0.1)
    assert border.lowest_ratio == pytest.approx(np.nanmin(data.ratio)) and border.lowest_ratio < 0.7
    assert model_comparison.paper_model_border(tolerance=0.2).frequency_ratio < border.frequency_ratio


# --- changing one part of the paper's model; the joint and the sleepers -----------------------------------


def test_with_track_mass_keeps_h_and_the_damper(one_dof):
    """Another m_TRACK, the same h_TRACK and Γ = 2ζ√(hM): T_n and ζ follow; the same mass changes nothing."""
    same = model_comparison.with_track_mass(one_dof, one_dof.m_track)
    np.testing.assert_allclose(same, one_dof, rtol=1e-14)
    half = model_comparison.with_track_mass(one_dof, one_dof.m_track / 2)
    assert (half.h_track, half.m_nsm) == (one_dof.h_track, one_dof.m_nsm)
    assert half.damping == pytest.approx(one_dof.damping, rel=1e-14)
    M = one_dof.m_nsm + one_dof.m_track / 2
    assert half.natural_period == pytest.approx(2 * math.pi * math.sqrt(M / one_dof.h_track), rel=1e-14)
    assert one_dof.damping == pytest.approx(2 * one_dof.damping_ratio * math.sqrt(
        one_dof.h_track * (one_dof.m_nsm + one_dof.m_track)), rel=1e-14)
    with pytest.raises(ValueError, match=r"^m_track \[kg\]"):
        model_comparison.with_track_mass(one_dof, -1.0)


def test_increment_ratio_takes_another_paper_model(case_track, wheel, one_dof):
    """The paper's model passed in is the one set beside the beam model: the default is
    equivalent_one_dof, and its peak scales the ratio exactly as it scales the paper's peak."""
    V, lam = 300 / 3.6, 1.45
    plain = model_comparison.increment_ratio(case_track, wheel, V, lam, 1e-3)
    assert model_comparison.increment_ratio(case_track, wheel, V, lam, 1e-3, one_dof=one_dof) == plain
    lighter = model_comparison.with_track_mass(one_dof, 0.75 * one_dof.m_track)
    s = np.linspace(0.0, lam + 3.0, 20001)
    gain = (model_comparison.one_dof_contact_force(lighter, V, lam, 1e-3, s).max()
            / model_comparison.one_dof_contact_force(one_dof, V, lam, 1e-3, s).max())
    ratio = model_comparison.increment_ratio(case_track, wheel, V, lam, 1e-3, one_dof=lighter)
    assert ratio / plain == pytest.approx(gain, rel=1e-3)
    assert round(plain, 3) == 0.726 and 0.83 < ratio < 0.85  # notebook 09's worst dip, ¾ of m_TRACK
    with pytest.raises(TypeError, match="one_dof must be a OneDof"):
        model_comparison.increment_ratio(case_track, wheel, V, lam, 1e-3, one_dof=(1, 2, 3))


def test_joint_peaks_reads_the_windows_and_refuses_a_short_record():
    t = np.linspace(-1e-3, 15e-3, 16001)
    f = np.where(t > 0, 20e3 * np.sin(2 * np.pi * t / 1.2e-3) * np.exp(-t / 0.5e-3)
                 + 10e3 * np.sin(np.pi * np.minimum(t, 12e-3) / 12e-3), 0.0)
    p = model_comparison.joint_peaks(t, f, 25.7e-3)
    inside = (t >= 0) & (t <= 0.5e-3)
    assert p.p1 == f[inside].max() and p.p1_time == t[inside][np.argmax(f[inside])]
    late = (t > 25.7e-3 / 8) & (t <= 25.7e-3 / 2)
    assert p.p2 == f[late].max() and p.p2_time == pytest.approx(6e-3, abs=2e-6)
    assert p.first_peak_time == p.p1_time and p.ringing < p.p2
    with pytest.raises(ValueError, match=r"time \[s\] must cover the window of P2"):
        model_comparison.joint_peaks(t[t < 3e-3], f[t < 3e-3], 25.7e-3)
    with pytest.raises(ValueError, match=r"time \[s\] and increment \[N\] must be 1-D"):
        model_comparison.joint_peaks(t, f[:-1], 25.7e-3)


def test_sleeper_ripple_is_at_the_sleeper_passing_frequency(case_track, wheel):
    """At 300 km/h the wheel on a perfect rail is shaken at V/ℓ = 139 Hz, by 1.87 kN peak to peak
    (notebook 09); the paper's model has P = Q there."""
    r = model_comparison.sleeper_ripple(case_track, wheel, 300 / 3.6)
    assert r.passing_frequency == pytest.approx(300 / 3.6 / case_track.spacing)
    assert r.strongest_frequency == pytest.approx(r.passing_frequency, rel=0.1)
    assert round(r.peak_to_peak / 1e3, 2) == 1.87 and r.peak_to_peak == np.ptp(r.contact_force)
    assert r.s[0] == pytest.approx(-0.6) and r.s[-1] == pytest.approx(3.0, abs=1e-3)
