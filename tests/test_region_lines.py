"""``extract_lines`` honours the cropping box, the clip planes and the focus region: no line point
where the volume is cut away, lines only on the focus part (inside the region)."""

from __future__ import annotations

import numpy as np

from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import extract_lines
from fcvr_vtk.region import clip_kept
from fcvr_vtk.scene import Clip, Region
from region_fixtures import INNER_R, SHELL, sphere_in_sphere

CAMERA = Camera(azimuth=20.0, elevation=10.0)


def _radii(lines) -> np.ndarray:
    return np.linalg.norm(np.asarray(lines.points), axis=1)


def test_lines_are_cut_by_the_crop_box_and_the_clip_planes() -> None:
    volume = sphere_in_sphere()
    everything = extract_lines(volume, 50.0, CAMERA, kinds="contours")
    clip = Clip(crop=True, crop_center=(-10.0, 0.0, 0.0), crop_size=(40.0, 80.0, 80.0),
                planes=[(0.0, 0.0, 5.0, 0.3, 0.0, -1.0)])
    cut = extract_lines(volume, 50.0, CAMERA, kinds="contours", clip=clip)
    assert (~clip_kept(clip, everything.points)).sum() > 50  # there was something to cut
    assert cut.n_points > 50 and np.all(clip_kept(clip, cut.points))
    assert np.all(np.asarray(cut.points)[:, 0] <= 10.0 + 1e-6)
    # what is kept is unchanged: every kept point is one of the uncut lines' points
    kept = {tuple(p) for p in np.asarray(everything.points)[clip_kept(clip, everything.points)]}
    assert {tuple(p) for p in np.asarray(cut.points)} <= kept


def test_lines_are_drawn_only_on_the_focus_part_inside_the_region() -> None:
    volume = sphere_in_sphere()
    everything = extract_lines(volume, 50.0, CAMERA, kinds="contours")
    assert np.any(_radii(everything) > SHELL[0] - 1)  # the shell's silhouette
    region = Region(kind="sphere", radius=13.0)
    inner = extract_lines(volume, 50.0, CAMERA, kinds="contours", region=region)
    assert inner.n_points > 20
    assert np.all(np.abs(_radii(inner) - INNER_R) < 1.0)
    box = Region(kind="box", center=(0.0, 0.0, 0.0), size=(19.0, 19.0, 19.0))
    inner_box = extract_lines(volume, 50.0, CAMERA, kinds="contours", region=box)
    assert inner_box.n_points == inner.n_points
