#include "ip/stereo_capture/stereo_capture_core.h"

#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

void StereoCaptureConfig::validate() const {
  if (width < 1 || width > 8192)
    throw std::invalid_argument("stereo_capture: width = " + std::to_string(width) +
                                ", accepted 1..8192");
  if (height < 1 || height > 8192)
    throw std::invalid_argument("stereo_capture: height = " + std::to_string(height) +
                                ", accepted 1..8192");
}

StereoCaptureCore::StereoCaptureCore(const StereoCaptureConfig& cfg, AxisFifo& s_axis,
                                     AxisFifo& m_axis)
    : cfg_(cfg), in_(s_axis), out_(m_axis) {
  cfg_.validate();
  if (in_.width_bytes() != 2)
    throw std::invalid_argument("stereo_capture: s_axis must be 16 bits (YCbCr 4:2:2), is " +
                                std::to_string(8 * in_.width_bytes()));
  if (out_.width_bytes() != 1)
    throw std::invalid_argument("stereo_capture: m_axis must be 8 bits (luma), is " +
                                std::to_string(8 * out_.width_bytes()));
}

AxisBeat StereoCaptureCore::luma_beat(const AxisBeat& in) {
  AxisBeat b;
  b.data[0] = in.data[0] & 0xFF;
  b.keep = 1;
  b.last = in.last;
  b.user = in.user & 1;
  b.id = in.id;
  b.dest = in.dest;
  return b;
}

void StereoCaptureCore::tick(uint64_t cycle) {
  if (!in_.can_pop()) return;
  if (!out_.can_push()) {
    ++stall_cycles;
    return;
  }
  AxisBeat b;
  in_.try_pop(b);
  out_.try_push(luma_beat(b));
  ++beats;
  if (b.user & 1) {
    // A new frame: the previous one ended without its last line.
    if (in_frame_) ++bad_frames;
    in_frame_ = true, frame_bad_ = false, x_ = 0, y_ = 0;
  }
  ++x_;
  if (b.last) {
    ++lines;
    if (x_ != cfg_.width) ++bad_lines, frame_bad_ = true;
    x_ = 0;
    if (in_frame_ && ++y_ == cfg_.height) {
      if (frame_bad_) ++bad_frames;
      else {
        ++frames;
        frame_end_cycles.push_back(cycle);
      }
      in_frame_ = false;
    }
  }
}

void StereoCaptureCore::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".beats", &beats, "beats", "luma pixels passed on");
  reg.counter(p + ".frames", &frames, "frames", "complete frames (height lines of width pixels)");
  reg.counter(p + ".lines", &lines, "lines", "lines (TLAST) seen");
  reg.counter(p + ".bad_lines", &bad_lines, "lines", "lines whose length is not width");
  reg.counter(p + ".bad_frames", &bad_frames, "frames", "frames with a bad or missing line");
  reg.counter(p + ".stall_cycles", &stall_cycles, "cycles", "a pixel waited for m_axis");
}

AxisLineFramer::AxisLineFramer(unsigned width, AxisFifo& s_axis, AxisFifo& m_axis)
    : width_(width), in_(s_axis), out_(m_axis) {
  if (width_ < 1) throw std::invalid_argument("axis_line_framer: width = 0, accepted >= 1");
}

void AxisLineFramer::tick(uint64_t) {
  if (!in_.can_pop() || !out_.can_push()) return;
  AxisBeat b;
  in_.try_pop(b);
  if (b.user & 1) x_ = 0;
  b.last = ++x_ == width_;
  if (b.last) x_ = 0;
  out_.try_push(b);
  ++beats;
}

}  // namespace zvp
