"""Run records: atomic file writes, the metadata (versions, git revision) every run keeps, locked output folders."""

from __future__ import annotations

import json
import os
import platform
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import IO, Any

_UMASK = os.umask(0)
os.umask(_UMASK)
PACKAGES = ("glider-rl", "jsbsim", "gymnasium", "numpy", "torch", "control", "pandas", "scipy")


def atomic_write(path: str | Path, write: Callable[[IO[bytes]], None]) -> Path:
    """Write through ``write(file)`` into a temp file beside ``path``, then rename over it.

    A reader (or a crash) never sees a half-written file: the rename is atomic on POSIX.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; a result file is as readable as any other
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text(path: str | Path, text: str) -> Path:
    return atomic_write(path, lambda f: f.write(text.encode()))


def write_json(path: str | Path, obj: Any) -> Path:
    return write_text(path, json.dumps(obj, indent=2, default=str) + "\n")


def read_json(path: str | Path, what: str = "JSON file") -> Any:
    """A JSON file's value, or ValueError naming the file and where its syntax breaks."""
    path = Path(path)
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"{what} {path} is not valid JSON ({error.msg} at line {error.lineno}, column "
                         f"{error.colno})") from None
    except UnicodeDecodeError:
        raise ValueError(f"{what} {path} is not a text file") from None


def read_record(record: Path, what: str) -> dict[str, Any]:
    """The run record a ``--resume`` continues from (``comparison.json``, ``sweep_config.json``), or ValueError
    naming the file when it is missing or is not one."""
    if not record.is_file():
        raise ValueError(f"--resume: {record.parent} holds no {what} to continue ({record.name} missing)")
    stored = read_json(record, "--resume:")
    if not isinstance(stored, dict):
        raise ValueError(f"--resume: {record} is not a {what}'s record")
    return stored


def changed_keys(stored: dict[str, Any], identity: dict[str, Any]) -> list[str]:
    """The keys of ``identity`` whose value differs from ``stored``'s as JSON (``write_json``) keeps it, sorted."""
    return sorted(k for k in identity if stored.get(k) != json.loads(json.dumps(identity[k], default=str)))


def package_versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return versions


def git_revision() -> str | None:
    """The checkout's commit (with ``+dirty`` if modified), or None outside a git checkout."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, check=True)
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=here, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def run_metadata(seed: int | None) -> dict[str, Any]:
    """What every run writes beside its results: seed, versions, revision, machine."""
    return {"seed": seed, "versions": package_versions(), "git_revision": git_revision(),
            "machine": platform.machine(), "cpu_count": os.cpu_count()}


class OutputDirectoryError(ValueError):
    """An output directory that cannot be used: a file, unwritable, busy, or holding other results."""


def _check_not_precious(where: Path, option: str) -> None:
    """OutputDirectoryError for an empty path, ``/``, the home directory, or the current directory or an ancestor."""
    if str(where) in ("", "."):  # Path("") is Path("."): --out "$UNSET"
        raise OutputDirectoryError(f"{option} is empty or '.': name a folder for the run's files")
    resolved = where.expanduser().resolve()
    here = Path.cwd().resolve()
    if resolved == Path(resolved.anchor) or resolved == Path.home().resolve():
        raise OutputDirectoryError(f"{option} {where} is {'/' if resolved == Path(resolved.anchor) else 'the home'} "
                                   "directory: name a folder for the run's files")
    if resolved == here or resolved in here.parents:
        raise OutputDirectoryError(f"{option} {where} is the current directory or one above it: name a folder "
                                   "for the run's files")


class RunDirectory:
    """An output directory, checked before any work and locked while a run writes into it.

    ``prepare`` makes sure it is a writable directory that is neither the current directory nor
    one above it (nor ``/`` or the home directory: what an unset shell variable or a typo names),
    takes an exclusive lock (``.lock``, holding the owner's pid; released when the process exits,
    however it exits), and refuses one with results in it unless ``force`` (clear it) or ``resume``
    (keep them). ``force`` clears only a folder a glider-rl run wrote: one holding its ``.lock``.
    """

    LOCK = ".lock"

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._lock: Any = None  # a filelock.FileLock while the run holds the directory

    def prepare(self, force: bool = False, resume: bool = False, option: str = "--out") -> None:
        where = self.path
        _check_not_precious(where, option)
        if where.is_symlink() and not where.exists():
            raise OutputDirectoryError(f"{option} {where} is a dangling symbolic link (to {os.readlink(where)})")
        if where.exists() and not where.is_dir():
            raise OutputDirectoryError(f"{option} {where} is a file, not a directory")
        ours = (where / self.LOCK).is_file()  # before this run writes its own
        if force and not ours and where.is_dir() and any(where.iterdir()):
            raise OutputDirectoryError(f"{option} {where} holds files that no glider-rl run wrote (no {self.LOCK}); "
                                       "--force clears only a run's own folder: choose another or empty it yourself")
        try:
            where.mkdir(parents=True, exist_ok=True)
            probe = tempfile.NamedTemporaryFile(dir=where, prefix=".probe-", delete=True)
            probe.close()
        except OSError as error:
            raise OutputDirectoryError(f"{option} {where} is not a writable directory: {error.strerror}") from None
        self._acquire(option)
        for stale in where.rglob(".*.tmp"):  # left by a writer killed mid-write (atomic_write's temp files)
            stale.unlink(missing_ok=True)
        contents = [p for p in where.iterdir() if p.name != self.LOCK]
        if contents and force:
            for p in contents:
                shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
        elif contents and not resume:
            raise OutputDirectoryError(f"{option} {where} is not empty; use --force to clear it or --resume to "
                                       "continue the run in it")

    def _acquire(self, option: str) -> None:
        from filelock import FileLock, Timeout

        lock = FileLock(self.path / self.LOCK)  # an OS lock (flock), so it dies with its process
        try:
            lock.acquire(timeout=0)
        except Timeout:
            holder = (self.path / self.LOCK).read_text().strip() or "unknown"
            raise OutputDirectoryError(f"{option} {self.path} is in use by another run (pid {holder})") from None
        (self.path / self.LOCK).write_text(f"{os.getpid()}\n")  # who holds it, for a refused second run to say
        self._lock = lock

    def release(self) -> None:
        if self._lock is not None:
            self._lock.release()
            self._lock = None
