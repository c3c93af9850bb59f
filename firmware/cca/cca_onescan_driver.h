// Driver of the one-scan CCA (ip/cca_onescan, thesis section 4.5): frame size, start with the
// completion interrupt, status, counters. BSP calls of firmware/hal/xil_io.h only.
#pragma once
#include <cstdint>

#include "firmware/hal/xil_io.h"
#include "ip/cca_onescan/cca_onescan_regs.h"

namespace zvp {
namespace fw {

class CcaOneScanDriver {
 public:
  explicit CcaOneScanDriver(UINTPTR base) : base_(base) {}
  void set_size(uint32_t w, uint32_t h) {
    Xil_Out32(base_ + cca_onescan_regs::kWidth, w);
    Xil_Out32(base_ + cca_onescan_regs::kHeight, h);
  }
  void start(bool irq_en) {
    Xil_Out32(base_ + cca_onescan_regs::kCtrl,
              cca_onescan_regs::kCtrlStart | (irq_en ? cca_onescan_regs::kCtrlIrqEn : 0u));
  }
  uint32_t status() const { return Xil_In32(base_ + cca_onescan_regs::kStatus); }
  void clear(uint32_t bits) { Xil_Out32(base_ + cca_onescan_regs::kStatus, bits & cca_onescan_regs::kStatusW1c); }
  uint32_t reg(uint32_t off) const { return Xil_In32(base_ + off); }

 private:
  UINTPTR base_;
};

}  // namespace fw
}  // namespace zvp
