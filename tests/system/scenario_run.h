// What the system tests share: run a scenario binary of this build with its output captured,
// run it with a JSON report and read the report back, get a metric from the report.
#pragma once

#include <initializer_list>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace zvp::test {

// The scenario configuration files of the source tree, with a trailing '/'.
inline const std::string kConfigDir = std::string(ZVP_SOURCE_DIR) + "/scenarios/configs/";

// Exit code (-1 when the process did not exit normally) and stdout + stderr.
struct Result {
  int code;
  std::string out;
};

// Runs `cmd` through the shell with stderr merged into stdout.
inline Result run_command(const std::string& cmd) {
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  Result r{-1, ""};
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) r.out.append(buf, n);
  const int st = pclose(f);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// The value of metric `k` of a JSON report; a test failure (and -1) when it is missing.
inline double metric(const nlohmann::json& j, const std::string& k) {
  if (!j.contains("metrics") || !j["metrics"].contains(k)) {
    ADD_FAILURE() << "metric " << k << " missing";
    return -1;
  }
  return j["metrics"][k].get<double>();
}

// The scenario binaries of this build (build/scenarios/<bin>) as one test file uses them: a
// default binary for the calls that name none, and the temporary files of the file at
// build/test_tmp_<tag><name>.
class ScenarioRunner {
 public:
  explicit ScenarioRunner(std::string tmp_tag, std::string default_bin = "")
      : tag_(std::move(tmp_tag)), bin_(std::move(default_bin)) {}

  static std::string path(const std::string& bin) {
    return std::string(ZVP_BUILD_DIR) + "/scenarios/" + bin;
  }
  static bool built(const std::string& bin) {
    struct stat st;
    return stat(path(bin).c_str(), &st) == 0;
  }

  std::string tmp(const std::string& name) const {
    return std::string(ZVP_BUILD_DIR) + "/test_tmp_" + tag_ + name;
  }

  Result run(const std::string& bin, const std::string& args) const {
    return run_command(path(bin) + " " + args);
  }
  Result run(const std::string& args) const { return run(bin_, args); }

  // Runs quietly with a JSON report at tmp(name + ".json"), expects exit code 0 and returns the
  // report (null when none was written).
  nlohmann::json run_json(const std::string& bin, const std::string& args,
                          const std::string& name) const {
    const std::string json = tmp(name + ".json");
    std::remove(json.c_str());
    const Result r = run(bin, args + " --quiet --json " + json);
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream in(json);
    nlohmann::json j;
    if (in) in >> j;
    return j;
  }
  nlohmann::json run_json(const std::string& args, const std::string& name) const {
    return run_json(bin_, args, name);
  }

 private:
  std::string tag_, bin_;
};

// ISS tests: whether this build has a system's ARM program and the instruction-set simulator;
// one scenario run natively and in cpu.mode = iss with the same arguments; the counts both
// runs must have at zero, and the figures both must have equal.
inline bool iss_program_ready(const ScenarioRunner& r, const std::string& bin) {
  struct stat st;
  if (stat((std::string(ZVP_BUILD_DIR) + "/firmware/arm/" + bin + ".elf").c_str(), &st) != 0 || !r.built(bin))
    return false;
  const Result res = r.run(bin, "--set cpu.mode=iss --set cpu.elf=/nonexistent.elf --quiet");
  return res.out.find("no instruction-set simulator") == std::string::npos;
}

struct NativeAndIss {
  nlohmann::json nat, iss;
  bool ok() const { return !nat.is_null() && !iss.is_null(); }
};

inline NativeAndIss run_native_and_iss(const ScenarioRunner& r, const std::string& bin, const std::string& args,
                                       const std::string& tag) {
  return {r.run_json(bin, args, tag + "_native"), r.run_json(bin, args + " --set cpu.mode=iss", tag + "_iss")};
}

inline void expect_zero_in_both(const NativeAndIss& p, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    EXPECT_EQ(metric(p.nat, k), 0) << k;
    EXPECT_EQ(metric(p.iss, k), 0) << k;
  }
}

// Within rel of the native run's value, which must be positive.
inline void expect_close_in_both(const NativeAndIss& p, std::initializer_list<const char*> keys, double rel) {
  for (const char* k : keys) {
    const double n = metric(p.nat, k), i = metric(p.iss, k);
    EXPECT_GT(n, 0) << k;
    EXPECT_NEAR(i, n, rel * n) << k << ": native " << n << ", iss " << i;
  }
}

inline void expect_equal_in_both(const NativeAndIss& p, std::initializer_list<const char*> keys) {
  for (const char* k : keys) EXPECT_EQ(metric(p.iss, k), metric(p.nat, k)) << k;
}

}  // namespace zvp::test
