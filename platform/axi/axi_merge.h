// N:1 AXI interconnect (crossbar in N-to-1 mode): merges several PL masters onto one slave
// port, e.g. a DMA's M_AXI_MM2S and M_AXI_S2MM onto S_AXI_HP0. Bursts pass through unchanged
// after `latency`; responses return to the master that issued them.
#pragma once
#include <unordered_map>

#include <systemc>
#include <tlm>
#include <tlm_utils/multi_passthrough_target_socket.h>
#include <tlm_utils/simple_initiator_socket.h>

namespace zvp {

class AxiMerge final : public sc_core::sc_module {
 public:
  tlm_utils::multi_passthrough_target_socket<AxiMerge> s_axi;
  tlm_utils::simple_initiator_socket<AxiMerge> m_axi;

  AxiMerge(sc_core::sc_module_name name, sc_core::sc_time latency = sc_core::SC_ZERO_TIME)
      : sc_module(name), s_axi("s_axi"), m_axi("m_axi"), latency_(latency) {
    s_axi.register_nb_transport_fw(this, &AxiMerge::fw);
    s_axi.register_b_transport(this, &AxiMerge::b_transport);
    m_axi.register_nb_transport_bw(this, &AxiMerge::bw);
  }

 private:
  tlm::tlm_sync_enum fw(int id, tlm::tlm_generic_payload& p, tlm::tlm_phase& ph,
                        sc_core::sc_time& d) {
    if (ph != tlm::BEGIN_REQ) return tlm::TLM_COMPLETED;
    d += latency_;
    route_[&p] = id;
    tlm::tlm_sync_enum r = m_axi->nb_transport_fw(p, ph, d);
    if (r == tlm::TLM_COMPLETED) {
      route_.erase(&p);
      d += latency_;
    }
    return r;
  }
  tlm::tlm_sync_enum bw(tlm::tlm_generic_payload& p, tlm::tlm_phase& ph, sc_core::sc_time& d) {
    auto it = route_.find(&p);
    if (it == route_.end()) return tlm::TLM_COMPLETED;
    int id = it->second;
    route_.erase(it);
    d += latency_;
    return s_axi[id]->nb_transport_bw(p, ph, d);
  }
  void b_transport(int, tlm::tlm_generic_payload& p, sc_core::sc_time& d) {
    d += latency_;
    m_axi->b_transport(p, d);
    d += latency_;
  }

  sc_core::sc_time latency_;
  std::unordered_map<tlm::tlm_generic_payload*, int> route_;
};

}  // namespace zvp
