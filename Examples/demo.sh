#!/usr/bin/env bash
# The main job: compress a generated curvilinear tetrahedral grid with the gatun CLI, show the
# size table, decompress it and check bit-exactness, and volume-render the compressed file while
# it decodes (gatun render, a PNG). Exits non-zero on any failure.
#
# usage: Examples/demo.sh [BUILD_DIR] [WORK_DIR] [MESH]
#   BUILD_DIR  a configured and built tree (default: <repo>/build)
#   WORK_DIR   where the data goes (default: BUILD_DIR/demo); never the repository
#   MESH       a gatunGenerateMeshes name (default: curv_large_f32, a warped annular sector of
#              61x61x61 points split 5 tetrahedra per hexahedron: 226,981 points, 1,080,000
#              tetrahedra, float32 density and velocity)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$repo/build}" && pwd)
work=${2:-$build/demo}
mesh=${3:-curv_large_f32}
gatun=$build/bin/gatun
for tool in "$gatun" "$build/bin/gatunGenerateMeshes" "$build/bin/gatunMeshCheck"; do
  [ -x "$tool" ] || { echo "demo: $tool is missing: build the tree first (.ci/setup)" >&2; exit 2; }
done
mkdir -p "$work"
step() { echo; echo "== $*"; }
seconds() { date +%s.%N; }

step "generate the data set ($mesh)"
"$build/bin/gatunGenerateMeshes" --out "$work" --work "$work/tmp" "$mesh"
in=$work/$mesh.vtu

step "gatun compress"
t0=$(seconds)
"$gatun" compress "$in" "$work/$mesh.gtn"
t1=$(seconds)

step "gatun info (the size table)"
"$gatun" info "$work/$mesh.gtn"

step "gatun decompress"
t2=$(seconds)
"$gatun" decompress "$work/$mesh.gtn" "$work/$mesh.out.vtu"
t3=$(seconds)

step "gatun verify (encode + decode in memory, bit for bit)"
"$gatun" verify "$in"

step "independent check: the decompressed file against the input"
"$build/bin/gatunMeshCheck" compare "$in" "$work/$mesh.out.vtu"

step "gatun render (streamed from the .gtn: no mesh is built)"
t4=$(seconds)
"$gatun" render "$work/$mesh.gtn" "$work/$mesh.png" --size 512 512 --azimuth 25 --elevation 35 \
  --array density
t5=$(seconds)
[ -s "$work/$mesh.png" ] || { echo "demo: no image $work/$mesh.png" >&2; exit 1; }

step "summary"
in_bytes=$(stat -c %s "$in")
gtn_bytes=$(stat -c %s "$work/$mesh.gtn")
awk -v a="$in_bytes" -v b="$gtn_bytes" -v c="$t0" -v d="$t1" -v e="$t2" -v f="$t3" -v g="$t4" -v h="$t5" 'BEGIN {
  printf "input .vtu (uncompressed binary): %d bytes\n", a
  printf ".gtn:                             %d bytes  (%.1f%% of the input, %.2fx smaller)\n", b, 100 * b / a, a / b
  printf "compress %.2f s, decompress to .vtu %.2f s (wall clock, including VTK file I/O)\n", d - c, f - e
  printf "render 512x512 from the .gtn %.2f s (wall clock, including writing the PNG)\n", h - g
}'
echo "image: $work/$mesh.png"
echo "demo: OK"
