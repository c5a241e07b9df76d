"""LAZ through laspy (with lazrs): decompressed to a temporary LAS for the C++ library, the
output compressed from the library's LAS. Every point record, VLR and EVLR passes through
laspy unchanged, so LAZ gets exactly the C++ LAS path's attribute policy."""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from typing import Iterator

import laspy

from ._errors import FileError

_CHUNK = 1_000_000


def is_laz(path: str) -> bool:
    return os.fspath(path).lower().endswith(".laz")


def _copy(source: str, target: str, compress: bool) -> None:
    try:
        with laspy.open(source) as reader:
            backend = {"laz_backend": laspy.LazBackend.Lazrs} if compress else {}
            with laspy.open(target, mode="w", header=reader.header, do_compress=compress,
                            **backend) as writer:
                for chunk in reader.chunk_iterator(_CHUNK):
                    writer.write_points(chunk)
                evlrs = getattr(reader, "evlrs", None)
                if evlrs:
                    writer.write_evlrs(evlrs)
    except (laspy.errors.LaspyException, ValueError, EOFError) as error:
        raise FileError(f"laz: '{source}': {error}") from error
    except OSError as error:
        raise FileError(f"laz: '{source}' -> '{target}': {error}") from error


@contextmanager
def scratch_folder() -> Iterator[str]:
    folder = tempfile.mkdtemp(prefix="lidar_refine_")
    try:
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def decompress(source: str, folder: str) -> str:
    """`source` (.laz) as an uncompressed LAS in `folder`, named after it (with a number added
    when an input of the same name, from another folder, is there already)."""
    if not os.path.isfile(source):
        raise FileError(f"laz: cannot open '{source}': no such file")
    stem = os.path.splitext(os.path.basename(source))[0]
    target = os.path.join(folder, stem + ".las")
    count = 1
    while os.path.exists(target):
        count += 1
        target = os.path.join(folder, f"{stem}-{count}.las")
    _copy(source, target, compress=False)
    return target


def compress(source: str, target: str) -> None:
    """Writes `source` (LAS) as LAZ to `target`, atomically: a temporary beside it, renamed."""
    temporary = f"{target}.tmp-{os.getpid()}"
    try:
        _copy(source, temporary, compress=True)
        os.replace(temporary, target)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
