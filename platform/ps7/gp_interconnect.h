// M_AXI_GP0/GP1: the PS's 32-bit AXI3 master ports into the PL, with an address decoder over
// the PL slaves mapped in their windows (GP0 0x4000_0000, GP1 0x8000_0000, 1 GB each).
// Each access costs the port's latency in its clock (read and write separately); an address
// no slave claims answers DECERR (TLM_ADDRESS_ERROR_RESPONSE) and is reported.
#pragma once
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <systemc>

#include "platform/sim/config.h"
#include <tlm>
#include <tlm_utils/multi_passthrough_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

namespace zvp {

class Config;

struct GpParams {
  double clock_mhz = 100.0;  // M_AXI_GP0_ACLK, usually FCLK_CLK0
  unsigned read_latency_cycles = 12;   // CPU issue to read data back, in GP clocks
  unsigned write_latency_cycles = 8;   // CPU issue to write response, in GP clocks
  void read(Config& cfg, const std::string& section);
};

inline void GpParams::read(Config& c, const std::string& s) {
  clock_mhz = c.get_double(s + ".clock_mhz", clock_mhz, 1, 300, "GP port clock (M_AXI_GPn_ACLK)");
  read_latency_cycles = static_cast<unsigned>(c.get_int(
      s + ".read_latency_cycles", read_latency_cycles, 0, 1000, "MMIO read round trip, GP clocks"));
  write_latency_cycles = static_cast<unsigned>(c.get_int(
      s + ".write_latency_cycles", write_latency_cycles, 0, 1000, "MMIO write round trip, GP clocks"));
}

class GpInterconnect final : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<GpInterconnect> s_axi;  // from the CPU
  tlm_utils::multi_passthrough_initiator_socket_optional<GpInterconnect> m_axi;  // to PL slaves

  GpInterconnect(sc_core::sc_module_name name, const GpParams& p) : sc_module(name), p_(p) {
    s_axi.register_b_transport(this, &GpInterconnect::b_transport);
    period_ = sc_core::sc_time(1e6 / p_.clock_mhz, sc_core::SC_PS);
  }

  // Maps a slave (bound to m_axi in the same order) at [base, base+size); the slave sees
  // offsets from base.
  void map(uint64_t base, uint64_t size, const std::string& name) {
    windows_.push_back({base, size, name});
  }
  const GpParams& params() const { return p_; }
  // The access reaches the slave after the request half of the round trip; the slave may
  // consume that delay (wait) and the response half is added on the way back.
  sc_core::sc_time request_latency(bool write) const { return period_ * double(req_cycles(write)); }
  sc_core::sc_time min_request_latency() const {
    return std::min(request_latency(true), request_latency(false));
  }
  uint64_t accesses = 0, errors = 0;

 private:
  struct Window {
    uint64_t base, size;
    std::string name;
  };
  unsigned total_cycles(bool w) const { return w ? p_.write_latency_cycles : p_.read_latency_cycles; }
  unsigned req_cycles(bool w) const { return (total_cycles(w) + 1) / 2; }
  void b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time& d) {
    ++accesses;
    const uint64_t a = p.get_address();
    const bool w = p.is_write();
    d += period_ * double(req_cycles(w));
    const sc_core::sc_time resp = period_ * double(total_cycles(w) - req_cycles(w));
    for (size_t i = 0; i < windows_.size(); ++i) {
      const Window& win = windows_[i];
      if (a >= win.base && a + p.get_data_length() <= win.base + win.size) {
        p.set_address(a - win.base);
        m_axi[static_cast<int>(i)]->b_transport(p, d);
        p.set_address(a);
        d += resp;
        return;
      }
    }
    d += resp;
    ++errors;
    p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    char b[96];
    std::snprintf(b, sizeof b, "%s access at unmapped address 0x%08llx (DECERR)",
                  w ? "write" : "read", (unsigned long long)a);
    SC_REPORT_ERROR("zvp/gp", (std::string(name()) + ": " + b).c_str());
  }

  GpParams p_;
  sc_core::sc_time period_;
  std::vector<Window> windows_;
};

}  // namespace zvp
