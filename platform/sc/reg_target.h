// AXI4-Lite slave of an IP shell: maps 32-bit accesses onto the core's RegBank. Unknown or
// unaligned offsets and accesses wider than 32 bits answer TLM_ADDRESS_ERROR_RESPONSE and are
// reported. Every access costs `latency` (the slave's handshake).
//
// The access takes effect exactly at the first clock edge of the IP's domain at or after its
// arrival (the caller's time plus the delay it brings): the target announces that cycle to
// the domain as a barrier the domain may not pass, waits until that edge, accesses the
// registers and releases the barrier. A read sees the state before that edge's tick, a write
// is seen by it. This needs the domain to run ahead of the kernel by less than the request
// latency of the path, which ClockDomain::set_input_horizon() guarantees.
#pragma once
#include <cstdio>
#include <cstring>
#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "platform/sc/clock_domain.h"
#include "platform/sim/reg_bank.h"

namespace zvp {

class RegTarget final : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket_optional<RegTarget> s_axi_lite;

  RegTarget(sc_core::sc_module_name name, RegBank& regs, ClockDomain* dom,
            sc_core::sc_time latency)
      : sc_module(name), s_axi_lite("s_axi_lite"), regs_(regs), dom_(dom), latency_(latency) {
    s_axi_lite.register_b_transport(this, &RegTarget::b_transport);
  }

 private:
  void b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time& d) {
    d += latency_;
    uint64_t barrier = 0;
    if (dom_) {
      const sc_core::sc_time now = sc_core::sc_time_stamp();
      barrier = dom_->add_barrier(now + d);
      const sc_core::sc_time at = dom_->time_of(barrier);
      if (at > now) wait(at - now);
      d = sc_core::SC_ZERO_TIME;
    }
    access(p);
    if (dom_) dom_->release_barrier(barrier);
  }

  void access(tlm::tlm_generic_payload& p) {
    const uint64_t off = p.get_address();
    const unsigned len = p.get_data_length();
    uint8_t* data = p.get_data_ptr();
    if (len != 4 || off > 0xFFFFFFFFull) {
      fail(p, "access of " + std::to_string(len) + " bytes (AXI4-Lite takes 32-bit words)");
      return;
    }
    uint32_t v = 0;
    RegStatus st;
    if (p.is_write()) {
      std::memcpy(&v, data, 4);
      uint32_t strobe = 0xF;
      if (const unsigned char* be = p.get_byte_enable_ptr()) {
        strobe = 0;
        for (unsigned i = 0; i < 4 && i < p.get_byte_enable_length(); ++i)
          if (be[i]) strobe |= 1u << i;
      }
      st = regs_.write(static_cast<uint32_t>(off), v, strobe);
    } else {
      st = regs_.read(static_cast<uint32_t>(off), v);
      std::memcpy(data, &v, 4);
    }
    if (st != RegStatus::Ok) {
      char b[64];
      std::snprintf(b, sizeof b, "no register at offset 0x%llx", (unsigned long long)off);
      fail(p, b);
      return;
    }
    p.set_response_status(tlm::TLM_OK_RESPONSE);
  }
  void fail(tlm::tlm_generic_payload& p, const std::string& why) {
    p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    SC_REPORT_ERROR("zvp/axi_lite", (std::string(name()) + ": " + why).c_str());
  }

  RegBank& regs_;
  ClockDomain* dom_;
  sc_core::sc_time latency_;
};

}  // namespace zvp
