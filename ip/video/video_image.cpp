#include "ip/video/video_image.h"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

#include "platform/sim/image_read.h"

namespace zvp {

std::vector<uint8_t> load_luma(const std::string& path, unsigned width, unsigned height) {
  Image img = read_image(path, ImageLoad::kGrey);
  if (img.empty()) throw std::runtime_error("'" + path + "' cannot be decoded as an image");
  cv::Mat m(int(img.height), int(img.width), CV_8UC1, img.data.data());
  if (m.cols != int(width) || m.rows != int(height))
    cv::resize(m, m, cv::Size(int(width), int(height)), 0, 0, cv::INTER_AREA);
  std::vector<uint8_t> y(size_t(width) * height);
  for (unsigned r = 0; r < height; ++r)
    for (unsigned c = 0; c < width; ++c) y[size_t(r) * width + c] = m.at<uint8_t>(int(r), int(c));
  return y;
}

}  // namespace zvp
