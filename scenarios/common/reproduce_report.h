// The results of reproduce: the table on stdout (and its Markdown copy), and the golden file
// every row's simulated value and detail are written to (--write-golden) or compared with,
// exactly (--golden).
#pragma once
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace zvp {
namespace reproduce {

// Prints the table of `rows` (with the global --set and the binaries that did not read them,
// and `fallback`: which instruction-set-simulator rows ran native, and why) and returns it as
// Markdown. Its ps column says whether a row's PS software was the ARM program on the
// instruction-set simulator (iss) or the native firmware charged by the cost model (native).
std::string print_table(const nlohmann::json& rows, const std::vector<std::string>& sets,
                        const std::set<std::string>& unused_by, const std::string& fallback = "");

// The bottleneck of a run's report (kind, resource, busy_share, summary), or null.
nlohmann::json bottleneck_of(const nlohmann::json& report);

// Prints what bounded each run (`runs`: binary, config, args, rows, bottleneck) and returns it
// as Markdown.
std::string print_bottlenecks(const nlohmann::json& runs);

// Draws reproduce_<system>.png (paper vs simulated per row) into `dir` from the rows written to
// `rows_json` with tools/plot.py. Without python3 and matplotlib it prints one warning and
// draws nothing. False (and a message) when the plot failed.
bool plot_rows(const std::string& rows_json, const std::string& dir, bool quiet);

// Writes the rows' simulated values and details to `path`; false (and a message) on failure.
bool write_golden(const nlohmann::json& rows, const std::string& path);

// The rows that differ from the golden file `path` (each listed on stderr), or -1 (and a
// message) when the file cannot be read.
int check_golden(const nlohmann::json& rows, const std::string& path, bool quiet);

}  // namespace reproduce
}  // namespace zvp
