r"""The one-mass model of the wheel on the track, stepped exactly over a sampled profile.

Internal machinery of :mod:`railnb.irregularity` (its time-domain functions): the model

.. math:: M \ddot z + \Gamma \dot z + h z = -m\, \ddot\eta(t),
          \qquad M = m + m_{TRACK},

driven by the profile η taken **linear between its samples** (time step dt). Such a profile
has a kink at every sample, so η̈ is a train of impulses and ż jumps at the samples by
−(m/M)·(the jump of η̇). The impulses vanish in the variable q = z + (m/M)·η:

.. math:: M \ddot q + \Gamma \dot q + h q = g(t) = \frac{m}{M}\left(\Gamma \dot\eta + h\, \eta\right),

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
from scipy import signal


class Response(NamedTuple):
    """The model's state at the samples. [m], [m/s], [m/s²]"""

    z: np.ndarray  #: track deflection
    dz: np.ndarray  #: its velocity (mean of both sides where it jumps)
    ddeta: np.ndarray  #: the profile's curvature in time, η̈ (per step)


#: Taylor terms of :func:`_expm` after scaling to a 1-norm ≤ 1: the first left out, 1/25!,
#: is 6e-26. [-]
_TAYLOR_TERMS = 24


def _expm(a):
    """exp(a) of a small, well-balanced square matrix: scaling and squaring of its Taylor series.

    ``scipy.linalg.expm`` goes through scipy's own OpenBLAS, which then keeps a worker
    thread spinning on another core for ~0.1 s after each call: in the browser, on two cores,
    that core serves the browser and the server, and notebook 08's kernel took twice its own
    thread's CPU time for a slider step (60–120 ms of CPU against 32–60). Products of 4 × 4
    matrices in numpy start no thread. The series, on a / 2^s of 1-norm ≤ 1, is within 1e-25
    of the exponential; each squaring can double the rounding error, so the caller balances
    the matrix first (:func:`_step_matrices`).
    """
    norm = float(np.abs(a).sum(axis=0).max())
    squarings = math.ceil(math.log2(norm)) if norm > 1.0 else 0
    x = a / 2.0**squarings
    term = np.eye(a.shape[0])
    total = term.copy()
    for k in range(1, _TAYLOR_TERMS + 1):
        term = term @ x / k
        total += term
    for _ in range(squarings):
        total = total @ total
    return total


def _step_matrices(dt, h, M, gamma):
    """Φ, det Φ, Γ_a, Γ_b of one step for the state (q, q̇) and the forcing g (module docstring).

    The exponential is taken of the matrix balanced by D = diag(1, ω, Mω, Mω), ω = √(h/M)
    (exp(D⁻¹AD) = D⁻¹ exp(A) D): its entries are then ω·dt, 2ζω·dt and dt, not h/M·dt, so
    its norm is that of the motion in one step and :func:`_expm` squares it a few times, not
    ten. Against the exponential in 60-digit arithmetic, for h from 2e7 to 3e8 N/m, ζ from 0 to
    2 and steps from 1 µs to 0.1 s, each column's error relative to its largest entry was at
    most 1.4e-12 (scipy's expm: 9.8e-13), 1.8e-13 for steps up to 20 ms (scipy's: 6.4e-14);
    ``tests/test_irregularity.py`` holds it to scipy's."""
    w = math.sqrt(h / M)
    balanced = np.zeros((4, 4))
    balanced[:2, :2] = [[0.0, w], [-w, -gamma / M]]
    balanced[1, 2] = balanced[2, 3] = 1.0
    e = _expm(balanced * dt)
    scale = np.array([1.0, w, M * w, M * w])
    e = e * scale[:, None] / scale[None, :]  # D exp(D⁻¹AD) D⁻¹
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
