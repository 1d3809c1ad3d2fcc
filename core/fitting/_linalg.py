"""Linear least squares by column-scaled normal equations, shared by the sinusoid and the force model."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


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

