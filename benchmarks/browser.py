"""The dashboards where a person feels them: every slider, in JupyterLab, in headless Chromium.

``browser`` (or ``browser:<notebook prefix>``, e.g. ``browser:03``). Every notebook of
``notebooks/`` whose name starts with a digit and whose code builds a slider is opened in
JupyterLab and run (Run ▸ Run All Cells, the file browser folded away), as the browser
tests do it (:mod:`benchmarks.lab`). Every slider found on the page is then timed:

* **key step** — one arrow key on the focused slider handle: from the keydown to the last
  frame the slider's figure draws in response (the handle walks towards the far end of
  the track, and turns at an end);
* **drag** — the handle dragged by a third of the track in 25 mouse moves at 60 Hz (as a
  hand's moves arrive) and released: from the release until the figure stops changing.

In the same run the same two numbers are taken on the plain ipympl figure
(``benchmarks/baseline_ipympl.ipynb``: one line, ``set_ydata`` + ``draw_idle``, one
slider), open in a tab of its own the whole time: a few key steps before or after each
slider's (the order alternating), a drag after each notebook, so both see the same load.

**The end of a step.** A frame is a ``drawImage`` onto a visible ``<canvas>`` of an ipympl
figure (ipympl decodes each PNG from the kernel into an offscreen canvas, then copies it
onto the visible one: the moment the new picture is in the page), time-stamped with
``performance.now()`` by an init script (``benchmarks/browser_probe.js``); the key press
and the release are the ``timeStamp`` of their keydown / pointerup events, on the same
clock. The figure has stopped changing when no frame has come for :data:`QUIET_MS` after a
key step (one update, one frame), or, after a drag, for :data:`DRAG_QUIET_MS` or three of
the slider's median key steps if longer (a drag's frames come one kernel update apart:
ipywidgets sends a slider's next value only once the kernel is done with the last); the
step's time is its last frame minus its input. Resolution: 0.1 ms (Chromium's coarsened
clock); the picture reaches the screen at the next compositor frame, ≤ 17 ms later, not
counted. A frame after the quiet period would be missed: the next measurement counts
those (``late_frames``, expected 0). The pixels of the figure are hashed after each step
(outside the timed span): a step whose figure did not change is counted (``unchanged``).
The 25 moves are sent at 60 Hz at most: each waits until the page has taken the one
before, so on a busy machine the drag takes longer (``input_ms``, reported).

**Where the time goes.** The page also logs the WebSocket messages, the PNGs that arrive
and ipympl's ``toDataURL`` (it re-encodes the whole canvas as a PNG on every frame, for the
saved notebook); the kernel logs every comm message it handles and every PNG it encodes
(:mod:`benchmarks.kernel_probe`, wall clock and CPU time; the page's ``timeOrigin`` is on
the same clock). Per step: *kernel* (handling the messages: the dashboard's update and
redraw, the PNG encoding apart; its CPU time beside: on a busy machine the rest of it the
kernel waited for a core), *browser after the PNG arrived* (decode, re-encode, draw), and
the rest (widget front end, WebSocket, server, kernel queue). Between two sliders every
slider is set back to the notebook's value (in the kernel), so each is measured with the
others as the notebook has them, and the figures are left to settle (no frame for
:data:`RESTORE_QUIET_MS`: notebook 09's beam model runs once the sliders rest).

**Variants.** ``browser:plain-frames`` opens each notebook a second time, in a tab and kernel
of its own with ``RAILNB_PLAIN_FRAMES=1`` (:data:`COMPARE`: Matplotlib's own PNG encoding of
ipympl's frames, :mod:`railnb.dashboards._frames`), and measures every slider on both tabs in
turn: what the faster encoding saves, by the wall clock and in kernel CPU.
The timing constants (:data:`QUIET_MS` and the others) and the tab live in
:mod:`benchmarks.browser_tab`.

Goals (issue 14): key step p95 ≤ 100 ms on every slider, a drag settles ≤ 250 ms after
release, and the median key step ≥ 1.5× faster than the baseline's.
"""

from __future__ import annotations

import importlib.metadata
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import lab
from .browser_tab import (DRAG_HZ, DRAG_MOVES, DRAG_QUIET_MS, DRAG_QUIET_STEPS, HERE, QUIET_MS,
                          RESTORE_QUIET_MS, VIEWPORT, Tab, attach_kernel, direction, drag_quiet_ms, key_steps)
