"""The fast machinery of :mod:`railnb.interaction`: a periodic track in Bloch modes,
integrated exactly between time steps, with the wheel and its contact solved per step.

What is chosen, and why
-----------------------
The track is linear and periodic (one rail span, pad, sleeper and foundation repeated);
only the contact is not. So the track is reduced once, exactly, and the time loop only
carries what the contact needs:

* **A ring of spans, in Bloch modes.** The rail is a finite-element beam on ``n_spans``
  spans closed into a ring (no ends, so no end reflections; a wave that runs round the
  ring comes back damped over the ring's length, which the tests double). A ring of
  identical cells decouples exactly into one small problem per wavenumber
  q_j = 2πj/n_spans (Bloch/Floquet): the eigenvalue problem of the whole track, of size
  2·n_spans·(2e + 1), becomes n_spans problems of size 2(2e + 1) (e elements per span),
  solved in one batched ``numpy.linalg.eig``: milliseconds where a dense eigen-solution
  of the track would take seconds. Damping is not proportional (pad and ballast), so the
  modes are the complex modes of the first-order form, with their left eigenvectors.
  The modes of q and −q are complex conjugates: only 0 ≤ j ≤ n_spans/2 are kept, with
  weight 2 for the inner ones.
* **Modal truncation with a static residual.** Modes above ``cut`` (rad/s; the caller
  passes 4× the higher of the pinned–pinned and contact frequencies, ~5.7 kHz for the
  case study, which keeps 262 of 792 modes) are dropped and their quasi-static share of
  the rail's compliance at the contact is added back exactly (the residual flexibility,
  from the static Bloch solution): what is far above the contact's dynamics responds
  as a spring (doubling or halving ``cut`` moves the peak force by < 0.05 %). The residual
  includes the element's own share under a load between its nodes (the element clamped at
  both ends, :meth:`BlochTrack.interior_compliance`), which the shape functions, those of
  the unloaded beam, leave out: with it the static deflection is exact anywhere, and on the
  Euler–Bernoulli rail the contact force no longer ripples as the wheel passes the elements
  (a Timoshenko rail's softer elements need more of them: :class:`DiscreteTrack`).
* **Exact integration between steps.** Each kept mode is a first-order linear equation
  η' = λη + I(x(t))·P(t); with the modal load I·P taken linear over a step (first-order
  hold) its solution over Δt is exact: unconditionally stable, no numerical damping, no
  period error of the track — the only discretisation errors are the hold and the
  contact's sampling, second order in Δt (the tests halve Δt).
* **One span's coefficients, reused.** The time step puts a whole number of steps in a
  span, so the wheel's positions within a span repeat; a shift by one span multiplies
  a Bloch mode's coefficients by e^{∓iq}. The mode shapes at the wheel, the step
  responses and the static residual are computed for one span only, and the modal
  state is carried in the current span's frame, rotated by e^{iq} at each span's end.
* **The contact solved implicitly, block by block.** Over a block of 32 steps the rail
  deflection under the wheel is affine in the block's contact forces: a free part from
  the state at the block's start (one real matrix–vector product) plus a
  lower-triangular matrix on the forces (computed once per block position in the span).
  Stepping through the block, each step's Hertz law is one monotone scalar equation in
  P_{n+1}, solved by Newton from above; P is exactly 0 whenever the wheel is clear of
  the rail. Only scalars are stepped one by one in Python; the modal state is updated
  once per block.
* **No start-up transient.** The run starts in the periodic steady state of the wheel
  on the perfect rail (:func:`periodic_state`: harmonic balance over one span, contact
  linearised about Q), not from the static deflection, from which the wheel would ring
  for metres at speed.

Why not the alternatives: a direct implicit integration of the full finite track
(Newmark with a factorisation reused every step, as the peers do) needs two sparse
solves a step because the load vector moves (benchmarked side by side in
``benchmarks/interaction.py``); a Green's-function convolution needs the response at
the moving point for every starting position in a span and memory as long as the
track's ringing; a dense modal reduction of the finite track costs seconds of
eigen-solution per track change, where the Bloch ring costs milliseconds, so that a
slider that changes the pad or the ballast recomputes in well under a second.

Sign conventions: displacements positive downward; the contact force P compressive
positive pushes the rail down and the wheel up.
"""

from __future__ import annotations

import math
import threading
import weakref

import numpy as np
from scipy import linalg

# ---------------------------------------------------------------------------------------
# Beam elements
# ---------------------------------------------------------------------------------------


