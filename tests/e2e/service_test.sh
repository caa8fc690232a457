#!/usr/bin/env bash
# rbpf-slam.service and its settings (board/service/): the unit passes
# `systemd-analyze verify` (where systemd is installed) with no complaint, and
# the command line it runs, with live.conf's values, is one `live` accepts.
# Usage: service_test.sh PATH/TO/rbpf-slam SOURCE_DIR
set -u
bin=$1
src=$2
. "$(dirname "$0")/check.sh"
service=$src/board/service

check "the unit reads live.conf" grep -q '^EnvironmentFile=/etc/rbpf-slam/live.conf$' "$service/rbpf-slam.service"
check "the unit restarts live on failure" grep -q '^Restart=on-failure$' "$service/rbpf-slam.service"
check "the unit stops live with SIGTERM (it saves on it)" grep -q '^KillSignal=SIGTERM$' "$service/rbpf-slam.service"
check "live.conf saves periodically" grep -q '^RBPF_SAVE_EVERY=[1-9]' "$service/live.conf"

if command -v systemd-analyze > /dev/null 2>&1; then
  # The installed paths point at this build and this checkout.
  sed -e "s|/usr/bin/rbpf-slam|$(readlink -f "$bin")|" -e "s|/etc/rbpf-slam/|$service/|g" \
    "$service/rbpf-slam.service" > "$tmp/rbpf-slam.service"
  systemd-analyze verify "$tmp/rbpf-slam.service" > "$tmp/verify.out" 2>&1
  check "systemd-analyze verify accepts the unit" test $? -eq 0
  check "... without a warning" test ! -s "$tmp/verify.out"
  cat "$tmp/verify.out"
else
  echo "skip: systemd-analyze is not installed (apt-get install systemd); the unit is not verified"
fi

# ExecStart's command line with live.conf's values (as systemd expands them:
# ${NAME} one word, $NAME split at spaces), the output under $tmp, run until
# a second without a scan: it must get past the options to "no scans".
set -a
. "$service/live.conf"
set +a
RBPF_OUT=$tmp/out
execstart=$(sed -n 's|^ExecStart=/usr/bin/rbpf-slam ||p' "$service/rbpf-slam.service")
execstart=${execstart//\/etc\/rbpf-slam\//$service/}
eval "set -- $execstart"
RBPF_BOARD_DIR=$src/board "$bin" "$@" --idle-exit 1 --lcm-url 'udpm://239.255.76.67:7669?ttl=0' > "$tmp/live.out" 2>&1
check "live takes the unit's command line (it ends for want of scans, rc 1)" test $? -eq 1
check "... saying so, not rejecting an option" grep -q 'no usable laser scans' "$tmp/live.out"
cat "$tmp/live.out"

finish
