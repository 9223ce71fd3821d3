"""Writing the files a sub-command produces: names checked before any work, failures as one-line
errors, and never a half-written file under the requested name.

A regular file is written to a temporary file in the same folder, flushed to disk, then renamed
onto the requested name (atomic on POSIX): a full disk, a killed process or a failing writer
leaves the old file (or none) in place, never a truncated one. A character device (``/dev/null``,
``/dev/stdout`` on a terminal) or a pipe someone reads is written in place.
"""

from __future__ import annotations

import errno
import os
import secrets
import shutil
import stat
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

from ..errors import FcvrError


def check_output(path: Path | None, suffixes: Sequence[str] = (), flag: str = "-o") -> None:
    """Refuse, before anything is loaded or rendered, an output name that cannot be written:
    without one of ``suffixes`` (when given), a folder, in a folder that does not exist or is a
    file, in a folder without write permission."""
    if path is None:
        return
    if suffixes and path.suffix.lower() not in suffixes:
        raise FcvrError(f"give {flag} a name ending in {' or '.join(suffixes)}, got {path}")
    parent = path.parent
    if path.is_dir():
        raise FcvrError(f"cannot write {path}: it is a folder")
    if not parent.is_dir():
        reason = f"{parent} is a file, not a folder" if parent.exists() else f"there is no folder {parent}"
        raise FcvrError(f"cannot write {path}: {reason}")
    if _in_place(path):
        return
    if not os.access(parent, os.W_OK | os.X_OK):
        raise FcvrError(f"cannot write {path}: no permission to write in the folder {parent}")


def _in_place(path: Path) -> bool:
    """Whether ``path`` is an existing device or pipe, which is written in place (not replaced)."""
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    return stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)


def write_output(path: Path, write: Callable[[Path], None]) -> None:
    """``write(tmp)`` to a temporary file, then put it under ``path`` (see the module docstring);
    a failure becomes an :class:`FcvrError` naming the path and the reason, and leaves no
    temporary file behind. ``write`` must raise ``OSError`` when it fails."""
    try:
        if _in_place(path):
            _write_in_place(path, write)
        else:
            _write_replacing(path, write)
    except OSError as exc:
        raise FcvrError(f"cannot write {path}: {exc.strerror or exc}") from None


def _write_replacing(path: Path, write: Callable[[Path], None]) -> None:
    # hidden, unique, same folder (so the rename stays on one file system), same suffix
    tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.partial{path.suffix}")
    try:
        write(tmp)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _write_in_place(path: Path, write: Callable[[Path], None]) -> None:
    with tempfile.TemporaryDirectory(prefix="fcvr-") as folder:
        tmp = Path(folder) / f"output{path.suffix}"
        write(tmp)
        try:  # O_NONBLOCK: a pipe nobody reads fails at once (ENXIO) instead of blocking
            fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as exc:
            if exc.errno == errno.ENXIO:
                raise OSError(exc.errno, "it is a pipe nobody reads") from None
            raise
        os.set_blocking(fd, True)
        with open(tmp, "rb") as src, open(fd, "wb") as dst:
            shutil.copyfileobj(src, dst)
