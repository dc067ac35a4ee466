#!/usr/bin/env bash
# Run a command with an X server of its own (VTK and ParaView render only through X here):
#
#   run_with_xvfb.sh COMMAND [ARGS...]
#
# Xvfb chooses a free display itself and reports it (-displayfd), so any number of these can
# run at once, beside other jobs' X servers. (`xvfb-run -a` picks the first display number
# without a lock file and then starts the server: two runs at once can pick the same number,
# and the loser's clients abort with "bad X server connection".) -noreset: by default Xvfb
# resets when its last client leaves and refuses clients that connect meanwhile, which a test
# starting one process after another meets. A 24-bit screen: Xvfb's default is 8 bits. The
# command's exit status is this script's; the server is stopped on exit, also when a timeout
# or ^C ends the command.
# Without Xvfb: a message and exit status 77, which ctest counts as skipped (SKIP_RETURN_CODE).
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 COMMAND [ARGS...]" >&2
  exit 2
fi
if ! command -v Xvfb > /dev/null; then
  echo "Xvfb not found (apt-get install xvfb): skipping $1" >&2
  exit 77
fi
dir=$(mktemp -d)
xvfb_pid=
cleanup() {
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2> /dev/null && wait "$xvfb_pid" 2> /dev/null
  rm -rf "$dir"
}
trap cleanup EXIT
exec 3> "$dir/display"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset > "$dir/xvfb.log" 2>&1 &
xvfb_pid=$!
exec 3>&-
for _ in $(seq 1 100); do
  [ -s "$dir/display" ] && break
  kill -0 "$xvfb_pid" 2> /dev/null || break
  sleep 0.1
done
if [ ! -s "$dir/display" ]; then
  echo "Xvfb did not start: $(cat "$dir/xvfb.log")" >&2
  exit 1
fi
export DISPLAY=:$(head -n 1 "$dir/display")
unset XAUTHORITY
# The command in the background, so that a timeout's SIGTERM reaches it (a shell defers its
# traps while a foreground command runs) and the server is still stopped afterwards.
child=
forward() { [ -n "$child" ] && kill -TERM "$child" 2> /dev/null; }
trap forward TERM INT HUP
"$@" &
child=$!
rc=0
while :; do
  wait "$child" && rc=0 || rc=$?
  kill -0 "$child" 2> /dev/null || break # (still running: a signal interrupted the wait)
done
exit "$rc"
