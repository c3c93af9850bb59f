// The Hal of platform/ps7/ps7_cpu.h for the ARM build of the firmware (ZVP_BAREMETAL, run by
// the instruction-set simulator with cpu.mode = iss): the same class and methods, so that an
// application's source is the same in both modes.
// - MMIO: volatile loads and stores (Xil_In/Out of the standalone BSP).
// - Interrupts: through the BSP's XScuGic driver and exception vectors. wait_irq connects a
//   handler that notes the line, enables its GIC id and sleeps in WFI until the IRQ exception
//   was taken; gic_connect / gic_enable / wfi are the BSP's calls.
// - time_ticks: the global timer; usleep / wait_cycles: busy-waits on it.
// - compute(InstrMix): nothing, the code itself executes and is timed by the ISS.
// - now_s, load_ddr / read_ddr, phase_begin / phase_end: requests to the simulator-control
//   device (platform/ps7/sim_ctrl.h), free as in native mode: the simulation's time, a copy
//   between DRAM buffers, the timeline's firmware phases.
#pragma once
#include <stdint.h>

#include <string>
#include <vector>

#include "platform/sim/cost_model.h"

namespace zvp {

class XParams;

class Hal {
 public:
  Hal() = default;
  static Hal& current();

  uint32_t in32(uint64_t addr);
  void out32(uint64_t addr, uint32_t v);
  uint8_t in8(uint64_t addr);
  void out8(uint64_t addr, uint8_t v);
  uint16_t in16(uint64_t addr);
  void out16(uint64_t addr, uint16_t v);
  uint64_t in64(uint64_t addr);
  void out64(uint64_t addr, uint64_t v);

  void dcache_flush_range(uint64_t addr, uint64_t len);
  void dcache_invalidate_range(uint64_t addr, uint64_t len);
  void wait_irq(unsigned f2p);
  unsigned wait_irq_any(uint16_t mask);
  bool irq_pending(unsigned f2p) const;
  void usleep(double us);
  void wait_cycles(double cpu_cycles);
  void compute(const InstrMix&) {}
  uint64_t time_ticks() const;
  double now_s() const;
  double counts_per_second() const;
  bool gic_connect(unsigned id, void (*handler)(void*), void* ref);
  void gic_enable(unsigned id, bool on);
  // The BSP's GIC initialisation and exception set-up (otherwise done by the first wait_irq).
  void irq_init();
  void wfi();
  void phase_begin(const std::string& name);
  void phase_end();
  void load_ddr(uint64_t addr, const void* src, uint64_t len);
  void read_ddr(uint64_t addr, void* dst, uint64_t len);
};

// The other requests of the simulator-control device, for the program's main.
namespace sim_ctrl {
uint32_t command(uint32_t cmd, uint32_t a0 = 0, uint32_t a1 = 0, uint32_t a2 = 0);
void progress(const std::string& line);
void mark(int i);
void error(const std::string& why);
// Input `id` (ZVP_SIM_INPUT_*) of the run; empty when the simulation gives none.
std::vector<uint8_t> input(unsigned id);
// One more chunk of the run's output `id` (the scenario reads them after the exit).
void output(unsigned id, const void* data, size_t bytes);
template <class T>
void output(unsigned id, const std::vector<T>& v) {
  output(id, v.data(), v.size() * sizeof(T));
}
// A NUL-terminated name of at most `cap` characters in a parameter block.
std::string abi_string(const volatile char* s, unsigned cap);
// The design's parameter table (input ZVP_SIM_INPUT_XPARAMS; firmware/hal/xparameters_arm.cpp).
XParams xparams();
}  // namespace sim_ctrl

}  // namespace zvp
