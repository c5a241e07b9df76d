"""lidar_refine.dask: the tiles of a manifest as tasks of a Dask distributed scheduler, on a
LocalCluster of two worker processes; the merged result byte for byte the one of
`lidar-refine refine IN OUT --tiled`, reruns taking up only the missing tiles."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
from distributed import Client, LocalCluster  # missing dask fails the suite: it is in [test]

import lidar_refine.dask as lrd
from conftest import run

TILE_SIZE = "40"  # the city's buildings cross tile borders, and there are several tiles


@pytest.fixture(scope="module")
def city(tmp_path_factory, cli) -> dict:
    """A small synthetic city (LAS) and its refinement by `refine --tiled` in one process, the
    result every route through tiles must give."""
    folder = tmp_path_factory.mktemp("city")
    source = folder / "city.las"
    made = run([cli, "synth", "tile", source, "--points", "30000", "--sampling", "scanlines",
                "--noise", "0.25", "--seed", "1"])
    assert made.returncode == 0, made.stderr
    reference = folder / "tiled.las"
    tiled = run([cli, "refine", source, reference, "--tiled", "--tile-size", TILE_SIZE, "--quiet"])
    assert tiled.returncode == 0, tiled.stderr
    return {"source": source, "reference": reference.read_bytes()}


@pytest.fixture
def manifest(city, cli, tmp_path) -> Path:
    """A fresh tiling of the city: tiles/, no refined/ yet."""
    work = tmp_path / "work"
    tiled = run([cli, "tile", city["source"], "--output-dir", work, "--size", TILE_SIZE, "--quiet"])
    assert tiled.returncode == 0, tiled.stderr
    return work / "manifest.json"


@pytest.fixture(scope="module")
def client():
    """One LocalCluster of two single-threaded worker processes for the module: starting one
    costs seconds."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address="127.0.0.1:0") as cluster, Client(cluster) as client:
        client.wait_for_workers(2)
        yield client


def tile_names(manifest: Path) -> list:
    return sorted(path.stem for path in (manifest.parent / "tiles").iterdir())


def refined_files(manifest: Path) -> dict:
    return {path.stem: path.stat().st_mtime_ns for path in (manifest.parent / "refined").iterdir()}


def worker_threads(client: Client, worker: str) -> str:
    return client.run(lambda: os.environ.get("LIDAR_REFINE_THREADS"), workers=[worker])[worker]


def test_every_tile_on_two_workers_merges_to_the_tiled_refine(client, city, manifest, tmp_path):
    names = tile_names(manifest)
    assert len(names) > 4
    output = tmp_path / "merged.las"
    result = lrd.refine_tiles(manifest, client, output=output, quiet=True)
    assert sorted(result["refined"]) == names and result["skipped"] == []
    assert result["failed"] == {} and result["merged"] and result["merge_status"] == 0
    assert sorted(refined_files(manifest)) == names
    assert set(result["workers"].values()) == set(client.nthreads())  # both workers took tiles
    assert all(worker_threads(client, w) == "1" for w in client.nthreads())
    assert output.read_bytes() == city["reference"]


