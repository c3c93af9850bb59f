#include "zynq_ps.h"

#include <stdexcept>

#include "platform/sc/clock_domain.h"
#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

void DeviceParams::read(Config& c) {
  part = c.get_string("device.part", part, {}, "the PL device (its data sheet gives the figures below)");
  dsp_slices = static_cast<unsigned>(
      c.get_int("device.dsp_slices", dsp_slices, 0, 100000, "DSP slices of the PL (0 = not given)"));
  bram36 = static_cast<unsigned>(
      c.get_int("device.bram36", bram36, 0, 100000, "36 Kb block RAMs of the PL (0 = not given)"));
}

void ZynqParams::read(Config& c) {
  family = c.get_string("platform.family", family, {"zynq7000", "zynqmp"},
                        "device family: Zynq-7000 (AXI3 HP, DDR3 32-bit) or Zynq UltraScale+ "
                        "(AXI4 HP 128-bit, DDR4 64-bit)");
  const bool mp = family == "zynqmp";
  // Family defaults (UG585 for Zynq-7000, UG1085 for Zynq UltraScale+).
  cpu.clock_mhz = mp ? 1200.0 : 666.667;
  if (mp) {
    ddr.clock_mhz = 1200.0;  // DDR4-2400
    ddr.bus_bits = 64;
    ddr.port_bits = 128;
    ddr.port_clock_mhz = 533.0;
    ddr.size_bytes = 4ull << 30;
  }
  for (auto& h : hp) {
    h.data_bits = mp ? 128 : 64;
    h.max_beats = mp ? 256 : 16;
    h.base = mp ? 0 : 0x00080000;
    h.size = mp ? (2ull << 30) : 0x3FF80000;
    if (mp) {
      h.clock_mhz = 200.0;
      h.rd_fifo_beats = h.wr_fifo_beats = 256;  // one full AXI4 burst
    }
  }
  acp = hp[0];
  acp.data_bits = mp ? 128 : 64;
  cpu.read(c, "cpu");
  gp0.read(c, "gp0");
  ddr.read(c, "ddr");
  for (unsigned i = 0; i < 4; ++i) hp[i].read(c, "hp" + std::to_string(i));
  acp.read(c, "acp");
  device.read(c);
  if (ddr.size_bytes < hp[0].base + 0x1000) c.fail("ddr.size_mb", "too small for the HP window");
  for (SlavePortParams* h : {&hp[0], &hp[1], &hp[2], &hp[3], &acp}) {
    h->size_max = h->size;
    h->size = std::min<uint64_t>(h->size, ddr.size_bytes - h->base);
  }
}

ZynqPs::ZynqPs(sc_core::sc_module_name name, const ZynqParams& p)
    : sc_module(name),
      ddr("ddr", p.ddr),
      s_axi_hp("s_axi_hp", 4,
               [&p](const char* n, size_t i) { return new AxiSlavePort(n, p.hp[i]); }),
      s_axi_acp("s_axi_acp", p.acp),
      cpu("cpu", p.cpu),
      m_axi_gp0("m_axi_gp0", p.gp0),
      irq_f2p("irq_f2p", 16),
      p_(p) {
  cpu.m_axi_gp0.bind(m_axi_gp0.s_axi);
  cpu.m_ddr.bind(ddr.s_axi[DdrController::kCpu]);
  cpu.set_ddr(&ddr);
  for (unsigned i = 0; i < 16; ++i) cpu.irq_f2p[i].bind(irq_f2p[i]);
  cpu.set_backdoor([this](uint64_t a, uint8_t* d, uint64_t n, bool write) {
    if (!ddr.memory().contains(a, n)) throw std::out_of_range("DRAM backdoor outside the DRAM");
    if (write) ddr.memory().write(a, d, n);
    else ddr.memory().read(a, d, n);
  });
  for (unsigned i = 0; i < 4; ++i) {
    s_axi_hp[i].m_ddr.bind(ddr.s_axi[DdrController::kHp0 + i]);
    s_axi_hp[i].set_ddr(&ddr, DdrController::kHp0 + i);
  }
  s_axi_acp.m_ddr.bind(ddr.s_axi[DdrController::kAcp]);
  s_axi_acp.set_ddr(&ddr, DdrController::kAcp);
}

sc_core::sc_time ZynqPs::min_latency(unsigned port, unsigned bytes) const {
  const AxiSlavePort& sp = port < 4 ? s_axi_hp[port] : s_axi_acp;
  return sp.min_latency(ddr.min_latency(bytes));
}

unsigned ZynqPs::port_index(const std::string& port) {
  if (port == "acp") return 4;
  if (port.size() == 3 && port.compare(0, 2, "hp") == 0 && port[2] >= '0' && port[2] <= '3')
    return static_cast<unsigned>(port[2] - '0');
  throw std::invalid_argument("no PS slave port '" + port + "' (hp0..hp3, acp)");
}

std::string ZynqPs::port_title(const std::string& port) {
  const unsigned i = port_index(port);
  return i < 4 ? "S_AXI_HP" + std::to_string(i) : "S_AXI_ACP";
}

const SlavePortParams& ZynqPs::port_params(const std::string& port) const {
  const unsigned i = port_index(port);
  return i < 4 ? p_.hp[i] : p_.acp;
}

sc_core::sc_time ZynqPs::lookahead(unsigned port) const {
  const AxiSlavePort& sp = slave_port(port);
  return ddr.decision_latency() + sp.period() * double(sp.params().resp_latency_cycles);
}

void ZynqPs::attach_domain(ClockDomain& dom, bool own_bounds) {
  if (!own_bounds) {
    dom.set_input_horizon([this] { return cpu.mmio_horizon(); }, true);
    return;
  }
  // The CPU's bound changes only when its own processes run or time advances, or when the
  // domain changes one of its interrupt outputs (it asks again then). An output it changed at
  // this instant is not visible on the line yet: until then it counts as not its own. A
  // register access of the firmware that the domain holds (a barrier) ends when the domain
  // reaches its cycle, where it stops and asks again.
  dom.set_input_horizon(
      [this, &dom, own = -1]() mutable {
        if (own < 0) {  // the lines the domain drives (connected during elaboration)
          own = 0;
          for (unsigned f = 0; f < 16; ++f)
            if (dom.drives(irq_f2p[f])) own |= 1 << f;
        }
        const void* fw = cpu.main_process();
        return cpu.mmio_horizon(dom.irq_changed_now() ? 0 : static_cast<uint16_t>(own),
                                fw && dom.barrier_held_by(fw));
      },
      true);
}

void ZynqPs::register_stats(StatsRegistry& reg) const {
  cpu.register_stats(reg, "ips.cpu");
  ddr.register_stats(reg, "ports.ddr");
  for (unsigned i = 0; i < 4; ++i) s_axi_hp[i].register_stats(reg, "ports.hp" + std::to_string(i));
  s_axi_acp.register_stats(reg, "ports.acp");
}

void ZynqPs::trace(sc_core::sc_trace_file* tf) {
  ddr.trace(tf);
  for (auto& h : s_axi_hp) h.trace(tf);
  s_axi_acp.trace(tf);
}

}  // namespace zvp
