// What the system tests share: run a scenario binary of this build with its output captured,
// run it with a JSON report and read the report back, get a metric from the report.
#pragma once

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

}  // namespace zvp::test
