#!/usr/bin/env bash
# Builds the libFuzzer targets (cmake --preset fuzz: clang, ASan + UBSan),
# builds their corpora and runs each target in turn, one process at a time:
#
#   tools/ci/fuzz.sh [--runs N] [--time S] [--no-build] [--report FILE] [TARGET...]
#
# Each target runs until N executions (default 1000000) or S seconds (default
# 1800), whichever comes first; the environment can set the same with
# RBPF_FUZZ_RUNS, RBPF_FUZZ_TIME, RBPF_FUZZ_REPORT, and the build's -j with
# RBPF_FUZZ_BUILD_JOBS (default 2). TARGET names are those of
# tests/fuzz/CMakeLists.txt (carmen_line, carmen_reader, ...); default: all.
#
# Corpus of a target: build-fuzz/corpus/TARGET/ (grown by libFuzzer, kept
# between runs, never committed), started from tests/fuzz/corpus/TARGET/ (the
# committed seeds), tests/fuzz/regressions/TARGET/ (the inputs of fixed
# findings) and, when $RBPF_DATASETS or ../shared/datasets holds the benchmark
# logs, lines and short runs of lines cut from them (CARMEN targets), plus
# board/*.json for board_profile.
#
# Prints per target: executions, time, exec/s, corpus size, coverage (libFuzzer
# "cov:" edges and "ft:" features) and findings, and writes the same as a
# markdown table (default build-fuzz/fuzz-report.md). A finding stops its
# target: the input is saved as build-fuzz/findings/TARGET/crash-* (or leak-,
# timeout-, oom-); fix the code, then move the input into
# tests/fuzz/regressions/TARGET/ so the ordinary ctest suite replays it
# (fuzz_replay_TARGET). Exit status 1 if any target had a finding.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD

runs=${RBPF_FUZZ_RUNS:-1000000}
max_time=${RBPF_FUZZ_TIME:-1800}
report=${RBPF_FUZZ_REPORT:-build-fuzz/fuzz-report.md}
build_jobs=${RBPF_FUZZ_BUILD_JOBS:-2}
build=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --time) max_time=$2; shift 2 ;;
    --report) report=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,27p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "tools/ci/fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all_targets=$(sed -n 's/^rbpf_add_fuzz_target(\([a-z0-9_]*\).*/\1/p' tests/fuzz/CMakeLists.txt)
