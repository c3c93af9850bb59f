#include "stats.h"

#include <stdexcept>

namespace zvp {

void StatsRegistry::add(StatEntry e) {
  for (auto& x : entries_) {
    if (x.name == e.name) {
      x = std::move(e);  // re-registration replaces (e.g. a value updated at the end)
      return;
    }
  }
  entries_.push_back(std::move(e));
}

void StatsRegistry::counter(const std::string& name, const uint64_t* c, const std::string& unit,
                            const std::string& desc) {
  StatEntry e;
  e.name = name;
  e.unit = unit;
  e.desc = desc;
  e.counter = c;
  add(std::move(e));
}

void StatsRegistry::derived(const std::string& name, std::function<double()> fn,
                            const std::string& unit, const std::string& desc) {
  StatEntry e;
  e.name = name;
  e.unit = unit;
  e.desc = desc;
  e.derived = std::move(fn);
  add(std::move(e));
}

void StatsRegistry::value(const std::string& name, double v, const std::string& unit,
                          const std::string& desc) {
  derived(name, [v] { return v; }, unit, desc);
}

const StatEntry* StatsRegistry::find(const std::string& name) const {
  for (auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

double StatsRegistry::get(const std::string& name) const {
  const StatEntry* e = find(name);
  if (!e) throw std::out_of_range("unknown statistic '" + name + "'");
  return e->read();
}

}  // namespace zvp
