// cnn_vgg16: the SIMD CNN accelerator system of Figure 5.12 (thesis sections 5.2-5.3) running
// VGG-16 (or a smaller network given in the config). The hardware is the block design
// scenarios/designs/cnn_vgg16[_tn<T_N>].ini (four AXI DMAs streaming ifmap pairs through the
// AXIS combiner into the accelerator, the ofmaps through AXIS-Broadcaster1 into the S2MM
// channels, the kernel DMA into Store Kernels); the firmware (firmware/apps/cnn_vgg16) runs the
// layers, then FC layers + softmax on the PS (NEON of Figure 5.11, a tuned NEON GEMV, and
// plain) with the cost model. Reports per layer cycles, time, MACs, utilisation, DDR bytes and
// GB/s; totals CONV time, FC time, GOP/s, fps, DDR bandwidth, stalls.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/apps/cnn_vgg16/cnn_vgg16_app.h"
#include "ip/axi_dma/axi_dma.h"
#include "ip/cnn_simd/cnn_simd.h"
#include "platform/sc/run_report.h"
#include "scenarios/common/cnn_layer_spec.h"
#include "scenarios/common/cnn_system.h"

namespace {

using namespace zvp;
namespace cn = zvp::fw::cnn;

class CnnVgg16 final : public Scenario {
 public:
  explicit CnnVgg16(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    cnn_sys::device_budgets(c, "accel");
    acc_ = read_cnn_simd_config(c, "accel", CnnSimdConfig::xc7z020());
    // T_M/2 ifmap-pair DMAs (32-bit streams into the AXIS combiner), T_N/2 of them with S2MM.
    const unsigned ndma = acc_.t_m / 2;
    if (acc_.t_n > acc_.t_m)
      c.fail("accel.t_n", "at most T_M = " + std::to_string(acc_.t_m) + ": one 32-bit S2MM stream per ifmap DMA (T_N/2 <= T_M/2)");
    const std::string net = c.get_string("net.network", "vgg16", {"vgg16", "custom"}, "VGG-16, or the layers of net.layers");
    const char* const kLayers = "16x16x16-8p";
    const std::string spec = c.get_string("net.layers", kLayers, {}, "custom network: HxWxM-N[p],... (p = 2x2 max pooling)");
    // A network of its own ignores net.layers: a value other than the default is a mistake.
    if (net != "custom" && spec != kLayers)
      c.fail("net.layers", "only with net.network = custom (net.network = " + net + " has its own layers)");
    auto& L = a_.layers;
    L = net == "vgg16" ? cn::vgg16_conv_layers() : cnn_spec::parse_layers(c, "net.layers", spec);
    const unsigned nconv = static_cast<unsigned>(c.get_int("net.conv_layers", 0, 0, 1000, "run only the first N CONV layers (0 = all)"));
    if (nconv > L.size()) c.fail("net.conv_layers", "more than the network's " + std::to_string(L.size()) + " layers");
    if (nconv) L.resize(nconv);
    const bool full_vgg = net == "vgg16" && (nconv == 0 || nconv == 13);
    // Pooling of a layer whose ofmap rows hold an odd number of pairs (conv5_3: 14 -> 7) cannot
    // be packed two per word by the Pooling module: the PS pools the last layer's ofmaps.
    if (L.back().pool && (L.back().w / 2) % 2) L.back().pool = false, a_.ps_pool = true;
    // A tile size that does not divide a layer is the tile key's fault, not the layer table's.
    unsigned n_gcd = 0;
    for (const cn::ConvLayer& l : L) n_gcd = std::gcd(n_gcd, l.n);
    for (const cn::ConvLayer& l : L)
      if (l.n % acc_.t_n) {
        std::string ok;
        for (unsigned t = 2; t <= std::min(n_gcd, 8u); t += 2) {
          CnnSimdConfig x = acc_;
          x.t_n = t;
          if (n_gcd % t == 0 && x.dsps() <= x.dsp_budget && x.bram().bram36() <= x.bram36_budget)
            ok += (ok.empty() ? "" : ", ") + std::to_string(t);
        }
        c.fail("accel.t_n", "does not divide N = " + std::to_string(l.n) + " of layer " + l.name +
                                " (ofmaps are produced T_N at a time); accepted for this network and " +
                                std::to_string(acc_.dsp_budget) + " DSPs, " + std::to_string(acc_.bram36_budget) +
                                " RAMB36: " + (ok.empty() ? "none" : ok));
      }
    const std::string layers_key = net == "vgg16" ? "net.network" : "net.layers";
    for (size_t i = 0; i < L.size(); ++i) {
      const cn::ConvLayer& l = L[i];
      CnnLayerParams p;
      p.m = l.m, p.n = l.n, p.h = l.h, p.w = l.w, p.k = l.k, p.shift = l.shift;
      p.pool = l.pool ? cnn_ref::Pool::kMax : cnn_ref::Pool::kNone;
      try {
        p.validate(acc_);
      } catch (const std::invalid_argument& e) {
        c.fail(layers_key, "layer " + l.name + ": " + e.what());
      }
      if (i && (l.m != L[i - 1].n || l.h != L[i - 1].ho() || l.w != L[i - 1].wo()))
        c.fail(layers_key, "layer " + l.name + " does not take the ofmaps of the layer before");
    }
    a_.seed = static_cast<uint64_t>(c.get_int("net.seed", 1, 0, 1ll << 40, "seed of weights and input"));
    const std::string weights = c.get_input_file("net.weights_file", "", "CONV weight file (format: firmware/cnn/cnn_net.h); empty = seeded");
    const std::string input = c.get_input_file("net.input_file", "", "raw uint8 input [M][H][W] of the first layer; empty = seeded");
    a_.output_file = c.get_output_file("net.output_file", "", "writes the last CONV ofmaps here, raw uint8 [N][H][W]");
    a_.verify = c.get_bool("net.verify", true, "compare every layer's DDR output with cnn_ref");
    a_.fc = cnn_spec::parse_fc(c, "net.fc", c.get_string("net.fc", net == "vgg16" ? "vgg16" : "none", {}, "FC layers on the PS: vgg16, none or IN-OUT,..."));
    auto& fc = a_.fc;
    const unsigned fc_in = L.back().n * L.back().ho() * L.back().wo() / (a_.ps_pool ? 4 : 1);
    if (!fc.empty() && fc[0].inputs != fc_in)
      c.fail("net.fc", "first FC layer takes " + std::to_string(fc[0].inputs) + " inputs, the last CONV layer gives " + std::to_string(fc_in));
    for (size_t i = 0; i < fc.size(); ++i) {
      unsigned lg = 0;
      while ((1u << lg) < fc[i].inputs) ++lg;
      fc[i].quant_shift = 5 + (lg + 1) / 2;
      if (i && fc[i].inputs != fc[i - 1].outputs) c.fail("net.fc", "FC layers do not chain");
      try {
        fc[i].validate();
      } catch (const std::invalid_argument& e) {
        c.fail("net.fc", e.what());
      }
    }
    if (!fc.empty() && fc.back().outputs % 8) c.fail("net.fc", "the last FC layer's outputs must be a multiple of 8 (NEON softmax)");
    a_.fc_plain = c.get_bool("net.fc_plain", true, "also run the plain (non-NEON) FC code (N8)");
    a_.fc_kernel = c.get_string("net.fc_kernel", "figure_5_11", {"figure_5_11", "gemv"},
                                "NEON FC kernel of t_fc_softmax_ms: figure_5_11 (as printed) or gemv "
                                "(4 rows per input load, vmull/vmlal + vpadal); both are run and reported") == "gemv"
                       ? FcKernel::kGemv : FcKernel::kFigure511;
    a_.softmax_nf = static_cast<unsigned>(c.get_int("net.softmax_nf", 4, 1, 15, "fractional bits nf of eq. 18"));
    thesis_gop_ = c.get_double("report.thesis_gop_per_pass", 0, 0, 1000, "operations per VGG-16 CONV pass as the thesis counts them (GOP); 0 = not reported");
    if (!full_vgg) thesis_gop_ = 0;  // the count is of the whole VGG-16 pass
    a_.inst.dma.resize(ndma);
    for (unsigned p = 0; p < ndma; ++p)
      a_.inst.dma[p] = c.get_string("system.dma" + std::to_string(p), "dma" + std::to_string(p), {},
                                    "the design's AXI DMA instance of ifmap pair stream " + std::to_string(p));
    a_.inst.kernel_dma = c.get_string("system.kernel_dma", "kernel_dma", {}, "the design's AXI DMA instance feeding Store Kernels");
    a_.inst.cnn = c.get_string("system.cnn", "cnn", {}, "the design's cnn_simd instance");

    // Weights and input, read before anything is simulated (bad files exit 2).
    if (!weights.empty()) {
      try {
        a_.w = cn::load_weight_file(weights, L);
      } catch (const cn::WeightFileError& e) {
        throw ConfigError(std::string("net.weights_file: ") + e.what());
      }
    } else {
      for (unsigned i = 0; i < L.size(); ++i) a_.w.push_back(cn::generate_conv_weights(L[i], a_.seed, i));
    }
    a_.fm = cnn_sys::input_maps(c, input, size_t{L[0].m} * L[0].h * L[0].w, a_.seed);

    // Memory: two feature-map buffers of T_M/2 regions, then the kernels.
    uint64_t reg = 0;
    for (const auto& l : L)
      reg = std::max({reg, cn::region_bytes(l.m, l.h, l.w, ndma), cn::region_bytes(l.n, l.ho(), l.wo(), ndma)});
    reg = (reg + 0xFFFFF) & ~0xFFFFFull;
    const uint64_t fbase = 0x01000000;
    for (unsigned p = 0; p < ndma; ++p) {
      a_.buf[0].region[p] = fbase + p * reg;
      a_.buf[1].region[p] = fbase + (ndma + p) * reg;
    }
    a_.buf[0].n = a_.buf[1].n = ndma;
    a_.kern_base = fbase + 2 * ndma * reg;
    uint64_t kb = 0;
    for (const auto& l : L) {
      const unsigned steps = (l.m + acc_.t_m - 1) / acc_.t_m * (l.n / acc_.t_n);
      kb += (uint64_t{steps} * cnn_layout::kernel_block_words(l.k, acc_.t_m, acc_.t_n) * 8 + 4095) & ~4095ull;
    }
    if (a_.kern_base + kb > 0x30000000)  // the CPU cost model's traffic region starts there
      c.fail("net.layers", "feature maps and kernels need more than 768 MB of DRAM");

    // The shipped design of these tile sizes: cnn_vgg16[_tm<T_M>][_tn<T_N>].ini (T_M = 8, T_N = T_M:
    // none), or the one bd.file names.
    const std::string design = "cnn_vgg16" + (acc_.t_m == 8 ? std::string() : "_tm" + std::to_string(acc_.t_m)) +
                               (acc_.t_n == acc_.t_m ? std::string() : "_tn" + std::to_string(acc_.t_n)) + ".ini";
    if (!c.has_value("bd.file") && !std::ifstream(bd::designs_dir() + "/" + design))
      c.fail("accel.t_m", "no shipped design for T_M = " + std::to_string(acc_.t_m) + ", T_N = " + std::to_string(acc_.t_n) +
                              " (scenarios/designs/" + design + "): name one with bd.file");
    sys_ = cnn_sys::build(env, design, 150);
    sys_->declare_dram_region("the feature maps and kernels", fbase, a_.kern_base + kb - fbase);
    std::vector<std::string> dmas = a_.inst.dma;
    dmas.push_back(a_.inst.kernel_dma);
    for (const std::string& in : dmas)
      if (!sys_->has_ip(in) || sys_->type_of(in) != "axi_dma") c.fail("system.dma0", "the design has no axi_dma instance '" + in + "'");
    if (!sys_->has_ip(a_.inst.cnn) || sys_->type_of(a_.inst.cnn) != "cnn_simd") c.fail("system.cnn", "the design has no cnn_simd instance '" + a_.inst.cnn + "'");
    const CnnSimdConfig built = sys_->ip<CnnSimd>(a_.inst.cnn).core.config();
    if (built.t_m != acc_.t_m || built.t_n != acc_.t_n)
      c.fail("bd." + a_.inst.cnn + ".params", "the firmware is built for the tile sizes of [accel]");
    a_.t_m = acc_.t_m, a_.t_n = acc_.t_n;
    sys_->ps().cpu.set_firmware([this](Hal& hal) {
      cn::cnn_vgg16_app(hal, sys_->xparams(), a_, r_, [this](const std::string& s) { env_.report_progress(s); },
                        [this] { return cnn_sys::ddr_bytes(sys_->ps()); });
    });
  }

