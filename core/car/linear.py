"""The half and full car as linear state spaces driven by the road displacement under each wheel.

Coordinates (docs/car.md): x forward, y left, z up from the static equilibrium. The body has heave z
at its centre of mass, pitch theta positive nose-up and (full car) roll phi positive left side up,
so a body point (x, y) moves z + x theta + y phi. Each wheel moves x_w; the road under it w.

Every suspension element acts on a deflection that is a linear form e^T q of the degrees of freedom
q: a corner's travel s = (z + x theta + y phi) - x_w (body minus wheel), an anti-roll bar's s_L - s_R,
a tyre's x_w - w. A strut (any catalogue strut, ``core.catalogue``) of dynamic stiffness Z(s) = n/d
(force over deflection, ``strut_stiffness``) has the impedance Q = Z / s = b_inf s + c_inf + Q_sp(s),
Q_sp strictly proper (a positive-real Q has relative degree -1, 0 or 1): b_inf adds b_inf e e^T to
the mass matrix (the inerter's coupling), c_inf e e^T to the damping, and Q_sp a small state space
xi' = A_q xi + B_q e^T q', force C_q xi. With x = (q, q', xi):

    M q'' = -K q - C q' - sum_struts e C_q xi + sum_tyres e_t k_t w.

The state is absolute, so A is Hurwitz for a damped car (the tyres ground it) and every output is
y = C x + D w with D != 0 for accelerations: a tyre's force reaches its wheel, and through an
inerter the body, at once. ``core.car.variance`` turns this into exact RMS values under road velocity.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dgesv

from core.car.model import Car, StrutSpec
from core.catalogue.measures import strut_stiffness
from core.rational.h2 import WK_CONSTANTS

#: The wheels of each car, in input order.
HALF_WHEELS = ("front", "rear")
FULL_WHEELS = ("front_left", "front_right", "rear_left", "rear_right")


@dataclass(frozen=True)
class StateSpace:
    """x' = A x + B w, y = C x + D w: outputs over the road displacements ``w`` under the wheels.

    Attributes
    ----------
    a, b, c, d : ndarray
        [1/s], [state/m/s], [output/state], [output/m].
    inputs : tuple of str
        The wheel under which each column of B and D is the road.
    outputs : tuple of str
        The rows of C and D.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def select(self, names) -> StateSpace:
        """Only the outputs ``names``."""
        rows = [self.outputs.index(n) for n in names]
        return StateSpace(self.a, self.b, self.c[rows], self.d[rows], self.inputs, tuple(names))

    def frequency_response(self, omega: np.ndarray) -> np.ndarray:
        """H(j omega) = C (j omega I - A)^-1 B + D, shape (frequencies, outputs, inputs) [output/m]."""
        n = self.a.shape[0]
        out = np.empty((len(omega), len(self.outputs), len(self.inputs)), dtype=complex)
        for k, w in enumerate(np.asarray(omega, dtype=float)):
            out[k] = self.c @ np.linalg.solve(1j * w * np.eye(n) - self.a, self.b) + self.d
        return out

    def to_dict(self) -> dict:
        """JSON-ready, lossless."""
        return {"a": self.a.tolist(), "b": self.b.tolist(), "c": self.c.tolist(), "d": self.d.tolist(),
                "inputs": list(self.inputs), "outputs": list(self.outputs)}


