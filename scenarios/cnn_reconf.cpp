// cnn_reconf: the heterogeneous system of Figure 5.16 (thesis section 5.4) on the Zynq
// UltraScale+ XCZU9EG: the reconfigurable CNN accelerator (ip/cnn_reconf) in the PL fed by two
// AXI DMAs (the block design scenarios/designs/cnn_reconf.ini), and the layer scheduler on the
// A53 (firmware/apps/cnn_reconf). Runs VGG-16, VGG-S or a custom list of layers with their own
// K, stride and padding; the 3x3/3 poolings of VGG-S (and any re-packing of the ifmap groups
// for a K > 3 layer) run on the PS with the cost model. Reports per layer cycles, K, effective
// T_M/T_N, utilisation, DDR bytes and GB/s; totals CONV time, GOP/s (2 ops/MAC and the
// thesis's count), DDR bandwidth average and peak, Table 5.3.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/apps/cnn_reconf/cnn_reconf_app.h"
#include "ip/axi_dma/axi_dma.h"
#include "ip/cnn_reconf/cnn_reconf.h"
#include "ip/cnn_reconf/cnn_reconf_networks.h"
#include "scenarios/common/cnn_system.h"

namespace {

using namespace zvp;
namespace fr = zvp::fw::cnn_reconf;
namespace cr = zvp::cnn_reconf;
using fr::NetEntry;

// Quantization shift of a synthetic layer (see firmware/cnn/cnn_net.h default_shift).
unsigned synth_shift(unsigned m, unsigned k) { return fw::cnn::default_shift(m, k); }

// "HxWxM-NkK[sS][pP][m]", e.g. "16x16x8-8k3" or "15x15x4-8k5s2p2m" (stride 1 and pad (K-1)/2
// when not given; m: 2x2 max pooling after ReLU).
std::vector<NetEntry> parse_layers(Config& c, const std::string& key, const std::string& spec) {
  std::vector<NetEntry> v;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::string bad = "layer '" + item + "' is not HxWxM-NkK[sS][pP][m] (e.g. 16x16x8-8k3s2p1m)";
    unsigned h = 0, w = 0, m = 0, n = 0, k = 0;
    int used = 0;
    if (std::sscanf(item.c_str(), " %ux%ux%u-%uk%u%n", &h, &w, &m, &n, &k, &used) != 5) c.fail(key, bad);
    CnnReconfLayer l;
    l.h = h, l.w = w, l.m = m, l.n = n, l.k = k, l.stride = 1, l.pad = k >= 1 ? (k - 1) / 2 : 0;
    size_t i = static_cast<size_t>(used);
    while (i < item.size()) {
      const char ch = item[i++];
      if (ch == 'm') {
        l.pool = true;
        continue;
      }
      if (ch == ' ') continue;
      if (ch != 's' && ch != 'p') c.fail(key, bad);
      size_t j = i;
      while (j < item.size() && std::isdigit(static_cast<unsigned char>(item[j]))) ++j;
      if (j == i) c.fail(key, bad);
      const unsigned val = static_cast<unsigned>(std::stoul(item.substr(i, j - i)));
      (ch == 's' ? l.stride : l.pad) = val;
      i = j;
    }
    l.shift = synth_shift(m, k);
    v.push_back({"conv" + std::to_string(v.size() + 1), l, false});
  }
  if (v.empty()) c.fail(key, "no layers given");
  return v;
}

std::vector<NetEntry> from_net(const std::vector<cr::NetLayer>& net) {
  std::vector<NetEntry> v;
  for (const cr::NetLayer& n : net) {
    NetEntry e;
    e.name = n.name;
    e.l = cr::accel_layer(n, synth_shift(n.m, n.k));
    e.ps_pool3 = n.pool == cr::NetPool::kMax3x3s3;
    v.push_back(e);
  }
  return v;
}

