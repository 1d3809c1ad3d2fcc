"""A network's ride polynomials as a fast function of its free branch values (the search's model).

Assembling a network and expanding its determinants costs about a millisecond; a search evaluates
hundreds of candidates. But every coefficient of D, N1 and N2 is *multi-affine* in the branch values:
a branch adds v z(s) u w^T, a rank-one term, to the nodal matrix (and to the numerators' matrices),
and a determinant is affine in each rank-one term's weight (the matrix determinant lemma). So the
polynomials at 2^n probe values -- two per free branch -- determine them everywhere, exactly up to
rounding: with v_i = a_i + (b_i - a_i) t_i,  P(v) = sum over subsets S of d_S prod_{i in S} t_i, where
d_S = sum over T subset of S of (-1)^{|S| - |T|} P(probe T) (Möbius inversion).

The model only guides a search: the optimisers report the measures recomputed from the network at
the values found. :meth:`NetworkRideModel.check` compares the model with the network at a point.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from core.errors import InerterLabError
from core.rational import poly
from core.network import Network
from core.ride.polynomials import RidePolynomials, ride_polynomials, wheel_node

#: Most free branches the model takes (2^n probe networks).
MAX_FREE = 6
_AGREE_RTOL = 1e-7


class NetworkRideModel:
    """:class:`RidePolynomials` of ``network`` with the branches ``names`` set to any values.

    Parameters
    ----------
    network : Network
        The network (its other branch values stay fixed).
    names : sequence of str
        Free branches.
    probes : mapping
        ``{name: (a, b)}``: two distinct positive values of each free branch to build the model at.
    """

    def __init__(self, network: Network, names: Sequence[str], probes: Mapping[str, tuple[float, float]]) -> None:
        if len(names) > MAX_FREE:
            raise InerterLabError(f"at most {MAX_FREE} free branches, got {len(names)}", field="free")
        self.network = network
        self.names = tuple(names)
        self.low = np.array([probes[n][0] for n in self.names], dtype=float)
        self.span = np.array([probes[n][1] - probes[n][0] for n in self.names], dtype=float)
        wheel, _ = wheel_node(network)
        self._tyre = next(b.name for b in network.branches
                          if b.element == "spring" and set(b.nodes) == {network.input, wheel})
        self._masses = {b.name: b.value for b in network.branches if b.element == "mass"}
        self._fixed_k1 = network.branch(self._tyre).value
        n = len(self.names)
        rows = []
        for mask in range(1 << n):
            values = {name: float(self.low[i] + (self.span[i] if mask >> i & 1 else 0.0))
                      for i, name in enumerate(self.names)}
            rows.append(ride_polynomials(network.with_values(values)))
        width = max(len(p) for r in rows for p in (r.den, r.body, r.wheel))
        table = np.zeros((1 << n, 3, width))
        for k, r in enumerate(rows):
            for j, p in enumerate((r.den, r.body, r.wheel)):
                table[k, j, :len(p)] = p  # ascending: aligned at the constant term
        # Möbius inversion over the subset lattice, one coordinate at a time.
        for i in range(n):
            bit = 1 << i
            for mask in range(1 << n):
                if mask & bit:
                    table[mask] -= table[mask ^ bit]
        self._table = table
        self._flat = table.reshape(1 << n, -1)

    def polynomials(self, values: Mapping[str, float] | Sequence[float]) -> RidePolynomials:
        """The ride polynomials at ``values`` (a mapping by name or a sequence in ``names`` order)."""
        v = np.array([values[n] for n in self.names] if isinstance(values, Mapping) else values, dtype=float)
        t = (v - self.low) / self.span
        weights = np.ones(1)
        for ti in t:  # prod over subsets, in the mask order of the table (bit i = branch i)
            weights = np.concatenate([weights, weights * ti])
        den, body, wheel = (weights @ self._flat).reshape(3, -1)
        named = dict(zip(self.names, v))
        k1 = float(named.get(self._tyre, self._fixed_k1))
        mass = float(sum(named.get(name, value) for name, value in self._masses.items()))
        return RidePolynomials(_trim(den), _trim(body), _trim(wheel), k1, mass)

    def check(self, values: Mapping[str, float]) -> bool:
        """Whether the model agrees with the network's own polynomials at ``values``."""
        exact = ride_polynomials(self.network.with_values(values))
        model = self.polynomials(values)
        for p, q in ((exact.den, model.den), (exact.body, model.body), (exact.wheel, model.wheel)):
            p, q = np.asarray(p), np.asarray(q)
            width = max(len(p), len(q))
            p = np.pad(p, (0, width - len(p)))
            q = np.pad(q, (0, width - len(q)))
            if np.max(np.abs(p - q)) > _AGREE_RTOL * np.max(np.abs(p)):
                return False
        return True


def _trim(p: np.ndarray) -> tuple[float, ...]:
    """Ascending coefficients as floats without the highest-power zeros a zero value leaves (e.g. b = 0)."""
    return tuple(poly.trim(p, 1e-13).tolist())
