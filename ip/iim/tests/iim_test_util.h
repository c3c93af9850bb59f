// Test rig for IimCore: a VectorSource on s_axis, four VectorSinks on m_axis0..3, and the
// conversions between an image and the stream beats.
#pragma once
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "ip/iim/iim_core.h"
#include "ip/iim/iim_regs.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {
namespace iim_test {

// Beats as the AXIS combiner of the four VDMA channels delivers them: group k, column pair j;
// byte 2r / 2r+1 = A(4k+r, 2j) / A(4k+r, 2j+1); TLAST at the end of each row.
inline std::vector<AxisBeat> image_to_beats(const cv::Mat& img) {
  const int m = img.cols, n = img.rows;
  std::vector<AxisBeat> v;
  v.reserve(static_cast<size_t>(m / 2) * (n / 4));
  for (int k = 0; k < n / 4; ++k)
    for (int j = 0; j < m / 2; ++j) {
      AxisBeat b;
      uint64_t d = 0;
      for (int r = 0; r < 4; ++r) {
        d |= static_cast<uint64_t>(img.at<uint8_t>(4 * k + r, 2 * j)) << (16 * r);
        d |= static_cast<uint64_t>(img.at<uint8_t>(4 * k + r, 2 * j + 1)) << (16 * r + 8);
      }
      b.data[0] = d;
      b.keep = 0xFF;
      b.last = (j == m / 2 - 1);
      v.push_back(b);
    }
  return v;
}

inline cv::Mat random_image(int m, int n, unsigned seed) {
  cv::Mat img(n, m, CV_8U);
  std::mt19937 rng(seed);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < m; ++x) img.at<uint8_t>(y, x) = static_cast<uint8_t>(rng() & 0xFF);
  return img;
}

struct Rig {
  CycleEngine eng;
  AxisFifo* in = nullptr;
  std::array<AxisFifo*, 4> out{};
  std::unique_ptr<IimCore> core;
  std::unique_ptr<VectorSource> src;
  std::array<std::unique_ptr<VectorSink>, 4> sinks;
  uint64_t start_cycle = 0;

  // in_interval / out_interval: the source sends, the sinks accept, one beat every k cycles.
  Rig(const IimConfig& cfg, const cv::Mat& img, unsigned in_interval = 1, unsigned out_interval = 1,
      unsigned depth = 2) {
    in = &eng.make_fifo("s_axis", 8, depth);
    for (int r = 0; r < 4; ++r) out[r] = &eng.make_fifo("m_axis" + std::to_string(r), 8, depth);
    core = std::make_unique<IimCore>(cfg, *in, out);
    src = std::make_unique<VectorSource>(*in, image_to_beats(img), in_interval);
    const size_t per_stream = static_cast<size_t>(img.cols / 2) * (img.rows / 4);
    eng.add(src.get());
    eng.add(core.get());
    for (int r = 0; r < 4; ++r) {
      sinks[r] = std::make_unique<VectorSink>(*out[r], out_interval, per_stream);
      sinks[r]->beats.reserve(per_stream);
      sinks[r]->cycles.reserve(per_stream);
      eng.add(sinks[r].get());
    }
  }

  void start() {
    start_cycle = eng.cycle();
    core->regs().write(iim_regs::kCtrl, iim_regs::kCtrlStart);
  }
  // Starts a frame and runs until the core is done and the sinks hold every beat.
  void run(uint64_t max_cycles = 100000000) {
    start();
    eng.run_until([&] { return !core->busy() && all_collected(); }, max_cycles);
  }
  bool all_collected() const {
    for (const auto& s : sinks)
      if (!s->idle()) return false;
    return true;
  }

  // The IIM collected from the four streams (the 32-bit lanes), m x n.
  cv::Mat collected(int m, int n) const {
    cv::Mat iim(n, m, CV_32S, cv::Scalar(0));
    const int n2 = m / 2;
    for (int r = 0; r < 4; ++r) {
      const auto& beats = sinks[r]->beats;
      for (size_t i = 0; i < beats.size(); ++i) {
        const int k = static_cast<int>(i) / n2, j = static_cast<int>(i) % n2;
        const uint64_t d = beats[i].data[0];
        iim.at<int32_t>(4 * k + r, 2 * j) = static_cast<int32_t>(d & 0xFFFFFFFFu);
        iim.at<int32_t>(4 * k + r, 2 * j + 1) = static_cast<int32_t>(d >> 32);
      }
    }
    return iim;
  }
};

// cv::integral without its leading zero row and column.
inline cv::Mat reference_iim(const cv::Mat& img) {
  cv::Mat sum;
  cv::integral(img, sum, CV_32S);
  return sum(cv::Rect(1, 1, img.cols, img.rows)).clone();
}

inline size_t count_mismatches(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_NE);
  return static_cast<size_t>(cv::countNonZero(diff));
}

}  // namespace iim_test
}  // namespace zvp
