"""Non-linear contact in time: a tyre that pushes but never pulls, and bump stops beyond a free travel.

A car is written as a *free* linear body (no tyres: ``core.car.linear``'s masses, springs and struts)
driven by forces: at each wheel the tyre's dynamic force f (up on the wheel) and across each
suspension a bump stop's force p (up on the body, down on the wheel). From the static equilibrium,
with F_s the wheel's static load and k_t its tyre stiffness,

    f = k_t (w - x_w)            while the tyre is on the road, i.e. while F_s + k_t (w - x_w) > 0,
    f = -F_s                     in the air (the total tyre force F_s + f is 0: the wheel flies),
    p = -k_stop (s - free)       s > free (rebound stop),    p = k_stop (-free - s)   s < -free,

s = body corner minus wheel (the travel). Between two changes of contact the equations are linear
and smooth: each sample step is exact for the mode's linear equations, and a change -- lift-off,
landing, a stop met or left -- is found as a root of its switching function within the step, the
step going on from there under the new forces (:func:`simulate_contact`). Nothing is regularised: the tyre force is exactly
zero in the air. Tests check it against an independent event-driven ODE solve of the same car's
equations of motion written out by hand.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from core.car.linear import StateSpace
from core.errors import InerterLabError
from core.params import Param, table
from core.road.simulate import _expm as expm  # scipy's expm: ms of BLAS start-up on these sizes


#: The contact's parameters (the CLI's --free-travel and --stop-stiffness; the pages' controls).
CONTACT_PARAMS: Mapping[str, Param] = table((
    Param("free_travel", "free travel to the bump stops", "m", 0.08, maximum=1.0, slider=(0.01, 0.2, 0.005),
          help="the suspension travel either way from the static ride height before a bump stop acts"),
    Param("stop_stiffness", "bump-stop stiffness", "N/m", 1e6, maximum=1e9,
          help="the stiffness of a bump stop once it acts"),
))
#: The most contact changes a run may have (a wheel chattering on the road).
MAX_EVENTS = 20_000
# A step's exact solution as Taylor series (_Modes.series): this many terms, the last three below this
# fraction of the series' size (else e^{Mh}), tried for modes no faster than this many rates per step
# (a 1e6 N/m stop's ~0.2 at 1 ms needs some 14 terms; 2^21 / 21! ~ 4e-14 needs more than these).
_SERIES_TERMS, _SERIES_TOL, _SERIES_RATE = 24, 2.0**-56, 2.0
# A mode's run of at most _SHORT samples goes by its recursion written out over _PIECE steps (fewer calls
# than the filters'), as does a defective mode's run.
_SHORT, _PIECE = 129, 16


@dataclass(frozen=True)
class ContactCar:
    """A car as a free body driven by tyre and bump-stop forces.

    Attributes
    ----------
    system : StateSpace
        Inputs: the tyre force of each wheel, then the bump-stop force of each wheel [N]; outputs
        ``wheel_<w>``, ``travel_<w>`` for each wheel, then any others (``body``, ``body_acc`` ...).
    wheels : tuple of str
    tyre : tuple of float
        Each wheel's tyre stiffness [N/m].
    static_load : tuple of float
        Each wheel's static load [N].
    """

    system: StateSpace
    wheels: tuple[str, ...]
    tyre: tuple[float, ...]
    static_load: tuple[float, ...]

    def closed_loop(self) -> tuple[np.ndarray, np.ndarray]:
        """A and B of the linear car (every tyre on the road, no stops) over the roads under the wheels."""
        n = len(self.wheels)
        rows = [self.system.outputs.index(f"wheel_{w}") for w in self.wheels]
        cw = self.system.c[rows]
        k = np.diag(self.tyre)
        b_tyre = self.system.b[:, :n]
        return self.system.a - b_tyre @ k @ cw, b_tyre @ k


@dataclass(frozen=True)
class ContactRun:
    """A non-linear run: every output of the car at the samples, and what the contact did.

    Attributes
    ----------
    t : ndarray
        [s].
    outputs : dict
        ``{name: ndarray}`` of the car's outputs, plus ``tyre_force_<w>`` the dynamic tyre force
        (F_s - total: positive unloading, F_s in the air) and ``stop_force_<w>`` [N].
    airborne_s : dict
        Total time each wheel was off the road [s].
    lift_off_s : dict
        The first time each wheel left the road [s], or None.
    bump_stop_peak_n : dict
        The largest bump-stop force of each wheel [N] (0 when no stop acted, or without stops).
    events : int
        How many contact changes the run had.
    """

    t: np.ndarray
    outputs: Mapping[str, np.ndarray]
    airborne_s: Mapping[str, float]
    lift_off_s: Mapping[str, float | None]
    bump_stop_peak_n: Mapping[str, float]
    events: int

    def to_dict(self) -> dict:
        """JSON-ready, lossless."""
        return {"t": self.t.tolist(), "outputs": {k: v.tolist() for k, v in self.outputs.items()},
                "airborne_s": dict(self.airborne_s), "lift_off_s": dict(self.lift_off_s),
                "bump_stop_peak_n": dict(self.bump_stop_peak_n), "events": self.events}


def _mm(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for a small a and a long b (states x samples) without BLAS: OpenBLAS starts its threads
    for these thin products, 6x slower than einsum's own loop on a busy two-core machine."""
    return np.einsum("ij,jk->ik", a, b)


