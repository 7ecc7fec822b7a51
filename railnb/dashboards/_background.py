"""Slow results of a dashboard, computed off the kernel's thread when the sliders come to rest.

A dashboard whose figure follows every slider step in closed form may also need a result that
takes seconds (a time-domain run of the beam model, a verdict searched over speed). It must
never block a drag: the browser sends every value while a slider is dragged, and at the release
nothing more. So a release is taken to be what it looks like from the kernel — no control has
moved for ``delay`` seconds (a timer on the kernel's event loop, re-armed by every move) — and
then the slow result goes to a worker process (:func:`pool`, started on first use, spawned, at a
lower priority than the kernel: :data:`railnb.dashboards._ladder_runs.NICENESS`), while the
kernel keeps drawing. A result for settings that have moved on is dropped; the settings shown
when the sliders next rest are computed.

:class:`Background` holds that state for one dashboard: :meth:`Background.moved` after every
update, :meth:`Background.compute_now` for scripts, tests and notebook cells (in this process,
or waiting for the workers), :attr:`Background.state` ("current", "waiting", "computing",
"stale") for the dashboard's status line. Without a running event loop (a script, the tests)
nothing is scheduled: the state is "stale" until :meth:`compute_now`.

The work is a module-level function and its arguments, so that it can be sent to a worker
process: plain data (numbers, names, tuples), never a closure or a dashboard. A work of parts
that can run side by side (the model ladder's two beam-model runs) spreads them over the
workers itself: with ``fan_out=True`` it is called in a thread of the kernel's process with
the pool as its keyword ``pool`` (:func:`railnb.dashboards._ladder_runs.compute`).
"""

from __future__ import annotations

import asyncio
import functools
import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from . import _ladder_runs

__all__ = ["RELEASE_DELAY", "WORKERS", "pool", "Background"]

#: Seconds without a slider move after which the sliders count as released. [s]
RELEASE_DELAY = 0.4
#: Worker processes for the slow results of the dashboards. [-]
WORKERS = 2

_POOL = None


def pool():
    """The worker processes, started on first use and kept for the kernel's life (spawned: a fork
    of a kernel with threads is unsafe)."""
    global _POOL
    if _POOL is None:
        _POOL = ProcessPoolExecutor(max_workers=WORKERS, mp_context=multiprocessing.get_context("spawn"),
                                    initializer=_ladder_runs.worker_init)
    return _POOL


def _forget_pool():
    global _POOL
    _POOL = None


def _running_loop():
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


class Background:
    """The slow result of one dashboard, for the key (the settings) it was computed at.

    Parameters
    ----------
    work : callable
        A module-level function, ``work(*args)`` → the result (run in a worker process).
    accept : callable
        Called in the kernel with (key, result, seconds) when a result for the present key
        arrives (under the dashboard's lock: it draws).
    status : callable
        Called with the new :attr:`state` whenever it changes.
    delay : float, optional
        :data:`RELEASE_DELAY`. [s]
    background : bool, optional
        Compute in worker processes when the sliders rest (in a running event loop); False:
        only on :meth:`compute_now`.
    fan_out : bool, optional
        ``work`` spreads its parts over the worker processes itself: it is called in a thread
        of this process as ``work(*args, pool=pool())`` (and as ``work(*args)``, in this
        process, when there are no worker processes), instead of being sent whole to one
        worker. Default False.
    """

    def __init__(self, work, accept, status, *, delay=RELEASE_DELAY, background=True, fan_out=False):
        self.work, self.accept, self.status = work, accept, status
        self.delay = float(delay)
        self.background = bool(background)
        self.fan_out = bool(fan_out)
        self.key = None  # the key of the result shown
        self.state = "stale"
        self._wanted = None  # (key, args) of the settings shown
        self._timer = None
        self._task = None

    def _set_state(self, state):
        self.state = state
        self.status(state)

    def moved(self, key, args):
        """The settings are now ``key`` (``work(*args)`` computes them): arm the release timer."""
        self._wanted = (key, args)
        if key == self.key:
            self._cancel_timer()
            self._set_state("current")
            return
        loop = _running_loop() if self.background else None
        if loop is None:
            self._set_state("stale")
            return
        self._cancel_timer()
        self._timer = loop.call_later(self.delay, self._released)
        if self._task is None:
            self._set_state("waiting")

    def compute_now(self, key, args, workers=False):
        """Compute ``work(*args)`` for ``key`` now and accept it: in this process, or with
        ``workers=True`` in the worker processes, this process waiting for them."""
        self._cancel_timer()
        self._wanted = (key, args)
        if key == self.key:
            self._set_state("current")
            return
        self._set_state("computing")
        start = time.perf_counter()
        result = None
        if workers:
            try:
                if self.fan_out:
                    result = self.work(*args, pool=pool())
                else:
                    result = pool().submit(self.work, *args).result()
            except (BrokenProcessPool, OSError):  # no worker processes here: compute in this one
                _forget_pool()
        if result is None:
            result = self.work(*args)
        self._accept(key, result, time.perf_counter() - start)

    async def settled(self, timeout=120.0):
        """Wait (in a running event loop) until the result shown is for the present settings."""
        deadline = time.monotonic() + timeout
        while not (self._wanted is not None and self.key == self._wanted[0] and self._timer is None
                   and self._task is None):
            if time.monotonic() > deadline:
                raise TimeoutError("the background result did not settle")
            await asyncio.sleep(0.05)

    def _cancel_timer(self):
        if self._timer is not None:
            self._timer.cancel()
            self._timer = None

    def _released(self):
        self._timer = None
        key, args = self._wanted
        if key == self.key:
            self._set_state("current")
        elif self._task is None:  # else the running job, when done, starts the next one
            self._task = asyncio.ensure_future(self._run(key, args))

    async def _run(self, key, args):
        self._set_state("computing")
        loop = asyncio.get_running_loop()
        start = time.perf_counter()
        try:
            try:
                if self.fan_out:  # a thread waits for the parts, the workers run them
                    result = await loop.run_in_executor(None, functools.partial(self.work, *args, pool=pool()))
                else:
                    result = await loop.run_in_executor(pool(), self.work, *args)
            except (BrokenProcessPool, OSError):  # no worker processes here: a thread will do
                _forget_pool()
                result = await loop.run_in_executor(None, self.work, *args)
        except Exception as exc:  # shown, never swallowed: the dashboard's status says what failed
            result = exc
        finally:
            self._task = None
        if key == self._wanted[0]:
            self._accept(key, result, time.perf_counter() - start)
        elif self._timer is None:  # the settings moved on and have come to rest meanwhile
            self._released()

    def _accept(self, key, result, seconds):
        self.key = key
        self.accept(key, result, seconds)
        self._set_state("current")
