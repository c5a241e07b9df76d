"""Shared inputs: the real samples' folder, a small crop of a real survey, the C++ program."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import laspy
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("LIDAR_REFINE_DATA_DIR", REPO.parent / "shared" / "data" / "real"))


@pytest.fixture(scope="session")
def house_las() -> laspy.LasData:
    """house_lastools.las (LAS 1.2, point format 1, 57,084 points of a survey)."""
    path = DATA / "house_lastools.las"
    if not path.is_file():
        pytest.fail(f"the real samples are missing: {path} (set LIDAR_REFINE_DATA_DIR)")
    return laspy.read(path)


@pytest.fixture(scope="session")
def house_crop(house_las: laspy.LasData) -> laspy.LasData:
    """A 24 x 24 m window around the house's building points: a few thousand points, roofs and
    ground, fast enough to refine many times."""
    building = house_las.classification == 6
    cx = float(np.median(house_las.x[building]))
    cy = float(np.median(house_las.y[building]))
    keep = (np.abs(house_las.x - cx) < 12.0) & (np.abs(house_las.y - cy) < 12.0)
    crop = laspy.LasData(house_las.header)
    crop.points = house_las.points[keep].copy()
    return crop


@pytest.fixture(scope="session")
def cli() -> str:
    """The C++ command line built by tools/build.sh (build/lidar-refine)."""
    path = os.environ.get("LIDAR_REFINE_CLI", str(REPO / "build" / "lidar-refine"))
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        found = shutil.which("lidar-refine")
        if not found:
            pytest.fail(f"the C++ command line is missing: {path} (build it or set LIDAR_REFINE_CLI)")
        path = found
    return path


def run(args, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)
