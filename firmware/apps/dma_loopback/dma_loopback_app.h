// Firmware of dma_loopback: fills a source buffer, then copies it with the AXI DMA (MM2S into
// the loopback stream, S2MM back to DDR) a number of times, each copy timed with the PS
// global timer from the start of both channels to the S2MM completion (its interrupt, or the
// Idle bit when polling), and finally compares the destination with the source.
// Hardware only through the HAL, the driver and the design's parameter table: the DMA is the
// design's instance `dma` (XPAR_<DMA>_BASEADDR; interrupts XPAR_FABRIC_<DMA>_*_INTROUT_INTR).
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/drivers/axi_dma_driver.h"
#include "firmware/hal/xil_io.h"
#include "platform/design/xparameters.h"
#include "platform/ps7/ps7_cpu.h"

namespace zvp {
namespace fw {

struct LoopbackParams {
  std::string dma = "dma0";  // the design instance
  uint64_t src = 0, dst = 0;
  uint32_t bytes = 0;
  unsigned transfers = 1;
  bool use_irq = true;
};

struct LoopbackResult {
  std::vector<double> latency_us;  // per transfer
  uint64_t mismatches = 0;         // destination bytes that differ (+ wrong lengths)
};

inline void dma_loopback_app(Hal& hal, const XParams& xp, const LoopbackParams& p, LoopbackResult& r,
                             const std::function<void(const std::string&)>& progress) {
  std::vector<uint8_t> src(p.bytes);
  for (uint32_t i = 0; i < p.bytes; ++i) src[i] = static_cast<uint8_t>((i * 2654435761u) >> 13);
  hal.load_ddr(p.src, src.data(), p.bytes);
  AxiDmaDriver dma;
  AxiDmaDevCfg cfg;
  cfg.base = static_cast<UINTPTR>(xp.base(p.dma));
  const unsigned irq_mm2s = xp.irq_line(p.dma, "mm2s_introut");
  const unsigned irq_s2mm = xp.irq_line(p.dma, "s2mm_introut");
  if (dma.init(cfg) != 0) throw std::runtime_error("DMA reset did not complete");
  if (p.use_irq) {
    dma.intr_enable(axi_dma::kCrIocIrqEn | axi_dma::kCrErrIrqEn, DmaDir::kFromDevice);
    dma.intr_enable(axi_dma::kCrErrIrqEn, DmaDir::kToDevice);
  }
  // An error halts its channel; the copy cannot complete then.
  auto check = [&](DmaDir d, uint32_t sr) {
    if (sr & axi_dma::kSrErrAll)
      throw std::runtime_error("DMA error, transfer stopped: " + dma_error_text(d, sr));
  };
  uint64_t length_errors = 0;
  for (unsigned t = 0; t < p.transfers; ++t) {
    progress("transfer " + std::to_string(t + 1) + "/" + std::to_string(p.transfers));
    hal.phase_begin("transfer " + std::to_string(t + 1));
    Xil_DCacheFlushRange(static_cast<INTPTR>(p.src), p.bytes);
    XTime t0, t1;
    XTime_GetTime(&t0);
    dma.simple_transfer(p.dst, p.bytes, DmaDir::kFromDevice);
    dma.simple_transfer(p.src, p.bytes, DmaDir::kToDevice);
    if (p.use_irq) {
      // S2MM completion or error, or an MM2S error.
      hal.wait_irq_any(static_cast<uint16_t>((1u << irq_mm2s) | (1u << irq_s2mm)));
      dma.intr_ack(axi_dma::kSrIrqAll, DmaDir::kFromDevice);
    } else {
      uint32_t sr;
      while (!((sr = dma.status(DmaDir::kFromDevice)) & axi_dma::kSrIdle)) {
        check(DmaDir::kFromDevice, sr);
        check(DmaDir::kToDevice, dma.status(DmaDir::kToDevice));
      }
    }
    XTime_GetTime(&t1);
    if (p.use_irq) {  // after the measurement, which it does not change
      check(DmaDir::kToDevice, dma.status(DmaDir::kToDevice));
      check(DmaDir::kFromDevice, dma.status(DmaDir::kFromDevice));
    }
    Xil_DCacheInvalidateRange(static_cast<INTPTR>(p.dst), p.bytes);
    r.latency_us.push_back(double(t1 - t0) / counts_per_second() * 1e6);
    if (dma.received_length() != p.bytes) ++length_errors;
  }
  hal.phase_end();
  std::vector<uint8_t> dst(p.bytes);
  hal.read_ddr(p.dst, dst.data(), p.bytes);
  for (uint32_t i = 0; i < p.bytes; ++i) r.mismatches += dst[i] != src[i];
  r.mismatches += length_errors;
}

}  // namespace fw
}  // namespace zvp
