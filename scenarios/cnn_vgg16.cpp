// cnn_vgg16: the SIMD CNN accelerator system of Figure 5.12 (thesis sections 5.2-5.3) running
// VGG-16 (or a smaller network given in the config). The hardware is the block design
// scenarios/designs/cnn_vgg16[_tn<T_N>].ini (four AXI DMAs streaming ifmap pairs through the
// AXIS combiner into the accelerator, the ofmaps through AXIS-Broadcaster1 into the S2MM
// channels, the kernel DMA into Store Kernels); the firmware (firmware/apps/cnn_vgg16) runs the
// layers, then FC layers + softmax on the PS (NEON of Figure 5.11, a tuned NEON GEMV, and
// plain) with the cost model, or (cpu.mode = iss) as the compiled Cortex-A9 program of
// firmware/apps/cnn_vgg16/cnn_vgg16_arm.cpp. Reports per layer cycles, time, MACs, utilisation, DDR bytes and
// GB/s; totals CONV time, FC time, GOP/s, fps, DDR bandwidth, stalls.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/apps/cnn_vgg16/cnn_vgg16_abi.h"
#include "firmware/apps/cnn_vgg16/cnn_vgg16_app.h"
#include "ip/axi_dma/axi_dma.h"
#include "ip/cnn_simd/cnn_simd.h"
#include "platform/sc/run_report.h"
#include "scenarios/common/cnn_layer_spec.h"
#include "scenarios/common/cnn_system.h"
#include "scenarios/common/iss_program.h"
#include "platform/sim/output_file.h"

