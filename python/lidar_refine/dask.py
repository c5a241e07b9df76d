"""Tiles on a Dask cluster: each tile of a manifest written by `lidar-refine tile` refined as one
task of a Dask distributed scheduler, then the refined tiles merged into one LAS.

    python -m lidar_refine.dask work/manifest.json --scheduler tcp://host:8786 --output city.las

A tile's task runs `lidar-refine refine --manifest MANIFEST --tile NAME` in its worker's process,
which writes the refined tile next to the manifest (atomically: a refined file that exists is
complete). So the manifest's folder must be on a filesystem every worker shares, and a rerun
after a failure submits only the tiles whose refined file is still missing. dask and distributed
are imported when needed: `pip install 'lidar-refine[dask]'`."""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import tempfile
import time
import uuid
from typing import TYPE_CHECKING, Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

from . import _core
from ._errors import Error, FileError, ParameterError

if TYPE_CHECKING:
    import distributed

BACKENDS = ("auto", "serial", "opencl")
_PROGRAM = "lidar-refine dask"
_INSTALL = "pip install 'lidar-refine[dask]'"


class TileError(Error):
    """A tile's `refine --manifest` failed in its worker. The library's own message went to the
    worker's stderr (its log), as the command line prints it."""


def _distributed() -> Any:
    """The distributed module, imported only here so that the rest of lidar_refine (and this
    module's --help) works without it."""
    try:
        import distributed
    except ImportError as error:
        raise ImportError(f"lidar_refine.dask needs dask.distributed, which is not installed "
                          f"({error}): {_INSTALL}") from error
    return distributed


def _read_tiles(manifest: str) -> List[Dict[str, Any]]:
    """The tiles of `manifest`, checked to be a manifest this module knows before any cluster is
    started or reached."""
    try:
        with open(manifest, encoding="utf-8") as stream:
            data = json.load(stream)
    except OSError as error:
        raise FileError(f"manifest: cannot open '{manifest}': {error.strerror}") from error
    except ValueError as error:
        raise FileError(f"manifest: '{manifest}' is not JSON: {error}") from error
    if not isinstance(data, dict) or data.get("format") != "lidar-refine tiles":
        raise FileError(f"manifest: '{manifest}' is not a manifest of `lidar-refine tile`")
    if data.get("version") != 1:
        raise FileError(f"manifest: '{manifest}' has version {data.get('version')!r}; "
                        f"this lidar_refine reads version 1")
    tiles = data.get("tiles")
    if not isinstance(tiles, list) or not all(
            isinstance(t, dict) and isinstance(t.get("name"), str)
            and isinstance(t.get("refined_file"), str) for t in tiles):
        raise FileError(f"manifest: '{manifest}': every tile needs a name and a refined_file")
    return tiles


def _split_tiles(manifest: str) -> Tuple[List[str], List[str]]:
    """(tiles to refine, tiles refined already). The ones to refine come largest first (by
    points, core and halo), the order their tasks get as priorities, so that the longest tiles
    do not end a run on one busy worker while the others idle."""
    folder = os.path.dirname(manifest)
    pending: List[Tuple[int, int, str]] = []
    done: List[str] = []
    for order, tile in enumerate(_read_tiles(manifest)):
        if os.path.exists(os.path.join(folder, tile["refined_file"])):
            done.append(tile["name"])
        else:
            size = int(tile.get("core_points", 0)) + int(tile.get("halo_points", 0))
            pending.append((-size, order, tile["name"]))
    return [name for _, _, name in sorted(pending)], done


def refine_tile(manifest: str, tile: str, backend: str = "auto",
                threads: int = 1) -> Dict[str, Any]:
    """One task: `lidar-refine refine --manifest MANIFEST --tile TILE` in this process, with
    LIDAR_REFINE_THREADS = `threads` so that the tasks a worker runs at once share its cores as
    the cluster was sized. Raises TileError naming the tile and the status when it fails.
    Returns {"tile", "seconds", "worker"}."""
    if not os.path.isfile(manifest):
        raise TileError(f"tile {tile}: the manifest '{manifest}' is not visible on this worker "
                        f"(the workers need the manifest's folder on a shared filesystem)")
    value = str(threads)
    # The library reads the variable at each parallel loop; setting it only when it changes
    # keeps the tasks that run at once in one worker from writing the environment under
    # each other's readers.
    if os.environ.get("LIDAR_REFINE_THREADS") != value:
        os.environ["LIDAR_REFINE_THREADS"] = value
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="lidar_refine_tile_") as folder:
        # The batch report carries a failed tile's message back to the client; the library's
        # stderr goes to the worker's log alone.
        report = os.path.join(folder, "report.json")
        status = _core.run_command_line(
            ["refine", "--manifest", manifest, "--tile", tile, "--quiet", "--backend", backend,
             "--report", report])
        seconds = time.perf_counter() - start
        if status != 0:
            raise TileError(f"tile {tile}: {_failure(report, status)}")
    return {"tile": tile, "seconds": seconds, "worker": _worker_address()}


