"""Image-space NPR filters against scikit-image and slow reference loops, and as VTK algorithms."""

from __future__ import annotations

import numpy as np
import pytest
from skimage import data, feature, filters

from fcvr_vtk import npr
from fcvr_vtk.npr.algorithms import array_to_image, image_to_array


@pytest.fixture(scope="module")
def photo() -> np.ndarray:
    """A real grey photograph (scikit-image's bundled camera), 160 x 200, in [0, 1]."""
    return data.camera()[100:260, 150:350].astype(np.float32) / 255.0


@pytest.fixture(scope="module")
def noisy_shapes() -> np.ndarray:
    rng = np.random.default_rng(3)
    img = np.zeros((96, 128), np.float32)
    img[20:70, 30:90] = 0.8
    yy, xx = np.mgrid[:96, :128]
    img[(yy - 60) ** 2 + (xx - 100) ** 2 < 18**2] = 0.4
    return img + 0.05 * rng.standard_normal(img.shape).astype(np.float32)


def test_sobel_equals_skimage_up_to_its_normalisation(photo, noisy_shapes):
    for img in (photo, noisy_shapes):
        ours = npr.sobel_magnitude(img) / (4.0 * np.sqrt(2.0))
        assert np.abs(ours - filters.sobel(img)).max() <= 1e-5
    # the threshold is on the magnitude
    mag = npr.sobel_magnitude(photo)
    assert np.array_equal(npr.sobel_edges(photo, 0.4), mag > 0.4)


@pytest.mark.parametrize("sigma", [0.7, 1.0, 2.5])
def test_dog_is_the_difference_of_skimage_gaussians(photo, sigma):
    expected = filters.gaussian(photo, sigma) - filters.gaussian(photo, 1.6 * sigma)
    assert np.abs(npr.difference_of_gaussians(photo, sigma) - expected).max() <= 1e-5
    edges = npr.dog_edges(photo, sigma, 0.02)
    assert np.array_equal(edges, np.abs(expected) >= 0.02) or (
        np.mean(edges != (np.abs(expected) >= 0.02)) < 1e-3  # float ties at the threshold
    )


def _f1(a: np.ndarray, b: np.ndarray) -> float:
    return 2.0 * np.sum(a & b) / (a.sum() + b.sum())


@pytest.mark.parametrize("sigma, low, high", [(1.4, 0.1, 0.2), (2.0, 0.05, 0.15), (1.0, 0.2, 0.5)])
def test_canny_matches_skimage(photo, noisy_shapes, sigma, low, high):
    for img in (photo, noisy_shapes):
        ours = npr.canny(img, sigma, low, high)
        theirs = feature.canny(img, sigma, low, high)
        assert theirs.sum() > 100
        assert _f1(ours, theirs) >= 0.95


def test_canny_hysteresis_traces_weak_edges_from_strong_ones_only():
    # a vertical step whose contrast fades from strong (top) to weak (bottom), and an isolated
    # weak step: with hysteresis the faded part stays (connected), the isolated one goes
    img = np.zeros((80, 80), np.float32)
    contrast = np.linspace(1.0, 0.15, 60)[:, None]
    img[10:70, 20:40] = contrast
    img[30:50, 60:75] = 0.15
    weak = npr.canny(img, 1.0, 0.2, 1.0, hysteresis=False)
    full = npr.canny(img, 1.0, 0.2, 1.0)
    low_only = npr.canny(img, 1.0, 0.2, 0.2)
    assert not weak[:, 55:].any() and not full[:, 55:].any()  # the isolated weak step
    assert low_only[:, 55:].any()  # ... is an edge for a low high-threshold
    assert full[60:69, 15:25].any() and not weak[60:69, 15:25].any()  # the faded part
    assert full.sum() > weak.sum()


def _kuwahara_reference(img: np.ndarray, r: int) -> np.ndarray:
    h, w, c = img.shape
    p = np.pad(img.astype(np.float64), ((r, r), (r, r), (0, 0)), mode="edge")
    out = np.empty((h, w, c))
    for y in range(h):
        for x in range(w):
            best = None
            for y0, x0 in ((y, x), (y, x + r), (y + r, x), (y + r, x + r)):
                win = p[y0 : y0 + r + 1, x0 : x0 + r + 1]
                var = win[..., :3].var(axis=(0, 1)).sum()
                if best is None or var < best[0]:
                    best = (var, win.mean(axis=(0, 1)))
            out[y, x] = best[1]
    return out


