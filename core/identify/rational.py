"""The passive rational model: Y(s) = num/den of a chosen order, positive real by the way it is fitted.

Y is force per relative velocity; with N poles the numerator may have degree N + 1 (the inerter's
proportional term, a pole at infinity). In partial fractions

    Y(s) = e s + d + sum_i r_i / (s - p_i),

with e >= 0 the inerter [kg] and d the damping left at high frequency [N*s/m]. The fit
(docs/identify.md, "The rational model"):

1. **Data**: Y = H1/(j w) over the excited band; the residual is the relative error
   (Y_model - Y)/|Y| weighted by the coherence (by ``sqrt(g2)``, so ``g2`` in the squares), with
   s scaled by the band's geometric-mean frequency and Y by its median size.
2. **Starting poles**: AAA (``scipy.interpolate.AAA``; Nakatsukasa, Sete & Trefethen, SIAM J. Sci.
   Comput. 40, 2018) of the data and its mirror image (-j w, conj Y), so that the poles pair up;
   ``max_terms = N + 2`` gives N + 1 poles, the largest of which stands for the pole at infinity.
   Poles in Re s > 0 are reflected; the N smallest (conjugate pairs kept whole) are kept; short,
   real poles spread over the band fill in.
3. **Refinement**: the poles, parameterised to stay in Re s < 0 (``-e^u`` or ``-e^u +- j e^v``), by
   nonlinear least squares (``scipy.optimize.least_squares``, Levenberg-Marquardt), the
   partial-fraction coefficients solved linearly at each trial (variable projection).
4. **Passivity, enforced by the fit**: with those poles the coefficients are the least squares
   under the linear constraints e >= 0, d >= 0 and Re Y(j w_k) >= 0 at check frequencies over twelve
   decades (an LSI problem, solved exactly by NNLS: Lawson & Hanson, *Solving Least Squares Problems*,
   1974, ch. 23). The exact test (``core.synthesis.pr``) then names a frequency where Re Y < 0, if
   any; it joins the check frequencies and the fit is solved again (at most
   :data:`_PASSIVE_ROUNDS`); what is left (a dip between check frequencies, or rounding) is
   closed by raising d by the exact deficit (the least Re Y(j w), from the stationary points of
   Re Y as a function of w^2). Every pole is in Re s < 0 by (3), so the result passes
   ``pr_test``, always. Then e, d or both are held at 0 when that raises the error by less than
   0.5 % of itself (no noise-sized inerter or damper in the network).

**Order**: ``order`` poles, or (``order=None``) forward steps from order 0: from order n the
fit goes to n + 1 when that lowers the error below 0.9 of n's, else to n + 2 when that lowers it
below 0.81 (a resonance needs a pair of poles), else stops at n; at most :data:`MAX_ORDER` (and
``n_frequencies - 2``). An added pole that buys less than a tenth of the error fits noise, or the
best linear approximation of a nonlinearity's scatter, not the device.

**Uncertainty**: a bootstrap over the averages: the Welch segments (or periodic blocks) are drawn
with replacement, H1 recomputed, and the model refitted at the same order from the fitted poles,
``DEFAULTS['identify.bootstrap']`` times; for a table (no averages) a wild bootstrap of the
residuals (each frequency's residual kept or negated at random). Standard deviations of b, d,
the coefficients and the poles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from core.defaults import DEFAULTS
from core.errors import InerterLabError
from core.identify.fit import ModelFit, weighted_error_pct
from core.identify.frf import FrequencyResponse
from core.synthesis.admittance import Admittance

#: Highest order tried by the automatic choice (the engine's admittances go to degree 8).
MAX_ORDER = 6
_PASSIVE_ROUNDS = 8
_AAA_POINTS = 150  # starting poles from at most this many frequencies (evenly picked)
#: A pole more is worth it when it lowers the error to this share of the order below's (two: its square).
_ORDER_STEP = 0.9
#: The inerter term e or the damper d is left out when that raises the error by less than this share.
_PRUNE_REL = 0.005
_CHECK_DECADES = 6  # the check frequencies span this many decades each side of the band's centre
_BOOT_SEED = 0
_POLE_RANGE = math.log(1e4)  # poles are kept within four decades of the band's centre (log parameters)
UNCERTAINTY_METHOD = (
    "bootstrap over the averages: Welch segments (periodic blocks) drawn with replacement, H1 recomputed and the "
    "model refitted at the same order from the fitted poles; a table: a wild bootstrap of the residuals; "
    "standard deviations of the replicates")


@dataclass(frozen=True)
class RationalFit(ModelFit):
    """The passive rational model (a :class:`~core.identify.fit.ModelFit` with its own Y).

    Attributes
    ----------
    num, den : tuple of float
        Y(s) = num/den, ascending, denominator's highest coefficient 1 [N*s/m].
    order : int
        Number of poles.
    poles : tuple of complex
        The poles [rad/s], each in Re s < 0.
    errors_by_order : dict
        ``{order: fit_error_pct}`` of every order tried.
    uncertainty : dict
        Bootstrap standard deviations: ``num``, ``den`` (coefficient by coefficient, NaN where a
        replicate's degree differs), ``poles_re``, ``poles_im`` [rad/s], ``replicates``.
    """

    num: tuple[float, ...] = ()
    den: tuple[float, ...] = (1.0,)
    order: int = 0
    poles: tuple[complex, ...] = ()
    errors_by_order: dict = field(default_factory=dict)
    uncertainty: dict = field(default_factory=dict)

    @property
    def admittance(self) -> tuple[list[float], list[float]]:
        """Y(s) = num/den, ascending [N*s/m]."""
        return list(self.num), list(self.den)

    def strut(self) -> dict | None:
        """The realised network (``core.synthesis.realise``): ``{"expression", "terminals", "branches",
        "elements", "method"}``, or None when it cannot be realised to its tolerance."""
        from core.synthesis.realise import realise

        try:
            done = realise(Admittance(self.num, self.den))
        except InerterLabError:
            return None
        return {"expression": done.strut.expression, **done.strut.to_dict(), "elements": done.elements,
                "method": done.method}

    def to_dict(self) -> dict[str, Any]:
        """Every attribute, JSON-ready (SI units; poles as ``[re, im]``)."""
        return {"model": self.model, "params": dict(self.params), "stderr": dict(self.stderr),
                "fit_error_pct": self.fit_error_pct, "force_offset_N": [], "num": list(self.num),
                "den": list(self.den), "strut": self.strut(), "domain": self.domain, "n_samples": self.n_samples,
                "warnings": list(self.warnings), "order": self.order,
                "poles": [[p.real, p.imag] for p in self.poles],
                "errors_by_order": {str(k): v for k, v in self.errors_by_order.items()},
                "uncertainty": dict(self.uncertainty), "uncertainty_method": UNCERTAINTY_METHOD}


@dataclass(frozen=True)
class _Data:
    """The fitted data at unit scale: sigma = j w / w_s, Y / y_s, and the residual weights."""

    sigma: np.ndarray
    y: np.ndarray
    weight: np.ndarray  # sqrt(coherence) / |y|
    w_s: float
    y_s: float


def _data(f: np.ndarray, y: np.ndarray, coherence: np.ndarray, w_s: float | None = None,
          y_s: float | None = None) -> _Data:
    w = 2 * math.pi * f
    w_s = float(np.exp(np.mean(np.log(w)))) if w_s is None else w_s
    y_s = float(np.median(np.abs(y))) if y_s is None else y_s
    yn = y / y_s
    return _Data(1j * w / w_s, yn, np.sqrt(np.clip(coherence, 1e-6, 1.0)) / np.maximum(np.abs(yn), 1e-300), w_s, y_s)


def _columns(s: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """The basis of Y at ``s``: e (s), d (1), then per real pole 1/(s-p), per pair the real and imaginary
    residue's terms (poles: the real ones and one of each pair, Im > 0)."""
    cols = [s, np.ones_like(s)]
    for p in poles:
        if p.imag == 0:
            cols.append(1 / (s - p.real))
        else:
            a, b = 1 / (s - p), 1 / (s - np.conj(p))
            cols += [a + b, 1j * (a - b)]
    return np.column_stack(cols)


def _stacked(data: _Data, poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = _columns(data.sigma, poles) * data.weight[:, None]
    y = data.y * data.weight
    return np.vstack((a.real, a.imag)), np.r_[y.real, y.imag]


def _lsi(e: np.ndarray, f: np.ndarray, g: np.ndarray) -> np.ndarray:
    """min ||e x - f|| subject to g x >= 0 (Lawson & Hanson ch. 23: LSI to LDP to NNLS)."""
    from scipy.optimize import nnls

    q, r = np.linalg.qr(e)
    f1 = q.T @ f
    gt = np.linalg.solve(r.T, g.T).T  # g r^-1 (r is small: numpy's solve beats scipy's triangular call)
    ht = -gt @ f1  # constraints on z = r x - f1: gt z >= -gt f1
    n = r.shape[0]
    u, _ = nnls(np.vstack((gt.T, ht[None, :])), np.r_[np.zeros(n), 1.0], maxiter=50 * gt.shape[0])
    resid = np.vstack((gt.T, ht[None, :])) @ u - np.r_[np.zeros(n), 1.0]
    z = -resid[:n] / resid[n] if abs(resid[n]) > 1e-300 else np.zeros(n)
    return np.linalg.solve(r, z + f1)


def _polynomials(theta: np.ndarray, poles: np.ndarray, data: _Data) -> tuple[np.ndarray, np.ndarray]:
    """num, den of Y(s) [N*s/m] (ascending, unscaled) from the coefficients and poles at unit scale."""
    from numpy.polynomial import polynomial as P

    full, terms, i = [], [], 2
    for p in poles:
        if p.imag == 0:
            full.append(complex(p.real))
            terms.append((complex(theta[i]), len(full) - 1))
            i += 1
        else:
            full += [complex(p), complex(np.conj(p))]
            r = complex(theta[i], theta[i + 1])
            terms += [(r, len(full) - 2), (np.conj(r), len(full) - 1)]
            i += 2
    den = P.polyfromroots(full) if full else np.ones(1, dtype=complex)
    num = P.polyadd(theta[0] * P.polymulx(den), theta[1] * den)
    for r, k in terms:
        num = P.polyadd(num, r * P.polyfromroots(full[:k] + full[k + 1:]))
    scale = data.w_s ** -np.arange(max(len(num), len(den)))
    return (np.real(num) * scale[: len(num)] * data.y_s, np.real(den) * scale[: len(den)])


def _check_rows(poles: np.ndarray, omegas: np.ndarray) -> np.ndarray:
    """Rows g with g theta = Re Y(j w) at ``omegas`` (unit scale), then e >= 0 and d >= 0."""
    rows = _columns(1j * omegas, poles).real
    bounds = np.zeros((2, rows.shape[1]))
    bounds[0, 0] = bounds[1, 1] = 1.0
    return np.vstack((rows, bounds))


def _passive(data: _Data, poles: np.ndarray, drop: tuple[int, ...] = ()) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The coefficients under the passivity constraints, and num, den: positive real (module docstring, 4).

    ``drop``: e (0) and/or d (1) held at 0."""
    from core.synthesis.pr import negative_real_part, pr_test

    a, y = _stacked(data, poles)
    keep = np.array([i not in drop for i in range(a.shape[1])])
    omegas = np.r_[0.0, np.logspace(-_CHECK_DECADES, _CHECK_DECADES, 20 * _CHECK_DECADES + 1)]
    size = float(np.max(np.abs(data.y)))
    for _ in range(_PASSIVE_ROUNDS):
        rows = _check_rows(poles, omegas)[:, keep]
        theta = np.zeros(a.shape[1])
        theta[keep] = _lsi(a[:, keep], y, rows[np.any(rows != 0, axis=1)])
        theta[:2] = np.maximum(theta[:2], 0.0)  # e, d >= 0 hold to rounding in the LSI: exactly
        # e or d that moves Y by rounding's share over the band is none (no 1e-15 kg inerter to realise).
        theta[:2][np.abs(theta[:2]) * np.array([np.max(np.abs(data.sigma)), 1.0]) < 1e-9 * size] = 0.0
        num, den = _polynomials(theta, poles, data)
        w = negative_real_part(num, den)
        if w is None:
            break
        omegas = np.r_[omegas, w / data.w_s * np.array([0.999, 1.0, 1.001])]
    for _ in range(3):
        if pr_test(Admittance(num, den)).positive_real:
            return theta, num, den
        # Re Y dips below 0 between check frequencies (a sharp resonance) or by rounding: a damper of the
        # exact deficit (d: Re Y moves by it at every frequency) closes it.
        theta = theta.copy()
        deficit = max(-_least_real_part(num, den) / data.y_s, 0.0)
        theta[1] += deficit * (1 + 1e-6) + 1e-12 * max(abs(theta[1]), size)
        num, den = _polynomials(theta, poles, data)
    raise InerterLabError("the rational fit could not be made positive real at this order; try a lower order",
                          field="order")


def _least_real_part(num: np.ndarray, den: np.ndarray) -> float:
    """min over w >= 0 of Re Y(j w) [N*s/m], exactly: Re Y = E(w^2)/D(w^2) (``core.synthesis.pr``) at the real
    roots x >= 0 of E' D - E D', at 0 and at infinity."""
    from numpy.polynomial import polynomial as P

    from core.synthesis.pr import even_part

    e, _ = even_part(num, den)
    d, _ = even_part(den, den)
    stationary = P.polysub(P.polymul(P.polyder(e), d), P.polymul(e, P.polyder(d)))
    xs = [0.0]
    if len(stationary) > 1 and np.any(stationary):
        roots = np.roots(np.trim_zeros(stationary, "b")[::-1])
        xs += [float(r.real) for r in roots if r.real > 0 and abs(r.imag) <= 1e-6 * abs(r)]
    values = [P.polyval(x, e) / P.polyval(x, d) for x in xs]
    at_infinity = e[-1] / d[-1] if len(e) == len(d) else (0.0 if len(e) < len(d) else math.inf)
    return float(min(values + [at_infinity]))


def _unpack(z: np.ndarray, kinds: tuple[bool, ...]) -> np.ndarray:
    """Poles (Im >= 0 for a pair) from log parameters; ``kinds`` True for a pair."""
    z = np.clip(z, -_POLE_RANGE, _POLE_RANGE)
    out, i = [], 0
    for pair in kinds:
        if pair:
            out.append(complex(-math.exp(z[i]), math.exp(z[i + 1])))
            i += 2
        else:
            out.append(complex(-math.exp(z[i]), 0.0))
            i += 1
    return np.array(out, dtype=complex)


def _pack(poles: np.ndarray) -> tuple[np.ndarray, tuple[bool, ...]]:
    z, kinds = [], []
    for p in poles:
        z.append(math.log(max(-p.real, 1e-9)))
        if p.imag > 0:
            z.append(math.log(p.imag))
        kinds.append(bool(p.imag > 0))
    return np.array(z), tuple(kinds)


def _refine(data: _Data, poles: np.ndarray, max_nfev: int) -> np.ndarray:
    """The poles by variable projection (module docstring, 3)."""
    from scipy.optimize import least_squares

    if poles.size == 0:
        return poles
    z0, kinds = _pack(poles)

    def residual(z: np.ndarray) -> np.ndarray:
        a, y = _stacked(data, _unpack(z, kinds))
        theta, *_ = np.linalg.lstsq(a, y, rcond=None)
        return a @ theta - y

    res = least_squares(residual, np.clip(z0, -_POLE_RANGE, _POLE_RANGE), method="lm", max_nfev=max_nfev)
    return _unpack(res.x, kinds)


def _starting_poles(data: _Data, order: int) -> np.ndarray:
    """N poles from AAA (module docstring, 2): real ones and one of each pair (Im > 0), in Re s < 0."""
    import warnings

    from scipy.interpolate import AAA

    if order == 0:
        return np.empty(0, dtype=complex)
    pick = np.unique(np.linspace(0, data.sigma.size - 1, min(data.sigma.size, _AAA_POINTS)).astype(int))
    points = np.r_[data.sigma[pick], np.conj(data.sigma[pick])]
    values = np.r_[data.y[pick], np.conj(data.y[pick])]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            found = AAA(points, values, rtol=0.0, max_terms=order + 2, clean_up=False).poles()
        except (ValueError, np.linalg.LinAlgError):
            found = np.empty(0, dtype=complex)
    found = found[np.isfinite(found)]
    found = -np.abs(found.real) + 1j * found.imag  # reflected into Re s < 0
    found = found[np.abs(found) > 1e-4]
    kept, count = [], 0
    for p in sorted(found[found.imag >= -1e-9 * np.abs(found)], key=abs):
        need = 2 if abs(p.imag) > 1e-6 * abs(p) else 1
        if count + need > order:
            continue
        kept.append(p if need == 2 else complex(p.real, 0.0))
        count += need
    band = np.abs(data.sigma)
    spread = np.geomspace(band.min(), band.max(), order - count + 2)[1:-1] if order > count else []
    kept += [complex(-w, 0.0) for w in spread]
    return np.array(kept, dtype=complex)


def _error_pct(data: _Data, theta: np.ndarray, poles: np.ndarray) -> float:
    """:func:`core.identify.fit.weighted_error_pct` of the model at unit scale (Z = sigma Y: the scales cancel)."""
    model = _columns(data.sigma, poles) @ theta
    return weighted_error_pct(model * data.sigma, data.y * data.sigma, (data.weight * np.abs(data.y)) ** 2)


def _fit_order(data: _Data, order: int, start: np.ndarray | None = None, max_nfev: int = 60,
               drop: tuple[int, ...] | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """(poles, theta, num, den, error) of one order; ``drop`` given: e, d held at 0 as said, not tried."""
    poles = _refine(data, _starting_poles(data, order) if start is None else start, max_nfev)
    theta, num, den = _passive(data, poles, drop or ())
    error = _error_pct(data, theta, poles)
    if drop is not None:
        return poles, theta, num, den, error
    # An inerter term e or a damper d that the error hardly needs is left out: no noise-sized element.
    for held in ((0,), (1,), (0, 1)):
        if order == 0 and len(held) == 2:
            continue
        try:
            trial = _passive(data, poles, held)
        except InerterLabError:
            continue
        trial_error = _error_pct(data, trial[0], poles)
        if trial_error <= error * (1 + _PRUNE_REL):
            theta, num, den, error = (*trial, trial_error)
    return poles, theta, num, den, error


def _choose_order(fitted, most: int) -> int:
    """The order by forward steps (module docstring, "Order"): from n, to the lower of n + 1, n + 2 whose
    error is below :data:`_ORDER_STEP` ** (steps) of n's; the first n that neither improves so is kept."""
    n = 0
    while fitted(n) is None and n < most:
        n += 1
    while True:
        better = [m for m in (n + 1, n + 2) if m <= most and fitted(m) is not None
                  and fitted(m)[4] < _ORDER_STEP ** (m - n) * fitted(n)[4]]
        if not better:
            return n
        n = better[0]


def _excited(frf: FrequencyResponse) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    e = frf.excited
    return frf.f[e], frf.admittance[e], frf.coherence[e]


def _bootstrap(frf: FrequencyResponse, data: _Data, order: int, poles: np.ndarray, theta: np.ndarray,
               count: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, float, float]]:
    """Refits of resampled data: (poles [rad/s], num, den, b, c) each (module docstring, "Uncertainty")."""
    rng = np.random.default_rng(_BOOT_SEED)
    f, _, coh = _excited(frf)
    out = []
    if frf.blocks is not None and frf.blocks[0].shape[0] >= 2:
        cxf, pxx = frf.blocks[0][:, frf.excited], frf.blocks[1][:, frf.excited]
        n = cxf.shape[0]
        ratio = frf.admittance[frf.excited] / (cxf.sum(axis=0) / pxx.sum(axis=0) / (2j * math.pi * f))
    else:
        model = _columns(data.sigma, poles) @ theta * data.y_s
        resid = data.y * data.y_s - model
    for _ in range(count):
        if frf.blocks is not None and frf.blocks[0].shape[0] >= 2:
            pick = rng.integers(0, n, n)
            # H1 of the drawn blocks, scaled as the estimate itself is (the sinusoid's is of the whole record).
            y = cxf[pick].sum(axis=0) / pxx[pick].sum(axis=0) / (2j * math.pi * f) * ratio
        else:
            y = model + resid * rng.choice((-1.0, 1.0), resid.size)
        try:
            p, th, num, den, _ = _fit_order(_data(f, y, coh, data.w_s, data.y_s), order, start=poles, max_nfev=15,
                                            drop=tuple(i for i in (0, 1) if theta[i] == 0))
        except InerterLabError:
            continue
        out.append((_all_poles(p) * data.w_s, num, den, th[0] * data.y_s / data.w_s, th[1] * data.y_s))
    return out


def _spread(replicates: list, index: int, size: int) -> list[float | None]:
    """Standard deviation of replicate arrays ``[index]`` element by element (None where degrees differ)."""
    rows = [np.asarray(r[index]) for r in replicates if len(r[index]) == size]
    if len(rows) < 2:
        return [None] * size
    return [float(v) for v in np.std(np.array(rows), axis=0, ddof=1)]


def fit_rational(frf: FrequencyResponse, order: int | None = None, bootstrap: int | None = None) -> RationalFit:
    """Fit the passive rational model Y(s) = num/den to a measured frequency response.

    Parameters
    ----------
    frf : FrequencyResponse
        The measured F/X; its excited band is fitted.
    order : int, optional
        Number of poles, 0 to 7; default: chosen (module docstring, "Order").
    bootstrap : int, optional
        Bootstrap replicates for the uncertainty; default ``DEFAULTS['identify.bootstrap']``, 0 for none.

    Returns
    -------
    RationalFit
        ``params`` ``{"b": e [kg], "c": d [N*s/m]}`` (the proportional and constant terms), Y positive real.

    Raises
    ------
    InerterLabError
        An order outside 0..7 or above what the frequencies can determine.
    """
    f, y, coh = _excited(frf)
    most = max(min(7, f.size - 2), 0)
    if order is not None and not (isinstance(order, int) and 0 <= order <= 7):
        raise InerterLabError(f"the order must be a whole number from 0 to 7 (poles of Y), got {order!r}",
                              field="order")
    if order is not None and order > most:
        raise InerterLabError(f"order {order} has {2 * order + 2} coefficients, more than {f.size} frequencies can "
                              f"determine; ask for order {most} or less, or measure more frequencies", field="order")
    data = _data(f, y, coh)
    fits: dict[int, tuple] = {}

    def fitted(n: int) -> tuple | None:
        if n not in fits:
            try:
                fits[n] = _fit_order(data, n)
            except InerterLabError:
                if order is not None:
                    raise
                fits[n] = None
        return fits[n]

    if order is not None:
        chosen = order
        fitted(order)
    else:
        chosen = _choose_order(fitted, min(MAX_ORDER, most))
    errors = {n: fit[4] for n, fit in sorted(fits.items()) if fit is not None}
    if fits[chosen] is None:
        raise InerterLabError("no order of the rational model could be fitted passive to these data; check the "
                              "recording's excitation and coherence", field="order")
    poles, theta, num, den, error = fits[chosen]
    y_norm = Admittance(num, den)
    count = DEFAULTS["identify.bootstrap"] if bootstrap is None else bootstrap
    replicates = _bootstrap(frf, data, chosen, poles, theta, count) if count else []
    norm = [(np.sort_complex(p), *_normalised(n, d), bb, cc) for p, n, d, bb, cc in replicates]
    b, c = float(theta[0] * data.y_s / data.w_s) + 0.0, float(theta[1] * data.y_s) + 0.0  # no -0.0
    uncertainty = {
        "replicates": len(norm),
        "num": _spread(norm, 1, len(y_norm.num)), "den": _spread(norm, 2, len(y_norm.den)),
        "poles_re": _spread([(p.real,) for p, *_ in norm], 0, chosen),
        "poles_im": _spread([(p.imag,) for p, *_ in norm], 0, chosen),
    }
    spread = [_spread([(np.array([r[k]]),) for r in norm], 0, 1)[0] for k in (3, 4)]
    stderr = {name: (None if theta[i] == 0 else spread[i]) for i, name in enumerate(("b", "c"))}  # held: none
    warnings = [] if len(norm) >= 2 or not count else ["rational: too few averages for a bootstrap; no uncertainty"]
    return RationalFit("rational", {"b": b, "c": c}, stderr, error, (), "frequency", int(f.size), tuple(warnings),
                       num=tuple(float(v) for v in y_norm.num), den=tuple(float(v) for v in y_norm.den),
                       order=chosen, poles=tuple(complex(p) for p in np.sort_complex(_all_poles(poles) * data.w_s)),
                       errors_by_order=errors, uncertainty=uncertainty)


def _all_poles(poles: np.ndarray) -> np.ndarray:
    """Every pole: the real ones and both of each pair."""
    return np.array([q for p in poles for q in ((p,) if p.imag == 0 else (p, np.conj(p)))], dtype=complex)


def _normalised(num: np.ndarray, den: np.ndarray) -> tuple[tuple[float, ...], tuple[float, ...]]:
    y = Admittance(num, den)
    return y.num, y.den
