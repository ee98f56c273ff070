#!/usr/bin/env python3
"""Fails when a source file includes a header of a layer it may not see.

Each folder of src/ (and apps/, python/) is one library; LAYERS says which
others each may include. The public headers at src/isoz/*.h belong to the
layer that implements them (PUBLIC_HEADERS). The decoder that travels
(src/isoz/core), the decoder-only program (apps/isoz_decode) and the
WebAssembly decoder (web/src) must also include no third-party library at all,
directly or through the project headers they include.

KNOWN_DEBT lists the includes that break the layering (none today): each is
allowed, printed, and meant to go. A new break fails, and so does a listed
one that no longer occurs.

It also runs .ci/check_module_table.py: docs/ARCHITECTURE.md's "Libraries"
table must name every library CMake builds, with the folders of LAYERS.

Usage: .ci/check_layers.py [REPO]   (exit 1 on a violation)
"""
import os
import re
import sys

# Layer of every public header at src/isoz/ (what implements it).
PUBLIC_HEADERS = {
    "codec.h": "core/codec",
    "decoder.h": "core/mesh",
    "sequence.h": "core/sequence",
    "version.h": "core/format",
    "stream_decoder.h": "progressive",
    "input.h": "input",
    "encode.h": "input",
    "topology.h": "openmesh",
    "mesh_io.h": "openmesh",
    "distance.h": "metrics",
}

CORE = [
    "core/util", "core/entropy", "core/format", "core/octree", "core/reference", "core/codec", "core/mesh", "core/sequence"
]

# Which layers each layer may include (besides itself).
LAYERS = {
    "core/util": [],
    "core/entropy": ["core/util"],
    "core/format": ["core/util", "core/octree"],  # the header records the octree's Domain (octree/domain.h)
    "core/octree": ["core/util"],
    # What an inter frame is coded against (the previous frame's signs, motion, vertices).
    "core/reference": ["core/util", "core/entropy", "core/format", "core/octree"],
    "core/codec": ["core/util", "core/entropy", "core/format", "core/octree", "core/reference"],
    "core/mesh": ["core/util", "core/entropy", "core/format", "core/octree", "core/reference", "core/codec"],
    "core/sequence": ["core/util", "core/entropy", "core/format", "core/octree", "core/reference", "core/codec",
                      "core/mesh"],
    "progressive": CORE,
    "render": ["core/util", "core/mesh"],
    "openmesh": ["core/util", "core/mesh"],
    "metrics": ["core/util", "core/mesh"],
    "input": CORE + ["openmesh"],
    "levelset": CORE,  # decoded surfaces as OpenVDB level sets (decode -o x.vdb)
    # info's rate table and JSON fields; core/sequence: the frame records of `info --headers`
    "report": ["core/util", "core/format", "core/octree", "core/codec", "core/sequence"],
}
SRC_LAYERS = sorted(LAYERS)
LAYERS["apps/isoz"] = SRC_LAYERS  # the command line may include every library
LAYERS["python"] = SRC_LAYERS
# The decoder-only build's program and the WebAssembly decoder: isoz::decoder
# only, and for isoz_decode the field list of `info --json`
# (report/stream_fields.h, standard C++: the transitive check below holds it to that).
LAYERS["apps/isoz_decode"] = CORE + ["progressive", "report"]
LAYERS["web"] = CORE + ["progressive"]

# Breaks of the layering that exist today: (from layer, included file).
KNOWN_DEBT = set()

THIRD_PARTY = re.compile(r"#\s*include\s*<(openvdb|nanovdb|tbb|OpenMesh|boost|embree3|pybind11|CLI|nlohmann|zlib\.h)")
INCLUDE = re.compile(r'#\s*include\s*"([^"]+)"')


def layer_of_path(rel):
    """Layer of a file given as a path relative to the repository."""
    if rel.startswith("src/isoz/"):
        inner = rel[len("src/isoz/"):]
        if "/" not in inner:
            return PUBLIC_HEADERS.get(inner, "?public:" + inner)
        parts = inner.split("/")
        return "/".join(parts[:2]) if parts[0] == "core" else parts[0]
    if rel.startswith("apps/"):
        return "/".join(rel.split("/")[:2])
    if rel.startswith("python/"):
        return "python"
    if rel.startswith("web/src/"):
        return "web"
    return None


