"""JSON files of the studies' result dataclasses."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np

from bogie._atomic import write_atomically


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


class JsonRecord:
    """For result dataclasses: ``to_dict()`` (every field, JSON-ready) and ``save(path)``."""

    def to_dict(self) -> dict[str, Any]:
        return {f.name: plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    def save(self, path: str | Path) -> None:
        write_atomically(path, dumps(self.to_dict(), indent=1))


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
