"""Frequency response and the exact band peak of a rational transfer function H(s) = N(s)/D(s).

Compute first, into a result object (``Response``, ``Peak``); figures are drawn elsewhere from those.

The exact peak: with s = j*omega and w = omega^2, |H(j omega)|^2 = P(w)/Q(w) where P = |N|^2 and
Q = |D|^2 are real polynomials in w. Its stationary points are the real roots of the single polynomial
R = P'Q - PQ'. The band maximum is attained at a band edge or at one of them; evaluating |H| at the
real parts of all roots of R inside the band and at the edges, and taking the largest, is exact: extra
candidates cannot raise the maximum above the true one, and the true maximiser is among them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.polynomial import polynomial as P

from core.defaults import DEFAULTS
from core.errors import InerterLabError
from core.rational import poly
from core.params import Param, table

TWO_PI = 2.0 * math.pi
#: Relative size below which a leading coefficient of the stationary polynomial is rounding noise.
LEADING_RTOL = DEFAULTS["peak.leading_rtol"]
_ROOT_IMAG_RTOL = DEFAULTS["peak.root_imag_rtol"]
_UNDAMPED_RTOL = DEFAULTS["peak.undamped_rtol"]
_UNCANCELLED_RTOL = DEFAULTS["peak.uncancelled_rtol"]
#: Relative error a reported band peak may carry; beyond it the peak is refused (ill-conditioned).
REPORTED_RTOL = DEFAULTS["peak.reported_rtol"]
_CHECK_POINTS = int(DEFAULTS["peak.check_points"])
_EPS = float(np.finfo(float).eps)


@dataclass(frozen=True)
class Response:
    """A frequency response on a grid.

    Attributes
    ----------
    f_hz : ndarray
        Frequencies [Hz].
    dmf : ndarray
        Displacement magnification factor |x_out / x_in| [-] (Eq. 16).
    phase_deg : ndarray
        Phase of x_out / x_in [deg], unwrapped.
    """

    f_hz: np.ndarray
    dmf: np.ndarray
    phase_deg: np.ndarray

    def to_dict(self) -> dict:
        """Every field: ``{"f_hz": [...], "dmf": [...], "phase_deg": [...]}``."""
        return {"f_hz": self.f_hz.tolist(), "dmf": self.dmf.tolist(), "phase_deg": self.phase_deg.tolist()}


@dataclass(frozen=True)
class Peak:
    """The maximum of the DMF over a band.

    Attributes
    ----------
    J : float
        max DMF over [fmin, fmax] [-]; ``inf`` when an undamped resonance lies in the band.
    f_peak_hz : float
        Frequency of that maximum [Hz].
    unbounded : bool
        True when the network has an undamped resonance inside the band (J is infinite).
    """

    J: float
    f_peak_hz: float
    unbounded: bool = False

    def to_dict(self) -> dict:
        """Every field: ``{"J": ..., "f_peak_hz": ..., "unbounded": bool}`` (J is ``inf`` when unbounded;
        :func:`core.serialize.json_ready` writes it as null)."""
        return {"J": self.J, "f_peak_hz": self.f_peak_hz, "unbounded": self.unbounded}


#: The frequency band of J (Eq. 21): the table the explorer's sliders and typed boxes read. The upper
#: end is where a plotted grid still resolves the quarter car's modes (1-15 Hz); the band's pair rule
#: (fmin < fmax) is :func:`check_band`'s.
BAND_PARAMS = table((
    Param("fmin", "band from", "Hz", DEFAULTS["band.fmin"], minimum=0.0, positive=False, maximum=1e4,
          slider=(0.0, 100.0, 0.1), help="the lower band edge"),
    Param("fmax", "band to", "Hz", DEFAULTS["band.fmax"], minimum=0.0, maximum=1e4,
          slider=(0.5, 200.0, 0.5), help="the upper band edge"),
))


def check_band(fmin: float, fmax: float) -> None:
    """Raise InerterLabError unless fmin and fmax are in BAND_PARAMS' ranges (0 to 10 kHz) and
    fmin < fmax [Hz]."""
    BAND_PARAMS["fmin"].check(fmin)
    BAND_PARAMS["fmax"].check(fmax)
    if not fmin < fmax:
        raise InerterLabError(f"fmin must be below fmax, got fmin={fmin} Hz, fmax={fmax} Hz", field="fmin")


def frequency_grid(fmin: float, fmax: float, n: int) -> np.ndarray:
    """``n`` evenly spaced frequencies from ``fmin`` to ``fmax`` inclusive [Hz]."""
    check_band(fmin, fmax)
    n_max = int(DEFAULTS["response.max_n"])
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= n_max:
        raise InerterLabError(f"n must be an integer from 2 to {n_max} (points of the grid), got {n!r}")
    return np.linspace(fmin, fmax, int(n))


def with_frequencies(f_hz: np.ndarray, extra) -> np.ndarray:
    """``f_hz`` with the frequencies ``extra`` inserted in order, each once [Hz].

    A curve drawn on an even grid can step over a narrow resonance (the S1 band peak at 2.24 Hz
    on a 0-10 kHz grid of 2,000 points); drawn through the reported peaks' frequencies it reaches
    them. Values that are None, not finite or outside the grid's span are left out.

    Parameters
    ----------
    f_hz : array_like
        Increasing frequencies [Hz].
    extra : iterable of float or None
        Frequencies to pass through [Hz], e.g. ``Peak.f_peak_hz`` of each curve's band peak.

    Returns
    -------
    numpy.ndarray
        The sorted union of both.
    """
    f = np.asarray(f_hz, dtype=float)
    add = [float(x) for x in extra if x is not None and math.isfinite(x) and f[0] <= x <= f[-1]]
    return np.union1d(f, add) if add else f


def evaluate(num: np.ndarray, den: np.ndarray, f_hz: np.ndarray) -> np.ndarray:
    """H(j 2 pi f) for ``num``/``den`` in descending powers of s, vectorised over ``f_hz`` [Hz]."""
    s = 1j * TWO_PI * np.asarray(f_hz, dtype=float)
    return np.polyval(num, s) / np.polyval(den, s)


def frequency_response(num: np.ndarray, den: np.ndarray, f_hz: np.ndarray) -> Response:
    """DMF and phase of H(s) = num/den on a frequency grid.

    Parameters
    ----------
    num, den : array_like
        Polynomial coefficients in descending powers of s.
    f_hz : array_like
        Frequencies [Hz].

    Returns
    -------
    Response
    """
    f_hz = np.asarray(f_hz, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = evaluate(num, den, f_hz)
    return Response(f_hz=f_hz, dmf=np.abs(h), phase_deg=np.degrees(np.unwrap(np.angle(h))))


def _split_even_odd(coef_asc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """p(j omega) = E(w) + j omega O(w) with w = omega^2; ascending coefficients of E and O.

    Works on the last axis, so a stack of polynomials (one a row) splits in one call.
    """
    even = coef_asc[..., 0::2].copy()
    odd = coef_asc[..., 1::2].copy()
    even[..., 1::2] *= -1.0  # j^2 = -1, j^4 = 1, ...
    odd[..., 1::2] *= -1.0
    return even, odd


def _magnitude_squared(coef_asc: np.ndarray) -> np.ndarray:
    """Ascending coefficients of |p(j omega)|^2 as a polynomial in w = omega^2."""
    even, odd = _split_even_odd(coef_asc)
    sq = np.convolve(even, even)
    if odd.size:
        sq = poly.add(sq, np.concatenate(([0.0], np.convolve(odd, odd))))
    return sq


def _stationary_polynomial(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """R = P'Q - PQ' (ascending), whose real roots are the stationary points of P/Q."""
    r = poly.sub(poly.mul(poly.derivative(p), q), poly.mul(p, poly.derivative(q)))
    # Leading terms at rounding level (a b of 1e-60 kg, say) would put their root at ~1/eps, far out
    # of any band, and wreck the companion matrix: drop them.
    return poly.trim(r, LEADING_RTOL)


@lru_cache(maxsize=None)
def _subdiagonal(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the ones of an n x n companion matrix."""
    return np.arange(1, n), np.arange(n - 1)


