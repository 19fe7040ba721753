#!/bin/bash
# Every paper campaign's nominal simulation (the paper's figure settings) stays below its
# theorem envelope B_i(t) at every step after D_M and ends inside the ultimate bound Omega_i.
# (The envelope check is also exit status: esv simulate returns 1 above the envelope.)
set -euo pipefail
esv="$1"; root="$2"
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
for f in "$root"/campaigns/paper/*.toml; do
  name=$(basename "$f" .toml)
  set +e
  "$esv" simulate "$f" --out "$out/$name" --stride 100000 > "$out/$name.log" 2> "$out/$name.err"
  rc=$?
  set -e
  if [ "$rc" -eq 2 ] && grep -q 'no epsilon to simulate at' "$out/$name.err"; then
    echo "skip $name (no guarantee, no epsilon)"; continue
  fi
  [ "$rc" -eq 0 ] || { echo "FAIL: $name (exit $rc)"; cat "$out/$name.log" "$out/$name.err"; exit 1; }
  /usr/bin/python3 - "$out/$name.log" "$name" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"envelope: max .* = ([0-9.]+) ", text)
assert m, (sys.argv[2], "no envelope line", text)
assert float(m.group(1)) < 1.0, (sys.argv[2], m.group(1))
finals = re.findall(r"final \|vartheta_err\| = ([0-9.e+-]+), ultimate bound Omega = ([0-9.e+-]+)", text)
assert finals, (sys.argv[2], "no final line")
for final, omega in finals:
    assert float(final) < float(omega), (sys.argv[2], final, omega)
PY
done
echo ok
