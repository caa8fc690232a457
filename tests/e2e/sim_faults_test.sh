#!/usr/bin/env bash
# One short simulated case per odometry fault, through the command line as a
# user runs it: `simulate` one lap of the office (150 s, seed 0) with the
# fault, `map` it at the defaults (N = 30, one thread), `eval` it against
# the simulator's relations. The case `reference` is the same lap without a
# fault (a ctest fixture every other case needs); each fault's error must
# stay within 1.5x the reference's plus 0.005 m (the robustness bound of the
# full matrix, tools/docs/results.py --robustness sim, measured here over one
# short lap, with a little room for one seed).
# Usage: sim_faults_test.sh PATH/TO/rbpf-slam WORKDIR CASE
#   CASE: reference, latency, turn-loss, slips, heading-bias, laser-offset, odom-none
set -u
bin=$1
work=$2
case=$3
. "$(dirname "$0")/check.sh"
duration=150
seed=0
ratio=1.5
slack_m=0.005

fault_options() {
  case $1 in
    reference) ;;
    latency) echo "--odom-latency -0.15" ;;  # the odometry runs ahead of the laser
    turn-loss) echo "--turn-loss-fraction 0.3" ;;
    slips) echo "--slip-rate 2 --slip-m 0.2" ;;
    heading-bias) echo "--odom-rot-bias 0.002" ;;
    laser-offset) echo "--laser-offset 0.2,0.05,0.03" ;;
    odom-none) echo "--odom none" ;;
    *) return 1 ;;
  esac
}
options=$(fault_options "$case") || { echo "FAIL: unknown case '$case'"; exit 1; }

# simulate + map + eval of one case into DIR; prints nothing, checks each step.
run_case() {
  local dir=$1
  rm -rf "$dir" && mkdir -p "$dir"
  # shellcheck disable=SC2086  # the options are words
  "$bin" simulate --out "$dir/office.clf" --duration $duration --seed $seed $options > "$dir/simulate.txt" 2>&1
  check "$case: simulate exits 0" test $? -eq 0
  local map_options=""
  [ "$case" = odom-none ] && map_options="--set scan_tracker=true"  # laser-only: the tracker is the odometry
  # shellcheck disable=SC2086
  "$bin" map "$dir/office.clf" --out "$dir/map" --seed $seed --threads 1 $map_options > "$dir/map.txt" 2>&1
  check "$case: map exits 0" test $? -eq 0
  check "$case: map wrote summary.json and trajectory.txt" test -s "$dir/map/summary.json" -a -s "$dir/map/trajectory.txt"
  "$bin" eval --relations "$dir/office.relations" "$dir/map/trajectory.txt" --json "$dir/eval.json" > "$dir/eval.txt" 2>&1
  check "$case: eval exits 0" test $? -eq 0
  cat "$dir/map.txt" "$dir/eval.txt"
}

# json FILE EXPRESSION: the value of a Python expression over the JSON object j.
json() { python3 -c "import json, sys; j = json.load(open(sys.argv[1])); print($2)" "$1"; }

if [ "$case" = reference ]; then
  run_case "$work/reference"
  err=$(json "$work/reference/eval.json" "f\"{j['trans_m']['mean']:.4f}\"")
  check "reference: every relation matched" \
    test "$(json "$work/reference/eval.json" "j['matched'] == j['relations'] > 50")" = True
  check "reference: the fault-free lap maps within 0.05 m ($err m)" \
    test "$(python3 -c "print($err <= 0.05)")" = True
  finish
  exit
fi

[ -s "$work/reference/eval.json" ] || { echo "FAIL: no $work/reference/eval.json (the sim_fault_reference fixture)"; exit 1; }
run_case "$tmp/$case"
check "$case: the fault changed the log" bash -c "! cmp -s '$tmp/$case/office.clf' '$work/reference/office.clf'"
check "$case: the ground truth did not change" cmp -s "$tmp/$case/office.gt.txt" "$work/reference/office.gt.txt"
check "$case: every relation matched" \
  test "$(json "$tmp/$case/eval.json" "j['matched'] == j['relations'] > 50")" = True
ref=$(json "$work/reference/eval.json" "f\"{j['trans_m']['mean']:.5f}\"")
err=$(json "$tmp/$case/eval.json" "f\"{j['trans_m']['mean']:.5f}\"")
# Without odometry the per-scan tracker is the odometry (laser-only): the
# bound of the full matrix is 2x the reference.
[ "$case" = odom-none ] && ratio=2.0
bound=$(python3 -c "print(f'{$ratio * $ref + $slack_m:.4f}')")
check "$case: error $err m within $ratio x the fault-free $ref m + $slack_m m ($bound m)" \
  test "$(python3 -c "print($err <= $bound)")" = True
finish
