"""Reading a user's TOML file: one clear line for every way it can fail."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib


def read_toml(path: str | Path, what: str) -> dict[str, Any]:
    """The tables of the TOML file ``path``; ``ValueError`` naming ``what`` (``"parameter file"``)
    and the file when it is missing, a folder, unreadable, not UTF-8 or not TOML."""
    path = Path(path)
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"{what} {path} does not exist") from None
    except IsADirectoryError:
        raise ValueError(f"{what} {path} is a folder, not a TOML file") from None
    except PermissionError:
        raise ValueError(f"{what} {path} cannot be read (permission denied)") from None
    except UnicodeDecodeError as error:
        raise ValueError(f"{what} {path} is not UTF-8 text (byte {error.start}): save it as UTF-8 TOML") from None
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"{what} {path}: {error}") from None