from .report import load_average, met_mark, ms, row
from .timing import size, stats
from .workbook import ROOT, tree_env

NOTEBOOKS = ROOT / "notebooks"
BASELINE = HERE / "baseline_ipympl.ipynb"
# JupyterLab shows its app object to the page (window.jupyterapp): code runs in a tab's kernel.
LAB_ARGS = ("--LabApp.expose_app_in_browser=True",)

KEY_P95_GOAL = 0.100  # s
DRAG_GOAL = 0.250  # s
RATIO_GOAL = 1.5

# ``browser:plain-frames``: each notebook also in a second tab whose kernel has this
# environment, measured side by side (Matplotlib's own encoding of ipympl's frames).
COMPARE = {"plain-frames": ("RAILNB_PLAIN_FRAMES=1", {"RAILNB_PLAIN_FRAMES": "1"}),
           # the blit engine's legends kept as pixels (railnb.dashboards._blit): off in the variant
           "plain-legends": ("RAILNB_PLAIN_LEGENDS=1", {"RAILNB_PLAIN_LEGENDS": "1"})}

# Whether the tab's figures encode their frames with railnb's encoder (each canvas's verdict).
_PRIVATE_API_CODE = """
try:
    import matplotlib.pyplot as plt
    from railnb.dashboards import _frames
    canvases = [plt.figure(n).canvas for n in plt.get_fignums()]
    print(f"railnb frames on {sum(map(_frames.installed, canvases))} of {len(canvases)} figures")
except ImportError:
    print("n/a")
"""

VARIANT_DIR = "variant-"  # the notebooks' copy for the k-th variant: variant-k/

# Sizes: (full, quick).
SIZES = {
    "key_steps": (8, 3),  # per slider
    "baseline_steps": (2, 2),  # of the baseline, beside each slider's
    "drags": (1, 1),  # per slider (two: there, and back)
    "sliders": (None, 2),  # per notebook: all, or the first ones
    "notebooks": (None, 1),
}

def notebooks(select=None):
    """The notebooks to measure: numbered, building a slider (read from their code), and, if
    ``select`` names prefixes (``["03", "07_design"]``), starting with one of them (the
    names of :data:`COMPARE` in ``select`` are no prefixes)."""
    names = sorted(p.name for p in NOTEBOOKS.glob("*.ipynb")
                   if p.name[:1].isdigit() and lab.builds_widgets(p))
    prefixes = [s for s in select or () if s not in COMPARE]
    if prefixes:
        names = [n for n in names if any(n.startswith(s) for s in prefixes)]
    return names


def kernel_env():
    """What the server's kernels need beyond the browser tests' environment: this tree on
    PYTHONPATH (its railnb, and ``benchmarks.kernel_probe``)."""
    return {"PYTHONPATH": tree_env()["PYTHONPATH"]}


def versions(browser):
    """The browser side of the machine: Chromium, JupyterLab, ipympl, ipywidgets."""
    out = {"chromium": browser.version}
    for dist in ("jupyterlab", "ipympl", "ipywidgets", "ipykernel"):
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[dist] = None
    return out


def _error(exc):
    """An exception in one line for the report."""
    text = (str(exc).strip().splitlines() or [""])[0]
    return f"{type(exc).__name__}: {text}"[:300]


def _median(values):
    """Median of the values that are not None; None if none."""
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def summarize(samples):
    """A slider's samples of one kind as numbers: stats of the times, medians of the parts."""
    samples = [s for s in samples if s.get("moved", True)]  # a key that moved nothing: no step
    timed = [s for s in samples if s["time_s"] is not None]
    out = {"samples": len(samples), "timed": len(timed),
           "no_frame": sum(s["time_s"] is None for s in samples),
           "unchanged": sum(not s["changed"] for s in timed),
           "late_frames": sum(s["late_frames"] for s in samples),
           "busy": sum(s["busy"] for s in samples)}
    if not timed:
        return out
    out["time_s"] = stats([s["time_s"] for s in timed])
    out["worst_s"] = float(max(s["time_s"] for s in timed))
    for key in ("kernel_ms", "kernel_cpu_ms", "kernel_process_cpu_ms", "png_encode_ms", "png_cpu_ms", "png_bytes",
                "after_png_ms", "to_data_url_ms", "sent_ms", "to_kernel_ms", "updates", "frames",
                "input_ms"):
        out[key] = _median([s.get(key) for s in timed])
    rest = [1e3 * s["time_s"] - s["kernel_ms"] - s["after_png_ms"] for s in timed
            if s.get("kernel_ms") is not None and s.get("after_png_ms") is not None]
    out["rest_ms"] = _median(rest)
    return out


