#include "scenario.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "platform/ps7/ps7_cpu.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/elab_checks.h"
#include "platform/sc/reports.h"
#include "platform/sc/run_report.h"
#include "platform/sim/output_file.h"
#include "platform/sim/timeline.h"
#include "platform/sc/vcd_writer.h"

namespace zvp {

void ScenarioEnv::report_progress(const std::string& what) const {
  if (progress) {
    std::fprintf(stderr, "\r[%10.3f ms] %s\033[K", sc_core::sc_time_stamp().to_seconds() * 1e3,
                 what.c_str());
    std::fflush(stderr);
    return;
  }
  if (!progress_lines) return;
  // stderr is a file or a pipe: one line at most every 2 s of wall time.
  static auto last = std::chrono::steady_clock::time_point();
  const auto now = std::chrono::steady_clock::now();
  if (last != std::chrono::steady_clock::time_point() && now - last < std::chrono::seconds(2)) return;
  last = now;
  std::fprintf(stderr, "[%10.3f ms] %s\n", sc_core::sc_time_stamp().to_seconds() * 1e3, what.c_str());
  std::fflush(stderr);
}

namespace {

// The limit in ms (an sc_time may be built only after the time resolution is set).
double g_run_limit_ms = 0;

}  // namespace

sc_core::sc_time run_limit() {
  return g_run_limit_ms > 0 ? sc_core::sc_time(g_run_limit_ms, sc_core::SC_MS)
                            : sc_core::sc_max_time();
}

namespace {

// The kernel prints its banner before sc_main; the reports are cleaner without it.
const bool kNoBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0) == 0;

struct Args {
  std::vector<std::string> configs, sets;
  std::vector<std::pair<std::string, std::vector<std::string>>> sweeps;
  bool dump = false, quiet = false, help = false, list_metrics = false;
  std::string json, vcd, csv, timeline, plot;
  double window_t0_ms = 0, window_t1_ms = 0;  // --trace-window (t1 = 0: no end)
  std::vector<std::string> trace_filter;
  int jobs = 0;
  std::vector<std::string> passthrough;  // what a sweep child gets
};

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void usage(const std::string& name) {
  std::cout << "usage: " << name
            << " [--config FILE]... [--set section.key=value]... [--dump-config]\n"
               "       [--json FILE] [--vcd FILE] [--quiet]\n"
               "       [--timeline FILE] [--trace-window T0:T1] [--trace-filter WORD,...]\n"
               "       [--sweep key=v1,v2,...]... [--csv FILE] [--jobs N]\n"
               "       [--list-metrics] [--plot DIR]\n";
}

Args parse(int argc, char** argv) {
  Args a;
  auto need = [&](int& i, const std::string& opt) -> std::string {
    if (i + 1 >= argc) throw BadInput("option " + opt + " needs a value");
    // "--json --quiet": the next option is not this one's value (write --json=--x for that).
    if (std::string(argv[i + 1]).rfind("--", 0) == 0)
      throw BadInput("option " + opt + " needs a value, got the option '" + argv[i + 1] + "'");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    std::string s = argv[i];
    std::string val;
    auto eq = s.find('=');
    std::string opt = s.substr(0, eq);
    bool inline_val = s.rfind("--", 0) == 0 && eq != std::string::npos &&
                      (opt == "--config" || opt == "--json" || opt == "--vcd" || opt == "--csv" ||
                       opt == "--jobs" || opt == "--timeline" || opt == "--trace-window" ||
                       opt == "--trace-filter" || opt == "--plot");
    const std::string inline_value = inline_val ? s.substr(eq + 1) : std::string();
    auto value = [&]() {
      const std::string v = inline_val ? inline_value : need(i, opt);
      if (v.empty()) throw BadInput("option " + opt + " needs a non-empty value");
      return v;
    };
    if (inline_val) s = opt;
    if (s == "--config") {
      a.configs.push_back(value());
      a.passthrough.insert(a.passthrough.end(), {"--config", a.configs.back()});
    } else if (s == "--set") {
      a.sets.push_back(need(i, s));
      a.passthrough.insert(a.passthrough.end(), {"--set", a.sets.back()});
    } else if (s == "--dump-config") {
      a.dump = true;
    } else if (s == "--json") {
      a.json = value();
    } else if (s == "--vcd") {
      a.vcd = value();
      a.passthrough.insert(a.passthrough.end(), {"--vcd", a.vcd});
    } else if (s == "--timeline") {
      a.timeline = value();
      a.passthrough.insert(a.passthrough.end(), {"--timeline", a.timeline});
    } else if (s == "--trace-window") {
      const std::string v = value();
      a.passthrough.insert(a.passthrough.end(), {"--trace-window", v});
      const auto c = v.find(':');
      auto num = [&](const std::string& t, double& out) {
        char* end = nullptr;
        out = std::strtod(t.c_str(), &end);
        return !t.empty() && *end == '\0' && t.find_first_not_of("0123456789.eE+-") == std::string::npos &&
               std::isfinite(out) && out >= 0;
      };
      if (c == std::string::npos || !num(v.substr(0, c), a.window_t0_ms) ||
          (c + 1 < v.size() && !num(v.substr(c + 1), a.window_t1_ms)) ||
          (a.window_t1_ms > 0 && a.window_t1_ms <= a.window_t0_ms))
        throw BadInput("--trace-window '" + v + "': accepted T0:T1 in ms of simulated time, T0 < T1 (T1 empty: to the end)");
    } else if (s == "--trace-filter") {
      const std::string v = value();
      a.passthrough.insert(a.passthrough.end(), {"--trace-filter", v});
      std::stringstream ss(v);
      for (std::string w; std::getline(ss, w, ',');)
        if (!w.empty()) a.trace_filter.push_back(w);
    } else if (s == "--list-metrics") {
      a.list_metrics = true;
    } else if (s == "--plot") {
      a.plot = value();
    } else if (s == "--quiet") {
      a.quiet = true;
    } else if (s == "--csv") {
      a.csv = value();
    } else if (s == "--jobs") {
      std::string v = value();
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || n < 1 || n > 256)
        throw BadInput("--jobs '" + v + "': accepted an integer in [1, 256]");
      a.jobs = static_cast<int>(n);
    } else if (s == "--sweep") {
      std::string v = need(i, s);
      auto e = v.find('=');
      if (e == std::string::npos || e == 0 || e + 1 == v.size())
        throw BadInput("--sweep '" + v + "': expected section.key=v1,v2,...");
      std::vector<std::string> vals;
      std::stringstream ss(v.substr(e + 1) + ",");
      std::string item;
      while (std::getline(ss, item, ',')) {
        if (item.empty())
          throw BadInput("--sweep '" + v + "': value " + std::to_string(vals.size() + 1) +
                         " is empty; accepted section.key=v1,v2,... with no empty value");
        vals.push_back(item);
      }
      for (const auto& sw : a.sweeps)
        if (sw.first == v.substr(0, e))
          throw BadInput("--sweep " + sw.first + ": given twice; accepted one --sweep per key (list its values once)");
      a.sweeps.emplace_back(v.substr(0, e), vals);
    } else if (s == "--help" || s == "-h") {
      a.help = true;
    } else {
      throw BadInput("unknown option '" + s + "' (see --help)");
    }
  }
  return a;
}

