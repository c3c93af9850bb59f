// What the timeline and the VCD sample of the cycle-stepped models, after every cycle of their
// clock domain: a model's named state (an IP's phase, a DMA channel's transfer) and the
// handshake of an AXI4-Stream FIFO. Nothing is registered unless a timeline or a VCD records,
// and sampling never changes the simulation.
//  - timeline: a run of one non-zero state is a slice named after the state on track
//    `group/track`; a stream's stall (producer blocked by a full FIFO) and starve (consumer
//    found it empty) cycles become slices of merged runs on "<stream> stall" / "<stream> starve";
//  - VCD: the state as the integer `<name>.state` (its encoding in the file's header),
//    a stream's `<stream>.tvalid`, `.tready`, `.tlast` and `.occupancy` (beats).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace zvp {

class AxisCdc;
class AxisFifo;
class ClockDomain;
class VcdWriter;

struct StateProbe {
  std::string part;                   // "" for the model itself, else e.g. "mm2s"
  std::vector<std::string> states;    // names by value; 0 is idle (no slice)
  std::function<unsigned()> value;
  std::function<std::string()> args;  // the args (JSON object text) of a run when it starts
};

// The two probes of an accelerator that runs layer by layer: its layers (args: the layer number
// and its steps) and the computational steps within them. The values 1 and 2 alternate, so
// that consecutive layers / steps are separate slices. The references are the model's own
// counters and must outlive the probes.
inline std::vector<StateProbe> layer_step_probes(const bool& busy, const uint64_t& layers_done,
                                                 const unsigned& steps, const uint64_t& steps_done) {
  const bool* b = &busy;
  const uint64_t *l = &layers_done, *d = &steps_done;
  const unsigned* n = &steps;
  return {StateProbe{"layer", {"idle", "layer", "layer"},
                     [b, l] { return *b ? 1u + static_cast<unsigned>(*l & 1) : 0u; },
                     [l, n] {
                       return "{\"layer\":" + std::to_string(*l + 1) + ",\"steps\":" + std::to_string(*n) + "}";
                     }},
          StateProbe{"step", {"idle", "step", "step"},
                     [b, d] { return *b ? 1u + static_cast<unsigned>(*d & 1) : 0u; },
                     [d] { return "{\"step\":" + std::to_string(*d + 1) + "}"; }}};
}

// On the timeline (if one records): group = the instance, track = part or "state".
void timeline_state(ClockDomain& d, const std::string& instance, const StateProbe& p);
// In the VCD as `<instance>[.<part>].state`.
void vcd_state(ClockDomain& d, VcdWriter& w, const std::string& instance, const StateProbe& p);
// A stream's stall runs (at its producer's FIFO `in`, domain `src`) and starve runs (at the
// consumer's FIFO `out`, domain `dst`); the same FIFO and domain without a clock converter.
void timeline_stream(ClockDomain& src, AxisFifo& in, ClockDomain& dst, AxisFifo& out, const std::string& name);
// The consumer side's handshake and occupancy.
void vcd_stream(ClockDomain& dst, VcdWriter& w, AxisFifo& out, const std::string& name);
// The stream's FIFO occupancy in the report's time series (`streams.<name>.occupancy`, the
// highest occupancy in every interval) while one samples: the FIFO `out` of the consumer's
// domain `dst`, or the clock converter `conv`'s asynchronous FIFO when there is one. Registered
// at elaboration; a stream whose occupancy never changes while the series samples has none.
void series_stream(ClockDomain& dst, AxisFifo& out, AxisCdc* conv, const std::string& name);

}  // namespace zvp
