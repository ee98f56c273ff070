#!/usr/bin/env python3
"""BD-rate of one inter coding against another, from sequence_bdrate.py's table.

sequence_bdrate.py measures inter against intra. To compare two inter codings
of the same frames (e.g. format 3.2's smooth motion field against 3.1's inter
frames), run it twice on the frames with different --name and --inter-args
(the second with --reuse-intra), then

  benchmarks/sequence_bdrate_between.py ANCHOR_NAME TEST_NAME [--csv benchmarks/out/sequence_bdrate.csv]

prints the BD-rate of TEST's inter rows against ANCHOR's (mean distance, RMS
and Hausdorff as quality, as sequence_bdrate.py does), and the bytes ratio at
each common --error.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bdrate import bd_rate, quality  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("anchor")
    ap.add_argument("test")
    ap.add_argument("--csv", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "out",
                                                  "sequence_bdrate.csv"))
    a = ap.parse_args()
    with open(a.csv) as f:
        rows = [r for r in csv.DictReader(f) if r["mode"] == "inter"]
    got = {}
    for name in (a.anchor, a.test):
        got[name] = {float(r["error"]): r for r in rows if r["sequence"] == name}
        if not got[name]:
            raise SystemExit("sequence_bdrate_between: no inter rows of %s in %s" % (name, a.csv))

    def curve(name, key):
        return [(float(r["bytes"]), quality(float(r[key]) * 1e-4)) for _, r in sorted(got[name].items())]

    out = []
    for key, label in (("mean_e4", "mean"), ("rms_e4", "RMS"), ("hausdorff_e4", "Hausdorff")):
        bd, _ = bd_rate(curve(a.anchor, key), curve(a.test, key))
        out.append("%s %s" % (label, "n/a" if bd is None else "%+.1f%%" % bd))
    print("%s against %s: BD-rate %s" % (a.test, a.anchor, ", ".join(out)))
    for e in sorted(set(got[a.anchor]) & set(got[a.test]), reverse=True):
        x, y = got[a.anchor][e], got[a.test][e]
        print("  --error %-7g bytes %s / %s = %.3f; mean distance %s / %s e-4" %
              (e, y["bytes"], x["bytes"], float(y["bytes"]) / float(x["bytes"]), y["mean_e4"], x["mean_e4"]))


if __name__ == "__main__":
    main()
