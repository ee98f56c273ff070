#!/usr/bin/env python3
"""Fails when docs/ARCHITECTURE.md's "Libraries" table and CMake disagree.

The table (target | folder | depends on | job) is the map a newcomer reads
first, so it is checked against what CMake builds:

- every add_library target in src/**/CMakeLists.txt has a row, and every row
  names such a target (aliases such as isoz::decoder ride on their target);
- a row's folder is `(interface)` for an INTERFACE library, else one or more
  folders (`src/isoz/core/{util,entropy}` lists two) at or below the folder of
  the CMakeLists.txt that defines it, holding every source file it compiles;
- the library folders of the table are those of the include-layer table
  (.ci/check_layers.py's LAYERS), each in one row;
- the isoz_* libraries a row depends on reach, through the links CMake
  declares, exactly the isoz_* libraries the target reaches (the table may
  name a few and leave the rest to what those link). A target whose links
  CMake computes (a variable in target_link_libraries) is not checked.

check_layers.py runs this too (ctest isoz_check_layers, .ci/run).

Usage: .ci/check_module_table.py [REPO]   (exit 1 on a mismatch)
"""
import os
import re
import sys

TABLE_HEADING = "## Libraries"
KEYWORDS = {"STATIC", "SHARED", "MODULE", "OBJECT", "INTERFACE", "EXCLUDE_FROM_ALL", "PUBLIC", "PRIVATE", "GLOBAL"}


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


def cmake_calls(text, command):
    """Argument lists of every call of `command` (comments removed)."""
    text = re.sub(r"#[^\n]*", "", text)
    return [m.group(1).split() for m in re.finditer(r"\b" + command + r"\s*\(([^)]*)\)", text, re.IGNORECASE)]


def cmake_libraries(repo):
    """{target: {"dir", "interface", "sources", "links", "computed_links"}} of src/**/CMakeLists.txt."""
    libs, link_calls, source_calls = {}, [], []
    for folder, _, files in os.walk(os.path.join(repo, "src")):
        if "CMakeLists.txt" not in files:
            continue
        rel_dir = os.path.relpath(folder, repo).replace(os.sep, "/")
        text = read(os.path.join(folder, "CMakeLists.txt"))
        for args in cmake_calls(text, "add_library"):
            if len(args) < 1 or "ALIAS" in args or "IMPORTED" in args:
                continue
            libs[args[0]] = {
                "dir": rel_dir,
                "interface": "INTERFACE" in args[1:2],
                "sources": [a for a in args[1:] if a not in KEYWORDS],
                "links": set(),
                "computed_links": False,
            }
        link_calls += cmake_calls(text, "target_link_libraries")
        source_calls += [(rel_dir, args) for args in cmake_calls(text, "target_sources")]
    for args in link_calls:
        if args and args[0] in libs:
            libs[args[0]]["links"] |= {a for a in args[1:] if a.startswith("isoz_")}
            libs[args[0]]["computed_links"] |= any("${" in a for a in args[1:])
    for _, args in source_calls:
        if args and args[0] in libs:
            libs[args[0]]["sources"] += [a for a in args[1:] if a not in KEYWORDS]
    return libs


def table_rows(doc_text):
    """[(line number, target, [folders] or None for (interface), {isoz_* deps})] of the Libraries table."""
    lines = doc_text.splitlines()
    try:
        start = lines.index(TABLE_HEADING)
    except ValueError:
        return None
    rows, in_table = [], False
    for number, line in enumerate(lines[start + 1:], start + 2):
        if line.startswith("## "):
            break
        if not line.startswith("|"):
            if in_table:
                break
            continue
        in_table = True
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 4 or cells[0] == "target" or set(cells[0]) <= set("-: "):
            continue
        names = re.findall(r"`([^`]+)`", cells[0])
        target = names[0] if names else cells[0]
        folder_cell = cells[1]
        if folder_cell.startswith("(interface)"):
            folders = None
        else:
            folders = []
            for path in re.findall(r"`([^`]+)`", folder_cell):
                m = re.match(r"^(.*)\{([^}]*)\}(.*)$", path)
                parts = [m.group(1) + p.strip() + m.group(3) for p in m.group(2).split(",")] if m else [path]
                folders += [p.rstrip("/") for p in parts]
        deps = set(re.findall(r"`(isoz_[A-Za-z0-9_]+)`", cells[2]))
        rows.append((number, target, folders, deps))
    return rows


