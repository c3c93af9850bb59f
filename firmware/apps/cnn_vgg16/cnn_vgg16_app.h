// Firmware of the SIMD CNN system (thesis section 5.3.1, Figure 5.12): the layer scheduler
// that configures, over M_AXI_GP0, the T_M/2 AXI DMAs of the ifmap pairs and ofmaps (four in
// Figure 5.12, T_M = 8), the kernel DMA (Store
// Kernels) and the accelerator, layer after layer, then the FC layers and softmax on the PS
// (section 5.2.4). Hardware only through the HAL, the drivers and the design's parameter table
// (the instances of Instances: XPAR_<INSTANCE>_BASEADDR, XPAR_FABRIC_<INSTANCE>_*_INTR).
//
// Memory layout of a feature-map buffer (Figure 5.3 packing), with D = T_M/2 DMAs (regions):
// pair j = maps (2j, 2j+1) is H*W/2 32-bit words at BAddr_j = region[j % D] + (j / D) * H*W/2*4.
// DMA p therefore reads pairs p, p+D, p+2D ... = the pair p of every ifmap group (D pairs per
// group) as ONE contiguous transfer per ofmap group, and the ofmaps come back in the same layout, ready
// for the next layer. Kernels of a layer are the Figure 5.4 / eq. (15) blocks in step order
// (for each ofmap group, every ifmap group), streamed by one kernel-DMA transfer per layer.
//
// Per ofmap group ng: the D MM2S transfers stream the whole input once; the T_N/2 S2MM
// transfers (one 32-bit stream each after AXIS-Broadcaster1) store ofmap pairs
// ng*T_N/2 + q. The next group is programmed when the interrupts of the previous one came.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/cnn/cnn_net.h"
#include "firmware/drivers/axi_dma_driver.h"
#include "firmware/hal/xil_io.h"
#include "firmware/kernels/fc_layers.h"
#include "ip/cnn_simd/cnn_layout.h"
#include "ip/cnn_simd/cnn_ref.h"
#include "ip/cnn_simd/cnn_simd_regs.h"
#include "platform/design/xparameters.h"
#include "platform/ps7/ps7_cpu.h"

