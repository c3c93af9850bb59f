#include "platform/sc/elab_checks.h"

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "platform/sim/hex_text.h"

namespace zvp {

namespace {
std::string hex(uint64_t v) { return hex_text(v); }
std::vector<std::pair<const void*, std::function<void()>>>& design_checks() {
  static std::vector<std::pair<const void*, std::function<void()>>> v;
  return v;
}
}  // namespace

void check_port_burst(Config& c, const std::string& key, unsigned beats,
                      const SlavePortParams& port, const std::string& port_name) {
  if (beats > port.max_beats)
    c.fail(key, "bursts of " + std::to_string(beats) + " beats exceed " + port_name +
                    "'s limit of " + std::to_string(port.max_beats) + " beats (" +
                    (port.max_beats <= 16 ? "AXI3" : "AXI4") + "); accepted at most " +
                    std::to_string(port.max_beats));
}

void check_port_region(Config& c, const std::string& key, uint64_t base, uint64_t bytes,
                       const SlavePortParams& port, const std::string& port_name) {
  const uint64_t end = port.base + port.size;
  if (base < port.base || base + bytes > end)
    c.fail(key, "the buffer [" + hex(base) + ", " + hex(base + bytes) + ") lies outside " +
                    port_name + "'s window [" + hex(port.base) + ", " + hex(end) +
                    "); accepted a buffer inside it");
}

void check_counter_span(Config& c, const std::string& key, unsigned width_bits, double clock_mhz,
                        double span_s, const std::string& what) {
  const double wrap_s = std::ldexp(1.0, static_cast<int>(width_bits)) / (clock_mhz * 1e6);
  if (wrap_s <= span_s) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "a %u-bit counter at %.6g MHz wraps after %.6g ms, within %s (at least %.6g ms); "
                  "accepted a width whose counter spans it",
                  width_bits, clock_mhz, wrap_s * 1e3, what.c_str(), span_s * 1e3);
    c.fail(key, b);
  }
}

void add_design_check(const void* owner, std::function<void()> check) {
  design_checks().emplace_back(owner, std::move(check));
}

void remove_design_checks(const void* owner) {
  auto& v = design_checks();
  for (size_t i = v.size(); i-- > 0;)
    if (v[i].first == owner) v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
}

void run_design_checks() {
  // A check may not register another; a copy keeps the iteration valid either way.
  const auto v = design_checks();
  for (const auto& c : v) c.second();
}

}  // namespace zvp
