"""What peers.py and rd.py share: running the build's tools in a work folder.

Python standard library only. A failed command raises RuntimeError with its
command line and the tail of its stderr.
"""
import json
import os
import subprocess
import sys
import time


def log(msg):
    print(msg, file=sys.stderr, flush=True)


class Runner:
    """The build's isoz and its .vdb mesh helper, `isoz distance` with the
    --samples asked for, and files in the work folder."""

    def __init__(self, args, work, distance_args=()):
        self.isoz = os.path.join(args.build, "apps", "isoz", "isoz")
        self.helper = os.path.join(args.build, "benchmarks", "isoz_bench_vdb_mesh")
        self.samples = args.samples
        self.work = work
        self.distance_args = list(distance_args)  # more options of every `isoz distance`

    def timed(self, cmd, want_json=False):
        """Runs cmd; returns (wall seconds, parsed JSON of stdout or stdout)."""
        t = time.perf_counter()
        p = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        sec = time.perf_counter() - t
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n{p.stderr.strip()[-2000:]}")
        if want_json:
            out = p.stdout.strip()
            return sec, json.loads(out[out.index("{"):])
        return sec, p.stdout

    def run(self, cmd, want_json=False):
        """Runs cmd; returns the parsed JSON of stdout, or stdout."""
        return self.timed(cmd, want_json)[1]

    def distance_json(self, mesh, ref):
        """`isoz distance mesh ref --json`, parsed."""
        cmd = [self.isoz, "distance", mesh, ref, "--json", *self.distance_args]
        if self.samples:
            cmd += ["--samples", self.samples]
        return self.run(cmd, True)

    def path(self, name):
        return os.path.join(self.work, name)
