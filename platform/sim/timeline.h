// The run's timeline (--timeline FILE): a trace in the Chrome trace-event JSON format, which
// Perfetto (ui.perfetto.dev) and chrome://tracing open. Models add slices (an interval on a
// named track: a burst, a transfer, a firmware phase), instants and counters; tracks are grouped
// (PS ports, CPU, ...). `--trace-window t0:t1` (ms of simulated time) keeps what overlaps the
// window; `--trace-filter a,b` keeps the tracks whose "group/name" contains one of the words.
// Without --timeline, Timeline::active() is null and nothing is recorded; recording never
// changes what is simulated.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace zvp {

class Timeline {
 public:
  // Starts recording (window in µs; t1 <= 0: no end).
  static void start(const std::string& path, double t0_us, double t1_us,
                    const std::vector<std::string>& filter);
  static Timeline* active() { return active_; }
  // Writes the file (through a temporary file) and stops; returns "" or why it failed.
  static std::string finish();

  // A track id, or -1 when the filter drops it.
  int track(const std::string& group, const std::string& name);
  // An interval [t0, t0 + dur) in µs of simulated time; args: a JSON object's text or "".
  void slice(int track, const std::string& name, double t0_us, double dur_us,
             const std::string& args = "");
  // An interval that may overlap others of its track (bursts in flight): an async slice.
  void async_slice(int track, const std::string& name, double t0_us, double dur_us,
                   const std::string& args = "");
  void instant(int track, const std::string& name, double t_us, const std::string& args = "");
  void counter(int track, const std::string& name, double t_us, double value);
  size_t events() const { return ev_.size(); }

 private:
  struct Ev {
    char ph;
    int track;
    uint64_t id;
    double ts, dur;
    std::string name, args;
  };
  bool in_window(double t0, double t1) const { return t1 >= t0_ && (t1_ <= 0 || t0 <= t1_); }
  static Timeline* active_;
  std::string path_;
  double t0_ = 0, t1_ = 0;
  std::vector<std::string> filter_;
  std::map<std::string, int> groups_;                // group -> pid
  std::map<std::pair<std::string, std::string>, int> tracks_;
  std::vector<std::pair<int, std::string>> track_info_;  // per track: pid, name
  std::vector<Ev> ev_;
  uint64_t next_id_ = 1;
};

}  // namespace zvp