def reach(names, libs):
    """The isoz_* libraries reachable from `names` through CMake's declared links (names included)."""
    seen, todo = set(), list(names)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo += sorted(libs.get(name, {}).get("links", ()))
    return seen


def check(repo, layer_folders, doc_text=None, libs=None):
    """Error messages (empty when the table and CMake agree). layer_folders: the layers of src/isoz."""
    doc = "docs/ARCHITECTURE.md"
    if doc_text is None:
        doc_text = read(os.path.join(repo, doc))
    if libs is None:
        libs = cmake_libraries(repo)
    rows = table_rows(doc_text)
    if rows is None:
        return [f"{doc} has no '{TABLE_HEADING}' section"]
    errors = []
    row_of = {}
    for number, target, folders, deps in rows:
        where = f"{doc}:{number}"
        if target in row_of:
            errors.append(f"{where}: `{target}` has two rows")
            continue
        row_of[target] = (number, folders, deps)
        lib = libs.get(target)
        if lib is None:
            errors.append(f"{where}: `{target}` is not an add_library target of src/**/CMakeLists.txt")
            continue
        if lib["interface"] != (folders is None):
            want = "(interface)" if lib["interface"] else f"its folders (at or below {lib['dir']})"
            errors.append(f"{where}: `{target}`'s folder should be {want}")
        elif folders is not None:
            for f in folders:
                if not os.path.isdir(os.path.join(repo, f)):
                    errors.append(f"{where}: `{target}`'s folder {f} does not exist")
                elif not (f == lib["dir"] or f.startswith(lib["dir"] + "/")):
                    errors.append(f"{where}: `{target}`'s folder {f} is not at or below {lib['dir']}, where it is defined")
            for source in lib["sources"]:
                if "${" in source or "$<" in source:
                    continue
                path = os.path.normpath(os.path.join(lib["dir"], source)).replace(os.sep, "/")
                if os.path.dirname(path) not in folders:
                    errors.append(
                        f"{where}: `{target}` compiles {path}, outside the folders its row lists ({', '.join(folders)})")
        if not lib["computed_links"]:
            unknown = sorted(d for d in deps if d not in libs)
            if unknown:
                errors.append(f"{where}: `{target}` depends on {', '.join(unknown)}, which CMake does not define")
            table_reach, cmake_reach = reach(deps, libs) - {target}, reach(lib["links"], libs) - {target}
            if table_reach != cmake_reach:
                missing = ", ".join(sorted(cmake_reach - table_reach)) or "-"
                extra = ", ".join(sorted(table_reach - cmake_reach)) or "-"
                errors.append(f"{where}: `{target}`'s 'depends on' reaches other isoz libraries than its "
                              f"target_link_libraries (linked, not reached from the row: {missing}; "
                              f"reached from the row, not linked: {extra})")
    for target in sorted(set(libs) - set(row_of)):
        errors.append(f"{doc}: the '{TABLE_HEADING}' table has no row for `{target}` ({libs[target]['dir']}/CMakeLists.txt)")
    # The table's folders are the include-layer table's folders, each in one row.
    owner = {}
    for target, (number, folders, _) in row_of.items():
        for f in folders or []:
            layer = f[len("src/isoz/"):] if f.startswith("src/isoz/") else f
            if layer in owner:
                errors.append(f"{doc}:{number}: folder {f} is in two rows (`{owner[layer]}`, `{target}`)")
            owner[layer] = target
    for layer in sorted(set(layer_folders) - set(owner)):
        errors.append(f"{doc}: the layer src/isoz/{layer} (.ci/check_layers.py) is in no row of the '{TABLE_HEADING}' table")
    for layer in sorted(set(owner) - set(layer_folders)):
        errors.append(f"{doc}: folder src/isoz/{layer} (row `{owner[layer]}`) is not a layer of .ci/check_layers.py")
    return errors


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import check_layers
    errors = check(repo, check_layers.SRC_LAYERS)
    for e in errors:
        print(f"check_module_table: error: {e}")
    print(f"check_module_table: {len(errors)} mismatch(es) between docs/ARCHITECTURE.md's table and CMake")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
