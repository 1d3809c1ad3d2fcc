"""JSON-ready values: the one conversion every reader of a result uses (CLI, pages, stores, Celery).

Result objects of ``core`` have lossless ``to_dict()`` methods that may hold numpy values and
non-finite floats; :func:`json_ready` makes them plain, and :func:`dumps` writes strict JSON. What a
particular reader shows (the CLI's fixed contracts, a page's table) it picks from the full dict.
"""

from __future__ import annotations

import json
import math
from typing import Any


def json_ready(value: Any) -> Any:
    """``value`` with numpy scalars and arrays made plain, and non-finite floats made ``None``.

    JSON has no Infinity or NaN; an unbounded peak is reported by its own flag, its value as null.
    """
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if hasattr(value, "tolist"):
        return json_ready(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(payload: Any) -> str:
    """The JSON text of a payload (strict: no NaN or Infinity tokens)."""
    return json.dumps(json_ready(payload), allow_nan=False)
