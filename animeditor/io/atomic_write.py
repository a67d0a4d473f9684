"""Atomic file writing: a crash or a full disk never leaves a half-written file.

The bytes go to a temporary file in the destination's folder (same file system, so the rename is
atomic), which is flushed and fsynced, then renamed over the destination; the folder is fsynced
so the rename itself survives a power cut. On any failure the temporary file is removed and the
old file is left exactly as it was, and the error (:class:`WriteError`, an ``OSError``) says in a
sentence which destination could not be written and why.

A process killed mid-write (SIGKILL, a power cut) cannot remove its temporary file. Temporary files
are named ``.<name>.<pid>.<random>.tmp``, so the next successful write of the same destination
removes those whose process is gone (and those of older versions, which had no pid), never the
temporary file of a write still running in another process.
"""

from __future__ import annotations

import errno
import os
import re
import tempfile
from pathlib import Path

_REASONS = {
    errno.ENOENT: "the folder {folder} does not exist",
    errno.ENOTDIR: "{folder} is not a folder",
    errno.EACCES: "permission denied",
    errno.EPERM: "permission denied",
    errno.EROFS: "the file system is read-only",
    errno.ENOSPC: "no space is left on the disk",
    errno.EDQUOT: "the disk quota is exceeded",
    errno.EISDIR: "it is a folder",
    errno.ENAMETOOLONG: "the name is too long",
}


class WriteError(OSError):
    """A destination that could not be written: ``str()`` is one sentence naming it and the reason."""

    def __init__(self, path: Path, reason: str, verb: str = "write", errno_: int | None = None) -> None:
        super().__init__(errno_, reason, str(path))
        self.path = path
        self.reason = reason
        self.verb = verb

    def __str__(self) -> str:
        return f"cannot {self.verb} {self.path}: {self.reason}"


def _reason(exc: OSError, path: Path, folder: Path) -> str:
    if exc.errno == errno.ENOENT and folder.exists() and not folder.is_dir():
        return f"{folder} is not a folder"
    if exc.errno == errno.ENOENT and folder.is_dir():
        return "the file could not be created"
    template = _REASONS.get(exc.errno)
    if template is None:
        return (exc.strerror or str(exc)).rstrip(".").lower()
    return template.format(folder=folder)


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True  # exists, owned by someone else
    return True


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Remove the temporary files that killed writes of ``path`` left in its folder; returns them."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    pattern = re.compile(r"^\." + re.escape(path.name) + r"\.(?:(\d+)\.)?[A-Za-z0-9_]+\.tmp$")
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        m = pattern.match(entry.name)
        if not m or not entry.is_file(follow_symlinks=False):
            continue
        if m.group(1) is not None and _pid_alive(int(m.group(1))):
            continue
        try:
            os.unlink(entry.path)
            removed.append(Path(entry.path))
        except OSError:
            pass
    return removed


def write_atomic(path: str | os.PathLike, data: bytes, *, verb: str = "write") -> None:
    """Replace ``path`` with ``data`` atomically; raise :class:`WriteError` on failure, old file intact.

    ``verb`` words the error ("cannot save /x/y.animproj: the folder /x does not exist").
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise WriteError(path, "it is a folder", verb, errno.EISDIR)
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise WriteError(path, _reason(exc, path, folder), verb, exc.errno) from None
    try:
        with os.fdopen(fd, "wb") as tmp:
            tmp.write(data)
            tmp.flush()
            os.fsync(tmp.fileno())
        if path.exists():
            os.chmod(tmp_name, path.stat().st_mode & 0o7777)
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp_name, 0o666 & ~umask)
        os.replace(tmp_name, path)
    except BaseException as exc:
        try:
            os.unlink(tmp_name)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError) and not isinstance(exc, WriteError):
            raise WriteError(path, _reason(exc, path, folder), verb, exc.errno) from None
        raise
    remove_stale_temporaries(path)
    try:
        dir_fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass  # some file systems cannot fsync a directory; the data itself is already synced
    finally:
        os.close(dir_fd)
