#!/usr/bin/env bash
# Round trip a mesh file through the gatun CLI and check the result with gatunMeshCheck (the test
# suite's own comparison, independent of the codec's):
#   compress (order kept) -> info -> decompress -> exact comparison with the input
#   compress --no-order   -> decompress -> order-free comparison with the input
#   verify IN, verify OUT.gtn -> exit 0
#
# usage: cli_roundtrip.sh GATUN MESHCHECK INPUT TEMPDIR [--legacy] [--pieces N]
#                         [--combustor LOADER DATADIR]
#   --legacy     convert INPUT to a legacy .vtk first and feed that to the CLI
#   --pieces N   compress (and verify) in N pieces: format 2.0, info must list the pieces
#   --combustor  INPUT is produced by LOADER DATADIR INPUT (exit 77 = skipped when data missing)
set -u
gatun=$1 check=$2 input=$3 temp=$4
shift 4
legacy=0
pieces=()
while [ $# -gt 0 ]; do
  case $1 in
    --legacy) legacy=1; shift ;;
    --pieces) pieces=(--pieces "$2"); shift 2 ;;
    --combustor)
      mkdir -p "$temp"
      "$2" "$3" "$input"; rc=$?
      [ $rc -eq 77 ] && exit 77
      [ $rc -ne 0 ] && { echo "FAIL: loading the combustor"; exit 1; }
      shift 3 ;;
    *) echo "unknown argument $1"; exit 2 ;;
  esac
done
mkdir -p "$temp"
name=$(basename "$input"); name=${name%.*}${pieces[1]:+.p${pieces[1]}}
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
run() { # run CMD..., print it, return its exit code
  echo "+ $*"
  "$@"
}

if [ $legacy -eq 1 ]; then
  run "$check" convert "$input" "$temp/$name.vtk" || { echo "FAIL: convert"; exit 1; }
  input="$temp/$name.vtk"
fi
read -r _ points _ cells _ tets < <("$check" summary "$input") || { echo "FAIL: summary"; exit 1; }
echo "input: $points points, $cells cells, $tets tetrahedra"

# Order kept: exact.
run "$gatun" compress "$input" "$temp/$name.gtn" "${pieces[@]}" || fail "compress exited $?"
info=$("$gatun" info "$temp/$name.gtn"); rc=$?
echo "$info"
[ $rc -eq 0 ] || fail "info exited $rc"
if [ ${#pieces[@]} -gt 0 ] && [ "$tets" -ge "${pieces[1]}" ] && [ "${pieces[1]}" -gt 1 ]; then
  grep -q "^format version:  2.0" <<<"$info" || fail "a file of ${pieces[1]} pieces is not format 2.0"
  grep -qE "^pieces: +${pieces[1]} " <<<"$info" || fail "info does not list ${pieces[1]} pieces"
fi
# info reports the counts (formatted with or without thousands separators)
for n in "$points" "$tets"; do
  grouped=$(printf "%'d" "$n" 2>/dev/null || echo "$n")
  commas=$(echo "$n" | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta')
  if ! grep -qE "(^|[^0-9,])($n|$commas|$grouped)([^0-9,]|$)" <<<"$info"; then
    fail "info does not show the count $n"
  fi
done
run "$gatun" decompress "$temp/$name.gtn" "$temp/$name.out.vtu" || fail "decompress exited $?"
run "$check" compare "$input" "$temp/$name.out.vtu" || fail "decompressed mesh differs from the input"

# Order not kept: order-free comparison.
run "$gatun" compress "$input" "$temp/$name.noorder.gtn" --no-order "${pieces[@]}" || fail "compress --no-order exited $?"
run "$gatun" decompress "$temp/$name.noorder.gtn" "$temp/$name.noorder.vtu" || fail "decompress (no-order) exited $?"
run "$check" compare "$input" "$temp/$name.noorder.vtu" --unordered || fail "decompressed (no-order) mesh differs from the input"
echo "sizes: order kept $(stat -c %s "$temp/$name.gtn") bytes, no order $(stat -c %s "$temp/$name.noorder.gtn") bytes, input $(stat -c %s "$input") bytes"

# verify, on the mesh file and on the .gtn
run "$gatun" verify "$input" "${pieces[@]}"; rc=$?
[ $rc -eq 0 ] || fail "verify $input exited $rc"
run "$gatun" verify "$temp/$name.gtn"; rc=$?
[ $rc -eq 0 ] || fail "verify $temp/$name.gtn exited $rc"

if [ $failures -eq 0 ]; then
  rm -f "$temp/$name.gtn" "$temp/$name.out.vtu" "$temp/$name.noorder.gtn" "$temp/$name.noorder.vtu"
  echo PASS
  exit 0
fi
echo "$failures check(s) failed"
exit 1
