#!/usr/bin/env bash
# The rendering benchmark (paper's Figures 8-9 and the speed-versus-error chart) under Xvfb.
#
#   Testing/Benchmarks/run_render_benchmark.sh BUILD_DIR [OUT_DIR] [-- more options]
#
# (more options: passed to gatun_render_benchmark, e.g. -- --sizes 128,512 --repeat 1; by
# default it also runs 5 alternating rounds of (i) and (iii) at 512^2, --rounds 5)
#
# Builds nothing: BUILD_DIR must hold bin/gatun_render_benchmark (cmake --build BUILD_DIR
# --target gatun_render_benchmark). Writes OUT_DIR/render_benchmark.txt (the tables, as printed)
# and OUT_DIR/render_speed_vs_error.png (the chart); OUT_DIR defaults to
# BUILD_DIR/Testing/Temp/render-benchmark. The combustor comes from the directory configured at
# build time (-DGATUN_COMBUSTOR_DIR); the 1.08M-tetrahedron grid is generated.
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 BUILD_DIR [OUT_DIR] [-- options]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
shift
out="$build/Testing/Temp/render-benchmark"
if [[ $# -gt 0 && "$1" != "--" ]]; then
  out=$1
  shift
fi
[[ $# -gt 0 && "$1" == "--" ]] && shift
exe="$build/bin/gatun_render_benchmark"
[[ -x "$exe" ]] || { echo "$exe not built" >&2; exit 2; }
if ! command -v Xvfb >/dev/null; then
  echo "Xvfb not found (apt-get install xvfb)" >&2
  exit 2
fi
mkdir -p "$out"
load=$(cut -d' ' -f1-3 /proc/loadavg)
echo "machine: $(nproc) cores, $(uname -srm), load average $load" | tee "$out/render_benchmark.txt"
bash "$(dirname "$0")/../Scripts/run_with_xvfb.sh" "$exe" --temp "$out" \
  --chart "$out/render_speed_vs_error.png" --chart-mesh combustor --chart-size 512 --rounds 5 "$@" \
  2>&1 | tee -a "$out/render_benchmark.txt"
echo "tables: $out/render_benchmark.txt; chart: $out/render_speed_vs_error.png"
