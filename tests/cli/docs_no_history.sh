#!/usr/bin/env bash
# The tracked files describe the code as it is: no development log. Fails, listing file:line, on
# any of: "issue <digit>", "session <digit>", "tried and dropped" (all case-insensitive) and
# "../shared" (a path outside the repository). Wording such as "MPI session" has no digit after it
# and passes. This script itself is left out (it names the patterns).
set -uo pipefail
root="$2"
cd "$root" || { echo "FAIL: cannot cd to $root"; exit 1; }
self="tests/cli/docs_no_history.sh"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files)
else
  # Not a git checkout (an unpacked archive): every file outside build folders.
  mapfile -t files < <(find . -type f -not -path './.git/*' -not -path './build/*' | sed 's|^\./||')
fi
hits=$(for f in "${files[@]}"; do
  [ "$f" = "$self" ] || [ ! -f "$f" ] || printf '%s\0' "$f"
done | xargs -0 -r grep -HnIiE 'issue [0-9]|session [0-9]|tried and dropped|\.\./shared' --)
if [ -n "$hits" ]; then
  echo "FAIL: development history or paths outside the repository in tracked files:"
  echo "$hits"
  exit 1
fi
echo "ok: ${#files[@]} tracked files, no history wording"
