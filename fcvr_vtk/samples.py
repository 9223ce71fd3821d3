"""Embedded sample scans shipped in ``resources/samples`` (each with its licence beside it)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path

from .errors import FcvrError

__all__ = ["Sample", "samples", "sample_path", "sample_preset", "default_sample"]


@dataclass(frozen=True)
class Sample:
    name: str
    path: Path
    description: str
    preset: str


@cache
def _catalogue() -> tuple[str, dict[str, Sample]]:
    root = resources.files("fcvr_resources")
    data = json.loads((root / "samples.json").read_text(encoding="utf-8"))
    found = {
        name: Sample(name, Path(str(root / entry["file"])), entry["description"], entry["preset"])
        for name, entry in data["samples"].items()
    }
    return data["default"], found


def samples() -> list[Sample]:
    """Every embedded sample, the default first."""
    default, found = _catalogue()
    return [found[default]] + [s for n, s in found.items() if n != default]


def default_sample() -> Sample:
    default, found = _catalogue()
    return found[default]


def _sample(name: str) -> Sample:
    _, found = _catalogue()
    if name not in found:
        raise FcvrError(f"unknown sample {name!r}; known samples: {', '.join(found)}")
    return found[name]


def sample_path(name: str) -> Path:
    """The file of the embedded sample ``name``; a clear error names the known ones.

    Examples
    --------
    >>> sample_path("engine").suffix
    '.vti'
    """
    return _sample(name).path


def sample_preset(name: str) -> str:
    """The scene preset the embedded sample ``name`` is best seen with."""
    return _sample(name).preset
