"""Every 3-D dataset under ../shared/data loads with the expected grid, values and orientation."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import SimpleITK as sitk

from fcvr_vtk.io import LoadWarning, load, scan_dicom

# (path under shared data, dims (x, y, z), spacing mm, dtype, (min, max) or None) — the data README
DATASETS = [
    ("ct-head-64-dicom", (64, 64, 93), (3.2, 3.2, 1.5), "int16", (0, 3926)),
    ("ct-body-512x20-dicom", (512, 512, 20), (0.977, 0.977, 2.0), "int16", (-1024, 1839)),
    ("ct-abdomen-nifti/example_ct.nii.gz", (122, 101, 112), (3, 3, 3), "int32", (-1207, 3382)),
    ("ct-abdomen-nifti/example_ct_sm.nii.gz", (122, 101, 30), (3, 3, 3), None, None),
    ("ct-abdomen-nifti/example_seg.nii.gz", (122, 101, 30), (3, 3, 3), "uint8", None),
    ("ct-lung-mha/3DCT_lung.mha", (115, 157, 129), (1.366, 1.366, 2.5), "int16", (-1255, 1474)),
    ("ct-lung-mha/3DCT_lung_baseline_mask.mha", (115, 157, 129), (1.366, 1.366, 2.5), "uint8", None),
    ("ct-lung-mha/3DCT_lung_baseline_small.mha", (57, 78, 64), (2.732, 2.732, 5.0), "int16", None),
    ("mr-head-nifti-with-masks/MR.nii.gz", (160, 232, 160), (1, 0.898, 0.898), "float32", (0, 512)),
    ("mr-head-nifti-with-masks/masks/Brain.nrrd", (160, 232, 160), (1, 0.898, 0.898), "uint8", None),
    ("mr-head-nifti-with-masks/masks/Skull.nrrd", (160, 232, 160), (1, 0.898, 0.898), "uint8", None),
    ("mr-head-nifti-with-masks/masks/BrainSkull.nrrd", (160, 232, 160), (1, 0.898, 0.898), "uint8", None),
    ("mr-head-4-positions-dicom/HFS", (256, 256, 35), (1.016, 1.016, 4.8), "uint16", None),
    ("mr-head-4-positions-dicom/HFP", (256, 256, 35), (1.016, 1.016, 4.8), "uint16", None),
    ("mr-head-4-positions-dicom/HFDL", (256, 256, 35), (1.016, 1.016, 4.8), "uint16", None),
    ("mr-head-4-positions-dicom/HFDR", (256, 256, 35), (1.016, 1.016, 4.8), "uint16", None),
    # 55 slices 2.5 mm apart with one missing: resampled onto 56 even slices (test below)
    ("mr-brain-multiseries-dicom", (384, 512, 56), (0.43, 0.43, 2.5), "uint16", None),
    ("classic/engine.vti", (256, 256, 128), (1, 1, 1), "uint8", None),
    ("classic/aneurism.vti", (256, 256, 256), (1, 1, 1), "uint8", None),
    ("classic/tooth.nrrd", (103, 94, 161), (1, 1, 1), "uint8", None),
]


@pytest.mark.parametrize("rel, dims, spacing, dtype, value_range", DATASETS, ids=[d[0] for d in DATASETS])
def test_dataset_grid(shared_data, rel, dims, spacing, dtype, value_range):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LoadWarning)  # the multi-series folder warns; tested below
        v = load(shared_data / rel)
    assert v.dimensions == dims
    np.testing.assert_allclose(v.spacing, spacing, rtol=0.01)
    if dtype:
        assert str(v.dtype) == dtype
    if value_range:
        assert v.value_range == value_range
    assert np.allclose(v.direction.T @ v.direction, np.eye(3), atol=1e-5)
    assert v.identity is not None and "identity" not in v.metadata


def test_ct_values_are_hounsfield_with_window(shared_data):
    """ct-body stores raw values 0..2863 with Rescale Intercept -1024: air must come out at -1024."""
    v = load(shared_data / "ct-body-512x20-dicom")
    assert v.modality == "CT" and v.metadata["units"] == "HU"
    assert v.metadata["rescale"] == {"slope": 1.0, "intercept": -1024.0}
    assert v.value_range[0] == -1024
    assert v.metadata["window"] == {"center": 40.0, "width": 300.0}
    assert len(v.metadata["window_presets"]) == 2


def test_volume_shares_the_reader_buffer(shared_data):
    """No copy between SimpleITK and the Volume, and the buffer outlives the reader's image."""
    v = load(shared_data / "ct-lung-mha/3DCT_lung.mha")
    assert v.array.base is not None and not v.array.flags.owndata
    reference = sitk.GetArrayFromImage(sitk.ReadImage(str(shared_data / "ct-lung-mha/3DCT_lung.mha")))
    np.testing.assert_array_equal(v.array, reference)
    img = v.to_vtk()
    assert img.GetPointData().GetScalars().GetNumberOfTuples() == v.array.size