namespace {

using namespace zvp;
namespace cn = zvp::fw::cnn;

// 32-bit FNV-1a of n bytes.
uint32_t checksum(const void* p, size_t n) {
  uint32_t h = 2166136261u;
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<const uint8_t*>(p)[i]) * 16777619u;
  return h;
}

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
    seed_ = static_cast<uint64_t>(c.get_int("net.seed", 1, 0, 1ll << 40, "seed of weights and input"));
    const std::string weights = c.get_input_file("net.weights_file", "", "CONV weight file (format: firmware/cnn/cnn_net.h); empty = seeded");
    const std::string input = c.get_input_file("net.input_file", "", "raw uint8 input [M][H][W] of the first layer; empty = seeded");
    output_file_ = c.get_output_file("net.output_file", "", "writes the last CONV ofmaps here, raw uint8 [N][H][W]");
    verify_ = c.get_bool("net.verify", true, "compare every layer's DDR output with cnn_ref");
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
        w_ = cn::load_weight_file(weights, L);
      } catch (const cn::WeightFileError& e) {
        throw ConfigError(std::string("net.weights_file: ") + e.what());
      }
    } else {
      for (unsigned i = 0; i < L.size(); ++i) w_.push_back(cn::generate_conv_weights(L[i], seed_, i));
    }
    fm_ = cnn_sys::input_maps(c, input, size_t{L[0].m} * L[0].h * L[0].w, seed_);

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
    kern_base_ = fbase + 2 * ndma * reg;
    uint64_t kb = 0;
    for (const auto& l : L) {
      const unsigned steps = (l.m + acc_.t_m - 1) / acc_.t_m * (l.n / acc_.t_n);
      kb += (uint64_t{steps} * cnn_layout::kernel_block_words(l.k, acc_.t_m, acc_.t_n) * 8 + 4095) & ~4095ull;
    }
    // In ISS mode the FC weights follow the kernels (the program reads them from DDR).
    uint64_t fcb = 0;
    for (const FcLayerShape& f : fc) fcb += (uint64_t{f.inputs} * f.outputs + 4095) & ~4095ull;
    if (kern_base_ + kb > 0x30000000)  // the CPU cost model's traffic region starts there
      c.fail("net.layers", "feature maps and kernels need more than 768 MB of DRAM");

    // The shipped design of these tile sizes: cnn_vgg16[_tm<T_M>][_tn<T_N>].ini (T_M = 8, T_N = T_M:
    // none), or the one bd.file names.
    const std::string design = "cnn_vgg16" + (acc_.t_m == 8 ? std::string() : "_tm" + std::to_string(acc_.t_m)) +
                               (acc_.t_n == acc_.t_m ? std::string() : "_tn" + std::to_string(acc_.t_n)) + ".ini";
    if (!c.has_value("bd.file") && !std::ifstream(bd::designs_dir() + "/" + design))
      c.fail("accel.t_m", "no shipped design for T_M = " + std::to_string(acc_.t_m) + ", T_N = " + std::to_string(acc_.t_n) +
                              " (scenarios/designs/" + design + "): name one with bd.file");
    sys_ = cnn_sys::build(env, design, 150);
    sys_->declare_dram_region("the feature maps and kernels", fbase, kern_base_ + kb - fbase);
    std::vector<std::string> dmas = a_.inst.dma;
    dmas.push_back(a_.inst.kernel_dma);
    for (const std::string& in : dmas)
      if (!sys_->has_ip(in) || sys_->type_of(in) != "axi_dma") c.fail("system.dma0", "the design has no axi_dma instance '" + in + "'");
    if (!sys_->has_ip(a_.inst.cnn) || sys_->type_of(a_.inst.cnn) != "cnn_simd") c.fail("system.cnn", "the design has no cnn_simd instance '" + a_.inst.cnn + "'");
    const CnnSimdConfig built = sys_->ip<CnnSimd>(a_.inst.cnn).core.config();
    if (built.t_m != acc_.t_m || built.t_n != acc_.t_n)
      c.fail("bd." + a_.inst.cnn + ".params", "the firmware is built for the tile sizes of [accel]");
    a_.t_m = acc_.t_m, a_.t_n = acc_.t_n;
    if (iss_.configure(c, ZVP_ARM_FIRMWARE_DIR, "cnn_vgg16", sys_->ps(), {"zvp_cnn_vgg16_params"})) {
      fc_base_ = (kern_base_ + kb + 0xFFFFF) & ~0xFFFFFull;
      if (fcb) sys_->declare_dram_region("the FC weights", fc_base_, fcb);
      iss_.declare_image(*sys_);
      setup_iss(c);
      return;
    }
    sys_->ps().cpu.set_firmware([this](Hal& hal) {
      prepare(hal);
      cn::cnn_vgg16_app(hal, sys_->xparams(), a_, r_, hooks(hal));
      write_output();
    });
  }

  // The weights and the input in DDR (and the FC weights in host memory), before the measured
  // part in both modes.
  void prepare(Hal& hal) {
    cn::download(hal, a_.layers, w_, fm_, a_.buf[0], kern_base_, a_.t_m, a_.t_n, a_.kern_addr, a_.kern_bytes);
    fcw_ = cn::fc_weights(a_.fc, seed_);
    a_.fc_w.clear();
    for (const auto& v : fcw_) a_.fc_w.push_back(v.data());
    cur_ = fm_;
    ddr_.assign(a_.layers.size(), 0);
  }

  // Outside the firmware's measured work (free in both modes): the DDR bytes of each layer and,
  // with net.verify, its ofmaps in DDR against cnn_ref on the maps the layer read.
  void on_layer(Hal& hal, unsigned i, bool done) {
    const uint64_t b = cnn_sys::ddr_bytes(sys_->ps());
    if (!done) {
      ddr0_ = b;
      return;
    }
    ddr_.at(i) = b - ddr0_;
    if (!verify_) return;
    const cn::ConvLayer& l = a_.layers[i];
    std::vector<uint8_t> got = cn::fetch_fmaps(hal, a_.buf[(i + 1) & 1], l.n, l.ho(), l.wo());
    const std::vector<uint8_t> ref = cnn_ref::conv_layer(cur_, w_[i], l.m, l.n, l.h, l.w, l.k, l.shift,
                                                         l.pool ? cnn_ref::Pool::kMax : cnn_ref::Pool::kNone);
    for (size_t k = 0; k < ref.size(); ++k) verify_errors_ += ref[k] != got[k];
    cur_ = std::move(got);
  }
  cn::AppHooks hooks(Hal& hal) {
    cn::AppHooks h;
    h.progress = [this](const std::string& s) { env_.report_progress(s); };
    h.layer = [this, &hal](unsigned i, bool done) { on_layer(hal, i, done); };
    return h;
  }
  void write_output() {
    for (size_t i = 0; i < r_.layers.size(); ++i) r_.layers[i].ddr_bytes = ddr_.at(i);
    if (output_file_.empty()) return;  // the accelerator's last ofmaps (before PS pooling)
    const std::vector<uint8_t>& v = r_.last_ofmaps;
    const std::string why = write_file_atomic(output_file_, std::string(reinterpret_cast<const char*>(v.data()), v.size()));
    if (!why.empty()) throw std::runtime_error("net.output_file '" + output_file_ + "': cannot be written: " + why);
  }

  // cpu.mode = iss: cnn_vgg16_app compiled for the Cortex-A9 (firmware/apps/cnn_vgg16/
  // cnn_vgg16_arm.cpp): the layer scheduling and the FC layers + softmax are the executed code.
  // The FC weights are downloaded to DDR after the kernels; the program's marks 2i / 2i + 1 are
  // layer i's start and end (on_layer).
  void setup_iss(Config& c) {
    if (a_.fc.size() > ZVP_CNN_MAX_FC) c.fail("net.fc", "the ARM program takes at most " + std::to_string(ZVP_CNN_MAX_FC) + " FC layers");
    if (a_.layers.size() > ZVP_CNN_MAX_LAYERS)
      c.fail("net.layers", "the ARM program takes at most " + std::to_string(ZVP_CNN_MAX_LAYERS) + " CONV layers");
    a_iss_ = std::make_unique<zvp_cnn_vgg16_params>();
    zvp_cnn_vgg16_params& p = *a_iss_;
    std::memset(&p, 0, sizeof p);
    p.dmas = static_cast<uint32_t>(a_.inst.dma.size());
    for (uint32_t i = 0; i < p.dmas; ++i)
      IssProgram::put_name(c, p.dma[i], sizeof p.dma[i], a_.inst.dma[i], "system.dma" + std::to_string(i));
    IssProgram::put_name(c, p.kernel_dma, sizeof p.kernel_dma, a_.inst.kernel_dma, "system.kernel_dma");
    IssProgram::put_name(c, p.cnn, sizeof p.cnn, a_.inst.cnn, "system.cnn");
    p.t_m = a_.t_m, p.t_n = a_.t_n;
    for (unsigned b = 0; b < 2; ++b)
      for (uint32_t i = 0; i < p.dmas; ++i) p.buf[b][i] = static_cast<uint32_t>(a_.buf[b].region[i]);
    p.layers = static_cast<uint32_t>(a_.layers.size());
    for (uint32_t i = 0; i < p.layers; ++i) {
      const cn::ConvLayer& l = a_.layers[i];
      zvp_cnn_conv_layer& q = p.layer[i];
      IssProgram::put_name(c, q.name, sizeof q.name, l.name, "net.layers");
      q.m = l.m, q.n = l.n, q.h = l.h, q.w = l.w, q.k = l.k, q.pool = l.pool, q.shift = l.shift;
    }
    p.ps_pool = a_.ps_pool;
    p.fc_layers = static_cast<uint32_t>(a_.fc.size());
    p.fc_kernel = a_.fc_kernel == FcKernel::kGemv;
    p.fc_plain = a_.fc_plain;
    p.softmax_nf = a_.softmax_nf;
    iss_.set_xparams(sys_->xparams());
    sys_->ps().cpu.set_firmware([this](Hal& hal) {
      prepare(hal);
      zvp_cnn_vgg16_params& q = *a_iss_;
      uint64_t fa = fc_base_;
      for (size_t i = 0; i < a_.fc.size(); ++i) {
        fc_gemv_check_weights(a_.fc[i], fcw_[i].data());  // the GEMV kernel runs too
        const FcLayerShape& f = a_.fc[i];
        q.fc[i] = {f.inputs, f.outputs, f.quant_shift, f.input_in_dram, static_cast<uint32_t>(fa)};
        hal.load_ddr(fa, fcw_[i].data(), fcw_[i].size());
        fa += (fcw_[i].size() + 4095) & ~4095ull;
      }
      for (uint32_t i = 0; i < q.layers; ++i) {
        q.layer[i].kern_addr = static_cast<uint32_t>(a_.kern_addr[i]);
        q.layer[i].kern_bytes = static_cast<uint32_t>(a_.kern_bytes[i]);
      }
      iss_.write("zvp_cnn_vgg16_params", q);
      iss_.iss().set_hooks([this](const std::string& s) { env_.report_progress(s); },
                           [this, &hal](int m) { on_layer(hal, static_cast<unsigned>(m) / 2, m & 1); });
      env_.report_progress("ARM program " + iss_.params().elf);
      iss_.run(hal);
      for (size_t i = 0; i < a_.layers.size(); ++i) {
        cn::LayerResult r;
        r.l = a_.layers[i];
        r.run = iss_.output<cn::LayerRun>(ZVP_CNN_LAYER_RUN, i).at(0);
        r_.layers.push_back(r);
      }
      r_.last_ofmaps = iss_.output<uint8_t>(ZVP_CNN_LAST_OFMAPS);
      if (!a_.fc.empty()) {
        r_.fc_out = iss_.output<int8_t>(ZVP_CNN_FC_OUT);
        r_.prob = iss_.output<float>(ZVP_CNN_PROB);
        const std::vector<double> t = iss_.output<double>(ZVP_CNN_FC_TIMES);
        r_.t_fc_neon_s = t.at(0), r_.t_fc_other_s = t.at(1), r_.t_fc_plain_s = t.at(2);
        r_.fc_mismatch = iss_.output<uint64_t>(ZVP_CNN_FC_MISMATCH).at(0);
      }
      write_output();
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
    cnn_sys::total_stats(s, t, tconv, "CONV layers: first layer programmed to last DONE", sys_->ps(), mhz, verify_errors_);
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
    if (!r_.prob.empty()) {
      const size_t cls = size_t(std::max_element(r_.prob.begin(), r_.prob.end()) - r_.prob.begin());
      s.value("fc_class", double(cls), "index", "the class of the highest softmax likelihood (NEON code of net.fc_kernel)");
      s.value("fc_output_checksum", double(checksum(r_.fc_out.data(), r_.fc_out.size()) ^ checksum(r_.prob.data(), 4 * r_.prob.size())),
              "1", "32-bit FNV-1a of the last FC layer's outputs XOR of its softmax's floats");
    }
    s.value("ofmaps_checksum", double(checksum(r_.last_ofmaps.data(), r_.last_ofmaps.size())), "1",
            "32-bit FNV-1a of the last CONV layer's ofmaps");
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
    if (iss_.enabled()) iss_.report(s);
    if (verify_errors_ || r_.fc_mismatch)
      throw std::runtime_error("cnn_vgg16: " + std::to_string(verify_errors_) + " ofmap bytes differ from cnn_ref, " +
                               std::to_string(r_.fc_mismatch) + " FC values differ from the plain code");
  }

 private:
  ScenarioEnv& env_;
  CnnSimdConfig acc_;
  cn::AppParams a_;
  cn::AppResult r_;
  std::vector<std::vector<int8_t>> w_, fcw_;  // CONV and FC weights
  std::vector<uint8_t> fm_, cur_;             // input maps; the maps the layer being checked read
  uint64_t seed_ = 1, kern_base_ = 0, fc_base_ = 0;
  bool verify_ = true;
  std::string output_file_;
  uint64_t verify_errors_ = 0, ddr0_ = 0;
  std::vector<uint64_t> ddr_;  // DDR bytes per layer
  IssProgram iss_;
  std::unique_ptr<zvp_cnn_vgg16_params> a_iss_;
  double thesis_gop_ = 0;
  std::unique_ptr<bd::System> sys_;
};

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "cnn_vgg16", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new CnnVgg16(env));
  });
}
