"""Every file below a folder, listed with an explicit stack instead of recursion: a folder nested
deeper than Python's recursion limit (``Path.rglob`` raised ``RecursionError``) is walked like any
other. Symbolic links to folders are not followed, so link loops end; links to files count."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["files_below"]


def files_below(folder: Path) -> tuple[list[Path], list[tuple[Path, str]]]:
    """The regular files (and links to them) in ``folder`` and below, sorted by path; and the
    folders that could not be listed, each with the reason (no permission, a path too long)."""
    files: list[Path] = []
    unlisted: list[tuple[Path, str]] = []
    stack = [folder]
    while stack:
        current = stack.pop()
        try:
            with os.scandir(current) as it:
                entries = list(it)
        except OSError as exc:
            unlisted.append((current, f"cannot list the folder: {exc.strerror or exc}"))
            continue
        for entry in entries:
            try:
                if entry.is_dir(follow_symlinks=False):
                    stack.append(Path(entry.path))
                elif entry.is_file():
                    files.append(Path(entry.path))
            except OSError:  # vanished, or a link whose target cannot be looked at: not a file
                continue
    files.sort()
    return files, unlisted
