"""The default derivative scale σ of the line extractor, chosen from the noise level
(fcvr_vtk.lines.noise): checked on synthetic volumes with known added noise."""

from __future__ import annotations

import numpy as np
import pytest
from lines_fixtures import torus_distance
from scipy.ndimage import convolve1d

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import SUGGESTIVE, LineExtractor
from fcvr_vtk.lines import noise as N
from fcvr_vtk.lines.derivatives import gaussian_weights

#: data units per mm of the synthetic torus (its step across the surface per voxel)
CONTRAST = 100.0


def noisy_torus(noise: float, n: int = 64, seed: int = 1, spacing=(1.0, 1.0, 1.0)) -> Volume:
    """The torus distance field scaled to CONTRAST per mm, plus white Gaussian noise of
    standard deviation ``noise`` (data units)."""
    base = torus_distance(n)
    rng = np.random.default_rng(seed)
    array = CONTRAST * base.array + rng.normal(0.0, noise, base.array.shape)
    return Volume(array.astype(np.float32), spacing=spacing, origin=base.origin)


@pytest.mark.parametrize("noise", [2.0, 5.0, 20.0])
def test_the_noise_level_is_the_added_noise(noise):
    """The robust estimate recovers the standard deviation of the added noise (±10 %), the
    torus's own shape (edges, curvature) notwithstanding."""
    estimate = N.noise_level(noisy_torus(noise).array)
    assert estimate == pytest.approx(noise, rel=0.1)


def test_plateaus_do_not_hide_the_noise():
    """A CT's constant padding outside its field of view (here two thirds of the voxels) is
    left out of the estimate."""
    volume = noisy_torus(5.0)
    nz, ny, nx = volume.array.shape
    padded = np.full((nz, ny, 3 * nx), -1024.0, np.float32)
    padded[:, :, :nx] = volume.array
    assert N.noise_level(padded) == pytest.approx(N.noise_level(volume.array), rel=0.05)


def test_the_noise_gain_is_that_of_the_derivative_pass():
    """E(σ) against a simulation: white noise smoothed by the derivative pass's Gaussian
    (scipy's convolution, not the pass's kernel), then a second difference along one axis."""
    rng = np.random.default_rng(3)
    white = rng.normal(0.0, 1.0, (72, 72, 72))
    for sigma in (1.0, 1.5, 2.5):
        w = gaussian_weights(sigma).astype(np.float64)
        smooth = white
        for axis in range(3):
            smooth = convolve1d(smooth, w, axis=axis, mode="wrap")
        second = smooth[:, :, 2:] - 2 * smooth[:, :, 1:-1] + smooth[:, :, :-2]
        assert second.std() == pytest.approx(N.noise_gain(sigma), rel=0.05)


def test_sigma_grows_with_the_noise_and_is_one_voxel_without_it():
    levels = (0.0, 1.0, 3.0, 10.0, 200.0)
    sigmas = [LineExtractor(noisy_torus(s), 0.0).surface.sigma for s in levels]
    assert sigmas[0] == 1.0  # the noise-free shape keeps the finest spacing
    assert all(b > a for a, b in zip(sigmas[:-1], sigmas[1:-1]))
    assert sigmas[-1] == N.MAX_VOXELS  # the cap
    # the rule: the smallest σ on the grid whose curvature noise is within the target
    surface = LineExtractor(noisy_torus(3.0), 0.0).surface
    ratio = surface.noise.noise / surface.noise.contrast
    assert ratio * N.noise_gain(surface.sigma) <= N.TARGET
    assert ratio * N.noise_gain(surface.sigma - N.STEP) > N.TARGET


@pytest.mark.parametrize(
    "spacing", [(1.0, 1.0, 1.0), (0.5, 0.5, 2.0)], ids=["cubic", "non-cubic"]
)
def test_noise_free_analytic_shapes_keep_the_finest_spacing(spacing):
    """The accuracy tests' shapes (distance fields) are measured at one voxel, as before the rule,
    on cubic, strongly non-cubic, mirrored and oblique grids."""
    base = torus_distance(48, 14.0, 6.0)
    volume = Volume(base.array, spacing=spacing, origin=base.origin)
    assert LineExtractor(volume, 0.0).surface.sigma == min(spacing)
    flipped = base.array[:, :, ::-1].copy()
    mirrored = Volume(flipped, spacing=spacing, direction=np.diag([-1.0, 1, 1]))
    assert LineExtractor(mirrored, 0.0).surface.sigma == min(spacing)
    c, s = np.cos(0.5), np.sin(0.5)
    oblique = Volume(base.array, spacing=spacing, direction=[[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert LineExtractor(oblique, 0.0).surface.sigma == min(spacing)


def test_the_noise_scale_is_the_same_on_a_mirrored_grid():
    volume = noisy_torus(4.0, 48)
    flipped = volume.array[::-1].copy()
    mirrored = Volume(flipped, spacing=volume.spacing, direction=np.diag([1.0, 1, -1]))
    assert LineExtractor(mirrored, 0.0).surface.sigma == LineExtractor(volume, 0.0).surface.sigma


def test_the_default_sigma_cleans_up_suggestive_contours_on_a_noisy_shape():
    """On the torus with noise, the noise-chosen σ leaves fewer suggestive polylines than the
    old default (one voxel) and keeps the contours; the user's σ overrides the rule."""
    volume = noisy_torus(6.0)
    camera = Camera(azimuth=30, elevation=20)
    auto = LineExtractor(volume, 0.0)
    assert auto.surface.sigma > 1.2
    fixed = LineExtractor(volume, 0.0, sigma=1.0)
    assert fixed.surface.sigma == 1.0 and fixed.surface.noise is None
    kinds_auto = np.asarray(auto.extract(camera, min_length=0).cell_data["kind"])
    kinds_fixed = np.asarray(fixed.extract(camera, min_length=0).cell_data["kind"])
    assert (kinds_auto == SUGGESTIVE).sum() <= 0.4 * (kinds_fixed == SUGGESTIVE).sum()
    assert (kinds_auto != SUGGESTIVE).sum() >= 2  # the torus's silhouette loops


def test_a_volume_thinner_than_the_high_pass_keeps_one_voxel():
    """Three slices (the least line extraction takes) are too thin for the 5-voxel high-pass:
    no estimate, σ one voxel, lines as before."""
    rng = np.random.default_rng(5)
    z, y, x = np.mgrid[0:3, 0:40, 0:40].astype(np.float32)
    ball = 100 * (12 - np.hypot(x - 19.5, y - 19.5)) + rng.normal(0, 5, x.shape)
    volume = Volume(ball.astype(np.float32), spacing=(0.5, 0.5, 2.0))
    assert N.noise_level(volume.array) == 0.0
    ex = LineExtractor(volume, 0.0)
    assert ex.surface.sigma == 0.5 and len(ex.surface.faces) > 0
    assert ex.extract(Camera(azimuth=30, elevation=20), kinds="contours").n_lines >= 1