class CnnReconfScenario final : public Scenario {
 public:
  explicit CnnReconfScenario(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    // The default device: the system of Figure 5.16 is on the XCZU9EG.
    c.add_default("platform.family", "zynqmp", "cnn_reconf (the XCZU9EG of Figure 5.16)");
    ZynqParams zp;
    zp.read(c);
    if (zp.family != "zynqmp")
      c.fail("platform.family", "the system of Figure 5.16 is built on the XCZU9EG: zynqmp (include platform/zu9eg.ini)");
    cnn_sys::device_budgets(c, "accel");
    acc_ = read_cnn_reconf_config(c, "accel");
    // DMA0's S2MM stream carries one byte per CE: 8 x T_N bits, a power of two.
    if (acc_.t_n & (acc_.t_n - 1)) c.fail("accel.t_n", "accepted 1, 2, 4 or 8 (DMA0's S2MM stream of 8 x T_N bits)");
    const std::string net = c.get_string("net.network", "vgg16", {"vgg16", "vggs", "custom"}, "VGG-16, VGG-S, or the layers of net.layers");
    const char* const kLayers = "16x16x8-8k3";
    const std::string spec = c.get_string("net.layers", kLayers, {}, "custom network: HxWxM-NkK[sS][pP][m],... (m = 2x2 max pooling)");
    auto& L = a_.layers;
    // A network of its own ignores net.layers: a value other than the default is a mistake.
    if (net != "custom" && spec != kLayers)
      c.fail("net.layers", "only with net.network = custom (net.network = " + net + " has its own layers)");
    L = net == "vgg16" ? from_net(cr::vgg16()) : net == "vggs" ? from_net(cr::vgg_s()) : parse_layers(c, "net.layers", spec);
    const unsigned nconv = static_cast<unsigned>(c.get_int("net.conv_layers", 0, 0, 1000, "run only the first N CONV layers (0 = all)"));
    if (nconv > L.size()) c.fail("net.conv_layers", "more than the network's " + std::to_string(L.size()) + " layers");
    if (nconv) L.resize(nconv);
    for (size_t i = 0; i < L.size(); ++i) {
      const NetEntry& e = L[i];
      try {
        e.l.validate(acc_);
      } catch (const std::invalid_argument& ex) {
        c.fail(net == "custom" ? "net.layers" : "net.network", "layer " + e.name + ": " + ex.what());
      }
      if (i) {
        const NetEntry& p = L[i - 1];
        unsigned ph = p.l.out_h(), pw = p.l.out_w();
        if (p.ps_pool3) ph = (p.l.out_h() - 3 + 2) / 3 + 1, pw = (p.l.out_w() - 3 + 2) / 3 + 1;
        if (e.l.m != p.l.n || e.l.h != ph || e.l.w != pw)
          c.fail("net.layers", "layer " + e.name + " (" + std::to_string(e.l.h) + "x" + std::to_string(e.l.w) + "x" +
                                   std::to_string(e.l.m) + ") does not take the ofmaps of the layer before (" +
                                   std::to_string(ph) + "x" + std::to_string(pw) + "x" + std::to_string(p.l.n) + ")");
      }
    }
    const uint64_t seed = static_cast<uint64_t>(c.get_int("net.seed", 1, 0, 1ll << 40, "seed of weights and input"));
    const std::string input = c.get_input_file("net.input_file", "", "raw uint8 input [M][H][W] of the first layer; empty = seeded");
    a_.output_file = c.get_output_file("net.output_file", "", "writes the last accelerator ofmaps here, raw uint8 [N][H][W]");
    a_.verify = c.get_bool("net.verify", true, "compare every layer's DDR output with the plain reference");
    a_.inst.dma0 = c.get_string("system.dma0", a_.inst.dma0, {}, "the design's AXI DMA instance of the ifmaps and ofmaps");
    a_.inst.dma1 = c.get_string("system.dma1", a_.inst.dma1, {}, "the design's AXI DMA instance of the weights");
    a_.inst.cnn = c.get_string("system.cnn", a_.inst.cnn, {}, "the design's cnn_reconf instance");
    c.add_default(a_.inst.dma0 + ".s2mm_stream_bits", std::to_string(8 * acc_.t_n), "accel.t_n: one byte per CE");

    sys_ = cnn_sys::build(env, "cnn_reconf.ini", zp.hp[0].clock_mhz);
    for (const std::string& in : {a_.inst.dma0, a_.inst.dma1})
      if (!sys_->has_ip(in) || sys_->type_of(in) != "axi_dma") c.fail("system.dma0", "the design has no axi_dma instance '" + in + "'");
    if (!sys_->has_ip(a_.inst.cnn) || sys_->type_of(a_.inst.cnn) != "cnn_reconf")
      c.fail("system.cnn", "the design has no cnn_reconf instance '" + a_.inst.cnn + "'");
    const CnnReconfConfig& built = sys_->ip<CnnReconf>(a_.inst.cnn).core.config();
    if (built.t_n != acc_.t_n || built.t_m_k3 != acc_.t_m_k3 || built.t_m_k5 != acc_.t_m_k5 || built.t_m_k7 != acc_.t_m_k7)
      c.fail("bd." + a_.inst.cnn + ".params", "the firmware is built for the tile sizes of [accel]");
    acc_ = a_.hw = built;
    const AxiDmaConfig& dc = sys_->ip<AxiDma>(a_.inst.dma0).core.config();

    // Memory: two feature-map buffers, a PS scratch buffer, then the weights.
    uint64_t fb = 0;
    for (const NetEntry& e : L) fb = std::max({fb, fr::ifmap_bytes(e.l, acc_), fr::ofmap_bytes(e.l, acc_)});
    fb = (fb + 0xFFFFF) & ~0xFFFFFull;
    a_.buf[0] = 0x01000000, a_.buf[1] = a_.buf[0] + fb;
    a_.kern_base = a_.buf[1] + fb;
    uint64_t kb = 0;
    for (const NetEntry& e : L) kb += (uint64_t{e.l.steps(acc_)} * cr::kernel_step_beats(e.l, acc_) * 8 + 4095) & ~4095ull;
    if (a_.kern_base + kb > 0x30000000)  // the CPU cost model's traffic region starts there
      c.fail("net.layers", "feature maps and weights need more than 768 MB of DRAM");
    sys_->declare_dram_region("the feature maps and weights", a_.buf[0], a_.kern_base + kb - a_.buf[0]);
    for (const NetEntry& e : L)
      if (fr::ifmap_bytes(e.l, acc_) >= (1u << dc.length_width_bits))
        c.fail("dma0.length_width_bits", "layer " + e.name + " streams " + std::to_string(fr::ifmap_bytes(e.l, acc_)) +
                                             " bytes per ofmap group, more than LENGTH can hold");
    // Input and weights, read before anything is simulated (a bad file exits 2).
    a_.fm = cnn_sys::input_maps(c, input, size_t{L[0].l.m} * L[0].l.h * L[0].l.w, seed);
    for (unsigned i = 0; i < L.size(); ++i) {
      const CnnReconfLayer& l = L[i].l;
      a_.w.emplace_back(size_t{l.n} * l.m * l.k * l.k);
      fw::cnn::SeededGen g(seed * 1000003ull + i + 1);
      g.weights(a_.w.back().data(), a_.w.back().size());
    }
    sys_->ps().cpu.set_firmware([this](Hal& hal) {
      fr::cnn_reconf_app(hal, sys_->xparams(), a_, r_, [this](const std::string& s) { env_.report_progress(s); },
                         [this] { return cnn_sys::ddr_bytes(sys_->ps()); });
    });
  }

