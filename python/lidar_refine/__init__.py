"""lidar_refine: feature-enhancing refinement of aerial LiDAR building points (Gao & Neumann,
"Feature enhancing aerial LiDAR point cloud refinement") over numpy arrays, and LAS / LAZ files
through laspy. The C++ library does the work, on OpenCL where a device exists.

    import lidar_refine
    result = lidar_refine.refine(xyz, classification=classes)   # (n, 3) metres in
    result.xyz, result.normals, result.labels, result.source_index, result.report
    lidar_refine.refine_file("tile.laz", "tile_refined.laz")
"""

from . import _core
from ._api import (
    BOUNDARY,
    INSERTED_BOUNDARY,
    INSERTED_FEATURE,
    INSERTED_INTERIOR,
    INTERIOR,
    RefineResult,
    detect_boundary,
    devices,
    estimate_normals,
    estimate_spacing,
    refine,
    synth,
)
from ._errors import DeviceError, Error, FileError, InputError, ParameterError
from ._files import main, refine_file
from ._flags import parameter_help

__version__: str = _core.version

__all__ = [
    "BOUNDARY", "INSERTED_BOUNDARY", "INSERTED_FEATURE", "INSERTED_INTERIOR", "INTERIOR",
    "DeviceError", "Error", "FileError", "InputError", "ParameterError", "RefineResult",
    "detect_boundary", "devices", "estimate_normals", "estimate_spacing", "main",
    "parameter_help", "refine", "refine_file", "synth",
]
