"""The repository keeps its promises: README's commands are the ones CI runs, its examples run."""

import ast
import doctest
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def bash_blocks(text):
    return [b.strip() for b in re.findall(r"```bash\n(.*?)```", text, flags=re.S)]


def test_readme_has_two_commands_and_ci_runs_the_test_one():
    blocks = bash_blocks(README)
    assert len(blocks) >= 2
    run, test = blocks[0], blocks[1]
    assert "jupyter lab notebooks/00_map.ipynb" in run
    assert test.endswith("python -m pytest")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert test in ci.splitlines(), "CI must run README's test command verbatim"


def test_readme_python_examples_run():
    examples = "\n".join(re.findall(r"```python\n(.*?)```", README, flags=re.S))
    parser = doctest.DocTestParser()
    test = parser.get_doctest(examples, {}, "README", "README.md", 0)
    assert test.examples, "README shows no example"
    runner = doctest.DocTestRunner()
    runner.run(test)
    assert runner.failures == 0


def test_readme_picture_exists():
    for path in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README):
        assert (ROOT / path).is_file(), path


def test_notebooks_are_committed_without_outputs_and_keep_their_kernel():
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        assert nb["metadata"]["kernelspec"]["name"] == "python3", path.name
        for cell in nb["cells"]:
            if cell["cell_type"] == "code":
                assert not cell.get("outputs"), f"{path.name} has stored outputs"
                assert cell.get("execution_count") is None, f"{path.name} has execution counts"


#: The first line of a hidden code cell says which of the three it is (notebooks/00_map.ipynb,
#: "How the notebooks check themselves").
HIDDEN_KINDS = ("# Guard:", "# Answer", "# Solution")


def _asserts(source):
    """Does a cell's code assert (an assert statement, or a call of numpy.testing's assert_*)?"""
    code = "\n".join("pass" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines())
    for node in ast.walk(ast.parse(code)):
        if isinstance(node, ast.Assert):
            return True
        if isinstance(node, ast.Call):
            name = getattr(node.func, "attr", getattr(node.func, "id", ""))
            if name.startswith("assert"):
                return True
    return False


def test_notebooks_assert_their_sentences_in_hidden_guard_cells():
    """One convention in every notebook: a code cell that asserts is hidden and names itself on its
    first line (# Guard: …, # Answer …, # Solution …); a hidden code cell is one of those; a guard is hidden."""
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for cell in nb["cells"]:
            if cell["cell_type"] != "code":
                continue
            source = "".join(cell["source"])
            hidden = cell.get("metadata", {}).get("jupyter", {}).get("source_hidden", False)
            first = source.splitlines()[0] if source else ""
            where = f"{path.name}, cell {cell.get('id')} ({first[:60]!r})"
            if _asserts(source):
                assert hidden, f"{where} asserts but is not hidden"
            if hidden:
                assert first.startswith(HIDDEN_KINDS), f"{where} is hidden but does not say it is a {HIDDEN_KINDS}"
            if first.startswith("# Guard"):
                assert hidden, f"{where} is a guard but not hidden"



#: The longest first line of a hidden cell: JupyterLab shows it, unwrapped, in the cell's place.
#: 116 characters overflowed the notebook by 7 px at 1366 x 768 with the file browser open.
HIDDEN_FIRST_LINE = 100


def test_a_hidden_cells_first_line_fits_a_laptops_notebook():
    """What JupyterLab shows of a hidden cell is its first line, on one line: longer than
    :data:`HIDDEN_FIRST_LINE` it makes the notebook scroll sideways on a laptop with the file
    browser open (code lines themselves wrap: jupyter-config/ sets ``lineWrap``)."""
    long = []
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            if cell.get("metadata", {}).get("jupyter", {}).get("source_hidden", False):
                first = "".join(cell["source"]).split("\n")[0]
                if len(first) > HIDDEN_FIRST_LINE:
                    long.append(f"{path.name}: {len(first)} characters: {first[:60]!r}…")
    assert not long, "\n".join(long)

