#!/usr/bin/env bash
# The gatun CLI on damaged .gtn files: `info` and `decompress` must exit non-zero (not by a
# signal, not by timing out) with a message on stderr naming the file. Damage: truncation at many
# offsets, flipped bytes spread over the whole file (so every section is hit), an empty file,
# random bytes, a .vtu renamed to .gtn, a missing file and a directory.
#
# usage: cli_corrupt.sh GATUN INPUT.vtu TEMPDIR
set -u
gatun=$1 input=$2 temp=$3
mkdir -p "$temp"
name=$(basename "$input" .vtu)
good="$temp/$name.good.gtn"
"$gatun" compress "$input" "$good" >/dev/null || { echo "FAIL: compress"; exit 1; }
size=$(stat -c %s "$good")
echo "$good: $size bytes"
failures=0 cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_error() { # FILE DESCRIPTION
  local f=$1 what=$2 cmd rc err
  for cmd in info decompress; do
    cases=$((cases + 1))
    rm -f "$temp/out.vtu"
    if [ "$cmd" = info ]; then
      err=$(timeout 60 "$gatun" info "$f" 2>&1 >/dev/null); rc=$?
    else
      err=$(timeout 60 "$gatun" decompress "$f" "$temp/out.vtu" 2>&1 >/dev/null); rc=$?
    fi
    if [ $rc -eq 0 ]; then
      fail "$cmd on $what: exit 0"
    elif [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
      fail "$cmd on $what: timed out"
    elif [ $rc -ge 128 ]; then
      fail "$cmd on $what: killed by signal $((rc - 128))"
    elif ! grep -qF "$(basename "$f")" <<<"$err"; then
      fail "$cmd on $what: the message does not name the file: $err"
    fi
    if [ "$cmd" = decompress ] && [ -e "$temp/out.vtu" ]; then
      echo "note: decompress on $what left $temp/out.vtu behind"
    fi
  done
}

bad="$temp/$name.bad.gtn"
for n in 0 1 7 8 12 23 24 40 56 100 $((size / 4)) $((size / 2)) $((3 * size / 4)) $((size - 17)) $((size - 1)); do
  [ $n -lt $size ] || continue
  head -c "$n" "$good" > "$bad"
  expect_error "$bad" "truncated to $n bytes"
done
for k in $(seq 0 23); do
  off=$(( (size - 1) * k / 23 ))
  cp "$good" "$bad"
  byte=$(od -An -tu1 -j "$off" -N1 "$bad" | tr -d ' ')
  printf "$(printf '\\x%02x' $(( byte ^ 0xA5 )))" | dd of="$bad" bs=1 seek="$off" conv=notrunc status=none
  cmp -s "$good" "$bad" && { fail "could not corrupt byte $off"; continue; }
  expect_error "$bad" "byte $off flipped"
done
: > "$temp/empty.gtn"; expect_error "$temp/empty.gtn" "an empty file"
head -c 4096 /dev/urandom > "$temp/random.gtn"; expect_error "$temp/random.gtn" "random bytes"
cp "$input" "$temp/notgtn.gtn"; expect_error "$temp/notgtn.gtn" "a .vtu named .gtn"
expect_error "$temp/does-not-exist.gtn" "a missing file"
mkdir -p "$temp/adir.gtn"; expect_error "$temp/adir.gtn" "a directory"

echo "$cases CLI runs on damaged input"
if [ $failures -eq 0 ]; then
  rm -f "$good" "$bad" "$temp/empty.gtn" "$temp/random.gtn" "$temp/notgtn.gtn" "$temp/out.vtu"
  echo PASS
  exit 0
fi
echo "$failures failure(s)"
exit 1
