// The report of the iim scenario (thesis section 3.5.3): frame size and eq. 13 widths, then per
// mode the software time and instruction counts, the standalone accelerator's cycles per frame,
// or the embedded system's steady-state fps, bandwidth per channel and port, DDR utilisation
// and the accelerator's stall / starve cycles between two snapshots (first and last DONE).
#pragma once
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/apps/iim/iim_app.h"
#include "ip/iim/iim_regs.h"
#include "ip/iim/iim_width.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sim/stats.h"

namespace zvp {

// Model counters at one instant.
struct IimSnap {
  double t = 0;
  uint64_t ddr_busy = 0;
  std::vector<uint64_t> ch_rd, ch_wr;  // per VDMA channel, MM2S / S2MM bytes
  std::vector<uint64_t> hp_rd, hp_wr;  // per PS port (hp0..hp3, acp)
  uint64_t stall = 0, starve = 0;      // the accelerator's frozen cycles
};

struct IimReport {
  std::string mode;  // standalone, system, sw
  const fw::IimAppParams* p = nullptr;
  const fw::IimAppResult* r = nullptr;
  double clock_mhz = 0, ddr_clock_mhz = 0;
  IimSnap s0, s1;
  std::vector<std::string> ports;  // the VDMAs' PS ports, in order of first use
  uint64_t mismatches = 0, checked = 0, sink_tlast_errors = 0, sink_tuser_errors = 0;
};

// Registers the metrics, fills the details; throws when the result does not verify.
inline void report_iim(const IimReport& in, StatsRegistry& st, nlohmann::json& det) {
  const fw::IimAppParams& p_ = *in.p;
  const fw::IimAppResult& r_ = *in.r;
  const std::string& mode_ = in.mode;
  const IimSnap &s0_ = in.s0, &s1_ = in.s1;
  const double clock_mhz_ = in.clock_mhz;
  const uint32_t m_ = p_.m, n_ = p_.n;
  const double px = double(m_) * n_;
  st.value("width", m_, "px", "frame width m");
  st.value("height", n_, "px", "frame height n");
  st.value("frames_done", double(mode_ == "sw" ? 1 : r_.frame_cycles.size()), "frames", "frames completed");
  st.value("verify_values", double(in.checked), "values", "IIM values compared with cv::integral");
  st.value("verify_errors", double(in.mismatches), "values", "IIM values that differ from cv::integral");
    char b[256];
  // Table 3.3 (I7): eq. 13 widths for the thesis resolutions, and for this frame.
  std::string widths;
  for (auto r : {std::pair<unsigned, unsigned>{320, 240}, {640, 480}, {1280, 720}, {1920, 1080}}) {
    std::snprintf(b, sizeof b, "%s%u/%u", widths.empty() ? "" : " ", iim_rs_bits(r.first),
                  iim_value_bits(r.first, r.second));
    widths += b;
  }
  det["widths"] = widths + " (RS/IIM bits by eq. 13; 1920 RS: 1920*255 = 489600 < 2^19 needs 19, "
                           "Table 3.3's 20 is log2(489600) + 1 = 19.9 rounded up)";
  st.value("rs_bits", iim_rs_bits(m_), "bits", "eq. 13 width of RS for this frame");
  st.value("iim_bits", iim_value_bits(m_, n_), "bits", "eq. 13 width of IIM for this frame");

  if (mode_ == "sw") {
    const double t = r_.t_done.empty() ? 0 : r_.t_done[0];
    st.value("t_ms", t * 1e3, "ms", "software IIM on the PS, first pixel load to last store");
    st.value("fps", t > 0 ? 1.0 / t : 0, "fps", "frames per second of the software IIM");
    st.value("sw.instructions", double(r_.sw_counts.total()), "instr", "instructions counted");
    st.value("sw.instr_per_pixel", double(r_.sw_counts.total()) / px, "instr/px", "instructions per pixel");
    st.value("sw.dram_read_bytes", double(r_.sw_mix.dram_read_bytes), "B", "traffic beyond L2, reads");
    st.value("sw.dram_write_bytes", double(r_.sw_mix.dram_write_bytes), "B", "traffic beyond L2, write-backs");
    std::snprintf(b, sizeof b, "%ux%u: %.3f ms, %.2f instr/px", m_, n_, t * 1e3,
                  double(r_.sw_counts.total()) / px);
    det["sw"] = b;
  } else {
    if (r_.frame_cycles.empty()) throw std::runtime_error("no frame completed");
    double mean_cyc = 0;
    for (auto c : r_.frame_cycles) mean_cyc += c;
    mean_cyc /= double(r_.frame_cycles.size());
    const double fps_accel = clock_mhz_ * 1e6 / mean_cyc;
    st.value("clock_mhz", clock_mhz_, "MHz", "accelerator clock");
    st.value("cycles_per_frame", mean_cyc, "cycles", "FRAME_CYCLES (first input beat to last output "
             "beat), mean over the frames");
    st.value("cycles_per_frame_ideal", double(m_) * n_ / 8 + 7, "cycles",
             "m*n/8 + 3 steps + 4 pipeline latency (full rate, modelled pipeline)");
    st.value("steps_thesis", double(m_) / 2 + double(m_) * n_ / 8 + 1, "steps",
             "S_num = m/2 + m*n/8 + 1 of section 3.5.2 (for comparison)");
    st.value("fps_accel", fps_accel, "fps", "clock / cycles_per_frame");
    double fps = fps_accel;
    double win = 0;
    if (mode_ == "system") {
      win = p_.frames >= 2 ? s1_.t - s0_.t : r_.t_done.back() - r_.t_start;
      const double nfr = p_.frames >= 2 ? double(p_.frames - 1) : 1.0;
      fps = win > 0 ? nfr / win : 0;
      st.value("fps", fps, "fps", "frames per second in steady state (DONE to DONE; first frame "
               "from the first VDMA start when run.frames = 1)");
      st.value("frame_period_us", win > 0 ? win / nfr * 1e6 : 0, "us", "DONE to DONE");
      st.value("t_total_us", (r_.t_end - r_.t_start) * 1e6, "us", "VDMA start to the last S2MM interrupt");
      st.value("vdma_errors", double(r_.vdma_errors), "count", "VDMA channels reporting an error");
      if (p_.frames >= 2) {
        double rd = 0, wr = 0;
        std::string per;
        for (unsigned k = 0; k < p_.vdmas.size(); ++k) {
          const double r = double(s1_.ch_rd[k] - s0_.ch_rd[k]) / win / 1e9;
          const double w = double(s1_.ch_wr[k] - s0_.ch_wr[k]) / win / 1e9;
          st.value("bw.ch" + std::to_string(k) + ".read_gbps", r, "GB/s", "VDMA MM2S channel, steady state");
          st.value("bw.ch" + std::to_string(k) + ".write_gbps", w, "GB/s", "VDMA S2MM channel, steady state");
          rd += r, wr += w;
          std::snprintf(b, sizeof b, "%sch%u %.3f/%.3f", per.empty() ? "" : " ", k, r, w);
          per += b;
        }
        for (const auto& port : in.ports) {
          const unsigned p = ZynqPs::port_index(port);
          st.value("bw." + port + ".gbps",
                   double(s1_.hp_rd[p] - s0_.hp_rd[p] + s1_.hp_wr[p] - s0_.hp_wr[p]) / win / 1e9,
                   "GB/s", "HP port read + write, steady state");
        }
        st.value("bw.read_gbps", rd, "GB/s", "all MM2S channels, steady state");
        st.value("bw.write_gbps", wr, "GB/s", "all S2MM channels, steady state");
        st.value("bw.total_gbps", rd + wr, "GB/s", "read + write, steady state");
        st.value("bw.total_gbit_s", (rd + wr) * 8, "Gb/s", "read + write, steady state");
        const double ddr_util = double(s1_.ddr_busy - s0_.ddr_busy) / (win * in.ddr_clock_mhz * 1e6);
        st.value("ddr_utilisation", ddr_util, "fraction", "DRAM data bus busy, steady state");
        const double stall = double(s1_.stall - s0_.stall) / nfr, starve = double(s1_.starve - s0_.starve) / nfr;
        st.value("stall_cycles_per_frame", stall, "cycles", "accelerator frozen by a full output stream "
                 "(S2MM / DDR write back-pressure), per frame, steady state");
        st.value("starve_cycles_per_frame", starve, "cycles", "accelerator frozen waiting for input "
                 "(MM2S / DDR read latency), per frame, steady state");
        std::snprintf(b, sizeof b, "%.1f MHz: %.1f fps, %.0f cycles/frame, stall %.0f starve %.0f "
                      "cycles/frame, %.3f GB/s (read/write GB/s %s), DDR %.1f %%",
                      clock_mhz_, fps, mean_cyc, stall, starve, rd + wr, per.c_str(), ddr_util * 100);
        det["system"] = b;
        det["I2"] = b;
      }
    } else {
      st.value("fps", fps, "fps", "clock / cycles_per_frame (standalone accelerator)");
      st.value("sink_tlast_errors", double(in.sink_tlast_errors), "beats", "output TLAST not at a row end");
      st.value("sink_tuser_errors", double(in.sink_tuser_errors), "beats", "output TUSER[0] not on the first beat only");
      std::snprintf(b, sizeof b, "%ux%u @ %.1f MHz: %.0f cycles/frame (m*n/8+7 = %.0f; thesis S_num "
                    "m/2+m*n/8+1 = %.0f), %.1f fps", m_, n_, clock_mhz_, mean_cyc,
                    double(m_) * n_ / 8 + 7, double(m_) / 2 + double(m_) * n_ / 8 + 1, fps);
      det["standalone"] = b;
      det["I1"] = b;
    }
    st.value("status_overflow", double(r_.status_bits & iim_regs::kStatusOverflow ? 1 : 0), "flag",
             "STATUS.OVERFLOW after the run");
  }
  if (in.mismatches || in.checked != uint64_t(m_) * n_ || r_.vdma_errors)
    throw std::runtime_error("integral image verification failed: " + std::to_string(in.mismatches) +
                             " of " + std::to_string(in.checked) + " values differ from cv::integral, " +
                             std::to_string(r_.vdma_errors) + " VDMA channels in error");
}


}  // namespace zvp
