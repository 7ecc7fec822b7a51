"""Benchmark of notebook 09's dashboard: what a slider move and a slider release cost.

    python -m benchmarks.model_ladder            # medians of 7 (beam model: 5) runs each
    python -m benchmarks.model_ladder --quick    # smoke: few runs each

At the defaults (the case study, 300 km/h over the paper's 5.35 m dip of 1 mm), headless (Agg):

* ``move_blit`` — a speed move while the beam model is already faint: the paper's curves and the
  Winkler panel recomputed and blitted (what follows the mouse);
* ``move_faint`` — the first move after a result: the same, plus the beam model's two axes drawn
  again with its curves faint;
* ``full_draw`` — what the beam model's curves would cost if they were not animated: the whole
  figure drawn again, as a move must when static curves turn faint; against ``blit_only``, the
  same frame blitted, timed interleaved;
* ``beam_here`` — the beam model's two runs (over the dip, on a perfect rail) one after the other
  in this process, on a track whose modes are cached (a speed or defect change);
* ``beam_here_cold`` — the same on a new track (a layer or m₀ change: the Bloch modes again);
* ``beam_workers`` — both runs at once in the two worker processes (warm), what a release does;
* ``release_to_shown`` — on a running event loop, from the last slider move to the beam model shown:
  the release delay (0.4 s) plus ``beam_workers`` plus the redraw.

``ratio_workers`` = beam_here / beam_workers: what running the two runs side by side buys, measured
side by side (interleaved). Speed is reported here, never asserted in tests.
"""

from __future__ import annotations

import argparse
import asyncio
import gc
import json
import os
import statistics
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from railnb.dashboards import model_ladder  # noqa: E402
from railnb.dashboards.model_ladder import ModelLadderDashboard  # noqa: E402


def _timed(fn):
    gc.collect()
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def bench_model_ladder(quick=False):
    """Time the dashboard's moves and the beam model's recompute. Returns a dict of seconds
    (medians; ``*_all`` the single runs), the ratio, the load average and the repeats."""
    moves = 5 if quick else 20
    beams = 1 if quick else 5
    d = ModelLadderDashboard()
    d.fig.canvas.draw()
    blit, faint = [], []
    for i in range(moves):
        kmh = 300.0 + (i % 2 + 1)
        if i % 4 == 0:
            d.compute_beam()  # a current result now and then: the next move turns it faint
        current = d.beam_is_current()
        d.timings.clear()
        d.set(speed=kmh)
        (faint if current else blit).append(d.timings[-1])
    # The whole figure drawn again (what a faint turn of static curves needs) against a blit of
    # the same frame, interleaved.
    canvas = d.fig.canvas
    canvas.draw()
    redrawn, blitted = [], []
    for _ in range(moves):
        redrawn.append(_timed(canvas.draw))
        blitted.append(_timed(lambda: d.blit.show(full=False)))
    d.set(speed=300.0)
    d.compute_beam(workers=True)  # start the workers (not timed)

    here, workers, cold = [], [], []
    for i in range(beams):
        for which in (("here", "workers") if i % 2 == 0 else ("workers", "here")):
            d.set(speed=301.0 if d.values()["speed"] == 300.0 else 300.0)
            t = _timed(lambda: d.compute_beam(workers=(which == "workers")))
            (here if which == "here" else workers).append(t)
        pad = d.controls["rail_pad"]
        d.set(rail_pad=pad.value + pad.step if i % 2 == 0 else pad.value - pad.step)
        cold.append(_timed(d.compute_beam))

    async def release():
        d2 = ModelLadderDashboard()
        try:
            d2.compute_beam(workers=True)
            out = []
            for i in range(beams):
                d2.set(speed=300.0 + (i % 2 + 1))
                start = time.perf_counter()
                await d2.settled()
                out.append(time.perf_counter() - start)
            return out
        finally:
            plt.close(d2.fig)

    shown = asyncio.run(release())
    plt.close(d.fig)
    med = statistics.median
    return {
        "case": "defaults of ModelLadderDashboard: case study, 300 km/h, 5.35 m, 1 mm",
        "move_blit": med(blit), "move_faint": med(faint) if faint else float("nan"),
        "full_draw": med(redrawn), "blit_only": med(blitted),
        "beam_here": med(here), "beam_here_all": here,
        "beam_here_cold": med(cold),
        "beam_workers": med(workers), "beam_workers_all": workers,
        "ratio_workers": med(here) / med(workers),
        "release_to_shown": med(shown), "release_to_shown_all": shown,
        "release_delay": model_ladder.RELEASE_DELAY,
        "load_average": os.getloadavg(),
        "repeats": {"moves": moves, "beam": beams},
    }


RESULTS = Path(__file__).resolve().parent / "results" / "model_ladder.md"

#: The rows of the Markdown summary: (key, what it is).
ROWS = [
    ("move_blit", "a speed move, the beam model faint (what follows the mouse)"),
    ("move_faint", "the first move after a result (its curves turn faint)"),
    ("blit_only", "a frame blitted"),
    ("full_draw", "the whole figure drawn again"),
    ("beam_here", "the beam model's two runs, here, one after the other"),
    ("beam_here_cold", "the same on a new track (its Bloch modes again)"),
    ("beam_workers", "both runs at once in the two worker processes"),
    ("release_to_shown", "from the last move to the beam model shown (the release delay included)"),
]


def markdown(result):
    """The result as a Markdown table of medians [ms]."""
    lines = [f"Case: {result['case']}; medians of {result['repeats']['moves']} moves and "
             f"{result['repeats']['beam']} beam runs; release delay {result['release_delay'] * 1e3:.0f} ms.", "",
             "| what | median [ms] |", "|---|---|"]
    lines += [f"| `{key}`: {what} | {result[key] * 1e3:.1f} |" for key, what in ROWS]
    lines += ["", f"Drawing the whole figure again costs {result['full_draw'] / result['blit_only']:.1f}× a blit "
              f"({(result['full_draw'] - result['blit_only']) * 1e3:.0f} ms more): why the beam model's "
              "curves are animated. Its two runs one after the other here ÷ side by side in the workers: "
              f"{result['ratio_workers']:.2f}."]
    return "\n".join(lines)


def main(argv=None):
    from .report import load_average, machine, publish, summary

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", type=Path, default=None,
                        help=f"write the Markdown there (a full run: {RESULTS.relative_to(RESULTS.parents[2])})")
    parser.add_argument("--json", action="store_true", help="print the whole result as JSON")
    args = parser.parse_args(argv)
    m = machine()
    result = bench_model_ladder(quick=args.quick)
    m["load_average_end"] = load_average()
    if args.json:
        print(json.dumps(result, indent=1, default=float))
    publish(summary("model_ladder", args.quick, m, markdown(result)), args.out)
    return result


if __name__ == "__main__":
    main()
