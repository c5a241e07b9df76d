#!/usr/bin/env python3
"""Seeds for the fuzz targets from the real samples: OUT/las (the first 40 points of each LAS
sample with its header and VLRs), OUT/ply (the same points as ascii and binary PLY), OUT/xyz
(the first 40 lines of each building), OUT/refine (40 points of a building as float32 triples).

    python3 tools/fuzz_seeds.py DATA_DIR OUT
"""

import struct
import sys
from pathlib import Path

import laspy
import numpy as np

data, out = Path(sys.argv[1]), Path(sys.argv[2])
for target in ("las", "ply", "xyz", "refine"):
    (out / target).mkdir(parents=True, exist_ok=True)

for source in sorted(data.glob("*.las")):
    las = laspy.read(source)
    head = laspy.LasData(header=las.header, points=las.points[:40].copy())
    head.write(out / "las" / source.name)
    xyz = np.column_stack([head.x, head.y, head.z])
    header = "ply\nformat {}\nelement vertex {}\nproperty double x\nproperty double y\n" \
             "property double z\nproperty uchar label\nend_header\n"
    ascii_rows = "".join(f"{x!r} {y!r} {z!r} {i % 5}\n" for i, (x, y, z) in enumerate(xyz))
    (out / "ply" / (source.stem + "_ascii.ply")).write_text(
        header.format("ascii 1.0", len(xyz)) + ascii_rows)
    binary = b"".join(struct.pack("<dddB", x, y, z, i % 5) for i, (x, y, z) in enumerate(xyz))
    (out / "ply" / (source.stem + "_binary.ply")).write_bytes(
        header.format("binary_little_endian 1.0", len(xyz)).encode() + binary)

buildings = sorted((data / "buildings").glob("*.xyz"))
for source in buildings:
    lines = source.read_text().splitlines()[:40]
    (out / "xyz" / source.name).write_text("\n".join(lines) + "\n")
for source in buildings[:4]:
    values = np.loadtxt(source, max_rows=40)[:, :3]
    values = values - values.mean(axis=0)
    (out / "refine" / (source.stem + ".bin")).write_bytes(values.astype("<f4").tobytes())
