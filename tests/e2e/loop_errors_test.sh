#!/usr/bin/env bash
# tools/research/loop-errors.py on a hand-made trajectory and relations: the split of
# the mean error by loop can be worked out by hand.
# Usage: loop_errors_test.sh PATH/TO/tools/research/loop-errors.py
set -u
tool=$1
. "$(dirname "$0")/check.sh"
# Poses at t = 100, 101, 110 s; the robot believes it went 1 m, then 2 m more.
printf '100 0 0 0\n101 1 0 0\n110 3 0 0\n' > "$tmp/traj.txt"
# Truth: 1 m (error 0), 0 -> 10 s: 2 m (error 1), 1 -> 10 s: 1 m at 90 deg left
# (estimate 2 m ahead: error hypot(2 - 0, 0 - 1) = sqrt 5). A relation at 200 s
# has no pose within 0.5 s and is not matched.
cat > "$tmp/rel.txt" <<'REL'
100 101 1 0 0 0 0 0
100 110 2 0 0 0 0 0
101 110 0 1 0 0 0 1.5707963
150 200 1 0 0 0 0 0
REL
python3 "$tool" "$tmp/rel.txt" "$tmp/traj.txt" --loop L:0.5:5 > "$tmp/out.txt" 2>&1
check "exits 0" test $? -eq 0
cat "$tmp/out.txt"
# mean = (0 + 1 + sqrt 5) / 3 = 1.0787; L (starts before 0.5 s, ends after 5 s): 1/3;
# rest: (0 + sqrt 5) / 3 = 0.7454.
check "split by hand" grep -q '| 3 | 1.079 | 0.333 (1) | 0.745 (2) |' "$tmp/out.txt"
# --profile 5: loop L's one relation ends 10 s after the first pose: bin 10-15, error 1.
python3 "$tool" "$tmp/rel.txt" "$tmp/traj.txt" --loop L:0.5:5 --profile 5 > "$tmp/prof.txt" 2>&1
check "profile exits 0" test $? -eq 0
cat "$tmp/prof.txt"
check "profile by hand" grep -q '| 10-15 | 1 | 1.000 | 1.000 |' "$tmp/prof.txt"
check "profile keeps the split" grep -q '| 3 | 1.079 | 0.333 (1) | 0.745 (2) |' "$tmp/prof.txt"
python3 "$tool" "$tmp/rel.txt" "$tmp/traj.txt" --loop L:0.5:5 --profile 0 > /dev/null 2> "$tmp/err0.txt"
check "a zero bin fails" test $? -ne 0
check "... saying what it wants" grep -q 'positive bin width' "$tmp/err0.txt"
python3 "$tool" "$tmp/rel.txt" "$tmp/traj.txt" --loop bad > /dev/null 2> "$tmp/err.txt"
check "a malformed --loop fails" test $? -ne 0
check "... saying what it wants" grep -q 'NAME:LEAVE_S:RETURN_S' "$tmp/err.txt"
printf '100 0 0 zero\n' > "$tmp/badtraj.txt"
python3 "$tool" "$tmp/rel.txt" "$tmp/badtraj.txt" > /dev/null 2> "$tmp/err2.txt"
check "a malformed trajectory line fails, naming file and line" grep -q 'badtraj.txt:1:' "$tmp/err2.txt"
finish
