#!/usr/bin/env bash
# The gatun CLI on a mesh with non-tetrahedral cells:
#   compress IN OUT.gtn                  -> fails (non-zero), the message names a file (IN or
#                                           OUT) and the cell type ("hexahedron"), no OUT.gtn is left
#   compress IN OUT.gtn --tetrahedralize -> succeeds; decompress gives tetrahedra only
#   verify IN --tetrahedralize           -> 0
#
# usage: cli_nontet.sh GATUN MESHCHECK INPUT TEMPDIR
set -u
gatun=$1 check=$2 input=$3 temp=$4
mkdir -p "$temp"
name=$(basename "$input" .vtu)
out="$temp/$name.gtn"
rm -f "$out"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

echo "+ $gatun compress $input $out"
err=$("$gatun" compress "$input" "$out" 2>&1 >/dev/null); rc=$?
echo "exit $rc: $err"
[ $rc -ne 0 ] || fail "compress of a non-tetrahedral mesh succeeded"
[ $rc -lt 124 ] || fail "compress died (exit $rc)"
grep -qi "hexahedron" <<<"$err" || fail "the message does not name the cell type"
grep -qF -e "$(basename "$input")" -e "$(basename "$out")" <<<"$err" || fail "the message names neither the input nor the output file"
[ ! -e "$out" ] || fail "a file was left at $out"

echo "+ $gatun compress $input $out --tetrahedralize"
"$gatun" compress "$input" "$out" --tetrahedralize || fail "compress --tetrahedralize exited $?"
"$gatun" decompress "$out" "$temp/$name.tets.vtu" || fail "decompress exited $?"
"$check" tetonly "$temp/$name.tets.vtu" || fail "the decompressed mesh holds non-tetrahedral cells"
"$check" summary "$input"
"$check" summary "$temp/$name.tets.vtu"
echo "+ $gatun verify $input --tetrahedralize"
"$gatun" verify "$input" --tetrahedralize; rc=$?
[ $rc -eq 0 ] || fail "verify --tetrahedralize exited $rc"
echo "+ $gatun verify $input"
"$gatun" verify "$input"; rc=$?
[ $rc -ne 0 ] && [ $rc -lt 124 ] || fail "verify of a non-tetrahedral mesh without --tetrahedralize exited $rc"

if [ $failures -eq 0 ]; then
  rm -f "$out" "$temp/$name.tets.vtu"
  echo PASS
  exit 0
fi
echo "$failures check(s) failed"
exit 1
