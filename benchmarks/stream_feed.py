#!/usr/bin/env python3
"""StreamDecoder fed a stream in N equal pieces, current() after each piece:
what a caller pays for a picture at every append (stream_decoder.h, "Cost").

    benchmarks/stream_feed.py [BUILD_DIR] [DATA_DIR]

Encodes the bonsai scan (iso 60) with BUILD_DIR's isoz (default build), then
for N = 1, 4, 16, 64 feeds it to isoz.StreamDecoder (BUILD_DIR's Python
module) and times the N current() calls together. Each current() decodes its
prefix from the first byte, so the total grows with N (about N/2 whole
decodes) rather than staying at one decode: O(n^2 / piece) for n bytes. The
'x whole' column is the total over one current() of the whole stream.
Wall times of this process; about 1 minute on two cores.
"""
import os
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "build"))
data = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "..", "shared", "data"))
sys.path.insert(0, os.path.join(build, "python"))
import isoz  # noqa: E402  (the build's module)

with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "bonsai.isoz")
    subprocess.run([os.path.join(build, "apps", "isoz", "isoz"), "encode",
                    os.path.join(data, "volumes", "bonsai_256x256x256_uint8.raw.gz"), "--iso", "60", "-q", "--json",
                    "-o", path], check=True, stdout=subprocess.DEVNULL)
    stream = open(path, "rb").read()

whole = None
print("bonsai, %d bytes" % len(stream))
print("%8s %12s %12s %18s %10s" % ("pieces", "wall s", "CPU s", "CPU s a current()", "x whole"))
for pieces in (1, 4, 16, 64):
    dec = isoz.StreamDecoder()
    start, cpu = time.perf_counter(), time.process_time()
    for k in range(pieces):
        dec.append(stream[len(stream) * k // pieces:len(stream) * (k + 1) // pieces])
        dec.current()
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    assert dec.complete
    whole = whole or cpu
    print("%8d %12.2f %12.2f %18.3f %10.1f" % (pieces, wall, cpu, cpu / pieces, cpu / whole))
