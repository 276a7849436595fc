#!/usr/bin/env python3
# scripts/long_functions.py — lists functions longer than N lines (default 80) in the project's C and
# C++ sources, longest first: "<lines> <file>:<line> <signature>". A brace counter over lines whose
# function header ends in '{' at column 0 (the project's style): a quick survey, not a parser.
#   scripts/long_functions.py [N]
import glob, os, re, sys

limit = int(sys.argv[1]) if len(sys.argv) > 1 else 80
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
header = re.compile(r'^(?!namespace|struct|class|enum|union|extern)[A-Za-z].*\)\s*(const)?\s*(override)?\s*\{\s*$')
found = []
for ext in ('cpp', 'h', 'c', 'inc'):
    for path in glob.glob(os.path.join(root, '**', '*.' + ext), recursive=True):
        rel = os.path.relpath(path, root)
        if re.match(r'^build($|[-.])', rel.split(os.sep)[0]):  # build trees, not build_tools/
            continue
        lines = open(path, errors='replace').read().split('\n')
        i = 0
        while i < len(lines):
            if not header.match(lines[i]):
                i += 1
                continue
            depth, j = 0, i
            while j < len(lines):
                depth += lines[j].count('{') - lines[j].count('}')
                if depth <= 0:
                    break
                j += 1
            if j - i + 1 > limit:
                found.append((j - i + 1, rel, i + 1, lines[i].strip()[:100]))
            i = j + 1
for n, rel, line, sig in sorted(found, reverse=True):
    print(f"{n:4d} {rel}:{line} {sig}")