def _failure(report: str, status: int) -> str:
    """The error of the tile's entry in a batch report, or the exit status when there is none
    (the run failed before the tile: its message went to the worker's stderr)."""
    try:
        with open(report, encoding="utf-8") as stream:
            errors = [entry.get("error") for entry in json.load(stream).get("files", [])]
    except (OSError, ValueError, AttributeError):
        errors = []
    found = [error for error in errors if error]
    if found:
        return found[0]
    return f"refine --manifest exited with status {status} (its message is on the worker's stderr)"


def _worker_address() -> Optional[str]:
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):  # called outside a worker
        return None


@contextlib.contextmanager
def _local_client(workers: int, quiet: bool) -> Iterator["distributed.Client"]:
    """A LocalCluster of `workers` processes of one thread each for one run: processes, since
    each task holds its own copy of the library's state and one crashing tile takes down only
    its worker. Its dashboard listens on a free port of this host alone, so that a second run
    on the machine neither collides on 8787 nor serves the network."""
    distributed = _distributed()
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                  dashboard_address="127.0.0.1:0") as cluster:
        with distributed.Client(cluster) as client:
            if not quiet:
                print(f"dask: a LocalCluster of {workers} worker processes, dashboard "
                      f"{client.dashboard_link}", flush=True)
            yield client


def refine_tiles(
    manifest: Union[str, os.PathLike],
    client: Optional["distributed.Client"] = None,
    *,
    output: Optional[Union[str, os.PathLike]] = None,
    backend: str = "auto",
    threads_per_task: int = 1,
    quiet: bool = False,
    workers: int = 2,
) -> Dict[str, Any]:
    """Refines the tiles of `manifest` whose refined file is missing, one task each on `client`
    (None: a LocalCluster of `workers` processes for this call), then merges them into `output`
    when it is given and no tile failed. Prints a line per refined tile unless `quiet`, and each
    failed tile on stderr.

    Returns {"manifest": the absolute path, "refined": names in the order they finished,
    "skipped": names refined before, "failed": {name: message}, "seconds": {name: seconds of
    its task}, "workers": {name: worker address}, "merged": bool, "merge_status": the exit
    status of merge, or None when it did not run}."""
    if backend not in BACKENDS:
        raise ParameterError(f"backend: expected one of {', '.join(BACKENDS)}, got {backend!r}")
    if isinstance(threads_per_task, bool) or not isinstance(threads_per_task, int) \
            or threads_per_task < 1:
        raise ParameterError(
            f"threads_per_task: expected a whole number >= 1, got {threads_per_task!r}")
    path = os.path.abspath(os.fspath(manifest))
    pending, skipped = _split_tiles(path)
    distributed = _distributed()
    result: Dict[str, Any] = {
        "manifest": path, "refined": [], "skipped": skipped, "failed": {}, "seconds": {},
        "workers": {}, "merged": False, "merge_status": None,
    }
    if not pending:
        if not quiet:
            print(f"dask: the {len(skipped)} tiles of {path} are refined already")
    elif client is None:
        with _local_client(workers, quiet) as local:
            _run(distributed, local, path, pending, backend, threads_per_task, quiet, result)
    else:
        _run(distributed, client, path, pending, backend, threads_per_task, quiet, result)
    failed: Dict[str, str] = result["failed"]
    if failed:
        for message in failed.values():
            print(f"{_PROGRAM}: error: {message}", file=sys.stderr)
        print(f"{_PROGRAM}: {len(failed)} of {len(pending)} tiles failed"
              f"{', nothing merged' if output is not None else ''}; the refined tiles are kept, "
              f"and a rerun refines only the {len(failed)} missing", file=sys.stderr)
        return result
    if output is not None:
        sys.stdout.flush()  # before the library's own output
        status = _core.run_command_line(
            ["merge", path, os.fspath(output)] + (["--quiet"] if quiet else []))
        result["merge_status"], result["merged"] = status, status == 0
    return result