def test_a_rerun_submits_only_the_missing_tile(client, city, manifest, tmp_path, capsys):
    first = lrd.refine_tiles(manifest, client, quiet=True)
    assert first["failed"] == {} and not first["merged"]
    lost = first["refined"][len(first["refined"]) // 2]
    (manifest.parent / "refined" / f"{lost}.las").unlink()
    kept = refined_files(manifest)
    output = tmp_path / "merged.las"
    result = lrd.refine_tiles(manifest, client, output=output, threads_per_task=2)
    assert result["refined"] == [lost]
    assert sorted(result["skipped"]) == sorted(kept) and result["failed"] == {}
    assert {name: t for name, t in refined_files(manifest).items() if name != lost} == kept
    assert worker_threads(client, result["workers"][lost]) == "2"
    printed = capsys.readouterr().out
    assert f"[1/1] {lost}: " in printed and " s on tcp://" in printed
    assert output.read_bytes() == city["reference"]


def test_a_broken_tile_fails_the_run_naming_it_and_a_rerun_finishes(client, city, manifest,
                                                                    tmp_path, capfd):
    names = tile_names(manifest)
    broken = names[len(names) // 2]
    tile = manifest.parent / "tiles" / f"{broken}.las"
    good = tile.read_bytes()
    tile.write_bytes(b"not a LAS file " * 100)
    output = tmp_path / "merged.las"
    args = [str(manifest), "--scheduler", client.scheduler.address, "--output", str(output)]
    assert lrd.main(args + ["--quiet"]) == 1
    stderr = capfd.readouterr().err
    # The library's own message, carried from the worker by the tile's batch report.
    assert f"tile {broken}: las: '" in stderr and f"{broken}.las" in stderr
    assert "rerun" in stderr and "nothing merged" in stderr
    assert not output.exists()
    assert sorted(refined_files(manifest)) == [name for name in names if name != broken]
    tile.write_bytes(good)
    assert lrd.main(args) == 0
    printed = capfd.readouterr().out
    assert f"[1/1] {broken}: " in printed and f"{len(names) - 1} skipped" in printed
    assert "merge: " in printed
    assert output.read_bytes() == city["reference"]


def test_a_task_outside_a_cluster_and_a_manifest_a_worker_cannot_see(manifest, monkeypatch):
    monkeypatch.setenv("LIDAR_REFINE_THREADS", "7")
    name = tile_names(manifest)[0]
    done = lrd.refine_tile(str(manifest), name, "auto", 1)
    assert done["tile"] == name and done["worker"] is None and done["seconds"] > 0
    assert os.environ["LIDAR_REFINE_THREADS"] == "1"
    assert sorted(refined_files(manifest)) == [name]
    absent = str(manifest.parent / "elsewhere" / "manifest.json")
    with pytest.raises(lrd.TileError, match=f"tile {name}: the manifest '{absent}' is not visible"):
        lrd.refine_tile(absent, name)


def test_the_command_line_starts_its_own_local_cluster(city, manifest, tmp_path):
    output = tmp_path / "merged.las"
    completed = run([sys.executable, "-m", "lidar_refine.dask", manifest, "--workers", "2",
                     "--backend", "auto", "--output", output, "--quiet"])
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout == ""
    assert output.read_bytes() == city["reference"]


def test_help_usage_and_a_missing_manifest(tmp_path):
    shown = run([sys.executable, "-m", "lidar_refine.dask", "--help"])
    assert shown.returncode == 0
    assert "--scheduler" in shown.stdout and "--threads-per-task" in shown.stdout
    absent = tmp_path / "absent" / "manifest.json"
    missing = run([sys.executable, "-m", "lidar_refine.dask", absent])
    assert missing.returncode == 1
    assert f"manifest: cannot open '{absent}'" in missing.stderr
    for wrong in (["--workers", "0"], ["--backend", "cuda"],
                  ["--scheduler", "tcp://x:1", "--workers", "2"]):
        usage = run([sys.executable, "-m", "lidar_refine.dask", absent] + wrong)
        assert usage.returncode == 2 and "usage:" in usage.stderr, wrong
    not_a_manifest = tmp_path / "other.json"
    not_a_manifest.write_text('{"format": "something else"}')
    other = run([sys.executable, "-m", "lidar_refine.dask", not_a_manifest])
    assert other.returncode == 1 and "is not a manifest of `lidar-refine tile`" in other.stderr


def test_without_distributed_the_error_names_the_extra(manifest):
    script = ("import sys; sys.modules['distributed'] = None; "
              "import lidar_refine.dask as d; sys.exit(d.main(sys.argv[1:]))")
    completed = run([sys.executable, "-c", script, manifest])
    assert completed.returncode == 1
    assert "pip install 'lidar-refine[dask]'" in completed.stderr


def test_python_m_lidar_refine_runs_tile_refine_manifest_and_merge(city, tmp_path):
    work, output = tmp_path / "work", tmp_path / "merged.las"
    python_m = [sys.executable, "-m", "lidar_refine"]
    steps = [
        ["tile", city["source"], "--output-dir", work, "--size", TILE_SIZE, "--quiet"],
        ["refine", "--manifest", work / "manifest.json", "--tile", "tile_0_0", "--quiet"],
        ["refine", "--manifest", work / "manifest.json", "--skip-existing", "--jobs", "2",
         "--quiet"],
        ["merge", work / "manifest.json", output, "--quiet"],
    ]
    for step in steps:
        completed = run(python_m + step)
        assert completed.returncode == 0, (step, completed.stderr)
    assert output.read_bytes() == city["reference"]