def test_multiseries_lists_all_and_defaults_to_largest(shared_data):
    folder = shared_data / "mr-brain-multiseries-dicom"
    found = scan_dicom(folder)
    volumes = [s for s in found if s.is_volume]
    assert sorted(s.dims for s in volumes) == [(192, 192, 175), (384, 512, 55)]
    assert len(found) == 4  # plus two single-slice maps
    assert {u.path.name for u in found.unreadable} >= {"README.md", "mesh.stl"}
    with pytest.warns(LoadWarning, match="uneven slice spacing"):
        default = load(found)
    assert default.metadata["grid"]["source_dims"] == [384, 512, 55]  # 10.8 M voxels against 6.5 M
    t1 = next(s for s in found if s.dims == (192, 192, 175))
    with pytest.warns(LoadWarning, match="uneven slice spacing"):
        by_uid = load(folder, series=t1.uid)
    assert by_uid.dimensions == (192, 192, 176)  # 1 mm slices, one missing
    np.testing.assert_allclose(by_uid.spacing, (1.146, 1.146, 1.0), rtol=0.01)
    with pytest.warns(LoadWarning):
        by_index = load(found, series=list(found).index(t1))
    assert by_index.metadata["series_uid"] == t1.uid


@pytest.mark.parametrize(
    "which, low, high", [("mocoMEMPRAGE_220FOV RMS", 1.0, 2.0), ("AX FSE T2", 2.5, 5.0)]
)
def test_uneven_spacing_warns_with_measured_range(shared_data, which, low, high):
    found = scan_dicom(shared_data / "mr-brain-multiseries-dicom")
    uid = next(s.uid for s in found if s.description == which)
    with pytest.warns(LoadWarning) as caught:
        v = load(found, series=uid)
    (text,) = v.metadata["warnings"]
    assert f"gaps from {low:g} to {high:g} mm" in text and "missing slices" in text
    assert f"resampled onto even {low:g} mm slices" in text
    assert any(text in str(w.message) for w in caught)
    assert v.metadata["grid"]["resampled"] and v.metadata["grid"]["irregular"] == ["uneven slice spacing"]
    # every stored slice sits on the even grid unchanged; the missing one is bridged by the
    # mean of its neighbours
    with pytest.warns(LoadWarning, match="used as the volume's slice spacing"):
        raw = load(found, series=uid, raw_grid=True)
    assert raw.dimensions[2] == found.select(uid).slices and not raw.metadata["grid"]["resampled"]
    assert v.dimensions[2] == raw.dimensions[2] + 1 and np.allclose(v.origin, raw.origin, atol=1e-6)
    same = [next(K for K in range(v.dimensions[2]) if np.array_equal(v.array[K], s)) for s in raw.array]
    (gap,) = [K for K in range(v.dimensions[2]) if K not in same]
    bridge = (v.array[gap - 1].astype(float) + v.array[gap + 1]) / 2
    assert same == sorted(same) and np.abs(v.array[gap] - bridge).max() <= 0.5


def test_window_comes_from_the_middle_image(shared_data):
    """Siemens sets a window per image; HFDL's first slice lies outside the head (4 / 8)."""
    v = load(shared_data / "mr-head-4-positions-dicom/HFDL")
    assert v.metadata["window"] == {"center": 647.0, "width": 1293.0}


