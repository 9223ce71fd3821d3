"""Pictures of a scene written to files: a screenshot at a chosen size, and a turntable (a
360° rotation) as a PNG sequence, an MP4 or a GIF.

Both render offscreen (:class:`~fcvr_vtk.render.OffscreenRenderer`) with a copy of the scene
taken when the export starts, so the image has the scene's style and its line drawings (lines
are extracted for each frame's own view) whatever size the window has, and edits made while a
turntable runs do not reach it. The view is the scene's camera or a given
:class:`~fcvr_vtk.camera.ViewGeometry` (the desktop window passes the view as the mouse left
it). A turntable turns the camera about the patient's superior axis (+z in LPS) through the
focal point, so the head stays up, in ``frames`` equal steps (the last frame is one step short
of the first: the loop repeats without a doubled frame).

A transparent background writes straight (not premultiplied) RGBA PNGs. Files appear under
their names only when complete: a video is written to a hidden temporary file and renamed, a
PNG sequence into a hidden temporary folder whose frames are moved out at the end; a cancelled
or failed export leaves nothing behind. The desktop app runs :class:`Turntable` on a worker
thread, which owns the turntable's own offscreen window (progress bar, cancel: a progress
callback that raises stops it and removes what was written); ``fcvr render --turntable N`` runs
it in a loop. No Qt here.
"""

from __future__ import annotations

import math
import os
import secrets
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .camera import ViewGeometry, volume_view
from .errors import FcvrError
from .scene import Scene
from .volume import Volume

__all__ = [
    "VIDEO_SUFFIXES", "OUTPUT_SUFFIXES", "turntable_views", "straight_alpha", "SceneImages",
    "save_screenshot", "check_screenshot_output", "Turntable", "check_turntable_output",
]

VIDEO_SUFFIXES = (".mp4", ".gif")
OUTPUT_SUFFIXES = (".png", *VIDEO_SUFFIXES)
SUPERIOR = np.array([0.0, 0.0, 1.0])
MAX_FRAMES = 3600


def _rotate(v: np.ndarray, axis: np.ndarray, degrees: float) -> np.ndarray:
    t = math.radians(degrees)
    return v * math.cos(t) + np.cross(axis, v) * math.sin(t) + axis * (axis @ v) * (1 - math.cos(t))


