#!/usr/bin/env python3
"""tools/user/rbpf-monitor's logic without a window or a network: its Monitor
over LCM's in-process memq:// provider, fed hand-made messages.

  monitor_test.py MONITOR

- A loop closure is drawn between its nodes where the latest PATH has them:
  after a later correction moves the path, the line moves with it; where the
  path is thinned, the nearest update kept; where the path is older than the
  closure (or carries no update numbers), the poses the closure was sent with.
- The status's health (verdict and reasons) reaches the status line, and the
  final line's wording; a status without health fields (types generated from
  older .lcm files) reads as no verdict, not a crash.
- Garbage and messages of another type (another rbpf-slam version's) on the
  STATUS and PATH channels are counted as rejected, and the status line says
  what may be wrong; nothing raises.
Exit 77 (skipped) without the lcm module or lcm-gen.
"""

import importlib.machinery
import importlib.util
import os
import sys
import types as pytypes

try:
    import lcm  # noqa: F401
except ImportError:
    print("SKIP: no lcm module (run tools/setup-venv.sh)")
    sys.exit(77)

MONITOR = sys.argv[1]
sys.path.insert(0, os.path.dirname(os.path.abspath(MONITOR)))  # lcm_types.py beside it
loader = importlib.machinery.SourceFileLoader("rbpf_monitor", MONITOR)
spec = importlib.util.spec_from_loader("rbpf_monitor", loader)
monitor = importlib.util.module_from_spec(spec)
loader.exec_module(monitor)
import lcm_types  # noqa: E402  (beside the monitor)
if lcm_types.find_lcm_gen() is None:
    print("SKIP: no lcm-gen")
    sys.exit(77)

failures = []


def check(what, ok):
    print("%s: %s" % ("ok" if ok else "FAIL", what))
    if not ok:
        failures.append(what)


types = monitor.load_types("", "monitor_test")


def path_msg(updates, xs, ys):
    p = types.path_t()
    p.utime = 1
    p.n = len(updates)
    p.x_m, p.y_m, p.update = list(xs), list(ys), list(updates)
    return p


def closure_msg(update, anchor, anchor_xy, after_xy, accepted=True):
    c = types.loop_closure_t()
    c.update, c.anchor_update = update, anchor
    c.anchor_x_m, c.anchor_y_m = anchor_xy
    c.after_x_m, c.after_y_m = after_xy
    c.accepted = accepted
    return c


# --- closure_segment on hand-made paths --------------------------------------

c = closure_msg(50, 10, (10.0, 0.0), (50.0, 0.0))
straight = path_msg(range(61), [float(u) for u in range(61)], [0.0] * 61)
check("a closure on the path it was found on: its own poses",
      monitor.closure_segment(c, straight) == (10.0, 0.0, 50.0, 0.0))
# A later correction lifted the path by 2 m from update 30 on: the node moves, the anchor does not.
lifted = path_msg(range(80), [float(u) for u in range(80)], [0.0 if u < 30 else 2.0 for u in range(80)])
check("after a later correction: both nodes where the path has them now",
      monitor.closure_segment(c, lifted) == (10.0, 0.0, 50.0, 2.0))
older = path_msg(range(41), [0.0] * 41, [5.0] * 41)
check("a path older than the closure: the poses it was sent with",
      monitor.closure_segment(c, older) == (10.0, 0.0, 50.0, 0.0))
thinned = path_msg([0, 4, 8, 12, 48, 52, 60], [0, 4, 8, 12, 48, 52, 60], [1, 1, 1, 1, 1, 1, 1])
check("a thinned path: the nearest update kept (10 -> 8 or 12, 50 -> 48 or 52)",
      monitor.closure_segment(c, thinned) in [(a, 1.0, b, 1.0) for a in (8.0, 12.0) for b in (48.0, 52.0)])
check("node_xy: an exact update", monitor.node_xy(thinned, 52) == (52.0, 1.0))
check("node_xy: between two kept updates, the nearer", monitor.node_xy(thinned, 59) == (60.0, 1.0))
check("node_xy: past the path's end", monitor.node_xy(thinned, 61) is None)
check("node_xy: no path", monitor.node_xy(None, 3) is None)
no_updates = pytypes.SimpleNamespace(n=3, x_m=[0.0, 1.0, 2.0], y_m=[0.0, 0.0, 0.0])
check("a path without update numbers (older types): the closure's own poses",
      monitor.closure_segment(c, no_updates) == (10.0, 0.0, 50.0, 0.0))
lying = path_msg([0, 1, 2], [0.0, 1.0], [0.0, 0.0, 0.0])
check("a path whose arrays disagree: not used", monitor.node_xy(lying, 1) is None)

# --- the Monitor over memq://, fed encoded messages --------------------------

mon = monitor.Monitor(types, "memq://", "RBPF_", 0.0, 1)
lc = mon.lc


def pump():
    while lc.handle_timeout(10) > 0:
        pass


def status_msg(health, reasons):
    s = types.slam_status_t()
    s.source = "test"
    s.update = 7
    s.health = health
    s.health_reasons = list(reasons)
    s.health_nreasons = len(reasons)
    return s


check("before any status: waiting", mon.status_line().startswith("waiting for rbpf-slam"))
lc.publish("RBPF_STATUS", b"junk")
lc.publish("RBPF_STATUS", straight.encode())  # another type on the channel: another version's status
lc.publish("RBPF_PATH", bytes(64))
pump()
check("garbage and foreign types are rejected, not raised", mon.rejected == 3 and mon.status is None)
check("the status line says messages were not understood", "3 messages not understood" in mon.status_line())

lc.publish("RBPF_STATUS", status_msg("ok", []).encode())
pump()
check("an ok status", mon.health() == ("ok", []) and "health: ok" in mon.status_line())

reasons = ["40 of 100 filter updates (40.0%) matched their scan at under half the typical score", "second"]
lc.publish("RBPF_STATUS", status_msg("lost", reasons).encode())
pump()
line = mon.status_line()
check("a lost status: the verdict and the first reason in the status line",
      "health: lost" in line and reasons[0] in line and "(+1 more)" in line)
check("... and both reasons kept", mon.health() == ("lost", reasons))

lc.publish("RBPF_LOOP_CLOSURE", c.encode())
lc.publish("RBPF_LOOP_CLOSURE", closure_msg(30, 5, (5.0, 0.0), (30.0, 0.0), accepted=False).encode())
lc.publish("RBPF_PATH", lifted.encode())
pump()
check("one accepted closure kept, one rejected counted", len(mon.closures) == 1 and mon.closures_rejected == 1)
check("the received closure is drawn on the received path",
      monitor.closure_segment(mon.closures[0], mon.path) == (10.0, 0.0, 50.0, 2.0))

old_status = pytypes.SimpleNamespace(update=1, particles=1, particles_requested=1, update_ms=0.0, mean_update_ms=0.0,
                                     neff=1.0, map_version=0, filter_bytes=0, rss_bytes=0, scans_received=0,
                                     scans_dropped=0, messages_rejected=0, scans_without_odometry=0,
                                     time_backwards=0, odometry_gaps=0, clock_jumps=0, time_offset_fitted=False,
                                     laser_time_offset_fit_s=0.0, finished=False)
mon.status = old_status
check("a status without health fields: no verdict, the line still drawn",
      mon.health() == ("", []) and "update 1" in mon.status_line() and "health" not in mon.status_line())

print("monitor_test: %d failed" % len(failures) if failures else "monitor_test: all passed")
sys.exit(1 if failures else 0)
