// The scenario runs of reproduce: one child process per distinct (binary, config, args), at
// most `jobs` at a time, each writing its JSON report and its log to a temporary folder and its
// files (plots, CSV) to the output folder. A run that rejects a global --set key ("--set:
// unknown key": its binary has no such component) runs again without the global settings.
#pragma once
#include <sys/types.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace zvp {
namespace reproduce {

struct Run {
  std::string binary, config, args;
  std::string json_path, log_path;
  pid_t pid = 0;
  int status = -1;
  nlohmann::json report;
  bool sets = true;  // pass the global --set (dropped for a binary that does not know the key)
};

struct RunSetup {
  std::string bindir;               // the scenario binaries
  std::string src;                  // the source tree (scenarios/configs)
  std::string outdir;               // the runs' working folder
  std::vector<std::string> sets;    // --set passed to every run
  int jobs = 1;
  bool quiet = false;
  // Wall seconds of earlier runs (one line per run: seconds, a tab, the run's key), read to
  // start the longest runs first and rewritten with this call's figures; empty: not used.
  std::string times_file;
};

// The key of a run in the times file: binary, config, arguments and the global settings it
// takes.
std::string run_key(const Run& r, const std::vector<std::string>& sets);
// The order in which runs start: those with a known time longest first, the others before
// them in their given order (a run never seen may be the longest). The order changes which
// runs share the machine, never a result.
std::vector<size_t> start_order(const std::vector<Run>& runs, const std::vector<std::string>& sets,
                                const std::map<std::string, double>& seconds);
std::map<std::string, double> read_times(const std::string& path);

// Runs `runs` (run_of: key -> index, updated when a run is repeated without the global --set);
// returns the binaries that did not read the global settings.
std::set<std::string> run_all(std::vector<Run>& runs, std::map<std::string, size_t>& run_of, const RunSetup& setup);

// The folder of the running executable.
std::string self_dir();

// The ARM program of a scenario binary for cpu.mode = iss (<binary>.elf of the ARM firmware
// build), empty when this build has no instruction-set simulator or no such program; then
// arm_program_missing says why.
std::string arm_program(const std::string& binary);
std::string arm_program_missing(const std::string& binary);

// "iss" when the run's PS software was the ARM program on the instruction-set simulator (the
// last cpu.mode among its arguments and, if it took them, the global settings), else "native".
std::string ps_model(const Run& r, const std::vector<std::string>& sets);

}  // namespace reproduce
}  // namespace zvp
