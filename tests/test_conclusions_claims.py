"""Notebook 05's answers, checked here: what its "Predict, then drag" answers say, computed with railnb.

These asserts were notebook 05's answer cell (4 k characters); they live here so the notebook stays a
notebook. Each test also finds its sentence in the notebook's own text, so that the answer and the
check cannot drift apart unnoticed.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from railnb import defect, design, dynamics, track, units
from railnb.dashboards.conclusions import SPEEDS_KMH, ConclusionsDashboard

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "05_conclusions.ipynb"
KMH = np.arange(20.0, 401.0)  # 1 km/h apart, the speeds the answers scan


def answers_text():
    """The notebook's Markdown, joined (its answers are folded <details> blocks)."""
    cells = json.loads(NOTEBOOK.read_text(encoding="utf-8"))["cells"]
    return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


def says(*phrases):
    text = " ".join(answers_text().split())
    for phrase in phrases:
        assert " ".join(phrase.split()) in text, f"notebook 05 no longer says {phrase!r}"


def intervals(x, mask):
    "The runs of x where mask is True, as (first, last) pairs (notebook 05's helper)."
    edges = np.r_[0, np.flatnonzero(np.diff(mask.astype(np.int8))) + 1, mask.size]
    return [(float(x[a]), float(x[b - 1])) for a, b in zip(edges[:-1], edges[1:]) if mask[a]]


@pytest.fixture(scope="module")
def probe():
    return ConclusionsDashboard()


@pytest.fixture(scope="module")
def n_grid():
    """Notebook 05's grid of n over every n the sliders reach, fine where the trends turn."""
    longest = design.track_properties([20e6, 200e6, 10e6 / 4, 5e6 / 4], 3000.0, m0=1000.0).natural_period
    n_lo = 1.0 / (units.kmh_to_ms(400.0) * longest)
    return np.r_[np.arange(n_lo, 10.0, 2e-4), np.geomspace(10.0, defect.N_MAX, 4000)]


def test_answer_1_each_solid_curve_peaks_at_its_tracks_defect_resonance_speed(probe):
    probe.set(wavelength=1.5, speed=300.0, m_nsm=1.0)
    v_star = [h["resonance"] for h in probe.at_speed()]
    peaks = [SPEEDS_KMH[np.argmax(c["load"])] for c in probe.curves()]
    assert [round(v) for v in v_star] == [243, 315, 398] and all(abs(p - v) < 1.6 for p, v in zip(peaks, v_star))
    ts_soft = probe.tracks()[0]
    c_soft = dynamics.peak_contact_force_increment(units.kmh_to_ms(KMH), 1.5, 1e-3, ts_soft.h_track, ts_soft.m_nsm,
                                                   ts_soft.m_track)
    top_c = KMH[np.argmax(c_soft)]
    low_c = KMH[np.argmin(np.where(KMH > top_c, c_soft, np.inf))]
    assert top_c == 186 and low_c == 328 and np.all(np.diff(c_soft[KMH >= low_c]) > 0)
    assert [bool(c["contact"][-1] < c["contact"][-2]) for c in probe.curves()] == [False, True, True]
    says("243 km/h (softer), 315 km/h (as set), 398 km/h (stiffer)",
         "tops out at 186 km/h, falls to 328 km/h and then grows again",
         "on the two stiffer tracks it is still falling at 400 km/h")


def test_answer_2_the_track_acceleration_against_the_v2_guide(probe, n_grid):
    def growth(lam):
        probe.set(wavelength=lam, speed=100.0)
        slow = probe.at_speed()[1]
        probe.set(speed=400.0)
        fast = probe.at_speed()[1]
        return fast["accel"] / slow["accel"], slow["n"], fast["n"]

    g5, g20 = growth(5.35), growth(20.0)
    assert round(g5[0]) == 28 and round(g5[1], 1) == 7.5 and round(g5[2], 1) == 1.9
    assert round(g20[0], 1) == 16.6 and round(g20[1]) == 28 and round(g20[2]) == 7
    n = n_grid
    slope = 2 - np.gradient(np.log(defect.peak_acceleration_factor(n)[0]), np.log(n))  # d ln|z''|max / d ln V
    steep = np.argmax(np.where(n < 10, slope, 0))
    assert round(slope[steep], 1) == 4.4 and round(n[steep], 2) == 1.67
    says("grows × 28 from 100 to 400 km/h, more than V²'s × 16: n falls from 7.5 to 1.9",
         "steepest near n ≈ 1.67, where it grows like V^4.4", "At 20 m (n from 28 to 7) it grows × 16.6")


