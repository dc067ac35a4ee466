#!/usr/bin/env bash
# The gatun CLI on ExodusII input (.exo and .ex2): the mesh is written with vtkExodusIIWriter,
# compressed, decompressed and verified. Exodus does not keep VTK's arrays and point order as
# they were (and vtkExodusIIReader gives float points: use a float32 mesh), so the decompressed
# mesh is compared with the original by geometry (the same
# coordinates and the same tetrahedra), and with what the CLI read, by `gatun verify`.
#
# usage: cli_exodus.sh GATUN MESHCHECK INPUT.vtu TEMPDIR
set -u
gatun=$1 check=$2 input=$3 temp=$4
mkdir -p "$temp"
name=$(basename "$input" .vtu)
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
"$check" convert "$input" "$temp/$name.exo" || { echo "FAIL: writing $name.exo"; exit 1; }
cp "$temp/$name.exo" "$temp/$name.ex2"
for ext in exo ex2; do
  f="$temp/$name.$ext"
  echo "+ $gatun compress $f"
  "$gatun" compress "$f" "$temp/$name.$ext.gtn" || fail "compress $f exited $?"
  "$gatun" decompress "$temp/$name.$ext.gtn" "$temp/$name.$ext.vtu" || fail "decompress exited $?"
  "$check" tetonly "$temp/$name.$ext.vtu" || fail "non-tetrahedral cells after $ext"
  "$check" geometry "$input" "$temp/$name.$ext.vtu" || fail "$ext: geometry differs from the original"
  "$gatun" verify "$f"; rc=$?
  [ $rc -eq 0 ] || fail "verify $f exited $rc"
done
[ $failures -eq 0 ] && { rm -f "$temp/$name".*; echo PASS; exit 0; }
echo "$failures check(s) failed"; exit 1
