"""Synthesis: the admittance of a passive strut, whether it is positive real, and a network that realises it.

A passive mechanical one-port is exactly a positive-real admittance Y(s) (Smith 2002), force per
relative velocity. Modules, one subject each:

- ``admittance``: :class:`Admittance` (ascending coefficients, normalised), element and catalogue
  strut admittances;
- ``strut``: :class:`Strut`, a two-terminal network of springs, dampers and inerters (bridges
  allowed) with its exact and its numerically solved admittance, and its quarter-car network;
- ``pr``: :func:`pr_test`, the exact positive-real test;
- ``realise``: :func:`realise`, Foster/Cauer extractions and Bott-Duffin (docs/synthesis.md).
"""

from core.synthesis.admittance import Admittance, catalogue_admittance, element_admittance, normalise
from core.synthesis.pr import PRVerdict, pr_test
from core.synthesis.strut import Strut, StrutBranch, linked_network, network_strut

__all__ = [
    "Admittance", "PRVerdict", "Strut", "StrutBranch", "catalogue_admittance", "element_admittance",
    "linked_network", "network_strut", "normalise", "pr_test",
]