// Nested JSON object from dotted names under a prefix ("ports.hp0.read_bytes").
void put_nested(nlohmann::json& root, const std::string& name, double v) {
  nlohmann::json* node = &root;
  size_t pos = 0;
  while (true) {
    size_t dot = name.find('.', pos);
    std::string part = name.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (dot == std::string::npos) {
      (*node)[part] = v;
      return;
    }
    nlohmann::json& child = (*node)[part];
    if (!child.is_object()) child = nlohmann::json::object();
    node = &child;
    pos = dot + 1;
  }
}

std::string fmt(double v) {
  std::ostringstream os;
  if (v == static_cast<double>(static_cast<long long>(v)) && std::abs(v) < 1e15)
    os << static_cast<long long>(v);
  else
    os << std::setprecision(6) << v;
  return os.str();
}

// Runs `args` (argv[0] first) with stdout and stderr into `log` (or discarded); returns the
// child's pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  pid_t pid = fork_child();
  if (pid == 0) {
    const char* out = log.empty() ? "/dev/null" : log.c_str();
    if (!std::freopen(out, "w", stdout) || !std::freopen(out, "a", stderr)) _exit(127);
    std::vector<char*> cargs;
    for (auto& s : args) cargs.push_back(const_cast<char*>(s.c_str()));
    cargs.push_back(nullptr);
    execv("/proc/self/exe", cargs.data());
    _exit(127);
  }
  return pid;
}

