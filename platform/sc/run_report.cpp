#include "run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include <systemc>

namespace zvp {

namespace {

bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}
bool starts_with(const std::string& s, const std::string& t) { return s.rfind(t, 0) == 0; }

std::string pct(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", f * 100);
  return b;
}

}  // namespace

void start_time_series(const StatsRegistry& stats, double interval_s, size_t max_intervals) {
  TimeSeries::start(interval_s, max_intervals);
  for (const auto& e : stats.entries())
    if (starts_with(e.name, "ports.") &&
        (ends_with(e.name, ".read_bytes") || ends_with(e.name, ".write_bytes") || e.name == "ports.ddr.busy_time_us"))
      TimeSeries::active()->add(e);
}

nlohmann::json time_series_json(double end_s) {
  TimeSeries* ts = TimeSeries::active();
  if (!ts) return nullptr;
  ts->close(end_s);
  const auto& t = ts->t_end();
  nlohmann::json j;
  j["interval_us"] = ts->interval_s() * 1e6;
  std::vector<double> t_us(t.size());
  for (size_t i = 0; i < t.size(); ++i) t_us[i] = t[i] * 1e6;
  j["t_end_us"] = t_us;
  nlohmann::json series = nlohmann::json::object();
  for (size_t k = 0; k < ts->series().size(); ++k) {
    const auto& s = ts->series()[k];
    std::vector<double> d(t.size()), rate(t.size());
    double total = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      d[i] = ts->delta(k, i);
      total += d[i];
      const double dt = t[i] - (i ? t[i - 1] : 0.0);
      const bool busy = s.e.unit == "us";
      rate[i] = dt > 0 ? (busy ? d[i] * 1e-6 / dt : d[i] / dt / 1e9) : 0.0;
    }
    if (total == 0) continue;  // a port nothing went through
    nlohmann::json x;
    x["unit"] = s.e.unit;
    x["description"] = s.e.desc + ", per interval";
    x["per_interval"] = d;
    if (s.e.unit == "us") x["utilisation"] = rate;
    else x["gbps"] = rate;
    series[s.e.name] = x;
  }
  j["series"] = series;
  // Levels: every stream FIFO's highest occupancy in each interval.
  nlohmann::json levels = nlohmann::json::object();
  for (size_t k = 0; k < ts->gauges().size(); ++k) {
    const auto& g = ts->gauges()[k];
    levels[g.name] = {{"unit", "beats"},
                      {"depth", g.limit},
                      {"description", "highest FIFO occupancy in each interval (at most depth)"},
                      {"max_per_interval", ts->gauge_max(k)}};
  }
  j["fifo_occupancy"] = levels;
  j["description"] =
      "per_interval: the counter's increase in each interval ending at t_end_us (the last one "
      "ends with the run); gbps: GB/s in the interval; utilisation: share of the interval the "
      "DRAM data bus was busy (a burst counts when the arbiter starts it); fifo_occupancy: the "
      "highest occupancy of each stream's FIFO in the interval, in beats (the consumer side's "
      "FIFO, or a clock converter's asynchronous FIFO)";
  TimeSeries::stop();
  return j;
}

std::string time_series_csv(const nlohmann::json& ts) {
  std::ostringstream os;
  os << "t_end_us";
  std::vector<std::pair<std::string, const nlohmann::json*>> cols;
  for (auto& s : ts["series"].items()) {
    const bool busy = s.value().contains("utilisation");
    std::string name = s.key();
    if (busy) name = "ports.ddr.utilisation";
    else name = name.substr(0, name.size() - std::string("_bytes").size()) + "_gbps";
    cols.emplace_back(name, &s.value()[busy ? "utilisation" : "gbps"]);
    os << "," << name;
  }
  if (ts.contains("fifo_occupancy"))
    for (auto& s : ts["fifo_occupancy"].items()) {
      cols.emplace_back(s.key() + "_max", &s.value()["max_per_interval"]);
      os << "," << s.key() << "_max";
    }
  os << "\n" << std::setprecision(9);
  const auto& t = ts["t_end_us"];
  for (size_t i = 0; i < t.size(); ++i) {
    os << t[i].get<double>();
    for (auto& c : cols) os << "," << (*c.second)[i].get<double>();
    os << "\n";
  }
  return os.str();
}

