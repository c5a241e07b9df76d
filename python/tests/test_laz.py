"""LAS and LAZ through laspy: every dimension of every original point kept bit for bit, in
point formats 1, 3, 6, 7 and 8 with extra bytes; the same points as the C++ command line."""

from __future__ import annotations

import json
import sys

import laspy
import numpy as np
import pytest

import lidar_refine as lr
from conftest import run
from laspy.vlrs.vlrlist import VLRList

RD_NEW_WKT = ('PROJCS["Amersfoort / RD New",GEOGCS["Amersfoort",DATUM["Amersfoort",'
              'SPHEROID["Bessel 1841",6377397.155,299.1528128]],PRIMEM["Greenwich",0],'
              'UNIT["degree",0.0174532925199433]],PROJECTION["Oblique_Stereographic"],'
              'UNIT["metre",1],AUTHORITY["EPSG","28992"]]')


def survey_file(crop: laspy.LasData, point_format: int) -> laspy.LasData:
    """The crop's points in `point_format` with every field filled (colour, NIR, GPS time,
    flags) and two extra bytes dimensions, as a survey delivers them."""
    version = "1.4" if point_format >= 6 else "1.2"
    header = laspy.LasHeader(point_format=point_format, version=version)
    header.scales = crop.header.scales
    header.offsets = crop.header.offsets
    header.add_extra_dims([
        laspy.ExtraBytesParams(name="amplitude", type=np.float32, description="echo amplitude"),
        laspy.ExtraBytesParams(name="quality", type=np.uint16),
    ])
    las = laspy.LasData(header)
    n = len(crop.points)
    rng = np.random.default_rng(point_format)
    las.X, las.Y, las.Z = crop.X, crop.Y, crop.Z
    las.intensity = crop.intensity
    las.classification = crop.classification
    las.return_number = np.minimum(crop.return_number, 5)
    las.number_of_returns = np.minimum(crop.number_of_returns, 5)
    las.gps_time = crop.gps_time + rng.random(n)
    las.point_source_id = rng.integers(0, 65535, n)
    las.user_data = rng.integers(0, 255, n)
    if "red" in las.point_format.dimension_names:
        las.red, las.green, las.blue = (rng.integers(0, 65535, n) for _ in range(3))
    if "nir" in las.point_format.dimension_names:
        las.nir = rng.integers(0, 65535, n)
    las.amplitude = rng.random(n).astype(np.float32)
    las.quality = rng.integers(0, 65535, n)
    las.vlrs.append(laspy.VLR(user_id="survey_test", record_id=7, description="kept",
                              record_data=b"a VLR of the survey"))
    if point_format >= 6:
        las.vlrs.append(laspy.vlrs.known.WktCoordinateSystemVlr(RD_NEW_WKT))
        las.header.global_encoding.wkt = True
        las.evlrs = VLRList([laspy.VLR(user_id="survey_test", record_id=9, description="EVLR",
                                       record_data=bytes(range(256)) * 4)])
    return las


def records_of(las: laspy.LasData):
    return las.points.array


