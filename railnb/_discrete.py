"""The one-mass model of the wheel on the track, stepped exactly over a sampled profile.

Internal machinery of :mod:`railnb.irregularity` (its time-domain functions): the model

.. math:: M \\ddot z + \\Gamma \\dot z + h z = -m\\, \\ddot\\eta(t),
          \\qquad M = m + m_{TRACK},

driven by the profile η taken **linear between its samples** (time step dt). Such a profile
has a kink at every sample, so η̈ is a train of impulses and ż jumps at the samples by
−(m/M)·(the jump of η̇). The impulses vanish in the variable q = z + (m/M)·η:

.. math:: M \\ddot q + \\Gamma \\dot q + h q = g(t) = \\frac{m}{M}\\left(\\Gamma \\dot\\eta + h\\, \\eta\\right),

whose forcing g is linear on each step (η linear, η̇ constant) and jumps only at the
samples. The state (q, q̇) is therefore advanced exactly by one matrix exponential per
step: x_{j+1} = Φ x_j + Γ_a g_j + Γ_b ġ_j with g_j, ġ_j the value at the start of the
step and the slope of g on it (the top-right blocks of exp([[A, B, 0], [0, 0, 1],
[0, 0, 0]]·dt)). The recursions run as ``scipy.signal.lfilter`` calls, one per input and
output (the transfer functions of the discrete system, ``scipy.signal.ss2tf``).

At a sample, where ż jumps, :func:`respond` returns the mean of its values just before and
just after; the curvature η̈ there is the impulse spread over one step, the second
difference of the samples / dt². Both are what the smooth profile through the samples
tends to as dt → 0; for a wavelength λ sampled every Δx the piecewise-linear profile
differs from the smooth one by the factor sinc²(Δx/λ) (0.985 at 15 samples per
wavelength).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy import linalg, signal


class Response(NamedTuple):
    """The model's state at the samples. [m], [m/s], [m/s²]"""

    z: np.ndarray  #: track deflection
    dz: np.ndarray  #: its velocity (mean of both sides where it jumps)
    ddeta: np.ndarray  #: the profile's curvature in time, η̈ (per step)


def _step_matrices(dt, h, M, gamma):
    """Φ, det Φ, Γ_a, Γ_b of one step for the state (q, q̇) and the forcing g (module docstring)."""
    big = np.zeros((4, 4))
    big[:2, :2] = [[0.0, 1.0], [-h / M, -gamma / M]]
    big[1, 2] = 1.0 / M
    big[2, 3] = 1.0
    e = linalg.expm(big * dt)
    return e[:2, :2], math.exp(-gamma / M * dt), e[:2, 2], e[:2, 3]


def _drive(phi, det, gamma_in, row, u):
    """y_j = row · x_j of x_{j+1} = Φ x_j + Γ u_j, x_0 = 0, by lfilter.

    The transfer function row·adj(zI − Φ)·Γ / det(zI − Φ), its coefficients written out
    (``scipy.signal.ss2tf`` goes through the poles, which lose digits when they crowd
    near z = 1 at small steps); det Φ = exp(−Γ dt/M) exactly."""
    (p11, p12), (p21, p22) = phi
    g1, g2 = gamma_in
    c1, c2 = row
    b = [0.0, c1 * g1 + c2 * g2, c1 * (p12 * g2 - p22 * g1) + c2 * (p21 * g1 - p11 * g2)]
    return signal.lfilter(b, [1.0, -(p11 + p22), det], u)


def respond(eta, dt, h, m, M, zeta, from_rest):
    """z, ż and η̈ at the samples of ``eta`` (module docstring).

    ``from_rest``: the track at rest at the first sample, the profile level before it and
    after the last one. Otherwise the stationary response of the profile repeated
    periodically (as :func:`railnb.irregularity.random_profile` makes it): the model runs in
    over the profile's own tail until the transient is below 1e-9 of its start. ``zeta`` > 0
    there.
    """
    eta = np.asarray(eta, dtype=float)
    gamma = 2.0 * zeta * math.sqrt(h * M)
    if from_rest:
        run = 0
        # A level profile gives no response: measure η from its first sample.
        ext = np.concatenate((eta - eta[0], [eta[-1] - eta[0]]))
    else:
        w_n = math.sqrt(h / M)
        run = int(math.ceil(-math.log(1e-9) / (zeta * w_n * dt))) + 1
        ext = np.concatenate((np.take(eta, np.arange(-run, 0), mode="wrap"), eta, eta[:1]))
    slope = np.diff(ext) / dt  # η̇ on the step after each sample
    level = ext[:-1]
    k = m / M
    g0 = k * (gamma * slope + h * level)  # g at the start of each step
    g1 = k * h * slope  # its slope on the step
    phi, det, ga, gb = _step_matrices(dt, h, M, gamma)
    q, dq = (_drive(phi, det, ga, row, g0) + _drive(phi, det, gb, row, g1) for row in ((1.0, 0.0), (0.0, 1.0)))
    before = np.concatenate(([0.0], slope[:-1]))  # η̇ on the step before each sample
    z = q - k * level
    dz = dq - k * 0.5 * (before + slope)
    ddeta = (slope - before) / dt
    return Response(z[run:], dz[run:], ddeta[run:])
