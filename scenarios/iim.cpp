// iim: the integral-image system of thesis section 3.5.3, in three modes ([run] mode):
//
//  standalone  the accelerator of Figure 3.20 alone (Table 3.4; design iim_standalone.ini): a
//              test bench in its clock feeds the 64-bit input stream and drains the four
//              outputs at full rate; the PS only programs it over GP0. fps = clock / FRAME_CYCLES.
//  system      the embedded system of Figure 3.22 (Table 3.5; design iim.ini, or iim_hp2.ini /
//              iim_hp1.ini for system.hp_ports = 2 / 1): four VDMA channels with the stride access
//              of Figure 3.23, an AXIS combiner, the accelerator, its four outputs back through the
//              S2MM channels. fps = frames per second in steady state (DONE to DONE).
//  sw          the software recursive IIM (eq. 9-10) on the PS (no PL): ip/iim/iim_sw.h counts
//              the instructions, Hal::compute charges them (cpu.mode = iss: the compiled loop
//              runs on the instruction-set simulator).
//
// The firmware is firmware/apps/iim, in native mode on the host, with cpu.mode = iss the same
// source compiled for the Cortex-A9 (firmware/apps/iim/iim_arm.cpp); every mode checks the
// result bit for bit against cv::integral.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "firmware/apps/iim/iim_abi.h"
#include "firmware/apps/iim/iim_app.h"
#include "ip/axi_vdma/axi_vdma.h"
#include "ip/iim/iim.h"
#include "platform/design/builder.h"
#include "platform/sc/run_report.h"
#include "platform/sc/scenario.h"
#include "platform/sim/image_read.h"
#include "scenarios/common/iim_report.h"
#include "scenarios/common/iss_program.h"

namespace {

using namespace zvp;

class IimScenario final : public Scenario {
 public:
  explicit IimScenario(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    mode_ = c.get_string("run.mode", "system", {"standalone", "system", "sw"},
                         "standalone accelerator (Table 3.4), embedded system (Figure 3.22) or "
                         "software on the PS");
    p_.frames = static_cast<unsigned>(c.get_int("run.frames", mode_ == "system" ? 3 : 1, 1, 255,
                                                "frames processed back to back"));
    pattern_ = c.get_string("frame.pattern", "random", {"random", "white", "ramp", "file"},
                            "input image: random bytes, all 255, a ramp, or frame.path");
    seed_ = static_cast<unsigned>(c.get_int("frame.seed", 1, 0, 1 << 30, "seed of the random image"));
    path_ = c.get_path("frame.path", "", "grey image file (frame.pattern = file), resized to the frame");
    p_.in_base = static_cast<uint64_t>(c.get_addr("frame.in_base", 0x10000000, 0x00080000, 0x3FFFFFFF,
                                                  "input frame in DRAM (8-bit pixels, row-major)"));
    p_.out_base = static_cast<uint64_t>(c.get_addr("frame.out_base", 0x18000000, 0x00080000, 0x3FFFFFFF,
                                                   "integral image in DRAM (32-bit values, row-major)"));
    dump_ = c.get_output_file("frame.dump_prefix", "", "write <prefix>_in.raw / <prefix>_out.raw "
                         "(input bytes, output 32-bit little-endian values); empty = none", true);
    const IimConfig ic = read_iim_config(c, "iim", IimConfig());
    p_.m = ic.width;
    p_.n = ic.height;
    if (pattern_ == "file" && path_.empty()) c.fail("frame.path", "needed when frame.pattern = file");
    if (pattern_ != "file" && !path_.empty())
      c.fail("frame.path", "only with frame.pattern = file (frame.pattern = " + pattern_ + " ignores it)");
    image_ = make_image(c);
    if (mode_ == "sw") {
      p_.write_allocate = c.get_bool("sw.write_allocate", true,
                                     "result stores allocate L2 lines (line fill before the write)");
      p_.l2_bytes = static_cast<uint64_t>(c.get_int("sw.l2_bytes", 512 * 1024, 0, 64 << 20,
                                                    "L2 cache size (Zynq-7000: 512 KB)"));
      c.get_int("sim.quantum_cycles", 1024, 1, 1 << 20, "max cycles a domain runs ahead");
      ZynqParams zp;
      zp.read(c);
      ps_ = std::make_unique<ZynqPs>("ps", zp);  // the PS alone: no PL in this mode
      env.ref_clock_mhz = zp.cpu.clock_mhz;
    } else {
      build_pl(c);
    }
    if (sys_) {
      const uint64_t in_bytes = uint64_t(p_.m) * p_.n;
      sys_->declare_dram_region("the input frame", p_.in_base, in_bytes, "frame.in_base", p_.vdmas);
      sys_->declare_dram_region("the integral image", p_.out_base, 4 * in_bytes, "frame.out_base", p_.vdmas);
    } else {
      check_buffers(c, ps().params().ddr.size_bytes);  // the PS alone
    }
    if (sys_) sys_->register_stats(env.stats);
    else ps_->register_stats(env.stats);
    auto progress = [this](const std::string& s) { env_.report_progress(s); };
    auto mark = [this](int i) { (i ? s1_ : s0_) = snap(); };
    if (iss_.configure(c, ZVP_ARM_FIRMWARE_DIR, "iim", ps(), {"zvp_iim_app_params", "zvp_iim_app_result"})) {
      setup_iss(c);
      iss_.iss().set_hooks(progress, mark);
      return;
    }
    ps().cpu.set_firmware([this, progress, mark](Hal& hal) {
      fw::IimAppHooks h;
      h.progress = progress;
      h.mark = mark;
      if (mode_ == "standalone") fw::iim_standalone_app(hal, sys_->xparams(), p_, r_, h);
      else if (mode_ == "system") fw::iim_system_app(hal, sys_->xparams(), p_, image_, r_, h);
      else fw::iim_sw_app(hal, p_, image_, r_);
    });
  }