def element_matrices(EI, m, h, shear_stiffness=None, rotary_inertia=0.0):
    """Stiffness and consistent mass of one beam element of length h, DOFs (w₁, θ₁, w₂, θ₂).

    Euler–Bernoulli (Hermite cubics) when ``shear_stiffness`` is None; otherwise the
    Timoshenko element with interdependent interpolation (Friedman & Kosmatka 1993),
    φ = 12EI/(κGA h²), which reduces to the former at φ = 0.
    """
    phi = 0.0 if shear_stiffness is None else 12.0 * EI / (shear_stiffness * h * h)
    f = 1.0 + phi
    k = element_stiffness(EI, h, shear_stiffness)
    p = phi
    m11 = 13 / 35 + 7 * p / 10 + p * p / 3
    m12 = (11 / 210 + 11 * p / 120 + p * p / 24) * h
    m13 = 9 / 70 + 3 * p / 10 + p * p / 6
    m14 = -(13 / 420 + 3 * p / 40 + p * p / 24) * h
    m22 = (1 / 105 + p / 60 + p * p / 120) * h * h
    m24 = -(1 / 140 + p / 60 + p * p / 120) * h * h
    mt = m * h / f**2 * np.array(
        [
            [m11, m12, m13, m14],
            [m12, m22, -m14, m24],
            [m13, -m14, m11, -m12],
            [m14, m24, -m12, m22],
        ]
    )
    if rotary_inertia:
        r1 = 6 / 5
        r2 = (1 / 10 - p / 2) * h
        r3 = (2 / 15 + p / 6 + p * p / 3) * h * h
        r4 = (-1 / 30 - p / 6 + p * p / 6) * h * h
        mt = mt + rotary_inertia / (f**2 * h) * np.array(
            [[r1, r2, -r1, r2], [r2, r3, -r2, r4], [-r1, -r2, r1, -r2], [r2, r4, -r2, r3]]
        )
    return k, mt


def element_stiffness(EI, h, shear_stiffness=None):
    """Stiffness of beam elements of lengths h (a number or an array), DOFs (w₁, θ₁, w₂, θ₂):
    (4, 4), or (..., 4, 4) for an array; Euler–Bernoulli, or with ``shear_stiffness`` the
    interdependent Timoshenko element (:func:`element_matrices`)."""
    h = np.asarray(h, dtype=float)
    phi = 0.0 if shear_stiffness is None else 12.0 * EI / (shear_stiffness * h * h)
    c = EI / ((1.0 + phi) * h**3)
    one = np.ones_like(h)
    rows = [
        [12.0 * one, 6 * h, -12.0 * one, 6 * h],
        [6 * h, (4 + phi) * h * h, -6 * h, (2 - phi) * h * h],
        [-12.0 * one, -6 * h, 12.0 * one, -6 * h],
        [6 * h, (2 - phi) * h * h, -6 * h, (4 + phi) * h * h],
    ]
    return c[..., None, None] * np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def shape_values(xi, h, phi):
    """Displacement shape functions of the element at the fraction x/h ∈ [0, 1] along it, (..., 4)."""
    xi = np.asarray(xi, dtype=float)
    x2, x3 = xi * xi, xi**3
    f = 1.0 + phi
    return np.stack(
        [
            (2 * x3 - 3 * x2 - phi * xi + f) / f,
            h * (x3 - (2 + phi / 2) * x2 + (1 + phi / 2) * xi) / f,
            (-2 * x3 + 3 * x2 + phi * xi) / f,
            h * (x3 - (1 - phi / 2) * x2 - (phi / 2) * xi) / f,
        ],
        axis=-1,
    )


# ---------------------------------------------------------------------------------------
# The periodic track in Bloch modes
# ---------------------------------------------------------------------------------------