@pytest.mark.parametrize("channels", [3, 4])
@pytest.mark.parametrize("radius", [1, 2, 5])
def test_kuwahara_equals_the_reference_loop(channels, radius):
    rng = np.random.default_rng(radius)
    img = rng.random((19, 27, channels)).astype(np.float32)
    out = npr.kuwahara(img, radius)
    assert out.shape == img.shape and out.dtype == np.float32
    assert np.abs(out - _kuwahara_reference(img, radius)).max() <= 1e-5


def test_kuwahara_keeps_edges_and_flattens_flat_regions():
    rng = np.random.default_rng(0)
    img = np.zeros((40, 40, 3), np.float32)
    img[:, 20:] = (0.9, 0.5, 0.2)
    noisy = img + 0.02 * rng.standard_normal(img.shape).astype(np.float32)
    out = npr.kuwahara(noisy, 3)
    # the step stays exactly where it was, as sharp as it was
    assert np.all(out[:, :19, 0] < 0.2) and np.all(out[:, 21:, 0] > 0.7)
    # flat regions get flatter (the noise is averaged over a 4 x 4 quadrant)
    assert out[:, 3:16].std(axis=(0, 1)).max() < 0.5 * noisy[:, 3:16].std(axis=(0, 1)).min()
    # a flat image stays exactly flat; uint8 in gives uint8 out
    flat = np.full((16, 16, 4), 77, np.uint8)
    assert np.array_equal(npr.kuwahara(flat, 4), flat)


def test_saturation_identity_grey_and_hue():
    rng = np.random.default_rng(1)
    img = (rng.random((12, 10, 4)) * 255).astype(np.uint8)
    assert np.array_equal(npr.vary_saturation(img, 1.0), img)
    grey = npr.vary_saturation(img, 0.0)
    value = img[..., :3].max(axis=2)
    for k in range(3):
        assert np.array_equal(grey[..., k], value)
    assert np.array_equal(grey[..., 3], img[..., 3])
    # halfway: HSV saturation halves, hue and value stay (colorsys as the reference)
    import colorsys

    f = rng.random((50, 3)).astype(np.float32)
    half = npr.vary_saturation(f[None], 0.5)[0]
    for a, b in zip(f, half, strict=True):
        ha, sa, va = colorsys.rgb_to_hsv(*a)
        hb, sb, vb = colorsys.rgb_to_hsv(*b)
        assert vb == pytest.approx(va, abs=1e-6) and sb == pytest.approx(0.5 * sa, abs=1e-5)
        if sa > 1e-3:
            assert min(abs(hb - ha), 1 - abs(hb - ha)) < 1e-4


def test_bad_parameters_are_clear():
    with pytest.raises(ValueError, match="radius"):
        npr.kuwahara(np.zeros((4, 4, 3)), 0)
    with pytest.raises(ValueError, match="at most 180"):  # its float32 means stay exact
        npr.kuwahara(np.zeros((4, 4, 4), np.uint8), 181)
    with pytest.raises(ValueError, match="out must be"):
        image = np.zeros((4, 4, 4), np.uint8)
        npr.kuwahara(image, 1, out=image)  # the filter reads neighbours: not in place
    with pytest.raises(ValueError, match="factor"):
        npr.vary_saturation(np.zeros((4, 4, 3)), 1.5)
    with pytest.raises(ValueError, match="low_threshold"):
        npr.canny(np.zeros((8, 8)), 1.0, 0.5, 0.2)
    with pytest.raises(TypeError, match="parameters: sigma"):
        npr.CannyFilter(sigmaa=1.0)


def _vtk_image(rgba: np.ndarray):
    from vtkmodules.vtkCommonDataModel import vtkImageData

    src = vtkImageData()
    src.SetDimensions(rgba.shape[1], rgba.shape[0], 1)
    src.SetSpacing(0.5, 0.5, 1.0)
    array_to_image(rgba, src, src)
    return src


def test_filters_chain_in_a_vtk_pipeline():
    from vtkmodules.vtkImagingCore import vtkImageShiftScale

    rgba = np.zeros((48, 64, 4), np.uint8)
    rgba[10:30, 12:50] = (220, 120, 60, 255)
    source = vtkImageShiftScale()  # a VTK filter upstream: identity
    source.SetInputData(_vtk_image(rgba))
    source.SetOutputScalarTypeToUnsignedChar()
    kuwahara = npr.KuwaharaFilter(radius=2)
    kuwahara.SetInputConnection(source.GetOutputPort())
    saturation = npr.SaturationFilter(factor=0.0)
    saturation.SetInputConnection(kuwahara.GetOutputPort())
    canny = npr.CannyFilter(sigma=1.0, line_color=(1.0, 0.0, 0.0))
    canny.SetInputConnection(saturation.GetOutputPort())
    canny.Update()
    out = canny.GetOutputDataObject(0)
    assert out.GetSpacing() == (0.5, 0.5, 1.0) and out.GetDimensions() == (64, 48, 1)
    lines = image_to_array(out)
    expected = npr.canny(npr.luminance(npr.vary_saturation(npr.kuwahara(rgba, 2), 0.0)), 1.0)
    # lines only where the input is drawn (its alpha), red, premultiplied
    assert np.array_equal(lines[..., 3] > 0, expected & (rgba[..., 3] > 0))
    assert lines[..., 3].max() == 255 and np.all(lines[lines[..., 3] > 0, :3] == (255, 0, 0))
    # a parameter change re-executes the pipeline
    canny.low_threshold, canny.high_threshold = 40.0, 50.0
    canny.Update()
    assert lines.any() and not image_to_array(canny.GetOutputDataObject(0)).any()


