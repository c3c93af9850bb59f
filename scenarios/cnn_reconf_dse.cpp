// cnn_reconf_dse: the design-space analysis of Figure 5.13 (thesis section 5.4.1): for kernel
// sizes K = 3, 5, 7, 9, 11 and T_N/T_M pairs 2..64 at 200 MHz, the GOP/s of the window/CE
// organisation of the reconfigurable accelerator, the DDR bandwidth it needs and GOP/s per GB/s,
// on a reference layer (dse.h x dse.w x dse.m -> dse.n, stride 1, same padding).
//
// What is measured and what is derived:
//  - measured: the configurations the cycle core implements (K = 3, 5, 7 with the T_M of their
//    CE pattern, 8, 4, 2, and T_N = 2, 4, 8): cycles of the whole layer simulated by
//    ip/cnn_reconf (cnn_reconf::run_layer);
//  - derived: every other pair and K = 9, 11, from the structural model of the same buffer and
//    CE organisation: one ifmap position of T_M maps enters the buffer per cycle, one window per
//    position (plus the P right-border holds per output row), steps back to back, so a layer is
//    ceil(M/T_M) x ceil(N/T_N) x (H*W + P*H_out) cycles plus the first-window fill, the
//    bottom padding and the pipeline (ConvMAC 16 cycles for K <= 3, 12 above, final chain,
//    Ofmaps store, ReLU). The model is checked against every measured point (max error printed).
//  - bytes (both): ifmaps ceil(M/T_M)*T_M*H*W per ofmap group, weights T_N*T_M*K*K per step,
//    ofmaps N*H_out*W_out once; B = bytes / layer time.
// The best pair per K is the highest GOP/s per GB/s among the pairs the PE can hold:
// T_N*T_M*K*K <= dse.mult_budget multipliers (default: 8 CEs x 4 ConvMACs x 25 MAC DSPs of the
// K = 5 pattern) and T_M, T_N <= dse.max_stream_bytes (one byte per map and position in the
// 64-bit DMA streams); pairs within dse.tie_pct of the best ratio are decided by GOP/s.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ip/cnn_reconf/cnn_reconf_convmac.h"
#include "ip/cnn_reconf/cnn_reconf_core.h"
#include "ip/cnn_reconf/cnn_reconf_layout.h"
#include "platform/sc/scenario.h"
#include "platform/sim/image_read.h"

namespace {

using namespace zvp;

struct Point {
  unsigned k, tn, tm;
  uint64_t cycles, model_cycles;
  bool measured;
  double gops, gbps, ratio;
  bool feasible;
};

uint64_t model_cycles(unsigned h, unsigned w, unsigned m, unsigned n, unsigned k, unsigned tm, unsigned tn) {
  const unsigned p = (k - 1) / 2, ho = h + 2 * p - k + 1;
  const uint64_t steps = uint64_t{(m + tm - 1) / tm} * ((n + tn - 1) / tn);
  const unsigned depth = (k <= 3 ? 16 : 12) + cnn_reconf::kFinalChainLatency + 2 + 1;
  const uint64_t fill = uint64_t{k - 1 - p} * w + (k - 1 - p) + 1;  // first window of the first step
  const uint64_t bottom = uint64_t{p} * w;                            // padding rows after the last frame
  return steps * (uint64_t{h} * w + uint64_t{p} * ho) - (uint64_t{k - 1 - p} * w + (k - 1 - p)) + fill +
         bottom + depth + 2 - 1;
}

class Dse final : public Scenario {
 public:
  explicit Dse(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    mhz_ = c.get_double("dse.clock_mhz", 200, 1, 1000, "clock of the analysis (Figure 5.13: 200 MHz)");
    h_ = static_cast<unsigned>(c.get_int("dse.h", 56, 11, 224, "rows of the reference layer"));
    w_ = static_cast<unsigned>(c.get_int("dse.w", 56, 11, 224, "columns of the reference layer"));
    m_ = static_cast<unsigned>(c.get_int("dse.m", 128, 1, 4096, "ifmaps of the reference layer"));
    n_ = static_cast<unsigned>(c.get_int("dse.n", 128, 8, 4096, "ofmaps of the reference layer (multiple of 8)"));
    if (n_ % 8) c.fail("dse.n", "must be a multiple of 8 (T_N of the measured points)");
    budget_ = static_cast<unsigned>(c.get_int("dse.mult_budget", 800, 1, 100000,
                                              "multipliers of the PE: T_N*T_M*K*K must fit (8 CEs x 100)"));
    max_bytes_ = static_cast<unsigned>(c.get_int("dse.max_stream_bytes", 8, 2, 64,
                                                 "largest T_M and T_N the 64-bit streams carry"));
    tie_ = c.get_double("dse.tie_pct", 2, 0, 50, "ratios within this % of the best are decided by GOP/s");
    measure_ = c.get_bool("dse.measure", true, "simulate the configurations the cycle core supports");
    csv_ = c.get_output_file("dse.csv_file", "cnn_reconf_dse.csv", "CSV output (one row per K and pair)");
    png_ = c.get_output_file("dse.png_file", "cnn_reconf_dse.png", "PNG plot output");
  }