BottleneckSummary bottleneck_summary(const StatsRegistry& stats) {
  struct Cand {
    std::string resource, kind, prefix;
    double util;
  };
  std::vector<Cand> cands;
  for (const auto& e : stats.entries()) {
    const std::string& n = e.name;
    if (!(starts_with(n, "ports.") || starts_with(n, "ips."))) continue;
    std::string prefix, channel;
    if (ends_with(n, ".read_busy_share")) {
      prefix = n.substr(0, n.size() - 16);
      channel = " read channel";
    } else if (ends_with(n, ".write_busy_share")) {
      prefix = n.substr(0, n.size() - 17);
      channel = " write channel";
    } else if (ends_with(n, ".busy_share")) {
      prefix = n.substr(0, n.size() - 11);
    } else if (n == "ports.ddr.utilisation") {
      prefix = "ports.ddr";
    } else {
      continue;
    }
    const double u = e.read();
    if (!std::isfinite(u)) continue;
    std::string kind;
    if (prefix == "ports.ddr") kind = "DDR";
    else if (starts_with(prefix, "ports.ddr.")) kind = "DDR controller port";
    else if (starts_with(prefix, "ports.hp")) kind = "HP port";
    else if (starts_with(prefix, "ports.")) kind = "PS slave port";
    else if (prefix == "ips.cpu") kind = "PS (CPU compute)";
    else kind = "IP compute";
    cands.push_back({prefix + channel, kind, prefix, u});
  }
  std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.util > b.util; });

  // Stall cycles by cause, summed over the components that count them.
  struct Cause {
    const char* name;
    const char* unit;
    double cycles = 0;
  };
  Cause causes[] = {{"PS port acceptance / FIFO full", "port clocks"},
                    {"DDR arbitration wait", "DRAM cycles"},
                    {"stream back-pressure", "cycles"},
                    {"stream starvation", "cycles"}};
  for (const auto& e : stats.entries()) {
    const std::string& n = e.name;
    if (starts_with(n, "ports.ddr.port") && ends_with(n, ".wait_cycles")) causes[1].cycles += e.read();
    else if (starts_with(n, "ports.") && !starts_with(n, "ports.ddr") && ends_with(n, ".stall_cycles"))
      causes[0].cycles += e.read();
    else if (starts_with(n, "streams.") && ends_with(n, ".stall_cycles")) causes[2].cycles += e.read();
    else if (starts_with(n, "streams.") && ends_with(n, ".starve_cycles")) causes[3].cycles += e.read();
  }
  nlohmann::json j;
  nlohmann::json stalls = nlohmann::json::object();
  for (const auto& c : causes) stalls[c.name] = {{"cycles", c.cycles}, {"unit", c.unit}};
  j["stall_cycles_by_cause"] = stalls;
  j["rule"] =
      "the resource with the highest busy share of the run (ports.ddr.utilisation and the "
      "metrics <resource>.busy_share, .read_busy_share, .write_busy_share under ports., ips.); "
      "below 50 % no resource is saturated and the run is latency-bound";
  nlohmann::json ranking = nlohmann::json::array();
  for (size_t i = 0; i < cands.size() && i < 6; ++i)
    ranking.push_back({{"resource", cands[i].resource}, {"kind", cands[i].kind}, {"busy_share", cands[i].util}});
  j["ranking"] = ranking;
  std::ostringstream t;
  if (cands.empty()) {
    j["resource"] = nullptr;
    j["kind"] = "unknown";
    t << "bottleneck: no resource reports a busy share";
    j["summary"] = "no resource reports a busy share";
    return {j, t.str()};
  }
  const Cand& top = cands.front();
  const bool saturated = top.util >= 0.5;
  // The resource's own stall and wait counters.
  nlohmann::json ev = nlohmann::json::object();
  std::ostringstream evs;
  for (const auto& e : stats.entries()) {
    if (!starts_with(e.name, top.prefix + ".")) continue;
    const std::string leaf = e.name.substr(top.prefix.size() + 1);
    if (leaf.find("stall") == std::string::npos && leaf.find("wait") == std::string::npos &&
        leaf.find("starve") == std::string::npos)
      continue;
    const double v = e.read();
    if (v == 0 || !std::isfinite(v)) continue;
    ev[e.name] = v;
    evs << (evs.tellp() > 0 ? ", " : "") << leaf << " " << v << " " << e.unit;
  }
  j["evidence"] = ev;
  if (saturated) {
    j["resource"] = top.resource;
    j["kind"] = top.kind;
    j["busy_share"] = top.util;
    t << "bottleneck: " << top.kind << " " << top.resource << ", busy " << pct(top.util) << " of the run";
  } else {
    const Cause* big = &causes[0];
    for (const auto& c : causes)
      if (c.cycles > big->cycles) big = &c;
    j["resource"] = nullptr;
    j["kind"] = "latency";
    j["largest_wait"] = big->name;
    t << "bottleneck: none saturated (latency-bound; busiest " << top.kind << " " << top.resource << " "
      << pct(top.util) << "); largest wait: " << big->name;
  }
  if (evs.tellp() > 0) t << "; " << evs.str();
  j["summary"] = t.str().substr(std::string("bottleneck: ").size());
  t << "\n  next:";
  for (size_t i = 1; i < cands.size() && i < 4; ++i)
    t << (i > 1 ? "," : "") << " " << cands[i].resource << " " << pct(cands[i].util);
  t << "\n  stall cycles by cause:";
  bool first = true;
  for (const auto& c : causes) {
    t << (first ? " " : ", ") << c.name << " " << static_cast<long long>(c.cycles) << " " << c.unit;
    first = false;
  }
  return {j, t.str()};
}

void ip_busy_share(StatsRegistry& stats, const std::string& ip, double work_cycles, double clock_mhz,
                   const std::string& work) {
  const double t = sc_core::sc_time_stamp().to_seconds();
  stats.value("ips." + ip + ".busy_share", t > 0 && clock_mhz > 0 ? work_cycles / (t * clock_mhz * 1e6) : 0, "ratio",
              work + " / (clock x simulated time): the share of the run the datapath worked");
}

void print_metric_list(const StatsRegistry& stats, std::ostream& os) {
  size_t w = 0, wu = 0;
  for (const auto& e : stats.entries()) {
    w = std::max(w, e.name.size());
    wu = std::max(wu, e.unit.size());
  }
  for (const auto& e : stats.entries())
    os << std::left << std::setw(static_cast<int>(w) + 2) << e.name << std::setw(static_cast<int>(wu) + 2)
       << e.unit << e.desc << "\n";
}

}  // namespace zvp
