"""Files written whole or not at all, and folders that are the package's own.

:func:`write_atomically` writes a fresh hidden sibling file, syncs it to disk and moves it over the
target in one step, then syncs the folder: a kill or a power cut at any moment leaves either the
previous version or the new one, never a mix. The move replaces a symbolic link planted at the
target (the link goes, its target is untouched), and the sibling is created new
(``O_CREAT | O_EXCL | O_NOFOLLOW``), never opened through a link. A kill mid-write can leave the
hidden ``.NAME.XXXXXXXX.partial`` file; it is never read and may be deleted.
"""

from __future__ import annotations

import contextlib
import csv
import io
import os
import secrets
from pathlib import Path
from typing import Mapping, Sequence

#: Open flags: never through a symbolic link, not inherited by programs started later.
NO_LINK = getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
#: Flags of a file that must be new: not an existing file, not through a symbolic link.
NEW_FILE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | NO_LINK


def write_atomically(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` (text as UTF-8) to ``path``: all of it or, after a crash, the previous file."""
    path = Path(path)
    partial = path.with_name(f".{path.name}.{secrets.token_hex(4)}.partial")
    try:
        handle = os.open(partial, NEW_FILE, 0o666)
    except OSError as error:  # name the file the caller asked for, not the hidden sibling
        raise type(error)(error.errno, error.strerror, str(path)) from None
    try:
        with open(handle, "wb") as stream:
            stream.write(data.encode("utf-8") if isinstance(data, str) else data)
            stream.flush()
            os.fsync(stream.fileno())  # the data is on disk before the name points to it
        os.replace(partial, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(partial)
        raise
    sync_folder(path.parent)


def write_csv(path: str | Path, rows: Sequence[Mapping], fieldnames: Sequence[str]) -> None:
    """Rows (mappings; keys beyond ``fieldnames`` ignored) as CSV at ``path``, atomically."""
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(fieldnames), extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_atomically(path, text.getvalue())


def sync_folder(folder: str | Path) -> None:
    """Make a rename or a new file in ``folder`` durable (a no-op where folders cannot be synced)."""
    with contextlib.suppress(OSError):  # some file systems refuse to open or sync a folder
        handle = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(handle)
        finally:
            os.close(handle)


def save_figure(figure, path: str | Path, **options) -> None:
    """``figure.savefig(path, **options)``, written atomically (the format from the suffix)."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format=Path(path).suffix.lstrip(".") or "png", **options)
    write_atomically(path, buffer.getvalue())


def own_folder(folder: str | Path, create: bool = True) -> Path:
    """``folder``, created (with its parents) unless it exists or ``create`` is false;
    ``ValueError`` if it is a symbolic link.

    For the folders a command owns (``bogie reproduce``'s output, ``steps/``, a step's folder): the
    package never makes links, so a link there was planted and would send the results elsewhere."""
    folder = Path(folder)
    if create and not folder.is_symlink():
        folder.mkdir(parents=True, exist_ok=True)
    refuse_link(folder, "folder")  # after mkdir too, which accepts a link to a folder
    return folder


def refuse_link(path: str | Path, what: str) -> None:
    """``ValueError`` naming ``path`` (a ``what``: folder, store, ...) if it is a symbolic link."""
    if Path(path).is_symlink():
        raise ValueError(f"{what} {path} is a symbolic link; bogie does not write through links: "
                         "remove the link, or give the path it points to")
