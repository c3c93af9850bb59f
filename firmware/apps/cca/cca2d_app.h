// Firmware of cca2d (thesis sections 4.3-4.4): for each binary frame in DDR it starts the CCA,
// programs DMA0 (S2MM for the provisionally labeled frame, then MM2S for the binary frame) and
// waits for DMA0's S2MM interrupt; then, while the 2D table resolves the collisions, it runs
// its per-frame application code and programs DMA1 to stream the provisional frame through the
// Slice into the truly labeled frame (after the previous frame's DMA1 pass has completed), and
// polls STATUS until the CCA can take the next START. Outside the measured loop it reads the
// frames back and, for the last frame, the bounding box of every label it finds there (over
// GP0). Hardware only through the HAL, the drivers and the design's parameter table: the
// design's instances `dma0`, `dma1` and `cca` (XPAR_<INSTANCE>_BASEADDR,
// XPAR_FABRIC_<DMA>_S2MM_INTROUT_INTR).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/apps/cca/cca_app_common.h"
#include "firmware/cca/cca_2dtable_driver.h"

namespace zvp {
namespace fw {

struct Cca2dParams {
  std::string dma0 = "dma0", dma1 = "dma1", cca = "cca";  // the design's instances
  uint32_t width = 0, height = 0;
  bool complete = true;       // false: the labeling pass (DMA0) only
  double app_cycles = 0;      // CPU cycles of per-frame application code besides the MMIO
  FrameRegion bin{0x10000000}, prov{0x14000000}, tru{0x18000000};
  uint64_t stride = 0x00100000;  // bytes between two frames' buffers
};

struct Cca2dResult {
  // Per frame, seconds: START, DMA0 S2MM interrupt handled, DMA1 programmed, next START possible.
  std::vector<double> t_start, t_dma0_irq, t_dma1_prog, t_iter_end;
  std::vector<uint32_t> status;  // STATUS read at the end of each frame
  uint32_t dma_errors = 0;       // DMA error bits at the end
  std::vector<std::vector<uint8_t>> prov, tru;  // per frame, (label, pixel) per pixel
  // Last frame: the labels found in the truly labeled frame (first-appearance order) and the
  // Features Table's box of each (read only when the frame was labeled without overflow or
  // bad pixels).
  std::vector<uint32_t> box_labels;
  std::vector<Cca2dBox> boxes;
};

// phase(n): the application's phase for a waveform (1 labeling, 2 DMA1 programming, 3 waiting
// for the CCA, 4 draining DMA1, 0 done).
inline void cca2d_app(Hal& hal, const XParams& xp, const Cca2dParams& p,
                      const std::vector<std::vector<uint8_t>>& frames, Cca2dResult& r, const Progress& progress,
                      const std::function<void(int)>& phase) {
  const uint32_t px = p.width * p.height;
  const unsigned n = static_cast<unsigned>(frames.size());
  load_frames(hal, p.bin, p.stride, frames);
  AxiDmaDriver dma0, dma1;
  init_dma(dma0, xp, p.dma0);
  init_dma(dma1, xp, p.dma1);
  enable_s2mm_irq(dma0);
  enable_s2mm_irq(dma1);
  const unsigned irq_dma0 = xp.irq_line(p.dma0, "s2mm_introut");
  const unsigned irq_dma1 = xp.irq_line(p.dma1, "s2mm_introut");
  Cca2dDriver cca(static_cast<UINTPTR>(xp.base(p.cca)));
  bool dma1_pending = false;
  for (unsigned k = 0; k < n; ++k) {
    progress(frame_progress(k, n));
    const uint64_t bin = p.bin.at(k, p.stride), prov = p.prov.at(k, p.stride), tru = p.tru.at(k, p.stride);
    r.t_start.push_back(hal.now_s());
    phase(1);  // DMA0 pass: labeling
    cca.start(false);
    dma0.simple_transfer(prov, 2 * px, DmaDir::kFromDevice);
    dma0.simple_transfer(bin, px, DmaDir::kToDevice);
    hal.wait_irq(irq_dma0);
    dma0.intr_ack(axi_dma::kSrIrqAll, DmaDir::kFromDevice);
    r.t_dma0_irq.push_back(hal.now_s());
    phase(2);  // the PS programs DMA1 while the 2D table resolves the collisions
    if (p.app_cycles > 0) hal.wait_cycles(p.app_cycles);
    if (p.complete) {
      if (dma1_pending) {  // the previous frame's DMA1 pass must be over to reprogram DMA1
        hal.wait_irq(irq_dma1);
        dma1.intr_ack(axi_dma::kSrIrqAll, DmaDir::kFromDevice);
      }
      dma1.simple_transfer(tru, 2 * px, DmaDir::kFromDevice);
      dma1.simple_transfer(prov, 2 * px, DmaDir::kToDevice);
      dma1_pending = true;
    }
    r.t_dma1_prog.push_back(hal.now_s());
    phase(3);  // wait until the CCA can take the next START
    uint32_t st = cca.status();
    while (st & cca2d::kStatusBusy) st = cca.status();
    if (st & cca2d::kStatusEventMask) cca.clear(st);
    r.status.push_back(st);
    r.t_iter_end.push_back(hal.now_s());
  }
  phase(4);
  if (p.complete && dma1_pending) {
    hal.wait_irq(irq_dma1);
    dma1.intr_ack(axi_dma::kSrIrqAll, DmaDir::kFromDevice);
  }
  phase(0);
  r.dma_errors = (dma0.status(DmaDir::kFromDevice) | dma0.status(DmaDir::kToDevice) |
                  dma1.status(DmaDir::kFromDevice) | dma1.status(DmaDir::kToDevice)) &
                 (axi_dma::kSrDmaIntErr | axi_dma::kSrDmaSlvErr | axi_dma::kSrDmaDecErr);
  // Outside the measured loop: the frames, then the boxes of the last frame's labels.
  for (unsigned k = 0; k < n; ++k) {
    r.prov.emplace_back(2 * size_t(px));
    hal.read_ddr(p.prov.at(k, p.stride), r.prov.back().data(), 2 * size_t(px));
    r.tru.emplace_back(p.complete ? 2 * size_t(px) : 0);
    if (p.complete) hal.read_ddr(p.tru.at(k, p.stride), r.tru.back().data(), 2 * size_t(px));
  }
  if (!p.complete || n == 0 || (r.status.back() & (cca2d::kStatusOverflow | cca2d::kStatusBadPixel))) return;
  std::vector<bool> seen(256, false);
  const std::vector<uint8_t>& last = r.tru.back();
  for (size_t i = 0; i < px; ++i) {
    const uint8_t l = last[2 * i];  // (label, pixel): label 0 is a label of a foreground pixel too
    if (last[2 * i + 1] && !seen[l]) {
      seen[l] = true;
      r.box_labels.push_back(l);
    }
  }
  for (uint32_t l : r.box_labels) r.boxes.push_back(cca.box(l));
}

}  // namespace fw
}  // namespace zvp
