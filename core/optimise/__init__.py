"""The optimisers: the paper's J and Tab. 2 (:mod:`core.optimise.paper`), a network's free branches
(:mod:`core.optimise.network`), ride measures of S1/S2 (:mod:`core.optimise.ride`) and of networks
(:mod:`core.optimise.ride_network`), Pareto fronts (:mod:`core.optimise.pareto`) and the layouts
compared per k2 (:mod:`core.optimise.layouts`). The catalogue's one-strut search is
:mod:`core.catalogue.optimise`.
"""
