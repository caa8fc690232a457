#!/usr/bin/env bash
# lcm-spy with rbpf-slam's message types: tools/user/lcm-spy.sh [--lcm-url=URL]
#
# Debian 12's /usr/bin/lcm-spy passes -Xincgc, which Java 17 refuses, and sets
# its own class path; this runs the same lcm.spy.Spy with the types jar
# (built by CMake into BUILD/lcmtypes/rbpf_lcmtypes.jar, installed into
# /usr/share/java) on the class path. With another lcm-spy (e.g. PyPI lcm's):
#   CLASSPATH=build/lcmtypes/rbpf_lcmtypes.jar lcm-spy
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
jar=${RBPF_LCMTYPES_JAR:-}
for cand in "$here/build/lcmtypes/rbpf_lcmtypes.jar" /usr/share/java/rbpf_lcmtypes.jar; do
  [ -z "$jar" ] && [ -f "$cand" ] && jar=$cand
done
[ -n "$jar" ] || { echo "lcm-spy.sh: no rbpf_lcmtypes.jar (build with liblcm-java and a JDK installed)" >&2; exit 1; }
cp=/usr/share/java/lcm.jar
[ -f /usr/share/java/jchart2d.jar ] && cp=$cp:/usr/share/java/jchart2d.jar
export CLASSPATH=$jar
exec java -Djava.net.preferIPv4Stack=true -Xmx256m -ea -cp "$cp:$jar" lcm.spy.Spy "$@"
