// The results of reproduce (reproduce_report.h).
#include "scenarios/common/reproduce_report.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace zvp {
namespace reproduce {

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

// Golden file: what a change that must not move a simulated number is checked against.
nlohmann::json golden_of(const nlohmann::json& r) {
  nlohmann::json g;
  g["simulated"] = r["simulated"];
  g["detail"] = r.contains("detail") ? r["detail"] : nlohmann::json();
  if (r.contains("ps")) g["ps"] = r["ps"];
  return g;
}

}  // namespace

std::string print_table(const nlohmann::json& rows, const std::vector<std::string>& sets,
                        const std::set<std::string>& unused_by, const std::string& fallback) {
  auto cell = [](const nlohmann::json& v) -> std::string {
    if (v.is_null()) return "-";
    if (v.is_number()) return fmt(v.get<double>());
    return v.get<std::string>();
  };
  std::ostringstream md;
  if (!sets.empty()) {
    std::string all;
    for (auto& kv : sets) all += " --set " + kv;
    std::string skip;
    for (auto& b : unused_by) skip += (skip.empty() ? "" : ", ") + b;
    if (!skip.empty()) skip = " (not read by " + skip + ": run without them)";
    std::printf("settings for every run:%s%s\n", all.c_str(), skip.c_str());
    md << "Settings for every run:" << all << skip << "\n\n";
  }
  if (!fallback.empty()) {
    std::printf("reproduce: %s\n", fallback.c_str());
    md << "Reproduce: " << fallback << "\n\n";
  }
  md << "| id | system | metric | paper | simulated | error % | basis | ps | verdict | note |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::printf("%-4s %-12s %-28s %-22s %-22s %9s  %-11s %-6s %s\n", "id", "system", "metric", "paper",
              "simulated", "error %", "basis", "ps", "verdict");
  for (auto& r : rows) {
    std::string sim = cell(r["simulated"]);
    if (r["simulated"].is_null() && r.contains("detail")) sim = r["detail"].get<std::string>();
    // The table keeps long details short; --json and --md carry them whole.
    std::string sim_tab = sim.size() > 60 ? sim.substr(0, 57) + "..." : sim;
    std::string err = r["error_pct"].is_null() ? "-" : fmt(r["error_pct"].get<double>());
    std::string paper = cell(r["paper"]) + " " + r["unit"].get<std::string>();
    const std::string ps = r.contains("ps") ? r["ps"].get<std::string>() : "-";
    std::printf("%-4s %-12s %-28s %-22s %-22s %9s  %-11s %-6s %s\n", r["id"].get<std::string>().c_str(),
                r["system"].get<std::string>().c_str(), r["metric"].get<std::string>().c_str(),
                paper.c_str(), sim_tab.c_str(), err.c_str(), r["basis"].get<std::string>().c_str(), ps.c_str(),
                r["verdict"].get<std::string>().c_str());
    md << "| " << r["id"].get<std::string>() << " | " << r["system"].get<std::string>() << " | "
       << r["metric"].get<std::string>() << " | " << paper << " | " << sim << " | " << err
       << " | " << r["basis"].get<std::string>() << " | " << ps << " | " << r["verdict"].get<std::string>()
       << " | " << r["note"].get<std::string>() << " |\n";
  }
  return md.str();
}

nlohmann::json bottleneck_of(const nlohmann::json& report) {
  if (!report.is_object() || !report.contains("bottleneck")) return nullptr;
  const auto& b = report["bottleneck"];
  nlohmann::json o = nlohmann::json::object();
  for (const char* k : {"kind", "resource", "busy_share", "summary"})
    if (b.contains(k)) o[k] = b[k];
  return o;
}

std::string print_bottlenecks(const nlohmann::json& runs) {
  std::ostringstream md;
  md << "\n| rows | run | bottleneck |\n|---|---|---|\n";
  std::printf("\nbottleneck of each run:\n");
  for (const auto& r : runs) {
    std::string ids;
    for (const auto& id : r["rows"]) ids += (ids.empty() ? "" : " ") + id.get<std::string>();
    std::string run = r["binary"].get<std::string>();
    if (!r["config"].get<std::string>().empty()) run += " " + r["config"].get<std::string>();
    if (!r["args"].get<std::string>().empty()) run += " " + r["args"].get<std::string>();
    const std::string what = r["bottleneck"].is_object() ? r["bottleneck"].value("summary", std::string("-"))
                                                         : std::string("- (the run failed)");
    std::printf("  %-16s %s\n    %s\n", ids.c_str(), run.c_str(), what.c_str());
    md << "| " << ids << " | " << run << " | " << what << " |\n";
  }
  return md.str();
}

bool plot_rows(const std::string& rows_json, const std::string& dir, bool quiet) {
  const std::string py = ZVP_PYTHON3;
  if (std::system((py + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) != 0) {
    std::fprintf(stderr, "reproduce: warning: no paper-vs-simulated plots (python3 with matplotlib, Debian package "
                         "python3-matplotlib, is not installed)\n");
    return true;
  }
  const std::string cmd = py + " '" + std::string(ZVP_SOURCE_DIR) + "/tools/plot.py' reproduce '" + rows_json +
                          "' --out '" + dir + "'" + (quiet ? " >/dev/null" : " >&2");
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "reproduce: tools/plot.py reproduce failed (status %d); the table is complete\n", rc);
    return false;
  }
  return true;
}

bool write_golden(const nlohmann::json& rows, const std::string& golden_out) {
  nlohmann::json g = nlohmann::json::object();
  for (auto& r : rows) g[r["id"].get<std::string>()] = golden_of(r);
  std::ofstream o(golden_out);
  o << g.dump(1) << "\n";
  if (!o) {
    std::cerr << "reproduce: cannot write '" << golden_out << "'\n";
    return false;
  }
  return true;
}

int check_golden(const nlohmann::json& rows, const std::string& golden_in, bool quiet) {
  nlohmann::json g;
  try {
    std::ifstream in(golden_in);
    if (!in) throw std::runtime_error("cannot open");
    in >> g;
  } catch (const std::exception& e) {
    std::cerr << "reproduce: --golden '" << golden_in << "': " << e.what() << "\n";
    return -1;
  }
  int diffs = 0;
  for (auto& r : rows) {
    const std::string id = r["id"];
    if (!g.contains(id)) {
      std::fprintf(stderr, "golden: %s: not in %s\n", id.c_str(), golden_in.c_str());
      ++diffs;
      continue;
    }
    const nlohmann::json now = golden_of(r), was = g[id];
    if (was.contains("ps") && now.value("ps", std::string("native")) != was["ps"].get<std::string>()) {
      // A row recorded from the ISS that ran on the native cost model (a build without the ARM
      // programs) has other numbers by design: said, not counted as a difference.
      std::fprintf(stderr, "golden: %s: not compared (ran on the %s PS model, the golden value is from %s)\n",
                   id.c_str(), now.value("ps", std::string("native")).c_str(),
                   was["ps"].get<std::string>().c_str());
      continue;
    }
    if (now != was) {
      std::fprintf(stderr, "golden: %s: %s, golden %s\n", id.c_str(), now.dump().c_str(),
                   was.dump().c_str());
      ++diffs;
    }
  }
  if (diffs)
    std::fprintf(stderr, "golden: %d of %zu rows differ from %s\n", diffs, rows.size(),
                 golden_in.c_str());
  else if (!quiet)
    std::fprintf(stderr, "golden: all %zu rows equal %s\n", rows.size(), golden_in.c_str());
  return diffs;
}

}  // namespace reproduce
}  // namespace zvp
