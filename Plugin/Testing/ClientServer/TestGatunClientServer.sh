#!/bin/bash
# Client/server test of the Gatun plugin: a pvserver (one process, or <ranks> under mpiexec)
# that loads the plugin at start-up, and a Python client (TestGatunClientServer.py) that
# connects, loads the plugin on both sides, opens a .gtn and renders it as Gatun Volume.
#
#   TestGatunClientServer.sh <pvbatch> <pvserver> <mpiexec or -> <GatunPlugin.so> <ranks> <scratch>
#                            [<pieces>]
#
# With <pieces> > 1 the file is a multi-piece .gtn: every rank reads and renders its share and
# ParaView composites the ranks' images; the images must match the one-process image of the
# same file. With <ranks> > 1 the same is also checked for pvbatch under mpiexec.
#
# Runs under an Xvfb of its own (the server renders, the client shows the image), started by
# Testing/Scripts/run_with_xvfb.sh: -displayfd picks a display number nobody uses (xvfb-run -a
# can pick one that another Xvfb on the machine already serves, and the MPI ranks then die with
# "bad X server connection"), and -noreset keeps it from resetting when one pvbatch ends and the
# next processes connect at once (with two ranks under load that failed 2 of 15 runs of the
# mpiexec pvbatch step in session 7, with -noreset 0 of 35). Needs PYTHONPATH with ParaView's
# Python modules. Every process has a timeout; the server and the Xvfb are killed on exit.
set -euo pipefail
if [ $# -ne 6 ] && [ $# -ne 7 ]; then
  echo "usage: $0 <pvbatch> <pvserver> <mpiexec or -> <GatunPlugin.so> <ranks> <scratch> [<pieces>]" >&2
  exit 2
fi
pvbatch=$1 pvserver=$2 mpiexec=$3 plugin=$4 ranks=$5 scratch=$6 pieces=${7:-1}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$scratch"

# One retry, only when an X client could not connect to our Xvfb ("bad X server connection"),
# should it still happen with -noreset: on a machine shared with other jobs their X servers
# could take over a display number (abstract X sockets are per network namespace, lock files
# per /tmp). Nothing else is retried.
# Each attempt runs under an Xvfb of its own, which every process of the test shares
# (Testing/Scripts/run_with_xvfb.sh: it picks a free display with -displayfd, unlike xvfb-run -a).
if [ -z "${GATUN_CS_ATTEMPT:-}" ]; then
  command -v Xvfb > /dev/null || { echo "FAIL: Xvfb not found (package xvfb)" >&2; exit 1; }
  for attempt in 1 2; do
    rc=0
    GATUN_CS_ATTEMPT=$attempt bash "$here/../../../Testing/Scripts/run_with_xvfb.sh" bash "$0" "$@" 2>&1 |
      tee "$scratch/attempt-$attempt.log" || rc=$?
    [ "$rc" -eq 0 ] && exit 0
    grep -q "bad X server connection" "$scratch"/*.log "$scratch/attempt-$attempt.log" 2> /dev/null || exit "$rc"
    echo "attempt $attempt: an X client could not connect to the test's Xvfb; trying again" >&2
    rm -f "$scratch"/*.log
  done
  exit 1
fi

gtn=$scratch/cs-sample.gtn log=$scratch/pvserver.log
rm -f "$log" "$scratch"/client-server-*.png
reference=$scratch/builtin-gatun.png reference_pt=$scratch/builtin-projected.png
server_pid=""
cleanup() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2> /dev/null; then
    kill -TERM -- "-$server_pid" 2> /dev/null || true
    sleep 1
    kill -KILL -- "-$server_pid" 2> /dev/null || true
  fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  [ -f "$log" ] && { echo "---- pvserver log ----" >&2; tail -n 30 "$log" >&2; }
  exit 1
}

# 0. The X server (run_with_xvfb.sh's, above).
echo "Xvfb on $DISPLAY"

# 1. The file and the built-in session's image of the scene.
timeout 240 "$pvbatch" "$here/../Python/gatun_sample.py" "$plugin" "$gtn" "$reference" "$reference_pt" \
  --pieces "$pieces" > "$scratch/pvbatch.log" 2>&1 ||
  { cat "$scratch/pvbatch.log" >&2; fail "pvbatch (built-in reference)"; }

# 1b. pvbatch under mpiexec: each rank renders its share of the same file (a one-piece file:
# rank 0 all of it, the others nothing), alone and beside a Clip of the reader.
if [ "$ranks" -gt 1 ]; then
  [ "$mpiexec" != "-" ] && command -v "$mpiexec" > /dev/null || fail "mpiexec not found (package openmpi-bin)"
  mpi_gatun=$scratch/mpi-pvbatch-gatun.png mpi_pt=$scratch/mpi-pvbatch-projected.png
  # It takes about 10 s. Once in about fourteen runs in session 4 (in a CI run) the two ranks
  # hung in different MPI collectives inside ParaView's ordered compositing
  # (rank 0 in vtkPVRenderViewDataDeliveryManager::RedistributeDataForOrderedCompositing,
  # rank 1 waiting for the next RMI), neither in Gatun code. A hang is retried once, and said
  # so; any other failure, or a second hang, fails the test.
  for attempt in 1 2; do
    rc=0
    timeout 90 "$mpiexec" --allow-run-as-root --oversubscribe -n "$ranks" "$pvbatch" \
      "$here/../Python/gatun_sample.py" "$plugin" "$gtn" "$mpi_gatun" "$mpi_pt" --reuse --beside-clip \
      > "$scratch/mpi-pvbatch.log" 2>&1 || rc=$?
    [ "$rc" -eq 0 ] && break
    if [ "$rc" -eq 124 ] && [ "$attempt" -eq 1 ]; then
      echo "mpiexec -n $ranks pvbatch hung (90 s); its log's end, then once more:" >&2
      tail -n 20 "$scratch/mpi-pvbatch.log" >&2
      continue
    fi
    cat "$scratch/mpi-pvbatch.log" >&2
    fail "mpiexec -n $ranks pvbatch (exit $rc, attempt $attempt)"
  done
  /usr/bin/python3 "$here/compare_sessions.py" "mpiexec -n $ranks pvbatch" \
    "$mpi_gatun" "$reference" "$mpi_pt" "$reference_pt" || fail "mpiexec pvbatch images"
fi

# 2. The server, on a free port, in a process group of its own (killed as a whole on exit).
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
server=("$pvserver" --dr --server-port="$port" --plugin-search-paths="$(dirname "$plugin")" --plugins=GatunPlugin)
if [ "$ranks" -gt 1 ]; then
  [ "$mpiexec" != "-" ] && command -v "$mpiexec" > /dev/null || fail "mpiexec not found (package openmpi-bin)"
  # As root in CI containers; more ranks than cores is fine for a test.
  server=("$mpiexec" --allow-run-as-root --oversubscribe -n "$ranks" "${server[@]}")
fi
echo "starting: ${server[*]}"
setsid timeout 300 "${server[@]}" > "$log" 2>&1 &
server_pid=$!
for _ in $(seq 1 120); do
  grep -q "Accepting connection" "$log" 2> /dev/null && break
  kill -0 "$server_pid" 2> /dev/null || fail "pvserver exited before accepting connections"
  sleep 0.5
done
grep -q "Accepting connection" "$log" || fail "pvserver did not accept connections within 60 s"

# 3. The client.
timeout 240 /usr/bin/python3 "$here/TestGatunClientServer.py" "$plugin" "$port" "$ranks" "$gtn" \
  "$reference" "$reference_pt" "$scratch" "$pieces" || fail "client"

# pvserver ends when its client disconnects.
for _ in $(seq 1 40); do
  kill -0 "$server_pid" 2> /dev/null || break
  sleep 0.5
done
if grep -E "ERR\||Segmentation|signal" "$log" > /dev/null; then
  fail "the server logged errors"
fi
echo "pvserver ($ranks rank(s), $pieces piece(s)) and client: passed"
