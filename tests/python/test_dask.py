"""python/examples/dask_frames.py on a LocalCluster of 2 worker processes:
every frame's bytes equal a single-process isoz.encode of it."""

import os
import sys

import pytest

import isoz

# Dependencies of the suite (.ci/install-deps.sh): missing, the test fails, never skips.
import distributed  # noqa: E402
import pyopenvdb  # noqa: E402

EXAMPLES = os.path.join(os.environ.get("ISOZ_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "../..")),
                        "python", "examples")
sys.path.insert(0, EXAMPLES)
import dask_frames  # noqa: E402


def write_frames(folder, count=6):
    """A sphere growing and moving: 64^3-voxel level sets, one .vdb per frame."""
    folder.mkdir()
    for i in range(count):
        grid = pyopenvdb.createLevelSetSphere(radius=20.0 + i, center=(32 + i, 32, 32 - 0.5 * i), voxelSize=1.0)
        grid.name = "frame"
        pyopenvdb.write(str(folder / ("frame_%03d.vdb" % i)), grids=[grid])
    return sorted(str(p) for p in folder.glob("*.vdb"))


def test_local_cluster_matches_a_single_process(tmp_path, capsys):
    frames = write_frames(tmp_path / "frames")
    dask_frames.main([str(tmp_path / "frames"), str(tmp_path / "out"), "--workers", "2"])
    for frame in frames:
        out = tmp_path / "out" / (os.path.basename(frame)[:-4] + ".isoz")
        assert out.read_bytes() == isoz.encode(frame), frame
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == len(frames) + 1 and lines[-1].startswith("encoded 6 frames: ")


def test_workers_are_other_processes(tmp_path):
    from distributed import Client, LocalCluster
    frames = write_frames(tmp_path / "frames", count=2)
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        pids = set(client.run(os.getpid).values())
        assert os.getpid() not in pids and len(pids) == 2
        sizes = dask_frames.compress_frames(client, frames, str(tmp_path / "out"), iso=0.5)
    for frame in frames:
        assert sizes[frame] == len(isoz.encode(frame, iso=0.5))
