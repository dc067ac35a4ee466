#!/bin/bash
# Runs Examples/ParaView/render_gtn_pvbatch.py as a user would: a .gtn written by the plugin's
# writer (gatun_sample.py), the example in a pvbatch of its own, then the screenshot checked.
#
#   TestGatunExample.sh <pvbatch> <GatunPlugin.so> <example.py> <scratch directory>
#
# Needs PYTHONPATH with ParaView's Python modules; starts its own Xvfb (Testing/Scripts/run_with_xvfb.sh).
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: $0 <pvbatch> <GatunPlugin.so> <example.py> <scratch directory>" >&2
  exit 2
fi
pvbatch=$1 plugin=$2 example=$3 scratch=$4
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$scratch"
rm -f "$scratch/example.png"
run() { timeout 240 bash "$here/../../../Testing/Scripts/run_with_xvfb.sh" "$pvbatch" "$@"; }
run "$here/gatun_sample.py" "$plugin" "$scratch/example.gtn"
run "$example" "$plugin" "$scratch/example.gtn" "$scratch/example.png" --size 320 240
run "$here/check_screenshot.py" "$scratch/example.png" 320 240
