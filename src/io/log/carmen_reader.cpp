// CarmenReader: LineSource + parse_carmen_line, with bookkeeping.
#include "io/log/carmen_reader.h"

#include "io/log/line_source.h"

namespace rbpf {

CarmenReader::CarmenReader(const std::string& path, CarmenReaderOptions options)
    : source_(std::make_unique<LineSource>(path)), options_(std::move(options)) {}

CarmenReader::~CarmenReader() = default;

bool CarmenReader::next_scan(LaserScan& scan) {
  while (source_->next(line_)) {
    ++stats_.lines;
    OdometryRecord odom;
    const CarmenLine parsed =
        source_->last_line_too_long()
            ? CarmenLine{CarmenLineKind::Malformed, "line longer than 32 MiB, not read"}
            : parse_carmen_line(line_, scan, odom);
    switch (parsed.kind) {
      case CarmenLineKind::Laser:
        ++stats_.laser_scans;
        return true;
      case CarmenLineKind::Odometry:
        ++stats_.odometry;
        last_odometry_ = odom;
        if (options_.on_odometry) options_.on_odometry(odom);
        break;
      case CarmenLineKind::Ignored:
        ++stats_.ignored;
        break;
      case CarmenLineKind::Malformed: {
        ++stats_.malformed;
        const std::string message =
            source_->path() + ":" + std::to_string(source_->line_number()) + ": " + parsed.error;
        if (options_.on_warning) options_.on_warning(message);
        if (options_.strict) throw CarmenError(message);
        break;
      }
    }
  }
  // A broken stream ends the log like a normal end; the caller sees why in
  // stats().stream_error. This does not depend on options.strict.
  stats_.stream_error = source_->error();
  return false;
}

double CarmenReader::progress() const { return source_->progress(); }

}  // namespace rbpf