  // cpu.mode = iss: the same application functions compiled for the Cortex-A9 (iim_arm.cpp)
  // run on the ISS; the parameters go into the program's zvp_iim_app_params, the image and
  // the design's parameter table through the simulator-control device, the result comes back
  // from zvp_iim_app_result and the integral image the program holds (iim_abi.h).
  void setup_iss(Config& c) {
    zvp_iim_app_params a{};
    a.mode = mode_ == "standalone" ? ZVP_IIM_STANDALONE : mode_ == "system" ? ZVP_IIM_SYSTEM : ZVP_IIM_SW;
    a.m = p_.m;
    a.n = p_.n;
    a.in_base = static_cast<uint32_t>(p_.in_base);
    a.out_base = static_cast<uint32_t>(p_.out_base);
    a.frames = p_.frames;
    a.num_fstores = p_.num_fstores;
    a.write_allocate = p_.write_allocate;
    a.l2_bytes = static_cast<uint32_t>(p_.l2_bytes);
    IssProgram::put_name(c, a.iim, sizeof a.iim, p_.iim, "run.iim");
    a.vdma_count = static_cast<uint32_t>(p_.vdmas.size());
    for (size_t k = 0; k < p_.vdmas.size(); ++k) IssProgram::put_name(c, a.vdmas[k], sizeof a.vdmas[k], p_.vdmas[k], "run.vdmas");
    iss_.write("zvp_iim_app_params", a);
    if (sys_) iss_.set_xparams(sys_->xparams());
    iss_.iss().set_input(ZVP_SIM_INPUT_DATA0, image_);
    ps().cpu.set_firmware([this](Hal& hal) {
      env_.report_progress("ARM program " + iss_.params().elf);
      iss_.run(hal);
      auto res = std::make_unique<zvp_iim_app_result>();
      iss_.read("zvp_iim_app_result", *res);
      if (!res->done) throw std::runtime_error("the ARM program exited without a result");
      for (uint32_t i = 0; i < res->frames_done; ++i) {
        r_.frame_cycles.push_back(res->frame_cycles[i]);
        r_.t_done.push_back(res->t_done[i]);
      }
      if (mode_ == "sw") r_.frame_cycles.clear();
      r_.t_start = res->t_start;
      r_.t_end = res->t_end;
      r_.vdma_errors = res->vdma_errors;
      r_.status_bits = res->status_bits;
      r_.out.assign(res->out_values, 0);
      ps().ddr.memory().read(res->out_addr, reinterpret_cast<uint8_t*>(r_.out.data()), r_.out.size() * 4);
      r_.sw_counts = {res->sw_int_alu, res->sw_loads, res->sw_stores, res->sw_branches, res->sw_bytes_loaded,
                      res->sw_bytes_stored};
      r_.sw_mix.dram_read_bytes = res->sw_dram_read_bytes;
      r_.sw_mix.dram_write_bytes = res->sw_dram_write_bytes;
    });
  }