def test_environment_is_pinned():
    """Every requirement is pinned, but railnb itself (-e .) and the folders of this repository
    that it installs as packages (./jupyter-config), which are versioned with it."""
    lines = [line.split("#")[0].strip() for line in (ROOT / "environment.txt").read_text().splitlines()]
    local = [line for line in lines if line.startswith("./")]
    assert all((ROOT / line / "pyproject.toml").is_file() for line in local), local
    reqs = [line for line in lines if line and not line.startswith("-e") and line not in local]
    assert reqs and all("==" in r for r in reqs), reqs
    names = {r.split("==")[0].lower() for r in reqs}
    assert {"numpy", "scipy", "matplotlib", "ipywidgets", "ipympl", "jupyterlab", "nbval", "pytest",
            "hypothesis"} <= names


def test_ci_tests_the_floors_of_pyproject_after_the_readme_command():
    """pyproject.toml's floors are true only while CI installs and tests them (.ci/floors.py)."""
    import importlib.util
    import tomllib

    lines = [line.strip() for line in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()]
    test = bash_blocks(README)[1]
    assert "python .ci/floors.py" in lines and lines.index("python .ci/floors.py") > lines.index(test)
    spec = importlib.util.spec_from_file_location("floors", ROOT / ".ci" / "floors.py")
    floors = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(floors)
    oldest = floors.floors()
    assert set(oldest) == {"numpy", "scipy", "pandas", "matplotlib", "ipywidgets", "ipympl", "anywidget"}
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    declared = (project["dependencies"] + project["optional-dependencies"]["notebooks"]
                + project["optional-dependencies"]["recordings"])
    for name, version in oldest.items():
        assert f"{name}>={version}" in declared
        assert f"{name} {version}" in README, f"README does not say the floor {name} {version}"
    assert set(floors.pins()) == {"pytest", "hypothesis"}


def test_nothing_cites_the_project_notes_that_are_not_in_the_repository():
    """A reader of railnb cannot open the project's notes folder: sources are cited as themselves."""
    notes = "shared" + "/"
    for folder in ("railnb", "tests", "docs", "notebooks", "scripts", "benchmarks"):
        for path in (ROOT / folder).rglob("*"):
            if path.suffix in (".py", ".md", ".ipynb") and path.is_file():
                assert notes not in path.read_text(encoding="utf-8"), path


def test_every_slow_test_listed_in_conftest_exists(request):
    """tests/conftest.py marks the tests of its SLOW list ``slow`` (the inner loop of README
    leaves them out); a test renamed or removed must leave the list too."""
    stale = getattr(request.config, "railnb_stale_slow", [])
    assert not stale, f"tests/conftest.py SLOW names no test: {stale}"


def test_each_notebooks_browser_tests_are_one_group_to_pytest_xdist(request):
    """pytest-xdist (``--dist loadgroup``) reads a group's name back from ``<test id>@<name>``
    and ignores it when a "]" follows the "@": each test then ran on its own, and a notebook
    was opened and run again for each of its tests that followed another notebook's. Every
    test collected here, and a browser test of a notebook, must come back as its group."""
    from types import SimpleNamespace

    from conftest import _worker_group
    from xdist.scheduler.loadgroup import LoadGroupScheduling

    split = LoadGroupScheduling._split_scope
    lab_test = SimpleNamespace(nodeid="tests/browser/test_lab.py::test_notebook_in_jupyterlab[01_static_load.ipynb]",
                               callspec=SimpleNamespace(params={"lab_notebook": "01_static_load.ipynb"}))
    items = [lab_test, *request.session.items]
    for item in items:
        group = _worker_group(item)
        assert split(None, f"{item.nodeid}@{group}") == group, (item.nodeid, group)
    assert _worker_group(lab_test) == "tests/browser/test_lab.py::01_static_load.ipynb"
