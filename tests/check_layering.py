#!/usr/bin/env python3
"""The layering test: every #include "folder/..." of the project points down.

Each folder may include only itself and the folders listed for it below (its
dependencies, as docs/ARCHITECTURE.md draws them). A file that includes a
library above its own, or a sibling it may not use (sim2d <-> calib), fails
the test with one line naming the file, the line and the rule it breaks.

Usage:
  check_layering.py ROOT                       check the tree
  check_layering.py ROOT --seed FILE:HEADER    the same, as if FILE also included HEADER
                                               (proves the check fails on a bad include)
Exit status 0 when every include is allowed, 1 otherwise.
"""
import os
import re
import sys

# Folder -> what it may include besides itself. The longest matching prefix wins.
ALLOWED = {
    "projection/core": [],
    "projection": ["projection/core"],
    "calib": ["projection", "projection/core"],
    "optimise": ["calib", "projection", "projection/core"],
    "sim2d": ["projection/core"],
    "testdata": ["calib", "projection", "projection/core"],
    "apps/render": ["calib", "sim2d", "projection", "projection/core"],
    "apps/drive": ["apps/render", "optimise", "calib", "sim2d", "projection", "projection/core"],
    "apps/dome": ["apps/drive", "apps/render", "optimise", "calib", "sim2d", "testdata", "projection",
                  "projection/core"],
    "tests": None,  # anything
}
SOURCE_DIRS = ["projection", "calib", "optimise", "sim2d", "testdata", "apps", "tests"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(path):
    """The ALLOWED key that owns a project path (longest prefix), or None."""
    best = None
    for key in ALLOWED:
        if path == key or path.startswith(key + "/"):
            if best is None or len(key) > len(best):
                best = key
    return best


def check_include(src, line_no, header, problems):
    src_folder = folder_of(src)
    if src_folder is None or ALLOWED[src_folder] is None:
        return
    target = folder_of(header)
    if target is None:  # a generated header, a system header in quotes
        return
    if target == src_folder or target in ALLOWED[src_folder]:
        return
    allowed = ", ".join([src_folder] + ALLOWED[src_folder])
    problems.append('%s:%d: includes "%s" (%s), but %s may include only %s' %
                    (src, line_no, header, target, src_folder, allowed))


def main():
    args = sys.argv[1:]
    if not args or len(args) not in (1, 3) or (len(args) == 3 and args[1] != "--seed"):
        sys.exit(__doc__)
    root = args[0]
    seeds = {}
    if len(args) == 3:
        file, header = args[2].split(":", 1)
        seeds[file] = header
    problems = []
    checked = 0
    for top in SOURCE_DIRS:
        for d, _, names in os.walk(os.path.join(root, top)):
            for name in sorted(names):
                if not name.endswith((".h", ".cpp")):
                    continue
                path = os.path.relpath(os.path.join(d, name), root).replace(os.sep, "/")
                checked += 1
                with open(os.path.join(d, name), encoding="utf-8") as f:
                    lines = f.read().splitlines()
                for i, line in enumerate(lines, 1):
                    m = INCLUDE.match(line)
                    if m:
                        check_include(path, i, m.group(1), problems)
                if path in seeds:
                    check_include(path, len(lines) + 1, seeds.pop(path), problems)
    for file in seeds:
        problems.append("%s: no such source file to seed" % file)
    for p in problems:
        print(p)
    print("layering: %d files checked, %d bad includes" % (checked, len(problems)))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