  void trace(sc_core::sc_trace_file* tf) override {
    if (sys_) sys_->trace(tf);
    else ps_->trace(tf);
  }

  void finish() override;

 private:
  ZynqPs& ps() { return sys_ ? sys_->ps() : *ps_; }
  std::vector<uint8_t> make_image(Config& c) const;
  void build_pl(Config& c);
  void check_buffers(Config& c, uint64_t ddr_bytes) const;
  void verify(const std::vector<uint32_t>& out);
  IimSnap snap();

  ScenarioEnv& env_;
  std::string mode_, pattern_, path_, dump_;
  unsigned seed_ = 1, out_bits_ = 32;
  double clock_mhz_ = 150;
  std::vector<std::string> ports_;  // the VDMAs' PS ports, in order of first use
  std::vector<uint8_t> image_;
  std::vector<uint32_t> sink_out_;
  std::string tb_;
  fw::IimAppParams p_;
  fw::IimAppResult r_;
  std::unique_ptr<bd::System> sys_;
  std::unique_ptr<ZynqPs> ps_;
  IimSnap s0_, s1_;
  IssProgram iss_;
  uint64_t mismatches_ = 0, checked_ = 0;
};

std::vector<uint8_t> IimScenario::make_image(Config& c) const {
  const uint32_t m = p_.m, n = p_.n;
  std::vector<uint8_t> img(size_t(m) * n);
  if (pattern_ == "random") {
    std::mt19937 rng(seed_);
    for (auto& p : img) p = static_cast<uint8_t>(rng() >> 24);
  } else if (pattern_ == "white") {
    std::fill(img.begin(), img.end(), uint8_t(255));
  } else if (pattern_ == "ramp") {
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < m; ++x) img[size_t(y) * m + x] = static_cast<uint8_t>(x + 3 * y);
  } else {
    Image file = read_image(path_, ImageLoad::kGrey);
    if (file.empty()) c.fail("frame.path", "'" + path_ + "' cannot be read as an image (PNG, PGM or PPM)");
    cv::Mat g(int(file.height), int(file.width), CV_8UC1, file.data.data());
    cv::resize(g, g, cv::Size(int(m), int(n)), 0, 0, cv::INTER_AREA);
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < m; ++x) img[size_t(y) * m + x] = g.at<uint8_t>(int(y), int(x));
  }
  return img;
}

void IimScenario::check_buffers(Config& c, uint64_t ddr_bytes) const {
  const uint64_t in_bytes = uint64_t(p_.m) * p_.n, out_bytes = 4 * in_bytes;
  if (p_.in_base + in_bytes > ddr_bytes) c.fail("frame.in_base", "frame runs past the DRAM");
  if (p_.out_base + out_bytes > ddr_bytes) c.fail("frame.out_base", "result runs past the DRAM");
  if (p_.in_base < p_.out_base + out_bytes && p_.out_base < p_.in_base + in_bytes)
    c.fail("frame.out_base", "the result overlaps the input frame");
}

