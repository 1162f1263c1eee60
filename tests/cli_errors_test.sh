#!/usr/bin/env bash
# Bad command lines of ssch-check and ssch-info (the state, the options): every case must exit
# with code 2, print exactly one line on stderr that names the problem, and leave no output file
# behind. Last, one good run writes the pair table. Bad files (model JSON, trajectory CSV) are
# cases of the hostile-input corpus, tests/bad_inputs/cases.txt.
# usage: cli_errors_test.sh SSCH_CHECK SSCH_INFO SOURCE_DIR
set -u
check=$1
info=$2
model="$3/data/humanoid/model.json"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
cases=0

header="t,torso0,torso1,torso3,lArm0,lArm1,lArm2,lArm3,lArm4,lArm5,lArm6,rArm0,rArm1,rArm2,rArm3,rArm4,rArm5,rArm6,neck0,neck1"
zeros="0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0"
csv() { printf '%s\n' "$@" > "$work/traj.csv"; }

# expect NAME EXPECTED_TEXT -- COMMAND...
expect() {
  local name=$1 text=$2
  shift 3
  cases=$((cases + 1))
  rm -f "$work/out.csv"
  "$@" > "$work/stdout" 2> "$work/stderr"
  local code=$? lines
  lines=$(wc -l < "$work/stderr")
  if [ "$code" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$text" "$work/stderr" || [ -e "$work/out.csv" ]; then
    echo "FAIL $name: exit $code, $lines stderr lines: $(head -c 300 "$work/stderr")"
    failures=$((failures + 1))
  fi
}

expect "q arity" "--q: expected 19 values" -- "$check" "$model" --q "0,0"
expect "q NaN" "is not a finite number" -- "$check" "$model" --q "nan,${zeros#0,}"
expect "q trailing comma" "--q: '' is not a finite number (after the last comma)" -- "$check" "$model" --q "$zeros,"
expect "qd arity" "--qd: expected 19 values" -- "$check" "$model" --q "$zeros" --qd "1"
expect "no input" "give the state with --q" -- "$check" "$model"
expect "bad mode" "--mode" -- "$check" "$model" --q "$zeros" --mode fast
expect "negative latency" "--latency" -- "$check" "$model" --q "$zeros" --latency -1
expect "negative budget" "--budget-flops: expected an integer from 0 to 18446744073709551615, got '-1'" -- "$check" "$model" --q "$zeros" --budget-flops -1
expect "budget past 2^64" "got '18446744073709551616'" -- "$check" "$model" --q "$zeros" --budget-flops 18446744073709551616
expect "budget 1e23" "got '1e23'" -- "$check" "$model" --q "$zeros" --budget-flops 1e23

csv "$header" "0,$zeros"
expect "plot pair" "--plot-pair" -- "$check" "$model" --trajectory "$work/traj.csv" --plot "$work/out.csv" --plot-pair "lHand,nose"
expect "info unknown body" "--with: the model has no body 'nose'" -- "$info" "$model" --with nose
# An output that is an input or another output: refused before anything is read or written.
cp "$model" "$work/model.json"
expect "out is the model" "the output of --out is also the input model" -- "$check" "$work/model.json" --q "$zeros" --out "$work/model.json"
cmp -s "$model" "$work/model.json" || { echo "FAIL out is the model: the model changed"; failures=$((failures + 1)); }
expect "out is the trajectory" "the output of --pairs-out is also the input --trajectory" -- "$check" "$model" --trajectory "$work/traj.csv" --pairs-out "$work/./traj.csv"
expect "two outputs, one file" "given as the output of both --out and --pairs-out" -- "$check" "$model" --q "$zeros" --out "$work/out.csv" --pairs-out "$work/../$(basename "$work")/out.csv"

# --export-swept names its files after the pairs: none may be an input, and its folder is made
# before the run (a file in the way used to stop it after the run, with a filesystem error).
cp "$work/traj.csv" "$work/lHand--rHand.obj"
expect "swept file is the trajectory" "the output of --export-swept is also the input --trajectory" -- "$check" "$model" --trajectory "$work/lHand--rHand.obj" --export-swept "$work"
expect "swept folder is a file" "traj.csv/swept: cannot create the folder: Not a directory" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv" --export-swept "$work/traj.csv/swept"
expect "info export is the model" "the output of --export is also the input model" -- "$info" "$work/model.json" --export "$work/./model.json"
# A failed export is the only output: no summary before it.
expect "info export format" "unknown mesh format '.json'" -- "$info" "$model" --export "$work/bodies.json"
[ -s "$work/stdout" ] && { echo "FAIL info export format: printed $(head -c 200 "$work/stdout")"; failures=$((failures + 1)); }

# Several outputs are written as one: a bad --plot-pair or an output that cannot be written is
# found before the run, and none of the other outputs is left behind.
mkdir -p "$work/several"
expect "plot pair before the run" "--plot-pair: 'lHand,nose' is not a checked pair" -- "$check" "$model" --q "$zeros" --out "$work/several/c.csv" --pairs-out "$work/several/p.csv" --export-swept "$work/several/swept" --plot "$work/several/f.png" --plot-pair "lHand,nose"
expect "one output cannot be written" "several/missing/p.csv: cannot write the file: No such file or directory" -- "$check" "$model" --q "$zeros" --out "$work/several/c.csv" --pairs-out "$work/several/missing/p.csv"
expect "plot pair without plot" "--plot-pair requires --plot" -- "$check" "$model" --q "$zeros" --plot-pair "lHand,rHand"
if [ -n "$(find "$work/several" -type f)" ]; then
  echo "FAIL several outputs: left $(find "$work/several" -type f | head -3)"
  failures=$((failures + 1))
fi

# The summary and the decision are output too: lost on a full disk, they are an error.
if [ -c /dev/full ]; then
  cases=$((cases + 1))
  "$check" "$model" --q "$zeros" > /dev/full 2> "$work/stderr"
  code=$?
  if [ "$code" -ne 2 ] || ! grep -qF "ssch-check: standard output: cannot write: No space left on device" "$work/stderr"; then
    echo "FAIL stdout full: exit $code, $(head -c 300 "$work/stderr")"
    failures=$((failures + 1))
  fi
fi

# A subnormal number is a number (std::stod refused 1e-310 as "not a finite number").
cases=$((cases + 1))
if ! "$check" "$model" --q "1e-310,${zeros#0,}" --latency 1e-320 --quiet 2> "$work/stderr"; then
  echo "FAIL subnormal numbers: $(head -c 300 "$work/stderr")"
  failures=$((failures + 1))
fi

# And the good path: the whole pair table of one state, closest pair first.
cases=$((cases + 1))
if ! "$check" "$model" --q "$zeros" --mode plain --quiet --pairs-out "$work/pairs.csv" ||
   [ "$(head -1 "$work/pairs.csv")" != "body_a,body_b,lca_frame,swept_points_a,swept_points_b,distance_bound" ] ||
   [ "$(wc -l < "$work/pairs.csv")" -ne 282 ]; then
  echo "FAIL pair table"
  failures=$((failures + 1))
fi

echo "$((cases - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
