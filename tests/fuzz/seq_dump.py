#!/usr/bin/env python3
"""What each frame of an .isozs sequence holds, to check that a fuzz_sequence
seed takes the coding it is made for (tests/fuzz/make_corpus.sh).

    tests/fuzz/seq_dump.py FILE...

FILE: an .isozs file, or a fuzz_sequence seed (its first byte, the target's
mode, is skipped). Per frame: its kind, bytes, motion bytes (block motion and
smooth field), the stream's format minor, octree depth L and brick level B,
the contexts byte and what its bits and the features field say (docs/FORMAT.md,
"Header" and "Sequences"), and the chunks (type and payload bytes). Reads
only the framing and headers; decodes nothing.
"""
import sys

CONTEXT_BITS = {7: "inter", 6: "geometry-reference", 5: "reference-tangents", 4: "tangent-flags",
                3: "refined-references", 2: "smooth-field", 1: "features-field"}
FIRST_MINOR = {2: 2, 3: 3, 1: 4}  # bits that are part of the scheme below this minor


def varint(b, i):
    v = shift = 0
    while True:
        c = b[i]
        i += 1
        v |= (c & 0x7F) << shift
        shift += 7
        if not c & 0x80:
            return v, i


def stream(b):
    if b[:4] != b"ISOZ":
        return "not an isoz stream"
    minor = b[5]
    length, payload = varint(b, 6)
    p = payload
    levels, brick = b[p], b[p + 1]
    p += 2
    for _ in range(3):
        _, p = varint(b, p)
    contexts = b[p]
    p += 1
    features = 0
    if minor >= 4 and contexts & 2:
        features, p = varint(b, p)
    p += 1 + 8 + 1  # inside, iso, root signs
    kind = b[p]
    p += 1 + {0: 0, 1: 48, 2: 96}[kind]
    name, p = varint(b, p)
    p += name + 1  # source
    count, p = varint(b, p)
    bits = [n for k, n in sorted(CONTEXT_BITS.items(), reverse=True)
            if contexts & (1 << k) and minor >= FIRST_MINOR.get(k, 0)]
    if features:
        bits.append(f"features=0x{features:x}" + (" (clamped tangents)" if features & 1 else ""))
    chunks, j = [], payload + length + 4
    for _ in range(count):
        if j >= len(b):
            chunks.append("(cut)")
            break
        t = chr(b[j])
        n, j = varint(b, j + 1)
        j += 4 + n
        chunks.append(f"{t}{n}")
    return f"3.{minor} L={levels} B={brick} contexts=0x{contexts:02x} [{', '.join(bits)}] chunks {' '.join(chunks)}"


def sequence(b):
    if b[:4] != b"ISZS":
        print("  not an isoz sequence")
        return
    frames, i = varint(b, 6)
    interval, i = varint(b, i)
    i += 4
    print(f"  {frames} frames, key interval {interval}, {len(b)} B")
    for f in range(frames):
        if i >= len(b):
            print(f"  frame {f}: missing (cut)")
            return
        kind = b[i]
        motion = 0
        if kind == 1:
            motion, i = varint(b, i + 1)
        else:
            i += 1
        n, i = varint(b, i)
        i += 4
        m = b[i:i + motion]
        s = b[i + motion:i + motion + n]
        i += motion + n
        what = stream(s) if len(s) >= 8 else "(cut)"
        moved = ""
        if motion:
            moved = f", motion {motion} B"
            if "smooth-field" in what:
                field, k = varint(m, 0)
                moved += f" (blocks {motion - k - field} B, field {field} B)"
        cut = f" of {n}, cut" if len(s) < n else ""
        print(f"  frame {f}: {'key' if kind == 0 else 'inter'}, {len(s)} B{cut}{moved}: {what}")


for path in sys.argv[1:]:
    data = open(path, "rb").read()
    print(path)
    sequence(data if data[:4] == b"ISZS" else data[1:])