def turntable_views(view: ViewGeometry, frames: int, axis=SUPERIOR) -> list[ViewGeometry]:
    """``frames`` views turning ``view`` by 360°/frames each about ``axis`` through its focal
    point (eye and view-up rotate together; distance, angle and projection stay)."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    out = []
    for i in range(frames):
        degrees = 360.0 * i / frames
        out.append(
            ViewGeometry(
                position=view.focal_point + _rotate(view.position - view.focal_point, axis, degrees),
                focal_point=view.focal_point,
                view_up=_rotate(np.asarray(view.view_up, float), axis, degrees),
                view_angle=view.view_angle,
                parallel_scale=view.parallel_scale,
                parallel=view.parallel,
            )
        )
    return out


def straight_alpha(rgba: np.ndarray) -> np.ndarray:
    """Premultiplied uint8 RGBA (the renderer's) as straight RGBA (what PNG stores)."""
    rgb = rgba[..., :3].astype(np.float32)
    a = rgba[..., 3:4].astype(np.float32)
    straight = np.where(a > 0, rgb * 255.0 / np.maximum(a, 1.0), 0.0)
    return np.concatenate([np.clip(np.rint(straight), 0, 255), a], axis=-1).astype(np.uint8)


class SceneImages:
    """Images of (a copy of) ``scene`` at ``size``, with its style and its lines, for any view.

    The offscreen renderer and the line extractor's view-independent stage are kept between
    images; use as a context manager (or call :meth:`close`).
    """

    def __init__(self, volume: Volume, scene: Scene, size: tuple[int, int]) -> None:
        from .render import OffscreenRenderer

        width, height = size
        if not (16 <= width <= 8192 and 16 <= height <= 8192):
            raise FcvrError(f"the image size must be 16 to 8192 pixels, got {width} x {height}")
        self.volume = volume
        self.scene = scene.copy()
        self.size = (int(width), int(height))
        self.renderer = OffscreenRenderer(volume, self.scene, self.size)
        self._extractor = None

    def _lines(self, view: ViewGeometry):
        lines = self.scene.lines
        kinds = [k for k, on in (("contours", lines.contours), ("suggestive", lines.suggestive)) if on]
        if not kinds:
            return None
        if self._extractor is None:
            from .lines import LineExtractor

            self._extractor = LineExtractor(self.volume, self.scene.focus.iso)
        return self._extractor.extract(
            view, kinds=kinds, mode="full",
            min_angle_deg=lines.min_angle_deg, min_strength=lines.min_strength,
        )

    def image(self, view: ViewGeometry | None = None, transparent: bool = False) -> np.ndarray:
        """uint8 (H, W, 3) over black, or straight (H, W, 4) when ``transparent``, seen from
        ``view`` (None: the scene's camera)."""
        shown = view if view is not None else volume_view(self.scene.camera, self.volume)
        self.renderer.view_override = shown
        self.renderer.set_lines(self._lines(shown))
        result = self.renderer.render(layers=False)
        return straight_alpha(result.rgba) if transparent else result.image()

    @property
    def warnings(self) -> list[str]:
        return self.renderer.warnings

    def close(self) -> None:
        self.renderer.close()

    def __enter__(self) -> SceneImages:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _hidden(path: Path, suffix: str = "") -> Path:
    """A hidden, unique name next to ``path`` (same folder: the rename stays on one disk)."""
    return path.with_name(f".{path.name}.{secrets.token_hex(4)}.partial{suffix}")


def _write_png(path: Path, image: np.ndarray) -> None:
    from .render.layers import write_png

    write_png(path, image)


def check_screenshot_output(path: Path) -> None:
    """Refuse, before anything renders, a screenshot name that is no PNG."""
    if path.suffix.lower() != ".png":
        raise FcvrError(f"a screenshot is a PNG: give a name ending in .png, got {path.name}")


def save_screenshot(
    volume: Volume,
    scene: Scene,
    path: str | Path,
    size: tuple[int, int],
    *,
    view: ViewGeometry | None = None,
    transparent: bool = False,
) -> Path:
    """Render ``scene`` at ``size`` (from ``view``, default its camera) and write it as PNG."""
    path = Path(path)
    check_screenshot_output(path)
    with SceneImages(volume, scene, size) as images:
        image = images.image(view, transparent)
    tmp = _hidden(path, ".png")
    try:
        _write_png(tmp, image)
        os.replace(tmp, path)
    except OSError as exc:
        raise FcvrError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        tmp.unlink(missing_ok=True)
    return path


def check_turntable_output(
    path: Path, frames: int, size: tuple[int, int], transparent: bool, fps: float = 24.0
) -> None:
    """Refuse, before anything renders, what the turntable could not write (a one-line
    :class:`FcvrError`)."""
    if not 0.1 <= fps <= 120:
        raise FcvrError(f"the frame rate must be 0.1 to 120 fps, got {fps:g}")
    suffix = path.suffix.lower()
    if suffix not in OUTPUT_SUFFIXES:
        raise FcvrError(
            f"a turntable is written as .png (a numbered sequence), .mp4 or .gif, got {path.name}"
        )
    if not 1 <= frames <= MAX_FRAMES:
        raise FcvrError(f"a turntable has 1 to {MAX_FRAMES} frames, got {frames}")
    if transparent and suffix != ".png":
        raise FcvrError("a transparent background needs PNG frames (MP4 and GIF keep no alpha)")
    if suffix == ".mp4" and (size[0] % 2 or size[1] % 2):
        raise FcvrError(f"an MP4 needs an even width and height, got {size[0]} x {size[1]}")
    if not path.parent.is_dir():
        raise FcvrError(f"cannot write {path}: there is no folder {path.parent}")
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise FcvrError(f"cannot write {path}: no permission to write in {path.parent}")


class Turntable:
    """A turntable of ``scene`` written to ``path`` one frame per :meth:`step`.

    ``path`` ending in .png writes ``NAME_0000.png``, ``NAME_0001.png``... next to it; .mp4
    (H.264) and .gif write one animation at ``fps``. ``view`` is where it starts (default: the
    scene's camera). :meth:`finish` after the last step puts the files in place and returns
    them; :meth:`cancel` (or leaving the ``with`` block unfinished) removes what was written.
    """

    def __init__(
        self,
        volume: Volume,
        scene: Scene,
        path: str | Path,
        frames: int = 72,
        size: tuple[int, int] = (512, 512),
        *,
        fps: float = 24.0,
        transparent: bool = False,
        view: ViewGeometry | None = None,
    ) -> None:
        self.path = Path(path)
        self.transparent = transparent
        check_turntable_output(self.path, frames, size, transparent, fps)
        self.fps = float(fps)
        self.images = SceneImages(volume, scene, size)
        start = view if view is not None else volume_view(self.images.scene.camera, volume)
        self.views = turntable_views(start, frames)
        self.done = 0
        self._finished = False
        self._video = self.path.suffix.lower() in VIDEO_SUFFIXES
        self._tmp = _hidden(self.path, self.path.suffix if self._video else "")
        self._writer = None
        if not self._video:
            self._tmp.mkdir()

    def __len__(self) -> int:
        return len(self.views)

    def frame_path(self, i: int) -> Path:
        """Where frame ``i`` of a PNG sequence ends up."""
        return self.path.with_name(f"{self.path.stem}_{i:04d}.png")

    def step(self) -> None:
        """Render and write the next frame."""
        if self.done >= len(self.views):
            raise RuntimeError("every frame is written already")
        image = self.images.image(self.views[self.done], self.transparent)
        try:
            if self._video:
                self._write_video_frame(image)
            else:
                _write_png(self._tmp / self.frame_path(self.done).name, image)
        except OSError as exc:
            self.cancel()
            raise FcvrError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self.done += 1

    def _write_video_frame(self, image: np.ndarray) -> None:
        import imageio.v2 as imageio

        if self._writer is None:
            if self.path.suffix.lower() == ".mp4":
                self._writer = imageio.get_writer(
                    self._tmp, format="FFMPEG", fps=self.fps, codec="libx264", quality=8,
                    macro_block_size=1, pixelformat="yuv420p",
                )
            else:
                self._writer = imageio.get_writer(
                    self._tmp, format="GIF", duration=1000.0 / self.fps, loop=0
                )
        self._writer.append_data(image)

    def run(self, progress: Callable[[int, int], None] | None = None) -> list[Path]:
        """Every frame, then :meth:`finish`; ``progress(done, total)`` after each."""
        with self:
            while self.done < len(self.views):
                self.step()
                if progress is not None:
                    progress(self.done, len(self.views))
            return self.finish()

    def finish(self) -> list[Path]:
        """Put the written files under their names; returns them."""
        if self.done < len(self.views):
            raise RuntimeError(f"only {self.done} of {len(self.views)} frames are written")
        try:
            if self._video:
                self._writer.close()
                self._writer = None
                os.replace(self._tmp, self.path)
                out = [self.path]
            else:
                out = [self.frame_path(i) for i in range(self.done)]
                for target in out:
                    os.replace(self._tmp / target.name, target)
                self._tmp.rmdir()
        except OSError as exc:
            self.cancel()
            raise FcvrError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self._finished = True
        self.images.close()
        return out

    def cancel(self) -> None:
        """Stop and remove what was written (nothing appears under the requested names)."""
        if self._finished:
            return
        self._finished = True
        if self._writer is not None:
            try:
                self._writer.close()
            except Exception:  # noqa: BLE001 (a half-written video is being thrown away)
                pass
            self._writer = None
        if self._tmp.is_dir():
            shutil.rmtree(self._tmp, ignore_errors=True)
        else:
            self._tmp.unlink(missing_ok=True)
        self.images.close()

    def __enter__(self) -> Turntable:
        return self

    def __exit__(self, *exc) -> None:
        self.cancel()
