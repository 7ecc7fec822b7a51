r"""Closed-form solutions of the wheel's normalised equation of motion (internal).

The models of :mod:`railnb.motion`, :mod:`railnb.defect` and :mod:`railnb.shock_spectrum`
all solve one linear oscillator from rest, in the normalised form of Section 4,

.. math:: y'' + 2\zeta (2\pi n)\, y' + (2\pi n)^2 y = -2\pi^2 \cos 2\pi\mu

on the defect (0 ≤ μ ≤ 1) and = 0 after it. This module holds how the solutions are
evaluated, apart from the equations (which the model modules state):

* the undamped solution on the defect, Eq. (10), as a sinc product exact through
  resonance n = 1 (:func:`undamped`, its slope and curvature);
* the damped solution from rest, for any ζ ≥ 0, as a second divided difference of
  e^{sμ} over the forcing root 2πi and the roots λ₁,₂ = 2πn(−ζ ± i√(1 − ζ²)), with
  ``expm1`` for near-coincident pairs (:func:`forced`), so that it is exact at resonance,
  at ζ = 1 and overdamped; the steady state alone (:func:`steady`); the free vibration
  from a state (:func:`free`);
* the whole passage for one (n, ζ) (:func:`passage`), and on an evenly spaced μ as a
  sum of modes whose exponentials are products of ~2√N exact ones (:func:`passage_uniform`).

Inputs are trusted: the public functions of the model modules validate them.
"""

from __future__ import annotations

import cmath
import functools

import numpy as np

def roots(n, zeta):
    """The roots λ₁ (upper) and λ₂ of s² + 2ζ(2πn)s + (2πn)², valid for any ζ ≥ 0."""
    w = 2.0 * np.pi * n
    root = np.sqrt((1.0 - zeta * zeta).astype(complex))
    return w * (-zeta + 1j * root), w * (-zeta - 1j * root)


def phi1(z):
    """(eᶻ − 1)/z, accurate for small |z| (and 1 at z = 0).

    Below |z| = 1e-8 the series 1 + z/2 (the next term, z²/6, is under 1e-16): a
    subnormal z, e.g. from ζ = 1e-313 at n = 1, would overflow the complex division."""
    small = np.abs(z) < 1e-8
    safe = np.where(small, 1.0, z)
    return np.where(small, 1.0 + 0.5 * z, np.expm1(safe) / safe)


def dd2(x, y, mu):
    """First divided differences of e^{sμ} and s·e^{sμ} over the points x, y.

    e^{pμ} is factored out for the point p with the larger real part, so that the
    remaining (e^{(q−p)μ} − 1)/(q−p) never overflows, however heavy the damping.
    """
    swap = y.real < x.real
    p, q = np.where(swap, x, y), np.where(swap, y, x)
    ep = np.exp(p * mu)
    f = mu * ep * phi1((q - p) * mu)
    return f, ep + q * f


def forced(mu, n, zeta):
    """y and y' of the normalised equation from rest (forcing −2π² cos 2πμ), stable."""
    a = 2j * np.pi
    b, c = roots(n, zeta)
    fab, gab = dd2(a, b, mu)
    fbc, gbc = dd2(b, c, mu)
    y = -2.0 * np.pi**2 * ((fab - fbc) / (a - c)).real
    dy = -2.0 * np.pi**2 * ((gab - gbc) / (a - c)).real
    return y, dy


def forced_modes(mu, n, zeta):
    """y and y' from rest as a sum of two modes, y = Re[α e^{2πiμ} + β e^{bμ}] (0 ≤ ζ < 1):
    cheaper than :func:`forced`, and as accurate where the coefficients α, β stay small, i.e.
    away from resonance (|n − 1| ≫ 0) and from critical damping (ζ well below 1); the
    callers use it for n ≥ 10 and ζ ≤ 0.9, where |α| + |β| < 1."""
    w = 2.0 * np.pi * n
    a = 2j * np.pi
    wd = w * np.sqrt(1.0 - zeta * zeta)
    b = -zeta * w + 1j * wd
    c = np.conj(b)
    k1 = 1.0 / ((a - b) * (a - c))
    k2 = 1.0 / ((b - c) * (a - c))
    alpha = -2.0 * np.pi**2 * k1
    beta = -2.0 * np.pi**2 * (np.conj(k2) - k1 - k2)
    ea = np.exp(a * mu)
    eb = np.exp(-zeta * w * mu) * np.exp(1j * wd * mu)
    return (alpha * ea + beta * eb).real, (alpha * a * ea + beta * b * eb).real


def free(tau, n, zeta, y0, v0):
    """Free vibration y(τ) from y(0) = y0, y'(0) = v0 (normalised), stable for any ζ ≥ 0."""
    b, c = roots(n, zeta)
    h1, _ = dd2(b, c, tau)  # the unit impulse response
    return (y0 * (np.exp(c * tau) - c * h1) + v0 * h1).real


