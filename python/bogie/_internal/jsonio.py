"""JSON text of the package's files: plain lists and numbers, never NaN."""

from __future__ import annotations

import json
from typing import Any

import numpy as np


def plain(value: Any) -> Any:
    """``value`` with arrays, NumPy scalars and tuples turned into JSON's lists and numbers."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    return value


def dumps(data: Any, indent: int | None = 1) -> str:
    """JSON text of ``data`` (arrays and NumPy numbers as in :func:`plain`); ``ValueError`` naming
    the first non-finite number, which JSON cannot hold (the reader would get ``NaN``, not JSON)."""
    data = plain(data)
    where = _non_finite(data, "")
    if where is not None:
        raise ValueError(f"cannot write {where[0] or 'the value'} = {where[1]} to JSON: a result is not finite; "
                         "this is a bug unless an input was out of its range")
    return json.dumps(data, indent=indent, allow_nan=False)


def _non_finite(value: Any, path: str) -> tuple[str, float] | None:
    """(key path, value) of the first NaN or infinity inside ``value``, else None."""
    if isinstance(value, float) and not np.isfinite(value):
        return path, value
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, item in items:
        found = _non_finite(item, f"{path}.{key}" if isinstance(key, str) else f"{path}[{key}]")
        if found is not None:
            return found
    return None
