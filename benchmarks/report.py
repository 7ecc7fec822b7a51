"""The one report writer: the machine, the table of every benchmark, ``latest.md`` / ``.json``.

Every subject returns ``{"rows": [...], "details": {...}}``: rows (made with :func:`row`)
for the common table, details for the JSON and for the subject's own sections of the
Markdown, which the subject formats itself (a ``markdown_sections(details)`` function).
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import platform
import subprocess
from pathlib import Path

import numpy as np

__all__ = ["row", "ms", "met_mark", "machine", "machine_line", "markdown", "write", "json_default"]

ROOT = Path(__file__).resolve().parent.parent


def ms(seconds):
    """A time for the table: ``12.3 ms`` below a second, ``4.56 s`` above."""
    return f"{1e3 * seconds:.3g} ms" if seconds < 1 else f"{seconds:.3g} s"


def row(benchmark, case, measured, baseline="", ratio="", accuracy="", goal="", met=None, note=""):
    """One row of the common table (``met``: True, False, or None for no goal)."""
    return {"benchmark": benchmark, "case": case, "railnb": measured, "baseline": baseline,
            "ratio": ratio, "accuracy": accuracy, "goal": goal, "met": met, "note": note}


def met_mark(value):
    """``**yes**``, ``**no**``, or nothing for a row without a goal."""
    return "" if value is None else ("**yes**" if value else "**no**")


def load_average():
    """The 1-, 5- and 15-minute load averages, rounded."""
    return [round(x, 2) for x in os.getloadavg()]


def machine():
    """What the numbers were measured on: CPU, cores, versions, commit, load at start."""
    import matplotlib
    import scipy

    import railnb

    model = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        model = platform.processor()

    def git(*args):
        """``git args`` in the repository, its output; "" if git fails."""
        try:
            return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                                  check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return ""

    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = os.cpu_count()
    return {
        "cores": os.cpu_count(),
        "usable_cores": affinity,
        "cpu": model,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "matplotlib": matplotlib.__version__,
        "backend": matplotlib.get_backend(),
        "platform": platform.platform(),
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "commit": git("rev-parse", "--short", "HEAD"),
        "railnb_modified": bool(git("status", "--porcelain", "--", "railnb", "notebooks")),
        "railnb_path": str(Path(railnb.__file__).parent),
        "load_average_start": load_average(),
        "openblas_coretype": os.environ.get("OPENBLAS_CORETYPE"),
    }


def machine_line(m):
    """The machine as one sentence for the report's head."""
    text = (f"{m['cores']} cores ({m['cpu']}), Python {m['python']}, numpy {m['numpy']}, "
            f"scipy {m['scipy']}, matplotlib {m['matplotlib']} ({m['backend']}), {m['date']}, "
            f"railnb at {m['commit']}{' + uncommitted changes' if m['railnb_modified'] else ''}")
    load = f"load average {m['load_average_start']} at start"
    if m.get("load_average_end"):
        load += f", {m['load_average_end']} at end"
    return f"{text}; {load}"


def summary(module, quick, m, body, versions=""):
    """The Markdown summary of ``benchmarks/<module>.py``: its command, the machine ``m``
    (:func:`machine`, ``versions`` after it), then ``body``."""
    return (f"# benchmarks/{module}.py\n\n`python -m benchmarks.{module}{' --quick' if quick else ''}`: "
            f"{machine_line(m)}{versions}\n\n{body}\n")


def publish(text, out):
    """Print ``text``, and write it to the file ``out`` (its folder made) unless that is None."""
    print(text)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")


def _banner(report):
    """What kind of run this was, after the command: nothing for a full run."""
    if report["complete"]:
        return ""
    if report["quick"]:
        return "  — **quick/partial run: not the published figures**"
    return "  — **partial run: only the benchmarks named**"


def markdown(report, sections=()):
    """The report as Markdown: head, machine, the common table, then each subject's own
    sections (``sections``: functions details → lines, in order), and the goals missed."""
    m = report["machine"]
    lines = [
        "# railnb benchmarks",
        "",
        f"`{report['command']}`" + _banner(report),
        "",
        f"Machine: {machine_line(m)}.",
        "",
        "Every time is a median over repeated runs; every ratio is baseline ÷ railnb, both "
        "measured in the same run, interleaved. Baselines: `benchmarks/baselines.py`.",
        "",
        "| benchmark | case | railnb | baseline | ratio | accuracy | goal | met | note |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in report["rows"]:
        cells = [r["benchmark"], r["case"], r["railnb"], r["baseline"], r["ratio"], r["accuracy"],
                 r["goal"], met_mark(r["met"]), r["note"]]
        lines.append("| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |")
    for section in sections:
        lines += section(report["details"])
    missed = [f"{r['benchmark']} — {r['case']}" for r in report["rows"] if r["met"] is False]
    lines += ["", "## Goals missed", ""] + ([f"- {x}" for x in missed] or ["- none"])
    lines += ["", "Profile a path: `python -m benchmarks.run --profile NAME` "
              "(NAME: peak_response, passage, design_map, import, or a dashboard module/class, "
              "optionally `:control`)."]
    return "\n".join(lines) + "\n"


def write(report, text, out_dir):
    """Write ``text`` (the Markdown) to ``out_dir/latest.md`` and the report to ``latest.json``."""
    out_dir = Path(out_dir)
    (out_dir / "latest.md").write_text(text)
    (out_dir / "latest.json").write_text(json.dumps(report, indent=1, default=json_default) + "\n")


def json_default(value):
    """JSON for what ``json`` does not know: numpy scalars, sets and tuples, paths."""
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, (set, tuple)):
        return list(value)
    if isinstance(value, Path):
        return str(value)
    raise TypeError(type(value))
