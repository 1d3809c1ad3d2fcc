"""The whole car (issue 19): half and full cars with any catalogue strut per axle, their exact ride
measures on a random road with the wheelbase delay, and non-linear contact in time (docs/car.md).

- ``model``: the car file and its checks (:func:`car_from_dict`, :func:`load_car`);
- ``linear``: the car as a state space over the roads under its wheels;
- ``variance``: exact variances under delayed white road velocity (Lyapunov + cross-Gramian);
- ``measures``: the RMS ride measures (:func:`car_measures`).
"""

from core.car.measures import CarMeasures, car_measures
from core.car.model import Axle, Car, StrutSpec, car_from_dict, example_full_car, example_half_car, load_car

__all__ = ["Axle", "Car", "CarMeasures", "StrutSpec", "car_from_dict", "car_measures", "example_full_car",
           "example_half_car", "load_car"]
