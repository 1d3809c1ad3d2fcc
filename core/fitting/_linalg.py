"""Linear least squares by column-scaled normal equations, shared by the sinusoid and the force model."""

from __future__ import annotations

import math
from collections.abc import Sequence
from statistics import NormalDist

import numpy as np

#: Degrees of freedom from which the Cornish-Fisher series of Student's t is exact in double precision.
_SERIES_DOF = 1000


def wrap(angle: float, low: float = -math.pi) -> float:
    """``angle`` moved into ``(low, low + 2 pi]``."""
    return float(low + 2 * math.pi - ((low + 2 * math.pi - angle) % (2 * math.pi)))


def solve_normal(columns: Sequence[np.ndarray], y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least squares ``y ~ sum coef_i columns_i`` by column-scaled normal equations.

    Returns the coefficients, the residual and the inverse Gram matrix (for standard errors). The
    normal equations need only dot products: a million rows cost milliseconds, not a QR of the stack.
    """
    p = len(columns)
    gram = np.empty((p, p))
    for i in range(p):
        for j in range(i, p):
            gram[i, j] = gram[j, i] = float(columns[i] @ columns[j])
    rhs = np.array([float(col @ y) for col in columns])
    scale = np.sqrt(np.diag(gram))
    scale[scale == 0] = 1.0
    scaled = gram / np.outer(scale, scale)
    inv_scaled = np.linalg.pinv(scaled, rcond=1e-13, hermitian=True)
    coef = inv_scaled @ (rhs / scale) / scale
    resid = y.copy()
    for c, col in zip(coef, columns):
        resid -= c * col
    return coef, resid, inv_scaled / np.outer(scale, scale)



def lstsq(columns: list[np.ndarray], force: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Coefficients, their standard errors, R2 and residual RMS of ``force ~ columns``."""
    coef, resid, gram_inv = solve_normal(columns, force)
    rss = float(resid @ resid)
    dof = max(force.size - len(columns), 1)
    se = np.sqrt(np.clip(np.diag(gram_inv) * rss / dof, 0.0, None))
    centred = force - force.mean()
    tss = float(centred @ centred)
    r2 = 1.0 - rss / tss if tss > 0 else 0.0
    return coef, se, r2, math.sqrt(rss / force.size)



def t_quantile(p: float, dof: int) -> float:
    """The ``p`` quantile of Student's t with ``dof`` degrees of freedom (``scipy.stats.t.ppf``).

    From 1000 degrees of freedom (every fit of a long recording) the Cornish-Fisher expansion about the
    normal quantile (Abramowitz & Stegun 26.7.5) is exact to double precision; below, scipy.special is
    imported (0.3 s of start-up that the command line spares a long recording).
    """
    if dof < _SERIES_DOF:
        from scipy import special

        return float(special.stdtrit(dof, p))
    z = NormalDist().inv_cdf(p)
    g1 = (z**3 + z) / 4
    g2 = (5 * z**5 + 16 * z**3 + 3 * z) / 96
    g3 = (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / 384
    g4 = (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / 92160
    return z + g1 / dof + g2 / dof**2 + g3 / dof**3 + g4 / dof**4
