// MapOptions: the occupancy grid's cell and the output map's threshold, the
// only copy of their defaults (GMapping's delta and occupancy threshold).
#pragma once

namespace rbpf {

struct MapOptions {
  double delta_m = 0.05;             // cell size
  double occupied_threshold = 0.25;  // output map: hits/visits above is occupied
};

}  // namespace rbpf
