// What the two CNN systems (cnn_vgg16, cnn_reconf) share: elaborating their block design with
// the system keys they have in common (pl.clock_mhz, streams.depth, sim.quantum_cycles), the
// first layer's input maps (net.input_file or seeded), the DDR byte count of a layer, and the
// per-layer and total report (cycles, time, MACs, utilisation, DDR bytes and bandwidth, GOP/s,
// fps).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "firmware/cnn/cnn_net.h"
#include "platform/design/builder.h"
#include "platform/sc/run_report.h"
#include "platform/sim/bram.h"
#include "platform/sc/scenario.h"
#include "platform/sim/stats.h"

namespace zvp {
namespace cnn_sys {

// The design `design` (a file of scenarios/designs, unless bd.file names another) with the
// system's defaults: one PL clock "pl" (pl.clock_mhz, by default `def_mhz`, or the HP port
// clock the config gives), `depth`-beat streams, a 4096-cycle quantum. The PL cycles it steps
// are the run's reference cycles (not the PS-only work between layers).
inline std::unique_ptr<bd::System> build(ScenarioEnv& env, const std::string& design, double def_mhz) {
  Config& c = env.cfg;
  const double mhz = c.get_double("pl.clock_mhz", def_mhz, 10, 400,
                                  "accelerator / DMA clock (default of bd.clock.pl.mhz; the HP ports' PL clock)");
  c.add_default("bd.clock.pl.mhz", std::to_string(mhz), "pl.clock_mhz");
  c.add_default("sim.quantum_cycles", "4096", "the CNN systems' default");
  bd::SystemArgs args;
  args.default_design = bd::designs_dir() + "/" + design;
  args.default_stream_depth =
      static_cast<unsigned>(c.get_int("streams.depth", 16, 2, 4096, "depth of every stream FIFO in beats"));
  auto sys = std::make_unique<bd::System>(c, args);
  if (c.has("pl.clock_mhz") && std::fabs(sys->clock_mhz("pl") - mhz) > 1e-9) {
    std::string ports;
    for (const std::string& in : sys->instances_of("axi_dma")) {
      const std::string k = sys->port_of(in) + ".clock_mhz";
      if (c.has(k) && ports.find(k) == std::string::npos) ports += (ports.empty() ? "" : ", ") + k;
    }
    c.fail("pl.clock_mhz", "must equal the clock of the ports its DMAs drive (" + ports +
                               "): one PL clock; or set bd.clock.pl.mhz alone");
  }
  sys->register_stats(env.stats);
  env.ref_clock_mhz = sys->clock_mhz("pl");
  env.ref_cycles = &sys->domain("pl").active_cycles;
  return sys;
}

// The device's DSP slices and block RAM ([device], named in the device config with its data
// sheet) as the defaults of the accelerator's budget keys <section>.dsp_budget/.bram36_budget
// (and .part, the device the messages name).
inline void device_budgets(Config& c, const std::string& section) {
  DeviceParams d;
  d.read(c);
  if (d.dsp_slices) c.add_default(section + ".dsp_budget", std::to_string(d.dsp_slices), "device.dsp_slices");
  if (d.bram36) c.add_default(section + ".bram36_budget", std::to_string(d.bram36), "device.bram36");
  if (!d.part.empty()) c.add_default(section + ".part", d.part, "device.part");
}

// The accelerator's DSP slices and block RAM against its device's (the "resources" detail).
template <typename AccelConfig>
std::string resources(const AccelConfig& a) {
  const BramNeed b = a.bram();
  return "DSP48 " + std::to_string(a.dsps()) + " of " + std::to_string(a.dsp_budget) + ", block RAM " +
         std::to_string(b.bram36()) + " RAMB36 of " + std::to_string(a.bram36_budget) + " (" + b.breakdown() +
         ") on " + a.part;
}

// The first layer's maps [m][h][w]: net.input_file (raw uint8, exactly that size) or seeded.
inline std::vector<uint8_t> input_maps(Config& c, const std::string& file, size_t bytes, uint64_t seed) {
  std::vector<uint8_t> fm(bytes);
  if (!file.empty()) {
    std::ifstream in(file, std::ios::binary);
    if (!in) c.fail("net.input_file", "'" + file + "' cannot be opened");
    in.read(reinterpret_cast<char*>(fm.data()), static_cast<std::streamsize>(fm.size()));
    if (!in || in.peek() != EOF)
      c.fail("net.input_file", "'" + file + "' must hold exactly " + std::to_string(fm.size()) +
                                   " bytes (uint8 [M][H][W] of the first layer)");
  } else {
    fw::cnn::SeededGen g(seed * 7919 + 17);
    g.bytes(fm.data(), fm.size());
  }
  return fm;
}

// DDR bytes read and written on every controller port so far.
inline uint64_t ddr_bytes(const ZynqPs& ps) {
  uint64_t b = 0;
  for (unsigned p = 0; p < DdrController::kPorts; ++p)
    b += ps.ddr.port_stats(p).read_bytes + ps.ddr.port_stats(p).write_bytes;
  return b;
}

// Stall cycles of the PS slave port (hp0..hp3, acp) a master of the design is connected to.
inline uint64_t port_stall_cycles(ZynqPs& ps, const std::string& port) {
  const unsigned i = ZynqPs::port_index(port);
  return (i < 4 ? ps.s_axi_hp[i] : ps.s_axi_acp).stats().stall_cycles;
}

// One CONV layer as both systems report it.
struct Layer {
  std::string name;
  uint32_t cycles = 0;
  double t_s = 0;       // programming to DONE interrupt
  uint64_t macs = 0;
  double peak = 0;      // MACs per cycle of the accelerator on this layer
  uint64_t ddr_bytes = 0;
  double util() const { return cycles ? double(macs) / (double(cycles) * peak) : 0; }
  double gbps() const { return t_s > 0 ? ddr_bytes / t_s / 1e9 : 0; }
};

// layers.<name>.*: cycles, time_ms, macs, utilisation, ddr_bytes, ddr_gbps.
inline void layer_stats(StatsRegistry& s, const Layer& r, const std::string& cycles_desc, const std::string& util_desc) {
  const std::string p = "layers." + r.name;
  s.value(p + ".cycles", r.cycles, "cycles", cycles_desc);
  s.value(p + ".time_ms", r.t_s * 1e3, "ms", "programming to DONE interrupt, PS timer");
  s.value(p + ".macs", double(r.macs), "MAC", "multiply-accumulates of the layer");
  s.value(p + ".utilisation", r.util(), "1", util_desc);
  s.value(p + ".ddr_bytes", double(r.ddr_bytes), "B", "DDR bytes (all controller ports) during the layer");
  s.value(p + ".ddr_gbps", r.gbps(), "GB/s", "DDR bytes / layer time");
}

// A per-layer record of the report (`records.layers`): PS timer times of the layer's run.
template <class Run>
nlohmann::json layer_record(const std::string& name, const Run& run, uint64_t ddr_bytes) {
  return {{"layer", name},           {"start_ms", run.t_start_s * 1e3},
          {"end_ms", run.t_end_s * 1e3}, {"time_ms", (run.t_end_s - run.t_start_s) * 1e3},
          {"cycles", run.cycles},    {"ddr_bytes", ddr_bytes}};
}

struct Totals {
  uint64_t macs = 0, cycles = 0, ddr = 0;
  double peak_gbps = 0;
};
inline Totals totals(const std::vector<Layer>& v) {
  Totals t;
  for (const Layer& r : v) {
    t.macs += r.macs, t.cycles += r.cycles, t.ddr += r.ddr_bytes;
    t.peak_gbps = std::max(t.peak_gbps, r.gbps());
  }
  return t;
}

// ips.<ip>.busy_share: the layers' cycles at the accelerator's peak MAC rate (`peak` of each
// layer) over the run.
inline void layers_busy_share(StatsRegistry& s, const std::string& ip, const std::vector<Layer>& v, double mhz,
                              const std::string& peak_desc) {
  double work = 0;
  for (const Layer& r : v) work += r.macs / r.peak;
  ip_busy_share(s, ip, work, mhz, "layer MACs / (" + peak_desc + ")");
}

// The totals both systems report, over CONV time tconv_s.
inline void total_stats(StatsRegistry& s, const Totals& t, double tconv_s, const std::string& tconv_desc,
                        const ZynqPs& ps, double mhz, uint64_t verify_errors) {
  s.value("t_conv_ms", tconv_s * 1e3, "ms", tconv_desc);
  s.value("conv_cycles", double(t.cycles), "cycles", "sum of the accelerator's layer cycles");
  s.value("conv_macs", double(t.macs), "MAC", "MACs of the CONV layers");
  s.value("gops", tconv_s > 0 ? 2.0 * t.macs / tconv_s / 1e9 : 0, "GOP/s", "2 ops per MAC / CONV time");
  s.value("fps", tconv_s > 0 ? 1.0 / tconv_s : 0, "1/s", "CONV passes per second");
  s.value("ddr_bandwidth_avg_gbps", tconv_s > 0 ? t.ddr / tconv_s / 1e9 : 0, "GB/s", "DDR bytes / CONV time");
  s.value("ddr_bandwidth_peak_gbps", t.peak_gbps, "GB/s", "highest per-layer average DDR bandwidth");
  s.value("ddr_device_peak_gbps", ps.ddr.params().peak_bytes_per_s() / 1e9, "GB/s", "DRAM clock x 2 x bus width");
  s.value("verify_errors", double(verify_errors), "bytes", "ofmap bytes that differ from the reference");
  s.value("pl_clock_mhz", mhz, "MHz", "accelerator clock");
}

}  // namespace cnn_sys
}  // namespace zvp