def impedance(n: list[float], d: list[float]) -> tuple[float, float, np.ndarray, np.ndarray, np.ndarray]:
    """Q = Z / s = b_inf s + c_inf + C_q (sI - A_q)^-1 B_q of a dynamic stiffness Z = n / d with Z(0) = 0.

    Parameters
    ----------
    n, d : list of float
        Z's numerator and denominator, ascending powers of s [N/m]; n(0) = 0 (no static stiffness).

    Returns
    -------
    b_inf : float
        The inertance that acts at high frequency [kg].
    c_inf : float
        The damping that acts at high frequency [N s/m].
    a_q, b_q, c_q : ndarray
        A realisation of the strictly proper rest [1/s, -, N s/m] (0 states for e.g. ``p(b,c)``).
    """
    # Python floats: a strut's polynomials have a handful of coefficients, and a search builds a car
    # thousands of times (the same IEEE operations as numpy's, so the same values)
    lead = float(d[-1])
    num = [float(x) / lead for x in reversed(n[1:])]  # n / s, descending
    den = [float(x) / lead for x in reversed(d)]
    b_inf = c_inf = 0.0
    rest = num
    if len(rest) == len(den) + 1:  # degree one above: an inerter at high frequency
        b_inf = rest[0]
        rest = [r - b_inf * q for r, q in zip(rest, [*den, 0.0])][1:]
    if len(rest) == len(den):  # equal degrees: a damper at high frequency
        c_inf = rest[0]
        rest = [r - c_inf * q for r, q in zip(rest, den)][1:]
    noise = 1e-12 * max(1.0, max(abs(x) for x in num))  # what the subtractions above leave of a zero
    big = [i for i, r in enumerate(rest) if abs(r) > noise]
    if len(den) == 1 or not big:
        return b_inf, c_inf, _NO_STATES[0], _NO_STATES[1], _NO_STATES[2]
    # The rest's highest powers that are such noise go (a five-element strut's rest has them).
    a_q, b_q, c_q = controllable_form(np.array(rest[big[0]:]), np.array(den))
    return b_inf, c_inf, a_q, b_q, c_q


def _read_only(*arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    for array in arrays:
        array.flags.writeable = False
    return arrays


#: An element without states of its own: A_q, B_q, C_q of size 0.
_NO_STATES = _read_only(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)))


