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

namespace rbpf {

struct SimulatorOptions {
  std::string world = "office";   // see world_names()
  uint64_t seed = 1;
  double duration_s = 300.0;      // ~5 minutes of driving
  double scan_rate_hz = 5.0;
  int beams = 180;                // over 180 degrees, like a SICK LMS in FLASER logs
  double sensor_range_m = 30.0;   // beyond this the laser returns no_return_m
  double no_return_m = 81.83;     // the value a no-return beam reads (as in the Intel log)
  double range_noise_m = 0.01;    // std of additive Gaussian range noise
  double speed_mps = 0.5;
  // Odometry noise (std per metre travelled / per radian turned).
  double odom_trans_noise = 0.03;     // m per m
  double odom_rot_per_trans = 0.02;   // rad per m
  double odom_rot_noise = 0.02;       // rad per rad
};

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