def layer_of_include(inc, including_dir, repo, sources):
    if inc.startswith("isoz/"):
        return layer_of_path("src/" + inc)
    if inc.startswith("apps/"):
        return layer_of_path(inc)
    if os.path.exists(os.path.join(including_dir, inc)):
        rel = os.path.relpath(os.path.join(including_dir, inc), repo).replace(os.sep, "/")
        return layer_of_path(rel)
    # Found through an include path: the project file of that name, if any.
    matches = [s for s in sources if s == inc or s.endswith("/" + inc)]
    return layer_of_path(matches[0]) if len(matches) == 1 else None


def resolve(inc, including_dir, repo, sources):
    """The project file (relative path) that an include names, if any."""
    for rel in (("src/" + inc) if inc.startswith("isoz/") else None, inc if inc.startswith("apps/") else None):
        if rel and os.path.exists(os.path.join(repo, rel)):
            return rel
    local = os.path.join(including_dir, inc)
    if os.path.exists(local):
        return os.path.relpath(local, repo).replace(os.sep, "/")
    matches = [s for s in sources if s == inc or s.endswith("/" + inc)]
    return matches[0] if len(matches) == 1 else None


def third_party_via(rel, repo, sources, memo, depth=0):
    """The project headers through which `rel` reaches a third-party header
    (ending with that header's name), or None."""
    if rel in memo:
        return memo[rel]
    memo[rel] = None  # cycles: none found along this path
    text = open(os.path.join(repo, rel), encoding="utf-8", errors="replace").read()
    found = None
    if depth > 0:
        m = THIRD_PARTY.search(text)
        if m:
            found = [rel, "<" + m.group(1) + ">"]
    if found is None:
        for m in INCLUDE.finditer(text):
            target = resolve(m.group(1), os.path.dirname(os.path.join(repo, rel)), repo, sources)
            if target and target != rel:
                via = third_party_via(target, repo, sources, memo, depth + 1)
                if via:
                    found = ([rel] if depth > 0 else []) + via
                    break
    memo[rel] = found
    return found


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    errors, debt = [], []
    sources = []
    for top in ("src", "apps", "python", "web/src"):
        for folder, _, files in os.walk(os.path.join(repo, top)):
            sources += [os.path.relpath(os.path.join(folder, f), repo).replace(os.sep, "/") for f in files]
    seen_debt = set()
    for top in ("src", "apps", "python", "web/src"):
        for folder, _, files in os.walk(os.path.join(repo, top)):
            for name in sorted(files):
                if not name.endswith((".h", ".hpp", ".cpp", ".cc")):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, repo).replace(os.sep, "/")
                layer = layer_of_path(rel)
                if layer is None:
                    continue
                if layer not in LAYERS:
                    errors.append(f"{rel}: layer '{layer}' is not in .ci/check_layers.py's table")
                    continue
                allowed = LAYERS[layer]
                text = open(path, encoding="utf-8", errors="replace").read()
                if layer.startswith("core/") or layer in ("apps/isoz_decode", "web"):
                    for m in THIRD_PARTY.finditer(text):
                        errors.append(f"{rel}: the decoding core includes a third-party header <{m.group(1)}...>")
                    if layer in ("apps/isoz_decode", "web"):
                        via = third_party_via(rel, repo, sources, {})
                        if via:
                            errors.append(f"{rel}: includes a third-party header through {' -> '.join(via)}")
                for m in INCLUDE.finditer(text):
                    inc = m.group(1)
                    target = layer_of_include(inc, folder, repo, sources)
                    if target is None or target == layer:
                        continue
                    if target not in LAYERS:
                        errors.append(f"{rel}: includes {inc} of unknown layer '{target}'")
                    elif target not in allowed:
                        key = (layer, inc if inc.startswith(("isoz/", "apps/")) else target + "/" + inc)
                        if key in KNOWN_DEBT:
                            debt.append(f"{rel}: {inc}")
                            seen_debt.add(key)
                        else:
                            errors.append(f"{rel}: layer {layer} may not include {inc} (layer {target})")
    for layer, inc in sorted(KNOWN_DEBT - seen_debt):
        errors.append(f"KNOWN_DEBT lists {layer} -> {inc}, which no longer occurs: remove it from the table")
    # The module table of docs/ARCHITECTURE.md against CMake and the folders of LAYERS.
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import check_module_table
    errors += check_module_table.check(repo, SRC_LAYERS)
    for d in debt:
        print(f"check_layers: known debt: {d}")
    for e in errors:
        print(f"check_layers: error: {e}")
    print(f"check_layers: {len(errors)} violation(s), {len(debt)} include(s) of known debt")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
