"""The README's Python examples, run as they are written.

Every ```python block of the README's "Python" section runs, in order, in one
namespace, in a fresh folder next to which ../shared/data is the shared data
set (as in the README's own layout).
"""

import os
import re

import pytest

SOURCE = os.environ.get("ISOZ_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "../.."))
DATA = os.environ.get("ISOZ_SHARED_DATA", os.path.join(SOURCE, "../shared/data"))


def python_blocks():
    with open(os.path.join(SOURCE, "README.md")) as f:
        text = f.read()
    section = re.search(r"^## Python\n(.*?)(?=^## )", text, re.S | re.M)
    assert section, "README.md has no '## Python' section"
    blocks = re.findall(r"^```python\n(.*?)^```", section.group(1), re.S | re.M)
    assert blocks, "the Python section has no python example"
    return blocks


def test_readme_python_examples(tmp_path, monkeypatch):
    if not os.path.isdir(DATA):
        pytest.fail("shared data folder %s is missing (configure with -DISOZ_SHARED_DATA=...)" % DATA)
    (tmp_path / "shared").mkdir()
    os.symlink(os.path.abspath(DATA), tmp_path / "shared" / "data")
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    namespace = {"__name__": "__main__"}
    for block in python_blocks():
        exec(compile(block, "README.md", "exec"), namespace)


def test_readme_cmake_examples_are_the_tested_consumers():
    with open(os.path.join(SOURCE, "README.md")) as f:
        text = f.read()
    section = re.search(r"^## CMake package\n(.*?)(?=^## )", text, re.S | re.M)
    assert section, "README.md has no '## CMake package' section"
    blocks = re.findall(r"^```cmake\n(.*?)^```", section.group(1), re.S | re.M)
    assert len(blocks) == 2
    for block, consumer in zip(blocks, ["decoder_consumer", "full_consumer"]):
        with open(os.path.join(SOURCE, "tests", "package", consumer, "CMakeLists.txt")) as f:
            assert block in f.read(), consumer
