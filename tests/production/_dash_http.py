"""Callback requests as Dash's renderer posts them to ``/_dash-update-component``, built from
``/_dash-dependencies`` so a test talks to a running server the way a browser does."""

from __future__ import annotations

import json

import requests


def dependencies(url: str) -> list[dict]:
    """The callbacks the server at ``url`` declares."""
    response = requests.get(f"{url}/_dash-dependencies", timeout=10)
    response.raise_for_status()
    return response.json()


def find(deps: list[dict], output: str) -> dict:
    """The callback whose output includes ``"<id>.<property>"``."""
    for dep in deps:
        if output in dep["output"].strip(".").split("..."):
            return dep
    raise AssertionError(f"no callback outputs {output}")


def _id(raw: str) -> object:
    return json.loads(raw) if raw.startswith("{") else raw


def body(dep: dict, values: dict[str, object], changed: str, expand: dict[str, list] | None = None) -> dict:
    """The request body of ``dep`` with input/state values keyed ``"<id>.<property>"``.

    ``expand`` maps a pattern-matching id (as the dependencies print it) to the concrete ids it
    matches; their values are keyed by the concrete id's JSON, sorted.
    """
    expand = expand or {}

    def item(raw_id: str, prop: str, with_value: bool):
        if raw_id in expand:
            out = []
            for concrete in expand[raw_id]:
                entry = {"id": concrete, "property": prop}
                if with_value:
                    entry["value"] = values.get(f"{json.dumps(concrete, sort_keys=True, separators=(',', ':'))}.{prop}")
                out.append(entry)
            return out
        entry = {"id": _id(raw_id), "property": prop}
        if with_value:
            entry["value"] = values.get(f"{raw_id}.{prop}")
        return entry

    outputs = []
    for part in dep["output"].strip(".").split("..."):
        component, prop = part.rsplit(".", 1)
        outputs.append(item(component, prop, False))
    return {
        "output": dep["output"],
        "outputs": outputs if len(outputs) > 1 or dep["output"].startswith("..") else outputs[0],
        "inputs": [item(i["id"], i["property"], True) for i in dep["inputs"]],
        "changedPropIds": [changed],
        "state": [item(s["id"], s["property"], True) for s in dep["state"]],
    }
