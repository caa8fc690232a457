#include "core/map/occupancy_grid.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>

#include "core/map/scan_points.h"

namespace rbpf {

namespace {

// width * height, or std::bad_alloc where the product does not fit the
// address space (a 32-bit board's size_t wraps from 65536 x 65536 cells).
size_t cell_count(int width, int height) {
  const uint64_t n = static_cast<uint64_t>(std::max(width, 0)) * static_cast<uint64_t>(std::max(height, 0));
  if (n > std::numeric_limits<size_t>::max() / 8) throw std::bad_alloc();
  return static_cast<size_t>(n);
}

}  // namespace

OccupancyGrid::OccupancyGrid(double delta_m, int ix_min, int iy_min, int width, int height)
    : delta_m_(delta_m),
      ix_min_(ix_min),
      iy_min_(iy_min),
      width_(std::max(width, 0)),
      height_(std::max(height, 0)),
      cells_(cell_count(width, height)) {}

int OccupancyGrid::cell_of(double w) const {
  return static_cast<int>(std::floor(w / delta_m_ + 0.5));
}

void OccupancyGrid::add_ray(double x0, double y0, double x1, double y1, bool hit) {
  int x = cell_of(x0), y = cell_of(y0);
  const int xe = cell_of(x1), ye = cell_of(y1);
  const int dx = std::abs(xe - x), dy = -std::abs(ye - y);
  const int sx = x < xe ? 1 : -1, sy = y < ye ? 1 : -1;
  int err = dx + dy;
  while (x != xe || y != ye) {  // every cell before the end: free
    if (inside(x, y)) bump(cells_[index(x, y)].visits);
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
  if (hit && inside(xe, ye)) {
    Counts& c = cells_[index(xe, ye)];
    if (c.visits == UINT16_MAX) return;  // saturated: keep the ratio
    bump(c.hits);
    bump(c.visits);
  }
}

MapImage OccupancyGrid::to_image(double occupied_threshold) const {
  MapImage img;
  img.width = width_;
  img.height = height_;
  img.resolution_m = delta_m_;
  img.origin_x_m = (ix_min_ - 0.5) * delta_m_;
  img.origin_y_m = (iy_min_ - 0.5) * delta_m_;
  img.cells.resize(cells_.size());
  for (size_t i = 0; i < cells_.size(); ++i) {
    const Counts& c = cells_[i];
    if (c.visits == 0)
      img.cells[i] = -1;
    else
      img.cells[i] =
          static_cast<double>(c.hits) / c.visits > occupied_threshold ? int8_t{100} : int8_t{0};
  }
  return img;
}

namespace {

struct WorldRay {
  double x0, y0, x1, y1;
  bool hit;
};

}  // namespace

MapImage render_map(const std::vector<const TrajectoryNode*>& path, const SensorOptions& sensor,
                    const MapOptions& map_options) {
  std::vector<WorldRay> rays;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  bool any = false;
  auto extend = [&](double x, double y) {
    if (!any) {
      xmin = xmax = x;
      ymin = ymax = y;
      any = true;
    }
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  };
  size_t beams = 0;  // at most one ray each: reserved, so the rays are never copied to grow
  for (const TrajectoryNode* node : path)
    if (node->scan) beams += node->scan->ranges_m.size();
  rays.reserve(beams);
  for (const TrajectoryNode* node : path) {
    if (!node->scan) continue;
    const Pose2 lp = compose(node->pose, node->scan->laser_offset);
    extend(lp.x, lp.y);
    for (const Ray& r : make_rays(*node->scan, sensor)) {
      const double a = lp.theta + r.angle_rad;
      const double x1 = lp.x + r.range_m * std::cos(a), y1 = lp.y + r.range_m * std::sin(a);
      rays.push_back({lp.x, lp.y, x1, y1, r.hit});
      if (r.hit) extend(x1, y1);  // free space beyond the last obstacle is not mapped
    }
  }
  if (!any) return OccupancyGrid(map_options.delta_m, 0, 0, 0, 0).to_image(map_options.occupied_threshold);
  const double d = map_options.delta_m;
  const int ix0 = static_cast<int>(std::floor(xmin / d + 0.5)) - 1;
  const int iy0 = static_cast<int>(std::floor(ymin / d + 0.5)) - 1;
  const int ix1 = static_cast<int>(std::floor(xmax / d + 0.5)) + 1;
  const int iy1 = static_cast<int>(std::floor(ymax / d + 0.5)) + 1;
  OccupancyGrid grid(d, ix0, iy0, ix1 - ix0 + 1, iy1 - iy0 + 1);
  for (const WorldRay& r : rays) grid.add_ray(r.x0, r.y0, r.x1, r.y1, r.hit);
  return grid.to_image(map_options.occupied_threshold);
}

}  // namespace rbpf
