"""The ride measures of a half or full car on a random road, exact with the wheelbase delay.

Heave, pitch (and roll) acceleration, the seat's acceleration raw and ISO 2631-1 Wk-weighted, each
wheel's dynamic tyre load (also over its static load) and suspension travel: RMS values under
Smith & Wang's road (white road velocity of two-sided PSD (2 pi)^2 V kappa, ``core.road.spectrum``), from
:func:`core.car.variance.delayed_variances` on the car's state space (``core.car.linear``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from core.car.linear import FULL_WHEELS, HALF_WHEELS, StateSpace, car_system, weighted
from core.car.model import Car
from core.car.variance import delayed_variances, highpassed_variances
from core.ride import GRAVITY
from core.road.coherence import COHERENCE_MODELS, lorentzians
from core.road.spectrum import Road

#: The body measures a car reports, and their units.
BODY_MEASURES = ("heave_acc", "pitch_acc", "roll_acc", "seat_acc", "seat_acc_w")
WHEEL_MEASURES = ("tyre_load", "travel")
MEASURE_UNITS = {"heave_acc": "m/s²", "pitch_acc": "rad/s²", "roll_acc": "rad/s²", "seat_acc": "m/s²",
                 "seat_acc_w": "m/s²", "tyre_load": "N", "tyre_load_rel": "-", "travel": "m"}
MEASURE_LABELS = {"heave_acc": "RMS heave acceleration at the centre of mass",
                  "pitch_acc": "RMS pitch acceleration", "roll_acc": "RMS roll acceleration",
                  "seat_acc": "RMS seat acceleration", "seat_acc_w": "RMS Wk-weighted seat acceleration",
                  "tyre_load": "RMS dynamic tyre load", "tyre_load_rel": "RMS dynamic tyre load / static load",
                  "travel": "RMS suspension travel"}


def wheels_of(car: Car) -> tuple[str, ...]:
    """The wheel names of ``car``: ``front``, ``rear`` or ``front_left`` ... ``rear_right``."""
    return FULL_WHEELS if car.full else HALF_WHEELS


def track_inputs(car: Car) -> tuple[np.ndarray, np.ndarray]:
    """How the road tracks drive the wheels: the front (now) and rear (tau later) input matrices.

    A half car has one track. A full car's left wheels follow the left track and its right wheels
    the right; ``identical`` tracks are one process (one column), ``independent`` ones two. (A
    coherence model is :func:`coherent_variances`' columns, not these.)
    """
    if not car.full:
        return _HALF_TRACK
    return _IDENTICAL_TRACKS if car.tracks == "identical" else _TWO_TRACKS


def _constant(*rows) -> np.ndarray:
    out = np.array(rows, dtype=float)
    out.flags.writeable = False
    return out


_HALF_TRACK = _constant([1.0], [0.0]), _constant([0.0], [1.0])
_IDENTICAL_TRACKS = _constant([1.0], [1.0], [0.0], [0.0]), _constant([0.0], [0.0], [1.0], [1.0])
_TWO_TRACKS = _constant([1, 0], [0, 1], [0, 0], [0, 0]), _constant([0, 0], [0, 0], [1, 0], [0, 1])


@dataclass(frozen=True)
class CarMeasures:
    """RMS ride measures of one car on one road.

    Attributes
    ----------
    kind : {"half", "full"}
    heave_acc : float
        At the centre of mass [m/s^2].
    pitch_acc : float
        [rad/s^2].
    roll_acc : float or None
        [rad/s^2] (full car; None for a half car).
    seat_acc, seat_acc_w : float
        At the seat point, raw and ISO 2631-1 Wk-weighted [m/s^2].
    tyre_load : dict
        Dynamic tyre load of each wheel [N].
    tyre_load_rel : dict
        The same over each wheel's static load [-].
    travel : dict
        Suspension travel of each wheel [m].
    static_load : dict
        Each wheel's static load from the geometry [N].
    road : Road
    tracks : str or None
        The full car's track model.
    coherence : dict or None
        A coherence model's parameters (``{"separation": B}`` [m]); None otherwise.
    """

    kind: str
    heave_acc: float
    pitch_acc: float
    roll_acc: float | None
    seat_acc: float
    seat_acc_w: float
    tyre_load: Mapping[str, float]
    tyre_load_rel: Mapping[str, float]
    travel: Mapping[str, float]
    static_load: Mapping[str, float]
    road: Road
    tracks: str | None = None
    coherence: Mapping[str, float] | None = None

    @property
    def unbounded(self) -> tuple[str, ...]:
        """The measures (``tyre_load.front`` for one wheel's) that are infinite."""
        out = [m for m in BODY_MEASURES if getattr(self, m) is not None and math.isinf(getattr(self, m))]
        for m in WHEEL_MEASURES:
            out += [f"{m}.{w}" for w, v in getattr(self, m).items() if math.isinf(v)]
        return tuple(out)

    @property
    def uncomputable(self) -> tuple[str, ...]:
        """The measures that are NaN: the closed form could not give them to trust (a nearly undamped
        mode, values too extreme for the solves; ``core.car.variance.delayed_variances``)."""
        out = [m for m in BODY_MEASURES if getattr(self, m) is not None and math.isnan(getattr(self, m))]
        for m in WHEEL_MEASURES:
            out += [f"{m}.{w}" for w, v in getattr(self, m).items() if math.isnan(v)]
        return tuple(out)

    def value(self, name: str) -> float:
        """One measure by name: ``seat_acc_w``, or a wheel's as ``tyre_load.front``; the worst wheel for ``tyre_load``
        (NaN if any wheel's is)."""
        head, _, wheel = name.partition(".")
        got = getattr(self, head)
        if isinstance(got, Mapping):
            if wheel:
                return got[wheel]
            values = list(got.values())
            return math.nan if any(math.isnan(v) for v in values) else max(values)  # max() of a NaN is order's
        return got

    def to_dict(self) -> dict:
        """The CLI contract of issue 19 (``roll_acc`` and ``tracks`` only for a full car), plus
        ``tyre_load_rel``, ``static_load``, ``road`` and ``unbounded`` (and ``coherence`` on a
        coherence model's tracks); infinite values stay ``inf``."""
        out: dict = {"car": self.kind, "heave_acc": self.heave_acc, "pitch_acc": self.pitch_acc}
        if self.roll_acc is not None:
            out["roll_acc"] = self.roll_acc
        out.update(seat_acc=self.seat_acc, seat_acc_w=self.seat_acc_w, tyre_load=dict(self.tyre_load),
                   travel=dict(self.travel), kappa=self.road.kappa, speed=self.road.speed, road=self.road.road_class,
                   tyre_load_rel=dict(self.tyre_load_rel), static_load=dict(self.static_load),
                   unbounded=list(self.unbounded))
        if self.tracks is not None:
            out["tracks"] = self.tracks
        if self.coherence is not None:
            out["coherence"] = dict(self.coherence)
        return out


def coherent_variances(system: StateSpace, car: Car, road: Road,
                       static_zero: tuple[str, ...] = ()) -> np.ndarray:
    """Var of every output of a full car whose tracks follow its coherence model, exact but for the
    model's rational approximant (``core.road.coherence.FIT_MAX_ERROR`` in gamma).

    The tracks are a common and a difference road, left = c + d and right = c - d, independent, with
    spectra S (1 + gamma) / 2 and S (1 - gamma) / 2 (then S_left = S and S_lr = gamma S). With
    gamma_hat = sum_k r_k L_k, L_k = 1 / (1 + (w / w_k)^2) and sum r_k = 1, 1 + gamma_hat = 1 + sum r_k L_k
    and 1 - gamma_hat = sum r_k (1 - L_k): the variance is

        1/2 [V_sym + sum_k r_k V_sym(low-pass k) + sum_k r_k V_anti(high-pass k)],

    V_sym driven by c on both sides, V_anti by d with opposite signs, each term through a first-order
    filter. As |L_k|^2 + |1 - L_k|^2 = 1 this is V_sym - 1/2 sum_k r_k [V_sym(high k) - V_anti(high k)]:
    the unfiltered road and high-passed ones only (:func:`core.car.variance.highpassed_variances`,
    the columns sym and anti with the weights -r_k / 2 and r_k / 2). The difference road is
    high-passed: it has a finite variance, so no measure is unbounded as it is on independent tracks
    of different widths.

    Parameters
    ----------
    system : StateSpace
        The full car's, over its four road inputs (front left, front right, rear left, rear right).
    car : Car
        Its ``tracks`` a coherence model.
    road : Road
    static_zero : tuple of str
        As for :func:`core.car.variance.delayed_variances`.

    Returns
    -------
    ndarray
        The variance of each output [output unit^2]; NaN where the unfiltered road's terms are not a
        covariance's or the total is negative beyond its terms' rounding (values too extreme for the solves).
    """
    fit = lorentzians(car.tracks, car.coherence_params)
    sym = (np.array([1.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 1.0]))
    anti = (np.array([1.0, -1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, -1.0]))
    weights = np.stack([-fit.weights / 2, fit.weights / 2], axis=1)  # (corners, [sym, anti])
    return highpassed_variances(system, sym, [sym, anti], 2.0 * np.pi * road.speed * fit.corners, weights,
                                car.delay(road.speed), road.velocity_psd, static_zero)


def car_measures(car: Car, road: Road | None = None, system: StateSpace | None = None) -> CarMeasures:
    """Every ride measure of ``car`` on ``road``, exact (no frequency sum, no Padé of the delay).

    Parameters
    ----------
    car : Car
    road : Road, optional
        Default Smith & Wang's kappa = 5e-7 m^3/cycle at 25 m/s.
    system : StateSpace, optional
        ``car_system(car)`` when the caller has it (without Wk: it is added here).

    Returns
    -------
    CarMeasures
        ``inf`` for an undamped car, and for the tyre loads and travels of a full car whose
        track widths differ on independent tracks (its warp then follows a Brownian road difference).
        NaN for a measure the closed form cannot give to trust (``delayed_variances(checked=True)``:
        a nearly undamped mode, or values too extreme for the solves), as :func:`car_measure` has it.
        A coherence model's tracks go through :func:`coherent_variances`.
    """
    road = road or Road()
    system = weighted(system or car_system(car), "seat_acc", "seat_acc_w")
    if car.full and car.tracks in COHERENCE_MODELS:
        var = coherent_variances(system, car, road, ("seat_acc_w",))
    else:
        front, rear = track_inputs(car)
        var = delayed_variances(system, front, rear, car.delay(road.speed), road.velocity_psd, ("seat_acc_w",),
                                checked=True)
    rms = dict(zip(system.outputs, np.sqrt(var).tolist()))
    wheels = wheels_of(car)
    loads = car.static_loads(GRAVITY)
    static = {w: loads["front" if w.startswith("front") else "rear"] for w in wheels}
    tyre = {w: rms[f"tyre_load_{w}"] for w in wheels}
    return CarMeasures(
        car.kind, rms["heave_acc"], rms["pitch_acc"], rms["roll_acc"] if car.full else None, rms["seat_acc"],
        rms["seat_acc_w"], tyre, {w: tyre[w] / static[w] for w in wheels}, {w: rms[f"travel_{w}"] for w in wheels},
        static, road, car.tracks if car.full else None, car.coherence_params or None)


def car_measure(car: Car, name: str, road: Road | None = None) -> float:
    """One measure of :func:`car_measures` by name (``CarMeasures.value``), exact, computing only its outputs.

    The same closed form (:func:`core.car.variance.delayed_variances`) on the rows ``name`` needs, and
    with the Wk states only for ``seat_acc_w``: a search that evaluates one measure thousands of
    times (``core.car.catalogue``) skips the eight states of the weighting filter the others do not use.

    Parameters
    ----------
    car : Car
    name : str
        ``heave_acc``, ``pitch_acc``, ``roll_acc``, ``seat_acc``, ``seat_acc_w``; ``tyre_load`` or
        ``travel`` (the worst wheel) or one wheel's, ``tyre_load.front``.
    road : Road, optional
        Default Smith & Wang's.

    Returns
    -------
    float
        [m/s^2], [rad/s^2], [N] or [m]; ``inf`` where :func:`car_measures` has ``inf``; NaN where the
        closed form's terms are not a covariance's (``delayed_variances(checked=True)``: a nearly
        undamped mode, values too extreme for the solves), as :func:`car_measures` has it.
    """
    road = road or Road()
    if car.full and car.tracks in COHERENCE_MODELS:  # coherent tracks have their own solve
        return car_measures(car, road).value(name)
    head, _, wheel = name.partition(".")
    system = car_system(car)
    if head in WHEEL_MEASURES:
        rows = [f"{head}_{w}" for w in ((wheel,) if wheel else wheels_of(car))]
        system, static_zero = system.select(rows), ()
    elif head == "seat_acc_w":
        system, static_zero = weighted(system.select(["seat_acc"]), "seat_acc", "seat_acc_w"), ("seat_acc_w",)
    else:
        system, static_zero = system.select([head]), ()
    front, rear = track_inputs(car)
    var = delayed_variances(system, front, rear, car.delay(road.speed), road.velocity_psd, static_zero, checked=True)
    return float(np.sqrt(np.max(var if head in WHEEL_MEASURES else var[-1:])))
