// Driver of the 2D-table CCA (ip/cca_2dtable, thesis section 4.3): start a frame, read and
// clear the status, read the per-frame counters and the bounding box of one label. Touches the
// hardware only through the BSP calls of firmware/hal/xil_io.h (MMIO over M_AXI_GP0).
#pragma once
#include <cstdint>

#include "firmware/hal/xil_io.h"
#include "ip/cca_2dtable/cca_2dtable_regs.h"

namespace zvp {
namespace fw {

struct Cca2dBox {
  uint32_t true_label = 0;
  uint16_t min_row = 0, max_row = 0, min_col = 0, max_col = 0;
};

class Cca2dDriver {
 public:
  explicit Cca2dDriver(UINTPTR base) : base_(base) {}
  uint32_t status() const { return Xil_In32(base_ + cca2d::kStatus); }
  bool busy() const { return (status() & cca2d::kStatusBusy) != 0; }
  // Clears the sticky event bits given (write 1 to clear).
  void clear(uint32_t events) { Xil_Out32(base_ + cca2d::kStatus, events & cca2d::kStatusEventMask); }
  void start(bool irq_en) {
    Xil_Out32(base_ + cca2d::kCtrl, cca2d::kCtrlStart | (irq_en ? cca2d::kCtrlIrqEn : 0u));
  }
  uint32_t reg(uint32_t off) const { return Xil_In32(base_ + off); }
  Cca2dBox box(uint32_t label) const {
    Xil_Out32(base_ + cca2d::kFeatSel, label);
    Cca2dBox b;
    b.true_label = Xil_In32(base_ + cca2d::kFeatTrue);
    const uint32_t mn = Xil_In32(base_ + cca2d::kFeatMin), mx = Xil_In32(base_ + cca2d::kFeatMax);
    b.min_col = static_cast<uint16_t>(mn & 0xFFFF), b.min_row = static_cast<uint16_t>(mn >> 16);
    b.max_col = static_cast<uint16_t>(mx & 0xFFFF), b.max_row = static_cast<uint16_t>(mx >> 16);
    return b;
  }

 private:
  UINTPTR base_;
};

}  // namespace fw
}  // namespace zvp
