// Firmware of cca1s (thesis section 4.5): for each binary frame in DDR it starts the one-scan
// CCA with its completion interrupt, programs the DMA (S2MM for the result records, then MM2S
// for the frame), waits for the CCA's interrupt, reads and clears STATUS and waits until the
// trailer record is in DDR. Outside the measured loop it reads the records back and decodes
// them. Hardware only through the HAL, the drivers and the design's parameter table: the DMA
// and the CCA are the design's instances `dma` and `cca` (XPAR_<INSTANCE>_BASEADDR, the CCA's
// XPAR_FABRIC_<CCA>_INTERRUPT_INTR).
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/apps/cca/cca_app_common.h"
#include "firmware/cca/cca_onescan_driver.h"
#include "ip/cca_onescan/cca_onescan_types.h"

namespace zvp {
namespace fw {

struct Cca1sParams {
  std::string dma = "dma", cca = "cca";  // the design's instances
  uint32_t width = 0, height = 0, n_labels = 0;
  FrameRegion bin{0x10000000}, res{0x18000000};  // binary frames, result records
  uint64_t stride = 0x00100000;                  // bytes between two frames' buffers
};

struct Cca1sResult {
  std::vector<double> t_start, t_irq, t_end;  // per frame, seconds
  std::vector<uint32_t> status, rx_len;       // STATUS after the interrupt, S2MM bytes
  std::vector<std::vector<CcaComponent>> components;
  std::vector<CcaSummary> summaries;
  uint32_t dma_errors = 0;  // DMA error bits at the end
};

inline void cca1s_app(Hal& hal, const XParams& xp, const Cca1sParams& p,
                      const std::vector<std::vector<uint8_t>>& frames, Cca1sResult& r, const Progress& progress) {
  const uint32_t px = p.width * p.height;
  const uint32_t res_max = (p.n_labels + 1) * kCcaRecordBytes;
  const unsigned n = static_cast<unsigned>(frames.size());
  load_frames(hal, p.bin, p.stride, frames);
  AxiDmaDriver dma;
  init_dma(dma, xp, p.dma);
  enable_s2mm_irq(dma);
  CcaOneScanDriver cca(static_cast<UINTPTR>(xp.base(p.cca)));
  const unsigned irq_cca = xp.irq_line(p.cca, "interrupt");
  cca.set_size(p.width, p.height);
  for (unsigned k = 0; k < n; ++k) {
    progress(frame_progress(k, n));
    r.t_start.push_back(hal.now_s());
    cca.start(true);
    dma.simple_transfer(p.res.at(k, p.stride), res_max, DmaDir::kFromDevice);
    dma.simple_transfer(p.bin.at(k, p.stride), px, DmaDir::kToDevice);
    hal.wait_irq(irq_cca);  // interrupt on completion
    r.t_irq.push_back(hal.now_s());
    const uint32_t st = cca.status();
    cca.clear(st);
    r.status.push_back(st);
    while (dma.busy(DmaDir::kFromDevice)) {
    }  // the trailer is on its way to DDR
    dma.intr_ack(axi_dma::kSrIrqAll, DmaDir::kFromDevice);
    r.rx_len.push_back(dma.received_length());
    r.t_end.push_back(hal.now_s());
  }
  r.dma_errors = (dma.status(DmaDir::kFromDevice) | dma.status(DmaDir::kToDevice)) & axi_dma::kSrErrAll;
  // Outside the measured loop: the records up to the trailer.
  for (unsigned k = 0; k < n; ++k) {
    std::vector<uint8_t> raw(r.rx_len[k]);
    hal.read_ddr(p.res.at(k, p.stride), raw.data(), raw.size());
    std::vector<CcaComponent> got;
    CcaSummary sum;
    for (size_t o = 0; o + kCcaRecordBytes <= raw.size(); o += kCcaRecordBytes) {
      AxisBeat b;
      std::memcpy(b.data.data(), raw.data() + o, kCcaRecordBytes);
      if (cca_is_summary(b)) {
        sum = cca_decode_summary(b);
        break;
      }
      got.push_back(cca_decode_component(b));
    }
    r.components.push_back(std::move(got));
    r.summaries.push_back(sum);
  }
}

}  // namespace fw
}  // namespace zvp
