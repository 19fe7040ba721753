#!/usr/bin/env bash
# esv bounds --json on every paper campaign: valid JSON with the fields later issues read.
set -euo pipefail
esv="$1"; root="$2"
out=$("$esv" bounds --json --trace "$root"/campaigns/paper/*.toml)
echo "$out" | /usr/bin/python3 -c '
import json, sys
rows = json.load(sys.stdin)
assert len(rows) == 14, len(rows)
for r in rows:
    for k in ("theorem", "epsilon_star", "feasible", "delta", "refined_B", "refined_B_theta", "trace", "file"):
        assert k in r, (r.get("file"), k)
    if r["feasible"]:
        assert r["refined_B"] and len(r["refined_B"]) == r["n"], r["file"]
        assert all(b > 0 for b in r["refined_B"]), r["file"]
        assert r["epsilon"] <= r["epsilon_star"], r["file"]
    else:
        assert r["refined_B"] is None and r["reason"].startswith("no guarantee"), r["file"]
ex32 = [r for r in rows if r["file"].endswith("ex3_2_theorem1.toml")][0]
assert abs(ex32["epsilon_star"] - 0.31524908) < 1e-7, ex32["epsilon_star"]
'
# the table form runs too, and --variant/--epsilon are honoured
"$esv" bounds "$root"/campaigns/paper/ex3_2_theorem1.toml --variant proof --epsilon 0.125 --trace | grep -q "round"
echo ok
