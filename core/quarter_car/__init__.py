"""The quarter car of the paper: S1 (Fig. 2) and S2 (Fig. 8), Eq. (14)-(20) (:mod:`core.quarter_car.model`).
"""
