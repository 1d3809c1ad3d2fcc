"""Exact variances of a linear system driven by white road velocity at the front and, tau later, the rear.

The system (``core.car.linear``) is x' = A x + B_f w(t) + B_r w(t - tau), y = C x + D_f w(t) + D_r w(t - tau),
with w a road displacement whose velocity u = w' is white, E[u(t) u(t')^T] = Phi I delta(t - t')
(independent columns: the road tracks; Phi = (2 pi)^2 V kappa, ``Road.velocity_psd``). With H_f, H_r
the transfer functions from w, y = H_f w + H_r w(. - tau), and the derivation (docs/car.md) is:

1. **Static gains.** H(0) = D - C A^-1 B. A Brownian road has no finite variance, so y has one only
   when H_f(0) + H_r(0) = 0 for every track (else the measure is ``inf``; e.g. the warp of a full car
   whose tracks differ, on independent tracks).
2. **From velocity.** H(s) - H(0) = s C (sI - A)^-1 A^-1 B, so
   (H_f + H_r e^{-s tau}) / s = G_f(s) + G_r(s) e^{-s tau} + K (1 - e^{-s tau}) / s
   with G = C (sI - A)^-1 A^-1 B (strictly proper: the feedthrough D of the accelerations drops out
   exactly here) and K = H_f(0). The last term is K (w(t) - w(t - tau)), the road's rise over a
   wheelbase, which is stationary.
3. **State covariance.** With b_f = A^-1 B_f, b_r = A^-1 B_r and x the state of G,
   x(t) = int_0^inf e^{A s} (b_f u(t - s) + b_r u(t - tau - s)) ds, so (per unit Phi)
   P = P_ff + P_rr + e^{A tau} X + X^T e^{A^T tau}, A P_ii + P_ii A^T + b_i b_i^T = 0 (Lyapunov) and
   A X + X A^T + b_f b_r^T = 0 (a Sylvester equation, the cross-Gramian): the delayed cross term is
   E[x_f x_r^T] = int e^{A (s + tau)} b_f b_r^T e^{A^T s} ds = e^{A tau} X.
4. **Variance.** Var y / Phi = C P C^T + 2 K C A^-1 (e^{A tau} - I) b_f + K^2 tau: the middle term is
   E[C x (w(t) - w(t - tau))], the front input's share over the window [t - tau, t]
   (int_0^tau C e^{A s} b_f ds); the rear's overlaps it only at a point.

Nothing is sampled in frequency and the delay is not approximated: one Lyapunov, one Sylvester
equation and one matrix exponential serve every output. Tests check it against the quadrature of
|H_f + H_r e^{-j w tau}|^2 Phi / w^2 and against long random-road simulations.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.linalg.lapack import dgebal, dgees, dtrsyl

from core.car.linear import StateSpace, solve

# Real parts of eigenvalues this close to 0 (relative to |lambda|) are undamped: infinite RMS.
_UNDAMPED_RTOL = 1e-9
# Damping ratios below this (but above the undamped margin) leave the solves too few digits to trust:
# two realisations of one car then differ by percent (tests/core/test_car_guard.py); checked -> NaN.
_LIGHT_DAMPING = 1e-6
# H_f(0) + H_r(0) this small beside the terms that make it is rounding of an exact zero.
_STATIC_RTOL = 1e-8
# Higham (2005) Pade-13 coefficients and the 1-norm up to which it holds e^A to double precision.
_PADE13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
           129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0, 40840800.0,
           960960.0, 16380.0, 182.0, 1.0)
_THETA13 = 5.371920351148152
# The rows u1, u2, v1, v2 over (I, x^2, x^4, x^6): u1 = b13 x^6 + b11 x^4 + b9 x^2, u2 = b7 x^6 + ... + b1 I, ...
_PADE13_MIX = np.array([[0.0, _PADE13[9], _PADE13[11], _PADE13[13]], [_PADE13[1], _PADE13[3], _PADE13[5], _PADE13[7]],
                        [0.0, _PADE13[8], _PADE13[10], _PADE13[12]], [_PADE13[0], _PADE13[2], _PADE13[4], _PADE13[6]]])
_PADE13_POWERS = np.ascontiguousarray(_PADE13_MIX[:, 1:])


def is_damped(a: np.ndarray) -> bool:
    """Whether every mode of A decays (A Hurwitz, with a margin for rounding)."""
    return _damping(np.linalg.eigvals(a))[0]


def _lyapunov(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Y with T Y + Y T^T + Q = 0, T a real Schur form (Bartels-Stewart: LAPACK trsyl). In the Schur
    basis of A = U T U^T: the callers take their right-hand sides and outputs there (C U, U^T B)
    rather than transform each solution back."""
    y, scale, info = dtrsyl(t, t, -q, trana="N", tranb="T", isgn=1)
    if info < 0:
        raise ValueError(f"trsyl: argument {-info} is wrong")
    return y if scale == 1.0 else y / scale