std::string last_line(const std::string& file) {
  std::ifstream log(file);
  std::string line, last;
  while (std::getline(log, line))
    if (!line.empty()) last = line;
  return last;
}

// The sweep's folder of per-point outputs: removed on every way out (also on a signal).
struct TempDir {
  std::string path;
  TempDir() {
    const char* t = std::getenv("TMPDIR");
    std::string tmpl = std::string(t && *t ? t : "/tmp") + "/zvp_sweep_XXXXXX";
    if (!mkdtemp(&tmpl[0]))
      throw std::runtime_error("cannot create a temporary directory in " + tmpl.substr(0, tmpl.rfind('/')));
    path = tmpl;
    remove_on_signal(path, true);
  }
  ~TempDir() {
    std::string rm = "rm -rf '" + path + "'";
    if (std::system(rm.c_str()) != 0) { /* leftover temp files are harmless */ }
    forget_on_signal(path);
  }
};

// Draws the PNGs of a sweep CSV or a time-series CSV into `dir` with tools/plot.py; returns
// false (with a message) when it could not.
bool run_plot(const std::string& name, const std::vector<std::string>& args) {
  std::string cmd = std::string(ZVP_PYTHON3) + " '" + ZVP_SOURCE_DIR + "/tools/plot.py'";
  for (const auto& x : args) {
    std::string q = "'";
    for (char c : x) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    cmd += " " + q + "'";
  }
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << name << ": --plot: tools/plot.py failed (exit " << (WIFEXITED(rc) ? WEXITSTATUS(rc) : rc)
              << "); the report itself is complete\n";
    return false;
  }
  return true;
}

// --plot DIR: a folder that exists or can be created.
std::string plot_dir_problem(const std::string& dir) {
  struct stat st;
  if (stat(dir.c_str(), &st) == 0) return S_ISDIR(st.st_mode) ? "" : "exists and is not a folder";
  if (mkdir(dir.c_str(), 0777) != 0) return std::string("cannot be created: ") + std::strerror(errno);
  return "";
}

