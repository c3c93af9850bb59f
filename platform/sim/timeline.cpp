#include "platform/sim/timeline.h"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "platform/sim/output_file.h"

namespace zvp {

Timeline* Timeline::active_ = nullptr;

void Timeline::start(const std::string& path, double t0_us, double t1_us,
                     const std::vector<std::string>& filter) {
  delete active_;
  active_ = new Timeline;
  active_->path_ = path;
  active_->t0_ = t0_us;
  active_->t1_ = t1_us;
  active_->filter_ = filter;
}

int Timeline::track(const std::string& group, const std::string& name) {
  auto key = std::make_pair(group, name);
  auto it = tracks_.find(key);
  if (it != tracks_.end()) return it->second;
  int id = -1;
  bool keep = filter_.empty();
  const std::string full = group + "/" + name;
  for (const auto& f : filter_) keep |= full.find(f) != std::string::npos;
  if (keep) {
    auto g = groups_.find(group);
    const int pid = g == groups_.end() ? static_cast<int>(groups_.size()) + 1 : g->second;
    groups_[group] = pid;
    id = static_cast<int>(track_info_.size());
    track_info_.emplace_back(pid, name);
  }
  tracks_[key] = id;
  return id;
}

void Timeline::slice(int t, const std::string& name, double t0, double dur, const std::string& args) {
  if (t < 0 || !in_window(t0, t0 + dur)) return;
  ev_.push_back(Ev{'X', t, 0, t0, dur, name, args});
}

void Timeline::async_slice(int t, const std::string& name, double t0, double dur, const std::string& args) {
  if (t < 0 || !in_window(t0, t0 + dur)) return;
  const uint64_t id = next_id_++;
  ev_.push_back(Ev{'b', t, id, t0, 0, name, args});
  ev_.push_back(Ev{'e', t, id, t0 + dur, 0, name, ""});
}

void Timeline::instant(int t, const std::string& name, double ts, const std::string& args) {
  if (t < 0 || !in_window(ts, ts)) return;
  ev_.push_back(Ev{'i', t, 0, ts, 0, name, args});
}

void Timeline::counter(int t, const std::string& name, double ts, double v) {
  if (t < 0 || !in_window(ts, ts)) return;
  char b[48];
  std::snprintf(b, sizeof b, "{\"value\":%.9g}", v);
  ev_.push_back(Ev{'C', t, 0, ts, 0, name, b});
}

std::string Timeline::finish() {
  Timeline* tl = active_;
  active_ = nullptr;
  if (!tl) return "";
  std::ostringstream os;
  os.precision(15);
  os << "{\"displayTimeUnit\":\"ns\",\"traceEvents\":[\n";
  bool first = true;
  auto sep = [&] {
    if (!first) os << ",\n";
    first = false;
  };
  for (const auto& g : tl->groups_) {
    sep();
    os << "{\"ph\":\"M\",\"name\":\"process_name\",\"pid\":" << g.second << ",\"tid\":0,\"args\":{\"name\":"
       << nlohmann::json(g.first).dump() << "}}";
  }
  for (size_t i = 0; i < tl->track_info_.size(); ++i) {
    sep();
    os << "{\"ph\":\"M\",\"name\":\"thread_name\",\"pid\":" << tl->track_info_[i].first << ",\"tid\":" << i + 1
       << ",\"args\":{\"name\":" << nlohmann::json(tl->track_info_[i].second).dump() << "}}";
  }
  for (const auto& e : tl->ev_) {
    sep();
    const auto& ti = tl->track_info_[static_cast<size_t>(e.track)];
    os << "{\"ph\":\"" << e.ph << "\",\"name\":" << nlohmann::json(e.name).dump() << ",\"pid\":" << ti.first
       << ",\"tid\":" << e.track + 1 << ",\"ts\":" << e.ts;
    if (e.ph == 'X') os << ",\"dur\":" << e.dur;
    if (e.ph == 'i') os << ",\"s\":\"t\"";
    if (e.ph == 'b' || e.ph == 'e')
      os << ",\"cat\":" << nlohmann::json(ti.second).dump() << ",\"id\":" << e.id;
    if (!e.args.empty()) os << ",\"args\":" << e.args;
    os << "}";
  }
  os << "\n]}\n";
  const std::string why = write_file_atomic(tl->path_, os.str());
  delete tl;
  return why;
}

}  // namespace zvp
