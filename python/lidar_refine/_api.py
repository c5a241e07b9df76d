"""The numpy API: refine(), the stage functions, synth() and devices()."""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Union

import numpy as np

from . import _core
from ._arrays import optional_classification, optional_normals, points_array
from ._flags import StepsLike, parameter_flags, run_flags


def _warn_from_library() -> None:
    for message in _core.take_warnings():
        warnings.warn(message, RuntimeWarning, stacklevel=4)


def _call(function, *args):
    try:
        return function(*args)
    finally:
        _warn_from_library()


# Label values, as in the PLY property `label` and the LAS extra bytes field `label`.
INTERIOR, BOUNDARY, INSERTED_INTERIOR, INSERTED_BOUNDARY, INSERTED_FEATURE = range(5)


@dataclass
class RefineResult:
    """What refine() returns. Rows [0, original_count) are the input points in input order (moved
    where the filters moved them); inserted points follow.

    xyz: (m, 3) float64, metres, in the input's coordinates.
    normals: (m, 3) float64 unit normals.
    labels: (m,) uint8: 0 interior, 1 boundary, 2 inserted interior, 3 inserted boundary,
        4 inserted feature point.
    source_index: (m,) uint32: for an input point its own row, for an inserted point the input
        point it was inserted next to (whose attributes a file writer copies).
    classification: (m,) uint8 or None: the input's classes, inserted points taking their
        source point's.
    report: the JSON report of `lidar-refine refine --report` as a dict (stage names, counts,
        seconds, the parameters used).
    """

    xyz: np.ndarray
    normals: Optional[np.ndarray]
    labels: np.ndarray
    source_index: np.ndarray
    classification: Optional[np.ndarray]
    original_count: int
    report: Dict[str, Any] = field(repr=False)

    @property
    def inserted_count(self) -> int:
        """Number of inserted points."""
        return int(self.xyz.shape[0] - self.original_count)


def refine(
    xyz: Any,
    normals: Any = None,
    classification: Any = None,
    classes: Optional[Union[str, Iterable[int]]] = None,
    steps: StepsLike = ("smooth", "upsample", "enhance"),
    backend: str = "auto",
    device: Optional[str] = None,
    **params: float,
) -> RefineResult:
    """Refines a point cloud: the command line's `refine` on arrays.

    xyz: (n, 3) coordinates in metres (any numeric dtype; copied once into the library).
    normals: optional (n, 3) normals; estimated by PCA when absent (zero rows are estimated).
    classification: optional (n,) ASPRS class codes; with `classes` they choose the points
        refined, the others are returned unchanged.
    classes: class codes to refine, "all", or None for the command line's rule (6, building,
        when any point has it, otherwise every point).
    steps: any of "smooth", "upsample", "enhance" (a sequence or a comma string).
    backend: "auto" (OpenCL when a device exists, else the serial reference; the reference also
        below 20,000 points on a CPU device, 60,000 where no kernel binaries are kept), "serial"
        or "opencl"; device: an OpenCL device index or part of its name.
    params: the command line's parameters by name, underscores for dashes: spacing (m),
        beta, height_tolerance (m), theta_c_deg, sigma_g_deg, normal_k, normal_iterations,
        position_iterations, boundary_direction_iterations, boundary_position_iterations,
        boundary_push, gamma (m), gamma_max (m), gamma_enhance (m), theta_min_deg, max_insertions,
        min_separation, separation_height, enhance_min_separation; force=True accepts a spacing more than 100x
        from the estimate. Defaults as `lidar-refine refine --help`.

    The GIL is released while the library works. Raises ParameterError, InputError or
    DeviceError with the library's messages; the library's warnings become RuntimeWarnings.
    """
    points = points_array(xyz)
    n = points.shape[0]
    flags = run_flags(steps=steps, classes=classes, backend=backend, device=device, params=params)
    out = _call(
        _core.refine_arrays,
        points,
        optional_normals(normals, n),
        optional_classification(classification, n),
        flags,
    )
    return RefineResult(
        xyz=out["xyz"],
        normals=out["normals"],
        labels=out["labels"],
        source_index=out["source_index"],
        classification=out["classification"],
        original_count=int(out["original_count"]),
        report=json.loads(out["report_json"]),
    )


def estimate_spacing(xyz: Any, **params: float) -> Dict[str, float]:
    """The point spacing s (metres) of algorithm.md D2: sqrt(occupied x-y area / distinct points),
    checked against the neighbour distances where the points cover little area. Returns a dict:
    spacing (m), area (m^2), duplicates and distinct (point counts), inner_fraction (share of
    occupied cells with four occupied neighbours), neighbour_spacing (m, 0 when not checked),
    from_neighbours (whether the check replaced the area estimate)."""
    return _call(_core.spacing_of, points_array(xyz), parameter_flags(params))


def estimate_normals(xyz: Any, backend: str = "auto", device: Optional[str] = None,
                     **params: float) -> np.ndarray:
    """Unit PCA normals (n, 3), oriented upwards, of the k nearest or the radius-r neighbours
    (normal_k, beta and spacing as in refine())."""
    return _call(_core.normals_of, points_array(xyz),
                 run_flags(backend=backend, device=device, params=params))


def detect_boundary(xyz: Any, normals: Any = None, backend: str = "auto",
                    device: Optional[str] = None, **params: float) -> Dict[str, Any]:
    """Roof blocks and boundary points (algorithm.md sections 1.1-1.2). Returns a dict:
    boundary ((n,) bool), largest_gap ((n,) radians), roof_blocks ((n,) int32 block ids),
    roof_block_count, normals ((n, 3), estimated when not given)."""
    points = points_array(xyz)
    return _call(_core.boundary_of, points, optional_normals(normals, points.shape[0]),
                 run_flags(backend=backend, device=device, params=params))


def synth(scene: str, *, density: Optional[float] = None, sampling: Optional[str] = None,
          noise: Optional[float] = None, seed: Optional[int] = None, keep: Optional[float] = None,
          holes: Optional[int] = None, offset: Optional[Iterable[float]] = None,
          points: Optional[int] = None, scan_degrees: Optional[float] = None) -> Dict[str, Any]:
    """A synthetic scene of `lidar-refine synth` (plane, gable, hip, l-shape, round, wedge,
    two-blocks, square-hole, nonuniform-plane, tile) with the same options: density
    (points / m^2), sampling (grid, jitter, random, scanlines), noise (m), seed, keep (fraction),
    holes, offset (x, y, z metres), points (tile size), scan_degrees (scan-line angle off x). Returns a dict: xyz ((n, 3) metres),
    classification ((n,) uint8: 6 roof, 2 ground), name, nominal_spacing (m)."""
    flags: List[str] = []
    for flag, value in (("--density", density), ("--sampling", sampling), ("--noise", noise),
                        ("--seed", seed), ("--keep", keep), ("--holes", holes),
                        ("--points", points), ("--scan-degrees", scan_degrees)):
        if value is not None:
            flags += [flag, str(value)]
    if offset is not None:
        flags += ["--offset", *[repr(float(v)) for v in offset]]
    out = _call(_core.synth_scene, scene, flags)
    return {key: out[key] for key in ("xyz", "classification", "name", "nominal_spacing")}


def devices() -> List[Dict[str, Any]]:
    """The OpenCL devices (index, platform, name, type, version, compute_units,
    global_memory_bytes, description); empty when no OpenCL platform is installed."""
    return _call(_core.devices)
