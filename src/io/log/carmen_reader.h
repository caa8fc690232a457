// CarmenReader: a stream of laser scans from a CARMEN log (plain or .gz).
//
// The log is read lazily, one line at a time, so memory does not grow with the
// log. Malformed lines are counted and described ("PATH:LINE: message"); by
// default they are skipped, with strict=true the first one throws CarmenError.
// A truncated .gz ends the stream: every scan read before the break is still
// delivered and stats().stream_error says where it broke.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/laser_scan.h"
#include "io/log/carmen_parser.h"

namespace rbpf {

class LineSource;

class CarmenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CarmenReaderOptions {
  bool strict = false;
  // Called once per malformed line with "PATH:LINE: message" (may be empty).
  std::function<void(const std::string&)> on_warning;
  // Called with every ODOM line, in file order, as next_scan() reads past it.
  std::function<void(const OdometryRecord&)> on_odometry;
};

struct CarmenReaderStats {
  size_t lines = 0;
  size_t laser_scans = 0;
  size_t odometry = 0;
  size_t ignored = 0;
  size_t malformed = 0;
  std::string stream_error;  // non-empty when the file ended abnormally
};

class CarmenReader {
 public:
  // Throws std::runtime_error if the file cannot be opened.
  explicit CarmenReader(const std::string& path, CarmenReaderOptions options = {});
  ~CarmenReader();

  // Fills `scan` with the next laser scan; returns false at the end of the log.
  // Throws CarmenError on a malformed line when options.strict is set.
  bool next_scan(LaserScan& scan);

  // The most recent ODOM line seen (timestamp 0 if none yet).
  const OdometryRecord& last_odometry() const { return last_odometry_; }
  const CarmenReaderStats& stats() const { return stats_; }
  double progress() const;  // fraction of the file consumed, 0..1

 private:
  std::unique_ptr<LineSource> source_;
  CarmenReaderOptions options_;
  CarmenReaderStats stats_;
  OdometryRecord last_odometry_;
  std::string line_;
};

}  // namespace rbpf