class BlochTrack:
    """A ring of ``n_spans`` identical spans, decomposed into complex Bloch modes.

    Cell DOFs: rail node i = 0..e−1 at x = i·h (w at 2i, θ at 2i+1), node 0 above the
    sleeper; the sleeper's w at 2e. Rail displacement at any x from the element's shape
    functions; the pad force at any sleeper from (w₀ − w_s, ẇ₀ − ẇ_s).
    """

    def __init__(self, EI, rail_mass, spacing, kp, cp, ms, kb, cb, elements, n_spans,
                 shear_stiffness=None, rotary_inertia=0.0):
        e, d = elements, 2 * elements + 1
        h = spacing / e
        self.e, self.d, self.h, self.spacing, self.n_spans = e, d, h, spacing, n_spans
        self.kp, self.cp = kp, cp
        self.EI, self.shear = EI, shear_stiffness
        self.phi = 0.0 if shear_stiffness is None else 12.0 * EI / (shear_stiffness * h * h)
        ke, me = element_matrices(EI, rail_mass, h, shear_stiffness, rotary_inertia)
        # Wavenumbers kept: 0 ≤ j ≤ n_spans/2, weights 1 at q = 0 and q = π, else 2.
        j = np.arange(n_spans // 2 + 1)
        self.q = 2.0 * np.pi * j / n_spans
        w = np.full(j.size, 2.0)
        w[0] = 1.0
        if n_spans % 2 == 0:
            w[-1] = 1.0
        self.weights = w
        nq = j.size
        K = np.zeros((nq, d, d), complex)
        M = np.zeros((nq, d, d), complex)
        C = np.zeros((nq, d, d), complex)
        for i in range(e - 1):
            sl = slice(2 * i, 2 * i + 4)
            K[:, sl, sl] += ke
            M[:, sl, sl] += me
        a, b0 = [2 * e - 2, 2 * e - 1], [0, 1]
        ph = np.exp(1j * self.q)[:, None, None]
        for mat, el in ((K, ke), (M, me)):
            mat[:, a[0]:a[1] + 1, a[0]:a[1] + 1] += el[:2, :2]
            mat[:, 0:2, 0:2] += el[2:, 2:]
            mat[:, a[0]:a[1] + 1, 0:2] += el[:2, 2:] * ph
            mat[:, 0:2, a[0]:a[1] + 1] += el[2:, :2] * np.conj(ph)
        s = 2 * e
        for mat, top, bottom in ((K, kp, kb), (C, cp, cb)):
            mat[:, 0, 0] += top
            mat[:, 0, s] -= top
            mat[:, s, 0] -= top
            mat[:, s, s] += top + bottom
        M[:, s, s] += ms
        self.K = K
        # First-order form s' = S s + [0; M⁻¹ f], s = [u; u'].
        Minv = np.linalg.inv(M)
        S = np.zeros((nq, 2 * d, 2 * d), complex)
        S[:, :d, d:] = np.eye(d)
        S[:, d:, :d] = -Minv @ K
        S[:, d:, d:] = -Minv @ C
        lam, psi = np.linalg.eig(S)
        psi_inv = np.linalg.inv(psi)
        self.lam = lam  # (nq, 2d)
        self.out_u = psi[:, :d, :]  # û = out_u @ η, (nq, d, 2d)
        self.out_v = psi[:, d:, :]  # û'
        self.inp = psi_inv[:, :, d:] @ Minv  # η' = λη + inp @ f̂, (nq, 2d, d)
        self.Kinv = np.linalg.inv(K)

    # --- where the wheel is -------------------------------------------------------------
    def locate(self, x):
        """Cell, element, local coordinate, and the 4 (cell offset, local DOF) of x ≥ 0."""
        x = np.asarray(x, dtype=float)
        ring = self.spacing * self.n_spans
        x = np.mod(x, ring)
        pos = x / self.h
        k = np.floor(pos).astype(int)
        k = np.minimum(k, self.e * self.n_spans - 1)  # x at (or a rounding under) the ring's end
        xi = pos - k  # after the clamp: there the end of the last element, not its start
        cell, elem = np.divmod(k, self.e)
        last = elem == self.e - 1
        dofs = np.stack([2 * elem, 2 * elem + 1, np.where(last, 0, 2 * elem + 2),
                         np.where(last, 1, 2 * elem + 3)], axis=-1)
        cells = np.stack([cell, cell, np.where(last, (cell + 1) % self.n_spans, cell),
                          np.where(last, (cell + 1) % self.n_spans, cell)], axis=-1)
        return xi, dofs, cells

    def load_vectors(self, x):
        """f̂_j(x) for a unit downward point load at x: (N, nq, d) complex."""
        xi, dofs, cells = self.locate(x)
        N = shape_values(xi, self.h, self.phi)  # (N, 4)
        phase = np.exp(-1j * self.q[None, None, :] * cells[:, :, None])  # (N, 4, nq)
        f = np.zeros((xi.size, self.q.size, self.d), complex)
        rows = np.arange(xi.size)[:, None]
        for c in range(4):
            f[rows[:, 0], :, dofs[:, c]] += N[:, c, None] * phase[:, c, :]
        return f / math.sqrt(self.n_spans)

    def modal_rows(self, x, seat_cells, jq, km):
        """For the modes (jq, km): the modal load of a unit load at each x (I), the
        unweighted rail deflection under it (O) and the pad force at ``seat_cells`` (S),
        each (N, K), built from the four shape functions without the (N, nq, d) arrays."""
        xi, dofs, cells = self.locate(x)
        N = shape_values(xi, self.h, self.phi)  # (N, 4)
        q = self.q[jq]
        inp = self.inp[jq, km, :]  # (K, d)
        out = self.out_u[jq, :, km]  # (K, d)
        I = np.zeros((xi.size, q.size), complex)
        O = np.zeros((xi.size, q.size), complex)
        for c in range(4):
            ph = np.exp(-1j * np.outer(cells[:, c], q)) * N[:, c, None]
            I += ph * inp[:, dofs[:, c]].T
            O += np.conj(ph) * out[:, dofs[:, c]].T
        s = 2 * self.e
        row = self.kp * (self.out_u[jq, 0, km] - self.out_u[jq, s, km]) + self.cp * (
            self.out_v[jq, 0, km] - self.out_v[jq, s, km])  # (K,)
        S = np.exp(1j * np.outer(np.asarray(seat_cells), q)) * row
        scale = 1.0 / math.sqrt(self.n_spans)
        return I * scale, O * scale, S * scale

    def seat_vectors(self, cell):
        """Output row of the pad force at sleeper ``cell``: (N, nq, 2d) on η (complex)."""
        cell = np.asarray(cell)
        ph = np.exp(1j * self.q[None, :] * cell[:, None]) / math.sqrt(self.n_spans)  # (N, nq)
        s = 2 * self.e
        row = self.kp * (self.out_u[:, 0, :] - self.out_u[:, s, :]) + self.cp * (
            self.out_v[:, 0, :] - self.out_v[:, s, :])  # (nq, 2d)
        return ph[:, :, None] * row[None]

    def static_seat(self, x, cell, f=None):
        """Static pad force at sleeper ``cell`` for a unit load at x (exact)."""
        f = self.load_vectors(x) if f is None else f
        u = np.einsum("qab,nqb->nqa", self.Kinv, f)
        s = 2 * self.e
        ph = np.exp(1j * self.q[None, :] * np.asarray(cell)[:, None]) / math.sqrt(self.n_spans)
        val = self.kp * (u[:, :, 0] - u[:, :, s]) * ph
        return (val * self.weights).sum(axis=1).real

    def static_compliance(self, x, f=None):
        """Rail deflection at x under a unit static load at x (exact): (N,).

        The nodal solution of these elements is exact in statics (for Euler–Bernoulli and
        the interdependent Timoshenko element alike), but their shape functions between
        the nodes are the unloaded beam's: under a load inside an element the rail also
        bends (and shears) between the element's nodes. That share, the deflection of the
        element clamped at both ends (:meth:`interior_compliance`), is added; it is quasi-
        static far above the contact's dynamics (the clamped element's first mode is tens
        of kHz), so it also belongs in the static residual of the time loop. Without it
        the contact force rippled at the element-passing frequency (by up to 21 % of its
        sleeper-passing ripple on the Euler–Bernoulli rail at ℓ/4, and 2.5 times the converged
        ripple on the Timoshenko rail, whose shear kinks the deflection under the load)."""
        f = self.load_vectors(x) if f is None else f
        u = np.einsum("qab,nqb->nqa", self.Kinv, f)
        nodal = (np.einsum("nqa,nqa->nq", np.conj(f), u).real * self.weights).sum(axis=1)
        return nodal + self.interior_compliance(x)

    def interior_compliance(self, x):
        """Deflection at x under a unit load at x of x's element clamped at both ends: (N,).

        Exact for the element's beam theory: the element split at the load into two
        elements of lengths a and b (nodally exact), their shared node's 2 × 2 stiffness
        inverted; a³b³/(3EJh³) for Euler–Bernoulli. 0 at the nodes."""
        xi = self.locate(x)[0]
        a, b = xi * self.h, (1.0 - xi) * self.h
        # at a node, or so near one that a³b³ is below any rounding of the nodal part (and
        # the 2 × 2 stiffness would overflow): 0
        inside = (np.minimum(xi, 1.0 - xi) > 1e-9)
        a, b = np.where(inside, a, 1.0), np.where(inside, b, 1.0)
        # the shared node: the end of the element before the load, the start of the one after
        k = (element_stiffness(self.EI, a, self.shear)[..., 2:, 2:]
             + element_stiffness(self.EI, b, self.shear)[..., :2, :2])
        det = k[..., 0, 0] * k[..., 1, 1] - k[..., 0, 1] * k[..., 1, 0]
        return np.where(inside, k[..., 1, 1] / det, 0.0)


# ---------------------------------------------------------------------------------------
# The wheel: a small linear system stepped exactly with the same first-order hold
# ---------------------------------------------------------------------------------------


def wheel_stepper(mass, dt, suspension=None):
    """Exact step of the wheel (and bogie) under P (up on the wheel) and a constant Q.

    State [u_w, u_b, v_w, v_b] (or [u_w, v_w]); returns (Φ, Γ0, Γ1, Γq) with
    x_{n+1} = Φ x_n + Γ0 P_n + Γ1 P_{n+1} + Γq Q, P linear over the step.
    """
    if suspension is None:
        A = np.array([[0.0, 1.0], [0.0, 0.0]])
        B = np.array([0.0, -1.0 / mass])
        Bq = np.array([0.0, 1.0 / mass])
    else:
        k, c, mb = suspension
        A = np.zeros((4, 4))
        A[0, 2] = A[1, 3] = 1.0
        A[2, :] = [-k / mass, k / mass, -c / mass, c / mass]
        A[3, :] = [k / mb, -k / mb, c / mb, -c / mb]
        B = np.array([0.0, 0.0, -1.0 / mass, 0.0])
        Bq = np.array([0.0, 0.0, 1.0 / mass, 0.0])
    n = A.shape[0]
    # Augmented exponential: [[A, B, Bq], [0, 0, I/dt-ramp]] gives the hold integrals.
    big = np.zeros((n + 3, n + 3))
    big[:n, :n] = A * dt
    big[:n, n] = B * dt  # input P, linear over the step: P_n + (P_{n+1} − P_n) t/dt
    big[:n, n + 2] = Bq * dt
    big[n, n + 1] = 1.0
    ex = linalg.expm(big)
    phi = ex[:n, :n]
    g_ramp = ex[:n, n + 1]  # response to the ramp (P_{n+1} − P_n)
    g_const = ex[:n, n]  # response to a constant P_n
    gq = ex[:n, n + 2]
    return phi, g_const - g_ramp, g_ramp, gq


# ---------------------------------------------------------------------------------------
# The time loop
# ---------------------------------------------------------------------------------------


def _wheel_receptance(mass, suspension):
    """Y(ω): wheel displacement per downward force on it (and the bogie's, or None)."""
    if suspension is None:
        return lambda w: (-1.0 / (mass * w * w), None)
    k, c, mb = suspension

    def y(w):
        s = k + 1j * w * c
        det = (s - mass * w * w) * (s - mb * w * w) - s * s
        return (s - mb * w * w) / det, s / det

    return y


def periodic_state(I, O, r, lam, rot, M, Q, kh, receptance, dt, harmonics=12):
    """The steady state of the wheel (or a constant load Q) running on the flat track.

    Harmonic balance over one span of M steps (period T = MΔt, ω_s = 2π/T), with the
    contact linearised about Q (k_H; the ripple is ~1 % of Q, its error ~1e-4 of it).
    Each force harmonic P_h e^{ihω_s t} is run through the time-stepping scheme itself
    for one span, from rest, every mode at once; the span's periodicity (the modal
    state at its end, rotated into the next span's frame, is the state at its start)
    closes each mode exactly, ζ₀ = rot·u/(1 − rot·e^M), so the answer is the scheme's own
    periodic solution, not a continuous approximation of it. The rail under the wheel
    then answers at every harmonic p,

        z_p = ½(C[p, h] P_h + conj(C[−p, h] P_h)) + Σ_h r_{p−h} P_h,

    with P_0 = Q (the wheel's mean balance) and, for p ≠ 0, P_p = k_H(u_p − z_p), the
    wheel u_p = −Y(pω_s)·P_p; ``lam`` holds the modes' λ [1/s]. Returns the modal state at
    the span's start, P(0) and the wheel's velocity (and for a suspension the bogie's offset
    and velocity).
    """
    ws = 2 * np.pi / (M * dt)
    # The steady state is smooth on the scale of a span: balance it on every s-th step
    # (128 to 255 a span, s a power of two dividing M), with the scheme's weights for sΔt,
    # from the modes' λ themselves: λ recovered as log(e^{λΔt})/Δt would be off by a
    # multiple of 2πi/Δt for a mode that turns more than half a cycle in a step.
    s = 1
    while M % (2 * s) == 0 and M // (2 * s) >= 128:
        s *= 2
    e, a0, a1 = hold_weights(lam, s * dt)
    if s > 1:
        I, O, r = I[::s], O[::s], r[::s]
        M //= s
    H = int(min(harmonics, (M - 1) // 8)) if kh is not None else 0
    hh = np.arange(-H, H + 1)
    m = np.arange(M + 1)
    wave = np.exp(2j * np.pi * np.outer(m, hh) / M)  # P^(h) at the steps, (M+1, 2H+1)
    # From rest over one span: ζ̃_{m+1} = e ζ̃_m + a0 I_m P_m + a1 I_{m+1} P_{m+1}.
    Zt = np.zeros((e.size, hh.size), complex)
    c_tilde = np.empty((M, hh.size), complex)
    c_tilde[0] = 0.0
    ea0, ea1 = a0[:, None], a1[:, None]
    ee = e[:, None]
    g_prev = I[0][:, None] * wave[0]
    for k in range(M):
        g_next = I[k + 1][:, None] * wave[k + 1]
        Zt = ee * Zt + ea0 * g_prev + ea1 * g_next
        g_prev = g_next
        if k + 1 < M:
            c_tilde[k + 1] = np.einsum("k,kh->h", O[k + 1], Zt)
    eM = e**M
    zeta0 = (rot[:, None] * Zt) / (1.0 - rot * eM)[:, None]  # (K, 2H+1) per unit P_h
    epow = e[None, :] ** m[:M, None]  # (M, K)
    c = c_tilde + np.einsum("mk,kh->mh", O[:M] * epow, zeta0)
    if kh is None:
        return zeta0[:, H] * Q, Q, None
    Tm = (np.fft.fft(c, axis=0) / M)[hh % M]  # (2H+1 outputs p, 2H+1 inputs h)
    rn = np.fft.fft(r[:M]) / M
    Rm = rn[(hh[:, None] - hh[None, :]) % M]
    Yw = np.array([receptance(p * ws)[0] if p else 0.0 for p in hh])

    def residual(x):
        Pv = np.empty(2 * H + 1, complex)
        Pv[H] = Q
        Pv[H + 1:] = x[0::2] + 1j * x[1::2]
        Pv[:H] = np.conj(Pv[H + 1:][::-1])
        c = Tm @ Pv
        zp = 0.5 * (c + np.conj(c[::-1])) + Rm @ Pv
        res = (Pv * (1 + kh * Yw) + kh * zp)[H + 1:]
        return np.stack([res.real, res.imag], axis=1).ravel(), Pv

    r0, _ = residual(np.zeros(2 * H))
    Jm = np.empty((2 * H, 2 * H))
    for i in range(2 * H):
        unit = np.zeros(2 * H)
        unit[i] = 1.0
        Jm[:, i] = residual(unit)[0] - r0
    x = np.linalg.solve(Jm, -r0)
    _, Pv = residual(x)
    zeta = zeta0 @ Pv
    P0 = float(Pv.sum().real)
    uw = np.array([-receptance(p * ws)[0] * Pv[H + p] if p else 0.0 for p in hh])
    vw = float((1j * hh * ws * uw).sum().real)
    ub = np.array([-(receptance(p * ws)[1] or 0.0) * Pv[H + p] if p else 0.0 for p in hh])
    off = float((uw - ub).sum().real)
    vb = float((1j * hh * ws * ub).sum().real)
    return zeta, P0, (vw, off, vb)


#: |λΔt| below which :func:`hold_weights` sums φ₂'s series; its terms to z²⁰/22! leave out
#: less than 1/23! = 4e-23 of φ₂ ≥ 0.3 there. [-]
_SERIES_BELOW = 1.0
_SERIES_TERMS = 21


def hold_weights(lam, dt):
    """Exact first-order-hold weights of η' = λη + g(t): η₁ = e η₀ + a0 g₀ + a1 g₁.

    With z = λΔt, e = eᶻ, a1 = Δt φ₂(z) and a0 = Δt (φ₁(z) − φ₂(z)), where
    φ₁ = (eᶻ − 1)/z and φ₂ = (eᶻ − 1 − z)/z². For |z| < 1 φ₂ is summed as its series
    Σ zʲ/(j + 2)! and φ₁ = 1 + z φ₂: the quotients there would lose about −log₁₀|z|² of
    the 16 digits to cancellation (2e-8 of φ₂ at |z| = 1e-4). Above it φ₁ and φ₂ lose a few
    units of rounding at most, the modes being damped (|eᶻ| ≤ 1); a0 ∝ φ₁ − φ₂ about |z|
    units (2.6e-15 at z = −50), which the fast modes' quasi-static response does not feel."""
    z = lam * dt
    e = np.exp(z)
    small = np.abs(z) < _SERIES_BELOW
    x = np.where(small, z, 0.0)
    series = np.full(np.shape(z), 1.0 / math.factorial(_SERIES_TERMS + 1), complex)
    for j in range(_SERIES_TERMS - 2, -1, -1):  # Horner, down to the term 1/2!
        series = series * x + 1.0 / math.factorial(j + 2)
    zs = np.where(small, 1.0, z)
    phi1 = np.where(small, 1.0 + x * series, (e - 1) / zs)
    phi2 = np.where(small, series, (phi1 - 1) / zs)
    a1 = dt * phi2
    a0 = dt * (phi1 - phi2)
    return e, a0, a1


def _real_rows(A):
    """Rows of a complex (B, K) matrix as real (B, 2K) rows acting on a complex vector's
    float view: Re(A x) = _real_rows(A) @ x.view(float). Real matrix–vector products
    stay fast where complex ones, on a threaded BLAS on a shared machine, cost
    milliseconds a call in thread hand-offs (measured: a 15x slower run)."""
    out = np.empty((A.shape[0], 2 * A.shape[1]))
    out[:, 0::2] = A.real
    out[:, 1::2] = -A.imag
    return out


#: How many span set-ups (:func:`_span_setup`) a track keeps: a root-find on the sagitta asks for
#: one again and again (the same speed, wavelength and run-in; both wheels of an axle share it), a
#: speed scan for a new one each. Each holds megabytes (its block matrices most).
_SETUPS_KEPT = 2


class _SpanSetup:
    """What a run needs before its first step, for one wheel track through a span: the modes
    kept, the scheme's weights, the modal rows and static residuals at the span's positions,
    the block matrices (filled as the runs ask for them) and the periodic steady states.

    None of it depends on the profile under the wheel: runs that differ only in the dip's
    depth share it (:func:`_span_setup` keeps it for the track). Read-only once built, but
    for its two caches, which only grow."""

    def __init__(self, track, x0, dt, per_span, cut, block):
        lam = track.lam
        keep = np.abs(lam) <= (np.inf if cut is None else cut)
        jq, km = np.nonzero(keep)
        self.lam_k = lam_k = lam[jq, km]
        wts = track.weights[jq]
        self.e_k, self.a0_k, self.a1_k = e_k, a0_k, a1_k = hold_weights(lam_k, dt)
        self.rot = np.exp(1j * track.q[jq])
        h = track.spacing / per_span
        xm = x0 + h * np.arange(per_span + 1)
        cells = np.floor(xm / track.spacing + 0.5).astype(int) % track.n_spans  # nearest sleeper
        I, O, S = track.modal_rows(xm, cells, jq, km)
        O *= wts
        S *= wts
        self.static = static = -1.0 / lam_k
        r = np.empty(xm.size)
        rs = np.empty(xm.size)
        for lo in range(0, xm.size, 2048):  # the static Bloch solution, in chunks
            sl = slice(lo, lo + 2048)
            fq = track.load_vectors(xm[sl])
            r[sl] = track.static_compliance(xm[sl], fq)
            rs[sl] = track.static_seat(xm[sl], cells[sl], fq)
        r -= (O * I * static).sum(axis=1).real
        rs -= (S * I * static).sum(axis=1).real
        self.I, self.O, self.S, self.r, self.rs = I, O, S, r, rs
        for a in (I, O, S, r, rs):
            a.flags.writeable = False
        self.dt, self.per_span, self.block = dt, per_span, block
        B = block
        self.epow = epow = e_k[None, :] ** np.arange(B + 1)[:, None]  # (B+1, K)
        # ζ_i = e^i ζ_0 + Σ_l c_{i,l} I_l P_l with c_{i,l} = [l ≤ i−1] e^{i−1−l} a0 + [1 ≤ l ≤ i] e^{i−l} a1.
        self.ll = ll = np.arange(B + 1)
        self.c_last = np.where((ll <= B - 1)[:, None], epow[np.clip(B - 1 - ll, 0, B)] * a0_k, 0.0) + \
            np.where((ll >= 1)[:, None], epow[np.clip(B - ll, 0, B)] * a1_k, 0.0)
        ii = np.arange(1, B + 1)[:, None]
        self.mask0 = ll[None, :] <= ii - 1
        self.mask1 = (ll[None, :] >= 1) & (ll[None, :] <= ii)
        # Factorised e^{i−l} = e^{i} e^{−l} where that loses nothing (|Re λ|·BΔt small).
        self.factor = float(np.max(-lam_k.real, initial=0.0)) * B * dt < 5.0
        self.einv = 1.0 / epow if self.factor else None
        self._blocks = {}
        self._steady = {}

    def tri(self, Orows, Il):
        """G[i−1, l] = Re Σ_k O_i c_{i,l} I_l, for i = 1..B, l = 0..B."""
        B, epow, a0_k, a1_k = self.block, self.epow, self.a0_k, self.a1_k
        if self.factor:
            X = Orows * epow[:-1]  # O_i e^{i−1}
            Y = Il * self.einv  # e^{−l} I_l
            g0 = _real_rows(X) @ (Y * a0_k).view(float).T
            g1 = _real_rows(X * self.e_k) @ (Y * a1_k).view(float).T
            return np.where(self.mask0, g0, 0.0) + np.where(self.mask1, g1, 0.0)
        ll = self.ll
        G = np.zeros((B, B + 1))
        for i in range(1, B + 1):
            c = np.where(self.mask0[i - 1][:, None], epow[np.clip(i - 1 - ll, 0, B)] * a0_k, 0.0) + \
                np.where(self.mask1[i - 1][:, None], epow[np.clip(i - ll, 0, B)] * a1_k, 0.0)
            G[i - 1] = (Orows[i - 1] * c * Il).sum(axis=1).real
        return G

    def block_matrices(self, m0):
        """The matrices of the block that starts at step ``m0`` of the span (kept)."""
        if m0 not in self._blocks:
            B, O, S, I = self.block, self.O, self.S, self.I
            Oi, Si, Il = O[m0 + 1:m0 + B + 1], S[m0 + 1:m0 + B + 1], I[m0:m0 + B + 1]
            G = self.tri(Oi, Il)
            Gs = self.tri(Si, Il)
            G[np.arange(B), np.arange(1, B + 1)] += self.r[m0 + 1:m0 + B + 1]
            Gs[np.arange(B), np.arange(1, B + 1)] += self.rs[m0 + 1:m0 + B + 1]
            # Real forms: Re(F ζ) = F2 · view(ζ), F2 = [Re F, −Im F] interleaved.
            F2 = _real_rows(Oi * self.epow[1:])
            Fs2 = _real_rows(Si * self.epow[1:])
            WT = np.ascontiguousarray((self.c_last * Il).view(float).T)  # (2K, B+1)
            self._blocks[m0] = (G, np.ascontiguousarray(G.T), G[np.arange(B), np.arange(1, B + 1)].tolist(),
                                Gs, F2, Fs2, WT)
        return self._blocks[m0]

    def steady_state(self, Q, kh, wheel):
        """:func:`periodic_state` for the load ``Q`` (and the wheel ``wheel`` = (mass,
        suspension), with k_H ``kh``; None for a prescribed load), kept."""
        key = (Q, kh, wheel)
        if key not in self._steady:
            receptance = None if wheel is None else _wheel_receptance(*wheel)
            self._steady[key] = periodic_state(self.I, self.O, self.r, self.lam_k, self.rot, self.per_span, Q, kh,
                                               receptance, self.dt)
        return self._steady[key]


#: The set-ups kept, per track: beside the track, not on it, so that a track sent to another
#: process (a pool, a dask cluster) does not carry them along, and they go with it.
_SETUPS = weakref.WeakKeyDictionary()
_SETUPS_LOCK = threading.Lock()


def _span_setup(track, x0, dt, per_span, cut, block):
    """The :class:`_SpanSetup` of these settings, kept for ``track`` (the last
    :data:`_SETUPS_KEPT` of them): a root-find's runs differ only in the dip's depth."""
    key = (float(x0), float(dt), int(per_span), None if cut is None else float(cut), int(block))
    with _SETUPS_LOCK:  # a dashboard may run the beam model in threads
        setup = _SETUPS.setdefault(track, {}).get(key)
    if setup is None:
        setup = _SpanSetup(track, x0, dt, per_span, cut, block)
    with _SETUPS_LOCK:
        kept = _SETUPS.setdefault(track, {})
        kept.pop(key, None)
        kept[key] = setup  # the most recently used last
        while len(kept) > _SETUPS_KEPT:
            kept.pop(next(iter(kept)))
    return setup


def simulate(track, x0, dt, per_span, n_steps, profile_w, *, force=None, wheel=None,
             hertz=None, load=0.0, linear=False, cut=None, block=32, steady=True):
    """Run the loop over ``n_steps`` steps of ``dt``, the wheel starting at ring position
    ``x0`` and advancing one span every ``per_span`` steps (a multiple of ``block``).

    ``profile_w``: the dip under the wheel at each step (n_steps,) [m, downward].
    ``force``: a prescribed load history (n_steps,) instead of a wheel. ``wheel``:
    (mass, suspension) with suspension None or (k, c, m_b); ``hertz``: C_H; ``load``: Q.

    The wheel's positions within a span repeat from span to span, and a shift by one
    span multiplies every Bloch mode's load and output coefficients by e^{∓iq}; so the
    coefficients are computed for one span and the modal state is carried in the
    frame of the current span, rotated by e^{iq} at each span's end. Within a block of
    ``block`` steps the rail deflection under the wheel is affine in the block's contact
    forces: a free part from the state at the block's start (one matrix–vector product)
    plus a lower-triangular matrix on the forces, both computed once per block position
    within the span; only scalars are stepped one by one. All of that, and the periodic
    steady state, depends on the settings but not on ``profile_w``, and is kept for the
    track (:func:`_span_setup`).
    """
    assert per_span % block == 0
    setup = _span_setup(track, x0, dt, per_span, cut, block)
    I, O, S, r, rs = setup.I, setup.O, setup.S, setup.r, setup.rs
    rot, static, epow = setup.rot, setup.static, setup.epow
    block_matrices = setup.block_matrices
    B = block
    n_blocks = -(-(n_steps - 1) // B)
    total = n_blocks * B + 1
    P = np.zeros(total)
    z = np.zeros(total)
    seat = np.zeros(total)
    lost = np.zeros(total, bool)
    uw = np.zeros(total)
    if force is not None:
        forced = np.zeros(total)
        forced[:n_steps] = force
        forced[n_steps:] = force[-1]
    w_prof = list(profile_w) + [0.0] * (total - n_steps)
    if force is None:
        mass, suspension = wheel
        phi, g0, g1, gq = wheel_stepper(mass, dt, suspension)
        phi = phi.tolist()
        g0, g1, gq = g0.tolist(), g1.tolist(), gq.tolist()
        nw = len(g0)
        cw = -g1[0]  # u_w = free − cw·P_{n+1}
        delta0 = (load / hertz) ** (2.0 / 3.0)
        kh = 1.5 * hertz ** (2.0 / 3.0) * load ** (1.0 / 3.0)
        Q = load
        rng = range(nw)
        (p00, p01), (p10, p11) = phi[0][:2], phi[1][:2]
        a0u, a0v = g0[0], g0[1]
        cqu, cqv = gq[0] * Q, gq[1] * Q
    else:
        Q = float(forced[0])
        kh = None
    if steady:
        zeta, P0, u_harm = setup.steady_state(Q, kh, None if force is not None else (mass, suspension))
        zeta = zeta.copy()  # the loop carries it on in place
    else:
        zeta, P0, u_harm = I[0] * (Q * static), Q, None
    z[0] = float((O[0] @ zeta).real + r[0] * P0)
    seat[0] = float((S[0] @ zeta).real + rs[0] * P0)
    P[0] = P0
    if force is None:
        ws = [0.0] * nw
        delta = (P0 / hertz) ** (2.0 / 3.0)
        ws[0] = z[0] + delta + w_prof[0]
        if nw == 4:
            ws[1] = ws[0]
        if u_harm is not None:
            (vw, ub_off, vb) = u_harm
            if nw == 2:
                ws[1] = vw
            else:
                ws[1] = ws[0] - ub_off
                ws[2], ws[3] = vw, vb
        uw[0] = ws[0]
    m0 = 0
    ep = epow[B]
    for b in range(n_blocks):
        n0 = b * B
        G, GT, gdiag, Gs, F2, Fs2, WT = block_matrices(m0)
        zv = zeta.view(float)
        Zf = F2 @ zv
        if force is not None:
            Pb = forced[n0:n0 + B + 1]
            P[n0 + 1:n0 + B + 1] = Pb[1:]
        else:
            Pb = np.empty(B + 1)
            Pb[0] = Pn = P[n0]
            zp = Zf + GT[0] * Pn
            for i in range(1, B + 1):
                n = n0 + i
                if nw == 2:
                    u, v = ws
                    uf = p00 * u + p01 * v + a0u * Pn + cqu
                    vf = p10 * u + p11 * v + a0v * Pn + cqv
                    wf = (uf, vf)
                else:
                    wf = [sum(phi[a][k] * ws[k] for k in rng) + g0[a] * Pn + gq[a] * Q for a in rng]
                    uf = wf[0]
                d0 = uf - zp[i - 1] - w_prof[n]
                if d0 <= 0.0:
                    Pn = 0.0
                    lost[n] = True
                elif linear:
                    Pn = (Q + kh * (d0 - delta0)) / (1.0 + kh * (gdiag[i - 1] + cw))
                    if Pn <= 0.0:
                        Pn = 0.0
                        lost[n] = True
                else:
                    # δ + c·C_H·δ^1.5 = d0 is convex in δ: Newton from above converges
                    # monotonically; start from the last δ when it is above the root.
                    cc = (gdiag[i - 1] + cw) * hertz
                    dl = delta if 0.0 < delta < d0 and delta + cc * delta**1.5 >= d0 else d0
                    for _ in range(100):
                        sq = math.sqrt(dl)
                        step = (dl + cc * dl * sq - d0) / (1.0 + 1.5 * cc * sq)
                        dl -= step
                        if step <= 1e-12 * dl:
                            break
                    delta = dl
                    Pn = hertz * dl * math.sqrt(dl)
                ws = [wf[a] + g1[a] * Pn for a in rng]
                uw[n] = ws[0]
                Pb[i] = Pn
                if i < B:
                    zp[i:] += GT[i, i:] * Pn
            P[n0 + 1:n0 + B + 1] = Pb[1:]
        z[n0 + 1:n0 + B + 1] = Zf + G @ Pb
        seat[n0 + 1:n0 + B + 1] = Fs2 @ zv + Gs @ Pb
        zeta = ep * zeta + (WT @ Pb).view(complex)
        m0 += B
        if m0 == per_span:
            m0 = 0
            zeta *= rot
    out = {"contact_force": P[:n_steps], "rail_deflection": z[:n_steps],
           "rail_seat_force": seat[:n_steps]}
    if force is None:
        out["wheel_displacement"] = uw[:n_steps]
        out["lost_contact"] = lost[:n_steps]
    return out
