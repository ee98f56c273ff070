#!/usr/bin/env python3
"""The slope of intra coding's rate against its distortion: what the frame choice's lambda is.

The sequence encoder weighs each candidate coding of a frame by
J = bytes + lambda x D (src/isoz/core/sequence/frame_cost.h), D the sum of the
squared distances of the decoded vertices to their input along the input
mesh's normals (voxels^2). For J to trade bytes against distortion as intra
coding itself does, lambda is the negative slope -dR/dD of intra coding's
rate-distortion curve. This codes N frames alone (`--key-interval 1`) at each
--error point, reads every frame's bytes and D (`isoz encode --json`, the
chosen candidate's distortion_vox2), and prints for each pair of
neighbouring points the slope and the slope times e^2 (e the geometric mean of
the two errors): where that is about constant, lambda = c / e^2.

  /usr/bin/python3 benchmarks/sequence_lambda.py FOLDER [--frames N] [--start S] [--errors 0.2,0.1,...]
"""
import argparse
import glob
import json
import math
import os
import subprocess
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", help="frame folder (frame_*.vdb)")
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--errors", default="0.2,0.1,0.05,0.025,0.0125")
    ap.add_argument("--build", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build"))
    a = ap.parse_args()
    isoz = os.path.join(a.build, "apps", "isoz", "isoz")
    files = sorted(glob.glob(os.path.join(a.folder, "frame_*.vdb")))[a.start : a.start + a.frames]
    fd, out = tempfile.mkstemp(prefix="sequence_lambda_", suffix=".isozs")
    os.close(fd)
    points = []
    for e in [float(x) for x in a.errors.split(",")]:
        j = json.loads(subprocess.run([isoz, "encode", "--sequence", *files, "--error", str(e), "--key-interval", "1",
                                       "-o", out, "--json", "-q"], check=True, capture_output=True, text=True).stdout)
        rate = sum(f["bytes"] for f in j["frames"])
        dist = sum(f["candidates"][0]["distortion_vox2"] for f in j["frames"])
        verts = sum(f["vertices"] for f in j["frames"])
        points.append((e, rate, dist))
        print("--error %-7g %10d B  D %12.4f voxel^2  (RMS %.4f voxel over %d vertices)" %
              (e, rate, dist, math.sqrt(dist / max(verts, 1)), verts))
    os.remove(out)
    print("\n| --error pair | -dR/dD (B / voxel^2) | x e^2 |\n|---|---:|---:|")
    for (e0, r0, d0), (e1, r1, d1) in zip(points, points[1:]):
        slope = -(r1 - r0) / (d1 - d0)
        print("| %g - %g | %.1f | %.3f |" % (e0, e1, slope, slope * e0 * e1))


if __name__ == "__main__":
    main()
