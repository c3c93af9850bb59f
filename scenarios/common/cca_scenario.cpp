#include "scenarios/common/cca_scenario.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "platform/sim/image_read.h"
#include "platform/sim/output_file.h"
#include "platform/sim/stats.h"

namespace zvp {

namespace {

// Sign segmentation. The thesis says only that the frames were segmented "on the basis of
// particular attributes, such as shapes and/or colors"; the thresholds are the model's.
//  Red: R > 90 and R exceeds G and B by 40 (the red rim of prohibitory / warning signs in
//    well-lit images).
//  Chroma: a pixel is red when R > 40 and R > 1.6 max(G, B), blue when B > 40 and
//    B > 1.6 max(R, G): a ratio, so that dark crops (e.g. a no-entry sign at R = 52, G = 14)
//    segment too, and blue mandatory signs are found.
void place_sign(std::vector<uint8_t>& f, unsigned w, const cv::Mat& big, unsigned x0, unsigned y0, bool chroma,
                uint8_t fg_value) {
  for (int r = 0; r < big.rows; ++r)
    for (int c = 0; c < big.cols; ++c) {
      const cv::Vec3b p = big.at<cv::Vec3b>(r, c);
      const int b = p[0], g = p[1], red = p[2];
      const bool fg = chroma ? (red > 40 && 5 * red > 8 * std::max(g, b)) || (b > 40 && 5 * b > 8 * std::max(red, g))
                             : red > 90 && red > g + 40 && red > b + 40;
      if (fg) f[size_t(y0 + r) * w + x0 + c] = fg_value;
    }
}

// One row of a GTSRB annotation file (Filename;Width;Height;...): the image and the size of the
// original crop it was cut from.
struct SignEntry {
  std::string file;
  unsigned width = 0, height = 0;
};

std::vector<SignEntry> read_sign_list(Config& c, const std::string& path) {
  const std::string why = input_file_problem(path);
  if (!why.empty()) c.fail("app.gtsrb_list", "'" + path + "' " + why + "; accepted a GTSRB annotation file");
  std::ifstream in(path);
  if (!in) c.fail("app.gtsrb_list", "cannot read '" + path + "'");
  std::vector<SignEntry> v;
  std::string line;
  unsigned n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1 || line.empty()) continue;  // header
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ';');) f.push_back(t);
    SignEntry e;
    try {
      if (f.size() < 3) throw std::invalid_argument("fields");
      e.file = f[0];
      e.width = unsigned(std::stoul(f[1]));
      e.height = unsigned(std::stoul(f[2]));
    } catch (const std::exception&) {
      c.fail("app.gtsrb_list", "'" + path + "' line " + std::to_string(n) + ": '" + line +
                                   "', accepted Filename;Width;Height;... (GTSRB annotation format)");
    }
    if (e.width < 1 || e.height < 1)
      c.fail("app.gtsrb_list", "'" + path + "' line " + std::to_string(n) + ": size must be at least 1x1");
    v.push_back(e);
  }
  if (v.empty()) c.fail("app.gtsrb_list", "'" + path + "' lists no image");
  return v;
}

}  // namespace

std::string cca_fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

