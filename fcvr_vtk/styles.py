"""Named NPR styles, read from ``resources/styles.json`` (package ``fcvr_resources``).

The catalogue holds the 15 styles of the thesis's shape-perception study (§3.4.2, "No style"
to "Saturation variation"), its final recommendation (§6.1) and tone- and cel-shaded styles.
A style is a partial scene applied over :data:`STYLE_BASE`: the ``style`` section and the
switches that styles set (``lines.contours``, ``lines.suggestive``, ``focus.shading``) are reset
first, so a style never keeps anything of the one before it; every other field (isovalue,
transfer function, camera, line width...) is the user's and stays.
"""

from __future__ import annotations

import copy
import json
from functools import cache
from importlib import resources
from typing import Any

from .errors import SceneError
from .scene import Scene, Style

__all__ = ["style_names", "describe_style", "style_scene", "apply_style", "STYLE_BASE"]

#: what every style starts from (then its own fields)
STYLE_BASE: dict[str, dict[str, Any]] = {
    "style": Style().to_dict(),
    "lines": {"contours": False, "suggestive": False},
    "focus": {"shading": "phong"},
}


@cache
def _catalogue() -> dict[str, dict[str, Any]]:
    text = (resources.files("fcvr_resources") / "styles.json").read_text(encoding="utf-8")
    return json.loads(text)["styles"]


def style_names() -> list[str]:
    """Every style name, in file order (the study's order first).

    Examples
    --------
    >>> style_names()[:3]
    ['No style', 'Sobel', 'DoG']
    """
    return list(_catalogue())


def describe_style(name: str) -> str:
    """The one-line description of style ``name``.

    Examples
    --------
    >>> isinstance(describe_style("Canny"), str)
    True
    """
    return _entry(name)["description"]


def style_scene(name: str) -> dict[str, dict[str, Any]]:
    """The partial scene style ``name`` sets, :data:`STYLE_BASE` included (a copy)."""
    out = copy.deepcopy(STYLE_BASE)
    for section, fields in _entry(name)["scene"].items():
        out.setdefault(section, {}).update(copy.deepcopy(fields))
    return out


def apply_style(scene: Scene, name: str) -> None:
    """Give ``scene`` style ``name``; its observers are told once (path ``""``).

    Examples
    --------
    >>> scene = Scene.from_preset("ct-bone")
    >>> apply_style(scene, "Canny")
    >>> scene.style.edges
    'canny'
    """
    styled = scene.copy()
    styled.update(style_scene(name))
    scene.update_from(styled)


def _entry(name: str) -> dict[str, Any]:
    found = _catalogue()
    if name not in found:
        raise SceneError(f"unknown style {name!r}; known styles: {', '.join(found)}")
    return found[name]
