// The Middlebury images of the test data (tests/data/stereo) as 8-bit grey pixels, for tests.
#pragma once

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace zvp::test {

// Reads tests/data/stereo/<name> as grey; w and h receive its size.
inline std::vector<uint8_t> load_stereo_gray(const std::string& name, unsigned& w, unsigned& h) {
  const std::string path = std::string(ZVP_TEST_DATA) + "/stereo/" + name;
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + path);
  w = static_cast<unsigned>(m.cols), h = static_cast<unsigned>(m.rows);
  return std::vector<uint8_t>(m.data, m.data + m.total());
}

}  // namespace zvp::test
