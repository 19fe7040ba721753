# Sourced by the CLI tests that signal or kill a running esv: ESV_TEST_HOLD (engine/control/
# test_hold.h) stops the command at a fixed point, and await_hold waits for it to get there, so the
# signal lands in the state under test on a fast machine and a slow one alike.

# await_hold LOG [K]: waits until LOG holds K (default 1) hold announcements, and prints the pid
# named by the K-th. The limit (300 s) is for a machine that has stopped, not for a slow one: the
# held command waits for us whatever its speed.
await_hold() {
  local log="$1" k="${2:-1}" line=""
  for _ in $(seq 1 30000); do
    line=$(grep -a "^esv: test hold (pid " "$log" 2>/dev/null | sed -n "${k}p")
    [ -n "$line" ] && break
    sleep 0.01
  done
  [ -n "$line" ] || { echo "no test hold announced in $log within 300 s: $(tail -3 "$log")" >&2; return 1; }
  line=${line#esv: test hold (pid }
  echo "${line%%)*}"
}
