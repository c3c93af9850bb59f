// What the two CCA applications (cca1s_app.h, cca2d_app.h) share: the frame buffers in DDR
// (one stride per frame, the binary frames loaded before the measured loop) and bringing up
// an AXI DMA of the design and enabling its S2MM completion interrupt.
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/drivers/axi_dma_driver.h"
#include "platform/design/xparameters.h"
#include "platform/ps7/ps7_cpu.h"

namespace zvp {
namespace fw {

using Progress = std::function<void(const std::string&)>;

// Frame k's buffer of a region: base + k x stride.
struct FrameRegion {
  uint64_t base = 0;
  uint64_t at(unsigned k, uint64_t stride) const { return base + uint64_t(k) * stride; }
};

inline void load_frames(Hal& hal, FrameRegion r, uint64_t stride, const std::vector<std::vector<uint8_t>>& frames) {
  for (unsigned k = 0; k < frames.size(); ++k) hal.load_ddr(r.at(k, stride), frames[k].data(), frames[k].size());
}

// Resets the design's AXI DMA `inst`.
inline void init_dma(AxiDmaDriver& dma, const XParams& xp, const std::string& inst) {
  AxiDmaDevCfg c;
  c.base = static_cast<UINTPTR>(xp.base(inst));
  if (dma.init(c) != 0) throw std::runtime_error("DMA reset did not complete");
}
// Its S2MM completion and error interrupts.
inline void enable_s2mm_irq(AxiDmaDriver& dma) {
  dma.intr_enable(axi_dma::kCrIocIrqEn | axi_dma::kCrErrIrqEn, DmaDir::kFromDevice);
}

inline std::string frame_progress(unsigned k, unsigned n) {
  return "frame " + std::to_string(k + 1) + "/" + std::to_string(n);
}

}  // namespace fw
}  // namespace zvp
