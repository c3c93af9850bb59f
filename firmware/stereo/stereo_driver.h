// Drivers of the stereo system's PL cores (ip/stereo, ip/stereo_rect, ip/stereo_refine) in
// the style of the Vivado HLS generated drivers (XStereo_Start, XStereo_IsDone, ...). They touch
// the hardware only through the BSP calls of firmware/hal/xil_io.h.
#pragma once
#include <cstdint>

#include "firmware/hal/xil_io.h"
#include "ip/stereo/stereo_regs.h"
#include "ip/stereo_rect/stereo_rect_regs.h"

namespace zvp {
namespace fw {

// Disparity computation block.
class StereoDriver {
 public:
  explicit StereoDriver(UINTPTR base = 0) : base_(base) {}
  void set_base(UINTPTR b) { base_ = b; }
  // Frame geometry and disparity range of the next frames; returns the CONFIG word.
  uint32_t configure(unsigned width, unsigned height, unsigned dmin, unsigned dmax) {
    Xil_Out32(base_ + stereo_regs::kWidth, width);
    Xil_Out32(base_ + stereo_regs::kHeight, height);
    Xil_Out32(base_ + stereo_regs::kDmin, dmin);
    Xil_Out32(base_ + stereo_regs::kDmax, dmax);
    return Xil_In32(base_ + stereo_regs::kConfig);
  }
  void intr_enable(bool on) { Xil_Out32(base_ + stereo_regs::kIer, on ? stereo_regs::kIerFrameDone : 0); }
  void intr_ack() { Xil_Out32(base_ + stereo_regs::kStatus, stereo_regs::kStatusFrameDone); }
  void start(bool auto_restart = false) {
    Xil_Out32(base_ + stereo_regs::kCtrl,
              stereo_regs::kCtrlStart | (auto_restart ? stereo_regs::kCtrlAutoRestart : 0));
  }
  bool is_done() const { return Xil_In32(base_ + stereo_regs::kCtrl) & stereo_regs::kCtrlDone; }
  bool is_idle() const { return Xil_In32(base_ + stereo_regs::kCtrl) & stereo_regs::kCtrlIdle; }
  bool cfg_error() const { return Xil_In32(base_ + stereo_regs::kStatus) & stereo_regs::kStatusCfgError; }
  uint32_t frame_cycles() const { return Xil_In32(base_ + stereo_regs::kFrameCycles); }

 private:
  UINTPTR base_;
};

// Hardware rectification / refinement cores (same control map).
class StereoPpDriver {
 public:
  explicit StereoPpDriver(UINTPTR base = 0) : base_(base) {}
  void set_base(UINTPTR b) { base_ = b; }
  void start(bool auto_restart) {
    Xil_Out32(base_ + stereo_pp_regs::kCtrl,
              stereo_pp_regs::kCtrlStart | (auto_restart ? stereo_pp_regs::kCtrlAutoRestart : 0));
  }
  uint32_t frames() const { return Xil_In32(base_ + stereo_pp_regs::kFrames); }
  unsigned width() const { return Xil_In32(base_ + stereo_pp_regs::kWidth); }
  unsigned height() const { return Xil_In32(base_ + stereo_pp_regs::kHeight); }

 private:
  UINTPTR base_;
};

}  // namespace fw
}  // namespace zvp
