"""Meshes of any quality from Python: sign= and shell= as the CLI's --sign and
--shell (same bytes), bad values refused, coverage warnings as UserWarning."""

import warnings

import pytest

import isoz
from conftest import cli_encode

FACE = "OFF\n3 1 0\n0 0 0\n1 0 0\n0.3 0.9 0\n3 0 1 2\n"


def test_sign_and_shell_give_the_cli_bytes(tmp_path):
    path = tmp_path / "face.off"
    path.write_text(FACE)
    assert isoz.encode(str(path), resolution=32) == cli_encode(tmp_path, str(path), "--resolution", "32")
    assert isoz.encode(str(path), resolution=32, sign="shell", shell=1.5) == cli_encode(
        tmp_path, str(path), "--resolution", "32", "--sign", "shell", "--shell", "1.5")
    with pytest.raises(ValueError, match="sign must be 'auto', 'closed', 'winding' or 'shell'"):
        isoz.encode(str(path), sign="sometimes")


def test_coverage_below_99_percent_warns(tmp_path):
    # A closed box with a second, overlapping box: the walls inside the union
    # are not surface, so part of the area does not arrive.
    v = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    lines = ["OFF", "16 12 0"]
    lines += ["%g %g %g" % p for p in v] + ["%g %g %g" % (p[0] + 0.5, p[1] + 0.3, p[2] + 0.2) for p in v]
    lines += ["4 %d %d %d %d" % q for q in quads] + ["4 %d %d %d %d" % tuple(i + 8 for i in q) for q in quads]
    path = tmp_path / "boxes.off"
    path.write_text("\n".join(lines) + "\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        isoz.encode(str(path), resolution=32, sign="winding")
    assert any("of the mesh's area lies within 2 voxels" in str(w.message) for w in caught)
