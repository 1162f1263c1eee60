#!/usr/bin/env bash
# Bad input to ssch-check and ssch-info: every case must exit with code 2, print exactly one line
# on stderr that names the problem, and leave no output file behind. Last, one good run writes
# the pair table.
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

csv "$header" "0,$zeros"
expect "missing model" "cannot open the file" -- "$check" "$work/none.json" --q "$zeros"
echo '{"format": "ssch-model", "version": 2}' > "$work/v2.json"
expect "model version 2" "/version: expected version 1" -- "$check" "$work/v2.json" --q "$zeros"
expect "q arity" "--q: expected 19 values" -- "$check" "$model" --q "0,0"
expect "q NaN" "is not a finite number" -- "$check" "$model" --q "nan,${zeros#0,}"
expect "qd arity" "--qd: expected 19 values" -- "$check" "$model" --q "$zeros" --qd "1"
expect "no input" "give the state with --q" -- "$check" "$model"
expect "bad mode" "--mode" -- "$check" "$model" --q "$zeros" --mode fast
expect "negative latency" "--latency" -- "$check" "$model" --q "$zeros" --latency -1

csv ""
expect "empty csv" "the file is empty" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header"
expect "no samples" "no samples" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "${header/,neck1/}" "0,${zeros#0,}"
expect "missing column" "no column for joint 'neck1'" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header,elbow9" "0,$zeros,0"
expect "unknown joint" "'elbow9' is not an independent joint" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header,torso2" "0,$zeros,0"
expect "mimic column" "'torso2' is not an independent joint" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header" "0,$zeros" "0.01,${zeros/0/nan}"
expect "NaN" "traj.csv:3: column 'torso0': expected a finite number" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header" "0,$zeros" "0.01,$zeros,0"
expect "row too wide" "traj.csv:3: expected 20 values, got 21" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header" "0,${zeros#0,}"
expect "row too short" "traj.csv:2: expected 20 values, got 19" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header" "0.02,$zeros" "0.01,$zeros"
expect "time not increasing" "does not increase" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "time,${header#t,}" "0,$zeros"
expect "first column" "the first column must be 't'" -- "$check" "$model" --trajectory "$work/traj.csv" --out "$work/out.csv"
csv "$header" "0,$zeros"
expect "plot pair" "--plot-pair" -- "$check" "$model" --trajectory "$work/traj.csv" --plot "$work/out.csv" --plot-pair "lHand,nose"
expect "info unknown body" "--with: the model has no body 'nose'" -- "$info" "$model" --with nose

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
