"""What every page's link shares (pure; no Dash): the query's values checked once, and the ``network``.

A link's query arrives as ``layout(**query)``: Dash gives a key once as a string and a repeated key as
a list. :func:`link_query` keeps the keys given once, as strings of a sane length, and names the
others, so that a page's own reading sees one string per key and its alert says what was refused.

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


#: Longest ``network`` a link may carry [characters]. A catalogue network of five elements is about
#: 600 characters of base64; a hand-built network of fifty branches about 5,000.
MAX_LINK_VALUE = 20_000
#: Longest value of any other key [characters]: a number or a choice.
MAX_LINK_WORD = 100
#: Deepest nesting of a linked network's JSON: a network's own is 4 (the object, its branches, a
#: branch, the branch's nodes).
MAX_NETWORK_DEPTH = 8


def quoted(value: object, limit: int = 40) -> str:
    """``value`` quoted for a message, cut to ``limit`` characters (a crafted link may be huge)."""
    text = str(value)
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"… ({len(text):,} characters)"


def link_query(query: Mapping[str, object]) -> tuple[dict[str, str], list[str]]:
    """The keys of a link given once, as strings, and a message for each key refused.

    A key given twice (``?height=0.05&height=0.1``: Dash passes a list) is refused rather than read
    one way: the page uses its default there and says so; so is a ``network`` longer than
    :data:`MAX_LINK_VALUE` or another value longer than :data:`MAX_LINK_WORD`.

    Returns
    -------
    values : dict
        ``{key: value}`` of the keys kept.
    problems : list of str
        One ``"link: ..."`` message for each key refused, naming it.
    """
    values, problems = {}, []
    for key, value in query.items():
        name = quoted(key)
        limit = MAX_LINK_VALUE if key == "network" else MAX_LINK_WORD
        if isinstance(value, (list, tuple)):
            given = ", ".join(quoted(v, 20) for v in value[:4]) + (", …" if len(value) > 4 else "")
            problems.append(f"link: {name} is given {len(value)} times ({given}); a link gives each value once, "
                            "so none of them is used and the default stands")
        elif len(str(key)) > MAX_LINK_WORD or len(str(value)) > limit:
            problems.append(f"link: {name} is {len(str(value)):,} characters long, more than the "
                            f"{limit:,} it may have; it is not used and the default stands")
        else:
            values[str(key)] = "" if value is None else str(value)
    return values, problems


def _depth(data: object, limit: int) -> int:
    """How deeply ``data``'s lists and objects nest, counted no further than ``limit + 1``."""
    level, frontier = 0, [data]
    while frontier and level <= limit:
        children = []
        for item in frontier:
            children.extend(item.values() if isinstance(item, dict) else item if isinstance(item, list) else ())
        level, frontier = level + 1, [c for c in children if isinstance(c, (dict, list))]
    return level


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
    value = str(value)
    if len(value) > MAX_LINK_VALUE:
        raise InerterLabError(f"the link's network is {len(value):,} characters long, more than the "
                              f"{MAX_LINK_VALUE:,} a link may carry", field="network")
    too_deep = False
    try:
        data = json.loads(base64.urlsafe_b64decode(value + "=" * (-len(value) % 4)).decode("utf-8"))
    except RecursionError:  # json's decoder recurses once a bracket: 3,000 '[' exhaust the stack
        too_deep = True
    except (binascii.Error, UnicodeDecodeError, json.JSONDecodeError, ValueError):
        raise InerterLabError("the link's network is not URL-safe base64 of a network's JSON", field="network") from None
    if too_deep or _depth(data, MAX_NETWORK_DEPTH) > MAX_NETWORK_DEPTH:
        raise InerterLabError(f"the link's network nests deeper than a network's JSON does ({MAX_NETWORK_DEPTH} "
                              "levels of lists and objects)", field="network")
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