[ ${#targets[@]} -gt 0 ] || read -r -a targets <<< "$(echo $all_targets)"
for t in "${targets[@]}"; do
  grep -qx "$t" <<< "$all_targets" || { echo "tools/ci/fuzz.sh: no target '$t' (targets: $(echo $all_targets))" >&2; exit 2; }
done

# --- build ---------------------------------------------------------------------
if [ "$build" = 1 ]; then
  command -v clang++ > /dev/null || { echo "tools/ci/fuzz.sh: clang++ is needed (apt-get install clang libclang-rt-dev)" >&2; exit 1; }
  cmake --preset fuzz > /dev/null
  cmake --build --preset fuzz -j "$build_jobs"
fi
bin=build-fuzz/tests/fuzz

# --- corpus ----------------------------------------------------------------------
datasets=${RBPF_DATASETS:-$root/../shared/datasets}
logs=()
for f in "$datasets"/*.clf.gz "$datasets"/*.clf; do [ -f "$f" ] && logs+=("$f"); done

# carmen_line: every 400th FLASER/ROBOTLASER1/ODOM line of each log, the first
# 5 of each kind, one line per file.
seed_lines() {
  local out=$1 log name
  for log in "${logs[@]}"; do
    name=$(basename "$log"); name=${name%%.*}
    zcat -f "$log" | awk -v dir="$out" -v name="$name" '
      $1 == "FLASER" || $1 == "ROBOTLASER1" || $1 == "ODOM" {
        n[$1]++
        if (n[$1] <= 5 || n[$1] % 400 == 0) { f = dir "/" name "-" tolower($1) "-" n[$1]; print > f; close(f) }
      }'
  done
}

# carmen_reader: runs of 6 lines from 8 places of each log, with the 4-byte
# header of carmen_reader_fuzz.cpp: plain, gzip, gzip cut short, plain strict.
seed_runs() {
  local out=$1 log name lines k start
  for log in "${logs[@]}"; do
    name=$(basename "$log"); name=${name%%.*}
    lines=$(zcat -f "$log" | wc -l)
    for k in 1 2 3 4 5 6 7 8; do
      start=$(( (lines - 6) * (k - 1) / 8 + 1 ))
      local run
      run=$(zcat -f "$log" | sed -n "${start},$((start + 5))p")
      printf '0   \n%s\n' "$run" > "$out/$name-$k-plain"
      printf '1   \n%s\n' "$run" > "$out/$name-$k-gzip"
      printf '2%s  \n%s\n' "$(printf "\\x$(printf %02x $((k * 29 + 7)))")" "$run" > "$out/$name-$k-gzip-cut"
      printf '4   \n%s\n' "$run" > "$out/$name-$k-strict"
    done
  done
}

corpus_for() {  # TARGET -> the working corpus directory, filled
  local t=$1 dir=build-fuzz/corpus/$1
  mkdir -p "$dir"
  if [ ${#logs[@]} -gt 0 ] && [ ! -e "$dir/.datasets-added" ]; then
    case "$t" in
      carmen_line) seed_lines "$dir" ;;
      carmen_reader) seed_runs "$dir" ;;
    esac
    touch "$dir/.datasets-added"
  fi
  [ "$t" = board_profile ] && cp board/*.json "$dir/"
  echo "$dir"
}

dict_for() {
  case "$1" in
    carmen_*) echo tests/fuzz/dict/carmen.dict ;;
    *) echo tests/fuzz/dict/json.dict ;;
  esac
}

max_len_for() {
  case "$1" in
    carmen_line) echo 8192 ;;
    carmen_reader) echo 16384 ;;
    *) echo 4096 ;;
  esac
}

# --- run -------------------------------------------------------------------------
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
git diff --quiet HEAD -- src tests 2>/dev/null || commit="$commit+local changes"
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
os=$(. /etc/os-release 2>/dev/null && echo "$PRETTY_NAME" || uname -sr)
clang_version=$(clang++ --version 2>/dev/null | head -1)
mkdir -p "$(dirname "$report")" build-fuzz/logs
{
  echo "| target | executions | time (s) | exec/s | corpus (inputs/bytes) | corpus dir (files) | cov | ft | findings |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---|"
} > "$report.rows"

echo "fuzzing ${targets[*]}: up to $runs executions or $max_time s each"
echo "machine: $cpu, $(nproc) cores, $os; $clang_version; commit $commit"
[ ${#logs[@]} -gt 0 ] && echo "dataset seeds from: ${logs[*]}" || echo "no benchmark logs in $datasets: committed seeds only"
found=0
for t in "${targets[@]}"; do
  exe=$bin/${t}_fuzz
  [ -x "$exe" ] || { echo "tools/ci/fuzz.sh: $exe is not built" >&2; exit 1; }
  dir=$(corpus_for "$t")
  findings=build-fuzz/findings/$t
  mkdir -p "$findings"
  log=build-fuzz/logs/$t.log
  echo "== $t: $(ls "$dir" | wc -l) corpus files, log $log"
  start=$(date +%s.%N)
  set +e
  # One process, one input at a time (what -jobs=1 runs, without the fork).
  "$exe" "$dir" "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" \
    -runs="$runs" -max_total_time="$max_time" -dict="$(dict_for "$t")" \
    -max_len="$(max_len_for "$t")" -timeout=60 -rss_limit_mb=4096 \
    -artifact_prefix="$findings/" -print_final_stats=1 > "$log" 2>&1
  rc=$?
  set -e
  end=$(date +%s.%N)
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  execs=$(sed -n 's/^stat::number_of_executed_units: //p' "$log" | tail -1)
  rate=$(awk -v n="${execs:-0}" -v s="$secs" 'BEGIN { printf("%.0f", (s > 0 ? n / s : 0)) }')
  status_line=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$status_line")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$status_line")
  corp=$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<< "$status_line")  # inputs kept / bytes
  files=$(find "$dir" -maxdepth 1 -type f ! -name '.*' | wc -l)
  if [ "$rc" -eq 0 ]; then
    result="none"
  else
    found=1
    art=$(grep -o "Test unit written to [^ ]*" "$log" | tail -1 | sed 's/Test unit written to //')
    kind=$(grep -m1 -oE "ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer): [a-z-]+|FUZZ_CHECK\([^)]*\)|runtime error: [^,]*|terminate called[^']*'[^']*'" "$log" | head -1)
    result="rc $rc: ${kind:-see $log} ${art:+($art)}"
  fi
  printf '   %s executions in %s s (%s exec/s), corpus %s (%s files in %s), cov %s, ft %s, findings: %s\n' \
    "${execs:-?}" "$secs" "$rate" "${corp:-?}" "$files" "$dir" "${cov:-?}" "${ft:-?}" "$result"
  echo "| $t | ${execs:-?} | $secs | $rate | ${corp:-?} | $files | ${cov:-?} | ${ft:-?} | $result |" >> "$report.rows"
done

{
  echo "# Fuzzing run"
  echo
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'); commit $commit; $cpu, $(nproc) cores, $os; $clang_version."
  echo "Limit per target: $runs executions or $max_time s; one process at a time."
  echo
  cat "$report.rows"
} > "$report"
rm -f "$report.rows"
echo "report: $report"
exit "$found"
