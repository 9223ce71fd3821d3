"""Exceptions with messages meant for the user: each says what and why, never a traceback."""

from __future__ import annotations

from pathlib import Path

__all__ = ["FcvrError", "VolumeLoadError", "MemoryBudgetError", "SceneError", "ParameterError"]


class FcvrError(Exception):
    """Base class of every error fcvr-vtk reports to a user."""


class VolumeLoadError(FcvrError):
    """A file or folder could not be turned into a volume.

    ``path`` names the file (or folder) at fault, ``reason`` says why in one sentence.
    """

    def __init__(self, path: str | Path | None, reason: str) -> None:
        self.path = None if path is None else Path(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}" if self.path is not None else reason)


class MemoryBudgetError(VolumeLoadError):
    """The volume would need more memory than the configured budget allows."""


class SceneError(FcvrError, ValueError):
    """A scene value is out of range or of the wrong kind.

    The message quotes the value it refuses, which may come from a hostile file: it is kept to
    one line of at most :attr:`MAX_MESSAGE` characters.
    """

    MAX_MESSAGE = 300

    def __init__(self, message: str) -> None:
        message = " ".join(message.split("\n"))
        if len(message) > self.MAX_MESSAGE:
            message = message[: self.MAX_MESSAGE - 5] + " ..."
        super().__init__(message)


class ParameterError(FcvrError, ValueError):
    """An argument of a library call is out of range (e.g. a smoothing scale wider than the
    volume)."""
