#!/usr/bin/env python3
"""Independent check of lidar-refine's LAS writer with laspy (a reader we did not write).

usage: check_las_with_laspy.py CLI_PATH WORK_DIR

1. laspy writes a LAS 1.4 point format 7 file: RGB, GPS time, every standard attribute random,
   two extra-bytes fields (float64, uint16), a WKT CRS VLR and one EVLR, 2000 points.
2. `CLI_PATH convert in.las out.las` must carry every attribute of every point, the extra
   bytes and their descriptions, the VLRs and the EVLR unchanged (checked with laspy).
3. `CLI_PATH refine in.las refined.las --steps smooth` must keep every attribute of every
   point but x, y, z, and x, y, z too for the points of classes it did not refine.
4. `CLI_PATH synth two-blocks synth.las` refined with `--steps smooth` must give a file laspy
   reads, with NormalX/Y/Z (unit length) and label fields after the input's own; refined with
   every step, exactly the inserted points (after the originals) carry the synthetic flag.

Prints what it checked; exits 1 on any mismatch (or when laspy or numpy cannot be imported).
"""

import os
import subprocess
import sys

try:
    import laspy
    import laspy.vlrs.vlrlist
    import numpy as np
except ImportError as error:  # the check must fail loudly, never pass by skipping
    print(f"check_las_with_laspy: cannot import laspy/numpy: {error}", file=sys.stderr)
    sys.exit(1)

POINTS = 2000
WKT = (
    'PROJCS["WGS 84 / UTM zone 32N",GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",'
    '6378137,298.257223563]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]],'
    'PROJECTION["Transverse_Mercator"],PARAMETER["central_meridian",9],'
    'PARAMETER["scale_factor",0.9996],PARAMETER["false_easting",500000],UNIT["metre",1],'
    'AUTHORITY["EPSG","32632"]]'
)

failures = []


def check(condition, what):
    print(("ok      " if condition else "MISMATCH ") + what)
    if not condition:
        failures.append(what)


def vlr_bytes(vlr):
    """The payload of a VLR as laspy would write it (known VLRs are parsed by laspy)."""
    if hasattr(vlr, "record_data_bytes"):
        return bytes(vlr.record_data_bytes())
    return bytes(vlr.record_data)


def vlr_key(vlr):
    return (vlr.user_id, vlr.record_id, vlr.description, vlr_bytes(vlr))


def make_input(path):
    rng = np.random.default_rng(20240601)
    header = laspy.LasHeader(point_format=7, version="1.4")
    header.scales = np.array([0.001, 0.001, 0.001])
    header.offsets = np.array([431000.0, 5400000.0, 100.0])
    header.add_extra_dims([
        laspy.ExtraBytesParams(name="height_above_ground", type=np.float64,
                               description="metres above ground"),
        laspy.ExtraBytesParams(name="echo_width", type=np.uint16, description="ns x 100"),
    ])
    header.vlrs.append(laspy.vlrs.known.WktCoordinateSystemVlr(WKT))
    header.global_encoding.wkt = True
    las = laspy.LasData(header)
    las.X = rng.integers(-40000, 40000, POINTS, dtype=np.int32)
    las.Y = rng.integers(-30000, 30000, POINTS, dtype=np.int32)
    las.Z = rng.integers(-5000, 25000, POINTS, dtype=np.int32)
    las.intensity = rng.integers(0, 65536, POINTS, dtype=np.uint16)
    returns = rng.integers(1, 16, POINTS)
    las.number_of_returns = returns
    las.return_number = rng.integers(1, returns + 1)
    las.synthetic = rng.integers(0, 2, POINTS)
    las.key_point = rng.integers(0, 2, POINTS)
    las.withheld = rng.integers(0, 2, POINTS)
    las.overlap = rng.integers(0, 2, POINTS)
    las.scanner_channel = rng.integers(0, 4, POINTS)
    las.scan_direction_flag = rng.integers(0, 2, POINTS)
    las.edge_of_flight_line = rng.integers(0, 2, POINTS)
    las.classification = rng.integers(0, 256, POINTS, dtype=np.uint8)
    las.user_data = rng.integers(0, 256, POINTS, dtype=np.uint8)
    las.scan_angle = rng.integers(-30000, 30001, POINTS, dtype=np.int16)
    las.point_source_id = rng.integers(0, 65536, POINTS, dtype=np.uint16)
    las.gps_time = rng.uniform(0.0, 1.0e6, POINTS)
    for colour in ("red", "green", "blue"):
        setattr(las, colour, rng.integers(0, 65536, POINTS, dtype=np.uint16))
    las.height_above_ground = rng.normal(5.0, 3.0, POINTS)
    las.echo_width = rng.integers(0, 65536, POINTS, dtype=np.uint16)
    las.evlrs = laspy.vlrs.vlrlist.VLRList([laspy.VLR(user_id="lidar-refine", record_id=4242,
                           description="check evlr", record_data=bytes(range(256)) * 40)])
    las.write(path)


def run(cli, *args):
    result = subprocess.run([cli, *args], capture_output=True, text=True)
    detail = ""
    if result.returncode != 0:
        detail = f" (got {result.returncode}: {result.stderr.strip()})"
    check(result.returncode == 0, f"`lidar-refine {' '.join(args)}` exits 0{detail}")
    return result.returncode == 0