void IimScenario::build_pl(Config& c) {
  clock_mhz_ = c.get_double("iim.clock_mhz", 150.0, 1.0, 500.0,
                            "FCLK of the system (bd.clock.pl.mhz; the HP ports of its masters follow it)");
  p_.iim = c.get_string("run.iim", "iim0", {}, "the design's iim instance the firmware drives");
  bd::SystemArgs a;
  if (mode_ == "system") {
    const unsigned hp = static_cast<unsigned>(c.get_int("system.hp_ports", 4, 1, 4,
                                                        "HP ports the four VDMA channels share (1, 2 or 4): "
                                                        "picks the design iim.ini, iim_hp2.ini or iim_hp1.ini"));
    if (hp == 3) c.fail("system.hp_ports", "accepted 1, 2 or 4 (channels split evenly)");
    a.default_design = bd::designs_dir() + (hp == 4 ? "/iim.ini" : "/iim_hp" + std::to_string(hp) + ".ini");
    std::istringstream is(c.get_string("run.vdmas", "vdma0 vdma1 vdma2 vdma3", {},
                                       "the design's VDMA instances of channels 0..3 (rows k, k+4, ...)"));
    for (std::string w; is >> w;) p_.vdmas.push_back(w);
    if (p_.vdmas.size() != IimCore::kRows) c.fail("run.vdmas", "name four axi_vdma instances");
  } else {
    a.default_design = bd::designs_dir() + "/iim_standalone.ini";
    std::vector<AxisBeat> one = iim_input_beats(image_, p_.m, p_.n), all;
    all.reserve(one.size() * p_.frames);
    for (unsigned f = 0; f < p_.frames; ++f) all.insert(all.end(), one.begin(), one.end());
    tb_ = c.get_string("run.testbench", "tb", {}, "the design's iim_stream_tb instance");
    auto& tb = a.args[tb_];
    tb["beats"] = std::move(all);
    tb["out"] = &sink_out_;
    tb["width"] = p_.m;
    tb["height"] = p_.n;
    tb["frames"] = p_.frames;
  }
  std::ostringstream f;
  f.precision(17);
  f << clock_mhz_;
  c.add_default("bd.clock.pl.mhz", f.str(), "iim.clock_mhz");
  c.add_default("sim.quantum_cycles", "1024", "iim");
  sys_ = std::make_unique<bd::System>(c, a);
  if (!sys_->has_ip(p_.iim) || sys_->type_of(p_.iim) != "iim") c.fail("run.iim", "the design has no iim instance of that name");
  out_bits_ = sys_->ip<Iim>(p_.iim).core.config().out_bits;
  for (const auto& v : p_.vdmas) {
    if (!sys_->has_ip(v) || sys_->type_of(v) != "axi_vdma") c.fail("run.vdmas", "the design has no axi_vdma '" + v + "'");
    const std::string port = sys_->port_of(v), ck = sys_->clock_of(v);
    if (std::find(ports_.begin(), ports_.end(), port) == ports_.end()) ports_.push_back(port);
    if (sys_->clock_mhz(ck) != clock_mhz_ && c.has(port + ".clock_mhz") && !c.has("bd.clock." + ck + ".mhz"))
      c.fail(port + ".clock_mhz", "must equal iim.clock_mhz (the HP interface runs on the VDMAs' FCLK)");
    const AxiVdmaConfig& vc = sys_->ip<AxiVdma>(v).core.config();
    p_.num_fstores = vc.num_fstores;
    if (vc.mm2s_stream_bits != 16) c.fail("vdma.mm2s_stream_bits", "must be 16 (two 8-bit pixels per beat, Figure 3.23)");
    if (vc.s2mm_stream_bits != 64) c.fail("vdma.s2mm_stream_bits", "must be 64 (two 32-bit IIM values per beat)");
    const unsigned w = vc.mm_width_bits / 8;
    if (!vc.dre && (p_.m % w || p_.in_base % w || p_.out_base % w))
      c.fail("iim.width", "the channels start at base + k*width, which must be aligned to the " +
                              std::to_string(w) + "-byte memory-map width without vdma.dre = true");
  }
  if (mode_ == "system" && uint64_t(16) * p_.m > axi_vdma::kStrideMask)
    c.fail("iim.width", "S2MM stride 16*width exceeds the 16-bit STRIDE field (accepted width <= 4095)");
  if (mode_ == "system" && p_.n / 4 > axi_vdma::kVsizeMask) c.fail("iim.height", "VSIZE = height/4 exceeds 8191");
  clock_mhz_ = sys_->clock_mhz(sys_->clock_of(p_.iim));
  env_.ref_clock_mhz = clock_mhz_;
}

