// ROS map_server files: NAME.pgm (P5), NAME.yaml, plus NAME.png.
#include "io/map_writer.h"

#include <charconv>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "io/file_output.h"
#include "io/png_writer.h"

namespace rbpf {

namespace {

constexpr uint8_t kOccupied = 0, kFree = 254, kUnknown = 205;

// Shortest text that reads back as the same double ("0.65", "0.196").
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Grey levels, top row (highest y, MapImage row height-1) first.
std::vector<uint8_t> to_pixels(const MapImage& map, const MapWriteOptions& options) {
  // A small tolerance so that e.g. 0.29 * 100 = 28.999999999999996 still means 29.
  constexpr double kEps = 1e-9;
  const double occupied = options.occupied_thresh * 100.0 - kEps;
  const double free = options.free_thresh * 100.0 + kEps;
  const size_t w = static_cast<size_t>(map.width), h = static_cast<size_t>(map.height);
  std::vector<uint8_t> pixels(w * h);
  for (size_t out_row = 0; out_row < h; ++out_row) {
    const int8_t* src = map.cells.data() + (h - 1 - out_row) * w;
    uint8_t* dst = pixels.data() + out_row * w;
    for (size_t col = 0; col < w; ++col) {
      const int v = src[col];
      dst[col] = v < 0 ? kUnknown : v >= occupied ? kOccupied : v <= free ? kFree : kUnknown;
    }
  }
  return pixels;
}

}  // namespace

void write_map(const std::string& dir, const std::string& name, const MapImage& map,
               const MapWriteOptions& options) {
  if (map.width <= 0 || map.height <= 0)
    throw std::invalid_argument("write_map: map " + name + " is empty (" + std::to_string(map.width) + "x" +
                                std::to_string(map.height) + ")");
  if (map.cells.size() != static_cast<size_t>(map.width) * static_cast<size_t>(map.height))
    throw std::invalid_argument("write_map: map " + name + " has " + std::to_string(map.cells.size()) +
                                " cells for " + std::to_string(map.width) + "x" + std::to_string(map.height));
  if (!(options.free_thresh >= 0.0 && options.free_thresh < options.occupied_thresh && options.occupied_thresh <= 1.0))
    throw std::invalid_argument("write_map: need 0 <= free_thresh < occupied_thresh <= 1");

  const std::filesystem::path base(dir.empty() ? "." : dir);
  std::error_code ec;
  std::filesystem::create_directories(base, ec);
  if (ec) throw std::runtime_error("cannot create directory " + base.string() + ": " + ec.message());

  const std::vector<uint8_t> pixels = to_pixels(map, options);

  std::string pgm = "P5\n" + std::to_string(map.width) + " " + std::to_string(map.height) + "\n255\n";
  pgm.append(reinterpret_cast<const char*>(pixels.data()), pixels.size());
  io_detail::write_whole_file((base / (name + ".pgm")).string(), pgm);

  std::string yaml = "image: " + name + ".pgm\n";
  io_detail::append_format(yaml, "resolution: %.6f\n", map.resolution_m);
  io_detail::append_format(yaml, "origin: [%.6f, %.6f, 0.000000]\n", map.origin_x_m, map.origin_y_m);
  yaml += "negate: 0\n";
  yaml += "occupied_thresh: " + shortest(options.occupied_thresh) + "\n";
  yaml += "free_thresh: " + shortest(options.free_thresh) + "\n";
  io_detail::write_whole_file((base / (name + ".yaml")).string(), yaml);

  write_png_gray8((base / (name + ".png")).string(), map.width, map.height, pixels.data());
}

}  // namespace rbpf
