#!/usr/bin/env python3
"""The oldest versions that pyproject.toml allows, tested for real.

pyproject.toml declares a floor (``>=``) for numpy and scipy (the physics core), pandas (the
recordings) and matplotlib, ipywidgets, ipympl and anywidget (the dashboards). This script builds a
throw-away venv with exactly those versions, from PyPI — pip must accept the seven together, as it must
for a user who installs railnb beside them — adds pytest and hypothesis as pinned in
environment.txt, and runs the core and dashboard tests headless (Agg): the doctests of
``railnb/`` and ``tests/``, without the browser tests and the notebooks, which need
JupyterLab (its floor is not tested here), the benchmark suites' and the dask cluster's.

Deprecation warnings are not errors there (they are in the main run): the old releases
emit them from their own code (Matplotlib 3.8 calls pyparsing by names that pyparsing 3.3
deprecates), and whatever railnb itself calls that is deprecated fails in the main run,
with the newest pins, where it counts.

    python .ci/floors.py [--keep DIR] [pytest arguments]

It needs PyPI. Without it, it fails (exit status 2) and says why: it never skips.
Otherwise its exit status is pytest's.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The dependencies whose floors are tested.
FLOORED = ("numpy", "scipy", "pandas", "matplotlib", "ipywidgets", "ipympl", "anywidget")
#: The test tools, at their versions in environment.txt.
TOOLS = ("pytest", "hypothesis")
#: The core and the dashboards: not the browser tests and the notebooks (JupyterLab), nor the
#: benchmark suites nor pytest-xdist's grouping of the tests (tools of the pinned environment,
#: not part of what railnb promises), nor the optional dask cluster, whose floor is its pinned
#: version (tested in the main run).
TESTS = ["railnb", "tests", "--ignore=tests/browser", "--ignore-glob=tests/test_benchmarks*.py",
         "--deselect=tests/test_model_comparison.py::test_increment_map_on_a_dask_cluster",
         "--deselect=tests/test_recording_screening.py::test_many_files_on_a_dask_cluster_give_the_same_table",
         "--deselect=tests/test_recording_growth.py::test_a_network_on_a_dask_cluster_gives_the_same_table",
         "--deselect=tests/test_repository.py::test_each_notebooks_browser_tests_are_one_group_to_pytest_xdist"]
PYTEST = ["-p", "no:cacheprovider", "-o", "addopts=--doctest-modules", "-W", "ignore::DeprecationWarning"]


def floors(pyproject: Path = ROOT / "pyproject.toml") -> dict[str, str]:
    """``{name: oldest version}`` of :data:`FLOORED`, from the ``>=`` of pyproject.toml."""
    project = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]
    requirements = list(project["dependencies"])
    for extra in project.get("optional-dependencies", {}).values():
        requirements += extra
    found = {}
    for requirement in requirements:
        match = re.fullmatch(r"\s*([A-Za-z0-9_.-]+)\s*>=\s*([0-9][0-9A-Za-z.]*)\s*(,.*)?", requirement)
        if match and match.group(1).lower() in FLOORED:
            found[match.group(1).lower()] = match.group(2)
    missing = [name for name in FLOORED if name not in found]
    if missing:
        raise SystemExit(f"pyproject.toml declares no '>=' floor for {missing}")
    return found


def pins(environment: Path = ROOT / "environment.txt") -> dict[str, str]:
    """``{name: version}`` of :data:`TOOLS`, from environment.txt."""
    found = {}
    for line in environment.read_text(encoding="utf-8").splitlines():
        name, _, version = line.split("#")[0].strip().partition("==")
        if name.lower() in TOOLS:
            found[name.lower()] = version
    missing = [name for name in TOOLS if name not in found]
    if missing:
        raise SystemExit(f"environment.txt pins no {missing}")
    return found


def build(venv: Path, requirements: list[str]) -> str | None:
    """A venv of this Python at ``venv`` with ``requirements``; None, or why it could not be."""
    for command in ([sys.executable, "-m", "venv", str(venv)],
                    [str(venv / "bin" / "python"), "-m", "pip", "install", "--disable-pip-version-check",
                     "--no-input", "-q", *requirements]):
        done = subprocess.run(command, text=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        if done.returncode:
            print(done.stdout)
            if "ResolutionImpossible" in done.stdout:
                return ("pip cannot install these floors together: raise them in pyproject.toml "
                        "to versions that can be")
            return "could not install the floors from PyPI (is it reachable?): a failure, not a skip"
    return None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--keep", type=Path, help="build the venv here and keep it (reused if it exists)")
    args, pytest_args = parser.parse_known_args(argv)
    oldest, tools = floors(), pins()
    requirements = [f"{name}=={version}" for name, version in oldest.items()]
    print("floors: " + ", ".join(requirements), f"(Python {sys.version.split()[0]})", flush=True)
    requirements += [f"{name}=={version}" for name, version in tools.items()]
    start = time.perf_counter()
    venv = args.keep or Path(tempfile.mkdtemp(prefix="railnb-floors-"))
    try:
        if not (venv / "bin" / "python").exists():
            failure = build(venv, requirements)
            if failure:
                print(f"floors: FAILED: {failure}", flush=True)
                return 2
        print(f"floors: venv ready in {time.perf_counter() - start:.0f} s", flush=True)
        env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}
        env.pop("VIRTUAL_ENV", None)
        command = [str(venv / "bin" / "python"), "-m", "pytest", *PYTEST, *TESTS, *pytest_args]
        return subprocess.run(command, cwd=ROOT, env=env).returncode
    finally:
        if args.keep is None:
            shutil.rmtree(venv, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
