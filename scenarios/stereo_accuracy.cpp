// stereo_accuracy: the accuracy study of thesis section 3.4.1 (Table 3.1). Runs the algorithm
// with the accelerator's exact arithmetic (ip/stereo/stereo_algo: census, matching cost,
// weighted dissimilarity with the ap_ufixed division, winner-take-all) followed by the
// refinement (uniqueness check, filling, 5x5 median) on the Middlebury pairs, and prints the
// bad-pixel rates (1-pixel threshold) in the All, Nonocc and Disc regions beside the "New" rows
// of Table 3.1 (scenarios/stereo_table3_1_new.csv). No SystemC model is simulated.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ip/stereo/stereo_algo.h"
#include "platform/sc/scenario.h"
#include "platform/sim/image_read.h"

namespace {

using namespace zvp;

struct Set {
  const char* name;
  double scale;
  unsigned ndisp;
};
constexpr Set kSets[] = {{"tsukuba", 16, 16}, {"venus", 8, 20}, {"teddy", 4, 60}, {"cones", 4, 60}};

std::vector<unsigned> parse_list(Config& c, const std::string& key, const std::string& v) {
  std::vector<unsigned> out;
  std::stringstream ss(v);
  std::string t;
  while (std::getline(ss, t, ',')) {
    char* end = nullptr;
    const long x = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end || x < 3 || x > 15 || x % 2 == 0)
      c.fail(key, "'" + t + "' is not an odd window size in 3..15 (comma-separated list)");
    out.push_back(static_cast<unsigned>(x));
  }
  if (out.empty()) c.fail(key, "needs at least one window size");
  return out;
}

