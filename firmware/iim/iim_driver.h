// Driver of the integral-image accelerator (ip/iim, register map iim_regs.h), in the style of
// a Vivado HLS/standalone driver: set the frame size, enable the DONE interrupt, start, wait,
// acknowledge, read the status and the frame-cycle counter. Uses only firmware/hal/xil_io.h.
#pragma once
#include <cstdint>

#include "firmware/hal/xil_io.h"
#include "ip/iim/iim_regs.h"

namespace zvp {
namespace fw {

class IimDriver {
 public:
  explicit IimDriver(UINTPTR base = 0) : base_(base) {}
  void init(UINTPTR base) { base_ = base; }
  void set_size(uint32_t width, uint32_t height) {
    Xil_Out32(base_ + iim_regs::kWidth, width);
    Xil_Out32(base_ + iim_regs::kHeight, height);
  }
  void intr_enable(bool on) { Xil_Out32(base_ + iim_regs::kIer, on ? iim_regs::kIrqDone : 0u); }
  void intr_ack() { Xil_Out32(base_ + iim_regs::kIsr, iim_regs::kIrqDone); }
  void start() { Xil_Out32(base_ + iim_regs::kCtrl, iim_regs::kCtrlStart); }
  uint32_t ctrl() const { return Xil_In32(base_ + iim_regs::kCtrl); }
  bool done() const { return ctrl() & iim_regs::kCtrlDone; }
  bool idle() const { return ctrl() & iim_regs::kCtrlIdle; }
  uint32_t status() const { return Xil_In32(base_ + iim_regs::kStatus); }
  void clear_status(uint32_t bits) { Xil_Out32(base_ + iim_regs::kStatus, bits); }
  uint32_t frame_cycles() const { return Xil_In32(base_ + iim_regs::kFrameCycles); }
  uint32_t frame_count() const { return Xil_In32(base_ + iim_regs::kFrameCount); }
  uint32_t out_bits() const { return Xil_In32(base_ + iim_regs::kOutBits); }
  uint32_t overflow_count() const { return Xil_In32(base_ + iim_regs::kOvfCount); }

 private:
  UINTPTR base_;
};

}  // namespace fw
}  // namespace zvp
