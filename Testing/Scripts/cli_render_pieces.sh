#!/usr/bin/env bash
# gatun render on a multi-piece file gives the image of the one-piece file (within 1/255 per
# channel: the pieces composite in visibility order), and reports the pieces it rendered.
# usage: cli_render_pieces.sh GATUN PYTHON INPUT.vtu TEMPDIR
set -u
gatun=$1 python=$2 input=$3 temp=$4
mkdir -p "$temp"
fail() { echo "FAIL: $*"; exit 1; }
"$gatun" compress "$input" "$temp/one.gtn" >/dev/null || fail "compress"
"$gatun" compress "$input" "$temp/four.gtn" --pieces 4 >/dev/null || fail "compress --pieces 4"
opts=(--size 96 80 --azimuth 30 --elevation 20 --range 0.5 2.4)
"$gatun" render "$temp/one.gtn" "$temp/one.png" "${opts[@]}" || fail "render one piece"
out=$("$gatun" render "$temp/four.gtn" "$temp/four.png" "${opts[@]}") || fail "render four pieces"
echo "$out"
grep -qE "[0-4] of 4 pieces rendered" <<<"$out" || fail "render does not report the pieces"
"$python" - "$temp/one.png" "$temp/four.png" <<'PY' || fail "images differ"
import sys
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy
def load(p):
    r = vtkPNGReader(); r.SetFileName(p); r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(int)
a, b = load(sys.argv[1]), load(sys.argv[2])
d = abs(a - b).max() if a.shape == b.shape else 999
print("max difference", d, "levels; pixels", a.shape[0], "; lit", int((a.max(axis=1) > 0).sum()))
sys.exit(0 if d <= 1 and (a.max(axis=1) > 0).sum() > 100 else 1)
PY
echo PASS
