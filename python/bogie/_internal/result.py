"""The result protocol: what every result of the library can do.

A result is a frozen dataclass that also derives from :class:`Result`. It then has

- ``to_dict()`` / ``from_dict(data)``: every field, JSON-ready, and back (arrays, tuples and
  nested results restored from the field annotations);
- ``save(folder)`` / ``load(folder)``: its JSON file (``FILE``, with ``kind`` and
  ``schema_version``, written atomically), the files a class adds (:meth:`Result.write_files`:
  CSV tables, ...) and its figure (``FIGURE``, when it has one); ``load`` refuses a file of another
  kind or version;
- ``plot(ax=None)``: one figure, drawn on the axes given or on new ones; returns the figure;
- ``_repr_html_()``: a small table (:meth:`Result.rows`) and the figure, for Jupyter.

The figure is drawn only when asked for: computing never imports matplotlib.
"""

from __future__ import annotations

import base64
import dataclasses
import html
import io
import json
import types
import typing
from pathlib import Path
from typing import Any, ClassVar, Sequence

import numpy as np

from bogie._internal.atomic import save_figure, write_atomically
from bogie._internal.jsonio import dumps, plain

KIND_KEY, VERSION_KEY = "kind", "schema_version"


def unsaved(default: Any = ()) -> Any:
    """A dataclass field that :meth:`Result.to_dict` leaves out (``default`` after ``load``)."""
    return dataclasses.field(default=default, metadata={"saved": False}, compare=False, repr=False)


class Result:
    """Mixin of the library's result dataclasses (see the module's documentation)."""

    #: The result's JSON file inside a folder (``save``/``load``).
    FILE: ClassVar[str] = "result.json"
    #: The result's figure inside a folder (``None``: it has none).
    FIGURE: ClassVar[str | None] = None
    FIGURE_DPI: ClassVar[int] = 110
    #: The layout of the JSON file; bump it when a field changes meaning or shape.
    SCHEMA_VERSION: ClassVar[int] = 1
    #: Fields of complex numbers (arrays): saved as [re, im] pairs (:func:`complex_pairs`).
    COMPLEX: ClassVar[tuple[str, ...]] = ()

    def to_dict(self) -> dict[str, Any]:
        """Every saved field, JSON-ready (nested results by their own ``to_dict``). A field declared
        with :func:`unsaved` is left out (data kept in other files, such as the CSV tables)."""
        return {f.name: complex_pairs(getattr(self, f.name)) if f.name in self.COMPLEX else _plain(getattr(self, f.name))
                for f in dataclasses.fields(self) if f.metadata.get("saved", True)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]):
        """The result of :meth:`to_dict` (keys that are not fields, such as the schema, are ignored)."""
        hints = typing.get_type_hints(cls)
        names = {f.name for f in dataclasses.fields(cls)}
        data = {**data, **{name: from_pairs(data[name]) for name in cls.COMPLEX if name in data}}
        return cls(**{name: _restore(hints[name], value) for name, value in data.items() if name in names})

    def to_json(self) -> str:
        """The JSON text of ``save``: kind, schema version and every field."""
        return dumps({KIND_KEY: type(self).__name__, VERSION_KEY: self.SCHEMA_VERSION, **self.to_dict()}, indent=1)

    def file_name(self) -> str:
        """The JSON file's name (``FILE``; a class whose name depends on its data overrides this)."""
        return self.FILE

    def figure_name(self) -> str | None:
        """The figure's file name (``FIGURE``), or None."""
        return self.FIGURE

    def save(self, folder: str | Path) -> Path:
        """Write the JSON file, the class's other files and the figure into ``folder`` (made if
        missing); every file atomically. Returns the JSON file's path."""
        folder = Path(folder)
        text = self.to_json()  # refused (NaN) before any folder is made
        folder.mkdir(parents=True, exist_ok=True)
        write_atomically(folder / self.file_name(), text)
        self.write_files(folder)
        if self.figure_name() is not None:
            self.save_figure(folder / self.figure_name())
        return folder / self.file_name()

    def write_files(self, folder: Path) -> None:
        """Files besides the JSON one (CSV tables, ...); none by default."""

    def save_figure(self, path: str | Path) -> None:
        """The figure of :meth:`plot` as an image (PNG unless the suffix says otherwise), atomically."""
        import matplotlib.pyplot as plt

        figure = self.plot()
        try:
            save_figure(figure, path, dpi=self.FIGURE_DPI)
        finally:
            plt.close(figure)

    @classmethod
    def load(cls, folder: str | Path, name: str | None = None):
        """The result saved in ``folder`` (in its file ``name``, default ``FILE``); ``ValueError``
        when the file is of another kind or schema version."""
        return cls.from_dict(read_json(Path(folder) / (name or cls.FILE), cls))

    def plot(self, ax=None):
        """The result's figure (on ``ax`` when given); returns the figure."""
        raise NotImplementedError(f"{type(self).__name__} has no figure")

    def rows(self) -> list[tuple[str, str]]:
        """(name, value) lines of the table shown in Jupyter."""
        return [(f.name, _short(getattr(self, f.name))) for f in dataclasses.fields(self)]

    def _repr_html_(self) -> str:
        cells = "".join(f"<tr><th style='text-align:left'>{html.escape(name)}</th><td>{html.escape(value)}</td></tr>"
                        for name, value in self.rows())
        page = f"<b>{html.escape(type(self).__name__)}</b><table>{cells}</table>"
        if self.figure_name() is not None:
            page += f"<img src='data:image/png;base64,{figure_png(self)}'/>"
        return page