def compare_convert(cli, work):
    source, target = os.path.join(work, "in.las"), os.path.join(work, "out.las")
    make_input(source)
    if not run(cli, "convert", source, target):
        return
    a, b = laspy.read(source), laspy.read(target)
    check(str(b.header.version) == "1.4" and b.header.point_format.id == 7,
          f"convert keeps LAS 1.4 point format 7 (got {b.header.version}, "
          f"{b.header.point_format.id})")
    check(b.header.point_count == POINTS, f"convert keeps {POINTS} points")
    for name in a.point_format.dimension_names:
        equal = np.array_equal(np.asarray(a[name]), np.asarray(b[name]))
        check(equal, f"dimension {name} equal for every point")
    check(list(a.point_format.extra_dimension_names) == list(b.point_format.extra_dimension_names),
          f"extra dimensions {list(b.point_format.extra_dimension_names)} in the same order")
    check(np.allclose(a.header.scales, b.header.scales, rtol=0, atol=0)
          and np.allclose(a.header.offsets, b.header.offsets, rtol=0, atol=0),
          "scales and offsets equal")
    check(np.array_equal(a.header.mins, b.header.mins) and
          np.array_equal(a.header.maxs, b.header.maxs), "header bounds equal")
    check(np.array_equal(a.header.number_of_points_by_return,
                         b.header.number_of_points_by_return), "points by return equal")
    check([vlr_key(v) for v in a.header.vlrs] == [vlr_key(v) for v in b.header.vlrs],
          f"{len(a.header.vlrs)} VLRs (extra-bytes descriptions, WKT) equal byte for byte")
    wkt = b.header.vlrs.get("WktCoordinateSystemVlr")
    check(len(wkt) == 1 and wkt[0].string.rstrip("\0") == WKT,
          "WKT CRS VLR carries the input's WKT")
    check([vlr_key(v) for v in a.evlrs] == [vlr_key(v) for v in b.evlrs] and len(b.evlrs) == 1,
          "EVLR equal byte for byte")
    check(a.header.global_encoding.value == b.header.global_encoding.value,
          "global encoding equal")
    with open(source, "rb") as fa, open(target, "rb") as fb:
        check(fa.read() == fb.read(), "converted file is byte-identical to laspy's")


def compare_refined(cli, work):
    source, target = os.path.join(work, "in.las"), os.path.join(work, "refined.las")
    if not run(cli, "refine", source, target, "--steps", "smooth", "--backend", "serial",
               "--quiet"):
        return
    a, b = laspy.read(source), laspy.read(target)
    check(b.header.point_count == POINTS, f"refine --steps smooth keeps {POINTS} points")
    for name in a.point_format.dimension_names:
        if name in ("X", "Y", "Z"):
            continue
        check(np.array_equal(np.asarray(a[name]), np.asarray(b[name])),
              f"refine keeps dimension {name} for every point")
    untouched = np.asarray(a.classification) != 6
    for name in ("X", "Y", "Z"):
        check(np.array_equal(np.asarray(a[name])[untouched], np.asarray(b[name])[untouched]),
              f"refine keeps {name} of the {int(untouched.sum())} points not in class 6")
    own = list(a.point_format.extra_dimension_names)
    added = list(b.point_format.extra_dimension_names)
    check(added[:len(own)] == own and added[len(own):] == ["NormalX", "NormalY", "NormalZ", "label"],
          f"refine adds NormalX/Y/Z and label after the input's own fields (fields: {added})")


def check_synth(cli, work):
    target = os.path.join(work, "synth.las")
    refined = os.path.join(work, "synth_refined.las")
    if not run(cli, "synth", "two-blocks", target, "--quiet"):
        return
    if not run(cli, "refine", target, refined, "--steps", "smooth", "--backend", "serial",
               "--quiet"):
        return
    las = laspy.read(refined)
    check(las.header.point_count > 0, f"refined synth file has {las.header.point_count} points")
    names = list(las.point_format.extra_dimension_names)
    check(all(n in names for n in ("NormalX", "NormalY", "NormalZ")),
          f"NormalX/Y/Z extra bytes present (fields: {names})")
    if all(n in names for n in ("NormalX", "NormalY", "NormalZ")):
        n = np.stack([np.asarray(las[c], dtype=np.float64)
                      for c in ("NormalX", "NormalY", "NormalZ")], axis=1)
        length = np.linalg.norm(n, axis=1)
        check(np.all(np.abs(length - 1.0) < 1e-5),
              f"normals unit length (|n| in [{length.min():.7f}, {length.max():.7f}])")
        check(np.all(n[:, 2] >= 0.0), "normals point up (n_z >= 0)")
    check("label" in names, "label extra bytes present")
    if "label" in names:
        labels = np.asarray(las["label"])
        check(labels.min() >= 0 and labels.max() <= 4, "labels in 0..4")
        check(np.count_nonzero(labels == 1) > 0, "some points are labelled boundary")

    # All steps: inserted points follow the originals, flagged synthetic and labelled inserted.
    full = os.path.join(work, "synth_full.las")
    if not run(cli, "refine", target, full, "--backend", "serial", "--quiet"):
        return
    a, b = laspy.read(target), laspy.read(full)
    n = a.header.point_count
    check(b.header.point_count > n, f"up-sampling inserts points ({n} -> {b.header.point_count})")
    synthetic = np.asarray(b.synthetic).astype(bool)
    labels = np.asarray(b["label"])
    check(not synthetic[:n].any() and synthetic[n:].all(),
          "exactly the inserted points carry the synthetic flag")
    check(np.all(labels[n:] >= 2) and np.all(labels[:n] <= 1),
          "inserted points are labelled 2-4, originals 0-1")
    check(np.array_equal(np.asarray(a.gps_time), np.asarray(b.gps_time)[:n]),
          "originals keep their GPS time and order")


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    cli, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    print(f"laspy {laspy.__version__}, numpy {np.__version__}")
    compare_convert(cli, work)
    compare_refined(cli, work)
    check_synth(cli, work)
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
