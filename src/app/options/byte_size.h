// Byte sizes as people write them: "1GiB", "512MiB", "300MB", "1048576".
#pragma once

#include <cstdint>
#include <string>

namespace rbpf {

// Binary (KiB, MiB, GiB) and decimal (kB, MB, GB) units, "B" or none for
// bytes; a fractional number is allowed ("1.5GiB") and rounds down. Throws
// std::invalid_argument naming the text when it is not a size, or when a
// non-zero size is under one byte (it would read as 0, "none").
uint64_t parse_byte_size(const std::string& text);

}  // namespace rbpf
