"""Reading and writing networks: the JSON description (docs/networks.md) to a Network and back.

One path reads a network: a file (:func:`read_document`) or text (:func:`decode_json`) is decoded,
and the document goes through :func:`network_from_dict` (``Network.from_dict``), which checks its
shape and builds the Network (the Network checks its physics); :func:`build_from` names the source
in any error. :func:`load_network` and :func:`network_from_json` are those steps in one call; a
preset file takes the same path with its own builder. Writing is ``Network.to_dict()``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TypeVar

from core.errors import InerterLabError
from core.network.model import ELEMENT_UNITS, ELEMENTS, Branch, Network, branch_field

T = TypeVar("T")


def _branch(index: int, item: object) -> Branch:
    """Branch number ``index`` of a description, its keys checked (the Network checks the rest)."""
    if not isinstance(item, Mapping):
        raise InerterLabError(f"branch #{index + 1} must be an object with name, element, nodes",
                              field=f"branches[{index}]")
    missing = [key for key in ("name", "element", "nodes") if key not in item]
    if missing:
        raise InerterLabError(f"branch #{index + 1} lacks {missing}", field=branch_field(index, missing[0]))
    label = item["name"]
    if not isinstance(label, str) or not label.strip():
        raise InerterLabError(f"branch #{index + 1}: 'name' must be a non-empty string, got {label!r}",
                              field=branch_field(index, "name"))
    element = item["element"]
    if element not in ELEMENTS:
        raise InerterLabError(f"branch {label!r}: unknown element {element!r}; use one of {', '.join(ELEMENTS)}",
                              field=branch_field(index, "element"))
    if element != "source" and "value" not in item:
        raise InerterLabError(f"branch {label!r} lacks a 'value' [{ELEMENT_UNITS[element]}]",
                              field=branch_field(index, "value"))
    nodes = item["nodes"]
    if not isinstance(nodes, (list, tuple)) or len(nodes) != 2:
        raise InerterLabError(f"branch {label!r}: 'nodes' must be a list of two integers, got {nodes!r}",
                              field=branch_field(index, "nodes"))
    return Branch(name=label, element=element, nodes=(nodes[0], nodes[1]),
                  value=item.get("value", 0.0) if element != "source" else 0.0,
                  symbol=str(item.get("symbol", "")))


def network_from_dict(data: object, name: str = "") -> Network:
    """A network from its decoded JSON description (the contract other tools read and write).

    ``{"input": 1, "output": 3, "branches": [{"name": "A", "element": "spring", "value": 50000,
    "nodes": [2, 3]}, {"name": "F", "element": "source", "nodes": [0, 1]}, ...]}``; values in
    [N/m] (spring), [N*s/m] (damper), [kg] (inerter, mass). Keys other than these (a preset's
    ``title``, ``free`` ...) are ignored.

    Parameters
    ----------
    data : mapping
        The decoded JSON document.
    name : str
        A name for messages and legends; defaults to ``data["name"]`` when present.

    Returns
    -------
    Network

    Raises
    ------
    InerterLabError
        For anything the description gets wrong, naming the branch or key and the fix; ``field``
        is the key (``"output"``) or branch entry (``"branches[1].value"``, 0-based) at fault.
    """
    if not isinstance(data, Mapping):
        raise InerterLabError(
            f"a network description must be a JSON object with 'input', 'output' and 'branches', "
            f"got {type(data).__name__}"
        )
    missing = [key for key in ("input", "output", "branches") if key not in data]
    if missing:
        raise InerterLabError(
            f"the network description lacks {missing}; it needs 'input' (the source's node), "
            "'output' (the response node) and 'branches'",
            field=missing[0],
        )
    for key in ("input", "output"):
        value = data[key]
        if isinstance(value, bool) or not isinstance(value, int):
            raise InerterLabError(f"'{key}' must be a node number (an integer), got {value!r}", field=key)
    items = data["branches"]
    if not isinstance(items, list) or not items:
        raise InerterLabError("'branches' must be a non-empty list of branch objects", field="branches")
    network = Network(tuple(_branch(i, item) for i, item in enumerate(items)), data["output"],
                      name or str(data.get("name", "")))
    if data["input"] != network.input:
        source = next(b for b in network.branches if b.element == "source")
        raise InerterLabError(
            f"'input' is node {data['input']} but the source {source.name!r} drives node "
            f"{network.input} (nodes {list(source.nodes)}); make them agree",
            field="input",
        )
    return network


def decode_json(text: str | bytes, source: str = "the network JSON") -> object:
    """Decode JSON text, or raise InerterLabError naming ``source``, the line and the column.

    Parameters
    ----------
    text : str or bytes
        The document (bytes must be UTF-8).
    source : str
        What the text is (a file name), for messages.
    """
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise InerterLabError(f"{source} is not UTF-8 text ({exc.reason}); save it as UTF-8 JSON") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InerterLabError(
            f"{source} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}; "
            "fix the syntax (a network is an object with 'input', 'output' and 'branches')"
        ) from None


def read_document(path: str | os.PathLike) -> object:
    """The decoded JSON document in the file ``path`` (a network or preset file; messages name it).

    Parameters
    ----------
    path : str or path-like
        The file.
    """
    path = Path(path)
    try:
        text = path.read_bytes()
    except FileNotFoundError:
        raise InerterLabError(f"network file {str(path)!r} does not exist; check the path") from None
    except OSError as exc:
        raise InerterLabError(f"cannot read network file {str(path)!r}: {exc.strerror}") from None
    return decode_json(text, source=str(path))


def build_from(data: object, source: str, build: Callable[[object], T]) -> T:
    """``build(data)``, an error's message prefixed by where the document came from (its field kept).

    Parameters
    ----------
    data : object
        A decoded document (:func:`decode_json`, :func:`read_document`).
    source : str
        Its file name or what it is, for messages.
    build : callable
        :func:`network_from_dict`, or a reader of a richer document (a preset).
    """
    try:
        return build(data)
    except InerterLabError as exc:
        raise InerterLabError(f"{source}: {exc}", field=exc.field) from None


def network_from_json(text: str | bytes, source: str = "the network JSON") -> Network:
    """A network from JSON text (see :func:`network_from_dict`).

    Parameters
    ----------
    text : str or bytes
        The JSON document.
    source : str
        What the text is (a file name), for messages.

    Raises
    ------
    InerterLabError
        When the text is not JSON (with line and column) or not a valid network.
    """
    return build_from(decode_json(text, source), source, network_from_dict)


def load_network(path: str | os.PathLike) -> Network:
    """A network from a JSON file (see :func:`network_from_dict`).

    Parameters
    ----------
    path : str or path-like
        The file.
    """
    return build_from(read_document(path), str(path), network_from_dict)
