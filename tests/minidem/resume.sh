#!/bin/sh
# minidem resume (README "Checkpoint and resume"): a run split at a checkpoint — at step 5640,
# where a breakage is queued and strokes are open (tests/minidem/checkpoint.cpp asserts it), and
# at step 6000 — and a run killed with SIGKILL and resumed in its own directory give the
# uninterrupted run's final snapshot, event logs, fines, history, walls and summary, byte for
# byte (the summary but for wall_time, cpu_time, particle_steps_per_second and threads); truncated and
# corrupted checkpoints are refused with exit 2 and a message saying so. The same for the jaw
# crusher's feed and discharge, split after its first product.
#   resume.sh MINIDEM SOURCE_DIR
set -u
minidem=$1
scenario=$2/examples/scenarios/slow_compression.json
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# run DIR [ARGS...]: the small slow compression (64 particles, 8 break) into DIR.
run() {
  dir=$1
  shift
  "$minidem" run "$scenario" --out "$dir" --set '/particles/0/counts=[8,8,1]' \
    --set /run/time=0.0038 "$@" >"$dir.out" 2>"$dir.err" || fail "minidem run $* exited $?"
}

# same REFERENCE DIR: DIR's results are REFERENCE's.
same() {
  last=$(ls "$1"/particles_*.csv | tail -n 1)
  for f in "$(basename "$last")" breakages.csv damages.csv fines.csv history.csv walls.csv; do
    cmp -s "$1/$f" "$2/$f" || fail "$2/$f differs from $1/$f"
  done
  for d in "$1" "$2"; do
    grep -v -e '"wall_time"' -e '"cpu_time"' -e '"particle_steps_per_second"' -e '"threads"' "$d/summary.json" \
      >"$d.summary"
  done
  cmp -s "$1.summary" "$2.summary" || fail "$2/summary.json differs from $1/summary.json"
}

run "$scratch/ref"
[ "$(wc -l <"$scratch/ref/breakages.csv")" -gt 5 ] || fail "the reference run broke too few"

# Split at the awkward step 5640 (the next checkpoint, 11280, is past the end), resumed on 2
# threads into another directory; the run that wrote the checkpoint is itself unchanged.
run "$scratch/a" --set /output/checkpoint=5640
same "$scratch/ref" "$scratch/a"
"$minidem" resume "$scratch/a/checkpoint" --out "$scratch/b" --threads 2 >/dev/null 2>&1 ||
  fail "resume from step 5640 exited $?"
same "$scratch/ref" "$scratch/b"

# Split at step 6000 (checkpoints at 3000 and 6000), on 1 thread.
run "$scratch/c" --set /output/checkpoint=3000
"$minidem" resume "$scratch/c/checkpoint" --out "$scratch/d" >/dev/null 2>&1 ||
  fail "resume from step 6000 exited $?"
same "$scratch/ref" "$scratch/d"

# Killed with SIGKILL after its first checkpoint, resumed into its own directory: the files
# written past the checkpoint are cut back and continued.
mkdir -p "$scratch/k"
"$minidem" run "$scenario" --out "$scratch/k" --set '/particles/0/counts=[8,8,1]' \
  --set /run/time=0.0038 --set /output/checkpoint=2000 >/dev/null 2>&1 &
pid=$!
while [ ! -f "$scratch/k/checkpoint" ] && kill -0 "$pid" 2>/dev/null; do
  sleep 0.02
done
if kill -9 "$pid" 2>/dev/null; then
  wait "$pid" 2>/dev/null
  [ ! -f "$scratch/k/summary.json" ] || fail "the killed run had finished"
  "$minidem" resume "$scratch/k/checkpoint" --out "$scratch/k" >/dev/null 2>&1 ||
    fail "resume after SIGKILL exited $?"
  same "$scratch/ref" "$scratch/k"
else
  fail "the run ended before it could be killed"
fi

# The jaw crusher's first 0.7 s, split at step 160000 (0.56 s: particles fed, the first product
# discharged at 0.53 s, fragments in the chamber) and resumed on 2 threads: the feed's stream,
# the discharge's product and the flow window come back with the rest.
jaw=$2/examples/scenarios/jaw_crusher.json
"$minidem" run "$jaw" --out "$scratch/jr" --set /run/time=0.7 >/dev/null 2>&1 ||
  fail "the jaw run exited $?"
"$minidem" run "$jaw" --out "$scratch/jc" --set /run/time=0.7 --set /output/checkpoint=160000 \
  >/dev/null 2>&1 || fail "the checkpointed jaw run exited $?"
[ "$(wc -l <"$scratch/jr/product.csv")" -gt 2 ] || fail "the jaw discharged nothing by 0.7 s"
awk -F, 'NR == 2 && $1 >= 0.56 { exit 1 }' "$scratch/jr/product.csv" ||
  fail "the jaw's first product comes after the split"
"$minidem" resume "$scratch/jc/checkpoint" --out "$scratch/jd" --threads 2 >/dev/null 2>&1 ||
  fail "the jaw's resume exited $?"
for f in feed.csv product.csv breakages.csv damages.csv fines.csv walls.csv; do
  cmp -s "$scratch/jr/$f" "$scratch/jd/$f" || fail "jaw: $f differs after resume"
done
for d in jr jd; do
  grep -v -e '"wall_time"' -e '"cpu_time"' -e '"particle_steps_per_second"' -e '"threads"' \
    "$scratch/$d/summary.json" >"$scratch/$d.summary"
done
cmp -s "$scratch/jr.summary" "$scratch/jd.summary" || fail "jaw: summary.json differs after resume"

# expect TEXT CHECKPOINT: resume exits 2 naming the file and TEXT.
expect() {
  "$minidem" resume "$2" --out "$scratch/x" >/dev/null 2>"$scratch/err"
  got=$?
  if [ "$got" -ne 2 ] || ! grep -qF -- "$2: not a valid checkpoint: $1" "$scratch/err"; then
    fail "resume $2 exited $got (expected 2 and '$1'), stderr: $(cat "$scratch/err")"
  fi
}
size=$(wc -c <"$scratch/a/checkpoint")
head -c $((size / 2)) "$scratch/a/checkpoint" >"$scratch/cut"
expect "truncated" "$scratch/cut"
cp "$scratch/a/checkpoint" "$scratch/flip"
python3 -c 'import sys; b = bytearray(open(sys.argv[1], "rb").read()); b[-100] ^= 0x10
open(sys.argv[1], "wb").write(b)' "$scratch/flip"
expect "checksum mismatch" "$scratch/flip"
printf 'not a checkpoint' >"$scratch/text"
expect "no checkpoint magic" "$scratch/text"

[ "$failures" -eq 0 ] || exit 1
