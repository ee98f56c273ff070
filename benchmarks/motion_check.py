#!/usr/bin/env python3
"""Checks isoz_make_sequence's motion measurement (DIR/motion.tsv) on the one
sequence whose motion is known in closed form: a sphere of radius R moved by s
voxels a frame. A point of the new sphere at angle theta to the motion lies
sqrt(R^2 + s^2 + 2 R s cos theta) - R ~ s |cos theta| from the old sphere, and
|cos theta| is uniform on [0, 1] over the sphere's area, so the distances are
nearly uniform on [0, s]: median ~ s/2, 90th percentile ~ 0.9 s, largest s.

    motion_check.py ISOZ_MAKE_SEQUENCE SCRATCH_DIR
"""
import csv
import math
import os
import subprocess
import sys


def main():
    make, scratch = sys.argv[1:3]
    out = os.path.join(scratch, "motion_check")
    radius, step = 20.0, 2.0
    subprocess.run([make, "sphere", "--resolution", "64", "--radius", str(radius), "--step", str(step), "--frames", "3",
                    "-o", out, "--quiet"], check=True)
    rows = list(csv.DictReader(open(os.path.join(out, "motion.tsv")), delimiter="\t"))
    assert [int(r["frame"]) for r in rows] == [1, 2], rows
    # Exact distances for theta uniform in cos on [-1, 1] (the distance's sign dropped).
    exact = sorted(abs(math.sqrt(radius**2 + step**2 + 2 * radius * step * c) - radius)
                   for c in (-1 + 2 * (i + 0.5) / 20000 for i in range(20000)))
    want = {"median_vox": exact[len(exact) // 2], "p90_vox": exact[int(0.9 * len(exact))], "max_vox": exact[-1]}
    for r in rows:
        for key, w in want.items():
            got = float(r[key])
            # volumeToMesh's vertices are not exactly area-uniform on the sphere: 5%.
            if abs(got - w) > 0.05 * w:
                sys.exit("motion_check: frame %s %s = %.4f voxels, expected %.4f" % (r["frame"], key, got, w))
    print("motion_check: sphere moved %.1f voxels a frame measures median %s, 90th pct %s, max %s voxels (expected "
          "%.3f, %.3f, %.3f)" % (step, rows[0]["median_vox"], rows[0]["p90_vox"], rows[0]["max_vox"],
                                 want["median_vox"], want["p90_vox"], want["max_vox"]))


if __name__ == "__main__":
    main()
