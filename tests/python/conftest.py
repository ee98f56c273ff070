"""Shared fixtures: the isoz binary, the shared data, and a CLI runner.

ctest sets PYTHONPATH (the build tree's python/ folder), ISOZ_BINARY and
ISOZ_SHARED_DATA (tests/python/tests.cmake).
"""

import os
import subprocess

import pytest

ISOZ = os.environ.get("ISOZ_BINARY", "isoz")
DATA = os.environ.get("ISOZ_SHARED_DATA", os.path.join(os.path.dirname(__file__), "../../../shared/data"))


def data(*parts):
    path = os.path.join(DATA, *parts)
    if not os.path.exists(path):
        # A data test never skips (tests/support/shared_data.h): missing data fails it.
        pytest.fail("shared data file %s is missing (configure with -DISOZ_SHARED_DATA=/path/to/shared/data)" % path)
    return path


# The isoz binary without the interpreter's LD_PRELOAD: the sanitizer stage
# preloads the ASan runtime into python3 (tests/python/tests.cmake), and the
# instrumented binary has its own, static one.
_CLI_ENV = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}


def run_isoz(*args, check=True):
    r = subprocess.run([ISOZ, *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       env=_CLI_ENV)
    if check and r.returncode != 0:
        raise AssertionError("isoz %s failed: %s" % (" ".join(map(str, args)), r.stderr))
    return r


def cli_error(*args):
    """The message of `isoz: error: MESSAGE` for a command that must fail."""
    r = run_isoz(*args, check=False)
    assert r.returncode == 1, r
    lines = r.stderr.strip().splitlines()
    assert lines and lines[-1].startswith("isoz: error: "), r.stderr
    return lines[-1][len("isoz: error: "):]


def cli_encode(tmp_path, source, *options):
    out = tmp_path / "cli.isoz"
    run_isoz("encode", source, "-o", out, "-q", *options)
    return out.read_bytes()


def read_obj(path):
    """Vertices (float32) and faces (lists of 0-based indices) of an OBJ that isoz wrote."""
    import numpy as np
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                vertices.append([float(x) for x in t[1:4]])
            elif t[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in t[1:]])
    return np.array(vertices, dtype=np.float32).reshape(-1, 3), faces