  void trace(sc_core::sc_trace_file* tf) override { sys_->trace(tf); }

  void finish() override {
    StatsRegistry& s = env_.stats;
    const double mhz = sys_->clock_mhz("pl");
    std::ostringstream tab;
    tab << "layer M N HxW pool | cycles time_ms MMACs util% DDR_MB GB/s\n";
    char line[256];
    std::vector<cnn_sys::Layer> ls;
    for (const cn::LayerResult& r : r_.layers) {
      const cnn_sys::Layer x{r.l.name, r.run.cycles, r.run.t_end_s - r.run.t_start_s, r.l.macs(),
                             double(2ull * r.l.k * r.l.k * acc_.t_m * acc_.t_n), r.ddr_bytes};
      ls.push_back(x);
      std::snprintf(line, sizeof line, "%s %u %u %ux%u %s | %u %.3f %.1f %.1f %.2f %.3f\n", r.l.name.c_str(), r.l.m,
                    r.l.n, r.l.h, r.l.w, r.l.pool ? "max" : "-", x.cycles, x.t_s * 1e3, x.macs / 1e6, x.util() * 100,
                    x.ddr_bytes / 1e6, x.gbps());
      tab << line;
      cnn_sys::layer_stats(s, x, "accelerator CYCLES register", "MACs / (cycles x 2 K^2 T_M T_N)");
    }
    const auto& R = r_.layers;
    nlohmann::json layers = nlohmann::json::array();  // per-layer records, PS timer
    for (const cn::LayerResult& r : R) layers.push_back(cnn_sys::layer_record(r.l.name, r.run, r.ddr_bytes));
    env_.extra["records"]["layers"] = layers;
    const double tconv = R.empty() ? 0 : R.back().run.t_end_s - R.front().run.t_start_s;
    const cnn_sys::Totals t = cnn_sys::totals(ls);
    cnn_sys::total_stats(s, t, tconv, "CONV layers: first layer programmed to last DONE", sys_->ps(), mhz, r_.verify_errors);
    cnn_sys::layers_busy_share(s, a_.inst.cnn, ls, mhz, "2 K^2 T_M T_N");
    s.value("gops_thesis_count", tconv > 0 ? thesis_gop_ / tconv : 0, "GOP/s", "report.thesis_gop_per_pass / CONV time");
    s.value("utilisation", t.cycles ? double(t.macs) / (double(t.cycles) * 18.0 * acc_.t_m * acc_.t_n) : 0, "1",
            "CONV MACs / (cycles x 2 x 9 x T_M x T_N)");
    const bool gemv = a_.fc_kernel == FcKernel::kGemv;
    const double neon = r_.t_fc_neon_s, other = r_.t_fc_other_s, plain = r_.t_fc_plain_s;
    s.value("t_fc_softmax_ms", neon * 1e3, "ms", "FC layers + softmax, NEON code of net.fc_kernel");
    s.value("t_fc_softmax_fig511_ms", (gemv ? other : neon) * 1e3, "ms", "FC layers + softmax, NEON kernel of Figure 5.11 as printed");
    s.value("t_fc_softmax_gemv_ms", (gemv ? neon : other) * 1e3, "ms", "FC layers + softmax, tuned NEON GEMV kernel (4 rows per input load)");
    s.value("t_fc_softmax_plain_ms", plain * 1e3, "ms", "FC layers + softmax, plain code");
    s.value("fc_neon_time_reduction_pct", plain > 0 ? 100.0 * (1 - neon / plain) : 0, "%", "NEON time lower than plain by");
    s.value("t_total_ms", (tconv + neon) * 1e3, "ms", "CONV + FC + softmax");
    s.value("fc_mismatch", double(r_.fc_mismatch), "values", "NEON FC/softmax results that differ from the plain code");
    std::ostringstream st;
    st << "stall cycles per DMA (MM2S fifo_full / S2MM stream-starve ...) and port:";
    for (const std::string& d : a_.inst.dma) {
      const auto& mv = sys_->ip<AxiDma>(d).core.mm2s_mover();
      const std::string port = sys_->port_of(d, "m_axi_mm2s");
      st << " " << d << ".mm2s issue_stall=" << mv.issue_stall_cycles << " fifo_full=" << mv.fifo_full_cycles
         << " stream_stall=" << mv.stream_stall_cycles << ";";
      st << " " << port << ".stall=" << cnn_sys::port_stall_cycles(sys_->ps(), port) << ";";
    }
    for (unsigned p = 0; p < DdrController::kPorts; ++p) st << " ddr_port" << p << ".wait=" << sys_->ps().ddr.port_stats(p).wait_cycles << ";";
    const auto& core = sys_->ip<CnnSimd>(a_.inst.cnn).core;
    st << " cnn.in_starve=" << core.in_starve_cycles << " cnn.out_stall=" << core.out_stall_cycles
       << " cnn.kernel_wait=" << core.kernel_wait_cycles;
    auto& d = env_.extra["details"];
    d["layers"] = tab.str();
    d["stalls"] = st.str();
    char b[512];
    const double gops = tconv > 0 ? 2.0 * t.macs / tconv / 1e9 : 0;
    std::snprintf(b, sizeof b, "CONV %.1f ms at %.0f MHz: %.2f GOP/s (2 ops/MAC, %.2f GOP), %.2f GOP/s (%.2f GOP per pass as the thesis counts)",
                  tconv * 1e3, mhz, gops, 2.0 * t.macs / 1e9, tconv > 0 ? thesis_gop_ / tconv : 0, thesis_gop_);
    d["N3"] = b;
    d["N6"] = b;
    std::snprintf(b, sizeof b, "DDR peak (per layer) %.2f GB/s, average %.2f GB/s, device peak %.2f GB/s", t.peak_gbps,
                  tconv > 0 ? t.ddr / tconv / 1e9 : 0, sys_->ps().ddr.params().peak_bytes_per_s() / 1e9);
    d["N4"] = b;
    d["resources"] = cnn_sys::resources(acc_);
    std::snprintf(b, sizeof b, "FC+softmax NEON %.1f ms, plain %.1f ms", neon * 1e3, plain * 1e3);
    d["N8"] = b;
    std::snprintf(b, sizeof b, "FC+softmax NEON: Figure 5.11 kernel %.1f ms, tuned GEMV kernel %.1f ms (t_fc_softmax_ms: %s)",
                  (gemv ? other : neon) * 1e3, (gemv ? neon : other) * 1e3, gemv ? "gemv" : "figure_5_11");
    d["N2"] = b;
    if (r_.verify_errors || r_.fc_mismatch)
      throw std::runtime_error("cnn_vgg16: " + std::to_string(r_.verify_errors) + " ofmap bytes differ from cnn_ref, " +
                               std::to_string(r_.fc_mismatch) + " FC values differ from the plain code");
  }

 private:
  ScenarioEnv& env_;
  CnnSimdConfig acc_;
  cn::AppParams a_;
  cn::AppResult r_;
  double thesis_gop_ = 0;
  std::unique_ptr<bd::System> sys_;
};

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "cnn_vgg16", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new CnnVgg16(env));
  });
}
