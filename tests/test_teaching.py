"""railnb.teaching: the notebooks' helpers, and the glossary shipped as package data."""

import tomllib
from importlib import resources
from pathlib import Path

from railnb import teaching

ROOT = Path(__file__).resolve().parents[1]


def test_the_glossary_is_package_data_read_from_the_package():
    shipped = resources.files("railnb").joinpath("data", "glossary.md")
    assert teaching.GLOSSARY == Path(str(shipped)).resolve()
    assert teaching.GLOSSARY.is_relative_to(Path(teaching.__file__).resolve().parent)  # not the repository's docs/
    package_data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"][
        "package-data"]["railnb"]
    assert "data/*.md" in package_data
    text = shipped.read_text(encoding="utf-8")
    assert teaching.glossary(demote=0).data == text
    assert teaching.glossary().data.startswith("## Glossary: one symbol, one meaning")


def test_docs_points_to_the_one_glossary():
    """One source of truth: docs/glossary.md is a pointer, not a second copy."""
    pointer = (ROOT / "docs" / "glossary.md").read_text(encoding="utf-8")
    assert "railnb/data/glossary.md" in pointer and len(pointer.splitlines()) < 10
    assert "| symbol" not in pointer.lower()


def test_answer_folds_and_tables_render():
    assert teaching.answer("It falls.", "Solution").data.startswith("<details><summary><b>Solution</b>")
    assert teaching.table_1_html().count("<tr>") == 9
    assert teaching.errata_html(["fourth-root"]).count("<tr>") == 2