def _run(distributed: Any, client: "distributed.Client", manifest: str, pending: List[str],
         backend: str, threads: int, quiet: bool, result: Dict[str, Any]) -> None:
    """Submits a task per pending tile and gathers them as they finish. Keys are unique to the
    run, so a rerun never takes a result the scheduler remembers from an earlier one."""
    run = uuid.uuid4().hex[:12]
    start = time.perf_counter()
    futures = {
        client.submit(refine_tile, manifest, name, backend, threads,
                      key=f"lidar-refine-tile-{name}-{run}", pure=False,
                      priority=len(pending) - rank): name
        for rank, name in enumerate(pending)
    }
    try:
        for count, future in enumerate(distributed.as_completed(list(futures)), 1):
            name = futures[future]
            try:
                value = future.result()
            except TileError as error:
                result["failed"][name] = str(error)
                continue
            except Exception as error:  # a worker that died, a module missing on a worker, ...
                result["failed"][name] = f"tile {name}: {type(error).__name__}: {error}"
                continue
            result["refined"].append(name)
            result["seconds"][name] = value["seconds"]
            result["workers"][name] = value["worker"]
            if not quiet:
                print(f"dask [{count}/{len(pending)}] {name}: {value['seconds']:.2f} s "
                      f"on {value['worker']}", flush=True)
    finally:  # an interrupted run leaves no tasks behind on a shared scheduler
        unfinished = [future for future in futures if not future.done()]
        if unfinished:
            client.cancel(unfinished)
    if not quiet:
        used = len(set(result["workers"].values()))
        print(f"dask: {len(result['refined'])} tiles refined, {len(result['skipped'])} skipped, "
              f"{len(result['failed'])} failed in {time.perf_counter() - start:.1f} s"
              f"{f' on {used} workers' if used else ''}", flush=True)


def _connect(address: str) -> "distributed.Client":
    """A client of the scheduler at `address`; an address distributed cannot parse is an error
    of this run, as an unreachable one is (OSError after the connect timeout)."""
    distributed = _distributed()
    try:
        return distributed.Client(address)
    except ValueError as error:
        raise Error(f"--scheduler {address}: {error}") from error


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a number >= 1, got {value}")
    return value


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m lidar_refine.dask",
        description="Refines the tiles of a manifest written by `lidar-refine tile` as tasks of "
                    "a Dask distributed scheduler, one task per tile whose refined file is "
                    "missing (a rerun takes up what a failed run left), then merges them. The "
                    "workers need lidar_refine installed and the manifest's folder on a shared "
                    "filesystem.")
    parser.add_argument("manifest", help="DIR/manifest.json written by `lidar-refine tile`")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="address of a running scheduler (tcp://host:8786); default: a "
                             "LocalCluster of --workers processes for this run")
    parser.add_argument("--workers", type=_positive, metavar="N",
                        help="worker processes of the LocalCluster, one thread each (default 2)")
    parser.add_argument("--output", metavar="OUT.las",
                        help="merge the refined tiles into OUT.las when every tile is refined")
    parser.add_argument("--backend", choices=BACKENDS, default="auto",
                        help="backend of every tile (default auto)")
    parser.add_argument("--threads-per-task", type=_positive, default=1, metavar="N",
                        help="LIDAR_REFINE_THREADS of each task (default 1)")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    """`python -m lidar_refine.dask MANIFEST ...`. Returns the exit status: 0 when every tile is
    refined (and merged, with --output: then merge's status), 1 when a tile or the run failed,
    2 for a usage error."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.scheduler is not None and args.workers is not None:
        parser.error("--workers sizes the local cluster; with --scheduler the scheduler's "
                     "workers run the tiles")
    options = dict(output=args.output, backend=args.backend,
                   threads_per_task=args.threads_per_task, quiet=args.quiet)
    try:
        if args.scheduler is None:
            result = refine_tiles(args.manifest, workers=args.workers or 2, **options)
        else:
            _read_tiles(os.path.abspath(args.manifest))  # a wrong path fails before connecting
            with _connect(args.scheduler) as client:
                result = refine_tiles(args.manifest, client, **options)
    except (Error, ImportError, OSError) as error:
        print(f"{_PROGRAM}: error: {error}", file=sys.stderr)
        return 1
    if result["failed"]:
        return 1
    return result["merge_status"] if result["merge_status"] is not None else 0


if __name__ == "__main__":
    # Run through the module's own name, so that the tasks reach the workers as
    # lidar_refine.dask.refine_tile, which they import, rather than pickled from __main__.
    from lidar_refine.dask import main as _main

    sys.exit(_main())
