#!/usr/bin/env python3
"""Python's overhead over the C++ command line: the same refine of one file through
`build/lidar-refine refine`, through lidar_refine.refine_file, and through the numpy API
(laspy read + refine() on arrays), alternated for ROUNDS rounds, wall seconds each.

    python tools/python_overhead.py [INPUT.las] [ROUNDS]     (default: the Delft AHN3 crop, 2)

Run it with the virtual environment's python (tools/test_python.sh makes build-python/venv).
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import laspy
import numpy as np

import lidar_refine as lr

repo = Path(__file__).resolve().parents[1]
source = Path(sys.argv[1]) if len(sys.argv) > 1 else repo.parent / "shared/data/real/delft_ahn3_crop.las"
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 2
cli = repo / "build" / "lidar-refine"


def timed(action):
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


with tempfile.TemporaryDirectory() as folder:
    out = Path(folder)

    def by_cli():
        subprocess.run([cli, "refine", source, out / "cli.las", "--quiet"], check=True)

    def by_file():
        lr.refine_file(source, out / "python.las")

    def by_arrays():
        las = laspy.read(source)
        lr.refine(np.column_stack([las.x, las.y, las.z]),
                  classification=np.asarray(las.classification))

    results = {"cli": [], "refine_file": [], "refine (arrays)": []}
    for _ in range(rounds):
        results["cli"].append(timed(by_cli))
        results["refine_file"].append(timed(by_file))
        results["refine (arrays)"].append(timed(by_arrays))

print(f"{source.name}, {rounds} rounds alternated, wall seconds:")
best_cli = min(results["cli"])
for name, seconds in results.items():
    ratio = min(seconds) / best_cli
    print(f"  {name:<16} {' / '.join(f'{s:.2f}' for s in seconds)}  best {min(seconds):.2f} "
          f"({100 * (ratio - 1):+.1f}% over the command line)")
