#!/bin/sh
# bench_mpc_walking --summary reports a run's executed steps and whether they
# alternate, and names the step it cannot read. Usage: summary_steps.sh BENCH
set -e
bench="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

iterations='"mpc_iterations": [
  {"t": 0, "solve_time_s": 2.5, "eval_time_s": 0.2, "linear_solver_time_s": 2.0,
   "solver_iterations": 40, "status": "success", "used_fallback": false},
  {"t": 0.1, "solve_time_s": 0.5, "eval_time_s": 0.05, "linear_solver_time_s": 0.4,
   "solver_iterations": 10, "status": "acceptable", "used_fallback": false}]'

cat > "$dir/alternating.json" <<JSON
{$iterations, "steps": [
  {"foot": "left", "liftoff_time": 0.7, "touchdown_time": 1.3, "advance_m": 0.115},
  {"foot": "right", "liftoff_time": 2.7, "touchdown_time": 3.8, "advance_m": 0.234}]}
JSON
out=$("$bench" --summary "$dir/alternating.json")
echo "$out"
echo "$out" | grep -qx 'steps: 2, alternating: left 0.70-1.30 s +11.5 cm, right 2.70-3.80 s +23.4 cm'

cat > "$dir/same_foot.json" <<JSON
{$iterations, "steps": [
  {"foot": "left", "liftoff_time": 0.7, "touchdown_time": 1.3, "advance_m": 0.115},
  {"foot": "left", "liftoff_time": 2.7, "touchdown_time": 3.8, "advance_m": 0.1}]}
JSON
"$bench" --summary "$dir/same_foot.json" | grep -q '^steps: 2, not alternating:'

cat > "$dir/no_steps.json" <<JSON
{$iterations}
JSON
if "$bench" --summary "$dir/no_steps.json" | grep -q '^steps:'; then
  echo "a summary without steps got a steps line" >&2
  exit 1
fi

cat > "$dir/bad_step.json" <<JSON
{$iterations, "steps": [
  {"foot": "left", "liftoff_time": 0.7, "touchdown_time": 1.3, "advance_m": 0.115},
  {"foot": "right", "liftoff_time": 2.7, "touchdown_time": 3.8}]}
JSON
set +e
err=$("$bench" --summary "$dir/bad_step.json" 2>&1)
code=$?
set -e
test "$code" -eq 2
echo "$err" | grep -q 'bad_step.json: steps\[1\] lacks foot, liftoff_time, touchdown_time or advance_m'