def companion_roots(coef_asc) -> np.ndarray:
    """Complex roots of a polynomial (ascending coefficients, non-zero leading one).

    The eigenvalues of its companion matrix, as ``np.roots`` finds them, without its checks: the
    optimiser's inner loop calls it about a thousand times an optimisation.

    Parameters
    ----------
    coef_asc : sequence of float
        Coefficients, lowest power first.
    """
    n = len(coef_asc) - 1
    if n < 1:
        return np.zeros(0, dtype=complex)
    companion = np.zeros((n, n))
    companion[_subdiagonal(n)] = 1.0
    lead = coef_asc[-1]
    companion[:, -1] = [-v / lead for v in coef_asc[:-1]]
    return np.linalg.eigvals(companion)


def _horner(coef_asc: np.ndarray, x: np.ndarray) -> np.ndarray:
    """p(x) for ascending coefficients on the last axis: one polynomial, or a stack of them (one a
    row, each evaluated at its own row of ``x``)."""
    out = np.zeros_like(x) + coef_asc[..., -1:]
    for k in range(coef_asc.shape[-1] - 2, -1, -1):
        out = out * x + coef_asc[..., k : k + 1]
    return out


def _scale(num: np.ndarray, den: np.ndarray, fmax: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Ascending coefficients in sigma = s / omega_ref, each normalised; and omega_ref [rad/s].

    omega_ref is the geometric mean of the denominator's roots, so that the coefficients of the
    scaled polynomials are of comparable size and the root finding well conditioned.
    """
    num_asc = np.asarray(num, dtype=float)[::-1]
    den_asc = np.asarray(den, dtype=float)[::-1]
    nz = np.flatnonzero(den_asc)
    if nz.size == 0:
        raise InerterLabError("the transfer function's denominator is zero: the network is singular")
    lo, hi = nz[0], nz[-1]
    if hi > lo:
        omega_ref = (abs(den_asc[lo]) / abs(den_asc[hi])) ** (1.0 / (hi - lo))
    else:
        omega_ref = TWO_PI * max(fmax, 1.0)
    powers = omega_ref ** np.arange(max(len(num_asc), len(den_asc)))
    num_s = num_asc * powers[: len(num_asc)]
    den_s = den_asc * powers[: len(den_asc)]
    return num_s / np.abs(num_s).max(), den_s / np.abs(den_s).max(), omega_ref


def band_peak(num: np.ndarray, den: np.ndarray, fmin: float, fmax: float, verify: bool = True,
              coef_error: tuple[np.ndarray, np.ndarray] | None = None) -> Peak:
    """The exact maximum of |H(j 2 pi f)| over f in [fmin, fmax].

    Parameters
    ----------
    num, den : array_like
        Polynomial coefficients of H(s) in descending powers of s.
    fmin, fmax : float
        The band [Hz] (the paper's is 0-50 Hz, Eq. 21).
    verify : bool
        Check the answer before returning it (:func:`verify_peak`): a reported J is either right to
        ``REPORTED_RTOL`` or refused. Search loops that only compare peaks pass False and verify
        the optimum they report.
    coef_error : (ndarray, ndarray), optional
        Bounds of the coefficients' own errors (descending, like ``num`` and ``den``), when they
        come from sums that cancel (``core.network.polynomials.transfer_error_bounds``); default:
        the coefficients are products of the parameters, correct to a few units of rounding.

    Returns
    -------
    Peak
        ``J = inf`` and ``unbounded = True`` when an undamped resonance lies in the band.

    Raises
    ------
    InerterLabError
        The polynomials are too ill-conditioned for double precision to give the peak (with
        ``verify``), or |H| overflows.
    """
    peak = _band_peak(num, den, fmin, fmax)
    if verify and not peak.unbounded:
        verify_peak(num, den, fmin, fmax, peak, coef_error)
    return peak


def _evaluation_error(coef_desc: np.ndarray, s: np.ndarray, coef_err: np.ndarray | None = None) -> np.ndarray:
    """Relative error bound of p(s) as computed: (sum of (e_i + (2 d + 2) eps |a_i|) |s|^i) / |p(s)|.

    ``e_i`` bounds the coefficients' own errors (default ``2 eps |a_i|``: a product of parameters);
    the second term is the rounding of Horner's rule of degree d. Near a root of p the bound grows
    as 1/|p|: that is where J stops being computable.
    """
    coef_desc = np.asarray(coef_desc, dtype=float)
    degree = max(len(coef_desc) - 1, 0)
    own = 2.0 * _EPS * np.abs(coef_desc) if coef_err is None else np.asarray(coef_err, dtype=float)
    size = np.polyval(own + (2 * degree + 2) * _EPS * np.abs(coef_desc), np.abs(s))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(size > 0, size / np.abs(np.polyval(coef_desc, s)), 0.0)


def verify_peak(num: np.ndarray, den: np.ndarray, fmin: float, fmax: float, peak: Peak,
                coef_error: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Raise InerterLabError unless ``peak`` is the band maximum to within ``REPORTED_RTOL``.

    Two checks of the stationary-point method, each cheap next to it:

    - the DMF at the peak is computable: the rounding error bound of N and D at j omega_peak
      (their condition numbers times eps) is below ``REPORTED_RTOL``. Near a resonance that no
      damper reaches, |D| is a cancellation of much larger terms and J would be rounding noise.
    - no frequency beats it: the DMF at every resonance of D in the band (|pole| and its damped
      frequency) and on a grid (linear and geometric), where computable, is not above J. When the
      polynomials' coefficients span too many decades, the stationary polynomial's roots lose a
      peak; this finds it.

    Parameters
    ----------
    num, den : array_like
        Coefficients of H(s), descending powers of s.
    fmin, fmax : float
        The band [Hz].
    peak : Peak
        What :func:`band_peak` found (finite).
    coef_error : (ndarray, ndarray), optional
        Bounds of the coefficients' own errors, see :func:`band_peak`.
    """
    num = np.asarray(num, dtype=float)
    den = np.asarray(den, dtype=float)
    num_err, den_err = coef_error if coef_error is not None else (None, None)
    s_peak = np.array([1j * TWO_PI * peak.f_peak_hz])
    error = float(_evaluation_error(num, s_peak, num_err)[0] + _evaluation_error(den, s_peak, den_err)[0])
    if not error <= REPORTED_RTOL:
        raise InerterLabError(
            f"the band peak near {peak.f_peak_hz:.4g} Hz cannot be computed reliably in double precision for "
            f"these values (a resonance is so lightly damped, or the parameters so far apart, that rounding "
            f"could change J by {min(error, 1.0):.0%}); bring the values nearer each other or add damping")
    poles = companion_roots(den[::-1]) if den.size > 1 and den[0] != 0 else np.zeros(0, complex)
    f_res = np.concatenate((np.abs(poles), np.abs(poles.imag))) / TWO_PI
    f_lin = np.linspace(fmin, fmax, _CHECK_POINTS // 2)
    f_geo = np.geomspace(max(fmin, fmax * 1e-6), fmax, _CHECK_POINTS // 2)
    f = np.concatenate((f_lin, f_geo, f_res[(f_res >= fmin) & (f_res <= fmax)]))
    s = 1j * TWO_PI * f
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        gain = np.abs(np.polyval(num, s) / np.polyval(den, s))
        err_n, err_d = _evaluation_error(num, s, num_err), _evaluation_error(den, s, den_err)
        # The largest the true DMF can be there, given the rounding of N and D (inf: D may vanish).
        most = np.where(err_d < 1.0, gain * (1.0 + err_n) / (1.0 - err_d), np.inf)
    beaten = most > peak.J * (1.0 + REPORTED_RTOL)
    if np.any(beaten):
        at = float(f[beaten][np.argmax(most[beaten])])
        raise InerterLabError(
            f"the band peak cannot be found reliably for these values: the DMF near {at:.4g} Hz may exceed the "
            f"{peak.J:.6g} found at {peak.f_peak_hz:.4g} Hz (a resonance there is too lightly damped, or the "
            "transfer function's coefficients span too many decades, for double precision); bring the values "
            "nearer each other or add damping")


def _band_peak(num: np.ndarray, den: np.ndarray, fmin: float, fmax: float) -> Peak:
    """:func:`band_peak` without its check."""
    check_band(fmin, fmax)
    if not np.any(num):
        return Peak(J=0.0, f_peak_hz=float(fmin))
    num_s, den_s, omega_ref = _scale(num, den, fmax)
    w_lo = (TWO_PI * fmin / omega_ref) ** 2
    w_hi = (TWO_PI * fmax / omega_ref) ** 2

    # A lossless denominator (no odd powers of s) has its poles on the j omega axis.
    pole = _undamped_pole(num_s, den_s, w_lo, w_hi) if not np.any(den_s[1::2]) else None
    if pole is not None:
        return Peak(J=math.inf, f_peak_hz=float(math.sqrt(pole) * omega_ref / TWO_PI), unbounded=True)

    p = _magnitude_squared(num_s)
    q = _magnitude_squared(den_s)
    re = companion_roots(_stationary_polynomial(p, q)).real
    w = np.concatenate(([w_lo, w_hi], re[(re > w_lo) & (re < w_hi)]))
    # Choose among the candidates by D(j omega) itself, not by the expanded |D|^2: near a sharp
    # resonance |D|^2 is a cancellation of terms of size 1 and its relative error grows as 1/|D|^2.
    sigma = 1j * np.sqrt(w)
    d_w = np.abs(_horner(den_s, sigma))
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = np.where(d_w > 0, np.abs(_horner(num_s, sigma)) / d_w, np.inf)
    best = int(np.argmax(gain))
    f_peak = min(max(math.sqrt(w[best]) * omega_ref / TWO_PI, fmin), fmax)  # rounding stays in band
    # Report the value from the unscaled transfer function at the maximiser.
    with np.errstate(divide="ignore", invalid="ignore"):
        value = float(np.abs(evaluate(num, den, np.array([f_peak]))[0]))
    omega = math.sqrt(w[best])
    if abs(_horner(den_s, np.array([1j * omega]))[0]) <= _UNDAMPED_RTOL * (np.abs(den_s) @ omega ** np.arange(den_s.size)):
        # A mode the dampers do not reach: a pole on the axis although D has odd terms.
        return Peak(J=math.inf, f_peak_hz=float(f_peak), unbounded=True)
    if math.isnan(value):
        # |H| overflowed: the band or the coefficients are out of floating-point reach.
        raise InerterLabError(f"the band peak over {fmin:g}-{fmax:g} Hz cannot be computed in floating point "
                              "for these values; use a band and parameters nearer the physical scale")
    return Peak(J=value, f_peak_hz=float(f_peak))


def _undamped_pole(num_s: np.ndarray, den_s: np.ndarray, w_lo: float, w_hi: float) -> float | None:
    """w (scaled) of a root of D(j omega) on the band's real axis, or None.

    D(j omega) = E(w) + j omega O(w) vanishes where E and omega*O both do: check the real roots of E.
    """
    even, odd = _split_even_odd(den_s)
    even = np.trim_zeros(even, "b")
    if even.size < 2:
        return None
    for root in P.polyroots(even):
        w = root.real
        if abs(root.imag) > _ROOT_IMAG_RTOL * max(1.0, abs(w)) or not (w_lo * (1 - 1e-12) <= w <= w_hi * (1 + 1e-12)):
            continue
        omega = math.sqrt(w)
        size = np.abs(den_s) @ (omega ** np.arange(den_s.size))
        d = abs(P.polyval(w, even) + 1j * omega * P.polyval(w, odd)) if odd.size else abs(P.polyval(w, even))
        if d <= _UNDAMPED_RTOL * size:
            n_size = np.abs(num_s) @ (omega ** np.arange(num_s.size))
            n = abs(P.polyval(1j * omega, num_s))
            if n > _UNCANCELLED_RTOL * n_size:  # not cancelled by a zero of N
                return w
    return None


def local_maxima(num: np.ndarray, den: np.ndarray, fmin: float, fmax: float) -> list[tuple[float, float]]:
    """All local maxima (f [Hz], DMF [-]) of |H| in the band, edges included, descending by DMF.

    Used to report the peaks of an optimum (typically two of equal height).
    """
    check_band(fmin, fmax)
    num_s, den_s, omega_ref = _scale(num, den, fmax)
    w_lo = (TWO_PI * fmin / omega_ref) ** 2
    w_hi = (TWO_PI * fmax / omega_ref) ** 2
    r = _stationary_polynomial(_magnitude_squared(num_s), _magnitude_squared(den_s))
    dr = poly.derivative(r)
    found = [
        root.real
        for root in companion_roots(r)
        if abs(root.imag) <= 1e-6 * max(1.0, abs(root.real))
        and w_lo < root.real < w_hi
        and P.polyval(root.real, dr) < 0
    ]
    # An edge is a maximum where the gain falls into the band.
    if P.polyval(w_lo, r) < 0:
        found.append(w_lo)
    if P.polyval(w_hi, r) > 0:
        found.append(w_hi)
    f_hz = np.sqrt(np.maximum(found, 0.0)) * omega_ref / TWO_PI
    dmf = np.abs(evaluate(num, den, f_hz))
    return sorted(((float(f), float(g)) for f, g in zip(f_hz, dmf)), key=lambda item: -item[1])


def transfer_function(num: np.ndarray, den: np.ndarray):
    """The ``control.TransferFunction`` num/den, for users of python-control.

    Parameters
    ----------
    num, den : array_like
        Coefficients in descending powers of s.
    """
    import control  # imported here: python-control is slow to import and only this needs it

    return control.TransferFunction(np.asarray(num, float), np.asarray(den, float))


def band_peak_batch(num: np.ndarray, den: np.ndarray, fmin: float, fmax: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact band peaks of many transfer functions at once (the optimiser's grid stage).

    The method of :func:`band_peak`, vectorised over rows: the stationary polynomial of every row,
    the eigenvalues of a stack of companion matrices, the gain at each candidate.

    Parameters
    ----------
    num : ndarray, shape (N, a)
        Numerators, descending powers of s, one row each.
    den : ndarray, shape (N, d)
        Denominators, descending powers of s; every leading coefficient non-zero.
    fmin, fmax : float
        The band [Hz].

    Returns
    -------
    J : ndarray, shape (N,)
        Peak DMF of each row [-]; ``inf`` where an undamped resonance lies in the band.
    f_peak_hz : ndarray, shape (N,)
        Where each peak is [Hz].
    """
    check_band(fmin, fmax)
    num = np.atleast_2d(np.asarray(num, dtype=float))
    den = np.atleast_2d(np.asarray(den, dtype=float))
    if np.any(den[:, 0] == 0):
        raise InerterLabError("band_peak_batch needs every denominator's leading coefficient non-zero")
    deg = den.shape[1] - 1
    num_asc, den_asc = num[:, ::-1], den[:, ::-1]
    omega_ref = (np.abs(den_asc[:, 0]) / np.abs(den_asc[:, -1])) ** (1.0 / deg)
    powers = omega_ref[:, None] ** np.arange(max(num.shape[1], den.shape[1]))
    num_s = num_asc * powers[:, : num.shape[1]]
    den_s = den_asc * powers[:, : den.shape[1]]
    num_s /= np.abs(num_s).max(axis=1, keepdims=True)
    den_s /= np.abs(den_s).max(axis=1, keepdims=True)

    p = _magnitude_squared_rows(num_s)
    q = _magnitude_squared_rows(den_s)
    dp = p[:, 1:] * np.arange(1, p.shape[1])
    dq = q[:, 1:] * np.arange(1, q.shape[1])
    r = _conv_rows(dp, q)
    pdq = _conv_rows(p, dq)
    width = max(r.shape[1], pdq.shape[1])
    r = np.pad(r, ((0, 0), (0, width - r.shape[1]))) - np.pad(pdq, ((0, 0), (0, width - pdq.shape[1])))
    # Trailing (highest-power) coefficients that vanish in every row are dropped; rows whose leading
    # coefficient still vanishes go through the scalar path.
    scale = np.abs(r).max(axis=1, keepdims=True)
    while r.shape[1] > 1 and np.all(np.abs(r[:, -1]) <= 1e-13 * scale[:, 0]):
        r = r[:, :-1]
    n = r.shape[1] - 1
    w_lo = (TWO_PI * fmin / omega_ref) ** 2
    w_hi = (TWO_PI * fmax / omega_ref) ** 2
    cand = [w_lo[:, None], w_hi[:, None]]
    regular = np.abs(r[:, -1]) > 1e-13 * scale[:, 0]
    if n >= 1:
        companion = np.zeros((len(r), n, n))
        companion[:, 1:, :-1] = np.eye(n - 1)
        lead = np.where(regular, r[:, -1], 1.0)
        companion[:, :, -1] = -r[:, :-1] / lead[:, None]
        re = np.linalg.eigvals(companion).real
        inside = (re > w_lo[:, None]) & (re < w_hi[:, None])
        cand.append(np.where(inside, re, w_lo[:, None]))
    w = np.concatenate(cand, axis=1)
    q_w = _horner(q, w)
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = np.where(q_w > 0, _horner(p, w) / q_w, np.inf)
    best = np.argmax(gain, axis=1)
    w_best = w[np.arange(len(w)), best]
    f_peak = np.clip(np.sqrt(w_best) * omega_ref / TWO_PI, fmin, fmax)
    s = 1j * TWO_PI * f_peak
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.abs(_horner(num_asc, s[:, None])[:, 0] / _horner(den_asc, s[:, None])[:, 0])
    lossless = ~np.any(den_s[:, 1::2], axis=1)
    for i in np.flatnonzero(~regular | lossless):
        peak = band_peak(num[i], den[i], fmin, fmax, verify=False)
        value[i], f_peak[i] = peak.J, peak.f_peak_hz
    return value, f_peak


def _conv_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise polynomial product of two coefficient stacks."""
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1))
    for i in range(a.shape[1]):
        out[:, i : i + b.shape[1]] += a[:, i : i + 1] * b
    return out


def _magnitude_squared_rows(coef_asc: np.ndarray) -> np.ndarray:
    """:func:`_magnitude_squared` of each row of a stack."""
    even, odd = _split_even_odd(coef_asc)
    sq = _conv_rows(even, even)
    if odd.shape[1]:
        oo = _conv_rows(odd, odd)
        width = max(sq.shape[1], oo.shape[1] + 1)
        sq = np.pad(sq, ((0, 0), (0, width - sq.shape[1])))
        sq[:, 1 : 1 + oo.shape[1]] += oo
    return sq
