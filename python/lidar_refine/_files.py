"""Files: refine_file() and `python -m lidar_refine`, the command line with LAZ."""

from __future__ import annotations

import json
import os
import sys
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

from . import _core
from ._api import _call
from ._flags import StepsLike, run_flags
from ._laz import compress, decompress, is_laz, scratch_folder


def refine_file(
    input: Union[str, os.PathLike],
    output: Union[str, os.PathLike],
    classes: Optional[Union[str, Iterable[int]]] = None,
    steps: StepsLike = ("smooth", "upsample", "enhance"),
    backend: str = "auto",
    device: Optional[str] = None,
    las_1_4: bool = False,
    **params: float,
) -> Dict[str, Any]:
    """Refines a file into another: `lidar-refine refine INPUT OUTPUT` with LAZ as well as LAS,
    PLY and XYZ. Every attribute of every original point is kept (only x, y, z change where a
    point moved); inserted points get the synthetic flag and their nearest original's other
    attributes; normals and labels are added as extra bytes in LAS 1.4 output (las_1_4=True
    upgrades LAS 1.0-1.2 input to keep them). The output is written completely or not at all.
    Parameters as refine(). Returns the JSON report as a dict."""
    flags = run_flags(steps=steps, classes=classes, backend=backend, device=device, params=params)
    if las_1_4:
        flags.append("--las-1.4")
    source, target = os.fspath(input), os.fspath(output)
    with scratch_folder() as folder:
        report_path = os.path.join(folder, "report.json")
        args = _refine_args(source, target, folder) + flags + ["--quiet", "--report", report_path]
        _call(_core.refine_file, args)
        if is_laz(target):
            compress(args[1], target)
        with open(report_path, encoding="utf-8") as stream:
            report = json.load(stream)
    report["input"], report["output"] = source, target
    return report


def _refine_args(source: str, target: str, folder: str) -> List[str]:
    """The paths the C++ library reads and writes: LAZ replaced by LAS in `folder`."""
    library_source = decompress(source, folder) if is_laz(source) else source
    library_target = _library_output(target, folder) if is_laz(target) else target
    return [library_source, library_target]


def _library_output(target: str, folder: str) -> str:
    """The LAS the library writes for the LAZ `target`: named apart from a decompressed input
    of the same name."""
    base = os.path.splitext(os.path.basename(target))[0]
    return os.path.join(folder, base + ".output.las")


def _flags_with_values() -> Dict[str, int]:
    # refine's options for tiles are not in refine_flags(), and take a value too.
    takes = {"--tile-size": 1, "--halo": 1, "--work-dir": 1, "--manifest": 1, "--tile": 1,
             "--jobs": 1}
    takes.update({flag: len(values) for flag, values, _ in _core.refine_flags()})
    return takes


def _positions(args: Sequence[str], takes: Dict[str, int]) -> List[int]:
    """Indices of the positional arguments in `args` (flags and their values skipped)."""
    positions: List[int] = []
    i = 0
    while i < len(args):
        if args[i].startswith("--"):
            i += 1 + takes.get(args[i], 0)
        else:
            positions.append(i)
            i += 1
    return positions


def _name_user_paths_in_report(args: List[str], positions: List[int]) -> None:
    """The --report of a LAZ refine names the user's files, not the temporary LAS ones."""
    if "--report" not in args[:-1] or len(positions) < 2:
        return
    path = args[args.index("--report") + 1]
    with open(path, encoding="utf-8") as stream:
        report = json.load(stream)
    report["input"], report["output"] = args[1 + positions[0]], args[1 + positions[1]]
    temporary = f"{path}.tmp-{os.getpid()}"
    with open(temporary, "w", encoding="utf-8") as stream:
        json.dump(report, stream, indent=1)
        stream.write("\n")
    os.replace(temporary, path)


def _paths(command: str, args: List[str]) -> Tuple[List[int], List[int], List[int]]:
    """(every positional argument, the inputs among them, the outputs) of `command ARGS...`,
    as indices into ARGS."""
    takes = _flags_with_values() if command in ("refine", "tile") else {}
    if command == "tile":
        takes.update({"--output-dir": 1, "--size": 1})
    positions = _positions(args, takes)
    if command == "tile":
        return positions, positions, []
    if command == "merge":
        return positions, [], positions[1:2]
    if command == "refine" and "--tiled" in args:  # INPUT... OUTPUT
        return positions, positions[:-1], positions[-1:]
    return positions, positions[:1], positions[1:2] if command != "info" else []


def _name_user_inputs_in_manifest(args: List[str], decompressed: Dict[str, str]) -> None:
    """The manifest of a `tile` of LAZ inputs records the user's files (path, size, time), not
    the temporary LAS ones the tiles were cut from."""
    if "--output-dir" not in args[:-1]:
        return
    path = os.path.join(args[args.index("--output-dir") + 1], "manifest.json")
    with open(path, encoding="utf-8") as stream:
        manifest = json.load(stream)
    for entry in manifest["inputs"]:
        source = decompressed.get(entry["path"])
        if source is not None:
            info = os.stat(source)
            entry.update(path=os.path.abspath(source), bytes=info.st_size,
                         modified_ns=info.st_mtime_ns)
    temporary = f"{path}.tmp-{os.getpid()}"
    with open(temporary, "w", encoding="utf-8") as stream:
        json.dump(manifest, stream, indent=2)
        stream.write("\n")
    os.replace(temporary, path)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """`python -m lidar_refine COMMAND ...`: the command line, LAZ inputs and outputs of refine,
    info, convert, tile and merge going through laspy. Returns the exit status (0, 1 error, 2
    usage)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] not in ("refine", "info", "convert", "tile", "merge"):
        return _core.run_command_line(args)
    # A batch (--output-dir) runs as the C++ command line does: its LAZ files fail one by one,
    # each naming the single-file route.
    if args[0] != "tile" and any(arg == "--output-dir" or arg.startswith("--output-dir=")
                                 for arg in args):
        return _core.run_command_line(args)
    positions, inputs, outputs = _paths(args[0], args[1:])
    laz_inputs = [p for p in inputs if is_laz(args[1 + p])]
    laz_outputs = [p for p in outputs if is_laz(args[1 + p])]
    if not laz_inputs and not laz_outputs:
        return _core.run_command_line(args)
    try:
        with scratch_folder() as folder:
            library_args = list(args)
            decompressed: Dict[str, str] = {}
            for p in laz_inputs:
                library_args[1 + p] = decompress(args[1 + p], folder)
                decompressed[os.path.abspath(library_args[1 + p])] = args[1 + p]
            for p in laz_outputs:
                library_args[1 + p] = _library_output(args[1 + p], folder)
            status = _core.run_command_line(library_args)
            if status == 0:
                for p in laz_outputs:
                    compress(library_args[1 + p], args[1 + p])
                    if "--quiet" not in args:
                        print(f"laz: compressed through laspy -> {args[1 + p]}")
                if args[0] == "refine" and "--tiled" not in args:
                    _name_user_paths_in_report(args, positions)
                if args[0] == "tile":
                    _name_user_inputs_in_manifest(args, decompressed)
            return status
    except Exception as error:  # the library's messages, as the C++ command line prints them
        print(f"lidar-refine: error: {error}", file=sys.stderr)
        return 1