def free_state(tau, n, zeta, y0, v0):
    """y(τ) and y'(τ) of the free vibration from (y0, v0): the impulse response h₁ is the
    divided difference of e^{sτ}, its slope that of s·e^{sτ}."""
    b, c = roots(n, zeta)
    h1, dh1 = dd2(b, c, tau)
    ec = np.exp(c * tau)
    return (y0 * (ec - c * h1) + v0 * h1).real, (y0 * c * (ec - dh1) + v0 * dh1).real


def passage_state(mu, n, zeta):
    """y and y' over the whole passage, μ ≥ 0: forced on the defect, free after it."""
    y_on, v_on = forced(np.minimum(mu, 1.0), n, zeta)
    y1, v1 = forced(1.0, n, zeta)
    y_off, v_off = free_state(np.maximum(mu - 1.0, 0.0), n, zeta, y1, v1)
    after = mu > 1.0
    return np.where(after, y_off, y_on), np.where(after, v_off, v_on)


def steady(mu, n, zeta):
    """The steady-state part of y: −½ Re[e^{2πiμ} / (n² − 1 + 2iζn)]."""
    d = n * n - 1.0
    e = 2.0 * zeta * n
    with np.errstate(divide="ignore", invalid="ignore"):
        return -0.5 * (d * np.cos(2 * np.pi * mu) + e * np.sin(2 * np.pi * mu)) / (d * d + e * e)


def undamped(mu, n):
    """Eq. (10) in product form, exact through n = 1 (inputs trusted)."""
    return -np.pi * mu * np.sin(np.pi * mu * (1.0 + n)) / (1.0 + n) * np.sinc(mu * (1.0 - n))


def undamped_slope(mu, n):
    """dy/dμ of Eq. (10), in a form exact through n = 1."""
    return (
        -np.pi
        / (1.0 + n)
        * (
            np.sin(2.0 * np.pi * n * mu)
            + 2.0 * np.pi * mu * np.cos(np.pi * mu * (1.0 + n)) * np.sinc(mu * (n - 1.0))
        )
    )


def undamped_curvature(mu, n, y):
    """d²y/dμ² from the equation of motion itself: y'' = −2π² cos 2πμ − (2πn)² y."""
    return -2.0 * np.pi**2 * np.cos(2.0 * np.pi * mu) - (2.0 * np.pi * n) ** 2 * y


def passage(mu, n, zeta):
    """passage for one n and ζ: the same divided differences, with the roots' constants
    computed once, each point evaluated only on its side of μ = 1, and the plain
    difference quotient (e^{pμ} − e^{qμ})/(p − q) wherever |p − q| > 0.1 (its rounding
    error is then below 1e-14 of y); expm1 only for near-coincident roots. An evenly
    spaced μ (a plot's ``linspace``) away from resonance goes to :func:`passage_uniform`."""
    if mu.ndim == 1 and mu.size >= 2 * _BLOCK and zeta < 1.0:
        y = passage_uniform(mu, n, zeta)
        if y is not None:
            return y
    a = 2j * np.pi
    b, c = roots(np.float64(n), np.float64(zeta))
    b, c = complex(b), complex(c)
    y = np.empty_like(mu)
    on = mu <= 1.0
    x = mu[on]
    eb = np.exp(b * x)
    ec = np.conj(eb) if zeta < 1.0 else np.exp(c * x)
    y[on] = -2.0 * np.pi**2 * ((diff(a, b, np.exp(a * x), eb, x) - diff(b, c, eb, ec, x)) / (a - c)).real
    if not on.all():
        y1, v1 = forced(1.0, np.float64(n), np.float64(zeta))
        tau = mu[~on] - 1.0
        eb = np.exp(b * tau)
        ec = np.conj(eb) if zeta < 1.0 else np.exp(c * tau)
        h1 = diff(b, c, eb, ec, tau)
        y[~on] = (y1 * (ec - c * h1) + v1 * h1).real
    return y


_BLOCK = 64  # points per block of the evenly spaced path: e^{s·μ_k} = anchor_j · base_m
#: Largest sum of the modal coefficients |α| + |β| + |γ| of the evenly spaced path: its
#: rounding error is below ~4 ulp of that sum, 1e-13 absolute at this bound (n = 1 with
#: ζ = 0.01 has 52, and 1.3e-14). Nearer resonance (or critical damping) the coefficients
#: grow and the divided differences of the general path are used instead.
_MODAL_LIMIT = 100.0


