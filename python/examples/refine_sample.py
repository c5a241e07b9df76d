"""Refines a real aerial LiDAR sample and prints what happened.

    python python/examples/refine_sample.py [INPUT.las|.laz] [OUTPUT.las|.laz]

Default input: house_lastools.las of the shared samples. The file is refined through
lidar_refine.refine_file (every attribute kept), then the same points through the numpy API.
"""

import sys
from pathlib import Path

import laspy
import numpy as np

import lidar_refine as lr

here = Path(__file__).resolve()
default = here.parents[3] / "shared" / "data" / "real" / "house_lastools.las"
source = Path(sys.argv[1]) if len(sys.argv) > 1 else default
target = Path(sys.argv[2]) if len(sys.argv) > 2 else Path("refined_sample.laz")

report = lr.refine_file(source, target, las_1_4=True)  # LAS 1.2 input: keep normals, labels
print(f"{source.name}: {report['input_points']:,} points, {report['refined_points']:,} refined "
      f"on {report['backend']}, {report['inserted_points']:,} inserted -> {target}")
print(f"  spacing {report['spacing_m']:.3f} m, {report['roof_blocks']} roof blocks, "
      f"{report['boundary_points']:,} boundary points")
for stage in report["stages"]:
    print(f"  {stage['name']:<32} {stage.get('seconds', 0.0):7.3f} s")

las = laspy.read(source)
result = lr.refine(np.column_stack([las.x, las.y, las.z]),
                   classification=np.asarray(las.classification), steps="smooth")
moved = np.linalg.norm(result.xyz[: result.original_count] - np.column_stack([las.x, las.y, las.z]),
                       axis=1)
print(f"smoothing alone through the numpy API: median move {np.median(moved[moved > 0]):.3f} m, "
      f"{np.count_nonzero(result.labels == lr.BOUNDARY):,} boundary points")
