"""One command at a time per output: a lock file held while a command writes a folder or a store.

The lock file (``.bogie.lock`` in a folder, ``<store>.lock`` next to a sweep store) records the
owner's pid, host and command line; the kernel's lock on it (``flock``) decides who holds it, so a
lock whose owner died (even by SIGKILL, even with its pid reused since) is free again at once
(processes forked while it is held share it until they end: a sweep's workers end with it). A
second copy of a command is refused with :class:`FolderInUseError`, which names the folder, the
pid and the command of the owner. A lock file left by a dead owner is taken over with a
:class:`StaleLockWarning`. The lock does not wait: it is taken or refused.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shlex
import socket
import sys
import warnings
from pathlib import Path
from typing import Any, Iterator

from bogie._internal.atomic import NO_LINK, refuse_link

#: The lock file of a folder owned by a command.
LOCK_NAME = ".bogie.lock"
_OPEN = os.O_RDWR | os.O_CREAT | NO_LINK


class FolderInUseError(ValueError):
    """Another running process holds the lock of the folder (or store) asked for."""


class StaleLockWarning(UserWarning):
    """A lock file left by a process that ended without removing it was taken over."""


@contextlib.contextmanager
def folder_lock(folder: str | Path, purpose: str, name: str = LOCK_NAME) -> Iterator[Path]:
    """Hold the lock file ``folder / name`` for the duration of the block (``purpose`` says what
    for, e.g. ``"sweep store fig5_store.jsonl"``); the file is removed on exit.

    Raises :class:`FolderInUseError` if another process holds it, ``ValueError`` if the lock file
    is a symbolic link. Creates ``folder`` if needed."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    handle = _acquire(path, purpose)
    try:
        yield path
    finally:
        with contextlib.suppress(OSError):  # removed by hand meanwhile: nothing to remove
            if _same_file(path, handle):
                os.unlink(path)
        os.close(handle)


def _acquire(path: Path, purpose: str) -> int:
    """Open and lock ``path``, write this process's record into it; returns the open file."""
    refuse_link(path, "lock file")
    while True:
        handle = os.open(path, _OPEN, 0o644)
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = _owner(handle)
            os.close(handle)
            raise FolderInUseError(
                f"{path.parent} is in use by pid {owner.get('pid', '?')} on {owner.get('host', '?')}: "
                f"{owner.get('command', 'a bogie command')} ({owner.get('purpose', 'starting')}); "
                "wait until it ends, or use another output folder") from None
        if _same_file(path, handle):
            break
        os.close(handle)  # the owner removed the file between our open and lock: open the new one
    if os.fstat(handle).st_size:  # a record without its owner: the owner died holding the lock
        previous = _owner(handle)
        warnings.warn(f"took over the lock {path} left by pid {previous.get('pid', '?')} on "
                      f"{previous.get('host', '?')} ({previous.get('command', '?')}), which ended without "
                      "removing it", StaleLockWarning, stacklevel=2)
    record = {"pid": os.getpid(), "host": socket.gethostname(), "command": _command_line(), "purpose": purpose}
    os.ftruncate(handle, 0)
    os.pwrite(handle, json.dumps(record).encode("utf-8"), 0)
    os.fsync(handle)
    return handle


def _owner(handle: int) -> dict[str, Any]:
    """The record in a lock file; empty if there is none yet or it cannot be read."""
    try:
        record = json.loads(os.pread(handle, 1 << 16, 0).decode("utf-8"))
    except ValueError:
        return {}
    return record if isinstance(record, dict) else {}


def _same_file(path: Path, handle: int) -> bool:
    """Whether ``path`` still names the open file ``handle``."""
    try:
        named, opened = os.stat(path, follow_symlinks=False), os.fstat(handle)
    except FileNotFoundError:
        return False
    return (named.st_dev, named.st_ino) == (opened.st_dev, opened.st_ino)


def _command_line() -> str:
    return shlex.join([Path(sys.argv[0]).name if sys.argv and sys.argv[0] else "python", *sys.argv[1:]])