class StereoAccuracy final : public Scenario {
 public:
  explicit StereoAccuracy(ScenarioEnv& env) : env_(env) {
    Config& c = env.cfg;
    const std::string src = std::string(ZVP_SOURCE_DIR);
    dir_ = c.get_path("accuracy.data_dir", src + "/tests/data/stereo",
                      "folder with <set>_{left,right,gt,nonocc,all,disc}.png");
    const std::string sets = c.get_string("accuracy.sets", "tsukuba,venus,teddy,cones", {},
                                          "comma-separated subset of tsukuba,venus,teddy,cones");
    wts_ = parse_list(c, "accuracy.wt", c.get_string("accuracy.wt", "5", {}, "WT values, e.g. 5,9,13"));
    ws_ = parse_list(c, "accuracy.w", c.get_string("accuracy.w", "5", {}, "W values, e.g. 5,9,13"));
    diagonal_ = c.get_string("accuracy.grid", "full", {"full", "diagonal"},
                             "full: every WT x W pair; diagonal: the pairs WT = W of accuracy.wt "
                             "(accuracy.w must then list the same values)") == "diagonal";
    if (diagonal_ && ws_ != wts_)
      c.fail("accuracy.w", "with accuracy.grid = diagonal it must equal accuracy.wt");
    refine_ = c.get_bool("accuracy.refine", true, "apply the refinement (complete algorithm)");
    const std::string u = c.get_string("accuracy.uniqueness", "keep_best", {"keep_best", "discard_all"},
                                       "uniqueness check: keep_best ([78]: the best-scoring "
                                       "claimant of a candidate keeps it) or discard_all (all "
                                       "claimants discarded)");
    stereo_uniqueness_parse(u, &ropt_.uniqueness);
    table_ = c.get_path("accuracy.paper_table", src + "/scenarios/stereo_table3_1_new.csv",
                        "Table 3.1 'New' rows (paper values, for comparison)");
    std::stringstream ss(sets);
    std::string t;
    while (std::getline(ss, t, ',')) {
      bool found = false;
      for (const Set& s : kSets)
        if (t == s.name) sets_.push_back(s), found = true;
      if (!found) c.fail("accuracy.sets", "'" + t + "' is not one of tsukuba, venus, teddy, cones");
    }
    for (const Set& s : sets_)
      for (const char* f : {"left", "right", "gt", "nonocc", "all", "disc"}) {
        const std::string p = dir_ + "/" + s.name + "_" + f + ".png";
        Image m = read_image(p, ImageLoad::kGrey);
        if (m.empty()) c.fail("accuracy.data_dir", "cannot read image file '" + p + "'");
        imgs_[std::string(s.name) + "_" + f] = std::move(m);
      }
    std::ifstream in(table_);
    if (!in) c.fail("accuracy.paper_table", "cannot read '" + table_ + "'");
    std::string line;
    std::vector<std::string> head;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> cells;
      std::stringstream ls(line);
      std::string cell;
      while (std::getline(ls, cell, ',')) cells.push_back(cell);
      if (head.empty()) {
        head = cells;
        continue;
      }
      for (size_t i = 2; i < cells.size() && i < head.size(); ++i)
        paper_[cells[0] + "_" + cells[1] + "_" + head[i]] = std::stod(cells[i]);
    }
  }

  void run() override {
    const auto t0 = std::chrono::steady_clock::now();
    std::ostringstream d, tab;
    d.setf(std::ios::fixed), tab.setf(std::ios::fixed);
    d.precision(2), tab.precision(2);
    tab << "WT W  set      All (paper)     Nonocc (paper)  Disc (paper)\n";
    double sum_err = 0;
    unsigned n_err = 0;
    for (unsigned wt : wts_)
      for (unsigned w : ws_) {
        if (diagonal_ && w != wt) continue;
        // The per-cell details follow the mean over the cells of this WT, W pair.
        std::ostringstream cells;
        cells.setf(std::ios::fixed);
        cells.precision(2);
        double sum_sim = 0, sum_paper = 0;
        unsigned n_sim = 0, n_paper = 0;
        for (const Set& s : sets_) {
          const std::string k = s.name;
          const Image& L = imgs_[k + "_left"];
          const Image& R = imgs_[k + "_right"];
          StereoParams p;
          p.wt = wt, p.w = w, p.dmin = 0, p.dmax = s.ndisp - 1;
          env_.report_progress(k + " WT=" + std::to_string(wt) + " W=" + std::to_string(w));
          std::vector<uint32_t> score;
          auto disp = stereo_disparity(L.data.data(), R.data.data(), L.width, L.height, p, &score);
          if (refine_) disp = stereo_refine(disp, &score, L.width, L.height, ropt_);
          auto vec = [&](const char* f) {
            return imgs_[k + "_" + f].data;
          };
          const auto gt = vec("gt");
          tab << (wt < 10 ? " " : "") << wt << " " << (w < 10 ? " " : "") << w << " " << k;
          tab << std::string(9 - k.size(), ' ');
          cells << " " << k;
          for (const char* region : {"all", "nonocc", "disc"}) {
            const double e = stereo_bad_pixel_percent(disp, gt, vec(region), s.scale, 1.0);
            const std::string key = std::to_string(wt) + "_" + std::to_string(w) + "_" + k + "_" + region;
            env_.stats.value("err_" + key, e, "%", std::string("bad pixels, region ") + region);
            auto it = paper_.find(key);
            const double pv = it == paper_.end() ? -1 : it->second;
            tab << " " << e << " (" << pv << ")    ";
            cells << " " << region << "=" << e << "(" << pv << ")";
            if (pv > 0) sum_err += e - pv, ++n_err, sum_paper += pv, ++n_paper;
            sum_sim += e, ++n_sim;
          }
          tab << "\n";
          cells << ";";
        }
        const std::string pair = std::to_string(wt) + "_" + std::to_string(w);
        const double mean_sim = sum_sim / n_sim;
        env_.stats.value("mean_err_" + pair, mean_sim, "%",
                         "mean bad-pixel rate over the " + std::to_string(n_sim) + " cells");
        d << "WT=" << wt << " W=" << w << ": mean " << mean_sim;
        if (n_paper == n_sim) {
          env_.stats.value("paper_mean_err_" + pair, sum_paper / n_paper, "%",
                           "Table 3.1 'New': mean over the same cells");
          d << " (Table 3.1 " << sum_paper / n_paper << ")";
        }
        d << ":" << cells.str() << " ";
        tab << "WT=" << wt << " W=" << w << " mean " << mean_sim << " (Table 3.1 "
            << (n_paper ? sum_paper / n_paper : -1) << ")\n";
      }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    env_.stats.value("mean_error_minus_paper", n_err ? sum_err / n_err : 0, "%",
                     "mean of (simulated - Table 3.1) over the cells");
    env_.stats.value("wall_s", wall, "s", "host time of the study");
    env_.extra["details"]["S10"] = d.str();
    if (!env_.quiet) std::printf("%s", tab.str().c_str());
  }

 private:
  ScenarioEnv& env_;
  std::string dir_, table_;
  std::vector<Set> sets_;
  std::vector<unsigned> wts_, ws_;
  bool refine_ = true, diagonal_ = false;
  StereoRefineOptions ropt_;
  std::map<std::string, Image> imgs_;
  std::map<std::string, double> paper_;
};

}  // namespace

int sc_main(int argc, char* argv[]) {
  return zvp::scenario_main(argc, argv, "stereo_accuracy", [](zvp::ScenarioEnv& env) {
    return std::unique_ptr<zvp::Scenario>(new StereoAccuracy(env));
  });
}