@pytest.mark.parametrize("point_format", [1, 3, 6, 7, 8])
def test_laz_round_trip_keeps_every_dimension(house_crop, tmp_path, point_format):
    source = tmp_path / f"survey_{point_format}.laz"
    survey_file(house_crop, point_format).write(source)
    target = tmp_path / f"refined_{point_format}.laz"
    report = lr.refine_file(source, target, steps="smooth,upsample", las_1_4=True)
    before, after = laspy.read(source), laspy.read(target)
    n = len(before.points)
    assert report["input_points"] == n and report["inserted_points"] > 0
    assert len(after.points) == report["output_points"] > n
    assert after.header.point_format.id == point_format
    moved_only = {"X", "Y", "Z"}
    for name in before.point_format.dimension_names:
        if name in moved_only:
            continue
        np.testing.assert_array_equal(after[name][:n], before[name], err_msg=name)
    # Points of other classes are not refined: not even their coordinates change.
    other = np.asarray(before.classification) != 6
    assert other.any()
    for name in moved_only:
        np.testing.assert_array_equal(np.asarray(after[name][:n])[other],
                                      np.asarray(before[name])[other], err_msg=name)
    # Inserted points carry the synthetic flag; normals and labels come as extra bytes.
    assert np.all(np.asarray(after.synthetic[n:]))
    assert not np.any(np.asarray(after.synthetic[:n]))
    for name in ("NormalX", "NormalY", "NormalZ", "label"):
        assert name in after.point_format.extra_dimension_names
    assert set(np.unique(np.asarray(after.label[n:]))) <= {2, 3}
    kept = [v for v in after.vlrs if v.user_id == "survey_test"]
    assert len(kept) == 1 and kept[0].record_data == b"a VLR of the survey"
    if point_format >= 6:
        wkt = [v for v in after.vlrs if isinstance(v, laspy.vlrs.known.WktCoordinateSystemVlr)]
        assert len(wkt) == 1 and wkt[0].string == RD_NEW_WKT
        assert after.header.global_encoding.wkt
        assert [(e.user_id, e.record_id, e.record_data) for e in after.evlrs] == [
            ("survey_test", 9, bytes(range(256)) * 4)]


def test_laz_goes_the_way_of_the_command_lines_las(house_crop, tmp_path, cli):
    """LAZ through Python and LAS through the C++ program give the same records, and the arrays
    API the same coordinates."""
    las_path = tmp_path / "survey.las"
    survey = survey_file(house_crop, 6)
    survey.write(las_path)
    survey.write(tmp_path / "survey.laz")
    completed = run([cli, "refine", las_path, tmp_path / "cli.las", "--quiet"])
    assert completed.returncode == 0, completed.stderr
    lr.refine_file(tmp_path / "survey.laz", tmp_path / "python.laz")
    by_cli, by_python = laspy.read(tmp_path / "cli.las"), laspy.read(tmp_path / "python.laz")
    assert by_cli.points.array.tobytes() == by_python.points.array.tobytes()

    result = lr.refine(np.column_stack([survey.x, survey.y, survey.z]),
                       classification=np.asarray(survey.classification))
    scales, offsets = by_cli.header.scales, by_cli.header.offsets
    quantised = np.round((result.xyz - offsets) / scales).astype(np.int64)
    np.testing.assert_array_equal(quantised, np.column_stack([by_cli.X, by_cli.Y, by_cli.Z]))


def test_python_m_reads_and_writes_laz(house_crop, tmp_path):
    source = tmp_path / "survey.laz"
    survey_file(house_crop, 3).write(source)
    info = run([sys.executable, "-m", "lidar_refine", "info", source])
    assert info.returncode == 0, info.stderr
    assert "point format 3" in info.stdout
    (tmp_path / "out").mkdir()
    target = tmp_path / "out" / "survey.laz"  # the input's name in another folder
    refined = run([sys.executable, "-m", "lidar_refine", "refine", source, target,
                   "--steps", "smooth", "--backend", "serial", "--report", tmp_path / "r.json"])
    assert refined.returncode == 0, refined.stderr
    assert len(laspy.read(target).points) == len(house_crop.points)
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["input"] == str(source) and report["output"] == str(target)
    assert "normal_smoothing" in [stage["name"] for stage in report["stages"]]
    bad = run([sys.executable, "-m", "lidar_refine", "refine", source, tmp_path / "x.laz",
               "--beta", "-3"])
    assert bad.returncode == 2 and "beta" in bad.stderr
    assert not (tmp_path / "x.laz").exists()