def test_sobel_and_dog_algorithms_match_the_array_functions(photo):
    grey = (photo * 255).astype(np.uint8)
    rgba = np.dstack([grey, grey, grey, np.full_like(grey, 255)])
    for algorithm, expected in (
        (npr.SobelFilter(threshold=0.6), npr.sobel_edges(npr.luminance(rgba), 0.6)),
        (npr.DifferenceOfGaussiansFilter(sigma=1.5, threshold=0.02),
         npr.dog_edges(npr.luminance(rgba), 1.5, 0.02)),
    ):  # fmt: skip
        algorithm.SetInputDataObject(_vtk_image(rgba))
        algorithm.Update()
        assert np.array_equal(image_to_array(algorithm.GetOutputDataObject(0))[..., 3] > 0, expected)


def test_line_layer_order():
    lines = npr.line_layer(np.ones((2, 2), bool), (1.0, 0.0, 0.0))
    focus = np.full((2, 2, 4), (0, 0, 200, 255), np.uint8)
    front = np.full((2, 2, 4), (0, 240, 0, 255), np.uint8)  # opaque context in front
    final = front.copy()  # an opaque front hides the focus entirely
    assert np.array_equal(npr.over(lines, final)[0, 0], (255, 0, 0, 255))  # lines last: kept
    assert np.array_equal(npr.under_front(lines, final, front)[0, 0], (0, 240, 0, 255))
    # no context in front: both orders show the lines over the focus
    none = np.zeros((2, 2, 4), np.uint8)
    assert np.array_equal(npr.under_front(lines, focus, none), npr.over(lines, focus))


@pytest.mark.parametrize("radius", [1, 3, 10])
def test_uint8_kuwahara_is_the_reference_rounded_and_ties_go_to_the_first_quadrant(radius):
    """Integer window sums: exact, so equal variances are exact ties (on a plane every quadrant
    away from the border has the same variance and its own mean: the first one, top-left, wins);
    the mean rounded half to even as ``np.rint``."""
    rng = np.random.default_rng(radius)
    noisy = rng.integers(0, 256, (21, 26, 4)).astype(np.uint8)
    step = np.zeros((20, 24, 4), np.uint8)
    step[:, 11:] = (200, 90, 30, 255)
    step[13:, :, 1] = 160
    yy, xx = np.mgrid[:20, :24]
    plane = np.dstack([3 * xx + 5 * yy, 2 * xx, 4 * yy, np.full_like(xx, 255)]).astype(np.uint8)
    # the reference's float variances are exact (so are its ties) when n = (r + 1)² is a power of 2
    images = (noisy, step, plane) if radius in (1, 3) else (noisy, step)
    for img in images:
        expected = np.rint(_kuwahara_reference(img, radius)).astype(np.uint8)
        assert np.array_equal(npr.kuwahara(img, radius), expected)
    # pixels kept by the mask are the input's, the others as without it
    keep = rng.random(noisy.shape[:2]) < 0.3
    out = npr.kuwahara(noisy, radius, keep=keep)
    assert np.array_equal(out[keep], noisy[keep])
    assert np.array_equal(out[~keep], npr.kuwahara(noisy, radius)[~keep])


@pytest.mark.parametrize("sigma", [1.0, 2.5])
def test_renormalised_blur_is_skimages_bleed_over_correction(photo, sigma):
    """Canny's blur: taps past the border left out and the rest renormalised, as
    ``skimage.feature.canny`` divides ``gaussian(constant)`` by ``gaussian(ones, constant)``."""
    from fcvr_vtk.npr.blur import gaussian

    expected = filters.gaussian(photo, sigma, mode="constant") / filters.gaussian(
        np.ones_like(photo), sigma, mode="constant"
    )
    assert np.abs(gaussian(photo, sigma, border="renormalised") - expected).max() <= 1e-5
