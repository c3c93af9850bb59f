// Camera content from an image file: grey values (Y) of width x height, resized if needed.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace zvp {

// Throws std::runtime_error naming the file when it cannot be read.
std::vector<uint8_t> load_luma(const std::string& path, unsigned width, unsigned height);

}  // namespace zvp
