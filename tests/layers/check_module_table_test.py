#!/usr/bin/env python3
"""Properties of .ci/check_module_table.py on the repository's own table and CMake.

The real table passes; every one-step break of it (a row removed, a library or
layer added, a folder dropped, a dependency dropped) fails and names what broke.

Usage: check_module_table_test.py REPO
"""
import copy
import os
import re
import sys

repo = sys.argv[1]
sys.path.insert(0, os.path.join(repo, ".ci"))
import check_layers  # noqa: E402
import check_module_table as table  # noqa: E402

doc = open(os.path.join(repo, "docs", "ARCHITECTURE.md"), encoding="utf-8").read()
libs = table.cmake_libraries(repo)
layers = check_layers.SRC_LAYERS
failures = []


def expect(name, errors, word):
    if not errors:
        failures.append(f"{name}: no error")
    elif not any(word in e for e in errors):
        failures.append(f"{name}: no error names {word}: {errors}")


errors = table.check(repo, layers, doc, libs)
if errors:
    failures.append(f"the repository's own table: {errors}")
rows = table.table_rows(doc)
if len(rows) < 10 or len(libs) < 10:
    failures.append(f"found only {len(rows)} rows and {len(libs)} libraries")

# Each row removed in turn.
row_lines = [line for line in doc.splitlines() if re.match(r"^\| `isoz", line)]
for line in row_lines:
    target = re.match(r"^\| `([^`]+)`", line).group(1)
    expect(f"row {target} removed", table.check(repo, layers, doc.replace(line + "\n", ""), libs), target)

# A library CMake builds that the table does not know.
more = copy.deepcopy(libs)
more["isoz_new"] = {"dir": "src/isoz/new", "interface": False, "sources": ["a.cpp"], "links": {"isoz_core"},
                    "computed_links": False}
expect("library added", table.check(repo, layers, doc, more), "isoz_new")

# A layer of check_layers.py that no row holds.
expect("layer added", table.check(repo, layers + ["newlayer"], doc, libs), "newlayer")

# A folder dropped from a row: its sources are outside the row, and its layer in no row.
core_row = next(line for line in row_lines if line.startswith("| `isoz_core`"))
folders = re.search(r"\{([^}]*)\}", core_row).group(1).split(",")
fewer = core_row.replace("{" + ",".join(folders) + "}", "{" + ",".join(folders[:-1]) + "}")
expect("folder dropped", table.check(repo, layers, doc.replace(core_row, fewer), libs), folders[-1])

# A dependency dropped from a row.
for line in row_lines:
    cells = line.split("|")
    named = re.findall(r"`(isoz_[a-z_]+)`", cells[3])
    if named and not libs[cells[1].strip().split("`")[1]]["computed_links"]:
        cells[3] = cells[3].replace(f"`{named[0]}`", "")
        target = cells[1].strip().split("`")[1]
        expect(f"dependency {named[0]} of {target} dropped",
               table.check(repo, layers, doc.replace(line, "|".join(cells)), libs), target)

for f in failures:
    print(f"check_module_table_test: FAIL {f}")
print(f"check_module_table_test: {len(row_lines)} rows, {len(libs)} libraries, {len(failures)} failure(s)")
sys.exit(1 if failures else 0)
