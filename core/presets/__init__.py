"""Presets as data: the paper's S1, S2 and common inerter struts, one JSON file each.

A preset file is a network description (see :func:`core.network.network_from_dict`) plus
``id``, ``title``, ``description``, ``reference`` and ``free``: the branches a user may mark free
for the optimiser, each with its search bounds ``[low, high]`` in the branch's units. Adding a
preset is adding a file here; no code changes.

Branch letters follow the paper (A k2, B c, C m2, D m1, E k1, F the source, G the inerter) so that
``--free B,G`` means the same thing in every preset; an extra spring is H, an extra joint node 4.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from core.errors import InerterLabError
from core.network import Network, build_from, read_document

PRESET_DIR = Path(__file__).resolve().parent


@dataclass(frozen=True)
class Preset:
    """A named network with the parameters a user may optimise.

    Attributes
    ----------
    id : str
        File stem, e.g. ``"s2"``.
    title, description, reference : str
        For lists and pages.
    network : Network
        The network at its starting values.
    free : dict
        ``{branch name: (low, high)}`` bounds of the parameters that may be marked free, in the
        branch's units ([N/m], [N*s/m], [kg]).
    """

    id: str
    title: str
    network: Network
    free: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    description: str = ""
    reference: str = ""

    @classmethod
    def from_dict(cls, data: Mapping, id: str = "") -> Preset:
        """A preset from its JSON document; ``free`` is optional (empty)."""
        network = Network.from_dict(data)
        free = parse_free(data.get("free", {}), network)
        return cls(
            id=str(data.get("id", id)),
            title=str(data.get("title", id)),
            network=Network(network.branches, network.output, str(data.get("id", id))),
            free=free,
            description=str(data.get("description", "")),
            reference=str(data.get("reference", "")),
        )

    def to_dict(self) -> dict:
        """The preset's JSON document (the same form as its file)."""
        out = {"id": self.id, "title": self.title, "description": self.description,
               "reference": self.reference}
        net = self.network.to_dict()
        net.pop("name", None)
        out.update(net)
        out["free"] = {name: list(bounds) for name, bounds in self.free.items()}
        return out


def parse_free(free: object, network: Network) -> dict[str, tuple[float, float]]:
    """Check a ``free`` mapping ``{branch: [low, high]}`` against ``network``.

    Parameters
    ----------
    free : object
        The decoded ``free`` entry of a preset or network file.
    network : Network
        Whose branches the names must be.

    Returns
    -------
    dict
        ``{name: (low, high)}`` with 0 <= low <= high, finite, in the branch's units.

    Raises
    ------
    InerterLabError
        With ``field`` ``"free.<name>"`` for the entry at fault.
    """
    if not isinstance(free, Mapping):
        raise InerterLabError("'free' must be an object {branch name: [low, high]}")
    names = {b.name: b for b in network.branches}
    out = {}
    for name, bounds in free.items():
        if name not in names:
            raise InerterLabError(f"'free' names branch {name!r}, which the network lacks; use one of "
                                  f"{sorted(names)}", field=f"free.{name}")
        if names[name].element == "source":
            raise InerterLabError(f"'free' names the source {name!r}; a source has no value to optimise",
                                  field=f"free.{name}")
        if (
            not isinstance(bounds, (list, tuple))
            or len(bounds) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in bounds)
        ):
            raise InerterLabError(f"'free' bounds of {name!r} must be two finite numbers [low, high], got {bounds!r}",
                                  field=f"free.{name}")
        low, high = float(bounds[0]), float(bounds[1])
        if not 0 <= low <= high:
            raise InerterLabError(f"'free' bounds of {name!r} must satisfy 0 <= low <= high, got [{low}, {high}]",
                                  field=f"free.{name}")
        out[name] = (low, high)
    return out


def preset_ids() -> tuple[str, ...]:
    """Ids of the stored presets, S1 and S2 first, the rest alphabetical."""
    stems = sorted(p.stem for p in PRESET_DIR.glob("*.json"))
    return tuple(sorted(stems, key=lambda s: (s not in ("s1", "s2"), s)))


def preset_path(preset_id: str) -> Path:
    """The JSON file of a preset."""
    path = PRESET_DIR / f"{preset_id}.json"
    if preset_id not in preset_ids():
        raise InerterLabError(f"unknown preset {preset_id!r}; use one of {', '.join(preset_ids())}")
    return path


def load_preset(preset_id: str) -> Preset:
    """The preset ``preset_id`` (e.g. ``"s2"``, ``"series_inerter_damper"``).

    Parameters
    ----------
    preset_id : str
        One of :func:`preset_ids`.

    Returns
    -------
    Preset
    """
    path = preset_path(preset_id)
    return build_from(read_document(path), f"preset file {path.name}",
                      lambda data: Preset.from_dict(data, id=preset_id))


def presets() -> tuple[Preset, ...]:
    """All stored presets in :func:`preset_ids` order."""
    return tuple(load_preset(i) for i in preset_ids())


def load_preset_file(path: str | os.PathLike) -> Preset:
    """A preset (a network with its ``free`` bounds) from any network JSON file.

    A plain network file without ``free`` gives a preset with none.

    Parameters
    ----------
    path : str or path-like
        The file.
    """
    return build_from(read_document(path), str(path), lambda data: Preset.from_dict(data, id=Path(path).stem))
