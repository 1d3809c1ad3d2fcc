"""One parameter schema for every model: name, label, unit, physical range, default, slider.

A model lists its parameters once as :class:`Param` records (``core.quarter_car.model.VEHICLE_PARAMS``,
``core.road.spectrum.ROAD_PARAMS``, the devices of ``core.devices.registry``, ...). The CLI makes its flags
from them (``--`` + name with ``_`` as ``-``), a page its sliders and typed boxes, :meth:`Param.check`
validates a value (and names the field in its error), and tests sweep each range to its ends.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from core.errors import InerterLabError


def _exact(value: float) -> str:
    """``value`` as short as ``:g`` writes it where that is exact, else in full (2**32 - 1 is not 4.29497e+09)."""
    return f"{value:g}" if float(f"{value:g}") == value else f"{value:.17g}"


@dataclass(frozen=True)
class Param:
    """One parameter of a model.

    Attributes
    ----------
    name : str
        Key in the parameter dict; the CLI flag is ``--`` + name with ``_`` as ``-``.
    label : str
        Human label with the symbol, e.g. ``"k₂ suspension stiffness"``.
    unit : str
        SI unit as shown (``"kg"``, ``"N/m"``, ``"N·s/m"``, ``"-"``, ...).
    default : float or str
        Default value (a string for a choice).
    minimum : float
        Lower end of the physical range [unit]; exclusive when ``positive``, else inclusive.
    maximum : float
        Upper end of the physical range [unit], inclusive; ``inf`` for none. Values outside the
        physical range are refused: the model's numbers are not reliable there.
    positive : bool
        True: the value must be > ``minimum``; False: >= ``minimum``.
    slider : tuple of float or None
        ``(min, max, step)`` of a slider [unit]; None for a choice or no slider.
    choices : tuple of str
        Allowed values of a choice parameter; empty for a number.
    active_when : tuple of (str, tuple of str)
        The parameter applies only when each named choice has one of the listed values.
    help : str
        One sentence for a tooltip or ``--help``: what the value is.
    """

    name: str
    label: str
    unit: str
    default: float | str
    minimum: float = 0.0
    positive: bool = True
    slider: tuple[float, float, float] | None = None
    choices: tuple[str, ...] = ()
    active_when: tuple[tuple[str, tuple[str, ...]], ...] = ()
    help: str = ""
    maximum: float = math.inf

    @property
    def is_choice(self) -> bool:
        """True for a choice (dropdown) parameter, False for a number."""
        return bool(self.choices)

    @property
    def flag(self) -> str:
        """The CLI flag, ``--`` + name with ``_`` as ``-``."""
        return "--" + self.name.replace("_", "-")

    @property
    def range_text(self) -> str:
        """The physical range as a reader writes it, e.g. ``"> 0"`` or ``"from 1 to 1e+05"``."""
        lo = f"{'>' if self.positive else '>='} {_exact(self.minimum)}"
        if math.isinf(self.maximum):
            return lo
        return f"{lo} and <= {_exact(self.maximum)}"

    def applies(self, values: Mapping[str, object]) -> bool:
        """Whether this parameter is used under the choices in ``values``."""
        return all(values.get(key) in allowed for key, allowed in self.active_when)

    def check(self, value: object) -> float | str:
        """``value`` as a float (or the choice string) if it is allowed, else InerterLabError.

        The error names the parameter in ``field`` and the physical range in its message.
        """
        what = f"{self.name} ({self.help or self.label})" if self.help else f"{self.name} ({self.label})"
        if self.is_choice:
            if value not in self.choices:
                raise InerterLabError(
                    f"{what} must be one of {', '.join(self.choices)}, got {value!r}", field=self.name)
            return str(value)
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise InerterLabError(f"{what} must be a number [{self.unit}], got {value!r}", field=self.name)
        value = float(value)
        if not math.isfinite(value):
            raise InerterLabError(f"{what} must be finite [{self.unit}], got {value}", field=self.name)
        low = value <= self.minimum if self.positive else value < self.minimum
        if low or value > self.maximum:
            raise InerterLabError(
                f"{what} must be {self.range_text} [{self.unit}], got {value:g}", field=self.name)
        return value

    def to_dict(self) -> dict:
        """JSON-ready description (for a page or ``--json`` listings)."""
        return {
            "name": self.name,
            "label": self.label,
            "unit": self.unit,
            "default": self.default,
            "minimum": self.minimum,
            "maximum": None if math.isinf(self.maximum) else self.maximum,
            "positive": self.positive,
            "slider": list(self.slider) if self.slider else None,
            "choices": list(self.choices),
            "active_when": {key: list(allowed) for key, allowed in self.active_when},
            "help": self.help,
        }


def table(params: Iterable[Param]) -> Mapping[str, Param]:
    """A name -> Param mapping in display order (names must be unique)."""
    out = {p.name: p for p in params}
    return out


def check_all(params: Mapping[str, Param], values: Mapping[str, object]) -> dict[str, float | str]:
    """Every value of ``values`` checked against its Param (unknown names are an error)."""
    unknown = sorted(set(values) - set(params))
    if unknown:
        raise InerterLabError(f"unknown parameter(s) {unknown}; known: {', '.join(params)}", field=unknown[0])
    return {name: params[name].check(value) for name, value in values.items()}


def defaults_of(params: Mapping[str, Param] | Iterable[Param]) -> dict[str, float | str]:
    """Every parameter at its default value."""
    items = params.values() if isinstance(params, Mapping) else params
    return {p.name: p.default for p in items}


#: Seeds of the random samples (numpy, scipy's Sobol and differential evolution take 32 bits).
SEED_MAX = 2**32 - 1


def check_seed(seed: object, field: str = "seed") -> int:
    """``seed`` as an int if it is one from 0 to :data:`SEED_MAX`, else InerterLabError naming ``field``."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed <= SEED_MAX:
        raise InerterLabError(f"{field} must be an integer from 0 to {SEED_MAX}, got {seed!r}", field=field)
    return int(seed)