CcaFrameKeys read_cca_frame_keys(Config& c, const std::vector<std::string>& inputs, const std::string& input_desc,
                                 bool more, const std::string& pgm_desc, const std::string& check_desc) {
  CcaFrameKeys k;
  k.input = c.get_string("app.input", inputs.front(), inputs, input_desc);
  k.frames = static_cast<unsigned>(c.get_int("app.frames", 4, 1, 32, "frames to process"));
  k.seed = static_cast<unsigned>(c.get_int("app.seed", 4242, 0, 1 << 30, "placement / pixel seed"));
  k.density = c.get_double("app.density", 0.05, 0, 1, "foreground probability (input = random)");
  if (more)
    k.chain_labels = static_cast<unsigned>(c.get_int(
        "app.chain_labels", 0, 0, 256, "labels of the worst-case chain (0 = N_L; input = chain)"));
  k.gtsrb_dir = c.get_path("app.gtsrb_dir", std::string(ZVP_SOURCE_DIR) + "/tests/data/gtsrb",
                           "folder of 00000.png ... (input = gtsrb)");
  k.gtsrb_scale = static_cast<unsigned>(c.get_int("app.gtsrb_scale", 3, 1, 10, "sign upscale factor"));
  if (more) {
    k.gtsrb_first = static_cast<unsigned>(c.get_int("app.gtsrb_first", 0, 0, 19, "first sign image"));
    k.gtsrb_list = c.get_path("app.gtsrb_list", std::string(ZVP_SOURCE_DIR) + "/tests/data/gtsrb_table42/signs.csv",
                              "GTSRB annotation file (Filename;Width;Height;...), images beside it, each "
                              "resized to its Width x Height (input = gtsrb_list)");
    k.chroma = c.get_string("app.segment", "red", {"red", "chroma"},
                            "sign segmentation: red (R > 90, R > G + 40, R > B + 40) or chroma (red or "
                            "blue by ratio: R or B > 1.6 x the other two)") == "chroma";
  }
  k.pgm = c.get_path("app.pgm", "", pgm_desc);
  if (!k.pgm.empty() && k.input != "pgm")
    c.fail("app.pgm", "only with app.input = pgm (app.input = " + k.input + " ignores it)");
  k.check_input = c.get_bool("app.check_input", true, check_desc);
  return k;
}

CcaFrames make_cca_frames(Config& c, const CcaFrameKeys& k, unsigned w, unsigned h, uint8_t fgv,
                          const CcaPgmCheck& pgm, const std::function<std::vector<uint8_t>(unsigned, std::string&)>& chain) {
  std::mt19937 rng(k.seed);
  std::vector<SignEntry> signs;
  std::string list_dir;
  if (k.input == "gtsrb_list") {
    signs = read_sign_list(c, k.gtsrb_list);
    const size_t slash = k.gtsrb_list.find_last_of('/');
    list_dir = slash == std::string::npos ? "." : k.gtsrb_list.substr(0, slash);
  }
  CcaFrames out;
  for (unsigned i = 0; i < k.frames; ++i) {
    std::vector<uint8_t> f(size_t(w) * h, 0);
    std::string name;
    if (k.input == "random") {
      std::bernoulli_distribution fg(k.density);
      for (auto& p : f) p = fg(rng) ? fgv : 0;
      name = "random" + std::to_string(i);
    } else if (k.input == "chain" || (k.input == "worst_mix" && i % 2 == 1)) {
      f = chain(k.chain_labels, name);
    } else if (k.input == "gtsrb" || k.input == "worst_mix") {
      const unsigned idx = (k.gtsrb_first + (k.input == "gtsrb" ? i : i / 2)) % 20;
      char file[16];
      std::snprintf(file, sizeof file, "%05u.png", idx);
      const std::string path = k.gtsrb_dir + "/" + file;
      Image sign = read_image(path, ImageLoad::kColour);
      if (sign.empty()) c.fail("app.gtsrb_dir", "cannot read " + path + " (expects 00000.png .. 00019.png)");
      const cv::Mat img(int(sign.height), int(sign.width), CV_8UC3, sign.data.data());
      const unsigned sw = unsigned(img.cols) * k.gtsrb_scale, sh = unsigned(img.rows) * k.gtsrb_scale;
      if (sw > w || sh > h) c.fail("app.gtsrb_scale", "the scaled sign does not fit the frame");
      const unsigned x0 = rng() % (w - sw + 1), y0 = rng() % (h - sh + 1);
      cv::Mat big;
      cv::resize(img, big, cv::Size(), k.gtsrb_scale, k.gtsrb_scale, cv::INTER_LINEAR);
      place_sign(f, w, big, x0, y0, k.chroma, fgv);
      name = file;
    } else if (k.input == "gtsrb_list") {
      const SignEntry& e = signs[i % signs.size()];
      const std::string path = list_dir + "/" + e.file;
      Image sign = read_image(path, ImageLoad::kColour);
      if (sign.empty()) c.fail("app.gtsrb_list", "cannot read " + path);
      const cv::Mat img(int(sign.height), int(sign.width), CV_8UC3, sign.data.data());
      if (e.width > w || e.height > h)
        c.fail("app.gtsrb_list", e.file + ": " + std::to_string(e.width) + "x" + std::to_string(e.height) +
                                     " does not fit the frame");
      cv::Mat big;
      cv::resize(img, big, cv::Size(int(e.width), int(e.height)), 0, 0, cv::INTER_LINEAR);
      const unsigned x0 = rng() % (w - e.width + 1), y0 = rng() % (h - e.height + 1);
      place_sign(f, w, big, x0, y0, k.chroma, fgv);
      name = e.file;
    } else {  // pgm
      Image img = read_image(k.pgm, ImageLoad::kAsStored);
      if (img.empty() || img.channels != 1)
        c.fail("app.pgm", "'" + k.pgm + "' is not a readable 8-bit single-channel image (PGM or grey PNG)");
      pgm(img.data, img.width, img.height, f);
      name = k.pgm;
    }
    out.px.push_back(std::move(f));
    out.names.push_back(name);
  }
  return out;
}

