"""The numpy API: results, round trips, parameters and bad input."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import lidar_refine as lr


@pytest.fixture(scope="module")
def gable():
    return lr.synth("gable", seed=3)


def test_refine_returns_every_point_with_normals_labels_and_sources(gable):
    xyz = gable["xyz"]
    result = lr.refine(xyz, steps=("smooth", "upsample"), backend="serial")
    n = xyz.shape[0]
    assert result.original_count == n
    assert result.inserted_count > 0
    m = result.xyz.shape[0]
    assert result.normals.shape == (m, 3) and result.labels.shape == (m,)
    np.testing.assert_allclose(np.linalg.norm(result.normals, axis=1), 1.0, atol=1e-9)
    assert set(np.unique(result.labels[:n])) <= {lr.INTERIOR, lr.BOUNDARY}
    assert set(np.unique(result.labels[n:])) <= {lr.INSERTED_INTERIOR, lr.INSERTED_BOUNDARY}
    np.testing.assert_array_equal(result.source_index[:n], np.arange(n))
    # An inserted point's source is an input point close to it (within the gap it fills).
    sources = result.source_index[n:]
    assert sources.max() < n
    gaps = np.linalg.norm(result.xyz[n:] - result.xyz[sources], axis=1)
    assert gaps.max() < 4 * gable["nominal_spacing"]
    # Smoothing moved points by noise-sized amounts, not more.
    assert np.abs(result.xyz[:n] - xyz).max() < 1.0
    stages = [stage["name"] for stage in result.report["stages"]]
    assert "normal_smoothing" in stages and "interior_upsampling" in stages


def test_unselected_classes_are_returned_unchanged():
    tile = lr.synth("tile", points=20000, seed=2)
    xyz, classes = tile["xyz"], tile["classification"]
    result = lr.refine(xyz, classification=classes, steps="smooth", backend="serial")
    ground = classes == 2
    assert ground.any() and (classes == 6).any()
    np.testing.assert_array_equal(result.xyz[: xyz.shape[0]][ground], xyz[ground])
    assert np.any(result.xyz[: xyz.shape[0]][~ground] != xyz[~ground])
    np.testing.assert_array_equal(result.classification[: xyz.shape[0]], classes)


def test_results_are_deterministic_and_equal_on_both_backends(gable):
    first = lr.refine(gable["xyz"], steps="smooth", backend="serial")
    second = lr.refine(gable["xyz"], steps="smooth", backend="serial")
    np.testing.assert_array_equal(first.xyz, second.xyz)
    engine = lr.refine(gable["xyz"], steps="smooth", backend="opencl")
    assert engine.report["backend"].startswith("opencl")
    # The equivalence tolerance of the C++ suite: 1 mm on positions.
    assert np.abs(engine.xyz - first.xyz).max() < 1e-3


def test_parameters_are_the_command_lines_with_its_messages(gable, cli, tmp_path):
    xyz = gable["xyz"]
    with pytest.raises(lr.ParameterError) as python_error:
        lr.refine(xyz, beta=-1)
    cloud = tmp_path / "gable.xyz"
    np.savetxt(cloud, xyz)
    completed = subprocess.run([cli, "refine", str(cloud), str(tmp_path / "o.xyz"), "--beta", "-1"],
                               capture_output=True, text=True)
    assert completed.returncode == 2
    assert str(python_error.value) in completed.stderr
    with pytest.raises(lr.ParameterError, match="unknown parameter 'betta'"):
        lr.refine(xyz, betta=2)
    with pytest.raises(lr.ParameterError, match="expected a number"):
        lr.refine(xyz, normal_k="16")
    with pytest.raises(lr.ParameterError, match="--steps"):
        lr.refine(xyz, steps="smooth,sharpen")
    with pytest.raises(lr.ParameterError, match="--backend"):
        lr.refine(xyz, backend="gpu")
    with pytest.raises(lr.ParameterError, match=r"upsampling.gamma = 1e-07 is outside \[0.05 s"):
        lr.refine(xyz, gamma=1e-7)
    with pytest.raises(lr.ParameterError, match="within 100x of the estimate"):
        lr.refine(xyz, spacing=1e9)
    with pytest.raises(lr.ParameterError, match="force: expected True or False"):
        lr.refine(xyz, spacing=1e9, force=1)
    with pytest.raises(lr.InputError, match="would need about .* raise --max-memory"):
        lr.refine(xyz, max_memory=1e-6)
    forced = lr.refine(xyz, steps="smooth", backend="serial", spacing=150.0, force=True)
    assert forced.report["spacing_m"] == 150.0
    # Parameters take effect: fewer passes move the points less far from the input (with noise:
    # on the clean gable smoothing leaves the faces where they are).
    noisy = lr.synth("gable", seed=3, noise=0.1)["xyz"]
    one = lr.refine(noisy, steps="smooth", backend="serial", normal_iterations=1,
                    position_iterations=1)
    eight = lr.refine(noisy, steps="smooth", backend="serial")
    assert np.abs(one.xyz - noisy).mean() < np.abs(eight.xyz - noisy).mean()
    assert lr.synth("gable", sampling="scanlines", scan_degrees=45.0, seed=3)["xyz"].shape[0] > 0
    with pytest.raises(lr.ParameterError, match="scanline_degrees"):
        lr.synth("gable", sampling="scanlines", scan_degrees=95.0)
    assert one.report["parameters"]["position_iterations"] == 1


@pytest.mark.parametrize(
    "xyz, message",
    [
        (np.zeros((0, 3)), "empty"),
        (np.zeros((5, 2)), r"shape \(n, 3\)"),
        (np.zeros(9), r"shape \(n, 3\)"),
        (np.array([["a", "b", "c"]]), "numeric"),
        (np.array([[0.0, 0.0, 0.0], [1.0, np.nan, 0.0]]), "point 1 has a non-finite"),
        (np.array([[0.0, 0.0, 0.0], [np.inf, 0.0, 0.0]]), "point 1 has a non-finite"),
    ],
)
def test_bad_arrays_raise_input_errors(xyz, message):
    with pytest.raises(lr.InputError, match=message):
        lr.refine(xyz)


def test_bad_companions_raise_input_errors(gable):
    xyz = gable["xyz"]
    with pytest.raises(lr.InputError, match="normals: 3 rows"):
        lr.refine(xyz, normals=np.zeros((3, 3)))
    with pytest.raises(lr.InputError, match="classification: expected integer"):
        lr.refine(xyz, classification=np.zeros(xyz.shape[0]))
    with pytest.raises(lr.InputError, match="0-255"):
        lr.refine(xyz, classification=np.full(xyz.shape[0], 300))
    with pytest.raises(lr.InputError, match="classes"):
        lr.refine(xyz, classification=np.full(xyz.shape[0], 2), classes=[6])


def test_tiny_and_duplicate_clouds_finish_with_defined_results():
    one = lr.refine(np.array([[1.0, 2.0, 3.0]]), backend="serial")
    assert one.xyz.shape == (1, 3) and one.labels.tolist() == [lr.BOUNDARY]
    with pytest.warns(RuntimeWarning, match="49 points repeat the exact position"):
        same = lr.refine(np.ones((50, 3)), backend="serial")
    np.testing.assert_array_equal(same.xyz[:50], np.ones((50, 3)))
    assert same.report["duplicate_points"] == 49


def test_stage_functions(gable):
    xyz = gable["xyz"]
    spacing = lr.estimate_spacing(xyz)
    assert abs(spacing["spacing"] - gable["nominal_spacing"]) < 0.1 * gable["nominal_spacing"]
    normals = lr.estimate_normals(xyz, backend="serial")
    assert normals.shape == xyz.shape and (normals[:, 2] > 0).all()
    boundary = lr.detect_boundary(xyz, normals=normals, backend="serial")
    assert boundary["roof_block_count"] >= 1
    assert 0 < boundary["boundary"].sum() < 0.5 * xyz.shape[0]


def test_warnings_of_the_library_become_python_warnings(gable):
    xyz = gable["xyz"]
    normals = np.tile([0.0, 0.0, 3.0], (xyz.shape[0], 1))  # not of unit length
    with pytest.warns(RuntimeWarning, match="not of unit length"):
        lr.refine(xyz, normals=normals, steps="smooth", backend="serial")


def test_synth_and_devices():
    plane = lr.synth("plane", density=1.0)
    assert plane["xyz"].shape[1] == 3 and plane["name"] == "plane"
    with pytest.raises(lr.ParameterError, match="unknown scene"):
        lr.synth("castle")
    listed = lr.devices()
    assert listed and all("description" in d for d in listed)


def test_the_gil_is_released_while_refining():
    import threading

    tile = lr.synth("tile", points=60000, seed=4)
    done = threading.Event()
    ticks = 0

    def work():
        lr.refine(tile["xyz"], steps="smooth", backend="serial")
        done.set()

    thread = threading.Thread(target=work)
    thread.start()
    while not done.is_set():
        ticks += 1
        done.wait(0.001)
    thread.join()
    assert ticks > 20  # the main thread kept running during the seconds of work


def test_python_m_runs_the_command_line():
    completed = subprocess.run([sys.executable, "-m", "lidar_refine", "--version"],
                               capture_output=True, text=True)
    assert completed.returncode == 0 and completed.stdout.startswith("lidar-refine ")
    completed = subprocess.run([sys.executable, "-m", "lidar_refine", "refine", "--no-such"],
                               capture_output=True, text=True)
    assert completed.returncode == 2 and "lidar-refine: error:" in completed.stderr
