#!/bin/bash
# GUI smoke test of the Gatun plugin: the paraview client starts with the plugin, opens a .gtn
# from the command line (the reader factory picks GatunReader), applies it, and exits cleanly.
#
#   TestGatunGUI.sh <paraview> <pvbatch> <plugin directory> <scratch directory> [events.xml]
#
# events.xml is the test script paraview plays (default apply.xml: press Apply;
# apply-gatun-volume.xml also switches to the "Gatun Volume" representation).
#
# Needs PYTHONPATH with ParaView's Python modules (for pvbatch, which writes the test file) and
# starts its own Xvfb (Testing/Scripts/run_with_xvfb.sh). Passes only if paraview exits with
# status 0, its log shows the GatunReader proxy executing and building a representation, the
# test script succeeded, and no error was logged.
set -euo pipefail

if [ $# -ne 4 ] && [ $# -ne 5 ]; then
  echo "usage: $0 <paraview> <pvbatch> <plugin directory> <scratch directory> [events.xml]" >&2
  exit 2
fi
paraview=$1 pvbatch=$2 plugin_dir=$3 scratch=$4
here=$(cd "$(dirname "$0")" && pwd)
events=${5:-$here/apply.xml}
mkdir -p "$scratch"
data="$scratch/gui-sample.gtn"
log="$scratch/paraview.log"

fail() {
  echo "FAIL: $*" >&2
  if [ -f "$log" ]; then
    echo "---- paraview log ($log), last 40 lines ----" >&2
    tail -n 40 "$log" >&2
  fi
  exit 1
}

command -v Xvfb > /dev/null || fail "Xvfb not found (apt-get install -y xvfb)"
# An X server of each command's own (no race for a display number, unlike xvfb-run -a).
with_x=(bash "$here/../../../Testing/Scripts/run_with_xvfb.sh")

# The test file, written by the plugin's writer in pvbatch.
"${with_x[@]}" "$pvbatch" "$here/../Python/gatun_sample.py" "$plugin_dir/GatunPlugin.so" "$data" \
  > "$scratch/pvbatch.log" 2>&1 || { cat "$scratch/pvbatch.log" >&2; fail "pvbatch could not write $data"; }
[ -s "$data" ] || fail "no test file $data"

# --dr: no user settings; --plugins takes the plugin's name and --plugin-search-paths its folder;
# --exit needs a test script. The pipeline log shows which proxies executed.
status=0
PARAVIEW_LOG_PIPELINE_VERBOSITY=INFO \
  timeout 180 "${with_x[@]}" \
  "$paraview" --dr --plugin-search-paths="$plugin_dir" --plugins=GatunPlugin \
  --data="$data" --test-script="$events" --exit > "$log" 2>&1 || status=$?
# Strip the terminal colour codes of ParaView's logger.
sed -i 's/\x1b\[[0-9;]*m//g' "$log"

[ "$status" -ne 124 ] || fail "paraview did not exit within 180 s (a dialog waiting for input?)"
[ "$status" -eq 0 ] || fail "paraview exited with status $status"
grep -q "\[sources, GatunReader\]" "$log" \
  || fail "no GatunReader proxy was created for $data (plugin not loaded, or not chosen for .gtn)"
grep -q "gui-sample.gtn: update pipeline(" "$log" || fail "the reader never executed (Apply not played?)"
grep -q "gui-sample.gtn(UnstructuredGridRepresentation)" "$log" \
  || fail "no unstructured-grid representation was made for the mesh"
grep -q "is finished. Success =  true" "$log" || fail "the test script did not succeed"
if grep -E "ERR\||Failed to load|Cannot open data file|Could not|Segmentation|FATL\|" "$log"; then
  fail "paraview logged errors"
fi
echo "paraview opened $data with GatunReader, played $(basename "$events") and exited cleanly"
