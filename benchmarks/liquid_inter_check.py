#!/usr/bin/env python3
"""Checks isoz_bench_liquid_inter's back-tracing on the one generated sequence
whose frames follow their velocity almost exactly: Enright's test
(isoz_make_sequence enright, WENO5 advection and renormalisation). Moved back
by the true velocity, the previous frame must meet the new surface within a
small fraction of a voxel, far closer than the unmoved frame does; a field
fitted to that velocity must land in between. A wrong time direction, time
unit or voxel size in the lab makes "true" miss by about the motion itself.
The surface-only fit (surf16: no velocity, only the two surfaces) must come
within a tenth of the unmoved miss too: a wrong sign in its Gauss-Newton
step leaves it at or beyond "zero".

    liquid_inter_check.py ISOZ_MAKE_SEQUENCE ISOZ_BENCH_LIQUID_INTER SCRATCH_DIR
"""
import glob
import os
import re
import subprocess
import sys


def main():
    make, lab, scratch = sys.argv[1:4]
    out = os.path.join(scratch, "liquid_inter_check")
    subprocess.run([make, "enright", "--resolution", "64", "--frames", "3", "--frames-per-period", "60", "-o", out,
                    "--quiet"], check=True)
    frames = sorted(glob.glob(os.path.join(out, "frame_*.vdb")))
    text = subprocess.run([lab, "--field", "enright"] + frames, check=True, capture_output=True, text=True).stdout
    summary = text[text.index("all "):]
    median = {m.group(1): float(m.group(2)) for m in re.finditer(r"^\s+(\S+)\s+\|offset\| median ([0-9.]+)", summary,
                                                                  re.M)}
    assert set(median) >= {"zero", "true", "fit16", "surf16"}, summary
    if not (median["zero"] > 0.3 and median["true"] < 0.05 and median["true"] < median["zero"] / 10
            and median["fit16"] < median["zero"] and median["surf16"] < median["zero"] / 10):
        sys.exit("liquid_inter_check: medians (voxels) %s; expected zero > 0.3, true < 0.05 and < zero / 10, "
                 "fit16 < zero, surf16 < zero / 10" % median)
    print("liquid_inter_check: Enright at 64^3, 60 frames a period: |offset| median zero %.3f, true %.4f, fit16 %.3f, "
          "surf16 %.3f voxels" % (median["zero"], median["true"], median["fit16"], median["surf16"]))


if __name__ == "__main__":
    main()
