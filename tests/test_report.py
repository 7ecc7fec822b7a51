"""railnb.report: the calculation note and the verdict table hold every number of the assessment."""

import html
import re

import matplotlib.pyplot as plt
import numpy as np
import pytest

from railnb import __version__, design, limits, presets, report
from railnb.assessment import ALLOWABLE, Assessment, Input, assess


@pytest.fixture(scope="module")
def assessment():
    return assess(2.0, 0.002, 250 / 3.6, presets.build_case(vehicle="electric locomotive"), track_class=8,
                         insulated_joint=True, curve=design.ILLUSTRATIVE_CURVE, damping_ratio=0.05)


def test_verdict_table_shows_every_criterion_in_engineering_units_with_its_label(assessment):
    page = report.verdict_table_html(assessment)
    rows = re.findall(r"<tr>(.*?)</tr>", page, flags=re.S)
    assert len(rows) == 1 + len(assessment.criteria)
    for row, c in zip(rows[1:], assessment.criteria):
        assert html.escape(c.name) in row and html.escape(limits.status_label(c.status)) in row
        scale, unit = {"N": (1e-3, "kN"), "m": (1e3, "mm"), "m/s": (3.6, "km/h")}[c.unit]
        for number in (c.value, c.limit, c.margin):
            assert f"{number * scale:.4g}\u2009{unit}" in row
        assert (">pass<" in row) == bool(c.passes) and (">fail<" in row) != bool(c.passes)


def test_calculation_note_has_inputs_equations_sources_results_and_the_version(assessment, tmp_path):
    fig, ax = plt.subplots()
    ax.plot([1, 2], [3, 4])
    path = tmp_path / "a" / "note.html"
    page = report.calculation_note(assessment, path, figure=fig)
    plt.close(fig)
    assert path.read_text(encoding="utf-8") == page
    assert page.startswith("<!DOCTYPE html>") and "<script" not in page and "http" not in page.split("<body>")[1]
    assert f"railnb {__version__}" in page and np.__version__ in page
    for section in ("Results", "Inputs", "Equations used", "Limits: source and status", "Notes"):
        assert f"<h2>{section}</h2>" in page
    for what, formula, where in report.EQUATIONS:
        assert html.escape(formula) in page
    for item in assessment.inputs:
        assert html.escape(item.name) in page and html.escape(str(item.source)) in page
    for c in assessment.criteria:
        assert html.escape(c.source) in page
    for note in assessment.notes:
        assert html.escape(note) in page
    assert "data:image/png;base64," in page
    assert ("not acceptable: fails" in page) == (not assessment.acceptable)
    assert "@media print" in page and "size: A4" in page


def test_the_headline_allowable_sagitta_carries_its_status_label(assessment):
    """The headline's value rests on EN 14363's limit (unsourced): its label stands beside it."""
    page = report.calculation_note(assessment)
    headline = re.search(r"<p>Allowable sagitta at this wavelength and speed:(.*?)</p>", page, flags=re.S).group(1)
    (criterion,) = [c for c in assessment.criteria if c.name == ALLOWABLE]
    assert criterion.status == "unsourced"
    assert html.escape(assessment.allowable.governed_by) in headline
    assert html.escape(limits.status_label(criterion.status)) in headline


def test_calculation_note_refuses_what_is_not_an_assessment():
    with pytest.raises(ValueError, match=r"assessment must be what railnb.assessment.assess returns.*got dict"):
        report.calculation_note({"criteria": ()})


def test_text_from_outside_is_escaped():
    a = assess(10.0, 0.001, 100 / 3.6)
    tricky = Assessment(a.criteria, a.allowable, (*a.inputs, Input("<b>x</b>", "", "<i>", "", "&")),
                               ("<script>alert(1)</script>",))
    page = report.calculation_note(tricky)
    assert "<script>" not in page and "&lt;script&gt;" in page and "&lt;b&gt;x&lt;/b&gt;" in page


def test_compact_table_never_wraps_its_cells_and_keeps_every_label():

    assessment = assess(10.0, 0.010, 300 / 3.6)
    rows = assessment.table()
    page = report.verdict_table_html(assessment, compact=True)
    cells = re.findall(r"<t[dh] style='([^']*)'", page)
    assert cells and all("white-space:nowrap" in style for style in cells)
    assert page.count("<li>") == len(rows)  # one line per criterion under the table
    for row in rows:
        assert html.escape(row["criterion"]) in page and html.escape(row["source"]) in page
    for status in ("secondary", "unsourced"):
        count = sum(row["status"] == status for row in rows)
        assert page.count(html.escape(limits.status_label(status))) == count
    assert sum(row["status"] == "unsourced" for row in rows) >= 3  # EN 14363's limit, the allowable sagitta, D1
