// The report of the stereo system (scenarios/stereo.cpp, both frame sources): T_rect, T_disp,
// T_r, fps, latency of the first result, accelerator cycles and utilisation, bandwidth per
// DMA and port, provisioned and used DDR bandwidth, verification.
#pragma once
#include <cstdio>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <systemc>

#include "firmware/apps/stereo/stereo_app.h"
#include "ip/stereo/stereo_core.h"
#include "platform/sc/run_report.h"
#include "platform/sc/scenario.h"

namespace zvp {

struct StereoReportInput {
  const fw::StereoAppParams* p = nullptr;
  const fw::StereoAppResult* r = nullptr;
  const StereoCore* core = nullptr;
  double clk_mhz = 0;              // clk_op
  double dma_bytes[3] = {0, 0, 0};  // the left, right and output DMA (both directions)
  std::string dma_port[3];          // the PS port of each ("HP0" ...)
  double cpu_bytes = 0;             // PS DRAM traffic
  double provisioned = 0;           // bits/s of the ports the DMAs use
  double ddr_peak = 0;              // bytes/s
};

inline double stereo_mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// Writes the metrics; returns the one-line summary (details.stereo).
inline std::string stereo_report(ScenarioEnv& env, const StereoReportInput& in) {
  StatsRegistry& s = env.stats;
  const fw::StereoAppParams& p = *in.p;
  const fw::StereoAppResult& r = *in.r;
  const StereoCoreConfig& acc = in.core->config();
  const bool hw = p.hw;
  const double t_run = (r.t_end_s >= 0 ? r.t_end_s + r.t0_s : sc_core::sc_time_stamp().to_seconds()) - r.t0_s;
  const bool ok = r.t_result.size() == p.frames;
  // Throughput: the interval between consecutive results in the steady state of Figure 3.15,
  // measured over complete frames only. sw: result j follows result j-1 by rect(j+1) +
  // refine(j) for 1 <= j <= F-2 (result 0 ends the pipeline fill, the last result follows only
  // a refinement), so F >= 3 frames are needed; hw: every interval between two results is one
  // frame, F >= 2.
  const size_t need = hw ? 2 : 3;
  const bool fps_ok = ok && r.t_result.size() >= need;
  double fps = 0;
  if (fps_ok) {
    const size_t last = r.t_result.size() - (hw ? 1 : 2);
    fps = last / (r.t_result[last] - r.t_result.front());
  } else {
    std::fprintf(stderr,
                 "stereo: fps not measured: stereo.frames = %u gives no complete steady-state "
                 "frame interval (variant %s needs stereo.frames >= %zu)\n",
                 p.frames, hw ? "hw" : "sw", need);
  }
  const double t_disp = stereo_mean(hw ? r.t_frame : r.t_disp);
  s.value("variant_hw", hw ? 1 : 0, "bool", "1: HW rectification + refinement");
  s.value("frames_done", static_cast<double>(r.t_result.size()), "frames", "results in DDR");
  s.value("t_rect_ms", stereo_mean(r.t_rect) * 1e3, "ms", "PS rectification of a pair (AXI Timer)");
  s.value("t_disp_ms", t_disp * 1e3, "ms", "disparity map: PL start to S2MM done (AXI Timer); hw: result period");
  s.value("t_refine_ms", stereo_mean(r.t_ref) * 1e3, "ms", "T_r: PS validity check + filling (AXI Timer), variant sw");
  if (!r.t_med.empty())
    s.value("t_median_ms", stereo_mean(r.t_med) * 1e3, "ms",
            p.sw_median == fw::SwMedian::kSchedule
                ? "PS 5x5 median after the filling, in every frame (AXI Timer)"
                : "PS 5x5 median of the last filled map, run once after the last frame (AXI "
                  "Timer), not in the schedule");
  s.value("fps_measured", fps_ok ? 1 : 0, "bool", "1: fps measured (sw: stereo.frames >= 3, hw: >= 2)");
  if (fps_ok) s.value("fps", fps, "fps", "results per second once pipelined");
  const double lat = r.t_result.empty() ? 0 : r.t_result.front() * 1e3;
  s.value("latency_first_ms", lat, "ms", "start of the first rectification (hw: first DMA) to the first refined map");
  s.value("accel_frame_cycles", static_cast<double>(in.core->last_frame_cycles), "cycles",
          "cycles of the last disparity frame (FRAME_CYCLES)");
  s.value("accel_frame_cycles_formula", static_cast<double>(acc.frame_cycles()), "cycles", "(n*m + latency) * h");
  s.value("accel_clock_mhz", in.clk_mhz, "MHz", "clk_op");
  const StereoCore& c = *in.core;
  ip_busy_share(s, "stereo", double(c.busy_cycles - c.stall_cycles - c.starve_cycles), in.clk_mhz,
                "frame cycles neither stalled nor starved");
  s.value("accel_utilisation", t_run > 0 ? in.core->busy_cycles / (t_run * in.clk_mhz * 1e6) : 0, "ratio",
          "accelerator busy cycles / elapsed cycles");
  const char* names[3] = {"dma_left", "dma_right", "dma_out"};  // the VDMAs with a camera
  double pl_bytes = 0;
  for (unsigned i = 0; i < 3; ++i) {
    s.value(std::string("bw_") + names[i] + "_gbit_s", t_run > 0 ? in.dma_bytes[i] * 8 / t_run / 1e9 : 0, "Gb/s",
            std::string(names[i]) + " bytes / run time (" + in.dma_port[i] + ")");
    pl_bytes += in.dma_bytes[i];
  }
  s.value("bw_cpu_gbit_s", t_run > 0 ? in.cpu_bytes * 8 / t_run / 1e9 : 0, "Gb/s", "PS DRAM traffic");
  s.value("provisioned_ddr_gbit_s", in.provisioned / 1e9, "Gb/s",
          "sum over the used HP ports of data width x clk_op");
  s.value("used_ddr_gbit_s", t_run > 0 ? (pl_bytes + in.cpu_bytes) * 8 / t_run / 1e9 : 0, "Gb/s",
          "bytes moved to/from DDR by the DMAs and the PS / run time");
  s.value("ddr_limit_gbit_s", in.ddr_peak * 8 / 1e9, "Gb/s", "DDR peak (clock x 2 x width)");
  // Per-frame records: when each refined map was complete (simulated ms from the run's start),
  // the interval since the previous one and the frame's measured phases.
  nlohmann::json frames = nlohmann::json::array();
  for (size_t j = 0; j < r.t_result.size(); ++j) {
    nlohmann::json f = {{"frame", j}, {"end_ms", (r.t0_s + r.t_result[j]) * 1e3},
                        {"interval_ms", (r.t_result[j] - (j ? r.t_result[j - 1] : 0.0)) * 1e3}};
    if (j < r.t_rect.size()) f["rect_ms"] = r.t_rect[j] * 1e3;
    if (j < r.t_disp.size()) f["disp_ms"] = r.t_disp[j] * 1e3;
    if (j < r.t_ref.size()) f["refine_ms"] = r.t_ref[j] * 1e3;
    frames.push_back(f);
  }
  env.extra["records"]["frames"] = frames;
  s.value("verify_errors", static_cast<double>(r.mismatches), "pixels",
          "result pixels that differ from the golden models");
  s.value("verified_frames", static_cast<double>(r.checked), "frames", "frames compared");
  std::ostringstream d;
  d.setf(std::ios::fixed);
  d.precision(2);
  d << (hw ? "hw" : "sw") << " Pl=" << acc.pl << " WT=" << acc.wt << " W=" << acc.w << " dr=" << acc.dr() << " "
    << p.w << "x" << p.h << " clk_op=" << in.clk_mhz << "MHz: T_rect=" << stereo_mean(r.t_rect) * 1e3
    << "ms T_disp=" << t_disp * 1e3 << "ms T_r=" << stereo_mean(r.t_ref) * 1e3 << "ms";
  if (!r.t_med.empty()) d << " T_median=" << stereo_mean(r.t_med) * 1e3 << "ms";
  d << " uniqueness=" << stereo_uniqueness_name(p.gopt.uniqueness) << " fps=";
  if (fps_ok) d << fps;
  else d << "not measured (stereo.frames >= " << need << " needed)";
  d << " latency_first=" << lat << "ms provisioned=" << in.provisioned / 1e9 << "Gb/s";
  env.extra["details"]["stereo"] = d.str();
  return d.str();
}

// The firmware times each frame's phases as differences of timer 0's reads: the disparity of a
// frame lasts at least as long as its w x h map takes to leave through the output stream, at
// most 8 bytes a cycle of the accelerator's clock (the interval the design declares).
inline double stereo_disparity_span_s(unsigned w, unsigned h, double accel_mhz) {
  return double(w) * h / 8 / (accel_mhz * 1e6);
}

// Fails the run when a result is missing or differs from the golden models.
inline void stereo_check_run(const fw::StereoAppParams& p, const fw::StereoAppResult& r) {
  if (r.t_result.size() != p.frames || r.mismatches)
    throw std::runtime_error("stereo run failed: " + std::to_string(r.t_result.size()) + "/" +
                             std::to_string(p.frames) + " results, " + std::to_string(r.mismatches) +
                             " pixels differ from the golden models");
}

}  // namespace zvp