@dataclass(frozen=True)
class _Series:
    """One step's exact solution as Taylor series in the step's fraction sigma in [0, 1]: the state
    x(sigma h) = states @ sigma^k and each switching function g(sigma h) = guards @ sigma^k."""

    states: np.ndarray
    guards: np.ndarray

    def state(self, sigma: float) -> np.ndarray:
        """x(sigma h)."""
        return self.states @ (sigma ** np.arange(self.states.shape[1]))

    def guard(self, i: int, sigma: float) -> float:
        """Switching function i at sigma h (Horner)."""
        out = 0.0
        for c in self.guards[i, ::-1].tolist():
            out = out * sigma + c
        return out


class _Modes:
    """The car's affine equations under each combination of contacts, and their exact steps.

    In one mode the forces are affine in the state and the roads, u = F_x x + F_r r + F_c, so
    x' = (A + B F_x) x + B F_r r + B F_c; with the roads linear between samples a step of h is exact:
    x(h) = Phi x + (G_a - G_b) U_0 + G_b U_1 with U = (r, 1) (``core.road.simulate.discretise``'s hold).
    """

    def __init__(self, car: ContactCar, free_travel: float | None, stop_stiffness: float,
                 unilateral: bool = True) -> None:
        self.unilateral = unilateral
        sys_ = car.system
        self.sys = sys_
        self.nw = len(car.wheels)
        self.cw = sys_.c[[sys_.outputs.index(f"wheel_{w}") for w in car.wheels]]
        self.cs = sys_.c[[sys_.outputs.index(f"travel_{w}") for w in car.wheels]]
        self.k = np.asarray(car.tyre, dtype=float)
        self.load = np.asarray(car.static_load, dtype=float)
        self.free, self.ks = free_travel, stop_stiffness
        self._forces: dict = {}
        self._steps: dict = {}
        self._eig: dict = {}
        self._unrolled: dict = {}
        self._taylor: dict = {}
        self._dynamics: dict = {}
        # Each switching function is affine in the state and U = (roads, 1): g = gx x + gu U.
        nw = self.nw
        gx, gu = [-self.k[:, None] * self.cw], [np.hstack([np.diag(self.k), self.load[:, None]])]
        if free_travel is not None:
            for sign in (-1.0, 1.0):
                gx.append(self.cs)
                gu.append(np.hstack([np.zeros((nw, nw)), np.full((nw, 1), sign * free_travel)]))
        self.gx, self.gu = np.vstack(gx), np.vstack(gu)
        self.dt = 1.0

    def forces(self, mode) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """F_x, F_r, F_c of ``mode`` = (contact per wheel, stop per wheel: -1 bump, 0 free, 1 rebound)."""
        if mode not in self._forces:
            contact, stop = mode
            nw, n = self.nw, self.sys.a.shape[0]
            fx, fr, fc = np.zeros((2 * nw, n)), np.zeros((2 * nw, nw)), np.zeros(2 * nw)
            for i in range(nw):
                if contact[i]:
                    fx[i], fr[i, i] = -self.k[i] * self.cw[i], self.k[i]
                else:
                    fc[i] = -self.load[i]
                if stop[i]:
                    fx[nw + i] = -self.ks * self.cs[i]
                    fc[nw + i] = self.ks * self.free * stop[i]
            self._forces[mode] = (fx, fr, fc)
        return self._forces[mode]

    def dynamics(self, mode) -> tuple[np.ndarray, np.ndarray, float]:
        """A_m, B_m of ``mode``'s x' = A_m x + B_m U, U = (roads, 1), and A_m's spectral radius [1/s]."""
        if mode not in self._dynamics:
            fx, fr, fc = self.forces(mode)
            a = self.sys.a + self.sys.b @ fx
            b = np.hstack([self.sys.b @ fr, (self.sys.b @ fc)[:, None]])
            self._dynamics[mode] = (a, b, float(np.max(np.abs(np.linalg.eigvals(a)), initial=0.0)))
        return self._dynamics[mode]

    def step(self, mode, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Phi, G_a - G_b and G_b of a step h [s] in ``mode`` (cached for the sampling step)."""
        key = (mode, h)
        if key in self._steps:
            return self._steps[key]
        a, b, _ = self.dynamics(mode)
        n, m = a.shape[0], b.shape[1]
        big = np.zeros((n + 2 * m, n + 2 * m))
        big[:n, :n], big[:n, n:n + m], big[n:n + m, n + m:] = a * h, b * h, np.eye(m)
        e = expm(big)
        out = (e[:n, :n], e[:n, n:n + m] - e[:n, n + m:], e[:n, n + m:])
        if len(self._steps) < 256:
            self._steps[key] = out
        return out

    def advance(self, mode, x, r0, r1, h):
        """The state after h [s] from x with the roads going from r0 to r1."""
        phi, g0, g1 = self.step(mode, h)
        return phi @ x + g0 @ np.append(r0, 1.0) + g1 @ np.append(r1, 1.0)

    def taylor(self, mode) -> np.ndarray:
        """(dt A_m)^j / j! for j < :data:`_SERIES_TERMS`, stacked (the series' matrices for the sampling step)."""
        if mode not in self._taylor:
            a = self.dynamics(mode)[0] * self.dt
            powers = [np.eye(a.shape[0])]
            for j in range(1, _SERIES_TERMS):
                powers.append((a @ powers[-1]) / j)
            self._taylor[mode] = np.vstack(powers)
        return self._taylor[mode]

    def series(self, mode, x, r0, r1, h: float) -> _Series | None:
        """The exact solution over a step of h <= dt [s] from x, the roads going linearly from r0 to r1,
        as its Taylor series in the step's fraction sigma (:class:`_Series`); None when ``mode`` is too
        fast for :data:`_SERIES_TERMS` terms (then :meth:`advance` steps it).

        It is the solution :meth:`advance` gives (a finite sum of exponentials is entire): with
        v = A x + B U_0 and w = B (U_1 - U_0), the k-th term is
        (h A)^(k-1) / (k-1)! v h / k + (h A)^(k-2) / (k-2)! w h / (k (k - 1)), kept when its last three
        terms are below rounding of every state's and every switching function's series. A root search
        evaluates a polynomial instead of one e^{Mh} a try, and no step of a new length needs its own e^{Mh}.
        """
        a, b, radius = self.dynamics(mode)
        if radius * h > _SERIES_RATE or h > self.dt:
            return None
        n, count = x.size, _SERIES_TERMS
        u0, du = np.append(r0, 1.0), np.append(r1 - r0, 0.0)
        stacked = self.taylor(mode)  # (dt A)^j / j!, so (h A)^j / j! is rho^j times it
        sv = (stacked @ (a @ x + b @ u0)).reshape(count, n)
        sw = (stacked[:(count - 1) * n] @ (b @ du)).reshape(count - 1, n)
        k = np.arange(1.0, count + 1.0)
        scaled = h * (h / self.dt) ** np.arange(count)  # h rho^(k-1), k = 1..count
        states = np.empty((n, count + 1))
        states[:, 0] = x
        states[:, 1:] = (sv * (scaled / k)[:, None]).T
        states[:, 2:] += (sw * (scaled[:-1] / (k[1:] * (k[1:] - 1.0)))[:, None]).T
        both = np.vstack([states, self.gx @ states])  # the states' series, then the switching functions'
        both[n:, 0] += self.gu @ u0
        both[n:, 1] += self.gu @ du
        size = np.abs(both)
        if np.all(size[:, -3:] <= _SERIES_TOL * size.sum(axis=1, keepdims=True)):
            return _Series(states, both[n:])
        return None

    def block(self, mode, x, roads: np.ndarray) -> np.ndarray:
        """The states at every sample of ``roads`` (columns) from x at the first, staying in ``mode``.

        The exact step's recursion x[k+1] = Phi x[k] + drive[k]: a long run in Phi's eigenvectors, one
        first-order filter a component (``scipy.signal.lfilter``: compiled code, but ~20 us a call);
        a short one, or one whose eigenvectors are too ill-conditioned (a wheel in the air leaves the
        body free to turn about the other axle: a defective Phi), :data:`_PIECE` samples at a time by
        one product with the recursion written out (:meth:`unrolled`).
        """
        from scipy.signal import lfilter  # here: scipy.signal takes a second to import

        phi, g0, g1 = self.step(mode, self.dt)
        n = roads.shape[1]
        modal = self.modal(mode, phi) if n > _SHORT else None
        u = np.vstack([roads, np.ones(n)])
        real = _mm(g0, u[:, :-1]) + _mm(g1, u[:, 1:])
        if n <= _SHORT or modal is None:
            powers, toeplitz = self.unrolled(mode, phi)
            size = x.size
            out = np.empty((size, n))
            out[:, 0] = x
            for first in range(0, n - 1, _PIECE):
                m = min(_PIECE, n - 1 - first) * size
                piece = powers[:m] @ x + toeplitz[:m, :m] @ real[:, first:first + _PIECE].T.ravel()
                out[:, first + 1:first + 1 + m // size] = piece.reshape(-1, size).T
                x = out[:, first + m // size]
            return out
        lam, vec, inv = modal
        # complex products as real ones: numpy's complex matmul of these thin shapes is ~100x slower
        drive = _mm(inv.real, real) + 1j * _mm(inv.imag, real)
        z0 = inv @ x
        z = np.empty((lam.size, n), dtype=complex)
        z[:, 0] = z0
        for i, li in enumerate(lam):
            z[i, 1:], _ = lfilter([1.0], [1.0, -li], drive[i], zi=[li * z0[i]])
        return _mm(vec.real, z.real) - _mm(vec.imag, z.imag)

    def unrolled(self, mode, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The recursion over :data:`_PIECE` steps as x[1..P] = powers x[0] + toeplitz drive[0..P-1], the
        states and drives stacked: powers' blocks Phi^(i+1), toeplitz's block (i, j) Phi^(i-j) for j <= i."""
        if mode not in self._unrolled:
            size = phi.shape[0]
            powers = [np.eye(size), phi]
            for _ in range(_PIECE - 1):
                powers.append(phi @ powers[-1])
            lag = np.subtract.outer(np.arange(_PIECE), np.arange(_PIECE))  # i - j
            blocks = np.where((lag >= 0)[:, :, None, None], np.stack(powers)[np.maximum(lag, 0)], 0.0)
            toeplitz = blocks.transpose(0, 2, 1, 3).reshape(_PIECE * size, _PIECE * size)
            self._unrolled[mode] = (np.vstack(powers[1:]), toeplitz)
        return self._unrolled[mode]

    def modal(self, mode, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """Phi's eigenvalues, eigenvectors and the rows of their inverse, one of each conjugate pair
        (its vector doubled), or None when they are too ill-conditioned."""
        if mode not in self._eig:
            lam, vec = np.linalg.eig(phi)
            # The modes' conditions are ~1e2 or, a wheel in the air, >= 1e6 (nearly defective): these
            # lose digits in the eigenvectors (up to 1e-9 relative at 1e6) and run by the recursion.
            if np.linalg.cond(vec) < 1e4:
                # A real state's components on a conjugate pair of eigenvectors are conjugate: filter
                # one of each pair (LAPACK's pairs are exact conjugates) and count it twice.
                one = lam.imag >= 0
                twice = np.where(lam.imag[one] > 0, 2.0, 1.0)
                self._eig[mode] = (lam[one], vec[:, one] * twice, np.linalg.inv(vec)[one])
            else:
                self._eig[mode] = None
        return self._eig[mode]

    def stays(self, mode, states: np.ndarray, roads: np.ndarray) -> np.ndarray:
        """Whether each column (state, road) keeps ``mode`` (no switching function has crossed)."""
        tyre = self.load[:, None] + self.k[:, None] * (roads - _mm(self.cw, states))
        if not self.unilateral:
            return np.ones(states.shape[1], dtype=bool)
        ok = np.all((tyre > 0) == np.array(mode[0])[:, None], axis=0)
        if self.free is not None:
            s = _mm(self.cs, states)
            stop = np.array(mode[1])[:, None]
            want = np.where(s - self.free > 0, 1, np.where(s + self.free < 0, -1, 0))
            ok &= np.all(want == stop, axis=0)
        return ok

    def guards(self, mode, x, r) -> np.ndarray:
        """The mode's switching functions at (x, r): each tyre's total force, each travel minus free, plus free."""
        s = self.cs @ x
        tyre = self.load + self.k * (r - self.cw @ x)
        if self.free is None:
            return tyre
        return np.concatenate([tyre, s - self.free, s + self.free])

    def next_mode(self, mode, g):
        """The mode the switching values ``g`` call for."""
        nw = self.nw
        if not self.unilateral:
            return mode
        contact = tuple(bool(v > 0) for v in g[:nw])
        if self.free is None:
            return contact, mode[1]
        stop = []
        for i, current in enumerate(mode[1]):
            over, under = g[nw + i], g[2 * nw + i]
            stop.append(1 if over > 0 else (-1 if under < 0 else 0))
        return contact, tuple(stop)


def _crossing(gap, guard: int, h: float, g0: float, g1: float, series: _Series | None, xtol: float) -> float:
    """Where within a step of h [s] switching function ``guard`` crosses zero: 0 when it is past zero at the
    start already (g0, g1 its values at the ends, of the same sign), else Brent's root of its Taylor
    series or, without one or when rounding leaves the series' ends of one sign, of ``gap(tau, guard)``
    (the exact step by e^{Mh})."""
    if g0 * g1 >= 0:
        return 0.0
    if series is not None and series.guard(guard, 0.0) * series.guard(guard, 1.0) < 0:
        return h * brentq(lambda sigma: series.guard(guard, sigma), 0.0, 1.0, xtol=xtol / h)
    return brentq(gap, 0.0, h, args=(guard,), xtol=xtol)


def simulate_contact(car: ContactCar, t: np.ndarray, roads: np.ndarray, x_start: np.ndarray | None = None,
                     free_travel: float | None = None,
                     stop_stiffness: float = CONTACT_PARAMS["stop_stiffness"].default,
                     unilateral: bool = True) -> ContactRun:
    """The car over ``roads`` with unilateral tyres (and bump stops when ``free_travel`` is given).

    Exact piecewise-linear stepping: each sample step is exact for the mode's linear equations (the
    roads linear between samples); where a switching function changes sign within a step, the
    crossing is found by Brent's method on the exact solution, and the step goes on from there in
    the new mode. (A contact that begins and ends within one step is not seen: dt is the resolution.)

    Parameters
    ----------
    car : ContactCar
    t : ndarray
        Sample times, equally spaced from 0 [s].
    roads : ndarray, shape (wheels, samples)
        The road under each wheel at ``t`` [m], from the static equilibrium.
    x_start : ndarray, optional
        The state at t = 0 (default the static equilibrium, 0).
    free_travel : float, optional
        Travel either way before a bump stop acts [m]; None: no stops.
    stop_stiffness : float
        [N/m].
    unilateral : bool
        False: the linear car (every tyre on the road, pulling when it must; no stops).

    Returns
    -------
    ContactRun
    """
    if not unilateral and free_travel is not None:
        raise InerterLabError("bump stops need the non-linear run (unilateral contact)", field="free_travel")
    if free_travel is not None:
        free_travel = float(CONTACT_PARAMS["free_travel"].check(free_travel))
        stop_stiffness = float(CONTACT_PARAMS["stop_stiffness"].check(stop_stiffness))
    modes = _Modes(car, free_travel, stop_stiffness, unilateral)
    sys_, nw = car.system, len(car.wheels)
    roads = np.atleast_2d(np.asarray(roads, dtype=float))
    dt = float(t[1] - t[0]) if t.size > 1 else 1.0
    modes.dt = dt
    x = np.zeros(sys_.a.shape[0]) if x_start is None else np.asarray(x_start, dtype=float)
    rest = ((True,) * nw, (0,) * nw)
    mode = modes.next_mode(rest, modes.guards(rest, x, roads[:, 0]))
    u_all = np.empty((2 * nw, t.size))
    states = np.empty((x.size, t.size))
    airborne = np.zeros(nw)
    lift: list[float | None] = [None] * nw
    events = 0

    def record(j, mode, x):
        fx, fr, fc = modes.forces(mode)
        u_all[:, j] = fx @ x + fr @ roads[:, j] + fc
        states[:, j] = x

    record(0, mode, x)
    j, chunk = 0, (32 if unilateral else t.size)  # the linear car never changes mode: one block
    while j < t.size - 1:
        # Run the mode ahead in one go (a chunk that doubles while nothing changes); keep it up to
        # the sample before its first change.
        run = modes.block(mode, x, roads[:, j:j + chunk + 1])
        ok = modes.stays(mode, run, roads[:, j:j + run.shape[1]])
        bad = np.flatnonzero(~ok)
        last = (bad[0] - 1) if bad.size else run.shape[1] - 1  # columns 0..last keep the mode
        chunk = 32 if bad.size else min(2 * chunk, max(chunk, 1 << 16))
        if last > 0:
            fx, fr, fc = modes.forces(mode)
            cols = slice(j + 1, j + last + 1)
            states[:, cols] = run[:, 1:last + 1]
            u_all[:, cols] = _mm(fx, run[:, 1:last + 1]) + _mm(fr, roads[:, cols]) + fc[:, None]
            airborne += (~np.array(mode[0])) * dt * last
            x = run[:, last]
            j += last
            if j >= t.size - 1:
                break
        r0, r1 = roads[:, j], roads[:, j + 1]
        done = 0.0  # of this step
        while True:
            h = dt - done
            ra = r0 + (r1 - r0) * (done / dt)
            # A whole step by its cached e^{M dt}; the rest of one after a change by the series
            series = None if done == 0.0 else modes.series(mode, x, ra, r1, h)
            x_end = modes.advance(mode, x, ra, r1, h) if series is None else series.state(1.0)
            g_end = modes.guards(mode, x_end, r1)
            after = modes.next_mode(mode, g_end)
            if after == mode:
                airborne += (~np.array(mode[0])) * h
                x = x_end
                break
            # Each part of the mode that the step's end calls for changes at its guard's crossing;
            # the earliest goes first. A guard already past zero at the start (rounding at the last
            # crossing) switches at once, so the loop always advances.
            candidates = []
            for i in range(nw):
                if mode[0][i] != after[0][i]:
                    candidates.append((i, ("contact", i, after[0][i])))
                if mode[1][i] != after[1][i]:
                    guard = nw + i if 1 in (mode[1][i], after[1][i]) else 2 * nw + i
                    candidates.append((guard, ("stop", i, after[1][i])))

            def gap(tau, guard, mode=mode, x=x, ra=ra):
                rt = ra + (r1 - ra) * (tau / h)
                return modes.guards(mode, modes.advance(mode, x, ra, rt, tau), rt)[guard]

            g_start = modes.guards(mode, x, ra)
            if series is None:
                series = modes.series(mode, x, ra, r1, h)
            tau, change = h, candidates[0][1]
            for guard, what in candidates:
                root = _crossing(gap, guard, h, g_start[guard], g_end[guard], series, 1e-12 * dt)
                if root < tau:
                    tau, change = root, what
            if tau > 0:
                rt = ra + (r1 - ra) * (tau / h)
                x = modes.advance(mode, x, ra, rt, tau) if series is None else series.state(tau / h)
            airborne += (~np.array(mode[0])) * tau
            kind, i, value = change
            contact, stop = list(mode[0]), list(mode[1])
            (contact if kind == "contact" else stop)[i] = value
            new = (tuple(contact), tuple(stop))
            for i in range(nw):
                if mode[0][i] and not new[0][i] and lift[i] is None:
                    lift[i] = float(t[j] + done + tau)
            mode = new
            done += tau
            events += 1
            if events > MAX_EVENTS:
                raise InerterLabError(f"more than {MAX_EVENTS} contact changes (a wheel chattering on the road); "
                                      "shorten the run or make dt smaller", field="duration")
            if done >= dt * (1.0 - 1e-12):
                break
        record(j + 1, mode, x)
        j += 1
    y = _mm(sys_.c, states) + _mm(sys_.d, u_all)
    outputs = dict(zip(sys_.outputs, y))
    for i, w in enumerate(car.wheels):
        outputs[f"tyre_force_{w}"] = -u_all[i]
        outputs[f"stop_force_{w}"] = u_all[nw + i]
    return ContactRun(t, outputs, dict(zip(car.wheels, airborne.tolist())), dict(zip(car.wheels, lift)),
                      {w: float(np.max(np.abs(u_all[nw + i]))) for i, w in enumerate(car.wheels)}, events)


def steady_start(car: ContactCar, omega: np.ndarray, amplitudes: np.ndarray) -> np.ndarray:
    """The linear car's state at t = 0 in the steady state of roads r_i(t) = sum_m Re(a_im e^{j w_m t}).

    Parameters
    ----------
    car : ContactCar
    omega : ndarray
        [rad/s].
    amplitudes : ndarray of complex, shape (wheels, m) or (m,)
        a_im [m] (one row for every wheel alike; a delayed wheel's row carries e^{-j w tau}).
    """
    a_cl, b_cl = car.closed_loop()
    amplitudes = np.broadcast_to(np.atleast_2d(amplitudes), (len(car.wheels), len(omega)))
    lam, vec = np.linalg.eig(a_cl)  # (jw - A)^-1 = V (jw - Lambda)^-1 V^-1 for every w at once
    drive = np.linalg.solve(vec, b_cl) @ amplitudes  # (states, m), complex: small beside the sum below
    return np.real(vec @ np.sum(drive / (1j * np.asarray(omega)[None, :] - lam[:, None]), axis=1))