def _no_sort(re: float, im: float) -> bool:
    """gees's eigenvalue selector: no reordering of the Schur form."""
    return False


def expm_balanced(a: np.ndarray) -> np.ndarray:
    """e^A of a small real matrix: balancing, Pade 13, scaling and squaring (Higham 2005).

    A car's A spans its Wk filter's (2 pi 100 Hz)^2 and its identity blocks: LAPACK's balancing
    (exact powers of two) brings its 1-norm down by orders of magnitude, so far fewer squarings are
    needed; Pade 13 takes six products and one solve where a Taylor sum of degree 18 takes 18.
    ``scipy.linalg.expm`` would do, but on a busy machine it spends ms in OpenBLAS's threads.

    Parameters
    ----------
    a : ndarray, shape (n, n)
        Real, e.g. A tau [-].

    Returns
    -------
    ndarray, shape (n, n)
        e^A [-].
    """
    return expm_coupled(a, np.zeros((a.shape[0], 0)), np.zeros(0))[0]


def expm_coupled(a: np.ndarray, w: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The upper blocks of e^M, M = [[A, W], [0, diag(z)]]: e^A and F = int_0^1 e^{A (1 - s)} W e^{diag(z) s} ds.

    :func:`expm_balanced`'s algorithm on M, with its products taken block by block (an upper block
    triangle over a diagonal stays one): the cost of e^A plus that of the columns of W, not of a
    matrix of size n + m. Column j of F is what the first-order state of pole z_j, fed to A through
    W_j, adds over the step; it is exact where A and -z_j share a pole, where the Sylvester form
    (A - z_j) F_j = e^A W_j - e^{z_j} W_j is singular.

    Parameters
    ----------
    a : ndarray, shape (n, n)
        Real, e.g. A tau [-].
    w : ndarray, shape (n, m)
        The coupling [-].
    z : ndarray, shape (m,)
        The diagonal block [-].

    Returns
    -------
    expa : ndarray, shape (n, n)
        e^A [-].
    f : ndarray, shape (n, m)
        F [-].
    """
    n, m = w.shape
    ba, _, _, scale, info = dgebal(a, scale=1, permute=0)
    if info != 0:
        raise ValueError(f"gebal: argument {-info} is wrong")
    # M's balancing: D^-1 A D from gebal, and each column of D^-1 W scaled to a 1-norm of 1 (exact;
    # undone on F's columns), so that W adds at most 1 to the norm that sets the squarings
    norm = float(np.abs(ba).sum(axis=0).max())
    if m:
        bw = w / scale[:, None]
        cols = np.abs(bw).sum(axis=0)
        cols[cols == 0.0] = 1.0
        norm = max(norm, 1.0 + float(np.abs(z).max()))
    squarings = max(0, int(math.ceil(math.log2(norm / _THETA13)))) if norm > _THETA13 else 0
    if m:  # [[X, Y], [0, diag(d)]] as one (n + 1, n + m) array: rows [X | Y] and [0 | d]
        x = np.zeros((n + 1, n + m))
        x[:n, :n], x[:n, n:], x[n, n:] = ba, bw / cols, z

        def product(g, h, out=None):
            out = np.empty_like(h) if out is None else out
            np.matmul(g[:n, :n], h[:n], out=out[:n])
            out[:n, n:] += g[:n, n:] * h[n, n:]
            np.multiply(g[n], h[n], out=out[n])
            return out
    else:
        x, product = ba, np.matmul
    x = x * 2.0**-squarings
    powers = np.empty((3, *x.shape))  # x^2, x^4, x^6
    product(x, x, out=powers[0])
    product(powers[0], powers[0], out=powers[1])
    product(powers[1], powers[0], out=powers[2])
    # the four polynomials of Pade 13's u = x (x6 u1 + u2) and v = x6 v1 + v2, in one product
    u1, u2, v1, v2 = (_PADE13_POWERS @ powers.reshape(3, -1)).reshape(4, *x.shape) + _pade_identity(n, m)
    u = product(x, product(powers[2], u1) + u2)
    v = product(powers[2], v1) + v2
    p, q = v - u, v + u
    if m:  # (p)^-1 q block by block: the diagonal, then one solve for [X | Y]
        out = np.empty_like(q)
        out[n, :n], out[n, n:] = 0.0, q[n, n:] / p[n, n:]
        rhs = q[:n]
        rhs[:, n:] -= p[:n, n:] * out[n, n:]
        out[:n] = solve(p[:n, :n], rhs)
    else:
        out = solve(p, q)
    for _ in range(squarings):
        out = product(out, out)
    # undo B = D^-1 A D: e^A = D e^B D^-1, F = D F_B (and the columns' scales)
    expa = scale[:, None] * out[:n, :n] / scale[None, :]
    return expa, (scale[:, None] * out[:n, n:] * cols[None, :] if m else out[:n, n:])


@functools.lru_cache(maxsize=8)
def _pade_identity(n: int, m: int) -> np.ndarray:
    """The identity's share of Pade 13's u1, u2, v1, v2 (:data:`_PADE13_MIX`'s first column times I,
    or :func:`expm_coupled`'s block form of I), shape (4, n [+ 1], n [+ m]); read only."""
    eye = np.eye(n) if not m else np.block([[np.eye(n), np.zeros((n, m))], [np.zeros((1, n)), np.ones((1, m))]])
    out = _PADE13_MIX[:, 0, None, None] * eye
    out.flags.writeable = False
    return out


def scaled_schur(system: StateSpace) -> tuple[StateSpace, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """``system`` with its state scaled by powers of two (LAPACK gebal: D^-1 A D, D^-1 B, C D; every
    output as it was) and the real Schur form A = U T U^T of the scaled A (LAPACK gees).

    A strut's fast internal pole (c / b = 1e9 1/s) otherwise costs the Schur form and the Lyapunov
    solves the digits of the accelerations (tests/core/test_car_guard.py).

    Returns
    -------
    scaled : StateSpace
    schur : tuple of ndarray
        ``(T, U, eigenvalues)``, what :func:`delayed_variances` takes as ``schur``; ``T`` is None when
        gees failed.
    """
    a, _, _, scaling, info = dgebal(system.a, scale=1, permute=0)
    if info != 0:
        raise ValueError(f"gebal: argument {-info} is wrong")
    scaled = StateSpace(a, system.b / scaling[:, None], system.c * scaling[None, :], system.d, system.inputs,
                        system.outputs)
    t, _, wr, wi, u, _, info = dgees(_no_sort, a)  # one real Schur form: the modes and both equations
    return scaled, (t if info == 0 else None, u, wr + 1j * wi)


def delayed_variances(system: StateSpace, front: np.ndarray, rear: np.ndarray, tau: float,
                      intensity: float, static_zero: tuple[str, ...] = (), checked: bool = True,
                      schur: tuple | None = None, shift: np.ndarray | None = None) -> np.ndarray:
    """Var of every output of ``system`` when the columns ``front`` and ``rear`` see one road, ``rear`` tau later.

    Parameters
    ----------
    system : StateSpace
        Over the road displacements under the wheels (``core.car.linear``).
    front, rear : ndarray, shape (inputs, tracks)
        How each independent road track drives the inputs at the front (now) and at the rear (tau
        later): e.g. a half car's ``[[1], [0]]`` and ``[[0], [1]]``; a full car on identical tracks
        sums the left and right columns, on independent tracks keeps two.
    tau : float
        The wheelbase delay (lf + lr) / V [s], >= 0.
    intensity : float
        Phi, the two-sided PSD of each track's road velocity [m^2/s^2 per Hz] (``Road.velocity_psd``).
    static_zero : tuple of str
        Outputs whose static gain is zero by construction (e.g. through Wk, whose DC gain is 0): their
        H(0) is set to 0 rather than computed (D - C A^-1 B cancels there in rounding that can exceed
        any fixed tolerance, through the high-pass's states).
    checked : bool
        Return NaN for an output whose terms are not those of a covariance: C P_0 C^T < 0 (P_0, the
        Lyapunov solution, is positive semidefinite), |2 C e^{A tau} X C^T| > C P_0 C^T (the front- and
        rear-driven parts correlate at most fully), a total below zero beyond rounding, or a mode of
        damping ratio below 1e-6 (every output then: its solves keep too few digits). They fail where
        A is too ill-conditioned for the Lyapunov and Sylvester solves (nearly undamped modes: a
        search's extreme strut values), which would otherwise return a variance of any size, zero
        included. False: the raw closed form, clamped at 0.
    schur : tuple, optional
        ``(T, U, eigenvalues)``, the real Schur form of ``system.a`` as it stands (``system`` then
        taken as scaled already), for a caller that has it. Default :func:`scaled_schur` of ``system``.
    shift : ndarray, optional
        e^{A tau} of ``system.a`` as it stands, for a caller that has it (:func:`highpassed_variances`
        gets it with its own exponential). Default :func:`expm_balanced`.

    Returns
    -------
    ndarray
        The variance of each output [output unit^2]; ``inf`` where a mode is undamped or the output
        has no finite variance under a Brownian road (step 1 of the module docstring).
    """
    if schur is None:
        system, schur = scaled_schur(system)
    t, _, lam = schur
    outputs = system.c.shape[0]
    damped, light = _damping(lam)
    if t is None or not damped:
        return np.full(outputs, math.inf)
    if checked and light:
        return np.full(outputs, math.nan)
    total, bad, unbounded = _delayed_terms(system, front, rear, tau, static_zero, schur, shift)
    var = intensity * np.maximum(total, 0.0)
    if checked:
        var[bad] = math.nan
    var[unbounded] = math.inf
    return var


def _damping(lam: np.ndarray) -> tuple[bool, bool]:
    """Whether every eigenvalue ``lam`` decays (with a margin for rounding), and whether a mode's
    damping ratio is below the solves' trust (``_LIGHT_DAMPING``)."""
    re, mag = lam.real, np.abs(lam)
    return bool((re < -_UNDAMPED_RTOL * np.maximum(mag, 1.0)).all()), bool((-re < _LIGHT_DAMPING * mag).any())


@functools.lru_cache(maxsize=32)
def _known(outputs: tuple[str, ...], static_zero: tuple[str, ...]) -> np.ndarray:
    """Which of ``outputs`` are in ``static_zero``, as a read-only mask."""
    out = np.array([name in static_zero for name in outputs], dtype=bool)
    out.flags.writeable = False
    return out


def _delayed_terms(system: StateSpace, front: np.ndarray, rear: np.ndarray, tau: float, static_zero: tuple[str, ...],
                   schur: tuple, shift: np.ndarray | None) -> tuple[np.ndarray, ...]:
    """:func:`delayed_variances` per unit Phi, unchecked: the ``total`` C P C^T + the static part;
    ``bad``, where its terms are not a covariance's beyond their rounding (C P_0 C^T < 0, the delayed
    cross term larger than it, the total below zero); and ``unbounded``."""
    a, b, c, d = system.a, system.b, system.c, system.d
    t, u, _ = schur
    n, tracks = a.shape[0], front.shape[1]
    inputs = np.hstack([front, rear])
    bfr, dfr = b @ inputs, d @ inputs  # one column a track, front then rear
    # One solve for every A^-1 needed (each LAPACK call costs some 10 us, whatever the size)
    solved = solve(a, np.hstack([bfr, np.eye(n)]))
    ainv_b, ainv = solved[:, :2 * tracks], solved[:, 2 * tracks:]
    shift = expm_balanced(a * tau) if shift is None else shift
    ce = c @ shift
    rise, unbounded = _rise(system, bfr, dfr, ainv_b, ainv, ce, tau, static_zero)
    # In the Schur basis: x = U x_s, so C -> C U, b -> U^T b, and e^{A tau} X -> (C e^{A tau} U) X_s
    cs, bs = c @ u, u.T @ ainv_b
    lyap = _lyapunov(t, bs @ bs.T)  # b_f b_f^T + b_r b_r^T
    cross = _lyapunov(t, bs[:, :tracks] @ bs[:, tracks:].T)
    own = ((cs @ lyap) * cs).sum(axis=1)
    shared = 2.0 * (((ce @ u) @ cross) * cs).sum(axis=1)
    total = own + shared + rise
    # rounding: of the terms themselves, and of what cancels in C P C^T (an exact zero, such as the
    # roll on identical tracks, is left ~1e-16 of |C| |U| |P_s| |U^T| |C^T| in any sign: |C U| alone can
    # miss the Schur vectors the roll's zero is made of). The second only where the first fails a check:
    # a larger rounding only passes more.
    rounding = 1e-9 * (np.abs(own) + np.abs(shared) + np.abs(rise))
    bad = (own < -rounding) | (np.abs(shared) > own + rounding) | (total < -rounding)
    if bad.any():
        acs = np.abs(c) @ np.abs(u)
        rounding = rounding + 1e-12 * ((acs @ np.abs(lyap)) * acs).sum(axis=1)
        bad = (own < -rounding) | (np.abs(shared) > own + rounding) | (total < -rounding)
    return total, bad, unbounded


def _rise(system: StateSpace, bfr: np.ndarray, dfr: np.ndarray, ainv_b: np.ndarray, ainv: np.ndarray, ce: np.ndarray,
          tau: float, static_zero: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Step 4's static part, 2 K C A^-1 (e^{A tau} - I) b_f + K^2 tau per output (``ce`` = C e^{A tau}),
    and which outputs are unbounded (step 1), for the tracks' columns ``bfr`` = B [front | rear]."""
    c, tracks = system.c, bfr.shape[1] // 2
    static = dfr - c @ ainv_b  # H(0) [front | rear], shape (outputs, 2 tracks)
    # The size of what cancels in D - C A^-1 B, entry by entry: rounding leaves ~1e-16 of it.
    abs_b, abs_d = np.abs(bfr), np.abs(dfr)
    scale = abs_d[:, :tracks] + abs_d[:, tracks:] + np.abs(c) @ (np.abs(ainv) @ (abs_b[:, :tracks] + abs_b[:, tracks:]))
    static_f = static[:, :tracks]
    known = _known(system.outputs, static_zero)
    unbounded = (np.abs(static_f + static[:, tracks:]) > _STATIC_RTOL * scale).any(axis=1) & ~known
    static_f[known] = 0.0
    window = (ce - c) @ (ainv @ ainv_b[:, :tracks])  # int_0^tau C e^{As} b_f ds (A^-1 and e^{As} commute)
    return (static_f * (2.0 * window + tau * static_f)).sum(axis=1), unbounded


def highpassed_variances(system: StateSpace, base: tuple[np.ndarray, np.ndarray],
                         columns: list[tuple[np.ndarray, np.ndarray]], corners: np.ndarray, weights: np.ndarray,
                         tau: float, intensity: float, static_zero: tuple[str, ...] = (), checked: bool = True,
                         schur: tuple | None = None) -> np.ndarray:
    """Var(base) + sum_k sum_j weights[k, j] Var_kj of every output, Var_kj with the road of column j
    high-passed at corner k: what a coherence model's tracks need (``core.car.measures.coherent_variances``).

    Each column (and ``base``) is ``(front, rear)``, shape (inputs,): how one road drives the inputs
    now and tau later. Column j's road through (s / omega_k) / (1 + s / omega_k) is a stationary
    Ornstein-Uhlenbeck displacement v, v' = -omega_k v + u (u the white road velocity), of spectrum
    Phi / (w^2 + omega_k^2). With the car's x' = A x + B_f v(t) + B_r v(t - tau) and
    R(s) = E[v(t) v(t - s)] = e^{-omega |s|} / (2 omega), per unit Phi:

    - p_f = E[x v(t)] = (omega - A)^-1 (B_f + e^{-omega tau} B_r) / (2 omega), and
      p_r = E[x v(t - tau)] = [J B_f + (omega - A)^-1 (e^{A tau} B_f + B_r)] / (2 omega) with
      J = int_0^tau e^{A (tau - s)} e^{-omega s} ds (the window where v(t - tau) and the front's
      input overlap; :func:`expm_coupled`, exact where a car pole is -omega);
    - A P + P A^T + B_f p_f^T + p_f B_f^T + B_r p_r^T + p_r B_r^T = 0 (x is differentiable);
    - Var y = C P C^T + 2 (D_f C p_f + D_r C p_r) + (D_f^2 + D_r^2 + 2 D_f D_r e^{-omega tau}) / (2 omega).

    Below the car's modes x follows v, whose variance grows as 1 / omega: those corners (omega_k
    under the median |pole|, the upper of the middle two) take the same steps in the quasi-static-free
    state xi = x + A^-1 (B_f v(t) + B_r v(t - tau)) (the state of G in :func:`delayed_variances`), where nothing of size
    1 / omega cancels: with b = A^-1 B, K = D - C A^-1 B and v' = u - omega v,
    E[xi v(t)] = omega p_f(b), E[xi v(t - tau)] = [(omega - A)^-1 (e^{A tau} b_f + b_r) - J b_f] / 2,
    P_xi = P_G - omega^2 P(b) (P_G the white road's: ``b_f b_f^T + b_r b_r^T + e^{A tau} b_f b_r^T +
    its transpose`` on the right) and the static part (K_f^2 + K_r^2 + 2 K_f K_r e^{-omega tau}) / (2 omega)
    written as ((K_f + K_r)^2 + 2 K_f K_r expm1(-omega tau)) / (2 omega).

    Every corner's right-hand side is summed, with its weight, before one car-sized Lyapunov solve
    that also takes the unfiltered road's white part, whatever the number of corners and columns.

    Parameters
    ----------
    system : StateSpace
        Over the road displacements under the wheels.
    base : tuple of ndarray
        The unfiltered road's ``(front, rear)`` (:func:`delayed_variances` with one column).
    columns : list of tuple of ndarray
        The high-passed roads' ``(front, rear)``.
    corners : ndarray, shape (K,)
        omega_k > 0 [rad/s].
    weights : ndarray, shape (K, len(columns))
        Of any sign [-].
    tau : float
        The wheelbase delay [s].
    intensity : float
        Phi [m^2/s^2 per Hz].
    static_zero : tuple of str
        As for :func:`delayed_variances`.
    checked : bool
        As for :func:`delayed_variances` (on ``base``'s terms), and NaN where the total is below zero
        beyond the rounding of its terms (values too extreme for the solves).
    schur : tuple, optional
        As for :func:`delayed_variances`.

    Returns
    -------
    ndarray
        The variance of each output [output unit^2].
    """
    if schur is None:
        system, schur = scaled_schur(system)
    a, c, d = system.a, system.c, system.d
    t, u, lam = schur
    outputs, n = c.shape[0], a.shape[0]
    damped, light = _damping(lam)
    if t is None or not damped:
        return np.full(outputs, math.inf)
    if checked and light:
        return np.full(outputs, math.nan)
    omega = np.asarray(corners, dtype=float)
    ncol = len(columns)
    fronts = np.array([base[0], *(f for f, _ in columns)]).T  # (inputs, 1 + columns): base first
    rears = np.array([base[1], *(r for _, r in columns)]).T
    big_f, big_r, d_f, d_r = system.b @ fronts, system.b @ rears, d @ fronts[:, 1:], d @ rears[:, 1:]
    solved = solve(a, np.hstack([big_f, big_r, np.eye(n)]))  # every A^-1 product in one solve
    b_f, b_r = solved[:, 1:ncol + 1], solved[:, ncol + 2:2 * ncol + 2]
    big_f, big_r = big_f[:, 1:], big_r[:, 1:]
    k_f, k_r = d_f - c @ b_f, d_r - c @ b_r  # static gains
    known = _known(system.outputs, static_zero)
    k_f[known] = k_r[known] = 0.0
    slow = omega < np.sort(np.abs(lam))[n // 2]  # the corners taken in xi: below the median mode
    decay = np.exp(-omega * tau)
    beta_f = np.where(slow[:, None, None], b_f, big_f)  # (K, n, columns): what multiplies v in each form
    beta_r = np.where(slow[:, None, None], b_r, big_r)
    shift, window = expm_coupled(a * tau, beta_f.transpose(1, 0, 2).reshape(n, -1) * tau, np.repeat(-omega * tau, ncol))
    window = window.reshape(n, omega.size, ncol).transpose(1, 0, 2)  # J beta_f
    # the unfiltered road: its static part here, its white part (b_f b_f^T + b_r b_r^T + e^{A tau} b_f b_r^T and
    # its transpose) in the one Lyapunov below, beside the xi form's
    base_b = solved[:, [0, ncol + 1]]
    base_inputs = np.stack(base, axis=1)
    rise, unbounded = _rise(system, system.b @ base_inputs, d @ base_inputs, base_b, solved[:, 2 * ncol + 2:], c @ shift,
                            tau, static_zero)
    # (omega - A)^-1 for every corner at once: well conditioned, the poles of A and omega > 0 are apart
    resolved = np.linalg.solve(omega[:, None, None] * np.eye(n) - a,
                               np.concatenate([beta_f + decay[:, None, None] * beta_r, shift @ beta_f + beta_r], axis=2))
    half = 0.5 / omega[:, None, None]
    # p_f, p_r (the car's form) and q_r = E[xi v(t - tau)] / omega (the xi form's), each (K, n, columns)
    terms = np.stack([resolved[..., :ncol], window + resolved[..., ncol:], resolved[..., ncol:] - window]) * half
    fast, xi = weights * ~slow[:, None], weights * slow[:, None]
    om = omega[:, None]
    # sums[c, v] = sum_k coef_c terms_v: coef fast (on p_f, p_r), xi omega^2 (p_f, p_r), xi omega (p_f, q_r)
    sums = np.einsum("ckj,vknj->cvnj", np.stack([fast, xi * om**2, xi * om]), terms)
    white = np.concatenate([xi.sum(axis=0), [1.0]])  # the xi form's corners' and the base road's
    whites_f, whites_r = np.hstack([b_f, base_b[:, :1]]), np.hstack([b_r, base_b[:, 1:]])
    left = np.hstack([big_f, big_r, b_f, b_r, 0.5 * white * whites_f, 0.5 * white * whites_r,
                      white * (shift @ whites_f)])
    right = np.hstack([sums[0, 0], sums[0, 1], -sums[1, 0], -sums[1, 1], whites_f, whites_r, whites_r])
    rhs = (u.T @ left) @ (right.T @ u)  # in the Schur basis
    cov = _lyapunov(t, rhs + rhs.T)
    cs = c @ u
    own = np.sum((cs @ cov) * cs, axis=1)
    moments = np.hstack([sums[0, 0], sums[0, 1], sums[2, 0], sums[2, 2]])  # E[x v(t)], E[x v(t - tau)] per form
    gains = np.hstack([d_f, d_r, k_f, k_r])  # what multiplies each
    cross = 2.0 * np.sum(gains * (c @ moments), axis=1)
    # the variance of D v (or K v) itself: over (d_f^2 + d_r^2, 2 d_f d_r, (k_f + k_r)^2, 2 k_f k_r)
    inv = 0.5 / om
    direct = np.hstack([d_f**2 + d_r**2, 2.0 * d_f * d_r, (k_f + k_r) ** 2, 2.0 * k_f * k_r]) @ np.concatenate(
        [(fast * inv).sum(axis=0), (fast * inv * decay[:, None]).sum(axis=0), (xi * inv).sum(axis=0),
         (xi * inv * np.expm1(-omega * tau)[:, None]).sum(axis=0)])
    total = own + cross + direct + rise
    if checked:  # beyond rounding: of the terms, and of what cancels in them (~1e-16 of their absolute values)
        acs = np.abs(c) @ np.abs(u)
        error = (1e-9 * (np.abs(own) + np.abs(cross) + np.abs(direct) + np.abs(rise))
                 + 1e-12 * (np.sum((acs @ np.abs(cov)) * acs, axis=1)
                            + 2.0 * np.sum(np.abs(gains) * (np.abs(c) @ np.abs(moments)), axis=1)))
        total[total < -error] = math.nan
    out = intensity * np.where(np.isnan(total), math.nan, np.maximum(total, 0.0))
    out[unbounded] = math.inf
    return out
