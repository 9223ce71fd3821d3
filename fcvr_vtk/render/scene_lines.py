"""The object-space lines a scene asks for (``scene.lines``), extracted for its camera.

:func:`scene_lines` extracts them once, for ``scene.camera`` (offscreen renders);
:class:`CameraLines` keeps them in step with a live camera (a pyvista plotter the user turns),
re-extracting only when the camera or a line input changed and keeping the view-independent
stage for the isovalue.
"""

from __future__ import annotations

from ..region import cut_scene_lines
from ..scene import Scene
from ..volume import Volume

__all__ = ["scene_lines", "line_kinds", "CameraLines"]


def line_kinds(scene: Scene) -> list[str]:
    """The line kinds ``scene.lines`` switches on (none while the focus is off)."""
    if not scene.focus.enabled:
        return []
    return [
        k
        for k, on in (("contours", scene.lines.contours), ("suggestive", scene.lines.suggestive))
        if on
    ]


def scene_lines(volume: Volume, scene: Scene, aspect: float = 1.0):
    """Contours / suggestive contours of the focus isovalue as ``scene.lines`` switches them on,
    for ``scene.camera`` (every line: mode "full"), cut by the scene's clip and focus region
    (``aspect``, the viewport's width / height, places a lens), or None when it asks for none."""
    kinds = line_kinds(scene)
    if not kinds:
        return None
    from ..lines import extract_lines

    lines = extract_lines(
        volume,
        scene.focus.iso,
        scene.camera,
        kinds=kinds,
        mode="full",
        min_angle_deg=scene.lines.min_angle_deg,
        min_strength=scene.lines.min_strength,
    )
    # a mask that cannot be used cuts nothing: the renderer says why and draws no region
    return cut_scene_lines(lines, volume, scene.camera, scene.clip, scene.region, aspect)


class CameraLines:
    """The lines ``scene.lines`` asks for, for whatever a ``vtkCamera`` currently shows.

    :meth:`update` is cheap when nothing changed (a comparison of the camera and the line
    inputs); otherwise it extracts (mode ``full`` unless ``scene.lines.mode`` pins
    ``interactive``) and returns the new lines.
    """

    def __init__(self, volume: Volume) -> None:
        self.volume = volume
        self._extractor = None
        self._key: tuple | None = None
        self.lines = None

    def update(self, scene: Scene, camera, aspect: float = 1.0) -> bool:
        """Bring :attr:`lines` up to date for ``scene`` seen by ``camera`` (in a viewport of
        width / height ``aspect``, which places a lens region); True if they changed."""
        kinds = line_kinds(scene)
        if not kinds:
            changed = self.lines is not None
            self._key, self.lines = None, None
            return changed
        lines = scene.lines
        key = (
            scene.focus.iso, tuple(kinds), lines.mode, lines.min_angle_deg, lines.min_strength,
            camera.GetPosition(), camera.GetFocalPoint(), bool(camera.GetParallelProjection()),
            repr(scene.clip.to_dict()), repr(scene.region.to_dict()),
        )  # fmt: skip
        if key == self._key:
            return False
        from ..lines import LineExtractor

        if self._extractor is None or self._extractor.iso != float(scene.focus.iso):
            self._extractor = LineExtractor(self.volume, scene.focus.iso)
        self.lines = self._extractor.extract(
            camera,
            kinds,
            mode="interactive" if lines.mode == "interactive" else "full",
            min_angle_deg=lines.min_angle_deg,
            min_strength=lines.min_strength,
        )
        # cut by the clip and the focus region as the volume is
        self.lines = cut_scene_lines(
            self.lines, self._extractor.volume, camera, scene.clip, scene.region, aspect
        )
        self._key = key
        return True
