// Checks a design makes at elaboration, before anything is simulated: what a PL master is
// configured to do against the PS slave port it reaches. Each failure is a ConfigError naming
// the master's key (exit code 2), instead of bus errors during the run.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "platform/ps7/axi_slave_port.h"
#include "platform/sim/config.h"

namespace zvp {

// A master whose longest burst is `beats` beats (key `key`) on port `port_name`: the port takes
// at most params.max_beats (16 on the AXI3 ports of the Zynq-7000, 256 on AXI4 ports).
void check_port_burst(Config& c, const std::string& key, unsigned beats,
                      const SlavePortParams& port, const std::string& port_name);

// A buffer [base, base + bytes) the master reads or writes through `port_name` (key `key`):
// it must lie in the port's window [params.base, params.base + params.size).
void check_port_region(Config& c, const std::string& key, uint64_t base, uint64_t bytes,
                       const SlavePortParams& port, const std::string& port_name);


// A free-running counter of `width_bits` at `clock_mhz` (key `key`) that the firmware uses to
// measure an interval of at least `span_s` seconds (`what`): it must not wrap within it.
void check_counter_span(Config& c, const std::string& key, unsigned width_bits, double clock_mhz,
                        double span_s, const std::string& what);

// Checks of a whole design (the block-design builder's: every buffer its masters and firmware
// use against the DRAM and the ports, every interval a counter measures), registered while it
// is elaborated by their `owner` and run once when elaboration is over (by the scenario
// framework, before anything is simulated): a failure is a ConfigError (exit code 2).
void add_design_check(const void* owner, std::function<void()> check);
void remove_design_checks(const void* owner);
void run_design_checks();

}  // namespace zvp
