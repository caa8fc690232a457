// Byte sizes as people write them: "1GiB", "512MiB", "300MB", "1048576".
#pragma once

#include <cstdint>
#include <string>

namespace rbpf {

// Binary (KiB, MiB, GiB) and decimal (kB, MB, GB) units, "B" or none for
// bytes; a fractional number is allowed ("1.5GiB"). Throws
// std::invalid_argument naming the text when it is not a size.
uint64_t parse_byte_size(const std::string& text);

}  // namespace rbpf
