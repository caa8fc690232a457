// The built-in simulator: a robot drives a loop through a floor plan and
// records a CARMEN log (FLASER lines with noisy odometry and noisy ranges),
// its exact ground-truth trajectory, and a Kümmerle-style relations file.
//
// Deterministic: the same options give byte-identical files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/pose.h"

namespace rbpf {

struct SimulatorOptions {
  std::string world = "office";   // see world_names()
  uint64_t seed = 1;
  double duration_s = 300.0;      // ~5 minutes of driving
  double scan_rate_hz = 5.0;
  int beams = 180;                // over fov_deg
  // The laser's field of view, centred ahead: 180 writes FLASER lines (the
  // CARMEN convention, like a SICK LMS); anything else in (0, 360] writes
  // ROBOTLASER1 lines, beams from -fov/2 every fov/(beams - 1), or for 360
  // every 360/beams from -180 (the last beam short of the first).
  double fov_deg = 180.0;
  double sensor_range_m = 30.0;   // beyond this the laser returns no_return_m
  double no_return_m = 81.83;     // the value a no-return beam reads (as in the Intel log)
  double range_noise_m = 0.01;    // std of additive Gaussian range noise
  double speed_mps = 0.5;
  // Odometry noise (std per metre travelled / per radian turned).
  double odom_trans_noise = 0.03;     // m per m
  double odom_rot_per_trans = 0.02;   // rad per m
  double odom_rot_noise = 0.02;       // rad per rad
  // Systematic odometry errors (see simulator.cpp); all 0: none. They change
  // only the odometry, never the truth, the ranges or the random numbers.
  double odom_rot_bias_per_m = 0.0;   // rad of heading drift per metre driven, in [-0.1, 0.1]
  double odom_scale_error = 0.0;      // reports (1 + e) x the true distance, e in [-0.5, 0.5]
  // Wheel slip in the run's first fast turn: the first stretch of internal
  // steps whose true turn rate is >= turn_loss_min_rate (rad/s) under-reports
  // its rotation so that the odometry loses turn_loss_deg (in [0, 180]) over
  // it, at most the stretch's own rotation. Later turns are exact. If no step
  // of the run turns that fast (the robot turns at most 0.6 rad/s, reached at
  // the 90-degree corners of every built-in world), nothing is lost.
  double turn_loss_deg = 0.0;
  double turn_loss_min_rate = 0.5;    // rad/s, > 0
  // A separate odometry stream, as a robot's driver publishes it: ODOM lines
  // at odom_rate_hz (0: none, the log holds the FLASER lines only), the first
  // at odom_phase_s (in [0, 1 / rate)) after a whole number of periods before
  // the first scan, at exact times. Each is the odometry the scans carry,
  // interpolated at its time between the 50 Hz integration steps; the stream
  // starts 0.1 s before the first scan (the robot at rest) and ends one scan
  // interval after the last. It changes nothing else in the log.
  double odom_rate_hz = 0.0;
  double odom_phase_s = 0.007;

  // Faults of real odometry (all off by default; see simulator.cpp). None of
  // them changes the ground truth, the ranges or the odometry noise drawn;
  // the random ones draw from streams of their own.
  //
  // Laser-odometry latency, in [-1, 1] s: every odometry pose written (each
  // scan's, and each ODOM line's) is the odometry of S seconds before its
  // time stamp (S > 0: the odometry lags the laser) or -S seconds after it
  // (S < 0: it runs ahead, as in a log whose odometry runs ~0.1 s ahead of
  // the laser: S = -0.1). Before the first scan the odometry is at rest;
  // after the last the robot drives on, so a late pose exists. A run with
  // latency S is corrected by laser_time_offset_s = S (scan_pairing.h).
  double odom_latency_s = 0.0;
  // Under-reported fast turns, every one: each maximal stretch of internal
  // steps whose true turn rate is >= turn_loss_min_rate reports 1 - f of its
  // rotation, f drawn per stretch uniformly in (0, turn_loss_fraction],
  // turn_loss_fraction in [0, 0.9]. With turn_loss_deg the run's first fast
  // turn loses both (the two factors multiply).
  double turn_loss_fraction = 0.0;
  // Slip episodes: at random times (the gap before each, from the end of the
  // one before, exponential of mean 60 / slip_rate_per_min s; the rate in
  // [0, 60] per minute, 0: none) the odometry reports, over
  // kSlipDuration_s, slip_m (in (0, 5] m) of forward motion more (wheels
  // spinning: motion the robot did not make) or less (motion it made that
  // the wheels missed), the sign random per episode. Episodes never overlap.
  double slip_rate_per_min = 0.0;
  double slip_m = 0.2;
  // "wheel": the odometry above; "none": every odometry pose written is the
  // first pose (a robot without wheel odometry), the faults above unused.
  std::string odometry = "wheel";
  // The laser's mounting pose in the robot frame (|x|, |y| <= 2 m, |theta| <=
  // pi): rays are cast from truth ⊕ laser_offset and the laser pose written
  // is odometry ⊕ laser_offset; the ground truth stays the robot's pose.
  Pose2 laser_offset;
};

// Length of one slip episode (SimulatorOptions::slip_rate_per_min).
constexpr double kSlipDuration_s = 0.5;

// The names SimulatorOptions::odometry accepts.
std::vector<std::string> odometry_mode_names();

struct SimulationSummary {
  size_t scans = 0;
  size_t relations = 0;
  double duration_s = 0.0;
  double path_length_m = 0.0;
};

std::vector<std::string> world_names();

// Writes the log, the ground truth ("timestamp x y theta" per scan, see
// trajectory_io.h) and the relations. Throws std::invalid_argument for an
// unknown world or bad option, std::runtime_error if a file cannot be written.
SimulationSummary simulate(const SimulatorOptions& options, const std::string& log_path,
                           const std::string& ground_truth_path,
                           const std::string& relations_path);

}  // namespace rbpf
