// Firmware of the SIMD CNN system (thesis section 5.3.1, Figure 5.12): the layer scheduler
// that configures, over M_AXI_GP0, the four AXI DMAs (ifmaps/ofmaps on HP0-HP3), the kernel
// DMA (Store Kernels, on the ACP) and the accelerator, layer after layer.
//
// Memory layout of a feature-map buffer (Figure 5.3 packing): pair j = maps (2j, 2j+1) is
// H*W/2 32-bit words at BAddr_j = region[j % 4] + (j / 4) * H*W/2*4. DMA p therefore reads
// pairs p, p+4, p+8 ... = the pair p of every ifmap group (T_M = 8: four pairs per group) as
// ONE contiguous transfer per ofmap group, and the ofmaps come back in the same layout, ready
// for the next layer. Kernels of a layer are the Figure 5.4 / eq. (15) blocks in step order
// (for each ofmap group, every ifmap group), streamed by one kernel-DMA transfer per layer.
//
// Per ofmap group ng: the four MM2S transfers stream the whole input once; the T_N/2 S2MM
// transfers (one 32-bit stream each after AXIS-Broadcaster1) store ofmap pairs
// ng*T_N/2 + q. The next group is programmed when the interrupts of the previous one came.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/cnn/cnn_net.h"
#include "firmware/drivers/axi_dma_driver.h"
#include "firmware/hal/xil_io.h"
#include "ip/cnn_simd/cnn_layout.h"
#include "ip/cnn_simd/cnn_simd_regs.h"
#include "platform/ps7/ps7_cpu.h"

namespace zvp {
namespace fw {
namespace cnn {

constexpr unsigned kDmas = 4;

struct SystemMap {
  UINTPTR dma_base[kDmas] = {0x40400000, 0x40410000, 0x40420000, 0x40430000};
  UINTPTR kdma_base = 0x40440000;
  UINTPTR cnn_base = 0x43C00000;
  unsigned irq_mm2s[kDmas] = {0, 1, 2, 3};  // IRQ_F2P lines
  unsigned irq_s2mm[kDmas] = {4, 5, 6, 7};
  unsigned irq_kdma = 8, irq_cnn = 9;
  unsigned t_m = 8, t_n = 2;
};

struct FmapBuffer {
  uint64_t region[kDmas] = {};
};

inline uint64_t pair_bytes(unsigned h, unsigned w) { return uint64_t{h} * (w / 2) * 4; }
inline uint64_t pair_addr(const FmapBuffer& b, unsigned j, unsigned h, unsigned w) {
  return b.region[j % kDmas] + uint64_t{j / kDmas} * pair_bytes(h, w);
}
// Bytes a region needs for c maps of h x w.
inline uint64_t region_bytes(unsigned c, unsigned h, unsigned w) {
  const unsigned pairs = (c + 1) / 2;
  return uint64_t{(pairs + kDmas - 1) / kDmas} * pair_bytes(h, w);
}

// Backdoor ("JTAG download") helpers used before and after the measured run.
// maps: [c][h][w]; the pairs are written in the layout above (an odd c gets a zero map).
inline void store_fmaps(Hal& hal, const FmapBuffer& b, const std::vector<uint8_t>& maps,
                        unsigned c, unsigned h, unsigned w) {
  const std::vector<uint32_t> words = cnn_layout::pack_fmaps(maps, c, h, w);
  const size_t pw = size_t{h} * (w / 2);
  for (unsigned j = 0; j < (c + 1) / 2; ++j)
    hal.load_ddr(pair_addr(b, j, h, w), words.data() + j * pw, pw * 4);
}
inline std::vector<uint8_t> fetch_fmaps(Hal& hal, const FmapBuffer& b, unsigned c, unsigned h,
                                        unsigned w) {
  const size_t pw = size_t{h} * (w / 2);
  std::vector<uint32_t> words(pw * ((c + 1) / 2));
  for (unsigned j = 0; j < (c + 1) / 2; ++j)
    hal.read_ddr(pair_addr(b, j, h, w), words.data() + j * pw, pw * 4);
  return cnn_layout::unpack_fmaps(words, c, h, w);
}
// Kernel blocks of a layer in step order at addr; returns the bytes written.
inline uint64_t store_kernels(Hal& hal, uint64_t addr, const ConvLayer& l,
                              const std::vector<int8_t>& w, unsigned t_m, unsigned t_n) {
  const unsigned mgs = (l.m + t_m - 1) / t_m, ngs = l.n / t_n;
  std::vector<uint64_t> all;
  for (unsigned ng = 0; ng < ngs; ++ng)
    for (unsigned mg = 0; mg < mgs; ++mg) {
      std::vector<uint64_t> b = cnn_layout::pack_kernel_block(
          w, static_cast<int>(l.m), static_cast<int>(l.n), static_cast<int>(l.k),
          static_cast<int>(t_m), static_cast<int>(t_n), static_cast<int>(mg), static_cast<int>(ng));
      all.insert(all.end(), b.begin(), b.end());
    }
  hal.load_ddr(addr, all.data(), all.size() * 8);
  return all.size() * 8;
}

// The accelerator's registers (cnn_simd_regs.h), XCnn-style.
class CnnSimdDriver {
 public:
  explicit CnnSimdDriver(UINTPTR base = 0) : base_(base) {}
  uint32_t hw_config() const { return Xil_In32(base_ + cnn_simd_regs::kHwConfig); }
  void start(const ConvLayer& l) {
    namespace r = cnn_simd_regs;
    Xil_Out32(base_ + r::kM, l.m);
    Xil_Out32(base_ + r::kN, l.n);
    Xil_Out32(base_ + r::kH, l.h);
    Xil_Out32(base_ + r::kW, l.w);
    Xil_Out32(base_ + r::kK, l.k);
    Xil_Out32(base_ + r::kPool, l.pool ? r::kPoolMax : r::kPoolNone);
    Xil_Out32(base_ + r::kShift, l.shift);
    Xil_Out32(base_ + r::kCtrl, r::kCtrlIrqEn | r::kCtrlStart);
  }
  uint32_t status() const { return Xil_In32(base_ + cnn_simd_regs::kStatus); }
  void ack(uint32_t bits) { Xil_Out32(base_ + cnn_simd_regs::kStatus, bits); }
  uint32_t cycles() const { return Xil_In32(base_ + cnn_simd_regs::kCycles); }

