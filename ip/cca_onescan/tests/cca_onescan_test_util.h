// Shared helpers of the one-scan CCA tests: images, the OpenCV reference and a test rig.
#pragma once
#include <algorithm>
#include <cstdint>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "cca_onescan_core.h"
#include "cca_onescan_regs.h"
#include "cca_onescan_types.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {
namespace cca_test {

struct Image {
  unsigned w = 0, h = 0;
  std::vector<uint8_t> px;  // 0 / 255
  Image(unsigned width, unsigned height) : w(width), h(height), px(size_t(width) * height, 0) {}
  uint8_t& at(unsigned x, unsigned y) { return px[size_t(y) * w + x]; }
  void set(unsigned x, unsigned y) { at(x, y) = kCcaForeground; }
};

inline Image random_image(unsigned w, unsigned h, unsigned permille, uint32_t seed) {
  std::mt19937 rng(seed);
  Image im(w, h);
  for (auto& p : im.px) p = (rng() % 1000u) < permille ? kCcaForeground : kCcaBackground;
  return im;
}

inline Image from_ascii(const std::vector<const char*>& rows) {
  Image im(static_cast<unsigned>(std::string(rows[0]).size()), static_cast<unsigned>(rows.size()));
  for (unsigned y = 0; y < im.h; ++y)
    for (unsigned x = 0; x < im.w; ++x)
      if (rows[y][x] == '#') im.set(x, y);
  return im;
}

// A square spiral of stroke 1 and gap 1: one component whose arms meet in long merge chains.
inline Image spiral(unsigned w, unsigned h) {
  Image im(w, h);
  int x = 0, y = 0, dx = 1, dy = 0;
  int len[2] = {static_cast<int>(w) - 1, static_cast<int>(h) - 1};
  im.set(0, 0);
  for (int turn = 0;; ++turn) {
    int& l = len[turn & 1];
    if (l <= 0) break;
    for (int i = 0; i < l; ++i) {
      x += dx;
      y += dy;
      im.set(x, y);
    }
    if (turn >= 1) l -= 2;  // from the second arm on, each arm of a direction is 2 shorter
    int t = dx;
    dx = -dy;
    dy = t;
  }
  return im;
}

inline Image scale(const Image& s, unsigned f) {
  Image im(s.w * f, s.h * f);
  for (unsigned y = 0; y < im.h; ++y)
    for (unsigned x = 0; x < im.w; ++x) im.at(x, y) = s.px[size_t(y / f) * s.w + x / f];
  return im;
}

inline Image mirror(const Image& s) {
  Image im(s.w, s.h);
  for (unsigned y = 0; y < s.h; ++y)
    for (unsigned x = 0; x < s.w; ++x) im.at(s.w - 1 - x, y) = s.px[size_t(y) * s.w + x];
  return im;
}

// Teeth of width 1 every `pitch` columns, joined by a bar in the last row.
inline Image comb(unsigned w, unsigned h, unsigned pitch) {
  Image im(w, h);
  for (unsigned x = 0; x < w; x += pitch)
    for (unsigned y = 0; y < h; ++y) im.set(x, y);
  for (unsigned x = 0; x < w; ++x) im.set(x, h - 1);
  return im;
}

// Vertical bars every 2 columns, joined right to left one pair per row (the collision chain
// 4 -> 3 -> 2 -> 1 of Figure 4.4, as long as the number of bars).
inline Image chain(unsigned bars) {
  Image im(2 * bars - 1, bars + 1);
  for (unsigned b = 0; b < bars; ++b)
    for (unsigned y = 0; y < im.h; ++y) im.set(2 * b, y);
  for (unsigned r = 1; r < bars; ++r) im.set(2 * (bars - r) - 1, r);
  return im;
}

// OpenCV reference: components in OpenCV's label order (label field left 0).
inline std::vector<CcaComponent> opencv_components(const Image& im) {
  cv::Mat m(static_cast<int>(im.h), static_cast<int>(im.w), CV_8U,
            const_cast<uint8_t*>(im.px.data()));
  cv::Mat labels, stats, cents;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, cents, 4, CV_32S);
  std::vector<CcaComponent> out(static_cast<size_t>(n > 0 ? n - 1 : 0));
  for (int c = 1; c < n; ++c) {
    CcaComponent& k = out[c - 1];
    k.area = static_cast<uint32_t>(stats.at<int>(c, cv::CC_STAT_AREA));
    k.xmin = static_cast<uint16_t>(stats.at<int>(c, cv::CC_STAT_LEFT));
    k.ymin = static_cast<uint16_t>(stats.at<int>(c, cv::CC_STAT_TOP));
    k.xmax = static_cast<uint16_t>(k.xmin + stats.at<int>(c, cv::CC_STAT_WIDTH) - 1);
    k.ymax = static_cast<uint16_t>(k.ymin + stats.at<int>(c, cv::CC_STAT_HEIGHT) - 1);
  }
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (l == 0) continue;
      out[l - 1].sum_x += static_cast<uint64_t>(x);
      out[l - 1].sum_y += static_cast<uint64_t>(y);
    }
  return out;
}

