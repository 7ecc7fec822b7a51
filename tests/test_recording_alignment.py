"""railnb.recording.alignment: the chainage offset of one run of a line on another, from the cross-correlation of
their searched signals; on synthetic runs whose location error is known (synthetic(drift=))."""

import numpy as np
import pytest

from railnb.recording import MIN_CORRELATION, Alignment, Recording, align, synthetic


def _noisy(rec, seed, scale):
    """``rec`` with an independent random background of the same spectrum added, ``scale`` times its rms."""
    noise = synthetic(rec.length + rec.step, rec.step, seed=seed, start=float(rec.chainage[0]))
    return Recording.from_arrays(rec.chainage, rec.left + scale * noise.left, rec.right + scale * noise.right)


@pytest.mark.parametrize("step", [0.25, 0.5])
@pytest.mark.parametrize("shift", [-7.3, 0.0, 12.61])
def test_a_known_shift_comes_back_to_a_hundredth_of_a_step(step, shift):
    """s_other = x + e: the offset to add to other's chainage is −e, found between the steps by the parabola."""
    reference = synthetic(1500.0, step, seed=3)
    other = synthetic(1500.0, step, seed=3, drift=(shift, 0.0))
    a = align(reference, other, max_offset=20.0)
    assert isinstance(a, Alignment) and a.window is None and len(a.offsets) == 1
    assert a.offset == pytest.approx(-shift, abs=0.01 * step)
    assert a.correlation == pytest.approx(1.0, abs=5e-3)  # the same line; the parabola's vertex between lags
    assert a.rails == ("left", "right") and "D1" in a.searched
    # the offset maps a feature of other onto the reference's chainage, and back
    assert a.to_reference(700.0 + shift) == pytest.approx(700.0, abs=0.01 * step)
    assert a.from_reference(700.0) == pytest.approx(700.0 + shift, abs=0.01 * step)


def test_a_drift_along_the_line_is_followed_window_by_window():
    """An odometer 3 m ahead at the start that loses 2 ‰ (e = 3 − 0.002 x), then a milepost-like kink where
    the error turns: the offset of each 500 m window is −e at its centroid, within a few centimetres."""
    def error(x):
        return np.interp(x, [0.0, 2000.0, 4000.0], [3.0, -1.0, 2.0])

    reference = synthetic(4000.0, seed=5)
    other = synthetic(4000.0, seed=5, drift=[(0.0, 3.0), (2000.0, -1.0), (4000.0, 2.0)])
    other = _noisy(other, seed=77, scale=0.2)
    a = align(reference, other, max_offset=15.0, window=500.0)
    assert len(a.offsets) == 8 and a.windows.shape == (8, 2) and a.window == 500.0
    np.testing.assert_allclose(a.windows[:-1, 1], 500.0 * np.arange(1, 8))  # at the multiples of the window
    np.testing.assert_allclose(a.offsets, -error(a.chainage), rtol=0, atol=0.06)
    assert np.all(a.correlations > 0.95) and a.correlation == a.correlations.min()
    assert a.offset == pytest.approx(np.median(a.offsets))
    # offset_at interpolates between the windows' centroids, constant beyond them
    mid = 0.5 * (a.chainage[2] + a.chainage[3])
    assert a.offset_at(mid) == pytest.approx(0.5 * (a.offsets[2] + a.offsets[3]))
    assert a.offset_at(0.0) == a.offsets[0] and a.offset_at(1e5) == a.offsets[-1]
    # the other's chainage of a feature maps onto the reference's, where the drift put it (within 0.1 m)
    x = np.array([800.0, 2500.0, 3300.0])
    np.testing.assert_allclose(a.to_reference(x + error(x)), x, rtol=0, atol=0.1)
    np.testing.assert_allclose(a.from_reference(a.to_reference(x)), x, rtol=0, atol=1e-6)


def test_a_second_run_with_another_background_added_still_aligns():
    """The second run is the first, shifted, plus an independent random background as large as the first's:
    half the signal is common, so ρ ≈ 1/√2 — enough to trust, and the offset holds to a few centimetres."""
    reference = synthetic(2000.0, seed=8)
    other = _noisy(synthetic(2000.0, seed=8, drift=(-5.55, 0.0)), seed=88, scale=1.0)
    a = align(reference, other, max_offset=20.0)
    assert a.offset == pytest.approx(5.55, abs=0.05)
    assert 0.55 < a.correlation < 0.85


def test_runs_of_other_steps_starts_lengths_and_gaps_align():
    """The other run at 0.5 m (every other sample of a 0.25 m run), starting 300 m in, ending 200 m early, with
    a 40 m gap: its signal is searched on its own samples, segment by segment, read on the reference's grid."""
    reference = synthetic(2500.0, seed=6)
    full = synthetic(2500.0, seed=6, drift=(2.2, 0.0))
    keep = slice(1200, 9200, 2)  # 300 m … 2300 m at 0.5 m
    chainage, left, right = full.chainage[keep], full.left[keep].copy(), full.right[keep].copy()
    gap = (chainage > 1200.0) & (chainage < 1240.0)
    left[gap] = np.nan
    other = Recording.from_arrays(chainage, left, right)
    assert other.step == 0.5 and len(other.segments) == 2
    a = align(reference, other, max_offset=10.0, window=1000.0)
    np.testing.assert_allclose(a.offsets, -2.2, rtol=0, atol=0.02)
    assert a.windows[0, 0] == pytest.approx(300.0 - 10.0) and a.windows[-1, 1] == pytest.approx(2300.0 - 0.5 + 10.0)
    # and the other way round: the 0.5 m run as the reference
    back = align(other, reference, max_offset=10.0)
    assert back.offset == pytest.approx(2.2, abs=0.02)


