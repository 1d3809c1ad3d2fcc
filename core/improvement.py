"""How much better one design is than another: the one formula every page, command and table uses.

The paper's "improves averagely 28.89 %" (Section 4) does not say which reference it divides by;
both readings are kept: relative to the conventional suspension (J1) and relative to the new one (J2).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def improvement_pct(before: float, after: float, reference: float | None = None) -> float | None:
    """``100 (before - after) / reference`` [%]: positive when ``after`` is the smaller (better) value.

    Parameters
    ----------
    before : float
        The measure of the reference design (S1, the optimised conventional strut) [any unit].
    after : float
        The same measure of the design compared with it [same unit].
    reference : float, optional
        What to divide by; default ``before`` (the share of ``before`` that ``after`` removes).

    Returns
    -------
    float or None
        None when a value is infinite or NaN (an undamped design) or the reference is 0.
    """
    reference = before if reference is None else reference
    if not all(math.isfinite(v) for v in (before, after, reference)) or reference == 0:
        return None
    return 100.0 * (before - after) / reference


def mean_improvement_pct(before: Sequence[float], after: Sequence[float]) -> dict[str, float]:
    """Both readings of an average improvement over several cases [%] (the paper's 28.89 %).

    Parameters
    ----------
    before, after : sequence of float
        The measure of the reference and the new design at the same cases (J1 and J2 of Tab. 2).

    Returns
    -------
    dict
        ``relative_to_J2``: mean of (before - after)/after; ``relative_to_J1``: mean of
        (before - after)/before; NaN for no cases.
    """
    b, a = np.asarray(before, float), np.asarray(after, float)
    if b.size == 0:
        return {"relative_to_J2": math.nan, "relative_to_J1": math.nan}
    return {"relative_to_J2": float(np.mean((b - a) / a) * 100),
            "relative_to_J1": float(np.mean((b - a) / b) * 100)}
