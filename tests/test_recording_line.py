"""The shipped 20 km recording (notebook 11's line): what scripts/recordings.py writes, and what a screening of
it finds."""

import numpy as np
import pytest

pytest.importorskip("pandas")

from railnb import assessment, recording  # noqa: E402
from railnb.recording import shipped as answer_key  # noqa: E402
from scripts import recordings  # noqa: E402  (what wrote the shipped files)


LINE_SPEED = 160.0 / 3.6
LINE_CLASS = 6


def _read(path):
    return recording.read_csv(path, chainage=("km", "m"), left="left level", right="right level")


@pytest.fixture(scope="module")
def shipped():
    return _read(recordings.LINE_FILE)


@pytest.fixture(scope="module")
def screened(shipped):
    return recording.screen(shipped, LINE_SPEED, track_class=LINE_CLASS)


def test_the_shipped_file_is_what_the_script_writes(tmp_path, shipped):
    again = _read(recordings.write_line(tmp_path / "line.csv"))
    assert again.step == shipped.step == answer_key.LINE_STEP
    np.testing.assert_array_equal(again.chainage, shipped.chainage)
    for rail in ("left", "right"):  # the file holds the level to 1 µm
        np.testing.assert_allclose(again.level(rail), shipped.level(rail), rtol=0, atol=1e-9)


def test_the_file_reads_as_the_line_it_was_made_from(shipped):
    line = answer_key.line_20km()
    assert shipped.chainage[0] == 0.0 and shipped.chainage[-1] == pytest.approx(answer_key.LINE_LENGTH - 0.5)
    assert any("revers" in note for note in shipped.notes)  # the file's chainage decreases
    for rail in ("left", "right"):
        np.testing.assert_allclose(shipped.level(rail), line.level(rail), rtol=0, atol=0.6e-6)


def test_every_planted_dip_the_threshold_promises_is_found(screened):
    """The threshold's promise (threshold_text): every dip of 3–25 m whose true utilisation at the line speed
    is ≥ 0.5 is found within a quarter of its wavelength."""
    promised = []
    for centre, lam, alpha, rail in answer_key.LINE_DIPS:
        if not 3.0 <= lam <= 25.0:
            continue
        true = assessment.assess(lam, alpha, LINE_SPEED, track_class=LINE_CLASS,
                                 rails="both" if rail == "both" else "one")
        if true.utilisation >= 0.5:
            promised.append((centre, lam))
    assert len(promised) >= 8  # the line is made to test this
    found = screened.defects["chainage"].to_numpy()
    for centre, lam in promised:
        assert np.min(np.abs(found - centre)) <= 0.25 * lam, (centre, lam)


def test_the_planted_dips_rank_above_the_background(screened):
    table = screened.defects
    planted = np.array([c for c, *_ in answer_key.LINE_DIPS])
    near = np.array([np.min(np.abs(planted - c)) < 2.0 for c in table["chainage"]])
    assert near.sum() >= 20
    # the worst ten are planted dips, and no background feature reaches the worst planted dip's half
    worst = table.sort_values("utilisation", ascending=False).head(10)
    assert all(np.min(np.abs(planted - c)) < 2.0 for c in worst["chainage"])
    assert table["utilisation"][~near].max() < 0.5 * table["utilisation"][near].max()


def test_a_long_dip_in_the_background_is_not_taken_for_a_hump(screened):
    """The 25 m, 22 mm dip at 5520 m: band-passed, its side lobes fit a hump nearly as well as the dip."""
    table = screened.defects
    row = table.iloc[int(np.argmin(np.abs(table["chainage"] - 5520.0)))]
    assert abs(row["chainage"] - 5520.0) < 2.0 and row["sagitta"] == pytest.approx(0.022, rel=0.15)


def test_marks_no_cosine_dip_explains_are_listed_apart(screened):
    """The background's waves the fit cannot call a dip: counted in a note, not judged, and none a planted dip."""
    apart = screened.unexplained
    assert len(apart) > 0 and any(f"{len(apart)} marks" in note for note in screened.notes)
    planted = np.array([c for c, *_ in answer_key.LINE_DIPS])
    assert all(np.min(np.abs(planted - c)) > 2.0 for c in apart["chainage"])
    assert not set(np.round(apart["chainage"], 3)) & set(np.round(screened.defects["chainage"], 3))


def test_the_answer_key_is_the_dips_the_script_planted(tmp_path):
    shipped = recordings.LINE_DIPS_FILE.read_text(encoding="utf-8")
    assert recordings.write_line_dips(tmp_path / "dips.csv").read_text(encoding="utf-8") == shipped
    import pandas as pd

    key = pd.read_csv(recordings.LINE_DIPS_FILE, skiprows=[1])
    assert list(key.columns) == ["chainage", "wavelength", "sagitta", "rail"] and len(key) == len(answer_key.LINE_DIPS)
    assert key.iloc[6].tolist() == [5520.0, 25.0, 0.022, "both"]
