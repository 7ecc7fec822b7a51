r"""Many dips judged at once, at any line speed: every criterion's allowable sagitta, read off tables.

A screened line holds hundreds of dips, and a line-speed slider asks for all their verdicts at
each move. Every criterion of :func:`railnb.assessment.assess` is linear in the sagitta wherever
the paper's model holds (n = λ/(V T_n) ≥ :data:`railnb.assessment.PAPER_MODEL_FROM_N`):

.. math:: u_c = \frac{\alpha}{\alpha_c(\lambda, V)}, \qquad u = \max_c u_c

with α_c the sagitta at which criterion c reaches its limit:

* the contact force on the outer wheel, :math:`\alpha_F = (Q_{lim}(V) - Q - Q_I) / (F_0/\alpha\ p(n))`,
  p the largest P/F₀ of the passage by EN 14363's reading: the stricter of the unfiltered peak
  (read off :mod:`railnb.assessment`'s table of the shock spectrum, within 1 %) and the 20 Hz
  low-passed one (read off a grid of n 5 % apart, computed where first asked and kept: within
  0.4 % for n ≥ 2, tested);
* lift-off of the inner wheel, :math:`\alpha_L = (Q - Q_I) / (F_0/\alpha\ |\min P/F_0|)`;
* EN 13848-5 D1 by the strictest reading of its filter, :math:`\alpha_{D1} = D1_{IAL}(V) / d(\lambda)`,
  d read off the shipped table (:func:`railnb.limits.tabled_d1_factor`, within 2e-4);
* FRA's rows of the class, :math:`\alpha = m_{lim} / f(\lambda)` (closed forms), and the class's
  maximum speed (pass or fail: not on the sagitta axis).

So for a set of dips on one track the geometry's factors are computed once, and each line speed
is a handful of array operations (:meth:`Ranking.judge`). A verdict read off the tables is
**sure** where the paper's model holds and the utilisation is more than :data:`BAND` from 1:
the tables cannot turn it. Elsewhere it is provisional — below n = 2, where the beam model gives
the verdict, the paper's dynamic increment is raised by the shipped map's lowest ratio (as
:func:`railnb.recording.default_threshold` does), and near 1 the tables are not fine enough —
and :func:`railnb.assessment.assess` is the verdict (:func:`railnb.recording.screen` calls it
there).
"""

from __future__ import annotations

import threading
from typing import NamedTuple

import numpy as np

from . import assessment, defect, limits, model_comparison, presets, shock_spectrum, track
from ._validation import check

__all__ = ["BAND", "FILTERED_GRID_RATIO", "Judgement", "Ranking"]

#: How far from 1 a utilisation read off the tables must be for its verdict to be sure: twice
#: the tables' largest error (the spectrum's 1 %). [-]
BAND = assessment._TABLE_BAND
#: The ratio between neighbouring n of the grid the low-passed force is read off. [-]
FILTERED_GRID_RATIO = 1.05
_LOG_GRID = float(np.log(FILTERED_GRID_RATIO))
_filtered_nodes: dict = {}
_filtered_lock = threading.Lock()


def _filtered_top(n, zeta, ratio, cutoff):
    """max of the 20 Hz low-passed P/F₀ at ``n`` (1-D, within the spectrum's domain), read off the grid
    n_k = 1.05^k between its two nodes, the nodes computed where first asked and kept per track."""
    log_n = np.log(n)
    k0 = np.floor(log_n / _LOG_GRID).astype(np.int64)
    key = (float(zeta), float(ratio), float(cutoff))
    with _filtered_lock:
        nodes = _filtered_nodes.setdefault(key, {})
        wanted = np.unique(np.concatenate([k0, k0 + 1]))
        missing = [int(k) for k in wanted if int(k) not in nodes]
    if missing:
        at = np.minimum(np.exp(np.array(missing) * _LOG_GRID), defect.N_MAX)
        top = np.atleast_1d(shock_spectrum.lowpassed_force_extremes(at, zeta, ratio, cutoff)[0])
        with _filtered_lock:
            nodes.update(zip(missing, (float(v) for v in top)))
    lo = np.array([nodes[int(k)] for k in k0])
    hi = np.array([nodes[int(k) + 1] for k in k0])
    x0 = k0 * _LOG_GRID
    x1 = np.minimum((k0 + 1) * _LOG_GRID, np.log(defect.N_MAX))
    w = np.where(x1 > x0, (log_n - x0) / np.where(x1 > x0, x1 - x0, 1.0), 0.0)
    return np.exp((1.0 - w) * np.log(lo) + w * np.log(hi))


