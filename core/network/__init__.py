"""Mechanical networks of springs, dampers, inerters and masses driven by a displacement source.

A network is nodes (0 is the ground of the inertial space) and branches between two of them. Each
branch has a dynamic stiffness Z(s) (force over relative displacement in the Laplace domain):

====================  ==================  ==========================================
element               Z(s)                note
====================  ==================  ==========================================
``spring`` k [N/m]    k
``damper`` c [N*s/m]  c s
``inerter`` b [kg]    b s^2               two free terminals, F = b (a2 - a1)
``mass`` m [kg]       m s^2               one genuine terminal; the other is node 0
``source``            --                  prescribes the displacement of its node
====================  ==================  ==========================================

The nodal dynamic-stiffness matrix K(s) = sum over branches of Z(s) e e^T (e the branch's
incidence vector) is assembled over the nodes other than 0; the source's node is prescribed and
K_ff X_f = -K_fi x_in gives the rest. The same assembly with polynomial entries gives every
x_node / x_in as a ratio of polynomials in s over one denominator (Cramer's rule).

Three modules, one way each:

- ``model``: :class:`Branch`, :class:`Network` and their rules (errors carry ``field``);
- ``polynomials``: K(s), :meth:`Network.transfer_polynomials` (any node, default the output),
  :meth:`Network.node_transfers` (every node over one shared denominator);
- ``io``: the JSON description. Reading goes ``load_network(path)`` / ``network_from_json(text)``
  -> ``Network.from_dict(data)``; writing is ``Network.to_dict()``.
"""

from core.network.io import build_from, decode_json, load_network, network_from_dict, network_from_json, read_document
from core.network.model import ELEMENT_UNITS, ELEMENTS, Branch, Network, branch_field, check_branch
from core.network.polynomials import ELEMENT_STIFFNESS, NodeTransfers, node_transfers, transfer_polynomials

__all__ = [
    "ELEMENTS",
    "ELEMENT_STIFFNESS",
    "ELEMENT_UNITS",
    "Branch",
    "Network",
    "NodeTransfers",
    "branch_field",
    "build_from",
    "check_branch",
    "decode_json",
    "load_network",
    "network_from_dict",
    "network_from_json",
    "node_transfers",
    "read_document",
    "transfer_polynomials",
]