def measure_slider(tab, slider, steps, drags):
    """``steps`` key steps, then ``drags`` drags (there and back) of one slider; raw samples."""
    keys = key_steps(tab, slider, steps)
    value = tab.page.evaluate("id => __benchValue(id)", slider["id"])
    sign = direction(slider, value)
    quiet = drag_quiet_ms(keys)
    moves = []
    for _ in range(drags):
        moves.append(tab.drag(slider, sign, quiet))
        sign = -sign
    return keys, moves


def baseline_steps(tab, steps):
    """``steps`` key steps of the baseline figure's slider; raw samples."""
    return key_steps(tab, tab.sliders[0], steps)


def baseline_drag(tab, keys):
    """One drag of the baseline figure's slider, towards its far end (``keys``: its key
    steps, for how long to wait); the raw sample."""
    slider = tab.sliders[0]
    value = tab.page.evaluate("id => __benchValue(id)", slider["id"])
    return tab.drag(slider, direction(slider, value), drag_quiet_ms(keys))


def measure_notebook(browser, server, name, base, quick, log_dir, variants):
    """Every slider of notebook ``name``, the baseline tab ``base`` measured beside each
    (order alternating) and dragged once after; the notebook's details.

    ``variants`` ({name: kernel environment}, the first one as shipped) opens the notebook
    once per variant, each in a tab and kernel of its own, all open at once: each slider is
    measured on every tab in turn, their order rotating, so that they share the load.
    """
    steps, drags = size(SIZES, "key_steps", quick), size(SIZES, "drags", quick)
    per_base, limit = size(SIZES, "baseline_steps", quick), size(SIZES, "sliders", quick)
    started = time.perf_counter()
    tabs = {}
    try:
        for k, (variant, env) in enumerate(variants.items()):
            # a copy of its own for each variant: JupyterLab gives one path one kernel
            path = name if k == 0 else f"{VARIANT_DIR}{k}/{name}"
            tabs[variant] = Tab(browser, server, path, log_dir, env, tag=k)
        opened = time.perf_counter() - started
        first = next(iter(tabs.values()))
        private = {variant: tab.kernel(_PRIVATE_API_CODE).strip() for variant, tab in tabs.items()}
        for tab in tabs.values():
            labels = [s["label"] for s in tab.sliders]
            if labels != [s["label"] for s in first.sliders]:
                raise RuntimeError(f"{name}: the variants show other sliders: {labels}")
        measured = {variant: {} for variant in tabs}
        base_keys, base_drags = [], []
        turn = [*tabs, None]  # None: the baseline
        for i, slider in enumerate(first.sliders[:limit]):
            label = slider["label"] or f"slider {slider['id']}"
            if not slider["figs"]:
                for variant in tabs:
                    measured[variant][label] = {"error": "no figure in the slider's dashboard"}
                continue
            shift = i % len(turn)
            for variant in turn[shift:] + turn[:shift]:
                if variant is None:
                    base_keys += baseline_steps(base, per_base)
                    continue
                tab = tabs[variant]
                try:
                    keys, moves = measure_slider(tab, tab.sliders[i], steps, drags)
                    measured[variant][label] = {"keys": keys, "drags": moves}
                except Exception as exc:  # a broken slider: say so, measure the others
                    measured[variant][label] = {"error": _error(exc)}
                tab.restore(RESTORE_QUIET_MS)
        base_drags.append(baseline_drag(base, base_keys))
    finally:
        logs = {variant: tab.close() for variant, tab in tabs.items()}
    for variant, entries in measured.items():
        for entry in entries.values():
            attach_kernel(entry.get("keys", []) + entry.get("drags", []), logs[variant])
    shipped = next(iter(measured))
    return {"sliders": measured[shipped],
            "variants": {v: m for v, m in measured.items() if v != shipped},
            "baseline_keys": base_keys, "baseline_drags": base_drags,
            "private_api": private,
            "cell_errors": first.errors, "open_and_run_s": opened, "load_average": load_average(),
            "seconds": time.perf_counter() - started}


