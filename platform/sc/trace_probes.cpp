#include "trace_probes.h"

#include <array>
#include <cstdio>
#include <memory>

#include "platform/sc/axis_cdc.h"
#include "platform/sc/clock_domain.h"
#include "platform/sc/vcd_writer.h"
#include "platform/sim/axis.h"
#include "platform/sim/time_series.h"
#include "platform/sim/timeline.h"

namespace zvp {

namespace {

double us(const ClockDomain& d, uint64_t cycle) { return d.time_of(cycle).to_seconds() * 1e6; }

// Runs of consecutive stepped cycles in which a flag holds, as slices.
struct FlagRuns {
  int track;
  const char* what;
  bool open = false;
  uint64_t first = 0, last = 0;
  void close(Timeline& tl, const ClockDomain& d) {
    if (!open) return;
    char b[48];
    std::snprintf(b, sizeof b, "{\"cycles\":%llu}", static_cast<unsigned long long>(last + 1 - first));
    tl.slice(track, what, us(d, first), us(d, last + 1) - us(d, first), b);
    open = false;
  }
  void sample(Timeline& tl, const ClockDomain& d, uint64_t c, bool on) {
    if (open && (!on || c != last + 1)) close(tl, d);
    if (!on) return;
    if (!open) open = true, first = c;
    last = c;
  }
};

}  // namespace

void timeline_state(ClockDomain& d, const std::string& inst, const StateProbe& p) {
  Timeline* tl = Timeline::active();
  if (!tl) return;
  const int track = tl->track(inst, p.part.empty() ? "state" : p.part);
  if (track < 0) return;
  struct Run {
    unsigned v = 0;
    uint64_t from = 0;
    std::string args;
  };
  auto run = std::make_shared<Run>();
  auto close = [&d, track, p, run](Timeline& t, uint64_t c) {
    if (run->v == 0) return;
    const std::string& n = run->v < p.states.size() ? p.states[run->v] : std::to_string(run->v);
    t.slice(track, n, us(d, run->from), us(d, c) - us(d, run->from), run->args);
  };
  d.add_cycle_hook([p, run, close](uint64_t c) {
    const unsigned v = p.value();
    if (v == run->v) return;
    Timeline* t = Timeline::active();
    if (!t) return;
    close(*t, c);
    run->v = v;
    run->from = c;
    run->args = v && p.args ? p.args() : std::string();
  });
  tl->on_finish([&d, run, close](Timeline& t) { close(t, d.engine().cycle()); });
}

void vcd_state(ClockDomain& d, VcdWriter& w, const std::string& inst, const StateProbe& p) {
  const std::string name = inst + (p.part.empty() ? "" : "." + p.part) + ".state";
  unsigned bits = 1;
  while ((1u << bits) < p.states.size()) ++bits;
  const int id = w.signal(name, bits);
  if (id < 0) return;
  std::string enc = name + ":";
  for (size_t i = 0; i < p.states.size(); ++i) enc += " " + std::to_string(i) + " " + p.states[i];
  w.write_comment(enc);
  auto last = std::make_shared<unsigned>(~0u);
  d.add_trace_hook([&w, id, p, last] {
    const unsigned v = p.value();
    if (v == *last) return;
    *last = v;
    w.set(id, sc_core::sc_time_stamp(), v);
  });
}

void timeline_stream(ClockDomain& src, AxisFifo& in, ClockDomain& dst, AxisFifo& out, const std::string& name) {
  Timeline* tl = Timeline::active();
  if (!tl) return;
  auto stall = std::make_shared<FlagRuns>(FlagRuns{tl->track("AXI4-Stream", name + " stall"), "stall (FIFO full)"});
  auto starve = std::make_shared<FlagRuns>(FlagRuns{tl->track("AXI4-Stream", name + " starve"), "starve (FIFO empty)"});
  if (stall->track >= 0)
    src.add_cycle_hook([&src, &in, stall](uint64_t c) {
      if (Timeline* t = Timeline::active()) stall->sample(*t, src, c, in.stalled_last());
    });
  if (starve->track >= 0)
    dst.add_cycle_hook([&dst, &out, starve](uint64_t c) {
      if (Timeline* t = Timeline::active()) starve->sample(*t, dst, c, out.starved_last());
    });
  tl->on_finish([&src, &dst, stall, starve](Timeline& t) {
    stall->close(t, src);
    starve->close(t, dst);
  });
}

void vcd_stream(ClockDomain& dst, VcdWriter& w, AxisFifo& out, const std::string& name) {
  unsigned bits = 1;
  while ((1ull << bits) <= out.depth()) ++bits;
  const int ids[4] = {w.signal(name + ".tvalid", 1), w.signal(name + ".tready", 1), w.signal(name + ".tlast", 1),
                      w.signal(name + ".occupancy", bits)};
  if (ids[0] < 0 && ids[1] < 0 && ids[2] < 0 && ids[3] < 0) return;
  auto last = std::make_shared<std::array<uint64_t, 4>>();
  last->fill(~0ull);
  dst.add_trace_hook([&w, &out, ids, last] {
    const uint64_t v[4] = {out.tvalid_last(), out.tready_last(), out.tvalid_last() && out.tlast_last(),
                           out.occupancy()};
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    for (int k = 0; k < 4; ++k)
      if (v[k] != (*last)[k]) {
        (*last)[k] = v[k];
        w.set(ids[k], now, v[k]);
      }
  });
}

void series_stream(ClockDomain& dst, AxisFifo& out, AxisCdc* conv, const std::string& name) {
  struct Level {
    uint64_t generation = 0;  // of the time series the gauge belongs to
    size_t id = 0;
    unsigned last = 0;
  };
  auto lv = std::make_shared<Level>();
  const std::string gname = "streams." + name + ".occupancy";
  const double depth = conv ? conv->depth() : out.depth();
  auto report = [lv, gname, depth](unsigned v, double t_s) {
    TimeSeries* ts = TimeSeries::active();
    if (ts) {
      if (lv->generation != TimeSeries::generation()) {
        lv->id = ts->add_gauge(gname, lv->last, depth);
        lv->generation = TimeSeries::generation();
      }
      ts->gauge(lv->id, t_s, v);
    }
    lv->last = v;
  };
  if (conv)
    conv->set_level_watch([report](unsigned v, const sc_core::sc_time& t) { report(v, t.to_seconds()); });
  else
    out.set_level_watch([report, &dst](unsigned v) { report(v, dst.time_of(dst.engine().cycle()).to_seconds()); });
}

}  // namespace zvp