IimSnap IimScenario::snap() {
  IimSnap s;
  s.t = sc_core::sc_time_stamp().to_seconds();
  s.ddr_busy = ps().ddr.busy_cycles();
  for (const auto& v : p_.vdmas) {
    s.ch_rd.push_back(sys_->ip<AxiVdma>(v).m_axi_mm2s.bytes);
    s.ch_wr.push_back(sys_->ip<AxiVdma>(v).m_axi_s2mm.bytes);
  }
  for (unsigned p = 0; p < ZynqPs::kPlSlavePorts; ++p) {
    const auto& st = ps().slave_port(p).stats();
    s.hp_rd.push_back(st.read_bytes);
    s.hp_wr.push_back(st.write_bytes);
  }
  if (sys_) {
    s.stall = sys_->ip<Iim>(p_.iim).core.stall_cycles;
    s.starve = sys_->ip<Iim>(p_.iim).core.starve_cycles;
  }
  return s;
}

void IimScenario::verify(const std::vector<uint32_t>& out) {
  const uint32_t m = p_.m, n = p_.n;
  cv::Mat img(int(n), int(m), CV_8U, const_cast<uint8_t*>(image_.data()));
  cv::Mat ref;
  cv::integral(img, ref, CV_32S);  // (n+1) x (m+1), first row and column 0
  const unsigned bits = mode_ == "sw" ? 32 : out_bits_;
  const uint64_t mask = bits >= 32 ? 0xFFFFFFFFull : ((1ull << bits) - 1);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < m; ++x) {
      const uint32_t want = static_cast<uint32_t>(uint64_t(uint32_t(ref.at<int32_t>(int(y) + 1, int(x) + 1))) & mask);
      mismatches_ += out[size_t(y) * m + x] != want;
      ++checked_;
    }
  if (!dump_.empty()) {
    std::ofstream fi(dump_ + "_in.raw", std::ios::binary), fo(dump_ + "_out.raw", std::ios::binary);
    fi.write(reinterpret_cast<const char*>(image_.data()), std::streamsize(image_.size()));
    fo.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size() * 4));
    if (!fi || !fo) throw std::runtime_error("frame.dump_prefix '" + dump_ + "': cannot write");
  }
}

void IimScenario::finish() {
  verify(mode_ == "standalone" ? sink_out_ : r_.out);
  IimReport in;
  in.mode = mode_;
  in.p = &p_;
  in.r = &r_;
  in.clock_mhz = clock_mhz_;
  in.ddr_clock_mhz = ps().ddr.params().clock_mhz;
  in.s0 = s0_;
  in.s1 = s1_;
  in.ports = ports_;
  in.mismatches = mismatches_;
  in.checked = checked_;
  if (mode_ == "standalone")
    for (auto& s : sys_->ip<IimStreamTb>(tb_).sinks) in.sink_tlast_errors += s->tlast_errors, in.sink_tuser_errors += s->tuser_errors;
  report_iim(in, env_.stats, env_.extra["details"]);
  if (iss_.enabled()) iss_.report(env_.stats);
  if (mode_ != "sw") {
    // Per-frame records: frames follow each other, frame i from DONE i-1 (the first from the
    // VDMA start) to DONE i.
    nlohmann::json frames = nlohmann::json::array();
    for (size_t i = 0; i < r_.t_done.size(); ++i) {
      const double a = i ? r_.t_done[i - 1] : r_.t_start, b = r_.t_done[i];
      frames.push_back({{"frame", i}, {"start_ms", a * 1e3}, {"end_ms", b * 1e3}, {"time_ms", (b - a) * 1e3},
                        {"cycles", i < r_.frame_cycles.size() ? r_.frame_cycles[i] : 0}});
    }
    env_.extra["records"]["frames"] = frames;
  }
  if (mode_ != "sw")
    ip_busy_share(env_.stats, p_.iim, double(sys_->ip<Iim>(p_.iim).core.advances), clock_mhz_,
                  "cycles the datapath advanced");
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "iim", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new IimScenario(env));
  });
}
