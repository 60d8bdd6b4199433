#!/usr/bin/env python3
"""Compares two `make demo` reports file by file, timings aside.

Usage: compare_reports.py BEFORE_DIR AFTER_DIR

Every file must exist in both. PNG and other binary files must be identical
byte for byte; CSV and JSON files (and the JSON blocks of README.md) must be
identical once values that measure time (keys or columns named *_s,
*_seconds, *_ms, fps, elapsed_*, realtime_factor, ratio_*) are set aside.
Reports must be written to the same path for the paths they print to match.
Exit status 0 when the reports agree, 1 otherwise, with one line per
difference on stdout.
"""
import json
import os
import re
import sys

TIMING = re.compile(r"(^|_)(s|seconds|ms|fps|elapsed|wall|realtime|ratio)($|_)|^fps$|ms_per_frame|per_frame")


def is_timing(key):
    return bool(TIMING.search(str(key)))


def scrub(value):
    if isinstance(value, dict):
        return {k: ("<time>" if is_timing(k) and isinstance(v, (int, float)) else scrub(v)) for k, v in value.items()}
    if isinstance(value, list):
        return [scrub(v) for v in value]
    return value


def scrub_csv(text):
    lines = text.splitlines()
    if not lines:
        return lines
    header = lines[0].split(",")
    timing = {i for i, h in enumerate(header) if is_timing(h)}
    out = [lines[0]]
    for line in lines[1:]:
        cells = line.split(",")
        out.append(",".join("<time>" if i in timing else c for i, c in enumerate(cells)))
    return out


def scrub_text(text):
    # README.md: the date line, and timing values inside embedded JSON or "key: value" lines.
    text = re.sub(r"Made by `make demo` on [^\n]*", "Made by `make demo` on <date>", text)
    return re.sub(r'"([A-Za-z_]+)": ?(-?[0-9.eE+-]+)',
                  lambda m: '"%s": <time>' % m.group(1) if is_timing(m.group(1)) else m.group(0), text)


def compare(a, b, rel):
    with open(a, "rb") as f:
        da = f.read()
    with open(b, "rb") as f:
        db = f.read()
    if da == db:
        return None
    ext = os.path.splitext(rel)[1]
    try:
        if ext == ".json":
            if scrub(json.loads(da)) == scrub(json.loads(db)):
                return None
        elif ext == ".csv":
            if scrub_csv(da.decode()) == scrub_csv(db.decode()):
                return None
        elif ext in (".md", ".txt"):
            if scrub_text(da.decode()) == scrub_text(db.decode()):
                return None
    except (ValueError, UnicodeDecodeError):
        pass
    return "differs: " + rel


def files(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            out.add(os.path.relpath(os.path.join(d, n), root))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = sys.argv[1:]
    fa, fb = files(before), files(after)
    problems = ["only before: " + f for f in sorted(fa - fb)] + ["only after: " + f for f in sorted(fb - fa)]
    same = 0
    for rel in sorted(fa & fb):
        p = compare(os.path.join(before, rel), os.path.join(after, rel), rel)
        if p:
            problems.append(p)
        else:
            same += 1
    kinds = {}
    for rel in fa & fb:
        kinds[os.path.splitext(rel)[1] or "(none)"] = kinds.get(os.path.splitext(rel)[1] or "(none)", 0) + 1
    for p in problems:
        print(p)
    print("%d of %d files agree (%s)" % (same, len(fa | fb), ", ".join("%d %s" % (n, k) for k, n in sorted(kinds.items()))))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
