#!/bin/sh
# minidem's command line: every error exits 2 with a message on stderr; a failed write and a run
# that blows up exit 2 too.   cli.sh MINIDEM SOURCE_DIR
set -u
minidem=$1
drop=$2/examples/scenarios/drop.json
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0

# expect STATUS TEXT COMMAND...: the command exits STATUS and its stderr contains TEXT.
expect() {
  want=$1 text=$2
  shift 2
  "$@" >"$scratch/out" 2>"$scratch/err"
  got=$?
  if [ "$got" -ne "$want" ] || { [ -n "$text" ] && ! grep -qF -- "$text" "$scratch/err"; }; then
    echo "FAIL: $* exited $got (expected $want), stderr:" >&2
    cat "$scratch/err" >&2
    failures=$((failures + 1))
  fi
}

expect 2 "subcommand" "$minidem"
expect 2 "no-such" "$minidem" run "$drop" --out "$scratch/o" --no-such-option
expect 2 "--out" "$minidem" run "$drop"
expect 2 "$scratch/none.json" "$minidem" run "$scratch/none.json" --out "$scratch/o"
expect 2 "directory" "$minidem" run "$scratch" --out "$scratch/o"
expect 2 "--threads" "$minidem" run "$drop" --out "$scratch/o" --threads 0
expect 2 "--seed = -1 is invalid" "$minidem" run "$drop" --out "$scratch/o" --seed -1
expect 2 "--seed = 18446744073709551616 is invalid" \
  "$minidem" run "$drop" --out "$scratch/o" --seed 18446744073709551616
expect 2 "--set" "$minidem" run "$drop" --out "$scratch/o" --set /run/steps
expect 2 "the run has blown up" "$minidem" run "$drop" --out "$scratch/o" --set '/time_step={"dt": 1e-3}'
expect 2 "--out /dev/full is not a directory" "$minidem" run "$drop" --out /dev/full
expect 2 "cannot write /proc/self/" "$minidem" run "$drop" --out /proc/self
expect 0 "" "$minidem" run "$drop" --out "$scratch/ok" --seed 18446744073709551615
if "$minidem" run "$drop" --out "$scratch/full" >/dev/full 2>"$scratch/err"; then
  echo "FAIL: a summary written to /dev/full exited 0" >&2
  failures=$((failures + 1))
fi
grep -qF "writing the summary to stdout failed" "$scratch/err" || {
  echo "FAIL: no message for a full stdout" >&2
  failures=$((failures + 1))
}
exit $((failures > 0))
