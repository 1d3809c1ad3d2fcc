"""The measured frequency response: the dynamic stiffness ``H = F/X`` of a device from x(t), F(t).

Two readings of a recording, chosen from the signal:

- **periodic excitation** -- one sinusoid (the paper's), a stepped sine, or a multisine recorded over
  whole periods -- is read at its own lines: the sinusoids are fitted by least squares at their
  frequencies (``core.fitting.sine``) or read at their DFT bins, so nothing leaks between lines;
- anything else (a sweep, random motion) by **Welch averaging**: Hann segments with half overlap
  (each segment's spectrum taken once for x and F: the estimate of ``scipy.signal.welch`` and
  ``scipy.signal.csd`` in half their passes) give ``H1 = Gxf/Gxx``, ``H2 = Gff/Gfx`` and the
  coherence ``|Gxf|^2/(Gxx Gff)``.

The confidence band is the radius of the region that holds the true H with probability
``DEFAULTS['identify.confidence']`` (Bendat & Piersol, *Random Data*, 4th ed., 2010, Sec. 9.2.4, for
``n_d`` averages and coherence ``g2``):

    r^2 = 2/(2 n_d - 2) * F_{2, 2 n_d - 2; P} * (1 - g2)/g2 * |H1|^2

with ``F`` the F-distribution's quantile. Averages of overlapping segments are not independent, so
the band of a Welch estimate is slightly optimistic; that of periodic blocks is exact for white noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import fft as sfft

from core.defaults import DEFAULTS
from core.errors import InerterLabError
from core.fitting.sine import fit_sine_basis, sine_basis
from core.recording import Recording

_MAX_LINES = 512  # a multisine has at most this many lines (more: read as broadband)
_MAX_BLOCKS = 16  # periodic blocks that give coherence and the band
_STEPPED_SHARE = 0.4  # steps of a stepped sine cover at least this share of the record


@dataclass(frozen=True)
class FrequencyResponse:
    """A measured dynamic stiffness ``F/X`` [N/m] with its quality.

    Attributes
    ----------
    f : numpy.ndarray
        Frequencies [Hz], increasing, > 0.
    h1 : numpy.ndarray
        H1 estimate ``Gxf/Gxx`` of F/X (complex) [N/m]; the estimate fitted and reported.
    h2 : numpy.ndarray
        H2 estimate ``Gff/Gfx`` [N/m] (equal to H1 where the coherence is 1).
    coherence : numpy.ndarray
        Ordinary coherence, 0 to 1 (1 where it cannot be estimated: one block, or a table without it).
    radius : numpy.ndarray
        Radius of the confidence region of H1 [N/m] (NaN where it cannot be estimated).
    excited : numpy.ndarray
        True at the frequencies the input excites (the excited band).
    n_averages : int
        Welch segments or periodic blocks averaged.
    method : str
        ``"welch"``, ``"sine"``, ``"stepped-sine"``, ``"multisine"`` or ``"table"``.
    warnings : tuple of str
        What was assumed or found doubtful.
    blocks : (numpy.ndarray, numpy.ndarray) or None
        Each average's ``conj(X) F`` and ``|X|^2`` (averages x frequencies), for a bootstrap over the
        averages; None for a table. Not in :meth:`to_dict`.
    """

    f: np.ndarray = field(repr=False)
    h1: np.ndarray = field(repr=False)
    h2: np.ndarray = field(repr=False)
    coherence: np.ndarray = field(repr=False)
    radius: np.ndarray = field(repr=False)
    excited: np.ndarray = field(repr=False)
    n_averages: int = 1
    method: str = "welch"
    warnings: tuple[str, ...] = ()
    blocks: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False, compare=False)

    @property
    def band(self) -> tuple[float, float]:
        """Lowest and highest excited frequency [Hz]."""
        f = self.f[self.excited]
        return float(f[0]), float(f[-1])

    @property
    def admittance(self) -> np.ndarray:
        """``Y = F/V = H1/(j w)``, force per relative velocity [N*s/m] (complex)."""
        return self.h1 / (2j * np.pi * self.f)

    def to_dict(self) -> dict[str, Any]:
        """Every attribute, JSON-ready (complex values as real and imaginary parts)."""
        return {
            "f_hz": self.f.tolist(),
            "h1_re": self.h1.real.tolist(), "h1_im": self.h1.imag.tolist(),
            "h2_re": self.h2.real.tolist(), "h2_im": self.h2.imag.tolist(),
            "coherence": self.coherence.tolist(),
            "radius_N_per_m": self.radius.tolist(),
            "excited": self.excited.tolist(),
            "band_hz": list(self.band),
            "n_averages": self.n_averages,
            "method": self.method,
            "confidence": DEFAULTS["identify.confidence"],
            "warnings": list(self.warnings),
        }


def confidence_radius(h: np.ndarray, coherence: np.ndarray, n_averages: int,
                      level: float | None = None) -> np.ndarray:
    """Radius of the confidence region of an H1 estimate (Bendat & Piersol, Sec. 9.2.4).

    Parameters
    ----------
    h : numpy.ndarray
        H1 estimate [any unit] (complex).
    coherence : numpy.ndarray
        Its coherence, 0 to 1.
    n_averages : int
        Independent averages n_d; below 2 the radius is NaN.
    level : float, optional
        Probability of the region; default ``DEFAULTS['identify.confidence']``.

    Returns
    -------
    numpy.ndarray
        ``|H| sqrt(2/(2 n_d - 2) F_{2, 2 n_d - 2; level} (1 - g2)/g2)`` [unit of h].
    """
    if n_averages < 2:
        return np.full(np.shape(h), np.nan)
    level = DEFAULTS["identify.confidence"] if level is None else level
    dof = 2 * n_averages - 2
    g2 = np.clip(coherence, 1e-300, 1.0)
    return np.abs(h) * np.sqrt(2.0 / dof * f_quantile_2(level, dof) * (1.0 - g2) / g2)


def f_quantile_2(level: float, dof: int) -> float:
    """The quantile ``F_{2, dof; level}`` of the F-distribution with 2 and ``dof`` degrees of freedom [-].

    In closed form (its CDF is ``1 - (1 + 2 x / dof)^(-dof/2)``): ``dof/2 ((1 - level)^(-2/dof) - 1)``;
    ``scipy.stats.f.ppf`` gives the same (a test checks) for a second of import time.
    """
    return dof / 2.0 * ((1.0 - level) ** (-2.0 / dof) - 1.0)


def check_signals(recording: Recording) -> None:
    """Refuse a constant or clipped force or displacement (the FRF would be meaningless).

    Raises
    ------
    InerterLabError
        ``field="force_col"`` or ``"disp_col"``, naming the file and what is wrong.
    """
    share = DEFAULTS["identify.clip_fraction"]
    for role, values, fld in (("displacement", recording.x, "disp_col"), ("force", recording.force, "force_col")):
        if np.ptp(values) <= 1e-12 * max(float(np.max(np.abs(values))), 1e-300):
            raise InerterLabError(f"{recording.name}: the {role} is constant; choose the right {role} column",
                                  field=fld)
        for end, value in (("maximum", values.max()), ("minimum", values.min())):
            at = int(np.count_nonzero(values == value))
            if at >= max(5, share * values.size):
                raise InerterLabError(
                    f"{recording.name}: the {role} is clipped ({at} samples sit at its {end} {value:.6g}); "
                    "record again with a larger range of the sensor or the amplifier", field=fld)


def _uniform_rate(recording: Recording, required: bool = True) -> float | None:
    """The sample rate [Hz]; None (or an error when ``required``) if the samples are unevenly spaced."""
    steps = np.diff(recording.t)
    dt = float(np.median(steps))
    if np.ptp(steps) > 0.01 * dt:
        if not required:
            return None
        raise InerterLabError(f"{recording.name}: the samples are not evenly spaced in time (steps from "
                              f"{steps.min():.3g} to {steps.max():.3g} s); resample onto a uniform grid", field="file")
    return 1.0 / dt


def _phasor(sine) -> complex:
    """The complex amplitude ``A e^{j phase}`` of ``A sin(w t + phase)``."""
    return sine.amplitude * complex(math.cos(sine.phase), math.sin(sine.phase))


def _block_lines(t: np.ndarray, x: np.ndarray, force: np.ndarray, omegas: np.ndarray,
                 n_blocks: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-block complex amplitudes of x and F at fixed ``omegas`` [rad/s], by least squares: X, F (blocks x lines)."""
    edges = np.linspace(0, t.size, n_blocks + 1).astype(int)
    xs, fs_ = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        tb = t[lo:hi] - t[0]
        cols = [np.ones_like(tb)]
        for w in omegas:
            cols += [np.sin(w * tb), np.cos(w * tb)]
        basis = np.column_stack(cols)
        coef, *_ = np.linalg.lstsq(basis, np.column_stack((x[lo:hi], force[lo:hi])), rcond=None)
        # a sin + b cos = Im((a + j b) e^{j w t}): the phasor is a + j b.
        phasors = coef[1::2] + 1j * coef[2::2]
        xs.append(phasors[:, 0])
        fs_.append(phasors[:, 1])
    return np.array(xs), np.array(fs_), edges


