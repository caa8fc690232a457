#!/usr/bin/env bash
# A screenshot of the rbpf-monitor window, on a virtual X display (Xvfb), while
# `rbpf-slam map --publish` maps a log: tools/docs/monitor-screenshot.sh LOG OUT.png
# [rbpf-slam map options...]. Needs xvfb and x11-apps (xwd), and the tools'
# venv (tools/setup-venv.sh), whose matplotlib turns the X dump into a PNG.
set -euo pipefail
cd "$(dirname "$0")/../.."
log=${1:?usage: tools/docs/monitor-screenshot.sh LOG OUT.png [map options]}
out=${2:?usage: tools/docs/monitor-screenshot.sh LOG OUT.png [map options]}
shift 2
bin=${RBPF_SLAM:-build/src/app/rbpf-slam}
display=:$((50 + $$ % 40))
url="udpm://239.255.76.67:$((7800 + $$ % 100))?ttl=0"
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2> /dev/null; rm -rf "$tmp"' EXIT
Xvfb "$display" -screen 0 1000x900x24 > /dev/null 2>&1 &
sleep 1
DISPLAY=$display MPLBACKEND=TkAgg .venv/bin/python tools/user/rbpf-monitor --lcm-url "$url" > "$tmp/monitor.log" 2>&1 &
for _ in $(seq 50); do grep -q listening "$tmp/monitor.log" && break; sleep 0.2; done
"$bin" map "$log" --out "$tmp/out" --publish --lcm-url "$url" --quiet "$@"
sleep 3  # the monitor redraws twice a second
xwd -root -display "$display" -silent > "$tmp/screen.xwd"
.venv/bin/python - "$tmp/screen.xwd" "$out" <<'PY'
import struct, sys
import numpy as np
import matplotlib.pyplot as plt
data = open(sys.argv[1], "rb").read()
h = struct.unpack(">25I", data[:100])  # XWDFileHeader, CARD32 fields
header_size, depth, width, height, byte_order, bpp, bpl, ncolors = h[0], h[3], h[4], h[5], h[7], h[11], h[12], h[19]
if bpp != 32:
    sys.exit("xwd: expected 32 bits per pixel, got %d" % bpp)
start = header_size + 12 * ncolors
px = np.frombuffer(data, dtype="<u4" if byte_order == 0 else ">u4", count=height * bpl // 4, offset=start)
px = px.reshape(height, bpl // 4)[:, :width]
rgb = np.stack([(px >> 16) & 255, (px >> 8) & 255, px & 255], axis=-1).astype(np.uint8)
plt.imsave(sys.argv[2], rgb)
PY
echo "wrote $out"
cp "$tmp/out/summary.json" "${out%.png}.summary.json"