  void trace(sc_core::sc_trace_file* tf) override { sys_->trace(tf); }

  void finish() override {
    StatsRegistry& s = env_.stats;
    const double mhz = sys_->clock_mhz("pl");
    double tconv = 0, tps = 0;
    std::ostringstream tab;
    tab << "layer M N HxW K S P pool | T_M T_N steps cycles time_ms GMACs util% DDR_MB GB/s\n";
    char line[320];
    std::vector<cnn_sys::Layer> ls;
    nlohmann::json& records = env_.extra["records"]["layers"] = nlohmann::json::array();
    for (const fr::LayerResult& r : r_.layers) {
      records.push_back(cnn_sys::layer_record(r.e.name, r.run, r.ddr_bytes));
      const CnnReconfLayer& l = r.e.l;
      const cnn_sys::Layer x{r.e.name, r.run.cycles, r.run.t_end_s - r.run.t_start_s, l.macs(),
                             double(l.tm(acc_)) * acc_.t_n * l.k * l.k, r.ddr_bytes};  // MACs per cycle of the CE pattern
      ls.push_back(x);
      tconv += x.t_s, tps += r.t_ps_s;
      std::snprintf(line, sizeof line, "%s %u %u %ux%u %u %u %u %s | %u %u %u %u %.3f %.3f %.1f %.2f %.3f\n",
                    r.e.name.c_str(), l.m, l.n, l.h, l.w, l.k, l.stride, l.pad,
                    l.pool ? "max2" : r.e.ps_pool3 ? "max3(PS)" : "-", r.run.tm, acc_.t_n, r.run.steps,
                    x.cycles, x.t_s * 1e3, x.macs / 1e9, x.util() * 100, x.ddr_bytes / 1e6, x.gbps());
      tab << line;
      cnn_sys::layer_stats(s, x, "Config IP CYCLES register", "MACs / (cycles x T_M x T_N x K^2)");
      const std::string p = "layers." + r.e.name;
      s.value(p + ".k", l.k, "1", "kernel size");
      s.value(p + ".t_m", r.run.tm, "1", "effective T_M (TM register)");
      s.value(p + ".t_n", acc_.t_n, "1", "effective T_N (CEs)");
      s.value(p + ".steps", r.run.steps, "1", "ceil(M/T_M) x N/T_N (STEPS register)");
      s.value(p + ".ps_ms", r.t_ps_s * 1e3, "ms", "PS pooling / re-packing before the layer");
    }
    const cnn_sys::Totals t = cnn_sys::totals(ls);
    cnn_sys::total_stats(s, t, tconv, "CONV layers on the accelerator: sum of programming-to-DONE times", sys_->ps(),
                         mhz, r_.verify_errors);
    cnn_sys::layers_busy_share(s, a_.inst.cnn, ls, mhz, "T_M T_N K^2");
    const double gops = tconv > 0 ? 2.0 * t.macs / tconv / 1e9 : 0;
    s.value("t_ps_ms", tps * 1e3, "ms", "PS work between layers (3x3/3 pooling, re-packing)");
    s.value("t_total_ms", (tconv + tps) * 1e3, "ms", "CONV + PS work between layers");
    s.value("dsps", acc_.dsps(), "DSP", "T_N x (ConvMACs x 32 + final chain + 1); 1048 for 8 CEs of 4 ConvMACs");
    s.value("gops_per_dsp", tconv > 0 ? gops / acc_.dsps() : 0, "GOP/s/DSP", "density efficiency DE (2 ops/MAC)");

    auto& d = env_.extra["details"];
    d["layers"] = tab.str();
    std::ostringstream st;
    const auto& c = sys_->ip<CnnReconf>(a_.inst.cnn).core;
    const auto& mv = sys_->ip<AxiDma>(a_.inst.dma0).core.mm2s_mover();
    st << "cnn_reconf: busy=" << c.busy_cycles << " shift=" << c.shift_cycles << " hold=" << c.hold_cycles
       << " in_starve=" << c.in_starve_cycles << " kernel_wait=" << c.kernel_wait_cycles
       << " out_stall=" << c.out_stall_cycles << " drain=" << c.drain_cycles << "; dma0.mm2s fifo_full="
       << mv.fifo_full_cycles << " stream_stall=" << mv.stream_stall_cycles << ";";
    for (const std::string& in : {a_.inst.dma0, a_.inst.dma1}) {
      const std::string port = sys_->port_of(in, "m_axi_mm2s");
      st << " " << port << ".stall=" << cnn_sys::port_stall_cycles(sys_->ps(), port);
    }
    d["stalls"] = st.str();
    char b[512];
    std::snprintf(b, sizeof b, "CONV %.2f ms at %.0f MHz: %.1f GOP/s (2 ops/MAC, %.2f GOP), DE %.3f GOP/s/DSP (%u DSPs)",
                  tconv * 1e3, mhz, gops, 2.0 * t.macs / 1e9, tconv > 0 ? gops / acc_.dsps() : 0, acc_.dsps());
    d["R1"] = b;
    d["R4"] = b;
    std::snprintf(b, sizeof b, "CONV %.2f ms (%.1f fps), PS 3x3/3 pooling + re-packing %.2f ms", tconv * 1e3,
                  tconv > 0 ? 1 / tconv : 0, tps * 1e3);
    d["R2"] = b;
    std::snprintf(b, sizeof b, "DDR peak (per layer) %.2f GB/s, average %.2f GB/s", t.peak_gbps, tconv > 0 ? t.ddr / tconv / 1e9 : 0);
    d["R3"] = b;
    d["resources"] = cnn_sys::resources(acc_);
    std::ostringstream t53;
    t53 << "W=224: ours";
    for (unsigned k : {3u, 5u, 7u}) {
      const LineBufferBram o = reconf_line_buffer_bram(k, 224, acc_.k_max);
      t53 << " k" << k << "=" << o.actual_kbits() << " (theory " << std::round(o.kbits() * 100) / 100 << ", under "
          << std::round(o.underutilization() * 1000) / 10 << "%)";
    }
    t53 << "; traditional";
    for (unsigned k : {3u, 5u, 7u}) {
      const LineBufferBram o = traditional_line_buffer_bram(k, 224);
      t53 << " k" << k << "=" << o.actual_kbits() << " (under " << std::round(o.underutilization() * 1000) / 10 << "%)";
    }
    t53 << " kbits";
    d["R5"] = t53.str();
    if (r_.verify_errors)
      throw std::runtime_error("cnn_reconf: " + std::to_string(r_.verify_errors) + " ofmap bytes differ from the reference");
  }

 private:
  ScenarioEnv& env_;
  CnnReconfConfig acc_;
  fr::AppParams a_;
  fr::AppResult r_;
  std::unique_ptr<bd::System> sys_;
};

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "cnn_reconf", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new CnnReconfScenario(env));
  });
}
