#!/usr/bin/env python3
"""Fails when ctest does not run a Catch test case as itself.

catch_discover_tests (tests/CMakeLists.txt) makes one ctest test per Catch
test case and passes its name back to the program as a test spec. A name
that CMake or Catch's spec parser reads as syntax is cut or changed: a ';'
splits it into several ctest tests that match nothing (and, without
--warn NoTests, pass after running nothing); '[' starts a tag, '\\' escapes,
'"' quotes, a leading '~' negates, a '*' at either end is a wildcard, and
spaces at either end are dropped. So, for every Catch program of the build:

- every test case name is free of those characters (',' is fine: the
  discovery escapes it);
- the test specs ctest passes are exactly the program's test case names,
  each once.

.ci/run runs it after the build, before the test suite; one listing per
program (about 1 s of CPU for the 21 programs).

Usage: .ci/check_ctest_names.py [BUILD_DIR]   (default: build; exit 1 on a mismatch)
"""
import collections
import json
import subprocess
import sys

UNSAFE = (";", "[", "]", "\\", '"')


def catch_program(exe):
    try:
        out = subprocess.run([exe, "--libidentify"], capture_output=True, text=True, timeout=60).stdout
    except OSError:
        return False
    return "framework:" in out and "Catch" in out


def problems_of_name(name):
    found = [f"'{c}'" for c in UNSAFE if c in name]
    if name != name.strip():
        found.append("spaces at an end")
    if name.startswith("~"):
        found.append("a leading '~'")
    if name.startswith("*") or name.endswith("*"):
        found.append("a '*' at an end")
    return found


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    shown = subprocess.run(["ctest", "--test-dir", build, "--show-only=json-v1"], capture_output=True, text=True,
                           check=True).stdout
    specs = collections.defaultdict(list)  # program -> the spec of each of its ctest tests
    for test in json.loads(shown)["tests"]:
        command = test.get("command") or []
        if "_NOT_BUILT" in test["name"]:
            print(f"check_ctest_names: {test['name']}: its program is not built", file=sys.stderr)
            return 1
        if command:
            specs[command[0]].append((test["name"], command[1] if len(command) > 1 else ""))
    errors, programs, cases = [], 0, 0
    for exe, tests in sorted(specs.items()):
        if not catch_program(exe):
            continue
        programs += 1
        # (Catch 2 exits with the number of test cases listed.)
        listed = subprocess.run([exe, "--list-test-names-only"], capture_output=True, text=True)
        names = [n for n in listed.stdout.splitlines() if n.strip()]
        cases += len(names)
        program = exe.rsplit("/", 1)[-1]
        for name in names:
            bad = problems_of_name(name)
            if bad:
                errors.append(f"{program}: test case {name!r} has {', '.join(bad)}: rename it")
        # The discovery escapes ',' as '\,'; Catch reads it back as ','.
        passed = collections.Counter(spec.replace("\\,", ",") for _, spec in tests)
        for name in names:
            if passed[name] != 1:
                errors.append(f"{program}: test case {name!r} is run by {passed[name]} ctest tests as itself")
        for ctest_name, spec in tests:
            if spec.replace("\\,", ",") not in names:
                errors.append(f"{program}: ctest test {ctest_name!r} passes {spec!r}, no test case's name")
    for e in errors:
        print("check_ctest_names: " + e, file=sys.stderr)
    if programs == 0:
        print(f"check_ctest_names: no Catch program among the ctest tests of {build}", file=sys.stderr)
        return 1
    if not errors:
        print(f"check_ctest_names: {cases} test cases of {programs} Catch programs, each one ctest test")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