@functools.lru_cache(maxsize=32)
def even_grid(start, step, size):
    """What an evenly spaced μ of (start, step, size) shares between calls: the grid itself
    (to check a μ against), μ_0 + BΔj and Δm for its blocks, and how many μ_k are ≤ 1."""
    k = np.arange(size, dtype=float)
    grid = start + step * k
    grid.flags.writeable = False
    blocks = -(-size // _BLOCK)
    args = np.concatenate([step * np.arange(_BLOCK, dtype=float),
                           start + step * (np.arange(blocks) * float(_BLOCK))])
    args.flags.writeable = False
    return grid, args, int(np.searchsorted(grid, 1.0, side="right"))


def passage_uniform(mu, n, zeta):
    """passage on an evenly spaced, increasing μ for 0 ≤ ζ < 1, or None if μ is not such
    a grid or the case is too near resonance, critical damping or underflow.

    With ζ < 1 the roots are b and c = b̄, and the closed form is a sum of modes:
    y = Re[α e^{aμ} + β e^{bμ}] on the defect (a = 2πi) and y = Re[γ e^{b(μ−1)}] after
    it, with α, β, γ from the same divided differences as the general path. On a grid
    μ_k = μ_0 + kΔ, k = B·j + m, each e^{sμ_k} is the product of e^{s(μ_0 + BΔj)} and
    e^{sΔm}: about 2√N complex exponentials instead of N, then one small matrix
    product per side of μ = 1. Each product is within 3 ulp of e^{sμ_k} (no recurrence,
    no error growth along the grid).
    """
    size = mu.size
    start, stop = float(mu[0]), float(mu[-1])
    step = (stop - start) / (size - 1)
    if not step > 0.0:
        return None
    grid, args, on = even_grid(start, step, size)
    off_grid = mu - grid
    tol = 8e-16 * max(abs(stop), 1.0)
    if not off_grid @ off_grid <= tol * tol:  # implies |μ_k − grid_k| ≤ tol for every k
        return None  # not evenly spaced (to rounding)
    if (on and mu[on - 1] > 1.0) or (on < size and mu[on] <= 1.0):
        on = int(np.searchsorted(mu, 1.0, side="right"))  # a μ within rounding of 1
    w = 2.0 * np.pi * n
    a = 2j * np.pi
    b = w * complex(-zeta, np.sqrt(1.0 - zeta * zeta))
    c = b.conjugate()
    if abs(a - b) < 1e-3 or abs(b - c) < 1e-3 or w * zeta * max(stop, 1.0) > 600.0:
        return None
    k1 = 1.0 / ((a - b) * (a - c))
    k2 = 1.0 / ((b - c) * (a - c))
    alpha = -2.0 * np.pi**2 * k1
    beta = -2.0 * np.pi**2 * (k2.conjugate() - k1 - k2)
    eb1 = cmath.exp(b)
    y1 = (alpha + beta * eb1).real  # y and y' at μ = 1 (e^{a} = 1)
    v1 = (alpha * a + beta * b * eb1).real
    g = (v1 - y1 * c) / (b - c)
    gamma = (y1 + 2j * g.imag) / eb1  # Re[γ e^{bμ}] = Re[(y1 + 2i Im g) e^{b(μ−1)}]
    if abs(alpha) + abs(beta) + abs(gamma * eb1) > _MODAL_LIMIT:
        return None
    # Column m of the bases, then row j of the anchors: e^{sΔm} and e^{s(μ_0 + BΔj)}, s = a, b;
    # μ_k ≤ 1 for k < on.
    e = np.exp(np.multiply.outer((a, b), args))
    e_base, e_anchor = e[:, :_BLOCK], e[:, _BLOCK:]
    right = np.ascontiguousarray(e_base).view(float).reshape(2, _BLOCK, 2).transpose(0, 2, 1).reshape(4, _BLOCK)
    y = np.empty(size)
    if on:  # Re[α A B + β A' B'] = [Re αA, −Im αA, Re βA', −Im βA'] · [Re B, Im B, Re B', Im B']
        rows = -(-on // _BLOCK)
        modes = np.conj(e_anchor[:, :rows] * np.array([[alpha], [beta]]))
        left = modes.view(float).reshape(2, rows, 2).transpose(1, 0, 2).reshape(rows, 4)
        y[:on] = (left @ right).ravel()[:on]
    if on < size:
        first = on // _BLOCK
        mode = np.conj(gamma * e_anchor[1, first:])
        y[on:] = (mode.view(float).reshape(-1, 2) @ right[2:]).ravel()[on - first * _BLOCK:size - first * _BLOCK]
    return y


def diff(p, q, ep, eq, x):
    """(e^{px} − e^{qx})/(p − q) given ep = e^{px}, eq = e^{qx}; stable for p ≈ q."""
    if abs(p - q) > 0.1:
        return (ep - eq) / (p - q)
    return x * eq * phi1((p - q) * x)
