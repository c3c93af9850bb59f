// Capture module of the stereo camera system (thesis Figure 3.5): takes the camera's 16-bit
// YCbCr 4:2:2 beats (Y in bits 7:0, Cb/Cr in 15:8) at the pixel clock and keeps the luma,
// one 8-bit beat per pixel, with TUSER[0] (start of frame) and TLAST (end of line) passed on.
// Also AxisLineFramer: marks TLAST on every `width`-th beat of a raster stream, the line
// side channel a VDMA S2MM needs from a core that only flags the end of the frame.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {

class StatsRegistry;

struct StereoCaptureConfig {
  unsigned width = 640, height = 480;  // expected active pixels per line / lines per frame
  void validate() const;               // throws std::invalid_argument naming the parameter
};

// One beat per cycle, no internal storage: a beat moves from s_axis (2 bytes) to m_axis
// (1 byte) in the cycle both sides allow it; a full m_axis holds the input (the camera
// loses pixels once its FIFO is full, see ip/video).
class StereoCaptureCore final : public Tickable {
 public:
  StereoCaptureCore(const StereoCaptureConfig& cfg, AxisFifo& s_axis, AxisFifo& m_axis);
  void tick(uint64_t cycle) override;
  bool idle() const override { return true; }  // stateless: only FIFO contents wake it

  // The golden transformation of one beat.
  static AxisBeat luma_beat(const AxisBeat& in);

  uint64_t beats = 0, frames = 0, lines = 0, stall_cycles = 0;
  uint64_t bad_lines = 0;   // lines whose length differs from width (pixels lost upstream)
  uint64_t bad_frames = 0;  // frames with a bad line or a line count other than height
  std::vector<uint64_t> frame_end_cycles;  // cycle of the last beat of each complete frame
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  StereoCaptureConfig cfg_;
  AxisFifo& in_;
  AxisFifo& out_;
  bool in_frame_ = false, frame_bad_ = false;
  unsigned x_ = 0, y_ = 0;
};

class AxisLineFramer final : public Tickable {
 public:
  AxisLineFramer(unsigned width, AxisFifo& s_axis, AxisFifo& m_axis);
  void tick(uint64_t cycle) override;
  bool idle() const override { return true; }
  uint64_t beats = 0;

 private:
  unsigned width_, x_ = 0;
  AxisFifo& in_;
  AxisFifo& out_;
};

}  // namespace zvp
