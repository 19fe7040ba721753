#!/usr/bin/env bash
# A fuzzing pass (scripts/fuzz_cli.py): 150 hostile inputs from seed 1, mutated command lines of
# every command and mutated copies of every file esv reads back; none may end in exit 3, a signal,
# a hang over 30 s or a non-zero exit with more than one line on stderr.
set -euo pipefail
esv="$1"; root="$2"
/usr/bin/python3 "$root/scripts/fuzz_cli.py" "$esv" --root "$root" --count 150 --seed 1 --jobs 2 \
  --timeout 30
