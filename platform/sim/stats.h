// Statistics registry: every statistic has a name, a unit and a description.
// Counters are uint64_t owned by the component; derived values are computed when reported.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace zvp {

struct StatEntry {
  std::string name;  // hierarchical, dot separated: "ddr.port0.read_bytes"
  std::string unit;
  std::string desc;
  const uint64_t* counter = nullptr;  // live counter, or
  std::function<double()> derived;    // computed at report time
  double read() const { return counter ? static_cast<double>(*counter) : derived(); }
};

class StatsRegistry {
 public:
  void counter(const std::string& name, const uint64_t* c, const std::string& unit,
               const std::string& desc);
  void derived(const std::string& name, std::function<double()> fn, const std::string& unit,
               const std::string& desc);
  // Fixed number known only at the end (e.g. copied from a firmware measurement).
  void value(const std::string& name, double v, const std::string& unit, const std::string& desc);

  const std::vector<StatEntry>& entries() const { return entries_; }
  const StatEntry* find(const std::string& name) const;
  double get(const std::string& name) const;  // throws std::out_of_range when unknown

 private:
  void add(StatEntry e);
  std::vector<StatEntry> entries_;
};

}  // namespace zvp