  void run() override {
    const unsigned ks[] = {3, 5, 7, 9, 11}, ps[] = {2, 4, 8, 16, 32, 64};
    for (unsigned k : ks)
      for (unsigned tn : ps)
        for (unsigned tm : ps) {
          Point pt{k, tn, tm, 0, model_cycles(h_, w_, m_, n_, k, tm, tn), false, 0, 0, 0, false};
          pt.cycles = pt.model_cycles;
          if (measure_ && k <= 7 && tm == cnn_reconf::tm_for(k) && tn <= 8) {
            CnnReconfConfig cfg;
            cfg.t_n = tn;
            cfg.w_max = std::max(w_, 7u), cfg.h_max = std::max(h_, 7u);
            CnnReconfLayer l;
            l.m = m_, l.n = n_, l.h = h_, l.w = w_, l.k = k, l.stride = 1, l.pad = (k - 1) / 2;
            env_.report_progress("K " + std::to_string(k) + " T_N " + std::to_string(tn));
            pt.cycles = cnn_reconf::measure_layer_cycles(cfg, l);
            pt.measured = true;
            max_err_ = std::max(max_err_, std::fabs(double(pt.model_cycles) - double(pt.cycles)) / double(pt.cycles));
            ++measured_;
          }
          const unsigned p = (k - 1) / 2, ho = h_ + 2 * p - k + 1, wo = w_ + 2 * p - k + 1;
          const uint64_t mgs = (m_ + tm - 1) / tm, ngs = (n_ + tn - 1) / tn;
          const double macs = double(m_) * n_ * k * k * ho * wo;
          const double bytes = double(ngs) * mgs * tm * h_ * w_ + double(mgs * ngs) * tn * tm * k * k +
                               double(n_) * ho * wo;
          const double t = pt.cycles / (mhz_ * 1e6);
          pt.gops = 2 * macs / t / 1e9;
          pt.gbps = bytes / t / 1e9;
          pt.ratio = pt.gops / pt.gbps;
          pt.feasible = tn * tm * k * k <= budget_ && tm <= max_bytes_ && tn <= max_bytes_;
          pts_.push_back(pt);
        }
  }

  void finish() override {
    std::ofstream csv(csv_);
    if (!csv) throw std::runtime_error("cnn_reconf_dse: cannot write '" + csv_ + "'");
    csv << "k,t_n,t_m,cycles,model_cycles,source,gops,bandwidth_gbps,gops_per_gbps,fits_pe\n";
    for (const Point& p : pts_)
      csv << p.k << "," << p.tn << "," << p.tm << "," << p.cycles << "," << p.model_cycles << ","
          << (p.measured ? "measured" : "derived") << "," << p.gops << "," << p.gbps << "," << p.ratio << ","
          << (p.feasible ? 1 : 0) << "\n";
    std::ostringstream best;
    const char* thesis[] = {"8/8", "8/4", "8/2", "-", "-"};
    unsigned ki = 0;
    double bmin = 1e30, bmax = 0;
    for (const Point& p : pts_) bmin = std::min(bmin, p.gbps), bmax = std::max(bmax, p.gbps);
    for (unsigned k : {3u, 5u, 7u, 9u, 11u}) {
      const Point* b = nullptr;
      double rbest = 0;
      for (const Point& p : pts_)
        if (p.k == k && p.feasible) rbest = std::max(rbest, p.ratio);
      for (const Point& p : pts_)
        if (p.k == k && p.feasible && p.ratio >= rbest * (1 - tie_ / 100) && (!b || p.gops > b->gops)) b = &p;
      char s[200];
      if (b)
        std::snprintf(s, sizeof s, "k=%u: %u/%u (%.1f GOP/s, %.2f GB/s; thesis %s)", k, b->tn, b->tm, b->gops, b->gbps,
                      thesis[ki]);
      else
        std::snprintf(s, sizeof s, "k=%u: none fits (thesis %s)", k, thesis[ki]);
      best << (ki ? "; " : "") << s;
      if (b) {
        env_.stats.value("best_k" + std::to_string(k) + "_tn", b->tn, "1", "T_N of the best pair");
        env_.stats.value("best_k" + std::to_string(k) + "_tm", b->tm, "1", "T_M of the best pair");
      }
      ++ki;
    }
    char s[300];
    std::snprintf(s, sizeof s,
                  " [T_N/T_M; bandwidth %.2f..%.2f GB/s over all pairs; %u points simulated by the cycle core, "
                  "structural model within %.2f%% of them]",
                  bmin, bmax, measured_, max_err_ * 100);
    best << s;
    env_.extra["details"]["R6"] = best.str();
    env_.stats.value("bandwidth_min_gbps", bmin, "GB/s", "lowest bandwidth over all pairs");
    env_.stats.value("bandwidth_max_gbps", bmax, "GB/s", "highest bandwidth over all pairs");
    env_.stats.value("model_max_error_pct", max_err_ * 100, "%", "structural model vs cycle core, worst point");
    env_.stats.value("measured_points", measured_, "1", "points simulated by the cycle core");
    plot();
  }