 private:
  UINTPTR base_;
};

struct LayerRun {
  double t_start_s = 0, t_end_s = 0;  // PS timer, programming of the layer to its DONE IRQ
  uint32_t cycles = 0;                // accelerator CYCLES register
  uint64_t mm2s_bytes = 0, s2mm_bytes = 0, kernel_bytes = 0;
  uint32_t status = 0;
};

class LayerScheduler {
 public:
  LayerScheduler(Hal& hal, const SystemMap& map) : hal_(hal), map_(map), cnn_(map.cnn_base) {}

  void init() {
    for (unsigned p = 0; p < kDmas; ++p) {
      AxiDmaDevCfg c;
      c.base = map_.dma_base[p];
      c.has_s2mm = p < map_.t_n / 2;
      if (dma_[p].init(c) != 0) throw std::runtime_error("DMA " + std::to_string(p) + " reset failed");
      dma_[p].intr_enable(axi_dma::kCrIocIrqEn | axi_dma::kCrErrIrqEn, DmaDir::kToDevice);
      if (c.has_s2mm)
        dma_[p].intr_enable(axi_dma::kCrIocIrqEn | axi_dma::kCrErrIrqEn, DmaDir::kFromDevice);
    }
    AxiDmaDevCfg k;
    k.base = map_.kdma_base;
    k.has_s2mm = false;
    if (kdma_.init(k) != 0) throw std::runtime_error("kernel DMA reset failed");
    kdma_.intr_enable(axi_dma::kCrIocIrqEn | axi_dma::kCrErrIrqEn, DmaDir::kToDevice);
    const uint32_t hw = cnn_.hw_config();
    if ((hw & 0xFF) != map_.t_m || ((hw >> 8) & 0xFF) != map_.t_n)
      throw std::runtime_error("accelerator HWCONFIG does not match T_M/T_N of the firmware");
  }

  LayerRun run_layer(const ConvLayer& l, const FmapBuffer& in, const FmapBuffer& out,
                     uint64_t kern_addr, uint64_t kern_bytes) {
    LayerRun r;
    const unsigned tm = map_.t_m, tn = map_.t_n, outs = tn / 2;
    const unsigned mgs = (l.m + tm - 1) / tm, ngs = l.n / tn;
    const uint32_t in_len = static_cast<uint32_t>(mgs * pair_bytes(l.h, l.w));
    const uint32_t out_len = static_cast<uint32_t>(pair_bytes(l.ho(), l.wo()));
    r.t_start_s = hal_.now_s();
    cnn_.start(l);
    kdma_.simple_transfer(kern_addr, static_cast<uint32_t>(kern_bytes), DmaDir::kToDevice);
    r.kernel_bytes = kern_bytes;
    for (unsigned ng = 0; ng < ngs; ++ng) {
      if (ng > 0) wait_mm2s();
      for (unsigned p = 0; p < kDmas; ++p)
        dma_[p].simple_transfer(in.region[p], in_len, DmaDir::kToDevice);
      r.mm2s_bytes += uint64_t{in_len} * kDmas;
      if (ng > 0) wait_s2mm(outs);
      for (unsigned q = 0; q < outs; ++q)
        dma_[q].simple_transfer(pair_addr(out, ng * outs + q, l.ho(), l.wo()), out_len,
                                DmaDir::kFromDevice);
      r.s2mm_bytes += uint64_t{out_len} * outs;
    }
    wait_mm2s();
    wait_s2mm(outs);
    hal_.wait_irq(map_.irq_kdma);
    kdma_.intr_ack(axi_dma::kSrIrqAll, DmaDir::kToDevice);
    hal_.wait_irq(map_.irq_cnn);
    r.status = cnn_.status();
    cnn_.ack(cnn_simd_regs::kStatusDone | cnn_simd_regs::kStatusErr);
    r.cycles = cnn_.cycles();
    r.t_end_s = hal_.now_s();
    if (r.status & cnn_simd_regs::kStatusErr)
      throw std::runtime_error("accelerator refused layer " + l.name);
    return r;
  }

 private:
  void wait_mm2s() {
    for (unsigned p = 0; p < kDmas; ++p) {
      hal_.wait_irq(map_.irq_mm2s[p]);
      check(dma_[p], DmaDir::kToDevice);
    }
  }
  void wait_s2mm(unsigned outs) {
    for (unsigned q = 0; q < outs; ++q) {
      hal_.wait_irq(map_.irq_s2mm[q]);
      check(dma_[q], DmaDir::kFromDevice);
    }
  }
  void check(AxiDmaDriver& d, DmaDir dir) {
    const uint32_t irq = d.intr_get_irq(dir);
    d.intr_ack(axi_dma::kSrIrqAll, dir);
    if (irq & axi_dma::kSrErrIrq) throw std::runtime_error("DMA error interrupt");
  }

  Hal& hal_;
  SystemMap map_;
  CnnSimdDriver cnn_;
  AxiDmaDriver dma_[kDmas];
  AxiDmaDriver kdma_;
};

}  // namespace cnn
}  // namespace fw
}  // namespace zvp