def test_python_m_refines_laz_tiled_as_the_command_line_does_las(house_crop, tmp_path, cli):
    """`refine A.laz B.laz OUT.laz --tiled` with the tile flags before the files: every LAZ
    input decompressed, the same points as the C++ program's tiled run of the LAS files."""
    survey = survey_file(house_crop, 6)
    west = survey.x < np.median(survey.x)
    for name, keep in (("west", west), ("east", ~west)):
        part = laspy.LasData(survey.header)
        part.points = survey.points[keep].copy()
        part.write(tmp_path / f"{name}.las")
        part.write(tmp_path / f"{name}.laz")
    flags = ["--tiled", "--tile-size", "10", "--backend", "serial", "--quiet"]
    by_cli = run([cli, "refine", *flags, tmp_path / "west.las", tmp_path / "east.las",
                  tmp_path / "cli.las"])
    assert by_cli.returncode == 0, by_cli.stderr
    by_python = run([sys.executable, "-m", "lidar_refine", "refine", *flags,
                     tmp_path / "west.laz", tmp_path / "east.laz", tmp_path / "python.laz"])
    assert by_python.returncode == 0, by_python.stderr
    a, b = laspy.read(tmp_path / "cli.las"), laspy.read(tmp_path / "python.laz")
    assert len(a.points) > len(survey.points)
    assert a.points.array.tobytes() == b.points.array.tobytes()
    # Two inputs of one name from two folders stay two inputs.
    for name in ("west", "east"):
        (tmp_path / name).mkdir()
        (tmp_path / f"{name}.laz").rename(tmp_path / name / "part.laz")
    same_names = run([sys.executable, "-m", "lidar_refine", "refine", *flags,
                      tmp_path / "west" / "part.laz", tmp_path / "east" / "part.laz",
                      tmp_path / "named.laz"])
    assert same_names.returncode == 0, same_names.stderr
    assert laspy.read(tmp_path / "named.laz").points.array.tobytes() == a.points.array.tobytes()


def test_python_m_tiles_and_merges_laz(house_crop, tmp_path, cli):
    """`tile` of a LAZ input and `merge` into LAZ: the manifest names the user's file, and the
    points are those of the C++ program's tiled run of the LAS file."""
    survey = survey_file(house_crop, 6)
    survey.write(tmp_path / "survey.las")
    survey.write(tmp_path / "survey.laz")
    by_cli = run([cli, "refine", tmp_path / "survey.las", tmp_path / "cli.las", "--tiled",
                  "--tile-size", "10", "--backend", "serial", "--quiet"])
    assert by_cli.returncode == 0, by_cli.stderr
    work = tmp_path / "work"
    tiled = run([sys.executable, "-m", "lidar_refine", "tile", "--output-dir", work,
                 tmp_path / "survey.laz", "--size", "10", "--quiet"])
    assert tiled.returncode == 0, tiled.stderr
    manifest = json.loads((work / "manifest.json").read_text())
    assert manifest["inputs"][0]["path"] == str(tmp_path / "survey.laz")
    assert manifest["inputs"][0]["bytes"] == (tmp_path / "survey.laz").stat().st_size
    refined = run([sys.executable, "-m", "lidar_refine", "refine", "--manifest",
                   work / "manifest.json", "--backend", "serial", "--quiet"])
    assert refined.returncode == 0, refined.stderr
    merged = run([sys.executable, "-m", "lidar_refine", "merge", work / "manifest.json",
                  tmp_path / "merged.laz"])
    assert merged.returncode == 0, merged.stderr
    assert "compressed through laspy" in merged.stdout
    a, b = laspy.read(tmp_path / "cli.las"), laspy.read(tmp_path / "merged.laz")
    assert a.points.array.tobytes() == b.points.array.tobytes()


def test_broken_laz_is_a_clear_error_and_writes_nothing(tmp_path):
    source = tmp_path / "broken.laz"
    source.write_bytes(b"LASF" + b"\0" * 300)
    with pytest.raises(lr.FileError, match="broken.laz"):
        lr.refine_file(source, tmp_path / "out.laz")
    with pytest.raises(lr.FileError, match="no such file"):
        lr.refine_file(tmp_path / "absent.laz", tmp_path / "out.laz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.laz"]


def test_the_command_lines_laz_error_names_the_python_route(tmp_path, cli):
    source = tmp_path / "survey.laz"
    source.write_bytes(b"LASF")
    completed = run([cli, "info", source])
    assert completed.returncode == 1
    assert "python -m lidar_refine" in completed.stderr
