"""Named scene presets, read from ``resources/presets.json`` (package ``fcvr_resources``).

A preset is a partial scene: the fields it names override :class:`fcvr_vtk.scene.Scene`'s
defaults, so a preset written for this version keeps working when a field is added. An entry
may declare ``"values": [low, high]``, the data range it was written for, which
:mod:`fcvr_vtk.initial_scene` maps onto a scan's range when fitting it.
"""

from __future__ import annotations

import copy
import json
from functools import cache
from importlib import resources
from typing import Any

from .errors import SceneError

__all__ = ["preset_names", "describe", "describe_preset", "preset", "value_span"]


@cache
def _catalogue() -> dict[str, dict[str, Any]]:
    text = (resources.files("fcvr_resources") / "presets.json").read_text(encoding="utf-8")
    return json.loads(text)["presets"]


def preset_names() -> list[str]:
    """Every preset name, in file order.

    Examples
    --------
    >>> "ct-bone" in preset_names()
    True
    """
    return list(_catalogue())


def describe(name: str) -> str:
    """The one-line description of preset ``name``.

    Examples
    --------
    >>> describe("ct-bone")
    'CT: opaque bone (220 HU) over translucent soft tissue'
    """
    return _entry(name)["description"]


def preset(name: str) -> dict[str, Any]:
    """The partial scene dict of preset ``name`` (a copy: editing it changes nothing)."""
    return copy.deepcopy(_entry(name)["scene"])


def value_span(name: str) -> tuple[float, float] | None:
    """The (low, high) data values preset ``name`` was written for when it declares them (its
    ``"values"``, e.g. the 8-bit range), else None."""
    values = _entry(name).get("values")
    return None if values is None else (float(values[0]), float(values[1]))


def _entry(name: str) -> dict[str, Any]:
    found = _catalogue()
    if name not in found:
        raise SceneError(f"unknown preset {name!r}; known presets: {', '.join(found)}")
    return found[name]


#: the public name, ``fcvr_vtk.describe_preset``
describe_preset = describe
