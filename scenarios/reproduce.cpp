// reproduce: runs the scenario configs that back each published figure of the thesis and
// prints id | system | metric | paper | simulated | error % | calibrated/predicted.
//
//   reproduce [--only ID,ID,...] [--set KEY=VALUE ...] [--json FILE] [--md FILE] [--jobs N] [--quiet]
//
// --set is passed to every scenario run (after the row's own arguments), e.g. --set ddr.model=device.
// After the table, the bottleneck of every run (what bounded the rows it backs); --out DIR gets
// reproduce_<system>.png, the paper against the simulated value of each numeric row.
//
// The figures are the project's copy in scenarios/paper_targets.csv; scenarios/reproduce.csv
// says which scenario run and metric reproduce each. Every scenario runs in a child process.
// The tables, the runs and the report: scenarios/common/reproduce_{csv,runs,report}.*.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "platform/sim/output_file.h"
#include "scenarios/common/reproduce_csv.h"
#include "scenarios/common/reproduce_report.h"
#include "scenarios/common/reproduce_runs.h"

using zvp::reproduce::parse_number;
using zvp::reproduce::read_csv;
using zvp::reproduce::Run;

int main(int argc, char** argv) {
  std::set<std::string> only;
  std::string json_out, md_out, golden_in, golden_out, out_dir = "reproduce_out";
  std::vector<std::string> sets;  // --set passed to every run
  int jobs = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto need = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "reproduce: option " << a << " needs a value\n";
        std::exit(2);
      }
      if (std::string(argv[i + 1]).rfind("--", 0) == 0) {
        std::cerr << "reproduce: option " << a << " needs a value, got the option '" << argv[i + 1] << "'\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--only") {
      std::stringstream ss(need());
      std::string id;
      while (std::getline(ss, id, ','))
        if (!id.empty()) only.insert(id);
    } else if (a == "--set") {
      sets.push_back(need());
    } else if (a == "--json") {
      json_out = need();
    } else if (a == "--md") {
      md_out = need();
    } else if (a == "--out") {
      out_dir = need();
    } else if (a == "--jobs") {
      std::string v = need();
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || n < 1 || n > 64) {
        std::cerr << "reproduce: --jobs '" << v << "': accepted an integer in [1, 64]\n";
        return 2;
      }
      jobs = static_cast<int>(n);
    } else if (a == "--golden") {
      golden_in = need();
    } else if (a == "--write-golden") {
      golden_out = need();
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--help" || a == "-h") {
      std::cout << "usage: reproduce [--only ID,ID,...] [--set KEY=VALUE ...] [--json FILE] [--md FILE] "
                   "[--jobs N] [--quiet]\n"
                   "                 [--out DIR] [--golden FILE] [--write-golden FILE]\n"
                   "  --out DIR            folder of the files the scenarios write (plots, CSV) and of\n"
                   "                       reproduce_<system>.png (paper vs simulated); default\n"
                   "                       reproduce_out in the current directory\n"
                   "  --set KEY=VALUE      passed to every scenario run (repeatable), e.g. ddr.model=device\n"
                   "  --golden FILE        compare every row's simulated value (exactly) and detail\n"
                   "                       with FILE; differences are listed, exit code 1\n"
                   "  --write-golden FILE  write the rows' simulated values and details to FILE\n";
      return 0;
    } else {
      std::cerr << "reproduce: unknown option '" << a << "' (see --help)\n";
      return 2;
    }
  }
  // Output paths are checked before anything runs.
  for (const auto& o : {std::make_pair(std::string("--json"), json_out), std::make_pair(std::string("--md"), md_out)}) {
    const std::string why = o.second.empty() ? "" : zvp::output_path_problem(o.second);
    if (!why.empty()) {
      std::cerr << "reproduce: " << o.first << " '" << o.second << "': " << why << "\n";
      return 2;
    }
  }
  zvp::install_output_signal_handlers();
  const std::string src = ZVP_SOURCE_DIR;
  std::vector<std::map<std::string, std::string>> targets, how;
  try {
    targets = read_csv(src + "/scenarios/paper_targets.csv");
    how = read_csv(src + "/scenarios/reproduce.csv");
    // One file per system may add rows: scenarios/reproduce.d/*.csv (same columns).
    std::vector<std::string> extra;
    if (FILE* ls = popen(("ls " + src + "/scenarios/reproduce.d/*.csv 2>/dev/null").c_str(), "r")) {
      char line[4096];
      while (std::fgets(line, sizeof line, ls)) {
        std::string f(line);
        while (!f.empty() && (f.back() == '\n' || f.back() == '\r')) f.pop_back();
        if (!f.empty()) extra.push_back(f);
      }
      pclose(ls);
    }
    for (const auto& f : extra)
      for (auto& r : read_csv(f)) how.push_back(r);
  } catch (const std::exception& e) {
    std::cerr << "reproduce: " << e.what() << "\n";
    return 2;
  }
  // The project's reading of every row the model does not reproduce: scenarios/verdicts.csv.
  std::map<std::string, std::map<std::string, std::string>> verdict_of;
  try {
    const std::string vpath = src + "/scenarios/verdicts.csv";
    for (auto& v : read_csv(vpath)) {
      static const std::set<std::string> kinds = {"model", "paper", "definition", "reproduced"};
      if (!kinds.count(v["verdict"]))
        throw std::runtime_error(vpath + ": row '" + v["id"] + "': verdict '" + v["verdict"] +
                                 "': accepted model, paper, definition, reproduced");
      verdict_of[v["id"]] = v;
    }
  } catch (const std::exception& e) {
    std::cerr << "reproduce: " << e.what() << "\n";
    return 2;
  }
  std::set<std::string> known;
  for (auto& t : targets) known.insert(t["id"]);
  for (auto& id : only)
    if (!known.count(id)) {
      std::cerr << "reproduce: --only: unknown figure id '" << id << "'\n";
      return 2;
    }
  std::map<std::string, std::map<std::string, std::string>> how_by_id;
  for (auto& h : how) how_by_id[h["id"]] = h;
  // Rows with ps = iss run their scenario on the instruction-set simulator when this build
  // has it and the system's ARM program exists; otherwise on the native cost model (one line
  // says which rows).
  std::vector<std::string> iss_fallback;
  std::string iss_missing;
  // A --set cpu.mode=... of the user's decides every row's PS model: the ps column then adds
  // nothing, and rows of one config share one run again.
  const bool user_mode = std::any_of(sets.begin(), sets.end(),
                                     [](const std::string& s) { return s.rfind("cpu.mode=", 0) == 0; });
  auto run_args = [&](std::map<std::string, std::string>& h) {
    const std::string ps = h["ps"];
    if (!ps.empty() && ps != "native" && ps != "iss")
      throw std::runtime_error("row '" + h["id"] + "': ps '" + ps + "': accepted iss, native or empty");
    if (ps.empty() || ps == "native" || user_mode) return h["args"];
    const std::string elf = zvp::reproduce::arm_program(h["binary"]);
    if (!elf.empty()) return h["args"] + (h["args"].empty() ? "" : " ") + "--set cpu.mode=iss";
    if (iss_missing.empty()) iss_missing = zvp::reproduce::arm_program_missing(h["binary"]);
    iss_fallback.push_back(h["id"]);
    return h["args"];
  };
  try {
    for (auto& h : how_by_id) h.second["run_args"] = run_args(h.second);
  } catch (const std::exception& e) {
    std::cerr << "reproduce: scenarios/reproduce.d: " << e.what() << "\n";
    return 2;
  }

  // One run per distinct (binary, config, args).
  std::vector<Run> runs;
  std::map<std::string, size_t> run_of;
  // Files the scenarios write (plots, CSV) go to one place, checked before anything runs.
  std::error_code ec;
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir, ec);
  if (out_dir.empty() || ec || !std::filesystem::is_directory(out_dir, ec) ||
      access(out_dir.c_str(), W_OK | X_OK) != 0) {
    std::cerr << "reproduce: --out '" << out_dir << "': cannot create or write to this folder\n";
    return 2;
  }
  char* real = realpath(out_dir.c_str(), nullptr);
  const std::string outdir = real ? real : out_dir;
  std::free(real);
  char tmpl[] = "/tmp/zvp_reproduce_XXXXXX";
  if (!mkdtemp(tmpl)) {
    std::cerr << "reproduce: cannot create a temporary directory\n";
    return 1;
  }
  const std::string tmp = tmpl, bindir = zvp::reproduce::self_dir();
  zvp::remove_on_signal(tmp, true);
  // The instruction-set-simulator runs take longest: they are listed first. Runs start longest
  // first by the wall times of the last reproduce in the same --out folder
  // (reproduce_run_times.tsv), those without one first in this order, so that the short ones
  // fill the jobs beside the long ones at the end (the order changes no result).
  for (const bool iss_pass : {true, false})
    for (auto& t : targets) {
      if (!only.empty() && !only.count(t["id"])) continue;
      auto it = how_by_id.find(t["id"]);
      if (it == how_by_id.end()) continue;
      auto& h = it->second;
      std::string key = h["binary"] + "|" + h["config"] + "|" + h["run_args"];
      if (run_of.count(key)) continue;
      Run r;
      r.binary = h["binary"];
      r.config = h["config"];
      r.args = h["run_args"];
      if ((zvp::reproduce::ps_model(r, sets) == "iss") != iss_pass) continue;
      r.json_path = tmp + "/r" + std::to_string(runs.size()) + ".json";
      r.log_path = tmp + "/r" + std::to_string(runs.size()) + ".log";
      run_of[key] = runs.size();
      runs.push_back(r);
    }
  const std::set<std::string> unused_by = zvp::reproduce::run_all(
      runs, run_of, {bindir, src, outdir, sets, jobs, quiet, outdir + "/reproduce_run_times.tsv"});

  nlohmann::json rows = nlohmann::json::array();
  std::vector<size_t> run_order;                // the runs in the order of their first row
  std::map<size_t, std::vector<std::string>> rows_of_run;
  int failed = 0;
  for (auto& t : targets) {
    if (!only.empty() && !only.count(t["id"])) continue;
    nlohmann::json row;
    row["id"] = t["id"];
    row["system"] = t["system"];
    row["metric"] = t["metric"];
    row["unit"] = t["unit"];
    double pv = 0;
    bool numeric = parse_number(t["paper_value"], pv);
    row["paper"] = numeric ? nlohmann::json(pv) : nlohmann::json(t["paper_value"]);
    row["simulated"] = nullptr;
    row["error_pct"] = nullptr;
    auto it = how_by_id.find(t["id"]);
    if (it == how_by_id.end()) {
      row["basis"] = "not modelled";
    } else {
      auto& h = it->second;
      const size_t ri = run_of[h["binary"] + "|" + h["config"] + "|" + h["run_args"]];
      Run& r = runs[ri];
      if (!rows_of_run.count(ri)) run_order.push_back(ri);
      rows_of_run[ri].push_back(t["id"]);
      row["bottleneck"] = zvp::reproduce::bottleneck_of(r.report);
      row["basis"] = h["basis"];
      row["config"] = h["config"];
      row["ps"] = zvp::reproduce::ps_model(r, sets);
      if (r.status != 0) {
        ++failed;
        std::ifstream log(r.log_path);
        std::string line, last;
        while (std::getline(log, line))
          if (!line.empty()) last = line;
        row["detail"] = "scenario failed (exit " + std::to_string(r.status) + "): " + last;
      } else {
        const std::string m = h["metric"];
        if (m.rfind("detail:", 0) == 0) {
          auto& d = r.report["details"];
          std::string k = m.substr(7);
          row["detail"] = d.contains(k) ? d[k].get<std::string>() : std::string("missing detail ") + k;
        } else if (r.report["metrics"].contains(m)) {
          double scale = 1;
          if (!h["scale"].empty()) parse_number(h["scale"], scale);
          double v = r.report["metrics"][m].get<double>() * scale;
          row["simulated"] = v;
          if (numeric && pv != 0) row["error_pct"] = (v - pv) / pv * 100.0;
          if (r.report.contains("details") && r.report["details"].contains(t["id"]))
            row["detail"] = r.report["details"][t["id"]];
        } else {
          ++failed;
          row["detail"] = "metric '" + m + "' missing from the report";
        }
      }
    }
    // Verdict: within 5 % of a numeric paper figure is reproduced; otherwise the reading in
    // verdicts.csv (model: the model is off, the cause named; paper: the paper's own numbers
    // disagree; definition: the figure counts something else), or "open" when there is none.
    auto v = verdict_of.find(t["id"]);
    const bool close = !row["error_pct"].is_null() && std::fabs(row["error_pct"].get<double>()) <= 5.0;
    if (close) row["verdict"] = "reproduced";
    else if (v != verdict_of.end()) row["verdict"] = v->second.at("verdict");
    else row["verdict"] = row["error_pct"].is_null() ? "-" : "open";
    row["note"] = v != verdict_of.end() ? v->second.at("note") : std::string();
    rows.push_back(row);
  }
  // What bounded each run: its report's bottleneck summary.
  nlohmann::json run_list = nlohmann::json::array();
  for (size_t ri : run_order) {
    const Run& r = runs[ri];
    run_list.push_back({{"binary", r.binary},
                        {"config", r.config},
                        {"args", r.args},
                        {"ps", zvp::reproduce::ps_model(r, sets)},
                        {"rows", rows_of_run[ri]},
                        {"bottleneck", r.status == 0 ? zvp::reproduce::bottleneck_of(r.report) : nlohmann::json()}});
  }
  std::string fallback;
  if (!iss_fallback.empty()) {
    std::string ids;
    for (const auto& id : iss_fallback)
      if (only.empty() || only.count(id)) ids += (ids.empty() ? "" : ", ") + id;
    if (!ids.empty()) fallback = "rows " + ids + " run on the native cost model: " + iss_missing;
  }
  std::string md = zvp::reproduce::print_table(rows, sets, unused_by, fallback);
  md += zvp::reproduce::print_bottlenecks(run_list);
  std::fflush(stdout);  // before the golden check's and the plots' lines on stderr
  if (!golden_out.empty() && !zvp::reproduce::write_golden(rows, golden_out)) return 1;
  if (!golden_in.empty()) {
    const int diffs = zvp::reproduce::check_golden(rows, golden_in, quiet);
    if (diffs < 0) return 2;
    failed += diffs;
  }
  int write_failed = 0;
  auto write_out = [&](const std::string& opt, const std::string& path, const std::string& text) {
    const std::string why = path.empty() ? "" : zvp::write_file_atomic(path, text);
    if (!why.empty()) {
      std::cerr << "reproduce: " << opt << " '" << path << "': cannot be written: " << why << "\n";
      write_failed = 1;
    }
  };
  const std::string report = nlohmann::json{{"rows", rows}, {"runs", run_list}}.dump(2) + "\n";
  write_out("--json", json_out, report);
  write_out("--md", md_out, md);
  // The paper against the simulated values, one PNG per system, in the output folder (for the
  // rows with two numbers).
  bool numeric = false;
  for (const auto& r : rows)
    numeric |= r["paper"].is_number() && r["simulated"].is_number() && r["paper"].get<double>() != 0;
  const std::string rows_json = tmp + "/rows.json";
  if (numeric) write_out("(rows for the plots)", rows_json, report);
  if (numeric && !write_failed && !zvp::reproduce::plot_rows(rows_json, outdir, quiet)) write_failed = 1;
  if (!quiet) std::fprintf(stderr, "reproduce: files written by the scenarios are in %s\n", outdir.c_str());
  std::string rm = "rm -rf '" + tmp + "'";
  if (std::system(rm.c_str()) != 0) {
  }
  return failed || write_failed ? 1 : 0;
}