def read_json(path: Path, cls: type) -> dict[str, Any]:
    """The JSON object of ``path``, checked to be a ``cls`` of its schema version."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except ValueError as error:
        raise ValueError(f"{path} is not JSON ({error})") from None
    if not isinstance(data, dict) or data.get(KIND_KEY) != cls.__name__:
        raise ValueError(f"{path} does not hold a {cls.__name__} (kind {data.get(KIND_KEY) if isinstance(data, dict) else None!r})")
    if data.get(VERSION_KEY) != cls.SCHEMA_VERSION:
        raise ValueError(f"{path} has schema version {data.get(VERSION_KEY)}, this bogie reads {cls.SCHEMA_VERSION}: "
                         "rerun the study to write it anew")
    return data


def complex_pairs(values) -> list:
    """Complex numbers (any nesting of arrays) as [re, im] pairs: JSON has no complex numbers."""
    array = np.asarray(values)
    return np.stack([array.real, array.imag], axis=-1).tolist()


def from_pairs(pairs) -> np.ndarray:
    """The complex array of :func:`complex_pairs` (an empty list: an empty array)."""
    array = np.asarray(pairs, dtype=float)
    if array.size == 0:
        return np.zeros(array.shape[:-1] if array.ndim > 1 else (0,), dtype=complex)
    return array[..., 0] + 1j * array[..., 1]


def figure_png(result: Result) -> str:
    """The result's figure as base64 PNG text."""
    import matplotlib.pyplot as plt

    figure = result.plot()
    buffer = io.BytesIO()
    try:
        figure.savefig(buffer, format="png", dpi=80)
    finally:
        plt.close(figure)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def new_axes(ax, rows: int = 1, columns: int = 1, size: tuple[float, float] = (6.0, 4.5)):
    """``(figure, axes)``: the axes given (one, or a sequence), else new ones (an array of ``rows x
    columns``, ``size`` per panel). The one rule of every ``plot(ax=None)``."""
    import matplotlib.pyplot as plt

    if ax is None:
        figure, axes = plt.subplots(rows, columns, figsize=(size[0] * columns, size[1] * rows), squeeze=False)
        return figure, axes
    axes = np.atleast_2d(np.asarray(ax, dtype=object)) if isinstance(ax, (list, tuple, np.ndarray)) else np.array([[ax]])
    if axes.size < rows * columns:
        raise ValueError(f"this figure has {rows * columns} panels, got {axes.size} axes")
    return axes.flat[0].figure, axes.reshape(-1)[: rows * columns].reshape(rows, columns)


def _plain(value: Any) -> Any:
    if callable(getattr(value, "to_dict", None)) and not isinstance(value, type):
        return value.to_dict()  # a result, or a value object that knows its JSON form
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    return plain(value)


def _restore(hint: Any, value: Any) -> Any:
    """``value`` (from JSON) as the annotated type: arrays, tuples, nested results and dataclasses."""
    if value is None:
        return None
    origin, arguments = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        options = [a for a in arguments if a is not type(None)]
        return _restore(options[0], value) if len(options) == 1 else value
    if hint is np.ndarray:
        return np.asarray(value)
    if origin is dict:
        return {k: _restore(arguments[1], v) for k, v in value.items()} if arguments else dict(value)
    if origin is tuple:
        element = arguments[0] if arguments else Any
        return tuple(_restore(element, v) for v in value)
    if isinstance(hint, type) and callable(getattr(hint, "from_dict", None)):
        return hint.from_dict(value)
    if isinstance(hint, type) and dataclasses.is_dataclass(hint):
        fields = typing.get_type_hints(hint)
        return hint(**{k: _restore(fields[k], v) for k, v in value.items() if k in fields})
    return value


def _short(value: Any) -> str:
    """A cell of the Jupyter table: numbers short, arrays by shape."""
    if isinstance(value, np.ndarray):
        return f"array {value.shape}" if value.size > 6 else np.array2string(value, precision=4)
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, Sequence) and not isinstance(value, str) and len(value) > 6:
        return f"{len(value)} items"
    return str(value)