def _averaged(xs: np.ndarray, fs_: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """H1, H2 and coherence from block spectra (blocks x lines)."""
    gxx = np.sum(np.abs(xs) ** 2, axis=0)
    gff = np.sum(np.abs(fs_) ** 2, axis=0)
    gxf = np.sum(np.conj(xs) * fs_, axis=0)
    h1 = gxf / gxx
    h2 = gff / np.conj(gxf)
    return h1, h2, np.clip(np.abs(gxf) ** 2 / (gxx * gff), 0.0, 1.0)


def _global_phasors(t: np.ndarray, x: np.ndarray, force: np.ndarray, omega: float) -> tuple[complex, complex]:
    """Phasors of x and F on the whole stretch, as ``fit`` (core.fitting) reads them."""
    basis = sine_basis(t, omega)
    return _phasor(fit_sine_basis(t, x, basis=basis)[0]), _phasor(fit_sine_basis(t, force, basis=basis)[0])


def _line_bins(x: np.ndarray) -> np.ndarray | None:
    """The DFT bins that hold 99.9 % of the power of ``x``, or None when they are too many (broadband)."""
    power = np.abs(sfft.rfft(x - x.mean())) ** 2
    power[0] = 0.0
    order = np.argsort(power)[::-1]
    count = int(np.searchsorted(np.cumsum(power[order]) / power.sum(), 0.999)) + 1
    return None if count > min(_MAX_LINES, power.size // 20) else np.sort(order[:count])


def _multisine(recording: Recording, bins: np.ndarray):
    """``(f, X, F, blocks, H1)`` of a multisine over whole periods, read at its DFT ``bins`` (no leakage)."""
    x, force = recording.x, recording.force
    periods = int(np.gcd.reduce(bins))
    blocks = max(d for d in range(1, _MAX_BLOCKS + 1) if periods % d == 0 and x.size % d == 0)
    n = x.size // blocks
    xs = sfft.rfft(x.reshape(blocks, n), axis=1)[:, bins // blocks]
    fs_ = sfft.rfft(force.reshape(blocks, n), axis=1)[:, bins // blocks]
    whole = sfft.rfft(force)[bins] / sfft.rfft(x)[bins]
    return bins / (x.size / recording.sample_rate), xs, fs_, blocks, whole


def _one_peak(x: np.ndarray) -> bool:
    """Whether 90 % of the Hann-windowed power of x is within 4 bins of its peak (worth a sinusoid fit)."""
    power = np.abs(sfft.rfft((x - x.mean()) * np.hanning(x.size))) ** 2
    power[0] = 0.0
    k = int(np.argmax(power))
    return float(power[max(k - 4, 0):k + 5].sum()) >= 0.9 * float(power.sum())


def _lines(recording: Recording, uniform: bool):
    """``(method, f, X, F, blocks, H1)`` of periodic excitation (X, F: blocks x lines), or None for broadband.

    A sinusoid's H1 is the ratio of its phasors on the whole stretch (the least squares of ``fit``);
    the blocks give the coherence, H2 and the band.
    """
    t, x, force = recording.t, recording.x, recording.force
    sine = fit_sine_basis(t, x)[0] if _one_peak(x) else None
    if sine is not None and sine.r2 >= DEFAULTS["fitting.sine_r2_min"]:
        method, stretches = "sine", [(slice(0, t.size), sine.omega)]
    else:
        bins = _line_bins(x) if uniform else None
        if uniform and bins is None:
            return None  # broadband: no need to look for steps
        from core.fitting.kinematics import _steps  # lazily: core.fitting's package is seconds of imports

        steps = _steps(recording)
        # Steps that hold most of the record: a stepped sine (a few short sinusoidal stretches are not).
        if len(steps) >= 2 and sum(sl.stop - sl.start for sl, _, _ in steps) >= _STEPPED_SHARE * t.size:
            method, stretches = "stepped-sine", [(sl, step.omega) for sl, step, _ in steps]
        else:
            return None if bins is None else ("multisine", *_multisine(recording, bins))
    blocks = int(min([_MAX_BLOCKS] + [max(1, w * (t[sl][-1] - t[sl][0]) / (2 * math.pi) // 2)
                                      for sl, w in stretches]))
    xs, fs_, h1 = [], [], []
    for sl, w in stretches:
        xb, fb, _ = _block_lines(t[sl], x[sl], force[sl], np.array([w]), blocks)
        xs.append(xb[:, 0])
        fs_.append(fb[:, 0])
        px, pf = _global_phasors(t[sl], x[sl], force[sl], w)
        h1.append(pf / px)
    freqs = np.array([w / (2 * math.pi) for _, w in stretches])
    return method, freqs, np.array(xs).T, np.array(fs_).T, blocks, np.array(h1)


def _global_phasors(t: np.ndarray, x: np.ndarray, force: np.ndarray, omega: float) -> tuple[complex, complex]:
    """Phasors of x and F on the whole stretch, as ``fit`` (core.fitting) reads them."""
    basis = sine_basis(t, omega)
    return _phasor(fit_sine_basis(t, x, basis=basis)[0]), _phasor(fit_sine_basis(t, force, basis=basis)[0])


def _welch(recording: Recording, fs: float, resolution: float | None, averages: int | None = None):
    n = recording.n_samples
    min_avg = DEFAULTS["identify.min_averages"]
    if resolution is not None and not (math.isfinite(resolution) and 0 < resolution < fs / 8):
        raise InerterLabError(f"the resolution must be a frequency above 0 and below fs/8 = {fs / 8:.4g} Hz, got "
                              f"{resolution!r}", field="resolution")
    if resolution is None:
        aim = DEFAULTS["identify.averages"] if averages is None else averages
        nperseg = 2 ** int(math.floor(math.log2(max(2 * n / (aim + 1), 8))))
    else:
        nperseg = int(round(fs / resolution))
    averages = (n - nperseg) // (nperseg // 2) + 1 if n >= nperseg else 0
    if averages < min_avg:
        asked = f"a resolution of {fs / nperseg:.3g} Hz" if resolution is not None else "the default resolution"
        raise InerterLabError(
            f"{recording.name}: {recording.duration:.3g} s is too short to average {min_avg} Welch segments at "
            f"{asked}; record longer or ask for a coarser resolution", field="resolution")
    # Each segment's spectrum once for x and F (scipy's welch and csd would take four passes): Hann
    # window, half overlap, constant detrend, one-sided; the same H1, H2 and coherence (a test checks).
    from numpy.lib.stride_tricks import sliding_window_view

    window = 0.5 - 0.5 * np.cos(2 * math.pi * np.arange(nperseg) / nperseg)  # get_window("hann"): periodic
    spectra = []
    for y in (recording.x, recording.force):
        segments = sliding_window_view(y, nperseg)[::nperseg // 2][:averages]
        segments = (segments - segments.mean(axis=1, keepdims=True)) * window
        spectra.append(sfft.rfft(segments, axis=1))
    sx, sf = spectra
    f = sfft.rfftfreq(nperseg, 1.0 / fs)
    pxx = np.abs(sx) ** 2
    cxf = np.conj(sx) * sf  # conj(X) F: H1 = Gxf / Gxx is F/X
    return f, pxx.mean(axis=0), np.mean(np.abs(sf) ** 2, axis=0), cxf.mean(axis=0), averages, (cxf, pxx)


def _check_band(fs: float, band: tuple[float, float] | None, name: str) -> None:
    if band is None:
        return
    lo, hi = band
    if not (math.isfinite(lo) and not math.isnan(hi)):
        raise InerterLabError(f"the band [{lo:g}, {hi:g}] Hz is not a pair of numbers; give finite fmin, fmax",
                              field="band")
    if math.isinf(hi):
        hi = fs / 2
    if not (0 <= lo < hi):
        raise InerterLabError(f"the band [{lo:g}, {hi:g}] Hz is empty; give fmin < fmax", field="band")
    if hi > fs / 2:
        raise InerterLabError(f"{name}: sampled at {fs:.6g} Hz, it holds nothing above {fs / 2:.6g} Hz "
                              f"(Nyquist), below the band's {hi:g} Hz; sample faster or ask for a lower band",
                              field="band")


def measure_frequency_response(recordings: list[Recording], band: tuple[float, float] | None = None,
                               resolution: float | None = None, averages: int | None = None) -> FrequencyResponse:
    """The dynamic stiffness F/X of a device from one or more recordings of x(t) and F(t).

    Periodic excitation (one sinusoid, a stepped sine, a multisine over whole periods) is read at its
    lines, in up to 16 blocks for the coherence and the band; broadband excitation by Welch averaging
    (H1, H2, coherence). Several recordings: their lines are pooled, their Welch spectra averaged.

    Parameters
    ----------
    recordings : list of Recording
        Rig recordings (SI units), evenly sampled.
    band : (float, float), optional
        Band to keep [Hz]; default: the excited band found from the input's spectrum (bins within
        ``DEFAULTS['identify.excited_db']`` of its peak, with coherence at least
        ``DEFAULTS['identify.min_coherence']``).
    resolution : float, optional
        Welch frequency resolution [Hz]; default: about ``averages`` segments.
    averages : int, optional
        Welch segments aimed at when no resolution is given (fewer: a finer resolution, for a sharp
        resonance); default ``DEFAULTS['identify.averages']``, at least ``DEFAULTS['identify.min_averages']``.

    Returns
    -------
    FrequencyResponse

    Raises
    ------
    InerterLabError
        Constant or clipped signals, uneven sampling, a band above Nyquist, too short to average,
        no excitation in the band, periodic and broadband recordings mixed.
    """
    if not recordings:
        raise InerterLabError("no recording given; give one or more files", field="file")
    if averages is not None and not (isinstance(averages, int) and averages >= DEFAULTS["identify.min_averages"]):
        raise InerterLabError(f"the Welch averages must be a whole number of at least "
                              f"{DEFAULTS['identify.min_averages']}, got {averages!r}", field="averages")
    parts, welch_parts, warnings = [], [], []
    for rec in recordings:
        check_signals(rec)
        fs = _uniform_rate(rec, required=False)
        _check_band(rec.sample_rate, band, rec.name)
        lines = _lines(rec, uniform=fs is not None)
        if lines is not None:
            parts.append(lines)
        else:
            welch_parts.append(_welch(rec, _uniform_rate(rec), resolution, averages))
    if parts and welch_parts:
        raise InerterLabError("some recordings are periodic (sinusoids, multisines) and some broadband; "
                              "identify them separately", field="file")
    if parts:
        methods = {p[0] for p in parts}
        f = np.concatenate([p[1] for p in parts])
        blocks = min(p[4] for p in parts)
        _, h2, coh = (np.concatenate(arrs) for arrs in
                      zip(*(_averaged(p[2][:blocks], p[3][:blocks]) for p in parts)))
        h1 = np.concatenate([p[5] for p in parts])
        order = np.argsort(f)
        f, h1, h2, coh = f[order], h1[order], h2[order], coh[order]
        xb, fb = (np.concatenate([p[i][:blocks] for p in parts], axis=1)[:, order] for i in (2, 3))
        block_spectra = (np.conj(xb) * fb, np.abs(xb) ** 2)
        if blocks < 2:
            coh = np.ones_like(f)
            warnings.append("one block per line: no coherence or confidence band (record at least 4 periods)")
        excited = np.ones(f.size, dtype=bool)
        method = methods.pop() if len(methods) == 1 else "lines"
        if band is not None:
            excited &= (f >= band[0]) & (f <= band[1])
    else:
        grids = {p[0].size for p in welch_parts}
        if len(grids) > 1 or len({float(p[0][1]) for p in welch_parts}) > 1:
            raise InerterLabError("the broadband recordings have different sample rates; resample them to one "
                                  "rate or identify them separately", field="file")
        f = welch_parts[0][0]
        weights = [p[4] for p in welch_parts]
        gxx, gff, gxf = (sum(w * p[i] for w, p in zip(weights, welch_parts)) / sum(weights) for i in (1, 2, 3))
        blocks = sum(weights)
        keep = f > 0
        f, gxx, gff, gxf = f[keep], gxx[keep], gff[keep], gxf[keep]
        block_spectra = tuple(np.concatenate([p[5][i][:, keep] for p in welch_parts]) for i in (0, 1))
        h1 = gxf / gxx
        h2 = gff / np.conj(gxf)
        coh = np.clip(np.abs(gxf) ** 2 / (gxx * gff), 0.0, 1.0)
        excited = (gxx >= gxx.max() * 10 ** (-DEFAULTS["identify.excited_db"] / 10)) & \
            (coh >= DEFAULTS["identify.min_coherence"])
        method = "welch"
        if band is not None:
            excited &= (f >= band[0]) & (f <= band[1])
        if excited.any():  # the band is one interval: the holes inside it stay in (weighted by coherence)
            lo, hi = np.flatnonzero(excited)[[0, -1]]
            excited = np.zeros_like(excited)
            excited[lo:hi + 1] = True
    if not excited.any():
        where = f"in [{band[0]:g}, {band[1]:g}] Hz" if band is not None else "anywhere"
        raise InerterLabError(f"no excitation {where}: the displacement has no line or no coherent power there; "
                              "excite the band or ask for the band the test covers", field="band")
    if np.median(coh[excited]) < 0.3:
        warnings.append(f"the coherence is low (median {np.median(coh[excited]):.2f} in the band): "
                        "noise or nonlinearity dominates; the fit is doubtful")
    return FrequencyResponse(f=f, h1=h1, h2=h2, coherence=coh, radius=confidence_radius(h1, coh, blocks),
                             excited=excited, n_averages=int(blocks), method=method, warnings=tuple(warnings),
                             blocks=block_spectra)