int run_sweep(const std::string& self, const Args& a) {
  // The grid of all combinations, first key varying slowest.
  std::vector<std::vector<std::string>> grid(1);
  for (const auto& sw : a.sweeps) {
    if (sw.second.empty()) throw BadInput("--sweep " + sw.first + ": no values");
    std::vector<std::vector<std::string>> next;
    for (const auto& g : grid)
      for (const auto& v : sw.second) {
        next.push_back(g);
        next.back().push_back(v);
      }
    grid.swap(next);
  }
  if (!a.csv.empty()) {
    const std::string why = output_path_problem(a.csv);
    if (!why.empty()) throw BadInput("--csv '" + a.csv + "': " + why);
  }
  if (!a.json.empty()) throw BadInput("--json: not with --sweep (the sweep writes --csv)");
  if (a.list_metrics) throw BadInput("--list-metrics: not with --sweep (list the metrics of one run)");
  if (a.dump) throw BadInput("--dump-config: not with --sweep (dump the configuration of one run)");
  if (!a.plot.empty()) {
    const std::string why = plot_dir_problem(a.plot);
    if (!why.empty()) throw BadInput("--plot '" + a.plot + "': " + why);
  }
  const int jobs =
      a.jobs > 0 ? a.jobs : std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  TempDir tmp;
  const std::string& dir = tmp.path;
  auto point_args = [&](size_t k) {
    std::vector<std::string> args = {self};
    args.insert(args.end(), a.passthrough.begin(), a.passthrough.end());
    for (size_t i = 0; i < a.sweeps.size(); ++i) {
      args.push_back("--set");
      args.push_back(a.sweeps[i].first + "=" + grid[k][i]);
    }
    // Each point its own waveform and timeline: FILE.vcd -> FILE_p<k>.vcd.
    for (size_t i = 1; i + 1 < args.size(); ++i)
      if (args[i] == "--vcd" || args[i] == "--timeline") {
        const std::string ext = args[i] == "--vcd" ? ".vcd" : ".json";
        std::string base = args[i + 1];
        if (base.size() > ext.size() && base.compare(base.size() - ext.size(), ext.size(), ext) == 0)
          base.resize(base.size() - ext.size());
        args[i + 1] = base + "_p" + std::to_string(k) + ext;
      }
    return args;
  };
  // Runs every point (with `extra` arguments) in child processes, `jobs` at a time; returns
  // the exit code of each.
  auto run_all = [&](const std::vector<std::string>& extra, bool per_point_json,
                     const std::string& what) {
    std::vector<int> status(grid.size(), -1);
    std::map<pid_t, size_t> by_pid;
    size_t next = 0, finished = 0;
    while (finished < grid.size()) {
      while (by_pid.size() < static_cast<size_t>(jobs) && next < grid.size()) {
        const size_t k = next++;
        std::vector<std::string> args = point_args(k);
        args.insert(args.end(), extra.begin(), extra.end());
        if (per_point_json) {
          args.push_back("--json");
          args.push_back(dir + "/p" + std::to_string(k) + ".json");
        }
        by_pid[spawn(args, dir + "/p" + std::to_string(k) + ".log")] = k;
      }
      int st = 0;
      pid_t pid = wait(&st);
      if (pid < 0) break;
      auto it = by_pid.find(pid);
      if (it == by_pid.end()) continue;
      status[it->second] = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      forget_child_on_signal(pid);
      by_pid.erase(it);
      ++finished;
      if (!a.quiet && isatty(2))
        std::fprintf(stderr, "\rsweep: %s %zu/%zu points\033[K", what.c_str(), finished,
                     grid.size());
    }
    if (!a.quiet && isatty(2)) std::fprintf(stderr, "\n");
    return status;
  };
  // Every point's configuration is checked (elaborated, not simulated) before any point runs.
  {
    const std::vector<int> st = run_all({"--dump-config"}, false, "checked");
    for (size_t k = 0; k < grid.size(); ++k) {
      if (st[k] == 0) continue;
      std::string point;
      for (size_t i = 0; i < a.sweeps.size(); ++i)
        point += (i ? " " : "") + a.sweeps[i].first + "=" + grid[k][i];
      throw BadInput("--sweep point " + point + ": " +
                     last_line(dir + "/p" + std::to_string(k) + ".log"));
    }
  }
  const std::vector<int> status = run_all({"--quiet"}, true, "ran");
  // Collect metrics, keeping the order of the first point that ran.
  std::vector<std::string> cols;
  std::vector<nlohmann::json> metrics(grid.size());
  std::vector<std::string> errors(grid.size());
  for (size_t k = 0; k < grid.size(); ++k) {
    std::ifstream in(dir + "/p" + std::to_string(k) + ".json");
    if (status[k] == 0 && in) {
      nlohmann::json j;
      try {
        in >> j;
        metrics[k] = j["metrics"];
        if (cols.empty())
          for (auto it = metrics[k].begin(); it != metrics[k].end(); ++it) cols.push_back(it.key());
      } catch (const std::exception& e) {
        errors[k] = std::string("unreadable report: ") + e.what();
      }
    } else {
      errors[k] = "exit " + std::to_string(status[k]) + ": " +
                  last_line(dir + "/p" + std::to_string(k) + ".log");
    }
  }
  std::ostringstream out;
  auto csv_quote = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const auto& sw : a.sweeps) out << csv_quote(sw.first) << ",";
  out << "status";
  for (const auto& c : cols) out << "," << csv_quote(c);
  out << "\n";
  int failed = 0;
  for (size_t k = 0; k < grid.size(); ++k) {
    for (const auto& v : grid[k]) out << csv_quote(v) << ",";
    if (!errors[k].empty()) {
      ++failed;
      out << csv_quote(errors[k]);
      for (size_t c = 0; c < cols.size(); ++c) out << ",";
    } else {
      out << "ok";
      for (const auto& c : cols) {
        out << ",";
        if (metrics[k].contains(c) && metrics[k][c].is_number())
          out << fmt(metrics[k][c].get<double>());
      }
    }
    out << "\n";
  }
  if (a.csv.empty()) {
    std::cout << out.str();
  } else {
    const std::string why = write_file_atomic(a.csv, out.str());
    if (!why.empty()) throw std::runtime_error("--csv '" + a.csv + "': cannot be written: " + why);
  }
  if (!a.quiet) std::fprintf(stderr, "sweep: %zu points, %d failed\n", grid.size(), failed);
  if (!a.plot.empty()) {
    std::string csv = a.csv;
    if (csv.empty()) {
      csv = a.plot + "/sweep.csv";
      const std::string why = write_file_atomic(csv, out.str());
      if (!why.empty()) throw std::runtime_error("--plot: cannot write " + csv + ": " + why);
    }
    std::vector<std::string> args = {"sweep", csv, "--out", a.plot};
    for (const auto& sw : a.sweeps) args.insert(args.end(), {"--key", sw.first});
    if (!run_plot("sweep", args)) return 1;
  }
  return failed ? 1 : 0;
}

}  // namespace

