"""Tables, CSV frames and Fig. 10's curves from the optimiser's results: the optimiser page's helper.

Inputs are the JSON documents of ``core.optimise.paper`` (``Table2Result.to_dict()``,
``SweepResult.to_dict()``), as the page's stores hold them. No dash here.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping

import numpy as np
import pandas as pd

from core import defaults
from core.errors import InerterLabError
from core.improvement import improvement_pct
from core.optimise.paper import SWEEP_PARAMS, table2
from core.quarter_car.model import quarter_car_polynomials
from core.rational.response import frequency_grid, frequency_response

#: Columns of the Tab. 2 CSV, with units.
TABLE2_COLUMNS = {
    "row": "row",
    "k2": "k2 [N/m]",
    "c1": "S1 c optimised [N*s/m]",
    "paper_c1": "S1 c Tab. 2 [N*s/m]",
    "J1": "J of S1 optimised [-]",
    "paper_J1": "J of S1 at Tab. 2 c [-]",
    "c2": "S2 c optimised [N*s/m]",
    "paper_c2": "S2 c Tab. 2 [N*s/m]",
    "b2": "S2 m_i optimised [kg]",
    "paper_b2": "S2 m_i Tab. 2 [kg]",
    "J2": "J of S2 optimised [-]",
    "paper_J2": "J of S2 at Tab. 2 c, m_i [-]",
    "improvement_vs_J2": "(J of S1 - J of S2)/J of S2 [%]",
    "improvement_vs_J1": "(J of S1 - J of S2)/J of S1 [%]",
}


def paper_table2() -> dict:
    """Tab. 2 reproduced on the paper's vehicle (``Table2Result.to_dict()``): what the page opens with.

    Computed once a process (0.16 s) and handed out as a fresh copy, so no caller can change it.
    """
    return json.loads(_paper_table2_json())


@functools.lru_cache(maxsize=1)
def _paper_table2_json() -> str:
    return json.dumps(table2().to_dict())


def table2_frame(table: Mapping) -> pd.DataFrame:
    """Tab. 2 reproduced, one row a k2, with the paper's printed values beside ours.

    Parameters
    ----------
    table : dict
        ``Table2Result.to_dict()``.
    """
    records = []
    for n, r in enumerate(table["rows"], start=1):
        paper = r["paper"]
        records.append({
            "row": n, "k2": r["k2"], "c1": r["c1"], "paper_c1": paper["c1"], "J1": r["J1"],
            "paper_J1": paper["J1"], "c2": r["c2"], "paper_c2": paper["c2"], "b2": r["b2"],
            "paper_b2": paper["b2"], "J2": r["J2"], "paper_J2": paper["J2"],
            "improvement_vs_J2": improvement_pct(r["J1"], r["J2"], r["J2"]),
            "improvement_vs_J1": improvement_pct(r["J1"], r["J2"]),
        })
    return pd.DataFrame.from_records(records, columns=list(TABLE2_COLUMNS))


def paper_improvement(table: Mapping) -> dict[str, float]:
    """Both average improvements at the paper's printed parameters (Tab. 2 as printed) [%]."""
    j1 = np.array([r["paper"]["J1"] for r in table["rows"]])
    j2 = np.array([r["paper"]["J2"] for r in table["rows"]])
    return {"relative_to_J2": float(np.mean((j1 - j2) / j2) * 100),
            "relative_to_J1": float(np.mean((j1 - j2) / j1) * 100)}


def fig10_curves(table: Mapping, n: int = 400) -> list[dict]:
    """DMF of S1 and S2 at each row's optimum over the paper's band, for Fig. 10.

    Parameters
    ----------
    table : dict
        ``Table2Result.to_dict()``.
    n : int
        Points of each curve.

    Returns
    -------
    list of dict
        ``{"k2" [N/m], "f_hz" [Hz], "dmf1", "dmf2" [-]}`` per row.
    """
    v = defaults.vehicle()
    f_hz = frequency_grid(*defaults.band(), n)
    curves = []
    for r in table["rows"]:
        num1, den1 = quarter_car_polynomials(v["m1"], v["m2"], v["k1"], r["k2"], r["c1"], 0.0)
        num2, den2 = quarter_car_polynomials(v["m1"], v["m2"], v["k1"], r["k2"], r["c2"], r["b2"])
        curves.append({"k2": r["k2"], "f_hz": f_hz,
                       "dmf1": frequency_response(num1, den1, f_hz).dmf,
                       "dmf2": frequency_response(num2, den2, f_hz).dmf})
    return curves


#: How many points a custom sweep may have: each takes about 0.1 s.
SWEEP_MAX_POINTS = 60


def sweep_values(param: str, start: object, stop: object, n: object) -> list[float]:
    """The values of a custom sweep [SI units], or InerterLabError naming the bad field.

    Parameters
    ----------
    param : {"k2", "m1", "m2", "k1"}
    start, stop : float
        First and last value [N/m or kg]; both > 0.
    n : int
        Number of points, 2 to ``SWEEP_MAX_POINTS``.
    """
    if param not in SWEEP_PARAMS:
        raise InerterLabError(f"cannot sweep {param!r}; choose one of {', '.join(SWEEP_PARAMS)}")
    numbers = []
    for what, value in (("start", start), ("stop", stop)):
        if value is None or value == "":
            raise InerterLabError(f"the sweep's {what} is empty: type a number")
        number = float(value)
        if not np.isfinite(number) or number <= 0:
            raise InerterLabError(f"the sweep's {what} must be a positive number, got {value!r}")
        numbers.append(number)
    if numbers[0] == numbers[1]:
        raise InerterLabError("the sweep's start and stop are equal: give a range")
    if n is None or not float(n).is_integer() or not 2 <= int(n) <= SWEEP_MAX_POINTS:
        raise InerterLabError(f"the sweep needs 2 to {SWEEP_MAX_POINTS} points, got {n!r}")
    return [float(x) for x in np.linspace(numbers[0], numbers[1], int(n))]


def describe_sweep(question: Mapping) -> str:
    """A sweep's question in a few words: ``"k2 from 20000 to 150000 N/m, 12 points"``."""
    unit = "kg" if question["param"].startswith("m") else "N/m"
    return f"{question['param']} from {question['start']:g} to {question['stop']:g} {unit}, {question['n']} points"


def sweep_frame(result: Mapping) -> pd.DataFrame:
    """A custom sweep's optima, one row a value of the swept parameter."""
    param = result["param"]
    records = [
        {param: value, "S1 c [N*s/m]": s1["c"], "J of S1 [-]": s1["J"], "S2 c [N*s/m]": s2["c"],
         "S2 m_i [kg]": s2["b"], "J of S2 [-]": s2["J"],
         "(J of S1 - J of S2)/J of S2 [%]": improvement_pct(s1["J"], s2["J"], s2["J"]), "(J of S1 - J of S2)/J of S1 [%]": improvement_pct(s1["J"], s2["J"])}
        for value, s1, s2 in zip(result["values"], result["S1"], result["S2"])
    ]
    return pd.DataFrame.from_records(records)
