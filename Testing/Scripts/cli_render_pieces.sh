#!/usr/bin/env bash
# gatun render on a multi-piece file gives the image of the one-piece file (within 1/255 per
# channel: the pieces composite in visibility order), and reports the pieces it rendered; with
# --max-ray-memory below what the image needs it renders in slabs: the same image, fewer rays in
# flight.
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
whole=$("$gatun" render "$temp/one.gtn" "$temp/whole.png" "${opts[@]}" --max-ray-memory 0) || fail "render, no bound"
slabs=$("$gatun" render "$temp/one.gtn" "$temp/slabs.png" "${opts[@]}" --max-ray-memory 0.05) || fail "render in slabs"
echo "$whole"; echo "$slabs"
rays() { sed -nE 's/.* ([0-9]+) rays in flight at most.*/\1/p' <<<"$1"; }
[[ -n "$(rays "$whole")" && -n "$(rays "$slabs")" ]] || fail "render does not report the rays in flight"
(( $(rays "$slabs") * 2 < $(rays "$whole") )) || fail "slabs did not lower the rays in flight"
"$gatun" render "$temp/one.gtn" "$temp/bad.png" "${opts[@]}" --max-ray-memory -1 2>/dev/null && fail "a negative bound was accepted"
same() { # within 1/255 per channel, and something drawn
"$python" - "$1" "$2" <<'PY'
import sys
from vtkmodules.vtkIOImage import vtkPNGReader
def load(p): # pixels as tuples of channels (no numpy: Debian's python3-vtk9 does not bring it)
    r = vtkPNGReader(); r.SetFileName(p); r.Update()
    s = r.GetOutput().GetPointData().GetScalars()
    return [tuple(int(s.GetComponent(i, c)) for c in range(s.GetNumberOfComponents())) for i in range(s.GetNumberOfTuples())]
a, b = load(sys.argv[1]), load(sys.argv[2])
d = max(abs(x - y) for p, q in zip(a, b) for x, y in zip(p, q)) if len(a) == len(b) and a and len(a[0]) == len(b[0]) else 999
lit = sum(1 for p in a if max(p) > 0)
print("max difference", d, "levels; pixels", len(a), "; lit", lit)
sys.exit(0 if d <= 1 and lit > 100 else 1)
PY
}
same "$temp/one.png" "$temp/four.png" || fail "images differ"
same "$temp/whole.png" "$temp/slabs.png" || fail "slabs changed the image"
echo PASS
