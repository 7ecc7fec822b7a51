"""railnb.recording.synthetic: the generator the recording tests (and notebooks) are built on, tested itself."""

import numpy as np
import pytest
from scipy import integrate

from railnb import _bandpass, irregularity, limits
from railnb.recording import CONTEXT, Dip, measure, synthetic

CHORD_62FT = ("chord", limits.FRA_CHORDS["62 ft"])


def test_the_dips_are_where_they_are_asked_on_the_rails_asked():
    dips = [Dip(100.0, 10.0, 0.01, "left"), (300.5, 4.0, 0.005, "right"), (500.0, 20.0, 0.02)]
    rec = synthetic(700.0, spectrum=None, dips=dips)
    assert rec.step == 0.25 and len(rec) == 2800 and rec.chainage[0] == 0.0 and rec.segments == ((0, 2800),)
    x = rec.chainage
    left = np.where(abs(x - 100.0) < 5.0, 0.005 * (1 + np.cos(2 * np.pi * (x - 100.0) / 10.0)), 0.0) \
        + np.where(abs(x - 500.0) < 10.0, 0.01 * (1 + np.cos(2 * np.pi * (x - 500.0) / 20.0)), 0.0)
    right = np.where(abs(x - 300.5) < 2.0, 0.0025 * (1 + np.cos(2 * np.pi * (x - 300.5) / 4.0)), 0.0) \
        + np.where(abs(x - 500.0) < 10.0, 0.01 * (1 + np.cos(2 * np.pi * (x - 500.0) / 20.0)), 0.0)
    np.testing.assert_allclose(rec.left, left, atol=1e-15)
    np.testing.assert_allclose(rec.right, right, atol=1e-15)
    assert any("3 cosine dips" in n and "300.5 m, λ 4 m, α 5 mm, right" in n for n in rec.notes)
    shifted = synthetic(700.0, spectrum=None, dips=[(1100.0, 10.0, 0.01, "left")], start=1000.0)
    assert shifted.chainage[0] == 1000.0
    np.testing.assert_allclose(shifted.left, rec.left * (abs(x - 100.0) < 5.0), atol=1e-15)


def test_the_same_seed_draws_the_same_background_and_the_rails_are_independent():
    a = synthetic(5000.0, seed=7)
    b = synthetic(5000.0, seed=7)
    c = synthetic(5000.0, seed=8)
    np.testing.assert_array_equal(a.left, b.left)
    np.testing.assert_array_equal(a.right, b.right)
    assert not np.allclose(a.left, c.left)
    assert abs(np.corrcoef(a.left, a.right)[0, 1]) < 0.2  # independent draws (long waves: few of them here)
    assert any("German low disturbance, seed 7" in n for n in a.notes)


def band_variance(spectrum, gain):
    """∫ S(Ω) |H(Ω)|² dΩ over the spectrum's band, for a gain |H|² of Ω [rad/m]."""
    lo, hi = spectrum.band
    omega = np.geomspace(lo, hi, 200_001)
    return integrate.trapezoid(irregularity.spectral_density(omega, spectrum) * gain(omega), omega)


@pytest.mark.parametrize("measured, gain, tolerance", [
    # the raw profile: its variance over the whole draw is the spectrum's to rounding (random phases, fixed
    # amplitudes); over the 20 km kept of the 20.42 km drawn, within sampling error (0.7 % in seeds 3-5)
    ("raw", lambda w: np.ones_like(w), 0.02),
    # D1 squares the filter's response (zero phase); the digital twin at 0.25 m is within a few 1e-3 of it
    ("D1", lambda w: _bandpass.response(w / (2 * np.pi), 3.0, 25.0, 4) ** 2, 0.02),
    # a chord's mid-ordinate of a sinusoid: 1 − cos(Ω L/2), its ends interpolated by cubics
    (CHORD_62FT, lambda w: (1 - np.cos(w * limits.FRA_CHORDS["62 ft"] / 2)) ** 2, 0.02),
])
def test_the_background_has_the_spectrums_variance_seen_through_the_operator(measured, gain, tolerance):
    sp = irregularity.german_spectrum("low")
    rec = synthetic(20_000.0, measured=measured, seed=3)
    expected = band_variance(sp, gain)
    for rail in ("left", "right"):
        assert rec.level(rail).var() == pytest.approx(expected, rel=tolerance)
    if measured == "raw":
        assert expected == pytest.approx(irregularity.profile_variance(sp), rel=1e-6)


@pytest.mark.parametrize("measured", ["D1", "D2", CHORD_62FT, ("D1", _bandpass.Reading(2, "-3 dB", "causal"))])
def test_the_operator_is_applied_to_the_same_profile(measured):
    # the same length, step and seed draw the same profile whatever is measured: measuring the raw recording
    # gives the measured one, except within the operator's memory of the raw recording's ends (where measure
    # mirrors the record and synthetic had the real context)
    dips = [(400.0, 12.0, 0.02, "both"), (900.0, 30.0, 0.02, "left")]
    raw = synthetic(1500.0, dips=dips, seed=5)
    seen = synthetic(1500.0, dips=dips, seed=5, measured=measured)
    assert seen.measured.name == (measured if isinstance(measured, str) else measured[0])
    memory = int(CONTEXT / raw.step)
    for rail in ("left", "right"):
        mine = measure(raw.level(rail), raw.step, measured)
        inner = slice(memory, len(raw) - memory)
        scale = np.abs(seen.level(rail)).max()
        assert np.abs(mine[inner] - seen.level(rail)[inner]).max() <= 1e-3 * scale
        assert np.abs(mine - seen.level(rail)).max() > 1e-6 * scale  # the ends do differ: context matters


