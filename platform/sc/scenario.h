// Command line, configuration, reporting and sweeps shared by every scenario binary.
//
//   <scenario> [--config FILE]... [--set section.key=value]... [--dump-config]
//              [--json FILE] [--vcd FILE] [--quiet]
//              [--sweep key=v1,v2,...]... [--csv FILE] [--jobs N]
//
// A run ends when the firmware returns (or, without firmware, when nothing is left to
// simulate). A run that reaches the simulated-time limit `sim.watchdog_ms` first, or whose
// firmware is still waiting when nothing else can happen, fails (exit code 1) with a message
// naming what the firmware waited for. Outputs (--json, --vcd, --csv and the output keys of the
// configuration) are checked before the run; reports are written whole or not at all.
//
// Bad input (unknown option or key, wrong type, out of range, inconsistent values, missing
// file) prints one message naming what is wrong and what is accepted and exits with code 2
// before anything is simulated. A sweep runs every point of the grid in a child process (one
// SystemC elaboration per process) and writes one CSV row per point.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <systemc>

#include <nlohmann/json.hpp>

#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

struct ScenarioEnv {
  Config& cfg;
  StatsRegistry& stats;
  bool tracing = false;  // --vcd given: shells synchronise every cycle and drive signals
  bool quiet = false;
  bool progress = false;  // stderr is a terminal and not --quiet
  bool progress_lines = false;  // not --quiet, stderr a file or pipe: occasional progress lines
  double ref_clock_mhz = 0;  // clock whose cycles `sim_cycles_per_wall_s` counts
  // When set, `sim_cycles_per_wall_s` counts these cycles (e.g. the cycles a clock domain
  // stepped) instead of simulated time x ref_clock_mhz, so that time spent only by other parts
  // of the system (software on the PS) does not count as cycles of this clock.
  const uint64_t* ref_cycles = nullptr;
  // The scenario's bound on the simulated time of a correct run, in ms (0: none known); the
  // default of sim.watchdog_ms is derived from it.
  double sim_time_bound_ms = 0;
  nlohmann::json extra = nlohmann::json::object();  // scenario-specific report sections
  void report_progress(const std::string& what) const;
};

// Simulated-time limit of the run (sim.watchdog_ms).
sc_core::sc_time run_limit();

class Scenario {
 public:
  virtual ~Scenario() = default;
  // Called after elaboration when --vcd is given.
  virtual void trace(sc_core::sc_trace_file* /*tf*/) {}
  // Runs the simulation (sc_start ...), up to run_limit(). Throws std::runtime_error on a
  // failed run.
  virtual void run() { sc_core::sc_start(run_limit(), sc_core::SC_EXIT_ON_STARVATION); }
  // Registers derived results (fps, GB/s ...) once the run is over.
  virtual void finish() {}
};

using ScenarioFactory = std::function<std::unique_ptr<Scenario>(ScenarioEnv&)>;

// The whole main of a scenario binary. Returns the process exit code.
int scenario_main(int argc, char** argv, const std::string& name, const ScenarioFactory& make);

// Exit code for bad input.
constexpr int kExitBadInput = 2;

}  // namespace zvp
