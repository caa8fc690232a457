// Map files in the ROS map_server format: NAME.pgm + NAME.yaml, and NAME.png.
//
// Pixel values: occupied 0 (black), free 254 (white), unknown 205 (grey).
// A cell with value >= occupied_thresh*100 is occupied, <= free_thresh*100 is
// free, otherwise unknown. The PGM's top row is the map's highest y; the YAML
// origin is the world pose of the lower-left pixel.
#pragma once

#include <string>

#include "core/map/map_image.h"

namespace rbpf {

struct MapWriteOptions {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

// Writes DIR/NAME.pgm, DIR/NAME.yaml and DIR/NAME.png. Throws
// std::runtime_error naming the file that could not be written.
void write_map(const std::string& dir, const std::string& name, const MapImage& map,
               const MapWriteOptions& options = {});

}  // namespace rbpf
