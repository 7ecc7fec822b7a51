"""railnb's benchmark suite: every interactive path against the obvious code, one command.

    python -m benchmarks.run                    # the full suite: headless and in the browser
    python -m benchmarks.run --quick            # tiny sizes: a smoke run
    python -m benchmarks.run --only passage dashboards:passage browser:03
    python -m benchmarks.run --profile design_map   # pyinstrument (or cProfile) of one path
    python -m benchmarks.run --render benchmarks/results/browser   # latest.md again from its .json

Benchmarks, not timed tests: the machine is shared and noisy, so every figure is a
median over repeated runs, and every ratio is measured side by side in the same run
(baseline and railnb interleaved, their order alternating). The full run writes
``benchmarks/results/latest.md``, ``latest.json`` and ``design_map_scaling.png``; the
Markdown and the plot are committed, the JSON is not (.gitignore): it stays with the
machine that ran it, for ``--render``;
``--quick`` and ``--only`` runs write to a temporary folder unless ``--out`` is given,
so that a partial run never replaces the published figures.

Benchmarks (names for ``--only``), one module per subject:

* :mod:`benchmarks.core` — ``peak_response`` (Table 1 on 10⁶ n against a grid of the
  printed Eq. (10)) and ``passage`` (the damped passage against ``solve_ivp``);
* :mod:`benchmarks.dashboards` — ``dashboards`` (or ``dashboards:<module or class>``):
  every slider of every dashboard, headless, against rebuilding the figure; and
  ``design_map``: recompute + redraw against the number of cells;
* :mod:`benchmarks.browser` — ``browser`` (or ``browser:<notebook prefix>``): every
  slider of every notebook in JupyterLab and headless Chromium, key step and drag, from
  the key press to the last frame drawn, against the plain ipympl figure;
* :mod:`benchmarks.workbook` — ``notebooks`` (the notebook suite under nbval, wall time)
  and ``import`` (``import railnb`` in a fresh interpreter);
* :mod:`benchmarks.report` writes the table; :mod:`benchmarks.profiling` serves
  ``--profile``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

from . import browser, core, dashboards, report, workbook  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
BENCHES = {**core.BENCHES, **dashboards.BENCHES, **browser.BENCHES, **workbook.BENCHES}
NAMES = tuple(BENCHES)
#: The subjects' own sections of the report, in this order.
SECTIONS = (dashboards.markdown_sections, browser.markdown_sections, core.markdown_sections)


def _selection(select):
    """``select`` as {benchmark: [names]}: a plain list selects dashboards (as ``--only
    dashboards:NAME`` does)."""
    if not select:
        return {}
    if isinstance(select, dict):
        return {k: list(v) for k, v in select.items() if v}
    return {"dashboards": list(select)}


def run(names=None, quick=False, out_dir=None, select=None, echo=True):
    """Run the benchmarks ``names`` (all by default); write latest.md/json to ``out_dir``.

    ``select`` narrows a benchmark to some of its cases: a list of dashboard module or
    class names, or a dict {benchmark: [names]} (``dashboards``, ``browser``).
    Returns the report (what ``latest.json`` holds).
    """
    names = list(names or NAMES)
    selects = _selection(select)
    out_dir = Path(out_dir) if out_dir is not None else None
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
    picked = [f"{k}:{s}" for k, v in selects.items() for s in v]
    result = {
        "command": "python -m benchmarks.run" + (" --quick" if quick else "")
                   + ((" --only " + " ".join(names + picked))
                      if set(names) != set(NAMES) or picked else ""),
        "complete": not quick and set(names) == set(NAMES) and not picked,
        "quick": quick,
        "machine": report.machine(),
        "rows": [],
        "details": {},
        "seconds": {},
    }
    for name in names:
        start = time.perf_counter()
        if echo:
            print(f"[benchmarks] {name} ...", file=sys.stderr, flush=True)
        out = BENCHES[name](quick=quick, out_dir=out_dir, select=selects.get(name))
        result["rows"] += out["rows"]
        result["details"][name] = out["details"]
        result["seconds"][name] = time.perf_counter() - start
        if echo:
            print(f"[benchmarks] {name} done in {result['seconds'][name]:.0f} s", file=sys.stderr,
                  flush=True)
    result["machine"]["load_average_end"] = report.load_average()
    text = report.markdown(result, SECTIONS)
    if echo:
        print(text)
    if out_dir is not None:
        report.write(result, text, out_dir)
        if echo:
            print(f"[benchmarks] wrote {out_dir / 'latest.md'} and latest.json", file=sys.stderr)
    return result


def render(folder, echo=True):
    """Write ``folder/latest.md`` again from its ``latest.json``, measuring nothing: the
    browser's rows and per-slider numbers are recomputed from its raw samples with this
    code, the other rows are kept. Returns the report."""
    folder = Path(folder)
    result = json.loads((folder / "latest.json").read_text())
    d = result["details"].get("browser")
    if d and "notebooks" in d:
        rows = browser.summarize_run(d)
        old = [i for i, r in enumerate(result["rows"]) if r["benchmark"].startswith("6 browser")]
        at = old[0] if old else len(result["rows"])
        kept = [r for r in result["rows"] if not r["benchmark"].startswith("6 browser")]
        result["rows"] = kept[:at] + rows + kept[at:]
    text = report.markdown(result, SECTIONS)
    report.write(result, text, folder)
    if echo:
        print(f"[benchmarks] wrote {folder / 'latest.md'} again from latest.json", file=sys.stderr)
    return result


def main(argv=None):
    """The command line: parse it, then profile one path or run the benchmarks chosen."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="tiny sizes: a smoke run")
    parser.add_argument("--only", nargs="+", metavar="NAME",
                        help=f"run only these: {', '.join(NAMES)}; dashboards:<module or class> "
                             "selects dashboards, browser:<notebook prefix> notebooks")
    parser.add_argument("--out", type=Path, help="folder for latest.md/json and the plot "
                        "(default: benchmarks/results for a full run, a temporary folder otherwise)")
    parser.add_argument("--profile", metavar="NAME", help="profile one path with pyinstrument "
                        "(cProfile without it) and exit")
    parser.add_argument("--render", metavar="FOLDER", type=Path, help="write FOLDER/latest.md "
                        "again from its latest.json (no measuring) and exit")
    args = parser.parse_args(argv)
    if args.render:
        render(args.render)
        return 0
    if args.profile:
        from .profiling import profile

        profile(args.profile)
        return 0
    names, select = [], {}
    for item in args.only or NAMES:
        base, _, which = item.partition(":")
        if base not in BENCHES:
            parser.error(f"unknown benchmark {item!r}; choose from {', '.join(NAMES)}")
        if base not in names:
            names.append(base)
        if which:
            select.setdefault(base, []).append(which)
    partial = args.quick or bool(args.only)
    out = args.out or (Path(tempfile.mkdtemp(prefix="railnb-bench-")) if partial else RESULTS)
    names = [n for n in NAMES if n in names]
    run(names, quick=args.quick, out_dir=out, select=select or None)
    return 0


if __name__ == "__main__":
    sys.exit(main())