inline std::vector<CcaComponent> without_labels(std::vector<CcaComponent> v) {
  for (auto& c : v) c.label = 0;
  return v;
}

inline std::vector<AxisBeat> to_beats(const Image& im) {
  std::vector<AxisBeat> beats(im.px.size());
  for (size_t i = 0; i < im.px.size(); ++i) {
    beats[i].data[0] = im.px[i];
    beats[i].keep = 1;
  }
  if (!beats.empty()) beats.back().last = true;
  return beats;
}

struct CoreRun {
  std::vector<CcaComponent> components;
  CcaSummary summary;
  bool got_trailer = false;
  uint64_t done_cycle = 0;     // cycle in which STATUS.DONE was set
  uint64_t trailer_cycle = 0;  // cycle in which the sink accepted the trailer
  std::vector<uint64_t> beat_cycles;
  // Core counters after the frame.
  uint64_t starve = 0, stall = 0, collisions = 0, merges = 0, overflow = 0;
  uint64_t pixel_errors = 0, tlast_errors = 0;
  // Registers after the frame.
  uint32_t status = 0, num_components = 0, num_labels = 0, overflow_count = 0;
};

inline CcaOneScanConfig config_for(const Image& im, unsigned n_labels = 4096) {
  CcaOneScanConfig c;
  c.max_width = c.width = im.w;
  c.max_height = c.height = im.h;
  c.n_labels = n_labels;
  return c;
}

// One frame through the core: source (one beat every src_k cycles) -> core -> sink (one beat
// every sink_k cycles). START is written before cycle 0.
inline CoreRun run_core(const CcaOneScanConfig& cfg, const std::vector<AxisBeat>& beats,
                        unsigned src_k = 1, unsigned sink_k = 1, unsigned out_depth = 2) {
  CycleEngine eng;
  AxisFifo& in = eng.make_fifo("s_axis", 1, 2);
  AxisFifo& out = eng.make_fifo("m_axis", kCcaRecordBytes, out_depth);
  CcaOneScanCore core(cfg, in, out);
  VectorSource src(in, beats, src_k);
  VectorSink sink(out, sink_k);
  eng.add(&src);
  eng.add(&core);
  eng.add(&sink);
  core.regs().write(cca_onescan_regs::kCtrl,
                    cca_onescan_regs::kCtrlStart | cca_onescan_regs::kCtrlIrqEn);
  CoreRun r;
  const uint64_t limit = 64 * (beats.size() + cfg.n_labels) * (src_k + sink_k) + 1000;
  while (eng.cycle() < limit) {
    eng.step();
    if (core.irq() && r.done_cycle == 0) r.done_cycle = eng.cycle() - 1;
    if (!sink.beats.empty() && sink.beats.back().last) break;
  }
  for (size_t i = 0; i < sink.beats.size(); ++i) {
    const AxisBeat& b = sink.beats[i];
    if (cca_is_summary(b)) {
      r.summary = cca_decode_summary(b);
      r.got_trailer = b.last;
      r.trailer_cycle = sink.cycles[i];
    } else {
      r.components.push_back(cca_decode_component(b));
    }
  }
  r.beat_cycles = sink.cycles;
  r.starve = core.starve_cycles;
  r.stall = core.stall_cycles;
  r.collisions = core.collisions;
  r.merges = core.merges;
  r.overflow = core.overflow_pixels;
  r.pixel_errors = core.pixel_errors;
  r.tlast_errors = core.tlast_errors;
  namespace regs = cca_onescan_regs;
  core.regs().read(regs::kStatus, r.status);
  core.regs().read(regs::kNumComponents, r.num_components);
  core.regs().read(regs::kNumLabels, r.num_labels);
  core.regs().read(regs::kOverflowCount, r.overflow_count);
  return r;
}

inline CoreRun run_core(const CcaOneScanConfig& cfg, const Image& im, unsigned src_k = 1,
                        unsigned sink_k = 1, unsigned out_depth = 2) {
  return run_core(cfg, to_beats(im), src_k, sink_k, out_depth);
}

}  // namespace cca_test
}  // namespace zvp