class Judgement(NamedTuple):
    """The verdicts of many dips at one line speed (:meth:`Ranking.judge`): arrays, one value per dip."""

    #: The sagitta over the smallest allowable one over the criteria on the sagitta axis (> 1 fails). [-]
    utilisation: np.ndarray
    #: The criterion that sets the smallest allowable sagitta (assess's names).
    governed_by: np.ndarray
    #: The smallest allowable sagitta over the criteria. [m]
    allowable_sagitta: np.ndarray
    #: The outer wheel's largest contact force Q + Q_I + P_max, by the reading compared. [N]
    contact_force: np.ndarray
    #: Every criterion passes (the class's speed included).
    acceptable: np.ndarray
    #: The model whose verdict this is: "paper", or "beam" (then provisional: the paper's raised).
    model: np.ndarray
    #: n = λ/(V T_n). [-]
    frequency_ratio: np.ndarray
    #: The verdict the tables give cannot turn: the paper's model holds and u is more than BAND from 1.
    sure: np.ndarray
    #: Each criterion's allowable sagitta, ``{name: array}`` (inf where a row does not apply). [m]
    criteria: dict


class Ranking:
    r"""Dips on one track and vehicle, judged together at any line speed off tables (module docstring).

    Parameters
    ----------
    wavelengths : array_like
        λ of each dip, 0.5–500 m. [m]
    rails : str or array_like of str, optional
        "both" (default) or "one", per dip or for all: a dip in one rail is a crosslevel error
        too (FRA). [-]
    case, vehicle, track_class, traffic, curve, damping_ratio, force_reading
        As in :func:`railnb.assessment.assess` (the D1 reading is the strictest; the model
        "auto"). [-]

    Examples
    --------
    Three 12 mm dips at 160 km/h on FRA class 6 track, the 4 m one in one rail: each verdict with
    the criterion that governs it, read off the tables, and the same verdict from assess:

    >>> r = Ranking([4.0, 12.0, 25.0], ["one", "both", "both"], track_class=6)
    >>> j = r.judge([0.012, 0.012, 0.012], 160 / 3.6)
    >>> [round(float(u), 3) for u in j.utilisation]
    [0.579, 0.472, 0.406]
    >>> j.governed_by[0], bool(j.sure.all())
    ('EN 14363 wheel–rail contact force', True)
    >>> round(assessment.assess(4.0, 0.012, 160 / 3.6, track_class=6, rails="one").utilisation, 3)
    0.579
    """

    def __init__(self, wavelengths, rails="both", case=presets.CASE_STUDY, vehicle=None, *, track_class=None,
                 traffic="passenger", curve=None, damping_ratio=0.0, force_reading="strictest"):
        if not isinstance(case, presets.CaseStudy):
            raise ValueError("case must be railnb.presets.CASE_STUDY or a railnb.presets.build_case(...) result; "
                             f"got {type(case).__name__}")
        lam = np.atleast_1d(np.asarray(check("wavelengths", wavelengths, "m", limits.D1_TABLE_RANGE[0],
                                             limits.D1_TABLE_RANGE[1],
                                             hint="The ranking's table of the strictest D1 factor covers 0.5–500 m; "
                                                  "railnb.assessment.assess judges a dip outside it."), dtype=float))
        if lam.ndim != 1:
            raise ValueError(f"wavelengths [m] must be 1-D (one per dip); got shape {lam.shape}")
        rails = np.broadcast_to(np.asarray(rails, dtype=object), lam.shape)
        self.rails = np.array([limits.check_rails(r) for r in rails], dtype=object)
        self.wavelengths = lam
        self.track_class = None if track_class is None else limits.check_track_class(track_class)
        self.traffic = limits.check_traffic(traffic)
        self.zeta = float(check("damping_ratio", damping_ratio, "-", 0.0, 1.0, high_open=True))
        self.reading = assessment._reading_choice(force_reading)
        self.wheel = assessment.wheel_loads(case, vehicle, curve)
        _, curve_values = assessment._semi_static(self.wheel.Q, curve)
        moving = self.wheel.m_nsm + case.m_track
        self.period = float(track.natural_period(case.h_track, self.wheel.m_nsm, case.m_track))
        self.scale = case.h_track * self.wheel.m_nsm / moving  # F₀/α
        self.mass_ratio = self.wheel.m_nsm / moving
        self._d1 = np.asarray(limits.tabled_d1_factor(lam), dtype=float)
        self._fra = {}
        self.class_speed = None
        if self.track_class is not None:
            curved, cant = limits.curve_cant_deficiency(curve_values or None)
            for kind in ("one", "both"):  # a dip in one rail meets every row a dip in both does, and crosslevel's
                mine = self.rails == kind
                for name, lim in limits.fra_limits(self.track_class, rails=kind, curved=curved,
                                                   cant_deficiency=cant).items():
                    key = limits.fra_criterion_name(lim, self.track_class, name)
                    allowed = self._fra.setdefault(key, np.full(lam.shape, np.inf))
                    allowed[mine] = lim.value / limits._fra_factor(name, lam[mine])
            self.class_speed = assessment.class_speed_criterion(self.track_class, self.traffic)

    def __len__(self):
        return self.wavelengths.size

    def _increments(self, n):
        """(p, |min P/F₀|) per F₀ at n (paper's model): p by the reading compared; 0 where quasi-static."""
        top, low = np.zeros(n.shape), np.zeros(n.shape)
        live = n <= defect.N_MAX
        if live.any():
            x = np.clip(n[live], assessment._TABLE_N[0], defect.N_MAX)
            unfiltered, fall = assessment._from_table(x, self.zeta, self.mass_ratio)
            p = unfiltered
            if self.reading != "unfiltered":
                filtered = _filtered_top(x, self.zeta, self.mass_ratio, shock_spectrum.LOWPASS_CUTOFF * self.period)
                p = filtered if self.reading == "filtered" else np.maximum(unfiltered, filtered)
            top[live], low[live] = p, -fall
        return top, low

    def allowable(self, speed):
        """Each criterion's allowable sagitta at the line speed, and n, and whether the paper's model holds.

        Returns
        -------
        (dict, ndarray, ndarray)
            ``{name: α_c}`` [m] in assess's order (force, lift-off, D1, FRA rows), n [-], and
            True where n ≥ PAPER_MODEL_FROM_N (or quasi-static).
        """
        V = float(check("speed", speed, "m/s", 0.0, assessment._SPEED_MAX_KMH * assessment._KMH * (1 + 1e-12),
                        low_open=True))
        n = self.wavelengths / (V * self.period)
        paper = n >= assessment.PAPER_MODEL_FROM_N
        top, low = self._increments(n)
        raise_by = np.where(paper, 1.0, 1.0 / model_comparison.paper_model_border().lowest_ratio)
        room = float(limits.wheel_force_limit(V, self.wheel.Q).value) - self.wheel.outer
        _, force, lift, _ = assessment._allowable(self.scale * top * raise_by, self.scale * low * raise_by, room,
                                                  self.wheel.inner)
        criteria = {assessment.WHEEL_FORCE: np.asarray(force, dtype=float),
                    assessment.LIFT_OFF: np.asarray(lift, dtype=float),
                    limits.D1_CRITERION: float(limits.en13848_d1_limit(V).value) / self._d1}
        criteria.update(self._fra)
        return criteria, n, paper

    def judge(self, sagittas, speed) -> Judgement:
        """Every dip's verdict at the line speed ``speed`` [m/s], its sagitta ``sagittas`` [m, ≥ 0]."""
        alpha = np.broadcast_to(np.asarray(check("sagittas", sagittas, "m", 0.0), dtype=float), self.wavelengths.shape)
        criteria, n, paper = self.allowable(speed)
        names = list(criteria)
        allowed = np.vstack([criteria[c] for c in names])
        k = np.argmin(allowed, axis=0)  # ties: the first in assess's order, as Assessment.governing
        smallest = allowed[k, np.arange(alpha.size)]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.where(smallest > 0.0, alpha / smallest, np.where(alpha > 0.0, np.inf, 0.0))
        top, _ = self._increments(n)
        raise_by = np.where(paper, 1.0, 1.0 / model_comparison.paper_model_border().lowest_ratio)
        force = self.wheel.outer + alpha * self.scale * top * raise_by
        class_ok = True if self.class_speed is None else float(speed) <= float(self.class_speed[1].value) * (1 + 1e-12)
        lifted = alpha >= criteria[assessment.LIFT_OFF]
        acceptable = (u <= 1.0) & ~lifted & class_ok
        sure = paper & (np.abs(u - 1.0) > BAND)
        model = np.where(paper, "paper", "beam").astype(object)
        return Judgement(u, np.array(names, dtype=object)[k], smallest, force, acceptable, model, n, sure, criteria)

    def surely_pass_below(self, sagittas, speed, low, resolution=1.0 * assessment._KMH):
        """True for each dip whose dynamics surely pass at every speed from ``low`` up to ``speed`` [m/s].

        The geometry's limits only loosen as the speed falls (EN 13848-5's speed bands, FRA's
        class rows do not depend on it): the dynamics decide. They are read off the unfiltered table,
        times :data:`railnb.assessment.LOWPASS_OVERSHOOT` for a filtered reading, on a grid of
        ``resolution``; a dip for which that bound comes within BAND of a limit, or whose n falls
        below 2 on the way, is not surely passing: :func:`railnb.assessment.allowable_speed` is its answer.
        """
        alpha = np.broadcast_to(np.asarray(check("sagittas", sagittas, "m", 0.0), dtype=float), self.wavelengths.shape)
        hi = float(check("speed", speed, "m/s", 0.0, low_open=True))
        lo = float(check("low", low, "m/s", 0.0, hi, low_open=True))
        speeds = np.append(np.arange(lo, hi, float(check("resolution", resolution, "m/s", 0.0, low_open=True))), hi)
        n = self.wavelengths[:, None] / (speeds[None, :] * self.period)
        live = n <= defect.N_MAX
        x = np.clip(n, assessment._TABLE_N[0], defect.N_MAX)
        top, fall = assessment._from_table(x.ravel(), self.zeta, self.mass_ratio)
        factor = 1.0 if self.reading == "unfiltered" else assessment.LOWPASS_OVERSHOOT
        top = np.where(live, top.reshape(n.shape) * factor, 0.0)
        fall = np.where(live, -fall.reshape(n.shape), 0.0)
        room = np.asarray(limits.wheel_force_limit(speeds, self.wheel.Q).value, dtype=float) - self.wheel.outer
        force_ok = alpha[:, None] * self.scale * top <= (1.0 - BAND) * room[None, :]
        lift_ok = alpha[:, None] * self.scale * fall <= (1.0 - BAND) * self.wheel.inner
        paper = n >= assessment.PAPER_MODEL_FROM_N
        return np.all(force_ok & lift_ok & paper, axis=1)

    def allowable_speeds(self, sagittas, speed, low, resolution=1.0 * assessment._KMH):
        """Each dip's allowable speed read off the tables: the highest speed of a grid from ``low`` up to
        ``speed`` [m/s] (every ``resolution``) at and below which every verdict of :meth:`judge` passes;
        0 where the lowest fails. [m/s]

        Provisional where :meth:`judge` is (below n = 2 the paper's increment raised by the map's lowest
        ratio); :func:`railnb.assessment.allowable_speed` is the answer there.
        """
        alpha = np.broadcast_to(np.asarray(check("sagittas", sagittas, "m", 0.0), dtype=float), self.wavelengths.shape)
        hi = float(check("speed", speed, "m/s", 0.0, low_open=True))
        lo = float(check("low", low, "m/s", 0.0, hi, low_open=True))
        speeds = np.append(np.arange(lo, hi, float(check("resolution", resolution, "m/s", 0.0, low_open=True))), hi)
        allowed = np.zeros(alpha.shape)
        still = np.ones(alpha.shape, dtype=bool)
        for V in speeds:
            ok = self.judge(alpha, V).acceptable
            still &= ok
            allowed[still] = V
            if not still.any():
                break
        return allowed
