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

import math

import numpy as np
from scipy.linalg import schur
from scipy.linalg.lapack import dtrsyl

from core.car.linear import StateSpace
from core.road.simulate import _expm as expm  # scipy's expm spends ms in BLAS thread start-up on these sizes

# Real parts of eigenvalues this close to 0 (relative to |lambda|) are undamped: infinite RMS.
_UNDAMPED_RTOL = 1e-9
# H_f(0) + H_r(0) this small beside the terms that make it is rounding of an exact zero.
_STATIC_RTOL = 1e-8


def is_damped(a: np.ndarray) -> bool:
    """Whether every mode of A decays (A Hurwitz, with a margin for rounding)."""
    lam = np.linalg.eigvals(a)
    return bool(np.all(lam.real < -_UNDAMPED_RTOL * np.maximum(np.abs(lam), 1.0)))


def _lyapunov(t: np.ndarray, u: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Y with A Y + Y A^T + Q = 0, A = U T U^T its real Schur form (Bartels-Stewart: LAPACK trsyl)."""
    y, scale, info = dtrsyl(t, t, -(u.T @ q @ u), trana="N", tranb="T", isgn=1)
    if info < 0:
        raise ValueError(f"trsyl: argument {-info} is wrong")
    return u @ (y / scale) @ u.T


def delayed_variances(system: StateSpace, front: np.ndarray, rear: np.ndarray, tau: float,
                      intensity: float, static_zero: tuple[str, ...] = ()) -> np.ndarray:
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

    Returns
    -------
    ndarray
        The variance of each output [output unit^2]; ``inf`` where a mode is undamped or the output
        has no finite variance under a Brownian road (step 1 of the module docstring).
    """
    a, c = system.a, system.c
    outputs = c.shape[0]
    if not is_damped(a):
        return np.full(outputs, math.inf)
    bf, br = system.b @ front, system.b @ rear  # one column a track
    df, dr = system.d @ front, system.d @ rear
    ainv_bf, ainv_br = np.linalg.solve(a, bf), np.linalg.solve(a, br)
    static_f, static_r = df - c @ ainv_bf, dr - c @ ainv_br  # H(0), shape (outputs, tracks)
    # The size of what cancels in D - C A^-1 B, entry by entry: rounding leaves ~1e-16 of it.
    scale = np.abs(np.linalg.inv(a))
    scale = np.abs(df) + np.abs(dr) + np.abs(c) @ scale @ (np.abs(bf) + np.abs(br))
    unbounded = np.any(np.abs(static_f + static_r) > _STATIC_RTOL * np.maximum(scale, 1e-300), axis=1)
    known = np.array([name in static_zero for name in system.outputs])
    unbounded &= ~known
    static_f[known] = 0.0
    t, u = schur(a, output="real")  # one factorisation for both equations A Y + Y A^T = -Q
    lyap = _lyapunov(t, u, ainv_bf @ ainv_bf.T + ainv_br @ ainv_br.T)
    cross = _lyapunov(t, u, ainv_bf @ ainv_br.T)
    shift = expm(a * tau)
    ex = shift @ cross
    p = lyap + ex + ex.T
    var = np.einsum("ij,jk,ik->i", c, p, c)
    window = c @ np.linalg.solve(a, (shift - np.eye(a.shape[0])) @ ainv_bf)  # int_0^tau C e^{As} b_f ds
    var += 2.0 * np.sum(static_f * window, axis=1) + tau * np.sum(static_f**2, axis=1)
    var = intensity * np.maximum(var, 0.0)
    var[unbounded] = math.inf
    return var