void CcaScenario::build(const std::string& design) {
  Config& c = env_.cfg;
  bd::SystemArgs args;
  args.default_design = bd::designs_dir() + "/" + design + ".ini";
  args.default_stream_depth = static_cast<unsigned>(c.get_int(
      "app.fifo_depth", 16, 2, 4096, "depth of each AXI4-Stream FIFO in beats (default of bd.stream.*.depth)"));
  sys_ = std::make_unique<bd::System>(c, args);
}

bool CcaScenario::configure_iss(const std::string& elf, const std::string& params_symbol,
                                const std::vector<std::vector<uint8_t>>& frames, std::function<void(int)> mark) {
  if (!iss_.configure(env_.cfg, ZVP_ARM_FIRMWARE_DIR, elf, sys_->ps(), {params_symbol})) return false;
  iss_.set_xparams(sys_->xparams());
  for (size_t k = 0; k < frames.size(); ++k) iss_.iss().set_input(ZVP_SIM_INPUT_DATA0 + unsigned(k), frames[k]);
  iss_.iss().set_hooks([this](const std::string& s) { env_.report_progress(s); }, std::move(mark));
  return true;
}

void CcaScenario::run_iss(Hal& hal, const std::function<void()>& read) {
  env_.report_progress("ARM program " + iss_.params().elf);
  iss_.run(hal);
  read();
}

std::string CcaScenario::instance(const std::string& role, const std::string& type) {
  Config& c = env_.cfg;
  const std::string key = "app." + role;
  const std::string n = c.get_string(key, role, {}, "the design's " + type + " instance the firmware uses as " + role);
  if (!sys_->has_ip(n) || sys_->type_of(n) != type) c.fail(key, "the design has no " + type + " instance '" + n + "'");
  return n;
}

void CcaScenario::report_rate(unsigned frames, double period, double npx, double mhz, const std::string& table) {
  StatsRegistry& s = env_.stats;
  const double fps = 1.0 / period;
  s.value("frames", frames, "frames", "frames processed");
  s.value("frame_period_us", period * 1e6, "us", "mean START-to-START time of a frame");
  s.value("fps", fps, "fps", "frames per second of the whole system");
  s.value("Mpps", fps * npx / 1048576.0, "Mpps", "pixels per second / 2^20 (" + table + " convention)");
  s.value("Mpps_1e6", fps * npx / 1e6, "Mpps", "pixels per second / 10^6");
  s.value("cycles_per_pixel", period * mhz * 1e6 / npx, "cycles/pixel",
          "accelerator clock cycles per pixel over the whole frame period");
}

}  // namespace zvp
