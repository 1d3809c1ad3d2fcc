"""The ``network`` query parameter shared by the pages' links (pure; no Dash).

A link carries a network as its JSON (docs/networks.md) in URL-safe base64 without padding:
/catalogue writes it (:func:`encode_network`), /ride, /topology and /road read it
(:func:`decode_network`, :func:`linked_network`).
"""

from __future__ import annotations

import base64
import binascii
import json
from collections.abc import Mapping

from core.errors import InerterLabError
from core.network import Network


def encode_network(network: Mapping) -> str:
    """A network's JSON as the ``network`` query parameter: URL-safe base64, no padding."""
    text = json.dumps(network, separators=(",", ":"), sort_keys=True)
    return base64.urlsafe_b64encode(text.encode()).decode("ascii").rstrip("=")


def decode_network(value: str) -> dict:
    """The network JSON of a ``network`` query parameter (:func:`encode_network`'s inverse).

    Raises
    ------
    InerterLabError
        When the text is not URL-safe base64 of a JSON network.
    """
    try:
        text = base64.urlsafe_b64decode(str(value) + "=" * (-len(str(value)) % 4)).decode("utf-8")
        data = json.loads(text)
    except (binascii.Error, UnicodeDecodeError, json.JSONDecodeError, ValueError):
        raise InerterLabError("the link's network is not URL-safe base64 of a network's JSON", field="network") from None
    Network.from_dict(data)  # refuse what the engine would
    return data


def linked_network(value: str) -> Network:
    """The Network of a ``network`` query parameter, checked as far as its transfer function.

    Raises
    ------
    InerterLabError
        When the text does not decode, or the network is invalid (the message names the problem).
    """
    network = Network.from_dict(decode_network(value))
    network.transfer_polynomials()
    return network
