// Reading and writing the image files of the scenarios (PNG through libpng, PGM/PPM directly),
// without an image-codec framework: OpenCV's imgcodecs loads about 140 shared libraries when a
// program starts. Decoding is quiet: libpng's messages are not printed, the caller reports a
// failure once, naming its key.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace zvp {

// An 8-bit image, rows of width * channels bytes, no padding; colour as B, G, R (OpenCV's order,
// so that a cv::Mat of CV_8UC3 can wrap it).
struct Image {
  unsigned width = 0, height = 0, channels = 0;
  std::vector<uint8_t> data;
  bool empty() const { return data.empty(); }
  const uint8_t* row(unsigned r) const { return &data[static_cast<size_t>(r) * width * channels]; }
};

enum class ImageLoad {
  kGrey,      // one channel: colour converted as cv::imread(IMREAD_GRAYSCALE) does
  kColour,    // three channels B, G, R: grey replicated (cv::imread(IMREAD_COLOR))
  kAsStored,  // one channel for a grey file, three for a colour one (alpha dropped)
};

// Decodes a PNG (any colour type; 16-bit samples keep their high byte, palette and 1/2/4-bit
// grey are expanded, alpha is dropped) or a PNM: P2/P5 (PGM), P3/P6 (PPM) with maxval 1..255
// (samples scaled to 0..255 when maxval < 255). An empty Image when the file cannot be opened or
// is not one of these (a JPEG, a 16-bit PNM, a truncated file ...).
Image read_image(const std::string& path, ImageLoad mode);

// Writes `img` (1 channel grey or 3 channels B, G, R) as an 8-bit PNG; false on failure.
bool write_png(const std::string& path, const Image& img);

}  // namespace zvp
