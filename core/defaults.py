"""One home for the paper's numbers, the bounds of every parameter and the tolerances.

The sliders, the CLI and the tests all read this module, in the spirit of python-control's
``control.config.defaults``: keys are ``'module.param'``.
"""

from __future__ import annotations

from types import MappingProxyType

#: The paper's vehicle and band (Section 4), in SI units [kg, N/m, N*s/m, Hz].
DEFAULTS = MappingProxyType(
    {
        "vehicle.m1": 30.0,  # unsprung (wheel) mass [kg]
        "vehicle.m2": 350.0,  # sprung (body) mass [kg]
        "vehicle.k1": 230e3,  # tyre stiffness [N/m]
        "vehicle.k2": 50e3,  # suspension stiffness [N/m], Tab. 2 row 1
        "vehicle.c": 7967.0,  # suspension damping [N*s/m], Tab. 2 row 1 (S1)
        "vehicle.b": 0.0,  # inertance of the two-terminal mass [kg]
        "band.fmin": 0.0,  # [Hz]
        "band.fmax": 50.0,  # [Hz]
        "response.n": 2000,  # points of a frequency response
        # Device: the paper's prototype (Fig. 5b) and rig (Section 3).
        "device.prototype_core_mass": 0.219,  # [kg]
        "device.prototype_inertance": 28.5,  # [kg]
        "device.rig_velocity": 0.123,  # [m/s]
        # Tolerances.
        "peak.rel_tol": 1e-9,
        "optimize.rel_tol": 1e-9,
    }
)

#: Tab. 2 as printed: k2 [N/m], S1 damping c [N*s/m], S2 damping c [N*s/m], S2 m_i [kg].
PAPER_TABLE2 = (
    {"k2": 50e3, "c1": 7967.0, "c2": 9019.0, "b2": 214.2},
    {"k2": 60e3, "c1": 8366.0, "c2": 9388.0, "b2": 229.6},
    {"k2": 70e3, "c1": 8731.0, "c2": 9585.0, "b2": 249.2},
    {"k2": 80e3, "c1": 9097.0, "c2": 9792.0, "b2": 267.5},
    {"k2": 90e3, "c1": 9534.0, "c2": 9978.0, "b2": 286.6},
    {"k2": 100e3, "c1": 9954.0, "c2": 10350.0, "b2": 300.3},
)

#: The printed average improvement of S2 over S1 (Section 4, Fig. 9) [%].
PAPER_IMPROVEMENT_PCT = 28.89

#: Slider ranges (min, max, step) in SI units; the sliders show kN/m and kN*s/m where marked.
RANGES = MappingProxyType(
    {
        "m1": (5.0, 100.0, 0.5),  # [kg]
        "m2": (100.0, 1000.0, 1.0),  # [kg]
        "k1": (50e3, 500e3, 1e3),  # [N/m]
        "k2": (10e3, 200e3, 1e3),  # [N/m]
        "c": (0.0, 30e3, 10.0),  # [N*s/m]
        "b": (0.0, 1000.0, 0.5),  # [kg]
        "fmin": (0.0, 100.0, 0.1),  # [Hz]
        "fmax": (0.5, 200.0, 0.5),  # [Hz]
    }
)

#: Default search box of the optimiser when the user gives no bound [N*s/m], [kg].
OPTIMIZE_C_MAX = 1e5
OPTIMIZE_B_MAX = 5e3


def vehicle() -> dict[str, float]:
    """The paper's vehicle as keyword arguments ``m1, m2, k1, k2``.

    Returns
    -------
    dict
        ``{"m1": [kg], "m2": [kg], "k1": [N/m], "k2": [N/m]}``.
    """
    return {key: DEFAULTS[f"vehicle.{key}"] for key in ("m1", "m2", "k1", "k2")}


def band() -> tuple[float, float]:
    """The paper's frequency band ``(fmin, fmax)`` [Hz]."""
    return DEFAULTS["band.fmin"], DEFAULTS["band.fmax"]
