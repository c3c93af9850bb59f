// Video path of the thesis camera systems (Chapter 3 camera/display pipeline): an OV7670-like
// camera source, the video timing controller with the AXI4-Stream-to-video-out bridge, and a
// register stub of the AXI IIC controller that configures the camera. The camera and the
// display run in their own pixel clocks; they reach the PL clock through clock converters.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ip/video/video_regs.h"
#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"
#include "platform/sim/reg_bank.h"

namespace zvp {

class StatsRegistry;

struct CameraConfig {
  unsigned width = 640, height = 480;
  unsigned h_blank = 144;  // pixel clocks without data after each line (HREF low)
  unsigned v_blank = 20;   // blank lines (of width + h_blank clocks) after each frame
  unsigned frames = 0;     // frames to send, 0 = forever
  unsigned pattern = 0;    // synthetic content when no image is given (see README.md)
  void validate() const;
};

// Pixel-clock camera: one 16-bit YCbCr 4:2:2 beat per clock in the active area, Y in bits
// 7:0, Cb (even x) / Cr (odd x) in 15:8; TUSER[0] on the first pixel of a frame, TLAST on
// the last of each line. A camera cannot be stalled: a pixel the stream cannot take is lost.
class CameraCore final : public Tickable {
 public:
  // `luma`: width*height grey values (Y; chroma is 128) or empty for the synthetic pattern.
  CameraCore(const CameraConfig& cfg, AxisFifo* m_axis, std::vector<uint8_t> luma = {});
  void tick(uint64_t cycle) override;
  bool idle() const override { return cfg_.frames && frames_sent >= cfg_.frames; }

  // The 16-bit beat of pixel (x, y) of frame f as the camera sends it (the golden content).
  uint16_t pixel(unsigned f, unsigned x, unsigned y) const;

  uint64_t frames_sent = 0, pixels_sent = 0, pixels_lost = 0, frames_damaged = 0;
  uint64_t timing_clocks = 0;  // pixel clocks spent in frames (active area and blanking)
  std::vector<uint64_t> sof_cycles;  // cycle of the first pixel of each frame
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  CameraConfig cfg_;
  AxisFifo* out_;
  std::vector<uint8_t> luma_;
  unsigned x_ = 0, y_ = 0;  // position in the frame including blanking
  unsigned frame_ = 0;
  bool damaged_ = false;
};

struct VideoOutConfig {
  unsigned h_active = vga::kHActive, h_fp = vga::kHFp, h_sync = vga::kHSync, h_bp = vga::kHBp;
  unsigned v_active = vga::kVActive, v_fp = vga::kVFp, v_sync = vga::kVSync, v_bp = vga::kVBp;
  bool keep_last_frame = true;  // copy of the last displayed frame's Y values
  void validate() const;
  unsigned h_total() const { return h_active + h_fp + h_sync + h_bp; }
  unsigned v_total() const { return v_active + v_fp + v_sync + v_bp; }
};

// Video timing controller and AXI4-Stream to video out bridge in one pixel clock: the timing
// runs freely; the bridge locks on a beat with TUSER[0] at the first active pixel of a frame,
// and then needs one beat per active pixel. A pixel whose beat is not there is shown late
// (underflow): its line counts as late, and the bridge drops lock until the next frame
// start, discarding beats up to the next TUSER[0].
class VideoOutCore final : public Tickable {
 public:
  VideoOutCore(const VideoOutConfig& cfg, AxisFifo* s_axis);
  void tick(uint64_t cycle) override;

  bool hsync() const { return hsync_; }
  bool vsync() const { return vsync_; }
  bool active() const { return de_; }
  bool locked() const { return locked_; }
  const std::vector<uint8_t>& last_frame() const { return last_; }

  uint64_t frames_timed = 0, frames_shown = 0, frames_bad = 0, lines_shown = 0;
  uint64_t late_lines = 0, underflow_pixels = 0, discarded_beats = 0, eol_errors = 0;
  std::vector<uint64_t> frame_done_cycles;  // last pixel of each complete good frame
  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  VideoOutConfig cfg_;
  AxisFifo* in_;
  unsigned h_ = 0, v_ = 0;
  bool locked_ = false, frame_ok_ = false, line_late_ = false;
  bool hsync_ = false, vsync_ = false, de_ = false;
  std::vector<uint8_t> cur_, last_;
};

// AXI IIC (PG090) register file: answers every register with its reset value and stores
// writes, and does nothing on the bus (the camera model needs no configuration).
class AxiIicStub final : public Tickable {
 public:
  AxiIicStub();
  RegBank& regs() { return regs_; }
  void tick(uint64_t) override {}
  bool idle() const override { return true; }
  bool irq() const { return false; }

 private:
  RegBank regs_{"axi_iic"};
};

}  // namespace zvp
