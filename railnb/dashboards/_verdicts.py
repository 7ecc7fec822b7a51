"""The acceptability dashboard's verdict, computed where it runs: here or in a worker process.

The verdict of :func:`railnb.assessment.assess` with ``model="auto"`` runs the beam model on
discrete sleepers wherever the paper's model does not hold (seconds), and the speed up to which
the dip is acceptable (:func:`railnb.assessment.allowable_speed`) searches the whole speed range:
both are computed when the sliders rest (:mod:`._background`), from plain data — the preset
names of the case, the dip, the speed and the options — that a worker process can receive.

This module imports no plotting or widget library: a worker starts in about the time
``import railnb.assessment`` takes.
"""

from __future__ import annotations

import dataclasses
import html
from typing import NamedTuple

from .. import assessment, presets

__all__ = ["Verdict", "verdict", "defect_verdict", "ShowsVerdict"]


class Verdict(NamedTuple):
    """The verdict on the dashboard's dip, and the speed it allows."""

    #: The assessment (``model="auto"``), without the inputs a worker cannot send back.
    assessment: assessment.Assessment
    #: The speed up to which the dip is acceptable.
    speed: assessment.AllowableSpeed


def verdict(choices, wavelength, sagitta, speed, options):
    """The verdict at one setting: ``choices`` the (kind, preset name) pairs of
    :func:`railnb.presets.build_case`, the dip [m], the line speed [m/s], ``options`` the
    keywords of :func:`railnb.assessment.assess` as (name, value) pairs."""
    case = presets.build_case(**dict(choices))
    options = dict(options)
    if options.get("curve") is not None:
        options["curve"] = dict(options["curve"])
    a = assessment.assess(wavelength, sagitta, speed, case, **options)
    return Verdict(dataclasses.replace(a, request={}), a.allowable_speed)


def defect_verdict(case, vehicle, wavelength, sagitta, speed, options, speed_range):
    """The verdict on one defect of a screening: ``case`` and ``vehicle`` as
    :func:`railnb.assessment.assess` takes them (plain data a worker can receive: a case is a
    dataclass), ``options`` its keywords as (name, value) pairs, and the allowable speed searched
    over ``speed_range`` [m/s] (a screening's: up to the line speed)."""
    options = dict(options)
    if options.get("curve") is not None:
        options["curve"] = dict(options["curve"])
    a = assessment.assess(wavelength, sagitta, speed, case, vehicle, **options)
    allowed = assessment.allowable_speed(wavelength, sagitta, case, vehicle, speed_range=speed_range, **options)
    return Verdict(dataclasses.replace(a, request={}), allowed)


class ShowsVerdict:
    """What a dashboard with a slow verdict (its :class:`~._background.Background` computing a
    :class:`Verdict`) does when one arrives, and how its status line reads: the acceptability
    and screening dashboards'. The dashboard sets :attr:`VERDICT_STATUS` and ``status_line``."""

    #: The status line for each state of the background ("current", "waiting", "computing",
    #: "stale"); "current" is formatted with ``seconds``, the time the verdict took.
    VERDICT_STATUS: dict = {}

    def _accept_verdict(self, key, result, seconds):
        """A verdict arrived for the settings ``key``: show it (under the lock: it draws)."""
        with self.lock:
            self.verdict = result if isinstance(result, Verdict) else None
            self.verdict_error = "" if isinstance(result, Verdict) else f"{type(result).__name__}: {result}"
            self.verdict_seconds = seconds
            before = self._limits()
            self.update()
            self._redraw_changed(before)

    def _show_status(self, state):
        error = getattr(self, "verdict_error", "")
        if state == "current" and error:
            text = f"⚠ the verdict's slow part failed: {error}"
        else:
            text = self.VERDICT_STATUS[state].format(seconds=getattr(self, "verdict_seconds", 0.0))
        colour = "#1a7f37" if state == "current" and not error else "#8a6d00"
        self.verdict_state = state
        self.status_line.value = f'<div style="color:{colour};font-weight:bold">{html.escape(text)}</div>'
