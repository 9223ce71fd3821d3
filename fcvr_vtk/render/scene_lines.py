"""The object-space lines a scene asks for (``scene.lines``), extracted for its camera."""

from __future__ import annotations

from ..scene import Scene
from ..volume import Volume

__all__ = ["scene_lines"]


def scene_lines(volume: Volume, scene: Scene):
    """Contours / suggestive contours of the focus isovalue as ``scene.lines`` switches them on,
    for ``scene.camera`` (every line: mode "full"), or None when it asks for none."""
    kinds = [
        k
        for k, on in (("contours", scene.lines.contours), ("suggestive", scene.lines.suggestive))
        if on
    ]
    if not kinds:
        return None
    from ..lines import extract_lines

    return extract_lines(
        volume,
        scene.focus.iso,
        scene.camera,
        kinds=kinds,
        mode="full",
        min_angle_deg=scene.lines.min_angle_deg,
        min_strength=scene.lines.min_strength,
    )
