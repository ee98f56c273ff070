#!/usr/bin/python3
"""Compress a folder of frames with isoz on a Dask cluster.

    /usr/bin/python3 dask_frames.py FRAMES_DIR OUT_DIR                  # a LocalCluster here
    /usr/bin/python3 dask_frames.py FRAMES_DIR OUT_DIR --workers 8
    /usr/bin/python3 dask_frames.py FRAMES_DIR OUT_DIR --scheduler tcp://head-node:8786

Every worker runs isoz.encode(frame) on one file and returns the bytes; this
process writes them to OUT_DIR/<frame>.isoz and prints one line per frame.
With --scheduler, the workers are those of a running cluster (started with
`dask scheduler` on one machine and `dask worker tcp://head-node:8786` on the
others); each worker must be able to `import isoz` and read FRAMES_DIR (a
shared file system), and only this process writes OUT_DIR.
"""

import argparse
import glob
import os
import sys
import time

import isoz
from distributed import Client, LocalCluster, as_completed


def output_name(path):
    name = os.path.basename(path)
    for ext in (".gz", ".raw", ".vdb", ".ply", ".obj", ".off", ".stl"):
        if name.endswith(ext):
            name = name[: -len(ext)]
    return name + ".isoz"


def compress_frames(client, frames, out_dir, **options):
    """Encodes every frame on the cluster; returns {frame: bytes written}."""
    os.makedirs(out_dir, exist_ok=True)
    futures = client.map(isoz.encode, frames, pure=False, **options)
    frame_of = {f.key: path for f, path in zip(futures, frames)}
    sizes = {}
    start = time.monotonic()
    for future, data in as_completed(futures, with_results=True):
        path = frame_of[future.key]
        with open(os.path.join(out_dir, output_name(path)), "wb") as f:
            f.write(data)
        sizes[path] = len(data)
        size_in = os.path.getsize(path)
        print("%s: %d B -> %d B (%.2f : 1)" % (path, size_in, len(data), size_in / len(data)), flush=True)
    total_in = sum(os.path.getsize(p) for p in frames)
    total_out = sum(sizes.values())
    print("encoded %d frames: %d B -> %d B (%.2f : 1), %.2f s"
          % (len(frames), total_in, total_out, total_in / max(total_out, 1), time.monotonic() - start), flush=True)
    return sizes


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("frames", help="folder of frames")
    p.add_argument("out", help="output folder")
    p.add_argument("--pattern", default="*.vdb", help="frames in the folder (default *.vdb)")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    p.add_argument("--iso", type=float, help="iso value (raw volumes need one)")
    a = p.parse_args(argv)
    frames = sorted(glob.glob(os.path.join(a.frames, a.pattern)))
    if not frames:
        sys.exit("dask_frames.py: no %s in %s" % (a.pattern, a.frames))
    options = {} if a.iso is None else {"iso": a.iso}
    if a.scheduler:
        with Client(a.scheduler) as client:
            compress_frames(client, frames, a.out, **options)
    else:
        with LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            compress_frames(client, frames, a.out, **options)


if __name__ == "__main__":
    main()