int scenario_main(int argc, char** argv, const std::string& name, const ScenarioFactory& make) {
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const BadInput& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  if (a.help) {
    usage(name);
    return 0;
  }
  if (a.sweeps.empty() && (!a.csv.empty() || a.jobs)) {
    std::cerr << name << ": " << (a.csv.empty() ? "--jobs" : "--csv")
              << ": only with --sweep (a single run writes its report with --json)\n";
    return kExitBadInput;
  }
  install_output_signal_handlers();
  if (!a.sweeps.empty()) {
    try {
      return run_sweep(argv[0], a);
    } catch (const BadInput& e) {
      std::cerr << name << ": " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << name << ": sweep failed: " << e.what() << "\n";
      return 1;
    }
  }
  // Femtoseconds: clock periods such as 1/150 MHz stay exact to well below a cycle.
  sc_core::sc_set_time_resolution(1, sc_core::SC_FS);
  configure_reports();
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  sc_core::sc_report_handler::set_actions("/IEEE_Std_1666/deprecated", sc_core::SC_DO_NOTHING);

  Config cfg;
  StatsRegistry stats;
  ScenarioEnv env{cfg, stats};
  env.tracing = !a.vcd.empty();
  env.quiet = a.quiet;
  env.progress = !a.quiet && isatty(2);
  env.progress_lines = !a.quiet && !env.progress;
  std::unique_ptr<Scenario> sc;
  double sample_us = 100;
  // Started before elaboration: the models see whether a timeline records when they are built.
  if (!a.timeline.empty()) {
    const std::string why = output_path_problem(a.timeline);
    if (!why.empty()) {
      std::cerr << name << ": --timeline '" << a.timeline << "': " << why << "\n";
      return kExitBadInput;
    }
    Timeline::start(a.timeline, a.window_t0_ms * 1e3, a.window_t1_ms * 1e3, a.trace_filter);
  } else if ((a.window_t0_ms > 0 || a.window_t1_ms > 0 || !a.trace_filter.empty()) && a.vcd.empty()) {
    std::cerr << name << ": --trace-window / --trace-filter: only with --timeline FILE or --vcd FILE\n";
    return kExitBadInput;
  }
  try {
    for (const auto& f : a.configs) cfg.load_file(f);
    for (const auto& s : a.sets) cfg.add_override(s);
    sc = make(env);
    // The whole design is known now: its checks run once, before anything is simulated.
    run_design_checks();
    const double bound = env.sim_time_bound_ms;
    const double watchdog_ms = cfg.get_double(
        "sim.watchdog_ms", bound > 0 ? std::ceil(4 * bound + 10) : 60000, 0.001, 3.6e6,
        "simulated-time limit of the run: a run still going then fails, naming what the "
        "firmware waits for (default from the scenario's bound on a correct run)");
    g_run_limit_ms = watchdog_ms;
    sample_us = cfg.get_double(
        "report.sample_us", bound > 0 ? std::max(1.0, std::round(bound * 1e3 / 200)) : 100, 0.001, 1e9,
        "interval of the report's time series (bandwidth per port, DRAM utilisation), us of "
        "simulated time; at most 500 intervals (the interval doubles when a run is longer)");
    cfg.check_all_used();
  } catch (const ConfigError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Elaboration reads only the configuration and its input files.
    std::cerr << name << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (a.dump) {
    cfg.dump_ini(std::cout);
    return 0;
  }
  // Reject output paths before simulating, so a bad path leaves no partial result.
  if (!a.json.empty()) {
    const std::string why = output_path_problem(a.json);
    if (!why.empty()) {
      std::cerr << name << ": --json '" << a.json << "': " << why << "\n";
      return kExitBadInput;
    }
  }
  if (!a.plot.empty()) {
    const std::string why = plot_dir_problem(a.plot);
    if (!why.empty()) {
      std::cerr << name << ": --plot '" << a.plot << "': " << why << "\n";
      return kExitBadInput;
    }
  }
  // The timeline is written whole also when the run fails (it shows how it got there).
  auto finish_timeline = [&]() {
    const std::string why = Timeline::finish();
    if (!why.empty()) std::cerr << name << ": cannot write --timeline '" << a.timeline << "': " << why << "\n";
    const std::string vwhy = VcdWriter::close();
    if (!vwhy.empty()) std::cerr << name << ": cannot write --vcd '" << a.vcd << "': " << vwhy << "\n";
    return why.empty() && vwhy.empty();
  };
  sc_core::sc_trace_file* tf = nullptr;
  if (!a.vcd.empty()) {
    std::string base = a.vcd;
    if (base.size() > 4 && base.substr(base.size() - 4) == ".vcd") base.resize(base.size() - 4);
    const std::string base_name = base.substr(base.rfind('/') == std::string::npos ? 0 : base.rfind('/') + 1);
    const std::string why = base_name.empty() ? "names a folder; accepted a file path"
                                              : output_path_problem(base + ".vcd");
    if (!why.empty()) {
      std::cerr << name << ": --vcd '" << a.vcd << "': " << why << "\n";
      return kExitBadInput;
    }
    // The window and filter bound the waveform as they bound the timeline.
    const std::string err = VcdWriter::open(base + ".vcd", static_cast<uint64_t>(a.window_t0_ms * 1e12),
                                            static_cast<uint64_t>(a.window_t1_ms * 1e12), a.trace_filter);
    if (!err.empty()) {
      std::cerr << name << ": --vcd '" << a.vcd << "': " << err << "\n";
      return kExitBadInput;
    }
    tf = VcdWriter::active();
    sc->trace(tf);
  }
  // A failed run is exit code 1; a ConfigError the firmware meets when it starts (a parameter of
  // the design it needs, such as an interrupt the design leaves unconnected) is bad input.
  auto run_failed = [&](const std::string& msg) {
    if (env.progress) std::fprintf(stderr, "\n");
    const bool bad_input = msg.rfind("config error: ", 0) == 0;
    std::cerr << name << (bad_input ? ": " : ": simulation failed: ") << msg << "\n";
    finish_timeline();
    return bad_input ? kExitBadInput : 1;
  };
  start_time_series(stats, sample_us * 1e-6, 500);
  auto t0 = std::chrono::steady_clock::now();
  try {
    sc->run();
    ClockDomain::end_of_run();
    // A run that stopped at the limit, or whose firmware is still waiting when nothing is left
    // to simulate, cannot finish: say what the firmware waited for.
    const Ps7Cpu* cpu = Ps7Cpu::firmware_cpu();
    const bool stopped = sc_core::sc_get_status() == sc_core::SC_STOPPED;
    // sc_start(limit, SC_EXIT_ON_STARVATION) returns with activity pending only at the limit.
    const bool at_limit = !stopped && sc_core::sc_pending_activity();
    const bool fw_stuck = cpu && cpu->firmware_started() && !cpu->firmware_returned();
    if (at_limit || (fw_stuck && !stopped)) {
      std::ostringstream m;
      m << (at_limit ? "watchdog: the run reached the simulated-time limit sim.watchdog_ms = "
                     : "the run can no longer progress: nothing is left to simulate at ")
        << (at_limit ? fmt(g_run_limit_ms) + " ms"
                     : fmt(sc_core::sc_time_stamp().to_seconds() * 1e3) + " ms")
        << (fw_stuck ? std::string(" while the firmware waits for ") +
                           (cpu->waiting_for().empty() ? std::string("nothing (it is running)")
                                                       : cpu->waiting_for())
                     : std::string(""));
      if (reported_errors() > 0)
        m << " (" << reported_errors() << " errors were reported by the models)";
      if (env.progress) std::fprintf(stderr, "\n");
      throw std::runtime_error(m.str());
    }
    sc->finish();
  } catch (const sc_core::sc_report& r) {
    // An exception thrown in a process (firmware, model) arrives wrapped: keep its message.
    std::string msg = r.get_msg();
    const std::string wrap = "uncaught exception: ";
    if (msg.rfind(wrap, 0) == 0) msg = msg.substr(wrap.size());
    return run_failed(msg);
  } catch (const std::exception& e) {
    return run_failed(e.what());
  }
  if (!finish_timeline()) return 1;
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (env.progress) std::fprintf(stderr, "\n");

  double sim_s = sc_core::sc_time_stamp().to_seconds();
  double ref = env.ref_clock_mhz;
  stats.value("sim.wall_s", wall, "s", "wall-clock time of the simulation");
  stats.value("sim.sim_time_s", sim_s, "s", "simulated time");
  const double ref_cycles = env.ref_cycles ? static_cast<double>(*env.ref_cycles) : sim_s * ref * 1e6;
  stats.value("sim.sim_cycles_per_wall_s", wall > 0 ? ref_cycles / wall : 0, "cycles/s",
              env.ref_cycles ? "reference-clock cycles stepped per wall second"
                             : "simulated reference-clock cycles per wall second");
  stats.value("sim.events", static_cast<double>(sc_core::sc_delta_count()), "deltas",
              "SystemC delta cycles executed");
  stats.value("sim.reported_errors", reported_errors(), "count", "errors reported by models");

  // Errors the models reported during the run (bus errors, register errors, protocol
  // violations) make the measured figures meaningless: the run fails and its report says so.
  const int model_errors = reported_errors();
  const std::string invalid =
      model_errors ? std::to_string(model_errors) + " errors were reported by the models during the run"
                   : "";
  auto is_valid = [&](const std::string& metric) {
    return invalid.empty() || metric.rfind("sim.", 0) == 0;
  };
  const nlohmann::json series = time_series_json(sim_s);
  const BottleneckSummary bneck = bottleneck_summary(stats);
  if (a.list_metrics) {
    print_metric_list(stats, std::cout);
    return invalid.empty() ? 0 : 1;
  }
  // Table on stdout.
  std::cout << "== " << name << (invalid.empty() ? "" : " (INVALID: " + invalid + ")") << " ==\n";
  size_t w = 0;
  for (const auto& e : stats.entries()) w = std::max(w, e.name.size());
  for (const auto& e : stats.entries())
    std::cout << std::left << std::setw(static_cast<int>(w) + 2) << e.name << std::right
              << std::setw(16) << (is_valid(e.name) ? fmt(e.read()) : std::string("invalid"))
              << "  " << e.unit << "\n";

  if (invalid.empty()) std::cout << bneck.text << "\n";
  if (!a.json.empty()) {
    nlohmann::json j;
    j["scenario"] = name;
    j["config"] = cfg.to_json();
    nlohmann::json metrics = nlohmann::json::object(), units = nlohmann::json::object(),
                   descriptions = nlohmann::json::object();
    nlohmann::json groups = {{"ports", nlohmann::json::object()},
                             {"streams", nlohmann::json::object()},
                             {"ips", nlohmann::json::object()}};
    for (const auto& e : stats.entries()) {
      double v = e.read();
      descriptions[e.name] = e.desc;
      if (!is_valid(e.name)) {
        metrics[e.name] = nullptr;  // not a result
        units[e.name] = e.unit;
        continue;
      }
      metrics[e.name] = v;
      units[e.name] = e.unit;
      for (auto& g : groups.items())
        if (e.name.rfind(g.key() + ".", 0) == 0) put_nested(g.value(), e.name.substr(g.key().size() + 1), v);
    }
    j["metrics"] = metrics;
    j["units"] = units;
    j["descriptions"] = descriptions;
    for (auto& g : groups.items()) j[g.key()] = g.value();
    j["sim"] = {{"wall_s", wall},
                {"sim_time_s", sim_s},
                {"sim_cycles_per_wall_s", stats.get("sim.sim_cycles_per_wall_s")},
                {"events", static_cast<double>(sc_core::sc_delta_count())}};
    for (auto& x : env.extra.items()) j[x.key()] = x.value();
    if (invalid.empty()) {
      j["bottleneck"] = bneck.json;
      j["time_series"] = series;
    }
    j["valid"] = invalid.empty();
    if (!invalid.empty()) j["invalid_reason"] = invalid;
    // Values are UTF-8 (checked when read); a model's text is replaced where it is not.
    const std::string text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    const std::string why = write_file_atomic(a.json, text);
    if (!why.empty()) {
      std::cerr << name << ": --json '" << a.json << "': cannot be written: " << why << "\n";
      return 1;
    }
  }
  if (!invalid.empty()) {
    std::cerr << name << ": run failed: " << invalid << "; its metrics are invalid\n";
    return 1;
  }
  if (!a.plot.empty() && series.is_object()) {
    const std::string csv = a.plot + "/" + name + "_series.csv";
    const std::string why = write_file_atomic(csv, time_series_csv(series));
    if (!why.empty()) {
      std::cerr << name << ": --plot: cannot write " << csv << ": " << why << "\n";
      return 1;
    }
    if (!run_plot(name, {"series", csv, "--out", a.plot})) return 1;
  }
  return 0;
}

}  // namespace zvp
