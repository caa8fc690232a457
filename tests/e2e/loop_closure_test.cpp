// The loop-closing back-end end to end, on the simulator's big-loop world: a
// 229 m ring of corridors with a bare 39 m stretch, driven once around and
// ~30 m on with odometry that over-reports distance by 10% and drifts
// 0.002 rad per metre. The particle filter alone comes back to the start hall
// metres off and draws it twice; with the back-end the loop closes.
#include <gtest/gtest.h>

#include "../io/io_test_util.h"
#include "core/slam_config.h"
#include "mapping_pipeline.h"
#include "sim/simulator.h"

namespace rbpf {
namespace {

struct BigLoop {
  test::TempDir dir;
  BigLoop() {
    SimulatorOptions sim;
    sim.world = "big-loop";
    sim.seed = 1;
    sim.duration_s = 520.0;  // back at the start at ~460 s
    sim.odom_scale_error = 0.1;
    sim.odom_rot_bias_per_m = 0.002;
    simulate(sim, log(), dir.file("L.gt.txt"), relations());
  }
  std::string log() const { return dir.file("L.clf"); }
  std::string relations() const { return dir.file("L.relations"); }
};

SlamConfig config(bool loop_closure, int threads) {
  SlamConfig c;
  c.particles = 10;  // the filter alone drifts the same with 10 or 30; 3x faster under qemu
  c.threads = threads;
  c.loop_closure = loop_closure;
  return c;
}

TEST(LoopClosure, TheBigLoopClosesOnlyWithTheBackEnd) {
  const BigLoop world;
  const test::PipelineResult off = test::map_and_evaluate(world.log(), world.relations(), config(false, 0));
  const test::PipelineResult on = test::map_and_evaluate(world.log(), world.relations(), config(true, 0));
  std::printf("big-loop: filter alone %.4f m, with the back-end %.4f m (%zu closures accepted, %zu corrections)\n",
              off.eval.trans_m.mean, on.eval.trans_m.mean, on.loops.accepted, on.loops.corrections);
  EXPECT_EQ(0u, off.loops.searches);
  // The filter alone draws the far hall twice, metres apart; the back-end
  // closes the loop and keeps the error near the filter's local one.
  EXPECT_GT(off.eval.trans_m.mean, 0.10);
  EXPECT_GT(off.eval.trans_m.mean, 2.0 * on.eval.trans_m.mean);
  EXPECT_LT(on.eval.trans_m.mean, 0.08);
  EXPECT_GE(on.loops.accepted, 1u);
  EXPECT_GE(on.loops.corrections, 1u);
  EXPECT_EQ(on.eval.matched, on.eval.relations);
}

TEST(LoopClosure, TheBackEndGivesTheSameResultForAnyThreadCount) {
  const BigLoop world;
  const test::PipelineResult one = test::map_and_evaluate(world.log(), world.relations(), config(true, 1));
  const test::PipelineResult three = test::map_and_evaluate(world.log(), world.relations(), config(true, 3));
  ASSERT_GE(one.loops.corrections, 1u);  // the back-end did change the path
  ASSERT_EQ(one.trajectory.size(), three.trajectory.size());
  for (size_t i = 0; i < one.trajectory.size(); ++i) {
    ASSERT_EQ(one.trajectory[i].pose.x, three.trajectory[i].pose.x) << "scan " << i;
    ASSERT_EQ(one.trajectory[i].pose.y, three.trajectory[i].pose.y) << "scan " << i;
    ASSERT_EQ(one.trajectory[i].pose.theta, three.trajectory[i].pose.theta) << "scan " << i;
  }
  EXPECT_EQ(one.loops.accepted, three.loops.accepted);
  EXPECT_EQ(one.loops.searches, three.loops.searches);
  EXPECT_EQ(one.map.cells, three.map.cells);
}

// Odometry that loses 20 degrees in the first fast turn (wheel slip): the
// filter's own proposal (motion noise at 0.5 rad updates, then the climb)
// takes it up on this world, before the local guard is due (it never searches
// here); the map must not bend. The raw odometry is off by the whole loss
// from that turn on.
TEST(LoopClosure, AFastTurnThatLosesTwentyDegreesStaysRight) {
  test::TempDir dir;
  SimulatorOptions sim;
  sim.seed = 1;
  sim.duration_s = 150.0;
  sim.turn_loss_deg = 20.0;
  simulate(sim, dir.file("t.clf"), dir.file("t.gt.txt"), dir.file("t.relations"));
  const test::PipelineResult r = test::map_and_evaluate(dir.file("t.clf"), dir.file("t.relations"), config(true, 0));
  EXPECT_LT(r.eval.trans_m.mean, 0.05);  // measured 0.026 (0.025 without the loss)
  EXPECT_LT(r.eval.rot_deg.mean, 1.5);
  EXPECT_EQ(0u, r.stats.guard_searches);
}

// Odometry that loses 60 degrees in the first fast turn: it under-reports the
// turn, so the angular update does not fire and the whole loss lands in one
// update (55 deg and 0.35 m on simulator seed 2), beyond any climb. The local
// guard (TrackingGuard) finds the best climb far below the typical score,
// searches ±0.5 m, ±57 deg around each particle's odometry prediction, and the
// map stays right; without it the map bends from that turn on. This is the
// filter's own defence, so the per-scan tracker (which matches every scan of
// the turn and leaves the filter no loss to find) is off here; the last test
// shows the tracker alone.
TEST(LoopClosure, AFastTurnThatLosesSixtyDegreesStaysRightOnlyWithTheLocalGuard) {
  for (uint64_t seed : {1, 2, 3}) {
    test::TempDir dir;
    SimulatorOptions sim;
    sim.seed = seed;
    sim.duration_s = 150.0;
    sim.turn_loss_deg = 60.0;
    simulate(sim, dir.file("t.clf"), dir.file("t.gt.txt"), dir.file("t.relations"));
    SlamConfig guarded = config(true, 1);
    guarded.scan_tracker = false;
    const test::PipelineResult on = test::map_and_evaluate(dir.file("t.clf"), dir.file("t.relations"), guarded);
    std::printf("60 deg loss, simulator seed %llu: with the guard %.4f m (%zu searches, %zu particle poses moved)\n",
                static_cast<unsigned long long>(seed), on.eval.trans_m.mean, on.stats.guard_searches,
                on.stats.guard_particles_moved);
    EXPECT_LT(on.eval.trans_m.mean, 0.05) << "seed " << seed;  // measured 0.030, 0.028, 0.029
    EXPECT_GE(on.stats.guard_lost, 1u);
    if (seed != 1) continue;
    SlamConfig no_guard = guarded;
    no_guard.tracking_guard = false;
    const test::PipelineResult off = test::map_and_evaluate(dir.file("t.clf"), dir.file("t.relations"), no_guard);
    std::printf("60 deg loss, simulator seed 1: without the guard %.4f m\n", off.eval.trans_m.mean);
    EXPECT_GT(off.eval.trans_m.mean, 0.1);  // measured 0.139 (seeds 2, 3: 0.155, 0.195)
    EXPECT_EQ(0u, off.stats.guard_searches);
    // The guard's searches run over particles in parallel: the same result on 3 threads.
    SlamConfig guarded_three = guarded;
    guarded_three.threads = 3;
    const test::PipelineResult three = test::map_and_evaluate(dir.file("t.clf"), dir.file("t.relations"), guarded_three);
    ASSERT_EQ(on.trajectory.size(), three.trajectory.size());
    for (size_t i = 0; i < on.trajectory.size(); ++i) {
      ASSERT_EQ(on.trajectory[i].pose.x, three.trajectory[i].pose.x) << "scan " << i;
      ASSERT_EQ(on.trajectory[i].pose.theta, three.trajectory[i].pose.theta) << "scan " << i;
    }
  }
}

// The same 60 degrees lost, with the per-scan tracker correcting the wheel
// odometry (tracker_corrects_odometry): each
// scan of the turn is matched as it comes, so every one brings back its own
// few degrees, within the climb's reach, and the filter never sees the loss:
// no guard search is needed, by the filter or by the tracker.
TEST(LoopClosure, AFastTurnThatLosesSixtyDegreesIsTakenBackScanByScanByTheTracker) {
  test::TempDir dir;
  SimulatorOptions sim;
  sim.seed = 1;
  sim.duration_s = 150.0;
  sim.turn_loss_deg = 60.0;
  simulate(sim, dir.file("t.clf"), dir.file("t.gt.txt"), dir.file("t.relations"));
  SlamConfig tracked = config(true, 1);
  tracked.tracking_guard = false;
  tracked.tracker_corrects_odometry = true;
  tracked.scan_tracker = true;
  const test::PipelineResult r = test::map_and_evaluate(dir.file("t.clf"), dir.file("t.relations"), tracked);
  std::printf("60 deg loss, simulator seed 1: the tracker without any guard %.4f m\n", r.eval.trans_m.mean);
  EXPECT_LT(r.eval.trans_m.mean, 0.05);  // without tracker or guard: > 0.1 (the test above)
  EXPECT_EQ(0u, r.stats.guard_searches);
}

}  // namespace
}  // namespace rbpf
