// A minimal PNG encoder (8-bit grayscale, zlib from the system).
#pragma once

#include <cstdint>
#include <string>

namespace rbpf {

// `pixels` holds height rows of width bytes, top row first.
// Throws std::runtime_error naming the path if it cannot be written.
void write_png_gray8(const std::string& path, int width, int height, const uint8_t* pixels);

}  // namespace rbpf