def controllable_form(num: np.ndarray, den: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, B, C of the strictly proper num / den in controller canonical form, as ``scipy.signal.tf2ss``
    gives them (the same matrices, without its checks and conversions: a car is built thousands of
    times in a search).

    Parameters
    ----------
    num, den : ndarray
        Descending powers, ``den`` monic, ``num`` shorter than ``den``, its first coefficient non-zero.

    Returns
    -------
    a, b, c : ndarray
        Shapes (k, k), (k, 1) and (1, k), k = ``len(den) - 1``.
    """
    k = den.size - 1
    a = np.zeros((k, k))
    a[0] = -den[1:]
    a[np.arange(1, k), np.arange(k - 1)] = 1.0
    b = np.zeros((k, 1))
    b[0, 0] = 1.0
    c = np.zeros((1, k))
    c[0, k - num.size:] = num
    return a, b, c


def strut_impedance(spec: StrutSpec) -> tuple[float, float, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`impedance` of a catalogue strut with its values (Z from its tree, ``strut_stiffness``)."""
    return impedance(*strut_stiffness(spec.strut.tree, spec.values))


class Mechanics:
    """A linear mechanical system on n degrees of freedom q, built element by element.

    Parameters
    ----------
    masses : sequence of float
        The diagonal of the mass matrix [kg, kg m^2]; inerters add to it (:meth:`element`).
    """

    def __init__(self, masses) -> None:
        self.m = np.diag(np.asarray(masses, dtype=float))
        n = self.m.shape[0]
        self.k = np.zeros((n, n))
        self.damp = np.zeros((n, n))
        self.internal: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        self.tyres: list[tuple[np.ndarray, float]] = []

    def copy(self) -> Mechanics:
        """An independent copy (its matrices copied, its lists new)."""
        out = Mechanics.__new__(Mechanics)
        out.m, out.k, out.damp = self.m.copy(), self.k.copy(), self.damp.copy()
        out.internal, out.tyres = list(self.internal), list(self.tyres)
        return out

    def spring(self, e: np.ndarray, k: float) -> None:
        """A spring of stiffness ``k`` [N/m] on the deflection e^T q."""
        self.k += k * np.outer(e, e)

    def strut(self, e: np.ndarray, spec: StrutSpec) -> None:
        """A catalogue strut on the deflection e^T q."""
        self.element(e, strut_impedance(spec))

    def element(self, e: np.ndarray, realised: tuple) -> None:
        """An element of impedance ``realised`` (:func:`impedance`) on the deflection e^T q."""
        b_inf, c_inf, a_q, b_q, c_q = realised
        ee = e[:, None] * e[None, :]
        if b_inf:  # (adding 0 e e^T changes nothing)
            self.m += b_inf * ee
        if c_inf:
            self.damp += c_inf * ee
        if a_q.size:
            self.internal.append((e, a_q, b_q, c_q))

    def tyre(self, dof: int, k: float) -> None:
        """A tyre of stiffness ``k`` [N/m] between degree of freedom ``dof`` and the next road input."""
        e = np.zeros(self.m.shape[0])
        e[dof] = 1.0
        self.k += k * np.outer(e, e)
        self.tyres.append((e, k))

    def state_space(self, outputs: dict[str, tuple[str, np.ndarray]], inputs: tuple[str, ...],
                    forces: tuple[np.ndarray, ...] = (), plan: tuple | None = None) -> StateSpace:
        """Outputs by name: ``("acc", e)`` the acceleration e^T q'', ``("pos", e)`` the displacement
        e^T q, ``("tyre", index)`` the dynamic load k_t (w - x_w) of tyre ``index`` (+ presses harder).

        Inputs: the roads under the tyres, then one force [N] a generalised-force vector of ``forces``.
        ``plan``: ``output_plan(outputs)`` when the caller keeps it (a car's frame does)."""
        names, acc_rows, acc_e, pos_rows, pos_e, tyre_rows, tyre_index = plan or output_plan(outputs)
        n = self.m.shape[0]
        sizes = [a_q.shape[0] for _, a_q, _, _ in self.internal]
        ns = 2 * n + sum(sizes)
        count = len(self.tyres)
        width = count + len(forces)
        force = np.zeros((n, ns + width))  # the generalised force over [x | w]
        force[:, :n] = -self.k
        force[:, n:2 * n] = -self.damp
        tyre_force = np.array([k * e for e, k in self.tyres]).T if count else np.zeros((n, 0))  # column j: k_j e_j
        force[:, ns:ns + count] = tyre_force
        for j, e in enumerate(forces):
            force[:, ns + count + j] = e
        a = np.zeros((ns, ns))
        a.ravel()[n:n * (ns + 1):ns + 1] = 1.0  # q' = q': the identity at [:n, n:2 n]
        at = 2 * n
        for (e, a_q, b_q, c_q), size in zip(self.internal, sizes):
            block = slice(at, at + size)
            a[block, block] = a_q
            a[block, n:2 * n] = np.outer(b_q[:, 0], e)
            force[:, block] = -np.outer(e, c_q[0])
            at += size
        acc = solve(self.m, force)  # M^-1 [force_x | force_w]: the accelerations
        a[n:2 * n] = acc[:, :ns]
        b = np.zeros((ns, width))
        b[n:2 * n] = acc[:, ns:]
        c = np.zeros((len(names), ns))
        d = np.zeros((len(names), width))
        if acc_e is not None:  # every acceleration row in one product
            rows = acc_e @ acc
            c[acc_rows], d[acc_rows] = rows[:, :ns], rows[:, ns:]
        if pos_e is not None:
            c[pos_rows, :n] = pos_e
        if tyre_index:
            c[tyre_rows, :n] = -tyre_force[:, tyre_index].T
            d[tyre_rows, tyre_index] = [self.tyres[j][1] for j in tyre_index]
        return StateSpace(a, b, c, d, inputs, names)


def output_plan(outputs: dict[str, tuple[str, np.ndarray]]) -> tuple:
    """:meth:`Mechanics.state_space`'s reading of ``outputs``: the names; the acceleration rows and
    their e (stacked), the displacement rows and theirs (a slice where they follow one another: it
    assigns faster than a list); the tyre-load rows and their tyres."""
    what = list(outputs.values())

    def rows(kind):
        found = [i for i, (k, _) in enumerate(what) if k == kind]
        return slice(found[0], found[-1] + 1) if found and found == list(range(found[0], found[-1] + 1)) else found

    acc, pos = [i for i, (k, _) in enumerate(what) if k == "acc"], [i for i, (k, _) in enumerate(what) if k == "pos"]
    acc_e = np.array([what[i][1] for i in acc]) if acc else None
    pos_e = np.array([what[i][1] for i in pos]) if pos else None
    return (tuple(outputs), rows("acc"), acc_e, rows("pos"), pos_e,
            [i for i, (k, _) in enumerate(what) if k == "tyre"], [e for kind, e in what if kind == "tyre"])


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A^-1 B by LAPACK's gesv (LU with partial pivoting), as ``numpy.linalg.solve`` without its
    overhead (10 against 25 us at n = 16 here: a car's measures take a dozen solves).

    Parameters
    ----------
    a : ndarray, shape (n, n)
    b : ndarray, shape (n, k)

    Returns
    -------
    ndarray, shape (n, k)
    """
    _, _, x, info = dgesv(a, b)
    if info != 0:
        raise np.linalg.LinAlgError(f"gesv: {'singular matrix' if info > 0 else f'argument {-info} is wrong'}")
    return x


def car_frame(car: Car, tyres: bool = True, struts: bool = True) -> tuple[Mechanics, dict[str, np.ndarray], int]:
    """The car's masses, springs and struts on q = (z, theta[, phi], one x_w a wheel), in one place.

    Half car: q = (z, theta, x_front, x_rear); full car: q = (z, theta, phi, x_fl, x_fr, x_rl, x_rr).
    Each corner carries k2 and the axle's strut on its travel; a full car's anti-roll bar (and its
    strut, if any) acts on the difference of an axle's left and right travels.

    Parameters
    ----------
    car : Car
    tyres : bool
        Whether the tyres are springs to the road (the linear car), or left out (``core.car.contact``
        drives the wheels with their forces).
    struts : bool
        Whether the struts are in (False: the springs, masses and tyres alone, the part of the car a
        search over strut values does not change; :func:`strut_deflections` lists where the struts go).

    Returns
    -------
    mech : Mechanics
    corners : dict
        ``{wheel: e}``, the travel (body corner minus wheel) of each wheel as e^T q.
    body : int
        Number of body degrees of freedom (2 or 3), the wheels following.
    """
    if car.full:
        geometry = {"front_left": (car.lf, car.track_front / 2), "front_right": (car.lf, -car.track_front / 2),
                    "rear_left": (-car.lr, car.track_rear / 2), "rear_right": (-car.lr, -car.track_rear / 2)}
        inertia = (car.mass, car.pitch_inertia, car.roll_inertia)
    else:
        geometry = {"front": (car.lf, 0.0), "rear": (-car.lr, 0.0)}
        inertia = (car.mass, car.pitch_inertia)
    body = len(inertia)
    axles = {w: (car.front if w.startswith("front") else car.rear) for w in geometry}
    mech = Mechanics((*inertia, *(axles[w].unsprung for w in geometry)))
    corners = {}
    for i, (name, (x, y)) in enumerate(geometry.items()):
        e = np.zeros(body + len(geometry))
        e[:body] = (1.0, x, y)[:body]
        e[body + i] = -1.0
        corners[name] = e
        mech.spring(e, axles[name].k2)
        if struts:
            mech.strut(e, axles[name].strut)
        if tyres:
            mech.tyre(body + i, axles[name].tyre)
    if car.full:
        for side, axle in (("front", car.front), ("rear", car.rear)):
            e = corners[f"{side}_left"] - corners[f"{side}_right"]
            mech.spring(e, axle.anti_roll)
            if struts and axle.anti_roll_strut is not None:
                mech.strut(e, axle.anti_roll_strut)
    return mech, corners, body


def strut_deflections(car: Car, corners: dict[str, np.ndarray]) -> tuple[tuple[np.ndarray, str, str], ...]:
    """Where :func:`car_frame` puts the struts, in its order: ``(e, axle, attribute)`` with the strut
    ``getattr(getattr(car, axle), attribute)`` on the deflection e^T q (a corner's travel, or a full car's
    left minus right travel for an anti-roll strut)."""
    out = [(e, "front" if name.startswith("front") else "rear", "strut") for name, e in corners.items()]
    if car.full:
        out += [(corners[f"{side}_left"] - corners[f"{side}_right"], side, "anti_roll_strut")
                for side in ("front", "rear") if getattr(car, side).anti_roll_strut is not None]
    return tuple(out)


def body_outputs(car: Car, body: int, kind: str = "acc") -> dict[str, tuple[str, np.ndarray]]:
    """Heave, pitch (roll) and the seat as ``kind`` outputs (``"acc"`` -> ``heave_acc`` ..., ``"pos"`` -> ``heave`` ...)."""
    n = body + (4 if car.full else 2)
    unit = np.eye(n)
    seat = np.zeros(n)
    seat[:body] = (1.0, car.seat_x, car.seat_y)[:body]
    names = ("heave", "pitch", "roll")[:body]
    suffix = "_acc" if kind == "acc" else ""
    out = {f"{name}{suffix}": (kind, unit[i]) for i, name in enumerate(names)}
    out[f"seat{suffix}"] = (kind, seat)
    return out


def car_system(car: Car, reuse: bool = True) -> StateSpace:
    """The linear car over the roads under its wheels (``HALF_WHEELS`` or ``FULL_WHEELS`` order).

    Outputs: ``heave_acc`` [m/s^2], ``pitch_acc`` [rad/s^2] (full car: ``roll_acc``), ``seat_acc``
    [m/s^2] (z'' + x theta'' + y phi''), ``tyre_load_<wheel>`` [N], ``travel_<wheel>`` [m].

    Parameters
    ----------
    car : Car
    reuse : bool
        Start from the car's frame without its struts, kept for the last few car geometries (a search
        changes only the struts' values: the masses, springs, tyres, deflections and outputs stay), and
        add the struts; the same sums in the same order as building it all (False), so the same bits.
    """
    if not reuse:
        mech, corners, body = car_frame(car)
        return mech.state_space(_car_outputs(car, corners, body), tuple(corners))
    frame = _strutless_frame(_Geometry(car))
    mech = frame.mech.copy()
    realised: dict[tuple[str, str], tuple] = {}  # both corners of an axle carry one strut: realised once
    for e, side, attribute in frame.struts:
        if (side, attribute) not in realised:
            realised[side, attribute] = strut_impedance(getattr(getattr(car, side), attribute))
        mech.element(e, realised[side, attribute])
    return mech.state_space(frame.outputs, frame.inputs, plan=frame.plan)


def _car_outputs(car: Car, corners: dict[str, np.ndarray], body: int) -> dict[str, tuple[str, np.ndarray]]:
    outputs = body_outputs(car, body)
    for i, name in enumerate(corners):
        outputs[f"tyre_load_{name}"] = ("tyre", i)
    for name, e in corners.items():
        outputs[f"travel_{name}"] = ("pos", e)
    return outputs


class _Geometry:
    """A car as a cache key: everything of it but its struts' values (and which struts they are)."""

    __slots__ = ("car", "key")

    def __init__(self, car: Car) -> None:
        self.car = car
        self.key = (car.kind, car.mass, car.pitch_inertia, car.lf, car.lr, car.seat_x, car.seat_y, car.roll_inertia,
                    car.track_front, car.track_rear,
                    *((a.unsprung, a.tyre, a.k2, a.anti_roll, a.anti_roll_strut is None) for a in (car.front, car.rear)))

    def __hash__(self) -> int:
        return hash(self.key)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Geometry) and self.key == other.key


@dataclass(frozen=True)
class _Frame:
    mech: Mechanics
    struts: tuple[tuple[np.ndarray, str, str], ...]
    outputs: dict[str, tuple[str, np.ndarray]]
    inputs: tuple[str, ...]
    plan: tuple


@functools.lru_cache(maxsize=16)
def _strutless_frame(geometry: _Geometry) -> _Frame:
    car = geometry.car
    mech, corners, body = car_frame(car, struts=False)
    outputs = _car_outputs(car, corners, body)
    return _Frame(mech, strut_deflections(car, corners), outputs, tuple(corners), output_plan(outputs))


@functools.cache
def wk_state_space() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """ISO 2631-1 Wk (``core.ride.wk_polynomials``) as a cascade of its four second-order sections.

    A cascade keeps each section's coefficients near its own frequency (the expanded degree-8
    denominator spans 20 decades). Returns A, B, C, D of acceleration in, weighted acceleration out.
    """
    w = {k: 2.0 * np.pi * v for k, v in WK_CONSTANTS.items() if k.startswith("f")}
    q4, q5, q6 = WK_CONSTANTS["Q4"], WK_CONSTANTS["Q5"], WK_CONSTANTS["Q6"]
    r2 = np.sqrt(2.0)
    w1, w2, w3, w4, w5, w6 = (w[f"f{i}"] for i in range(1, 7))
    sections = (([1.0, 0.0, 0.0], [1.0, r2 * w1, w1 * w1]), ([w2 * w2], [1.0, r2 * w2, w2 * w2]),
                ([w4 * w4 / w3, w4 * w4], [1.0, w4 / q4, w4 * w4]), ([1.0, w5 / q5, w5 * w5], [1.0, w6 / q6, w6 * w6]))
    from scipy.signal import tf2ss  # here: scipy.signal takes a second to import

    a, b, c, d = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    for num, den in sections:
        a2, b2, c2, d2 = tf2ss(num, den)
        a, b, c, d = _series(a, b, c, d, a2, b2, c2, d2)
    return a, b, c, d


def _series(a1, b1, c1, d1, a2, b2, c2, d2):
    """System 1 followed by system 2 (the output of 1 drives 2)."""
    n1, n2 = a1.shape[0], a2.shape[0]
    a = np.zeros((n1 + n2, n1 + n2))
    a[:n1, :n1], a[n1:, :n1], a[n1:, n1:] = a1, b2 @ c1, a2
    return a, np.vstack([b1, b2 @ d1]), np.hstack([d2 @ c1, c2]), d2 @ d1


def weighted(system: StateSpace, output: str, name: str) -> StateSpace:
    """``system`` with one more output, ``name``: its ``output`` through ISO 2631-1's Wk.

    The car's states come first and Wk's after them, so every output of ``system`` keeps its row.
    """
    row = system.outputs.index(output)
    wa, wb, wc, wd = wk_state_space()
    n, extra, outs = system.a.shape[0], wa.shape[0], system.c.shape[0]
    # _series of the system's row and Wk, written into the larger matrices directly
    a = np.zeros((n + extra, n + extra))
    a[:n, :n], a[n:, :n], a[n:, n:] = system.a, wb @ system.c[row:row + 1], wa
    b = np.vstack([system.b, wb @ system.d[row:row + 1]])
    c = np.zeros((outs + 1, n + extra))
    c[:outs, :n], c[outs, :n], c[outs, n:] = system.c, wd @ system.c[row:row + 1], wc
    d = np.vstack([system.d, wd @ system.d[row:row + 1]])
    return StateSpace(a, b, c, d, system.inputs, (*system.outputs, name))
