// The scenario runs of reproduce (reproduce_runs.h).
#include "scenarios/common/reproduce_runs.h"

#include "platform/sim/output_file.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <iterator>
#include <sstream>

namespace zvp {
namespace reproduce {

std::string self_dir() {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  std::string p(buf);
  return p.substr(0, p.rfind('/'));
}

std::string arm_program(const std::string& binary) {
  const std::string dir = ZVP_ARM_FIRMWARE_DIR;
  if (!ZVP_ISS_BUILD || dir.empty()) return "";
  const std::string elf = dir + "/" + binary + ".elf";
  return access(elf.c_str(), R_OK) == 0 ? elf : "";
}

std::string arm_program_missing(const std::string& binary) {
  const std::string dir = ZVP_ARM_FIRMWARE_DIR;
  if (!ZVP_ISS_BUILD) return "this build has no instruction-set simulator (libunicorn-dev, libcapstone-dev)";
  if (dir.empty()) return "this build has no ARM firmware (gcc-arm-none-eabi, libnewlib-arm-none-eabi)";
  return "no ARM program " + dir + "/" + binary + ".elf";
}

std::string ps_model(const Run& r, const std::vector<std::string>& sets) {
  std::string mode = "native";
  std::vector<std::string> words;
  std::stringstream ss(r.args);
  for (std::string w; ss >> w;) words.push_back(w);
  if (r.sets) words.insert(words.end(), sets.begin(), sets.end());
  for (const auto& w : words)
    if (w.rfind("cpu.mode=", 0) == 0) mode = w.substr(9);
  return mode == "iss" ? "iss" : "native";
}

std::string run_key(const Run& r, const std::vector<std::string>& sets) {
  std::string k = r.binary + "|" + r.config + "|" + r.args;
  if (r.sets)
    for (const auto& s : sets) k += " --set " + s;
  return k;
}

std::map<std::string, double> read_times(const std::string& path) {
  std::map<std::string, double> t;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const size_t tab = line.find('\t');
    if (tab == std::string::npos) continue;  // not a line of this file: ignored
    char* end = nullptr;
    const double s = std::strtod(line.c_str(), &end);
    if (end != line.c_str() + tab || !(s >= 0)) continue;
    t[line.substr(tab + 1)] = s;
  }
  return t;
}

std::vector<size_t> start_order(const std::vector<Run>& runs, const std::vector<std::string>& sets,
                                const std::map<std::string, double>& seconds) {
  std::vector<size_t> order(runs.size());
  std::vector<double> cost(runs.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < runs.size(); ++i) {
    order[i] = i;
    auto it = seconds.find(run_key(runs[i], sets));
    if (it != seconds.end()) cost[i] = it->second;
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  return order;
}

std::set<std::string> run_all(std::vector<Run>& runs, std::map<std::string, size_t>& run_of, const RunSetup& setup) {
  const std::string &bindir = setup.bindir, &src = setup.src, &outdir = setup.outdir;
  const std::vector<std::string>& sets = setup.sets;
  const int jobs = setup.jobs;
  const bool quiet = setup.quiet;
  std::set<std::string> unused_by;
  size_t next = 0, running = 0, done = 0;
  std::map<pid_t, size_t> by_pid;
  std::map<std::string, double> times;
  if (!setup.times_file.empty()) times = read_times(setup.times_file);
  std::vector<size_t> order = start_order(runs, sets, times);
  using Clock = std::chrono::steady_clock;
  std::map<size_t, Clock::time_point> started;
  while (done < runs.size()) {
    while (running < static_cast<size_t>(jobs) && next < order.size()) {
      const size_t ri = order[next];
      Run& r = runs[ri];
      std::vector<std::string> args = {bindir + "/" + r.binary};
      if (!r.config.empty()) args.insert(args.end(), {"--config", src + "/scenarios/configs/" + r.config});
      std::stringstream ss(r.args);
      std::string w;
      while (ss >> w) args.push_back(w);
      if (r.sets)
        for (auto& kv : sets) args.insert(args.end(), {"--set", kv});
      args.insert(args.end(), {"--json", r.json_path, "--quiet"});
      pid_t pid = zvp::fork_child();
      if (pid == 0) {
        if (chdir(outdir.c_str()) != 0) _exit(127);
        if (!std::freopen(r.log_path.c_str(), "w", stdout) ||
            !std::freopen(r.log_path.c_str(), "a", stderr))
          _exit(127);
        std::vector<char*> cargs;
        for (auto& s : args) cargs.push_back(const_cast<char*>(s.c_str()));
        cargs.push_back(nullptr);
        execv(cargs[0], cargs.data());
        _exit(127);
      }
      by_pid[pid] = ri;
      started[ri] = Clock::now();
      ++next;
      ++running;
    }
    int st = 0;
    pid_t pid = wait(&st);
    if (pid < 0) break;
    auto it = by_pid.find(pid);
    if (it == by_pid.end()) continue;
    zvp::forget_child_on_signal(pid);
    const size_t idx = it->second;
    Run& r = runs[idx];
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (r.status == 0)
      times[run_key(r, sets)] = std::chrono::duration<double>(Clock::now() - started[idx]).count();
    if (r.status == 2 && r.sets && !sets.empty()) {
      // A binary without the component a global --set addresses rejects the key: run it again
      // without the global settings (they cannot change what it computes).
      std::ifstream lg(r.log_path);
      std::string text((std::istreambuf_iterator<char>(lg)), std::istreambuf_iterator<char>());
      if (text.find("--set: unknown key") != std::string::npos) {
        Run again = r;
        again.sets = false;
        again.status = -1;
        unused_by.insert(again.binary);
        by_pid.erase(it);
        --running;
        ++done;  // the copy is counted when it ends
        for (auto& ro : run_of)
          if (ro.second == idx) ro.second = runs.size();
        order.push_back(runs.size());
        runs.push_back(again);
        continue;
      }
    }
    if (r.status == 0) {
      std::ifstream in(r.json_path);
      try {
        in >> r.report;
      } catch (const std::exception&) {
        r.status = 1;
      }
    }
    --running;
    ++done;
    if (!quiet && isatty(2))
      std::fprintf(stderr, "\rreproduce: %zu/%zu scenario runs done\033[K", done, runs.size());
  }
  if (!quiet && isatty(2)) std::fprintf(stderr, "\n");
  if (!setup.times_file.empty()) {
    std::string text;
    char num[32];
    for (const auto& kv : times) {
      std::snprintf(num, sizeof num, "%.2f", kv.second);
      text += std::string(num) + "\t" + kv.first + "\n";
    }
    // Only the order of later runs depends on it: a file that cannot be written is no error.
    (void)zvp::write_file_atomic(setup.times_file, text);
  }
  return unused_by;
}

}  // namespace reproduce
}  // namespace zvp