def goals(entry, base_median):
    """A slider's verdicts: key p95, drag settling, the ratio to the baseline's median."""
    keys, drags = entry["key"], entry["drag"]
    p95 = keys.get("time_s", {}).get("p95")
    median = keys.get("time_s", {}).get("median")
    worst_drag = drags.get("worst_s")
    ratio = (base_median / median) if (median and base_median) else None
    complete = not keys["no_frame"] and not drags.get("no_frame") and p95 is not None
    return {
        "key_p95_met": complete and p95 <= KEY_P95_GOAL,
        "drag_met": worst_drag is not None and worst_drag <= DRAG_GOAL and not drags["no_frame"],
        "ratio": ratio,
        "ratio_met": ratio is not None and ratio >= RATIO_GOAL,
    }


def bench_browser(quick=False, select=None, out_dir=None, **_):
    """The browser benchmark (see the module's docstring): one row per notebook, one for the
    baseline; details per slider. Without Chromium or playwright: one row that says why."""
    problem = lab.chromium_problem()
    names = notebooks(select)[: size(SIZES, "notebooks", quick)]
    if problem or not names:
        why = problem or f"no notebook matches {select}"
        return {"rows": [row("6 browser", "every slider in JupyterLab", f"skipped: {why}")],
                "details": {"skipped": why}}
    from playwright.sync_api import sync_playwright

    tmp = Path(tempfile.mkdtemp(prefix="railnb-browser-bench-"))
    root, home = tmp / "root", tmp / "home"
    home.mkdir()
    variants = {"as shipped": {}}
    variants.update(v for key, v in COMPARE.items() if key in (select or ()))
    for k in range(len(variants)):  # the notebooks' folder, as the browser tests copy it
        shutil.copytree(NOTEBOOKS, root if k == 0 else root / f"{VARIANT_DIR}{k}", dirs_exist_ok=True,
                        ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    shutil.copy(BASELINE, root / BASELINE.name)
    loads = [load_average()]
    started = time.perf_counter()
    details = {"notebooks": {}, "variants": variants, "quiet_ms": QUIET_MS, "drag_quiet_ms": DRAG_QUIET_MS,
               "drag_quiet_steps": DRAG_QUIET_STEPS, "drag_moves": DRAG_MOVES, "drag_hz": DRAG_HZ,
               "viewport": VIEWPORT, "sizes": {k: size(SIZES, k, quick) for k in SIZES}}
    try:
        with lab.jupyterlab(root, home, extra_args=LAB_ARGS, env=kernel_env()) as server, \
                sync_playwright() as p:
            browser = lab.launch_chromium(p)
            details["versions"] = versions(browser)
            try:
                base = Tab(browser, server, BASELINE.name, home)
                base_log = []
                try:
                    for name in names:
                        try:
                            details["notebooks"][name] = measure_notebook(
                                browser, server, name, base, quick, home, variants)
                        except Exception as exc:  # a notebook that fails: say so, go on
                            details["notebooks"][name] = {"error": _error(exc)}
                        loads.append(load_average())
                        print(f"[benchmarks]   browser: {name} done, "
                              f"{time.perf_counter() - started:.0f} s, load {loads[-1][0]}",
                              file=sys.stderr, flush=True)
                finally:
                    base_log = base.close()
                for d in details["notebooks"].values():
                    attach_kernel(d.get("baseline_keys", []) + d.get("baseline_drags", []), base_log)
            finally:
                browser.close()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    details["seconds"] = time.perf_counter() - started
    details["load_average"] = {"samples": loads, "min_1min": min(x[0] for x in loads),
                               "max_1min": max(x[0] for x in loads)}
    return {"rows": summarize_run(details), "details": details}


def summarize_run(details):
    """Turn the raw samples of ``details`` into per-slider numbers and verdicts (in place,
    the raw samples kept) and return the table's rows: one per notebook, one baseline."""
    rows, all_base_keys, all_base_drags = [], [], []
    for name, d in details["notebooks"].items():
        if "error" in d:
            rows.append(row("6 browser", f"{name} in JupyterLab", "**error**", met=False, note=d["error"]))
            continue
        base_keys = summarize(d["baseline_keys"])
        base_drags = summarize(d["baseline_drags"])
        d["baseline"] = {"key": base_keys, "drag": base_drags}
        all_base_keys += d["baseline_keys"]
        all_base_drags += d["baseline_drags"]
        base_median = base_keys.get("time_s", {}).get("median")
        missed = {"key p95": [], "drag": [], "ratio": [], "error": []}
        for label, entry in d["sliders"].items():
            if "error" in entry:
                missed["error"].append(f"{label} ({entry['error']})")
                continue
            entry["key"] = summarize(entry["keys"])
            entry["drag"] = summarize(entry["drags"])
            entry.update(goals(entry, base_median))
            for goal, key in (("key p95", "key_p95_met"), ("drag", "drag_met"), ("ratio", "ratio_met")):
                if not entry[key]:
                    missed[goal].append(label)
        timed = [e for e in d["sliders"].values() if "key" in e and "time_s" in e["key"]]
        met = bool(timed) and not any(missed.values())
        d["goal_met"] = met
        worst_p95 = max((e["key"]["time_s"]["p95"] for e in timed), default=float("nan"))
        worst_median = max((e["key"]["time_s"]["median"] for e in timed), default=float("nan"))
        worst_drag = max((e["drag"].get("worst_s", float("nan")) for e in timed), default=float("nan"))
        ratios = [e["ratio"] for e in timed if e["ratio"]]
        note = "; ".join(f"{goal} missed: {', '.join(labels)}" for goal, labels in missed.items() if labels)
        rows.append(row(
            "6 browser", f"{name} in JupyterLab ({len(d['sliders'])} sliders)",
            f"key step: worst median {ms(worst_median)}, worst p95 {ms(worst_p95)}; "
            f"drag settles in ≤ {ms(worst_drag)}",
            f"ipympl figure: key step {ms(base_median) if base_median else '—'} (median), "
            f"drag {ms(base_drags['worst_s']) if 'worst_s' in base_drags else '—'}",
            f"min {min(ratios):.2g}×" if ratios else "—", "",
            "key p95 ≤ 100 ms every slider, drag ≤ 250 ms, ≥ 1.5× the ipympl figure", met, note))
        rows += compare_variants(name, d)
    base_keys, base_drags = summarize(all_base_keys), summarize(all_base_drags)
    details["baseline"] = {"key": base_keys, "drag": base_drags}
    details["slow_steps"] = slow_steps(details)
    if "time_s" in base_keys:
        rows.append(row(
            "6 browser", "baseline: one line, `set_ydata` + `draw_idle` (benchmarks/baseline_ipympl.ipynb)",
            f"key step median {ms(base_keys['time_s']['median'])}, p95 {ms(base_keys['time_s']['p95'])}"
            f" ({base_keys['timed']} steps); drag settles in ≤ {ms(base_drags.get('worst_s', float('nan')))}",
            note=f"kernel {_kernel(base_keys)} ms, wall (CPU), of which PNG {_png(base_keys)} ms, "
                 f"{_fmt((base_keys.get('png_bytes') or 0) / 1e3)} kB; browser after the PNG "
                 f"{_fmt(base_keys.get('after_png_ms'))} ms (medians)"))
    return rows


#: A key step whose kernel took no longer than this had its time mostly elsewhere [ms].
QUICK_KERNEL_MS = 40.0


def slow_steps(details):
    """Where the key steps over the p95 goal spent their time, against all key steps: how
    many there were (and how many of them the kernel handled within :data:`QUICK_KERNEL_MS`),
    and the medians of each part over the slow ones and over all. Per notebook group: the
    light ones (01–04, whose kernels do least) and the rest."""
    groups = {"01–04": [], "05–10": []}
    for name, nb in details["notebooks"].items():
        steps = [s for e in nb.get("sliders", {}).values() if "keys" in e for s in e["keys"]
                 if s.get("moved", True) and s["time_s"] is not None
                 and s.get("kernel_ms") is not None and s.get("after_png_ms") is not None]
        groups["01–04" if name[:2] <= "04" else "05–10"] += steps

    def parts(steps):
        return {"kernel_ms": _median([s["kernel_ms"] for s in steps]),
                "after_png_ms": _median([s["after_png_ms"] for s in steps]),
                "rest_ms": _median([1e3 * s["time_s"] - s["kernel_ms"] - s["after_png_ms"] for s in steps])}

    out = {}
    for group, steps in groups.items():
        slow = [s for s in steps if s["time_s"] > KEY_P95_GOAL]
        out[group] = {"steps": len(steps), "slow": len(slow),
                      "slow_quick_kernel": sum(s["kernel_ms"] <= QUICK_KERNEL_MS for s in slow),
                      "all": parts(steps), "slow_parts": parts(slow)}
    return out


def _slow_lines(d):
    """The report's paragraph on where the slow key steps' time went."""
    slow = d.get("slow_steps")
    if not slow:
        return []
    text = []
    for group, g in slow.items():
        if not g["slow"]:
            text.append(f"notebooks {group}: none of {g['steps']} key steps took over "
                        f"{ms(KEY_P95_GOAL)}")
            continue
        a, s = g["all"], g["slow_parts"]
        text.append(
            f"notebooks {group}: {g['slow']} of {g['steps']} key steps took over {ms(KEY_P95_GOAL)}, "
            f"{g['slow_quick_kernel']} of them with the kernel done within {QUICK_KERNEL_MS:.0f} ms; "
            f"their medians (all steps' in brackets): kernel {_fmt(s['kernel_ms'])} ({_fmt(a['kernel_ms'])}), "
            f"browser after the PNG {_fmt(s['after_png_ms'])} ({_fmt(a['after_png_ms'])}), "
            f"rest {_fmt(s['rest_ms'])} ({_fmt(a['rest_ms'])})")
    return ["", "Slow key steps (`slow_steps` in the JSON): " + "; ".join(text) + "."]


#: An optimisation is kept where it saves at least this much felt latency (issue 14) [s].
SAVING_GOAL = 0.010


def _cpu_per_update(samples):
    """The kernel's CPU time per slider update over ``samples`` (drags) [ms]; None if none."""
    cpu = sum(s.get("kernel_cpu_ms") or 0.0 for s in samples)
    updates = sum(s.get("updates") or 0 for s in samples)
    return cpu / updates if updates else None


def compare_variants(name, d):
    """Each other variant of notebook ``name`` against it as shipped, slider by slider: what
    shipping saves (variant − shipped) on the medians of key steps, by the wall clock and in
    the kernel's CPU time, and in the kernel's CPU time per update of a drag (a drag's
    updates differ between two runs; per update they compare). Fills
    ``d["variants"][variant][label]`` in place; one row per variant.

    On a busy machine the wall clock's noise is tens of ms; the kernel's CPU time is what the
    variant changes, and what a step costs on an idle machine beside the transport.
    """
    rows = []
    for variant, entries in d.get("variants", {}).items():
        saved, saved_cpu, saved_drag = {}, {}, {}
        for label, entry in entries.items():
            shipped = d["sliders"].get(label, {})
            if "error" in entry or "key" not in shipped:
                continue
            entry["key"] = summarize(entry["keys"])
            entry["drag"] = summarize(entry["drags"])
            a, b = shipped["key"].get("time_s"), entry["key"].get("time_s")
            if a and b:
                entry["key_saved_s"] = b["median"] - a["median"]
                entry["key_p95_saved_s"] = b["p95"] - a["p95"]
                saved[label] = entry["key_saved_s"]
            ca, cb = shipped["key"].get("kernel_cpu_ms"), entry["key"].get("kernel_cpu_ms")
            if ca is not None and cb is not None:
                entry["key_cpu_saved_ms"] = saved_cpu[label] = cb - ca
            if "worst_s" in shipped["drag"] and "worst_s" in entry["drag"]:
                entry["drag_saved_s"] = entry["drag"]["worst_s"] - shipped["drag"]["worst_s"]
            pa, pb = _cpu_per_update(shipped["drags"]), _cpu_per_update(entry["drags"])
            if pa is not None and pb is not None:
                entry["drag_cpu_per_update_ms"] = (pa, pb)
                entry["drag_cpu_saved_ms"] = saved_drag[label] = pb - pa
        if not saved:
            continue
        worth = [label for label, v in saved.items() if v >= SAVING_GOAL]
        worth_cpu = [label for label, v in saved_cpu.items() if v >= 1e3 * SAVING_GOAL]
        worth_drag = [label for label, v in saved_drag.items() if v >= 1e3 * SAVING_GOAL]
        rows.append(row(
            "6 browser", f"{name}: as shipped against {variant}",
            f"as shipped saves per key step {ms(float(np.median(list(saved.values()))))} by the wall "
            f"clock (median over sliders; {ms(min(saved.values()))} to {ms(max(saved.values()))}), "
            + (f"{float(np.median(list(saved_cpu.values()))):.2g} ms of kernel CPU "
               f"({min(saved_cpu.values()):.2g} to {max(saved_cpu.values()):.2g} ms)" if saved_cpu else ""),
            note="; ".join([
                f"≥ 10 ms by the wall clock: {', '.join(worth) or 'none'}",
                f"≥ 10 ms of kernel CPU per key step: {', '.join(worth_cpu) or 'none'}",
                f"per drag update: {', '.join(worth_drag) or 'none'}"])))
    return rows


def _fmt(value):
    """A number of ms (or kB) for the table: 3 significant digits, — for none."""
    return "—" if value is None else f"{value:.3g}"


def _kernel(summary):
    """The kernel's time for the table: wall (CPU of the handling thread; of the whole
    process, where recorded) [ms]."""
    process = summary.get("kernel_process_cpu_ms")
    extra = f"; {_fmt(process)}" if process is not None else ""
    return f"{_fmt(summary.get('kernel_ms'))} ({_fmt(summary.get('kernel_cpu_ms'))}{extra})"


def _png(summary):
    """ipympl's PNG encoding for the table: wall (CPU) [ms]."""
    return f"{_fmt(summary.get('png_encode_ms'))} ({_fmt(summary.get('png_cpu_ms'))})"


BENCHES = {"browser": bench_browser}


def markdown_sections(details):
    """The report's section on the browser: how it was measured, the machine's browser side
    and load, and every slider's numbers with where the time went."""
    d = details.get("browser")
    if not d or "notebooks" not in d:
        return []
    v = d.get("versions", {})
    load = d["load_average"]
    drag_ms = _median([s.get("input_ms") for nb in d["notebooks"].values()
                       for e in nb.get("sliders", {}).values() for s in e.get("drags", [])])
    lines = [
        "", "## In the browser, per slider", "",
        f"JupyterLab {v.get('jupyterlab')} in headless Chromium {v.get('chromium')} (ipympl "
        f"{v.get('ipympl')}, ipywidgets {v.get('ipywidgets')}), viewport {d['viewport']['width']}"
        f"×{d['viewport']['height']}, one notebook at a time, beside the baseline's tab; "
        f"{d['seconds']:.0f} s in all; load average (1 min) {load['min_1min']}–{load['max_1min']} "
        "during the run. Key step: keydown to the last frame the figure drew; drag: "
        f"{d['drag_moves']} moves at {d['drag_hz']:.0f} Hz (median drag {_fmt(drag_ms)} ms from "
        "press to release), release to the last frame; the figure has stopped changing after "
        f"{d['quiet_ms']} ms without a frame (a drag: {d['drag_quiet_ms']} ms or "
        f"{d['drag_quiet_steps']} key steps) (`benchmarks/browser.py` says how frames are "
        "seen). Where the time went (medians, ms): *kernel* handled the messages (update, "
        "redraw, PNG; in brackets the CPU time of its thread, the rest of it the kernel waited for "
        "a core, and of the whole process, which other threads of it add to), "
        "*PNG* ipympl's encoding apart (CPU; and its size); *browser* from the PNG's arrival "
        "to the frame (decode, ipympl's `toDataURL`, draw); *rest*: front end, WebSocket, "
        "server, kernel queue.",
        "",
        "| notebook | slider | key steps | median | p95 | drag (worst) | × ipympl | kernel | PNG | "
        "PNG kB | browser | rest | p95 ≤ 100 ms | drag ≤ 250 ms | ≥ 1.5× |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, nb in d["notebooks"].items():
        if "error" in nb:
            lines.append(f"| {name} | **error**: {nb['error']} | | | | | | | | | | | | | |")
            continue
        for label, e in nb["sliders"].items():
            if "error" in e:
                lines.append(f"| {name} | {label} | **error**: {e['error']} | | | | | | | | | | | | |")
                continue
            k, g = e["key"], e["drag"]
            t = k.get("time_s")
            lines.append(
                f"| {name} | {label} | {k['timed']}/{k['samples']} | {ms(t['median']) if t else '—'} | "
                f"{ms(t['p95']) if t else '—'} | {ms(g['worst_s']) if 'worst_s' in g else '—'} | "
                f"{(str(round(e['ratio'], 1)) + '×') if e['ratio'] else '—'} | {_kernel(k)} | "
                f"{_png(k)} | {_fmt((k.get('png_bytes') or 0) / 1e3)} | "
                f"{_fmt(k.get('after_png_ms'))} | {_fmt(k.get('rest_ms'))} | {met_mark(e['key_p95_met'])} | "
                f"{met_mark(e['drag_met'])} | {met_mark(e['ratio_met'])} |")
        b = nb["baseline"]["key"]
        if "time_s" in b:
            lines.append(
                f"| {name} | *ipympl figure, beside it* | {b['timed']}/{b['samples']} | "
                f"{ms(b['time_s']['median'])} | {ms(b['time_s']['p95'])} | "
                f"{ms(nb['baseline']['drag']['worst_s']) if 'worst_s' in nb['baseline']['drag'] else '—'} | "
                f"1× | {_kernel(b)} | {_png(b)} | "
                f"{_fmt((b.get('png_bytes') or 0) / 1e3)} | {_fmt(b.get('after_png_ms'))} | "
                f"{_fmt(b.get('rest_ms'))} | | | |")
    lines += _slow_lines(d)
    lines += _variant_lines(d)
    checks = [(name, label, e["key"]["late_frames"] + e["drag"]["late_frames"],
               e["key"]["unchanged"], e["key"]["no_frame"])
              for name, nb in d["notebooks"].items() for label, e in nb.get("sliders", {}).items()
              if "key" in e]
    late = sum(c[2] for c in checks)
    unchanged = [f"{c[0]}: {c[1]} ({c[3]})" for c in checks if c[3]]
    none = [f"{c[0]}: {c[1]} ({c[4]})" for c in checks if c[4]]
    lines += ["", f"Checks: frames after a step's quiet period (missed): {late}; key steps whose "
              f"figure did not change: {', '.join(unchanged) or 'none'}; key steps with no frame: "
              f"{', '.join(none) or 'none'}."]
    return lines


def _variant_lines(d):
    """The report's table of the other variants against the notebooks as shipped."""
    names = [v for v in d.get("variants", {}) if v != "as shipped"]
    lines = []
    for variant in names:
        private = sorted({f"{v}: {nb['private_api'][v]}" for nb in d["notebooks"].values()
                          for v in nb.get("private_api", {})})
        lines += ["", f"### As shipped against {variant}, side by side", "",
                  f"Each notebook open twice at once, in two tabs with a kernel each, {variant} in "
                  "the second; every slider measured on both in turn. *Saved*: the second's "
                  "number minus the first's (what shipping saves; the issue keeps an optimisation "
                  "only where it saves ≥ 10 ms): the median key step by the wall clock and in the "
                  "kernel's CPU time, and the kernel's CPU time per slider update of the drag. "
                  "Frames encoded by railnb (private WebAgg frame state), as each kernel says: "
                  f"{'; '.join(private) or 'not reported'}.", "",
                  "| notebook | slider | key median, shipped | variant | saved | key, kernel CPU, "
                  "shipped | variant | saved | drag, CPU per update, shipped | variant | saved |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for name, nb in d["notebooks"].items():
            for label, e in nb.get("variants", {}).get(variant, {}).items():
                shipped = nb["sliders"].get(label, {})
                if "key" not in e or "key" not in shipped:
                    continue
                a, b = shipped["key"].get("time_s"), e["key"].get("time_s")
                if not (a and b):
                    continue
                ca, cb = shipped["key"].get("kernel_cpu_ms"), e["key"].get("kernel_cpu_ms")
                cpu = (f"{_fmt(ca)} ms | {_fmt(cb)} ms | {e['key_cpu_saved_ms']:+.1f} ms"
                       if "key_cpu_saved_ms" in e else "— | — | —")
                pa, pb = e.get("drag_cpu_per_update_ms", (None, None))
                drag = (f"{_fmt(pa)} ms | {_fmt(pb)} ms | {e['drag_cpu_saved_ms']:+.1f} ms"
                        if "drag_cpu_saved_ms" in e else "— | — | —")
                lines.append(
                    f"| {name} | {label} | {ms(a['median'])} | {ms(b['median'])} | "
                    f"{1e3 * e['key_saved_s']:+.1f} ms | {cpu} | {drag} |")
    return lines
