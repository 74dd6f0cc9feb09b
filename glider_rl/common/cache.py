"""The on-disk cache of derived models (polars, optimal glides): where it is, and writes that never stop the work.

Every entry is named by a content hash of everything its value depends on, so an entry is
either the right answer or absent. A cache that cannot be written (a read-only mount, a path
that is a file, a full disk) costs time, not results: one :class:`CacheWarning` per
process, and the value is kept in this process's memory instead (:func:`remembered`), under
the same content-hashed name, so a worker does not solve it again for every glide.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from glider_rl.common.records import atomic_write

CACHE_ENV = "GLIDER_RL_CACHE"
_warned: set[str] = set()
_memory: dict[Path, Any] = {}  # entries that could not be written, by their cache path


class CacheWarning(UserWarning):
    """The cache could not be written; the work goes on uncached."""


def cache_dir() -> Path:
    """``$GLIDER_RL_CACHE`` or ``~/.cache/glider-rl``: polars and optimal glides, keyed by content hashes."""
    return Path(os.environ.get(CACHE_ENV, Path.home() / ".cache" / "glider-rl"))


def probe() -> bool:
    """Whether the cache folder can be written; warns once (as :func:`store` would) when it cannot.

    A command calls it before it farms work out, so the warning is said once, by the command,
    and its workers (which ignore :class:`CacheWarning`) stay quiet.
    """
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        atomic_write(folder / ".probe", lambda f: None)
        (folder / ".probe").unlink(missing_ok=True)
    except OSError as error:
        _warn(str(folder), error)
        return False
    return True


def _warn(folder: str, error: OSError) -> None:
    if folder in _warned:
        return
    _warned.add(folder)
    reason = error.strerror or type(error).__name__
    warnings.warn(f"cannot write the glider-rl cache in {folder} ({reason}): working uncached "
                  f"(set {CACHE_ENV} to a writable folder to keep results between runs)", CacheWarning, stacklevel=3)


def remembered(path: Path) -> Any | None:
    """The value of an entry that could not be written to ``path`` earlier in this process, or None."""
    return _memory.get(path)


def keep(path: Path, value: Any) -> None:
    """Hold ``value`` in memory as the entry ``path`` (after :func:`store` returned False)."""
    _memory[path] = value


def store(root: Path, path: Path, write: Callable[[IO[bytes]], None]) -> bool:
    """Write the entry ``path`` of the cache folder ``root`` atomically; on an ``OSError`` warn once (per
    cache folder) and return False."""
    try:
        atomic_write(path, write)
    except OSError as error:
        _warn(str(root), error)
        return False
    return True


def store_text(root: Path, path: Path, text: str) -> bool:
    """:func:`store` of a text file."""
    return store(root, path, lambda f: f.write(text.encode()))
