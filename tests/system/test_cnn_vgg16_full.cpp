// Full-pass regression of the SIMD CNN system (cnn_vgg16): the exact accelerator cycles and DDR
// bytes of every VGG-16 CONV layer, and the pass totals, on both devices against
// tests/data/cnn_simd/golden_vgg16_{z7045,z7020}.json.
//
// It is part of the default suite (about 15-90 s depending on machine load: see the "Speed"
// section of ip/cnn_simd/README.md); `ctest -E CnnVgg16Regression` leaves it out. A shorter check
// of the first layers against the same golden files is GoldenFullPassFirstLayers in
// test_cnn_vgg16.cpp. Both passes run at the same time (two processes).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

const std::string kBin = std::string(ZVP_BUILD_DIR) + "/scenarios/cnn_vgg16";
const std::string kCfg = std::string(ZVP_SOURCE_DIR) + "/scenarios/configs/";
const std::string kData = std::string(ZVP_TEST_DATA) + "/cnn_simd/";

nlohmann::json load(const std::string& path) {
  std::ifstream f(path);
  nlohmann::json j;
  if (f) f >> j;
  return j;
}

}  // namespace

TEST(CnnVgg16Regression, FullPassPerLayerCyclesAndDdrBytes) {
  const std::vector<std::string> devs = {"z7045", "z7020"};
  std::vector<nlohmann::json> golden;
  std::vector<FILE*> procs;
  std::vector<std::string> outs;
  for (const std::string& d : devs) {
    golden.push_back(load(kData + "golden_vgg16_" + d + ".json"));
    ASSERT_TRUE(golden.back().contains("config")) << d;
    const std::string out = std::string(ZVP_BUILD_DIR) + "/test_tmp_cnn_full_" + d + ".json";
    std::remove(out.c_str());
    outs.push_back(out);
    const std::string cmd = kBin + " --config " + kCfg + golden.back()["config"].get<std::string>() +
                            " --quiet --json " + out + " 2>&1";
    procs.push_back(popen(cmd.c_str(), "r"));
    ASSERT_NE(procs.back(), nullptr);
  }
  for (size_t i = 0; i < devs.size(); ++i) {
    std::string log;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, procs[i])) > 0) log.append(buf, n);
    const int st = pclose(procs[i]);
    ASSERT_EQ(st, 0) << devs[i] << "\n" << log.substr(log.size() > 4000 ? log.size() - 4000 : 0);
    const nlohmann::json j = load(outs[i]);
    ASSERT_TRUE(j.contains("metrics")) << devs[i];
    const auto& exp = golden[i]["metrics"];
    EXPECT_EQ(exp.size(), 13u * 2 + 4) << devs[i];  // 13 layers x (cycles, DDR bytes) + totals
    for (auto& [k, v] : exp.items()) {
      ASSERT_TRUE(j["metrics"].contains(k)) << devs[i] << " " << k;
      EXPECT_EQ(j["metrics"][k].get<double>(), v.get<double>()) << devs[i] << " " << k;
    }
  }
}