def test_a_step_coarser_than_the_spectrums_waves_leaves_them_out_and_says_so():
    rec = synthetic(2000.0, step=0.3048, seed=1)  # 1 ft, the German spectrum's band reaches 0.5 m
    assert rec.step == 0.3048
    assert any("waves shorter than two steps" in n for n in rec.notes)


def test_what_synthetic_refuses():
    with pytest.raises(ValueError, match=r"dips\[0\] must be \(chainage \[m\], wavelength \[m\], sagitta \[m\], "
                                         r"rail\)"):
        synthetic(100.0, dips=[(1.0,)])
    with pytest.raises(ValueError, match=r"dips\[1\]\.rail must be 'left', 'right' or 'both'; got 'middle'"):
        synthetic(100.0, dips=[(10.0, 5.0, 0.01), (20.0, 5.0, 0.01, "middle")])
    with pytest.raises(ValueError, match=r"dips\[0\]\.sagitta \[m\] must be a finite number in \[0, inf\)"):
        synthetic(100.0, dips=[(10.0, 5.0, -0.01)])
    with pytest.raises(ValueError, match=r"spectrum must be a railnb.irregularity.Spectrum"):
        synthetic(100.0, spectrum="cobblestones")
    with pytest.raises(ValueError, match=r"length \[m\] must be a finite number in \(0, inf\)"):
        synthetic(0.0)
    with pytest.raises(ValueError, match=r"step \[m\] must be below 1\.5"):
        synthetic(100.0, step=2.0, spectrum=None, measured="D1")


def test_a_drift_moves_the_line_in_the_file_not_the_line_itself():
    """s = x + e(x): the same background and dips, seen at the file's chainage of their true place."""
    plain = synthetic(2000.0, seed=4, dips=[(700.0, 10.0, 0.01, "left")])
    shifted = synthetic(2000.0, seed=4, dips=[(700.0, 10.0, 0.01, "left")], drift=(3.0, 0.0))
    # a whole number of steps (12): the same samples, exactly (the Fourier interpolation at its nodes)
    np.testing.assert_allclose(shifted.left[12:], plain.left[:-12], rtol=0, atol=1e-15)
    np.testing.assert_allclose(shifted.right[12:], plain.right[:-12], rtol=0, atol=1e-15)
    assert any("location drift" in n and "e(x) = 3 m + 0 (x - 0 m)" in n for n in shifted.notes)
    # a fraction of a step: the background read between samples matches the cosines' sum (a finer read)
    from railnb.recording.synthetic import _periodic_read

    sp = irregularity.german_spectrum("low")  # its waves down to two steps, as synthetic draws them
    eta = irregularity.random_profile(sp, 1000.0, 0.25, seed=1, band=(sp.band[0], np.pi / 0.25 * (1 - 1e-9))).eta
    where = np.linspace(0.0, 999.0, 3001) + 0.1
    np.testing.assert_allclose(_periodic_read(eta, 0.25, where), _periodic_read(eta, 0.25, where, up=64),
                               rtol=0, atol=1e-4 * eta.std())


def test_a_stretch_and_a_table_of_errors_put_each_dip_where_they_say():
    dips = [(500.0, 12.0, 0.01, "both"), (1500.0, 12.0, 0.01, "both")]
    stretched = synthetic(2000.0, spectrum=None, dips=dips, drift=(-2.0, 2e-3), start=100.0)
    for c in (500.0, 1500.0):
        s = c - 2.0 + 2e-3 * (c - 100.0)
        near = np.abs(stretched.chainage - s) < 8.0
        centre = np.sum(stretched.chainage[near] * stretched.left[near]) / np.sum(stretched.left[near])
        assert centre == pytest.approx(s, abs=1e-3)  # the sampled dip's centroid, to 1e-3 m
        width = np.ptp(stretched.chainage[near][stretched.left[near] > 0])  # λ (1 + r), to a step
        assert width == pytest.approx(12.0 * (1 + 2e-3), abs=0.5)
    table = synthetic(2000.0, spectrum=None, dips=dips, drift=[(0.0, 0.0), (1000.0, 4.0)])
    for c, e in ((500.0, 2.0), (1500.0, 4.0)):  # linear between the rows, constant beyond
        near = np.abs(table.chainage - c - e) < 8.0
        centre = np.sum(table.chainage[near] * table.left[near]) / np.sum(table.left[near])
        assert centre == pytest.approx(c + e, abs=1e-3)


def test_a_drift_that_is_not_one_says_so():
    with pytest.raises(ValueError, match=r"drift\[1\] \(stretch r\) \[-\] must be .*\(-0.5, 0.5\); got 0.7"):
        synthetic(500.0, drift=(0.0, 0.7))
    with pytest.raises(ValueError, match=r"drift must be a pair \(offset e0 \[m\], stretch r \[-\]\) or rows"):
        synthetic(500.0, drift=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"true chainages x_k \[m\] must increase"):
        synthetic(500.0, drift=[(100.0, 0.0), (50.0, 1.0)])
    with pytest.raises(ValueError, match=r"keep the file's chainage increasing .* between x = 0 and 10 m"):
        synthetic(500.0, drift=[(0.0, 0.0), (10.0, -20.0)])