def test_even_series_do_not_warn(shared_data):
    with warnings.catch_warnings():
        warnings.simplefilter("error", LoadWarning)
        v = load(shared_data / "mr-head-4-positions-dicom/HFS")
    assert v.metadata["warnings"] == []


def test_dicom_direction_follows_image_orientation(shared_data):
    """Sagittal slices: rows run posterior (+y in LPS), columns inferior (-z), slices along
    row x column = -x; the origin is the first slice's ImagePositionPatient."""
    v = load(shared_data / "mr-head-4-positions-dicom/HFS")
    np.testing.assert_allclose(v.direction, [[0, 0, -1], [1, 0, 0], [0, -1, 0]], atol=1e-6)
    k_positions = v.index_to_world(np.array([[0, 0, 0], [0, 0, 34]]))
    assert k_positions[0, 0] > k_positions[1, 0]  # slices run from left to right


def _registered(fixed: sitk.Image, moving: sitk.Image) -> tuple[float, float]:
    """Rigid registration from the identity rotation (centroids aligned): (rotation in degrees,
    correlation reached)."""

    def centroid(im: sitk.Image) -> np.ndarray:
        k, j, i = np.nonzero(sitk.GetArrayViewFromImage(im) > 0.15)
        pts = np.c_[i, j, k][::50].astype(float)
        return np.array([im.TransformContinuousIndexToPhysicalPoint(tuple(p)) for p in pts]).mean(0)

    cf, cm = centroid(fixed), centroid(moving)
    transform = sitk.Euler3DTransform()
    transform.SetCenter(tuple(cf))
    transform.SetTranslation(tuple(cm - cf))
    reg = sitk.ImageRegistrationMethod()
    reg.SetMetricAsCorrelation()
    reg.SetMetricSamplingStrategy(reg.RANDOM)
    reg.SetMetricSamplingPercentage(0.1, seed=1)
    reg.SetOptimizerAsRegularStepGradientDescent(learningRate=1.0, minStep=1e-3, numberOfIterations=100)
    reg.SetOptimizerScalesFromPhysicalShift()
    reg.SetShrinkFactorsPerLevel([4, 2])
    reg.SetSmoothingSigmasPerLevel([2, 1])
    reg.SetInitialTransform(transform, inPlace=True)
    reg.SetInterpolator(sitk.sitkLinear)
    reg.Execute(fixed, moving)
    r = np.asarray(transform.GetMatrix()).reshape(3, 3)
    return float(np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))), -reg.GetMetricValue()


def _patient_image(v, direction=None) -> sitk.Image:
    a = v.array.astype(np.float32)
    im = sitk.GetImageFromArray(a / np.percentile(a, 99))
    im.SetSpacing(v.spacing)
    im.SetOrigin(v.origin)
    im.SetDirection(tuple(np.ravel(v.direction if direction is None else direction)))
    return im


def test_four_patient_positions_agree_in_patient_space(shared_data):
    """One head scanned supine, prone and on either side: placed by their direction matrices,
    the volumes must match HFS up to the head's own small tilt.

    Tolerance: a rigid registration started from the *identity rotation* reaches a correlation
    of 0.88-0.95 with 5-20 degrees of residual rotation (the volunteer's head is not held in
    exactly the same pose). The same start on a volume turned 180 degrees (what a loader that
    loses a direction sign produces; checked below) gets stuck at a correlation under 0.5.
    So >= 0.8 and <= 30 degrees accept real pose differences and reject any orientation error,
    which is at least 90 degrees.
    """
    base = shared_data / "mr-head-4-positions-dicom"
    volumes = {p: load(base / p) for p in ("HFS", "HFP", "HFDL", "HFDR")}
    fixed = _patient_image(volumes["HFS"])
    for position in ("HFP", "HFDL", "HFDR"):
        angle, correlation = _registered(fixed, _patient_image(volumes[position]))
        assert correlation >= 0.8 and angle <= 30, (position, angle, correlation)
    wrong = volumes["HFP"].direction @ np.diag([1.0, -1.0, -1.0])
    _, correlation = _registered(fixed, _patient_image(volumes["HFP"], wrong))
    assert correlation < 0.6