namespace zvp {
namespace fw {
namespace cnn {

// Most ifmap-pair DMAs (T_M <= 32).
constexpr unsigned kMaxDmas = 16;

// The design's instances the firmware drives (config keys of the system, the design's names
// by default): dma[0 .. T_M/2-1], the kernel DMA, the accelerator.
struct Instances {
  std::vector<std::string> dma = {"dma0", "dma1", "dma2", "dma3"};
  std::string kernel_dma = "kernel_dma", cnn = "cnn";
};

// Base addresses and IRQ_F2P lines, from the design's parameter table.
struct SystemMap {
  unsigned dmas = 4;  // T_M/2
  UINTPTR dma_base[kMaxDmas] = {};
  UINTPTR kdma_base = 0, cnn_base = 0;
  unsigned irq_mm2s[kMaxDmas] = {}, irq_s2mm[kMaxDmas] = {};
  unsigned irq_kdma = 0, irq_cnn = 0;
  unsigned t_m = 8, t_n = 2;
};

inline SystemMap system_map(const XParams& xp, const Instances& in, unsigned t_m, unsigned t_n) {
  SystemMap m;
  m.dmas = t_m / 2;
  if (in.dma.size() != m.dmas)
    throw std::runtime_error("firmware: T_M = " + std::to_string(t_m) + " needs " + std::to_string(m.dmas) + " ifmap DMAs");
  for (unsigned p = 0; p < m.dmas; ++p) {
    m.dma_base[p] = static_cast<UINTPTR>(xp.base(in.dma[p]));
    m.irq_mm2s[p] = xp.irq_line(in.dma[p], "mm2s_introut");
    if (p < t_n / 2) m.irq_s2mm[p] = xp.irq_line(in.dma[p], "s2mm_introut");
  }
  m.kdma_base = static_cast<UINTPTR>(xp.base(in.kernel_dma));
  m.irq_kdma = xp.irq_line(in.kernel_dma, "mm2s_introut");
  m.cnn_base = static_cast<UINTPTR>(xp.base(in.cnn));
  m.irq_cnn = xp.irq_line(in.cnn, "interrupt");
  m.t_m = t_m, m.t_n = t_n;
  return m;
}

struct FmapBuffer {
  unsigned n = 4;  // regions: one per ifmap DMA
  uint64_t region[kMaxDmas] = {};
};

inline uint64_t pair_bytes(unsigned h, unsigned w) { return uint64_t{h} * (w / 2) * 4; }
inline uint64_t pair_addr(const FmapBuffer& b, unsigned j, unsigned h, unsigned w) {
  return b.region[j % b.n] + uint64_t{j / b.n} * pair_bytes(h, w);
}
// Bytes a region needs for c maps of h x w, spread over n regions.
inline uint64_t region_bytes(unsigned c, unsigned h, unsigned w, unsigned n) {
  const unsigned pairs = (c + 1) / 2;
  return uint64_t{(pairs + n - 1) / n} * pair_bytes(h, w);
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
    hal_.irq_init();
    for (unsigned p = 0; p < map_.dmas; ++p) {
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
      for (unsigned p = 0; p < map_.dmas; ++p)
        dma_[p].simple_transfer(in.region[p], in_len, DmaDir::kToDevice);
      r.mm2s_bytes += uint64_t{in_len} * map_.dmas;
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
    for (unsigned p = 0; p < map_.dmas; ++p) {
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
  AxiDmaDriver dma_[kMaxDmas];
  AxiDmaDriver kdma_;
};

// The weights and the input maps in DDR before the measured part (a debugger's download, free
// in both modes): the first layer's maps fm into buf, each layer's kernels from kern_base on,
// each layer's 4 KB aligned. The kernels' addresses and sizes go to kern_addr / kern_bytes.
inline void download(Hal& hal, const std::vector<ConvLayer>& layers, const std::vector<std::vector<int8_t>>& w,
                     const std::vector<uint8_t>& fm, const FmapBuffer& buf, uint64_t kern_base, unsigned t_m,
                     unsigned t_n, std::vector<uint64_t>& kern_addr, std::vector<uint64_t>& kern_bytes) {
  const ConvLayer& l0 = layers.front();
  store_fmaps(hal, buf, fm, l0.m, l0.h, l0.w);
  uint64_t ka = kern_base;
  for (unsigned i = 0; i < layers.size(); ++i) {
    kern_addr.push_back(ka);
    kern_bytes.push_back(store_kernels(hal, ka, layers[i], w[i], t_m, t_n));
    ka += (kern_bytes.back() + 4095) & ~4095ull;
  }
}

// The FC weights of the network: layer i seeded by seed (outputs x inputs, row-major).
inline std::vector<std::vector<int8_t>> fc_weights(const std::vector<FcLayerShape>& fc, uint64_t seed) {
  std::vector<std::vector<int8_t>> fw(fc.size());
  for (size_t i = 0; i < fc.size(); ++i) {
    fw[i].resize(size_t{fc[i].inputs} * fc[i].outputs);
    SeededGen g(seed * 104729 + 1000 + i);
    g.weights(fw[i].data(), fw[i].size());
  }
  return fw;
}

// What the application runs on the downloaded data: the CONV layers on the accelerator (input
// maps in buf[0], layer i's kernels at kern_addr[i]), then the FC layers + softmax on the PS with
// the NEON kernel `fc_kernel`, the other NEON kernel and (fc_plain) the plain code, the FC weights
// of layer i at fc_w[i].
struct AppParams {
  Instances inst;
  unsigned t_m = 8, t_n = 2;
  std::vector<ConvLayer> layers;
  FmapBuffer buf[2];
  std::vector<uint64_t> kern_addr, kern_bytes;
  bool ps_pool = false;         // 2x2 max pooling of the last ofmaps on the PS
  std::vector<FcLayerShape> fc;
  std::vector<const int8_t*> fc_w;
  FcKernel fc_kernel = FcKernel::kFigure511;
  bool fc_plain = true;
  unsigned softmax_nf = 4;
};

struct LayerResult {
  ConvLayer l;
  LayerRun run;
  uint64_t ddr_bytes = 0;
};

struct AppResult {
  std::vector<LayerResult> layers;
  std::vector<uint8_t> last_ofmaps;  // the accelerator's last ofmaps [N][H][W] (before PS pooling)
  std::vector<int8_t> fc_out;        // the last FC layer's outputs, NEON kernel `fc_kernel`
  std::vector<float> prob;           // its softmax
  uint64_t fc_mismatch = 0;
  double t_fc_neon_s = 0, t_fc_other_s = 0, t_fc_plain_s = 0;
};

// What the application tells its caller outside the measured code (free in both modes):
// progress lines, and each layer's start (done = false, before it is programmed) and end
// (done = true, its ofmaps in DDR), where the caller counts the DDR bytes and checks the maps.
struct AppHooks {
  std::function<void(const std::string&)> progress;
  std::function<void(unsigned layer, bool done)> layer;
};

inline void cnn_vgg16_app(Hal& hal, const XParams& xp, const AppParams& a, AppResult& res, const AppHooks& hooks) {
  LayerScheduler sched(hal, system_map(xp, a.inst, a.t_m, a.t_n));
  sched.init();
  for (unsigned i = 0; i < a.layers.size(); ++i) {
    const ConvLayer& l = a.layers[i];
    hooks.progress("layer " + l.name + " (" + std::to_string(i + 1) + "/" + std::to_string(a.layers.size()) + ")");
    hooks.layer(i, false);
    LayerResult r;
    r.l = l;
    hal.phase_begin("CONV " + l.name);
    r.run = sched.run_layer(l, a.buf[i & 1], a.buf[(i + 1) & 1], a.kern_addr[i], a.kern_bytes[i]);
    hal.phase_end();
    hooks.layer(i, true);
    res.layers.push_back(r);
  }
  const ConvLayer& ll = a.layers.back();
  res.last_ofmaps = fetch_fmaps(hal, a.buf[a.layers.size() & 1], ll.n, ll.ho(), ll.wo());
  if (a.fc.empty()) return;
  const std::vector<uint8_t>& cur = res.last_ofmaps;
  // FC layers + softmax on the PS (section 5.2.4): the flattened last ofmaps, read as int8 by
  // vmull_s8 as in Figure 5.11.
  // neon: which NEON kernel, or the plain code.
  auto run_fc = [&](bool neon, FcKernel kern, std::vector<int8_t>& last, std::vector<float>& prob) {
    const double t0 = hal.now_s();
    std::vector<int8_t> x;
    if (a.ps_pool) {
      // 2x2 max pooling of the last ofmaps on the PS: per output 4 loads, 3 compares/selects,
      // address arithmetic, one store; the ofmaps come from DDR once.
      const std::vector<uint8_t> p = cnn_ref::pool2x2(cur, ll.n, ll.h, ll.w, cnn_ref::Pool::kMax);
      x.assign(p.begin(), p.end());
      InstrMix mix;
      mix.load = 4 * p.size(), mix.alu = 6 * p.size(), mix.store = p.size(), mix.branch = p.size();
      mix.dram_read_bytes = cur.size();
      hal.compute(mix);
    } else {
      x.assign(cur.begin(), cur.end());
    }
    for (size_t i = 0; i < a.fc.size(); ++i) {
      std::vector<int32_t> acc(a.fc[i].outputs);
      std::vector<int8_t> y(a.fc[i].outputs);
      InstrMix mix;
      if (neon) fc_layer_run(kern, a.fc[i], a.fc_w[i], x.data(), acc.data(), y.data(), mix);
      else fc_layer_plain(a.fc[i], a.fc_w[i], x.data(), acc.data(), y.data(), mix);
      hal.compute(mix);
      x = std::move(y);
    }
    prob.assign(x.size(), 0.f);
    InstrMix mix;
    if (neon) softmax_neon(x.data(), static_cast<unsigned>(x.size()), a.softmax_nf, prob.data(), mix);
    else softmax_plain(x.data(), static_cast<unsigned>(x.size()), a.softmax_nf, prob.data(), mix);
    hal.compute(mix);
    last = x;
    return hal.now_s() - t0;
  };
  auto compare = [&](const std::vector<int8_t>& ya, const std::vector<float>& pa, const std::vector<int8_t>& yb,
                     const std::vector<float>& pb) {
    for (size_t k = 0; k < ya.size(); ++k) res.fc_mismatch += ya[k] != yb[k];
    for (size_t k = 0; k < pa.size(); ++k) res.fc_mismatch += std::fabs(pa[k] - pb[k]) > 1e-6f * std::max(1.0f, pb[k]);
  };
  std::vector<int8_t> yo, yp;
  std::vector<float> po, pp;
  const FcKernel other = a.fc_kernel == FcKernel::kGemv ? FcKernel::kFigure511 : FcKernel::kGemv;
  hal.phase_begin("FC + softmax (NEON)");
  res.t_fc_neon_s = run_fc(true, a.fc_kernel, res.fc_out, res.prob);
  hal.phase_begin("FC + softmax (other NEON kernel)");
  res.t_fc_other_s = run_fc(true, other, yo, po);
  hal.phase_end();
  compare(yo, po, res.fc_out, res.prob);
  if (a.fc_plain) {
    res.t_fc_plain_s = run_fc(false, a.fc_kernel, yp, pp);
    compare(res.fc_out, res.prob, yp, pp);
  }
}

}  // namespace cnn
}  // namespace fw
}  // namespace zvp