 private:
  // GOP/s (x) against bandwidth (y) per K, one polyline per T_N over T_M, as Figure 5.13.
  void plot() {
    const int W = 1000, H = 700, L = 80, R = 200, T = 40, B = 70;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    double gmax = 0, bmax = 0;
    for (const Point& p : pts_) gmax = std::max(gmax, p.gops), bmax = std::max(bmax, p.gbps);
    gmax = std::ceil(gmax / 500) * 500, bmax = std::ceil(bmax / 5) * 5;
    auto X = [&](double g) { return int(L + (W - L - R) * std::log2(std::max(g, 1.0)) / std::log2(gmax)); };
    auto Y = [&](double b) { return int(H - B - (H - T - B) * b / bmax); };
    cv::line(img, {L, H - B}, {W - R, H - B}, {0, 0, 0}, 1);
    cv::line(img, {L, H - B}, {L, T}, {0, 0, 0}, 1);
    for (double g = 1; g <= gmax; g *= 4) {
      cv::line(img, {X(g), H - B}, {X(g), H - B + 5}, {0, 0, 0}, 1);
      cv::putText(img, std::to_string(int(g)), {X(g) - 10, H - B + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0});
    }
    for (double b = 0; b <= bmax; b += 5) {
      cv::line(img, {L - 5, Y(b)}, {L, Y(b)}, {0, 0, 0}, 1);
      cv::putText(img, std::to_string(int(b)), {L - 35, Y(b) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0});
    }
    cv::putText(img, "GOP/s (log2)", {W / 2 - 60, H - 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0});
    cv::putText(img, "GB/s", {10, T + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0});
    cv::putText(img, "Figure 5.13: throughput vs bandwidth, 200 MHz", {L, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0});
    const cv::Scalar col[] = {{200, 0, 0}, {0, 150, 0}, {0, 0, 220}, {180, 0, 180}, {0, 140, 200}};
    unsigned ki = 0;
    for (unsigned k : {3u, 5u, 7u, 9u, 11u}) {
      for (unsigned tn : {2u, 4u, 8u, 16u, 32u, 64u}) {
        const Point* prev = nullptr;
        for (const Point& p : pts_) {
          if (p.k != k || p.tn != tn) continue;
          const cv::Point q(X(p.gops), Y(p.gbps));
          if (prev) cv::line(img, {X(prev->gops), Y(prev->gbps)}, q, col[ki], 1);
          cv::circle(img, q, p.measured ? 4 : 2, col[ki], p.measured ? -1 : 1);
          prev = &p;
        }
      }
      cv::putText(img, "K=" + std::to_string(k), {W - R + 20, T + 30 + 25 * int(ki)}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                  col[ki]);
      ++ki;
    }
    cv::putText(img, "filled: cycle core", {W - R + 20, T + 170}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
    cv::putText(img, "open: structural model", {W - R + 20, T + 190}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
    cv::putText(img, "lines: one T_N, T_M 2..64", {W - R + 20, T + 210}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
    Image out;
    out.width = W, out.height = H, out.channels = 3;
    out.data.assign(img.data, img.data + img.total() * 3);
    if (!write_png(png_, out)) throw std::runtime_error("cnn_reconf_dse: cannot write '" + png_ + "'");
  }

  ScenarioEnv& env_;
  double mhz_ = 200, tie_ = 2;
  unsigned h_ = 56, w_ = 56, m_ = 128, n_ = 128, budget_ = 800, max_bytes_ = 8, measured_ = 0;
  bool measure_ = true;
  std::string csv_, png_;
  std::vector<Point> pts_;
  double max_err_ = 0;
};

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "cnn_reconf_dse", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new Dse(env));
  });
}
