"""The catalogue: every series-parallel strut of up to five springs, dampers and inerters in
parallel with k2, each optimised for one measure, ranked, stored and distributed (issue 14).

- :mod:`core.catalogue.structures`: the struts (canonical trees, ids, expressions, counts);
- :mod:`core.catalogue.build`: a strut as the quarter-car network JSON of docs/networks.md;
- :mod:`core.catalogue.measures`: the quarter car with a strut in polynomial form, H2 norms;
- :mod:`core.catalogue.optimise`: one strut optimised for one :class:`Question`.
"""

from core.catalogue.build import strut_network
from core.catalogue.optimise import DEFAULT_BOUNDS, MEASURES, Question, StrutOptimum, optimise_strut
from core.catalogue.structures import MAX_ELEMENTS, Strut, canonical_trees, struts

__all__ = ["DEFAULT_BOUNDS", "MAX_ELEMENTS", "MEASURES", "Question", "Strut", "StrutOptimum", "canonical_trees",
           "optimise_strut", "strut_network", "struts"]
