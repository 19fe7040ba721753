#!/usr/bin/env bash
# The engine's folders form layers (docs/design.md, the line starting "Layers, lowest first:"):
# a file may include a header of its own folder or of a lower layer, never of its own layer's other
# folders or of a higher one, so no two folders include each other. Every engine folder must be
# in a layer. A planted include from a low layer to a high one must be caught (checked below).
set -euo pipefail
root="$2"
check() {  # check ENGINE_DIR: prints each offending include, exits 1 if any
  /usr/bin/python3 - "$root/docs/design.md" "$1" <<'PY'
import os, re, sys
doc, engine = sys.argv[1], sys.argv[2]
line = next((l for l in open(doc, encoding="utf-8") if l.startswith("Layers, lowest first:")), None)
if line is None:
    sys.exit(f"{doc}: no line 'Layers, lowest first: ...'")
layers = [[f.strip(" `.\n") for f in part.split(",")] for part in line.split(":", 1)[1].split("<")]
rank = {f: i for i, part in enumerate(layers) for f in part if f}
bad = []
for top, _, files in os.walk(engine):
    rel = os.path.relpath(top, engine)
    if rel == ".":
        continue
    folder = rel.split(os.sep)[0]
    if folder not in rank:
        bad.append(f"engine/{rel}: folder in no layer of {doc}")
        continue
    for name in files:
        if not name.endswith((".h", ".cpp", ".inc")):
            continue
        path = os.path.join(top, name)
        for n, text in enumerate(open(path, encoding="utf-8"), 1):
            m = re.match(r'\s*#\s*include\s+"([a-z_0-9]+)/', text)
            if not m or m.group(1) == folder:
                continue
            other = m.group(1)
            if other not in rank:
                continue  # a generated header (esv_version.h) or a library's
            if rank[other] >= rank[folder]:
                bad.append(f"engine/{rel}/{name}:{n}: {folder} (layer {rank[folder]}) includes "
                           f"{other}/ (layer {rank[other]})")
for b in bad:
    print(b)
sys.exit(1 if bad else 0)
PY
}
check "$root/engine"
# The check of the check: the same tree with core/ including map/ must fail.
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cp -r "$root/engine" "$tmp/engine"
echo '#include "map/map_grid.h"' >> "$tmp/engine/core/case.h"
if check "$tmp/engine" > "$tmp/out"; then echo "a planted core -> map include was not caught"; exit 1; fi
grep -q "engine/core/case.h:.*core (layer 0) includes map/" "$tmp/out" || { cat "$tmp/out"; exit 1; }
echo ok
