"""Least squares on the force model ``F = b xdd + c xd + f_c sgn(xd) + F0 (+ k x)`` (core.fitting.model)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import special

from core.defaults import DEFAULTS
from core.errors import InerterLabError
from core.fitting._linalg import lstsq
from core.fitting.kinematics import Kinematics, kinematics
from core.fitting.model import regressors
from core.fitting.paper import paper_from_sines
from core.fitting.results import FitResult, FrequencyPoint, PaperFit, SineFit
from core.fitting.sine import Basis, fit_sine_basis
from core.recording import Recording


#: The model's parameters (core.fitting.model.PARAMS) by the names of FitResult.
_NAMES = {"b": "inertance", "c": "damping", "f_c": "friction", "k": "stiffness"}


def _frequency_point(index: int, recording: Recording, sl: slice, sine: SineFit, basis: Basis,
                     kin: Kinematics, coef: np.ndarray | None = None) -> FrequencyPoint:
    t, force = recording.t[sl], recording.force[sl]
    if coef is None:
        coef, *_ = lstsq(regressors(None, kin.v[sl], kin.a[sl], ("b", "c", "f_c")) + [basis.ones], force)
    paper = paper_from_sines(force, sine, basis)
    return FrequencyPoint(
        recording=index,
        t_start=float(t[0]),
        t_end=float(t[-1]),
        frequency=sine.omega / (2 * math.pi),
        inertance=float(coef[0]),
        damping=float(coef[1]),
        friction=float(coef[2]),
        dynamic_mass=paper.inertance,
        phase_force_vs_acceleration=paper.phase_force_vs_acceleration,
        n_samples=int(t.size),
        paper=paper,
    )


def _distinct(values: Sequence[float], rel: float) -> list[float]:
    out: list[float] = []
    for v in sorted(values):
        if not out or v > out[-1] * (1 + rel):
            out.append(v)
    return out


def _stiffness_identifiable(recordings: Sequence[Recording], kins: list[Kinematics], freqs: list[float],
                            warnings: list[str]) -> bool:
    """Two or more frequencies, or a non-sinusoidal x(t) whose xdd is not proportional to x."""
    multi = len(recordings) > 1
    separable = len(freqs) >= 2
    if any(kin.method.startswith("savgol") for kin in kins):
        for rec, kin in zip(recordings, kins):
            if kin.method.startswith("savgol"):
                warnings.append(
                    f"{rec.name + ': ' if multi else ''}the displacement is not one sinusoid; "
                    f"xd and xdd come from a Savitzky-Golay differentiator ({kin.window} samples)"
                )
                if kin.method == "savgol-nonuniform":
                    warnings.append("the sampling is not uniform; the differentiator assumes it is")
        xa = np.concatenate([kin.x[kin.used] - kin.x[kin.used].mean() for kin in kins])
        aa = np.concatenate([kin.a[kin.used] for kin in kins])
        rho = np.corrcoef(xa, aa)[0, 1] if np.std(aa) > 0 else 1.0
        separable = separable or (rho * rho < DEFAULTS["fitting.collinear_r2"])
    if not separable:
        f_txt = f"{freqs[0]:.4g} Hz" if freqs else "one frequency"
        warnings.append(
            f"one frequency ({f_txt}): stiffness k and inertance b cannot be told apart (k x = -k/w^2 xdd); "
            "k is not reported and b is the apparent inertance b - k/w^2; record two or more frequencies"
        )
    return separable


def fit_least_squares(recordings: Recording | Sequence[Recording]) -> FitResult:
    """Identify b, c, f_c (and k when possible) from one or several recordings of one device.

    Least squares on the force model of :mod:`core.fitting.model`,
    ``F = b xdd + c xd + f_c sgn(xd) + F0 (+ k x)`` (one F0 per recording), with ``x, xd, xdd``
    from the fitted displacement (:func:`core.fitting.kinematics.kinematics`). k is fitted only when
    two or more frequencies are present (several steps or recordings, or a non-sinusoidal x(t) whose
    acceleration is not proportional to x); at one frequency k is None and b is ``b - k/w^2``. For a
    single one-frequency recording the paper's method (Eq. 7-12) is applied as well.

    Parameters
    ----------
    recordings : Recording or sequence of Recording
        One recording, or several of the same device (SI units).

    Returns
    -------
    FitResult
        b [kg], c [N*s/m], f_c [N], k [N/m] or None, intervals, R2, residual RMS, per-frequency
        points and the paper's method; ``result.params()`` are the keyword arguments of
        :func:`core.fitting.model.device_force`.

    Raises
    ------
    InerterLabError
        No recording, or samples the fit cannot solve (``field="file"``).
    """
    if isinstance(recordings, Recording):
        recordings = [recordings]
    if not recordings:
        raise InerterLabError("no recording given; upload at least one file", field="file")
    # read_recording refuses values this far out; arrays made by hand reach here unchecked.
    with np.errstate(over="ignore", invalid="ignore"):
        try:
            result = _fit(recordings)
        except np.linalg.LinAlgError as exc:
            result, problem = None, str(exc)
        else:
            problem = "" if all(map(math.isfinite, (result.inertance, result.damping, result.friction))) \
                else "non-finite coefficients"
    if problem:
        raise InerterLabError(f"the fit failed ({problem}): the samples are too large or too small to fit; "
                              "check the units of the columns", field="file")
    return result


def _fit(recordings: Sequence[Recording]) -> FitResult:
    warnings: list[str] = []
    multi = len(recordings) > 1
    for rec in recordings:
        warnings.extend(f"{rec.name}: {w}" if multi else w for w in rec.warnings)
    kins = [kinematics(rec) for rec in recordings]
    freqs = _distinct([sine.omega / (2 * math.pi) for kin in kins for _, sine, _ in kin.segments],
                      DEFAULTS["fitting.step_rel_tol"])
    params = ("b", "c", "f_c", "k") if _stiffness_identifiable(recordings, kins, freqs, warnings) else ("b", "c", "f_c")
    used = [kin.used for kin in kins]

    def stack(parts: list[np.ndarray]) -> np.ndarray:
        if len(parts) == 1 and used[0].all():
            return parts[0]  # one whole recording: no copy of a million samples
        return np.concatenate([part[u] for part, u in zip(parts, used)])

    force = stack([rec.force for rec in recordings])
    x = stack([kin.x for kin in kins]) if "k" in params else None
    columns = regressors(x, stack([kin.v for kin in kins]), stack([kin.a for kin in kins]), params)
    offsets = np.cumsum([0] + [int(np.count_nonzero(u)) for u in used])
    for i in range(len(recordings)):
        col = np.zeros(force.size)
        col[offsets[i]:offsets[i + 1]] = 1.0
        columns.append(col)
    coef, se, r2, rms = lstsq(columns, force)
    single = len(recordings) == 1 and kins[0].method == "sine"
    points = [
        # One sinusoid in one recording: the per-frequency regression is the joint one, not redone.
        _frequency_point(i, rec, sl, sine, basis, kin, coef[:3] if single else None)
        for i, (rec, kin) in enumerate(zip(recordings, kins))
        for sl, sine, basis in kin.segments
    ]
    names = [_NAMES[p] for p in params]
    tq = float(special.stdtrit(max(force.size - len(columns), 1), 0.975))  # Student's t, 95 % two-sided
    values = dict(zip(names, (float(c) for c in coef)))
    stderr = {name: float(s) for name, s in zip(names, se)}
    stderr.setdefault("stiffness", None)
    ci95 = {name: (values[name] - tq * stderr[name], values[name] + tq * stderr[name]) for name in names}
    ci95.setdefault("stiffness", None)
    paper, phase, frequency = _paper_part(recordings, kins, points, values, warnings)
    if values["inertance"] < 0:
        warnings.append("the fitted inertance is negative: check the sign of the force or displacement")
    return FitResult(
        inertance=values["inertance"],
        damping=values["damping"],
        friction=values["friction"],
        stiffness=values.get("stiffness"),
        force_offset=tuple(float(c) for c in coef[len(names):]),
        stderr=stderr,
        ci95=ci95,
        r2=r2,
        residual_rms=rms,
        phase_force_vs_acceleration=phase,
        frequencies=tuple(points),
        paper=paper,
        derivatives=tuple(kin.method for kin in kins),
        savgol_window=tuple(kin.window for kin in kins),
        frequency=frequency,
        n_samples=int(force.size),
        warnings=tuple(warnings),
    )


def _paper_part(recordings: Sequence[Recording], kins: list[Kinematics], points: list[FrequencyPoint],
                values: dict[str, float], warnings: list[str]):
    """The paper's method where it applies (one sinusoid), the phase and the frequency (or frequencies)."""
    if len(recordings) == 1 and kins[0].method == "sine":
        paper = points[0].paper
        _compare_with_paper(paper, values, warnings)
        return paper, paper.phase_force_vs_acceleration, points[0].frequency
    if len(recordings) == 1 and kins[0].method.startswith("savgol"):
        sine, basis = fit_sine_basis(recordings[0].t, recordings[0].x)
        paper = paper_from_sines(recordings[0].force, sine, basis)
        warnings.append(
            f"the paper's method (Eq. 7-12) assumes one sinusoid; the fit of Eq. (7) has "
            f"R2 = {sine.r2:.3f}, so its m_i is only indicative"
        )
        return paper, None, paper.frequency
    warnings.append(
        "several frequencies: the paper's method needs one sinusoid, so it is applied per frequency "
        "(dynamic mass in the per-frequency results), not to the whole data"
    )
    return None, None, tuple(p.frequency for p in points)


def _compare_with_paper(paper: PaperFit, values: dict[str, float], warnings: list[str]) -> None:
    """Say plainly when the amplitude ratio counted damping as inertance."""
    if paper.inertance > 0 and abs(values["inertance"] - paper.inertance) > 0.05 * paper.inertance:
        warnings.append(
            f"the paper's amplitude ratio gives m_i = {paper.inertance:.4g} kg but the in-phase part is "
            f"b = {values['inertance']:.4g} kg: F lags xdd by {-math.degrees(paper.phase_force_vs_acceleration):.1f} deg, "
            f"and the damping c = {values['damping']:.4g} N*s/m is counted as inertance by the ratio"
        )
