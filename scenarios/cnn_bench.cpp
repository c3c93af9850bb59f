// cnn_bench: simulation speed of the SIMD CNN system (thesis sections 5.2-5.3). For each config
// it runs one full VGG-16 inference with the cnn_vgg16 binary (a child process: one SystemC
// elaboration per process) and reports its wall time and simulated accelerator cycles per wall
// second; beside it, in this process, the plain int8 reference of the same network (conv + ReLU
// + quantization + pooling of ip/cnn_simd/cnn_ref.h, built with the project's Release flags,
// -O3) on the same seeded weights and input, whose last ofmaps must equal the simulation's.
// Prints figures only; nothing about speed is asserted. Exit code 1 if the ofmaps differ.
//
//   build/scenarios/cnn_bench [--layers N] [CONFIG.ini ...]
// CONFIG defaults to cnn_vgg16_z7045_tm8_tn8.ini and cnn_vgg16_z7020_tm8_tn2.ini (looked up in
// scenarios/configs/ unless a path with '/' is given); --layers N runs the first N CONV layers.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/cnn/cnn_net.h"
#include "ip/cnn_simd/cnn_ref.h"

namespace {

namespace cn = zvp::fw::cnn;
namespace cr = zvp::cnn_ref;
using Clock = std::chrono::steady_clock;

double secs(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "cnn_bench: %s\nusage: cnn_bench [--layers N (1..13)] [CONFIG.ini ...]\n",
               why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  unsigned nlayers = 13;
  std::vector<std::string> cfgs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--layers") {
      if (i + 1 >= argc) usage("--layers needs a value");
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end || v < 1 || v > 13) usage(std::string("--layers = '") + argv[i] + "', accepted 1..13");
      nlayers = static_cast<unsigned>(v);
    } else if (!a.empty() && a[0] == '-') {
      usage("unknown option '" + a + "'");
    } else {
      cfgs.push_back(a);
    }
  }
  if (cfgs.empty()) cfgs = {"cnn_vgg16_z7045_tm8_tn8.ini", "cnn_vgg16_z7020_tm8_tn2.ini"};
  std::string dir = argv[0];
  dir = dir.find('/') == std::string::npos ? "." : dir.substr(0, dir.rfind('/'));
  const std::string bin = dir + "/cnn_vgg16";
  const std::string cfgdir = std::string(ZVP_SOURCE_DIR) + "/scenarios/configs/";

  // The network as cnn_vgg16 builds it with the default seed (net.seed = 1).
  std::vector<cn::ConvLayer> layers = cn::vgg16_conv_layers();
  layers.resize(nlayers);
  const uint64_t seed = 1;
  bool ps_pool = false;  // conv5_3: 7 pooled columns cannot be packed in pairs: the PS pools
  if (layers.back().pool && (layers.back().w / 2) % 2) layers.back().pool = false, ps_pool = true;

  // Reference: the same weights and input, plain loops.
  std::vector<std::vector<int8_t>> w;
  for (unsigned i = 0; i < layers.size(); ++i) w.push_back(cn::generate_conv_weights(layers[i], seed, i));
  std::vector<uint8_t> in(size_t{layers[0].m} * layers[0].h * layers[0].w);
  cn::SeededGen g(seed * 7919 + 17);
  g.bytes(in.data(), in.size());
  const auto r0 = Clock::now();
  std::vector<uint8_t> cur = in;
  for (const cn::ConvLayer& l : layers)
    cur = cr::conv_layer(cur, w[&l - layers.data()], l.m, l.n, l.h, l.w, l.k, l.shift,
                         l.pool ? cr::Pool::kMax : cr::Pool::kNone);
  const std::vector<uint8_t> ref_last = cur;
  if (ps_pool) cur = cr::pool2x2(cur, layers.back().n, layers.back().h, layers.back().w, cr::Pool::kMax);
  const double ref_s = secs(r0, Clock::now());
  uint64_t macs = 0;
  for (const cn::ConvLayer& l : layers) macs += l.macs();
  std::printf("[ BENCH    ] cnn_ref VGG-16 CONV x%u (int8, -O3, 1 thread): %.2f s wall, %.2f GMAC/s\n",
              nlayers, ref_s, macs / ref_s / 1e9);

  int rc = 0;
  for (const std::string& c : cfgs) {
    const std::string path = c.find('/') == std::string::npos ? cfgdir + c : c;
    const std::string tag = std::string(dir) + "/cnn_bench_" + std::to_string(&c - cfgs.data());
    const std::string js = tag + ".json", out = tag + ".ofm";
    std::remove(js.c_str());
    std::remove(out.c_str());
    const std::string cmd = bin + " --config " + path + " --set net.network=vgg16 --set net.conv_layers=" +
                            std::to_string(nlayers) + " --set net.verify=false --set net.output_file=" + out +
                            " --quiet --json " + js + " > /dev/null";
    const auto t0 = Clock::now();
    const int st = std::system(cmd.c_str());
    const double wall = secs(t0, Clock::now());
    std::ifstream jf(js);
    if (st != 0 || !jf) {
      std::fprintf(stderr, "cnn_bench: '%s' failed (status %d)\n", cmd.c_str(), st);
      rc = 1;
      continue;
    }
    nlohmann::json j;
    jf >> j;
    const auto& m = j["metrics"];
    const double cyc = m["conv_cycles"].get<double>(), pl = m["sim.pl.active_cycles"].get<double>();
    const double sim_wall = m["sim.wall_s"].get<double>();
    std::ifstream of(out, std::ios::binary);
    const std::vector<uint8_t> got((std::istreambuf_iterator<char>(of)), std::istreambuf_iterator<char>());
    size_t diff = got.size() == ref_last.size() ? 0 : ref_last.size();
    for (size_t i = 0; got.size() == ref_last.size() && i < got.size(); ++i) diff += got[i] != ref_last[i];
    if (diff) rc = 1;
    std::printf("[ BENCH    ] %s: one inference %.2f s wall (process), %.2f s simulating; "
                "%.0f accelerator cycles (%.1f ms simulated CONV), %.3f M cycles/s (PL domain "
                "%.3f M cycles/s); %.2f x the reference; last ofmaps %s\n",
                c.c_str(), wall, sim_wall, cyc, m["t_conv_ms"].get<double>(), cyc / sim_wall / 1e6,
                pl / sim_wall / 1e6, wall / ref_s, diff ? "DIFFER from cnn_ref" : "equal to cnn_ref");
    std::remove(js.c_str());
    std::remove(out.c_str());
  }
  return rc;
}
