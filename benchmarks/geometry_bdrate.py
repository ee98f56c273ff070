#!/usr/bin/python3
"""isoz against isoz: the BD-rate of one set of encode options against another.

For each model, `isoz_bench_codec --error E` over the --quick sweep of rd.py
(E = 0.06, 0.035, 0.025, 0.0125, 0.006 voxel), once with the anchor's options
and once with the test's; rate = whole stream bytes, distortion = RMS against
the unquantised Dual Contouring mesh (the same reference for both, since the
quantisation bins are the same). Prints bytes @ RMS per point and the
BD-rate (bdrate.py) per model and its mean. This is how a geometry coding
change is measured before rd.sh sets it against Draco.

    benchmarks/geometry_bdrate.py [--build build] [--data ../shared/data]
        [--models bonsai,engine,stent,lidc2,headsq] [--anchor "OPTS"] [--test "OPTS"] [-j 2]

Example (what the tangents' rate-distortion optimised bins gain):
    benchmarks/geometry_bdrate.py --anchor "--rdo-tangent 0" --test ""
"""
import argparse
import json
import os
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bdrate import bd_rate, quality  # noqa: E402
from rd import MODELS, QUICK_ERRORS  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--build", default=os.path.join(os.path.dirname(here), "build"))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(here), "..", "shared", "data"))
    ap.add_argument("--models", default="bonsai,engine,stent,lidc2,headsq")
    ap.add_argument("--anchor", default="--rdo-tangent 0", help="isoz_bench_codec options of the anchor")
    ap.add_argument("--test", default="", help="isoz_bench_codec options of the test")
    ap.add_argument("-j", type=int, default=2, help="parallel runs")
    args = ap.parse_args()
    models = {m[0]: m for m in MODELS}
    want = args.models.split(",")
    for m in want:
        if m not in models:
            sys.exit(f"unknown model {m}; known: {','.join(models)}")
    codec = os.path.join(args.build, "benchmarks", "isoz_bench_codec")

    def one(job):
        name, opts, e = job
        _, _, src, inopts = models[name]
        cmd = [codec, os.path.join(args.data, src)] + inopts + ["--error", f"{e:g}"] + shlex.split(opts)
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode:
            raise RuntimeError(" ".join(cmd) + " failed:\n" + p.stderr)
        j = json.loads(p.stdout[p.stdout.index("{"):])
        return name, opts, e, j["bytes_total"], j["vs_unquantised"]["rms_e4"]

    jobs = [(m, o, e) for m in want for o in (args.anchor, args.test) for e in QUICK_ERRORS]
    with ThreadPoolExecutor(args.j) as ex:
        results = list(ex.map(one, jobs))
    print(f"anchor: [{args.anchor}]   test: [{args.test}]   (bytes @ RMS x1e-4 vs the unquantised mesh)")
    rates = []
    for m in want:
        curve = {o: [(b, r) for (n, oo, e, b, r) in results if n == m and oo == o] for o in (args.anchor, args.test)}
        a = [(b, quality(r * 1e-4)) for b, r in curve[args.anchor]]
        t = [(b, quality(r * 1e-4)) for b, r in curve[args.test]]
        rate, _ = bd_rate(a, t)
        rates.append(rate)
        pts = lambda c: " ".join(f"{b}@{r:.3f}" for b, r in c)  # noqa: E731
        print(f"{m:<9} BD-rate {rate:+6.2f}%   anchor {pts(curve[args.anchor])}")
        print(f"{'':<9}                   test   {pts(curve[args.test])}")
    print(f"mean      BD-rate {sum(rates) / len(rates):+6.2f}%  ({len(rates)} models)")


if __name__ == "__main__":
    main()
