// Firmware of the integral-image system (thesis section 3.5.3), one function per mode:
//  iim_standalone_app  programs the accelerator alone over GP0 and restarts it from its DONE
//                      interrupt for each frame (the test bench feeds and drains the streams);
//  iim_system_app      loads the frame into DDR, sets up the four VDMA channels with the stride
//                      access of Figure 3.23 and runs the frames back to back, restarting the
//                      accelerator from its interrupt while the VDMAs run free, then reads the
//                      integral image back from DDR;
//  iim_sw_app          the classic recursive IIM (eq. 9-10) as a C loop on one Cortex-A9.
// Hardware only through the HAL, the drivers and the design's parameter table: the accelerator
// is the design's instance `iim` (XPAR_<IIM>_BASEADDR, XPAR_FABRIC_<IIM>_INTERRUPT_INTR), the
// VDMA channels the instances `vdmas` (their S2MM_INTROUT interrupts).
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/drivers/axi_vdma_driver.h"
#include "firmware/hal/xil_io.h"
#include "firmware/iim/iim_driver.h"
#include "ip/iim/iim_sw.h"
#include "platform/design/xparameters.h"
#include "platform/ps7/ps7_cpu.h"

namespace zvp {
namespace fw {

struct IimAppParams {
  std::string iim = "iim0";         // the accelerator's design instance
  std::vector<std::string> vdmas;   // the VDMA instances of channels 0..3 (system mode)
  uint32_t m = 0, n = 0;            // frame width and height
  uint64_t in_base = 0, out_base = 0;
  unsigned frames = 1;
  unsigned num_fstores = 1;
  bool write_allocate = true;       // sw: result stores allocate L2 lines
  uint64_t l2_bytes = 0;            // sw: L2 size
};

struct IimAppResult {
  std::vector<uint32_t> frame_cycles;  // FRAME_CYCLES of each frame
  std::vector<double> t_done;          // DONE interrupt times (sw: the frame's time)
  double t_start = 0, t_end = 0;
  uint64_t vdma_errors = 0, status_bits = 0;
  std::vector<uint32_t> out;           // the integral image read back (system, sw)
  SwIimCounts sw_counts;
  InstrMix sw_mix;
};

// What the application reports while it runs: progress, and the points at which the system
// takes its steady-state snapshots (0: first DONE, 1: last DONE).
struct IimAppHooks {
  std::function<void(const std::string&)> progress = [](const std::string&) {};
  std::function<void(int)> mark = [](int) {};
};

inline void iim_standalone_app(Hal& hal, const XParams& xp, const IimAppParams& p, IimAppResult& r,
                               const IimAppHooks& h) {
  IimDriver iim(static_cast<UINTPTR>(xp.base(p.iim)));
  const unsigned irq = xp.irq_line(p.iim, "interrupt");
  iim.set_size(p.m, p.n);
  iim.intr_enable(true);
  r.t_start = hal.now_s();
  h.mark(0);
  for (unsigned f = 0; f < p.frames; ++f) {
    h.progress("frame " + std::to_string(f + 1) + "/" + std::to_string(p.frames));
    iim.start();
    hal.wait_irq(irq);
    r.t_done.push_back(hal.now_s());
    r.frame_cycles.push_back(iim.frame_cycles());
    iim.intr_ack();
  }
  h.mark(1);
  r.status_bits = iim.status();
  r.t_end = hal.now_s();
}

inline void iim_system_app(Hal& hal, const XParams& xp, const IimAppParams& p, const std::vector<uint8_t>& image,
                           IimAppResult& r, const IimAppHooks& h) {
  const uint32_t m = p.m, n = p.n;
  const size_t rows = p.vdmas.size();
  hal.load_ddr(p.in_base, image.data(), image.size());
  std::vector<uint8_t> zero(size_t(4) * m * n, 0);
  hal.load_ddr(p.out_base, zero.data(), zero.size());
  std::vector<AxiVdmaDriver> vd(rows);
  IimDriver iim(static_cast<UINTPTR>(xp.base(p.iim)));
  const unsigned irq_iim = xp.irq_line(p.iim, "interrupt");
  for (size_t k = 0; k < rows; ++k) {
    AxiVdmaDevCfg dc;
    dc.base = static_cast<UINTPTR>(xp.base(p.vdmas[k]));
    dc.num_fstores = p.num_fstores;
    if (vd[k].init(dc) != 0) throw std::runtime_error("VDMA " + std::to_string(k) + " reset did not complete");
    // Figure 3.23: channel k reads rows k, k+4, ... (m bytes each, stride 4m) and writes the
    // same rows of the integral image (4m bytes each, stride 16m).
    VdmaSetup rd;
    rd.vsize = n / 4;
    rd.hsize = m;
    rd.stride = 4 * m;
    VdmaSetup wr;
    wr.vsize = n / 4;
    wr.hsize = 4 * m;
    wr.stride = 16 * m;
    wr.frame_count = p.frames;  // one interrupt when the last frame is in DDR
    UINTPTR ra[1] = {static_cast<UINTPTR>(p.in_base + uint64_t(k) * m)};
    UINTPTR wa[1] = {static_cast<UINTPTR>(p.out_base + uint64_t(k) * 4 * m)};
    if (vd[k].config(VdmaDir::kRead, rd) || vd[k].config(VdmaDir::kWrite, wr) ||
        vd[k].set_buffer_addr(VdmaDir::kRead, ra, 1) || vd[k].set_buffer_addr(VdmaDir::kWrite, wa, 1))
      throw std::runtime_error("VDMA " + std::to_string(k) + " configuration refused");
    vd[k].intr_enable(kVdmaIxrFrameCnt | kVdmaIxrError, VdmaDir::kWrite);
  }
  iim.set_size(m, n);
  iim.intr_enable(true);
  Xil_DCacheFlushRange(static_cast<INTPTR>(p.in_base), m * n);
  r.t_start = hal.now_s();
  for (auto& v : vd) v.start(VdmaDir::kWrite);
  iim.start();
  for (auto& v : vd) v.start(VdmaDir::kRead);
  for (unsigned f = 0; f < p.frames; ++f) {
    h.progress("frame " + std::to_string(f + 1) + "/" + std::to_string(p.frames));
    hal.wait_irq(irq_iim);
    r.t_done.push_back(hal.now_s());
    if (f == 0) h.mark(0);
    if (f + 1 == p.frames) h.mark(1);
    iim.intr_ack();
    // Restart at once: the VDMAs run free (circular), the next frame's pixels are waiting.
    if (f + 1 < p.frames) iim.start();
    // FRAME_CYCLES keeps the finished frame's count until the next frame ends.
    r.frame_cycles.push_back(iim.frame_cycles());
  }
  for (size_t k = 0; k < rows; ++k) {
    hal.wait_irq(xp.irq_line(p.vdmas[k], "s2mm_introut"));
    vd[k].intr_clear(axi_vdma::kSrIrqAll, VdmaDir::kWrite);
    r.vdma_errors += vd[k].errors(VdmaDir::kWrite) != 0;
    r.vdma_errors += vd[k].errors(VdmaDir::kRead) != 0;
  }
  r.t_end = hal.now_s();
  r.status_bits = iim.status();
  for (auto& v : vd) {
    v.stop(VdmaDir::kRead);
    v.stop(VdmaDir::kWrite);
  }
  Xil_DCacheInvalidateRange(static_cast<INTPTR>(p.out_base), 4 * m * n);
  r.out.assign(size_t(m) * n, 0);
  hal.read_ddr(p.out_base, r.out.data(), r.out.size() * 4);
}

// The image is in DDR (cold), the result is written to DDR. The instruction counts of iim_sw.h
// are charged together with the DRAM traffic beyond L2: the pixels (compulsory misses), the
// line fills of the written result lines (write-allocate) and, once the working set exceeds the
// L2, the write-back of evicted dirty result lines (evictions in LRU order hit image and result
// lines in proportion 1 : 4). The row above stays in L1 (4m bytes).
inline void iim_sw_app(Hal& hal, const IimAppParams& p, const std::vector<uint8_t>& image, IimAppResult& r) {
  const uint32_t m = p.m, n = p.n;
  hal.load_ddr(p.in_base, image.data(), image.size());
  std::vector<uint32_t> out(size_t(m) * n, 0);
  hal.load_ddr(p.out_base, out.data(), out.size() * 4);
  std::vector<uint8_t> src(image.size());
  hal.read_ddr(p.in_base, src.data(), src.size());
  XTime t0, t1;
  XTime_GetTime(&t0);
  r.t_start = hal.now_s();
  // One call for the whole frame: the loop nest of iim_sw.h, its counts and its traffic.
  r.sw_counts = software_integral_image(src.data(), m, out.data(), m, m, n);
  InstrMix mix = software_integral_image_mix(m, n);
  const uint64_t px = uint64_t(m) * n;
  mix.dram_read_bytes = px + (p.write_allocate ? 4 * px : 0);
  const uint64_t footprint = 5 * px;
  const uint64_t evicted = footprint > p.l2_bytes ? footprint - p.l2_bytes : 0;
  mix.dram_write_bytes = evicted * 4 / 5;
  r.sw_mix = mix;
  hal.compute(mix);
  XTime_GetTime(&t1);
  r.t_end = hal.now_s();
  r.t_done.push_back(double(t1 - t0) / counts_per_second());
  hal.load_ddr(p.out_base, out.data(), out.size() * 4);
  r.out.assign(out.size(), 0);
  hal.read_ddr(p.out_base, r.out.data(), r.out.size() * 4);
}

}  // namespace fw
}  // namespace zvp
