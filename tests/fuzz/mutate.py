#!/usr/bin/env python3
"""Hostile-stream check of the isoz CLI: mutated streams whose CRCs are recomputed.

    tests/fuzz/mutate.py ISOZ STREAM... [--count N] [--seed S] [--max-vertices V]
                         [--time-limit SEC] [--memory-limit MIB] [--keep DIR]

Each mutant changes 1..8 bytes of one chunk's payload (or of the header's),
then recomputes that chunk's CRC, so the garbage gets past the CRCs and reaches
the decoder. Every mutant is decoded strictly and as a prefix (a random cut)
with `isoz decode --check --max-vertices V`. A run passes when it

  - ends by itself (no signal, no crash) within the time limit and memory limit,
  - exits 0, or exits 1 with exactly one stderr line, `isoz: error: ...`,
  - never prints `decoder bug` (--check converts the mesh to OpenMesh and
    fails on any face OpenMesh rejects: a non-manifold mesh).

Prints one line per failure and a summary; exits 1 if any run failed. With
--keep DIR the failing mutants are written there (replay: isoz decode FILE).
"""
import argparse
import os
import random
import resource
import signal
import subprocess
import sys
import tempfile
import time
import zlib


def varint(data, pos):
    value, shift = 0, 0
    while True:
        b = data[pos]
        pos += 1
        value |= (b & 0x7F) << shift
        if not b & 0x80:
            return value, pos
        shift += 7


def regions(data):
    """(crc_pos, crc_start, payload_start, payload_end) for the header and each chunk.

    The header CRC covers magic .. payload; a chunk CRC covers type, length
    and payload, and sits between the length and the payload."""
    out = []
    pos = 6
    length, pos = varint(data, pos)
    out.append(("header", pos + length, 0, pos, pos + length))
    pos += length + 4
    while pos < len(data):
        start = pos
        length, pos = varint(data, pos + 1)
        crc_pos = pos
        pos += 4
        out.append((chr(data[start]), crc_pos, start, pos, pos + length))
        pos += length
    return out


def recompute(data, region):
    _, crc_pos, crc_start, p0, p1 = region
    # A chunk's framing (type, length) ends at its CRC; the header's (magic,
    # version, length) ends where its payload starts.
    framing = bytes(data[crc_start:min(crc_pos, p0)])
    crc = zlib.crc32(bytes(data[p0:p1]), zlib.crc32(framing))
    data[crc_pos:crc_pos + 4] = crc.to_bytes(4, "little")


def mutate(data, rng):
    data = bytearray(data)
    rs = [r for r in regions(data) if r[4] > r[3]]
    region = rng.choice(rs)
    _, _, _, p0, p1 = region
    for _ in range(rng.randint(1, 8)):
        i = rng.randrange(p0, p1)
        kind = rng.random()
        if kind < 0.4:
            data[i] ^= 1 << rng.randrange(8)
        elif kind < 0.8:
            data[i] = rng.randrange(256)
        else:
            data[i] = rng.choice((0, 0xFF, 0x7F, 0x80))
    recompute(data, region)
    return bytes(data), region[0]


def run(cmd, time_limit, memory_limit):
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    try:
        _, err = p.communicate(timeout=time_limit * 3)
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        _, err = p.communicate()
        timed_out = True
    seconds = time.monotonic() - t0
    return p.returncode, err.decode(errors="replace"), seconds, timed_out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("isoz")
    ap.add_argument("streams", nargs="+")
    ap.add_argument("--count", type=int, default=60, help="mutants per stream (default 60)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-vertices", type=int, default=2000000, help="passed to isoz decode (0: not passed)")
    ap.add_argument("--time-limit", type=float, default=10.0, help="seconds a decode may take (default 10)")
    ap.add_argument("--memory-limit", type=float, default=1024.0, help="MiB a decode may use (default 1024)")
    ap.add_argument("--keep", help="write failing mutants to this folder")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    failures = runs = 0
    outcomes = {"decoded": 0, "error": 0}
    slowest = (0.0, "")
    biggest = (0.0, "")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.ply")
        for stream in a.streams:
            with open(stream, "rb") as f:
                original = f.read()
            for n in range(a.count):
                mutant, where = mutate(original, rng)
                path = os.path.join(tmp, "m.isoz")
                with open(path, "wb") as f:
                    f.write(mutant)
                cut = rng.randrange(len(mutant) + 1)
                for mode, extra in (("strict", []), ("prefix", ["--bytes", str(cut)])):
                    cmd = [a.isoz, "decode", path, "-o", out, "--check"] + extra
                    if a.max_vertices > 0:
                        cmd += ["--max-vertices", str(a.max_vertices)]
                    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
                    rc, err, seconds, timed_out = run(cmd, a.time_limit, a.memory_limit)
                    # ru_maxrss of children is the largest child so far: only a new maximum is this run's.
                    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
                    mib = after / 1024.0 if after > before else 0.0
                    runs += 1
                    lines = [l for l in err.splitlines() if l.strip()]
                    problem = None
                    if timed_out or seconds > a.time_limit:
                        problem = "took %.1f s" % seconds
                    elif rc < 0:
                        problem = "killed by signal %d" % -rc
                    elif mib > a.memory_limit:
                        problem = "used %.0f MiB" % mib
                    elif "decoder bug" in err:
                        problem = "decoder bug: " + (lines[0] if lines else "")
                    elif rc == 0:
                        outcomes["decoded"] += 1
                    elif rc == 1 and len(lines) == 1 and lines[0].startswith("isoz: error: "):
                        outcomes["error"] += 1
                    else:
                        problem = "exit %d with %d stderr lines: %s" % (rc, len(lines), " | ".join(lines[:3]))
                    if seconds > slowest[0]:
                        slowest = (seconds, "%s #%d %s" % (os.path.basename(stream), n, mode))
                    if mib > biggest[0]:
                        biggest = (mib, "%s #%d %s" % (os.path.basename(stream), n, mode))
                    if problem:
                        failures += 1
                        name = "%s-%d-%s.isoz" % (os.path.basename(stream), n, mode)
                        print("FAIL %s (chunk %s%s): %s" % (name, where, "" if mode == "strict" else ", cut %d" % cut, problem))
                        if a.keep:
                            os.makedirs(a.keep, exist_ok=True)
                            with open(os.path.join(a.keep, name), "wb") as f:
                                f.write(mutant if mode == "strict" else mutant[:cut])
    print("%d runs: %d decoded, %d clear errors, %d failures; slowest %.2f s (%s), largest %.0f MiB (%s)"
          % (runs, outcomes["decoded"], outcomes["error"], failures, slowest[0], slowest[1], biggest[0], biggest[1]))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
