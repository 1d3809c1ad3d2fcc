"""Ride comfort, road holding and suspension travel under a random road (Smith & Wang 2004).

Outputs of a quarter car (S1, S2 or any network whose input drives a tyre spring), as transfer
functions from the road displacement x0 (all over one denominator D(s)):

=============  =================================  =====================
output         transfer function                  unit
=============  =================================  =====================
``body``       x2 / x0 (the DMF, Eq. 17, 20)       [-]
``wheel``      x1 / x0                            [-]
``body_acc``   s^2 x2 / x0                        [1/s^2]
``travel``     (x2 - x1) / x0                     [-]
``tyre_load``  k1 (x1 - x0) / x0                  [N/m]
=============  =================================  =====================

Under the road Psi(n) = kappa n^-2 (``core.road.spectrum``) the road velocity is white, and the RMS of an
output is 2 pi sqrt(V kappa) ||H||_2 with H the transfer function from road *velocity* (the table's
entries divided by s). The H2 norm is exact: Åström's polynomial (Routh-table) algorithm on the
rational function, never a sampled sum. The measures (Smith & Wang's names):

- J1  RMS body acceleration [m/s^2];
- J1w the same through ISO 2631-1's Wk weighting filter [m/s^2] (:func:`wk_polynomials`);
- J3  RMS dynamic tyre load [N] (``J3_rel`` = J3 / ((m1 + m2) g), a share of the static wheel load);
- J5  RMS suspension travel [m].

An undamped design (a pole on the imaginary axis) has infinite RMS: ``RideMeasures.unbounded``.
"""

from __future__ import annotations


from core.rational.h2 import WK_CONSTANTS, h2_norm_squared, wk_polynomials, wk_weighting
from core.ride.measures import (
    GRAVITY, MEASURE_LABELS, MEASURE_UNITS, MEASURES, RideMeasures, measures_of, quarter_car_measure,
    quarter_car_measures, ride_measures,
)
from core.ride.polynomials import (
    OUTPUT_UNITS, OUTPUTS, RidePolynomials, RideResponse, polynomials_of, quarter_car_ride_polynomials,
    ride_polynomials, ride_response, wheel_node,
)

__all__ = [
    "GRAVITY", "MEASURES", "MEASURE_LABELS", "MEASURE_UNITS", "OUTPUTS", "OUTPUT_UNITS", "WK_CONSTANTS",
    "RideMeasures", "RidePolynomials", "RideResponse", "h2_norm_squared", "measures_of",
    "polynomials_of", "quarter_car_measure", "quarter_car_measures", "quarter_car_ride_polynomials",
    "ride_measures", "ride_polynomials", "ride_response", "wheel_node", "wk_polynomials", "wk_weighting",
]