def test_answer_3_the_order_of_the_three_tracks(probe):
    probe.set(speed=300.0, wavelength=5.35, m_nsm=1.0)
    h5 = probe.at_speed()
    probe.set(wavelength=1.5)
    h15 = probe.at_speed()

    def fmt3(hs, k, s=1.0):
        return [float(f"{s * h[k]:.3g}") for h in hs]

    assert fmt3(h5, "n") == [1.93, 2.5, 3.16] and fmt3(h5, "z", 1e3) == [0.244, 0.122, 0.069]
    assert fmt3(h5, "load") == [11.6, 9.29, 8.02] and fmt3(h5, "contact") == [9.16, 7.61, 6.69]
    assert fmt3(h15, "n") == [0.541, 0.701, 0.885] and [round(1e3 * h["z"], 2) for h in h15] == [0.93, 1.03, 0.97]
    assert [round(h["load"]) for h in h15] == [44, 78, 113]
    assert h15[0]["contact"] < h15[1]["contact"] < h15[2]["contact"]
    assert not (h15[0]["z"] > h15[1]["z"] > h15[2]["z"])
    says("(n = 1.93, 2.50, 3.16)", "z_max 0.244 > 0.122 > 0.069 mm", "F_max/Q 11.6 > 9.29 > 8.02 %",
         "P_max/Q 9.16 > 7.61 > 6.69 %", "(n = 0.541, 0.701, 0.885)", "F_max/Q 44 < 78 < 113 %", "(0.93, 1.03, 0.97 mm")


def test_answer_4_where_more_unsprung_mass_lowers_a_curve(probe, n_grid):
    def falls_with_mass(lam):
        "Per track and curve, the speeds (1 km/h apart) where m_NSM = 2 t gives less than 1 t."
        probe.set(wavelength=lam, m_nsm=1.0)
        V = units.kmh_to_ms(KMH)
        out = {}
        for i, ts in enumerate(probe.tracks()):
            curves = []
            for m in (1000.0, 2000.0):
                n_ = dynamics.frequency_ratio(V, lam, track.natural_period(ts.h_track, m, ts.m_track))
                curves.append({
                    "load": dynamics.peak_track_force_increment(V, lam, 1e-3, ts.h_track, m, ts.m_track),
                    "contact": dynamics.peak_contact_force_increment(V, lam, 1e-3, ts.h_track, m, ts.m_track),
                    "accel": m / (m + ts.m_track) * V**2 * defect.peak_acceleration_factor(n_)[0],  # ∝ |z''|max
                })
            out.update({(i, k): intervals(KMH, curves[1][k] < curves[0][k]) for k in curves[0]})
        return out

    f5, f20, f15 = falls_with_mass(5.35), falls_with_mass(20.0), falls_with_mass(1.5)
    assert not any(f5.values()) and not any(f20.values())
    assert f15[(0, "load")] == [(289.0, 400.0)] and f15[(1, "load")] == [(357.0, 400.0)] and not f15[(2, "load")]
    assert f15[(0, "contact")] == [(303.0, 400.0)] and f15[(1, "contact")] == [(392.0, 400.0)] and not f15[(2, "contact")]
    assert [f15[(i, "accel")] for i in range(3)] == [[(191.0, 380.0)], [(235.0, 400.0)], [(285.0, 400.0)]]
    n = n_grid
    assert abs(n[np.argmax(defect.peak_acceleration_factor(n)[0])] - 1) < 1e-3  # |f|max peaks at n = 1
    says("from 289 km/h on the softer track and from 357 km/h on the track as set",
         "the contact force from 303 and 392 km/h", "from 191 km/h (softer, up to 380 km/h), 235 and 285 km/h",
         "(|f|max peaks at n = 1)")