def test_a_raw_and_a_band_passed_run_are_searched_in_the_same_signal():
    raw = synthetic(1500.0, seed=4)
    d1 = synthetic(1500.0, seed=4, drift=(1.3, 0.0), measured="D1")
    assert align(raw, d1, max_offset=5.0).offset == pytest.approx(-1.3, abs=0.01)
    chord = synthetic(1500.0, seed=4, measured=("chord", 18.8976))
    with pytest.raises(ValueError, match=r"same signal to be aligned; reference's is longitudinal level in band D1.*"
                                         r"other's the mid-ordinate of a 18.8976 m chord"):
        align(raw, chord)


def test_runs_of_different_track_are_refused_naming_the_window_and_the_threshold():
    """Unrelated backgrounds peak near 0.16 over 500 m windows (module docstring): refused, never guessed."""
    reference = synthetic(2000.0, seed=21)
    stranger = synthetic(2000.0, seed=22)
    with pytest.raises(ValueError, match=r"over reference chainage [\d.]+–[\d.]+ m the correlation of the searched "
                                         r"signals peaks at ρ = 0\.[0-3]\d+ \(offset [-+][\d.]+ m\), below "
                                         r"min_correlation = 0.5: too low to trust.*max_offset = 50 m.*"
                                         r"window = 500 m"):
        align(reference, stranger, window=500.0)
    # one window where the runs differ (the other relaid over 1000-1500 m) is enough to refuse
    other = synthetic(2000.0, seed=21, drift=(1.0, 0.0))
    relaid = (other.chainage >= 1000.0) & (other.chainage < 1500.0)
    left, right = other.left.copy(), other.right.copy()
    left[relaid], right[relaid] = stranger.left[relaid], stranger.right[relaid]
    patched = Recording.from_arrays(other.chainage, left, right)
    with pytest.raises(ValueError, match=r"over reference chainage 1000\.0–1500\.0 m .* below min_correlation"):
        align(reference, patched, max_offset=10.0, window=500.0)
    assert MIN_CORRELATION == 0.5
    # the other windows align: the relaid one alone is refused
    assert align(reference.between(0.0, 1000.0), patched, max_offset=10.0, window=500.0).offset == \
        pytest.approx(-1.0, abs=0.01)


def test_an_offset_beyond_the_search_is_refused_at_the_edge():
    reference = synthetic(1500.0, seed=2)
    other = synthetic(1500.0, seed=2, drift=(20.3, 0.0))
    with pytest.raises(ValueError, match=r"peaks at the edge of the search, offset -20 m \(ρ = 0\.9\d+\): the "
                                         r"offset may lie beyond max_offset = 20 m; pass a larger max_offset"):
        align(reference, other, max_offset=20.0)
    assert align(reference, other, max_offset=25.0).offset == pytest.approx(-20.3, abs=0.01)
    # far beyond, the edge is as unrelated as a stranger: refused for its correlation, and the message says why
    with pytest.raises(ValueError, match=r"below min_correlation = 0.5.*be offset by more than max_offset = 20 m"):
        align(reference, synthetic(1500.0, seed=2, drift=(30.0, 0.0)), max_offset=20.0)


def test_bad_input_names_what_it_got():
    rec = synthetic(600.0, seed=1)
    with pytest.raises(ValueError, match=r"reference must be a railnb.recording.Recording; got dict"):
        align({}, rec)
    with pytest.raises(ValueError, match=r"max_offset \[m\] must be a finite number in \(0, inf\); got -1.0"):
        align(rec, rec, max_offset=-1.0)
    with pytest.raises(ValueError, match=r"window \[m\] must be .*\[100, inf\); got 50.0.*twice over"):
        align(rec, rec, window=50.0)
    with pytest.raises(ValueError, match=r"min_correlation \[-\] must be .*\(0, 1\]; got 1.5"):
        align(rec, rec, min_correlation=1.5)
    left_only = Recording.from_arrays(rec.chainage, left=rec.left)
    right_only = Recording.from_arrays(rec.chainage, right=rec.right)
    with pytest.raises(ValueError, match=r"reference \(left\) and other \(right\) have no rail in common"):
        align(left_only, right_only)
    far = synthetic(600.0, seed=1, start=5000.0)
    with pytest.raises(ValueError, match=r"overlap on 0 m within max_offset = 50 m: too little to align"):
        align(rec, far)


def test_one_offset_cannot_follow_a_stretch_and_says_so():
    """A stretch of 2 ‰ over 4 km moves the offset by 8 m: no single lag lines the runs up, and the refusal says
    to pass a window, which does."""
    reference = synthetic(4000.0, seed=13)
    other = synthetic(4000.0, seed=13, drift=(0.0, 2e-3))
    with pytest.raises(ValueError, match=r"below min_correlation = 0.5.*pass a window \(e.g. 500 m\) to follow"):
        align(reference, other, max_offset=20.0)
    a = align(reference, other, max_offset=20.0, window=500.0)
    np.testing.assert_allclose(a.offsets, -2e-3 * a.chainage, rtol=0, atol=0.05)
