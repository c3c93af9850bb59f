// The Hal on the Cortex-A9 (hal_arm.h): the standalone BSP and the simulator-control device.
#include "firmware/hal/hal_arm.h"

#include <sleep.h>
#include <xil_cache.h>
#include <xil_exception.h>
#include <xil_io.h>
#include <xscugic.h>
#include <xtime_l.h>

#include <stdexcept>

#include "platform/ps7/sim_ctrl.h"

namespace zvp {

namespace {


volatile uint32_t* ctrl_reg(uint32_t off) {
  return reinterpret_cast<volatile uint32_t*>(static_cast<uintptr_t>(ZVP_SIM_CTRL_BASE + off));
}

uint32_t addr32(const void* p) { return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(p)); }

// The GIC id of IRQ_F2P line f (UG585 Table 7-4: 61-68 for lines 0-7, 84-91 for 8-15).
uint32_t f2p_id(unsigned f) { return f < 8 ? 61 + f : 84 + (f - 8); }

XScuGic g_gic;
bool g_gic_ready = false;

XScuGic& bsp_gic() {
  if (!g_gic_ready) {
    XScuGic_Config* cfg = XScuGic_LookupConfig(XPAR_SCUGIC_0_DEVICE_ID);
    if (!cfg || XScuGic_CfgInitialize(&g_gic, cfg, cfg->CpuBaseAddress) != XST_SUCCESS)
      throw std::runtime_error("the GIC cannot be initialised");
    Xil_ExceptionInit();
    Xil_ExceptionRegisterHandler(XIL_EXCEPTION_ID_INT, reinterpret_cast<Xil_ExceptionHandler>(XScuGic_InterruptHandler),
                                 &g_gic);
    Xil_ExceptionEnable();
    g_gic_ready = true;
  }
  return g_gic;
}

// IRQ_F2P lines whose interrupt was taken during a wait_irq_any (bit n = line n).
volatile uint32_t g_lines_taken = 0;
void on_f2p(void* ref) { g_lines_taken = g_lines_taken | 1u << reinterpret_cast<uintptr_t>(ref); }

}  // namespace

Hal& Hal::current() {
  static Hal h;
  return h;
}

uint32_t Hal::in32(uint64_t a) { return Xil_In32(static_cast<UINTPTR>(a)); }
void Hal::out32(uint64_t a, uint32_t v) { Xil_Out32(static_cast<UINTPTR>(a), v); }
uint8_t Hal::in8(uint64_t a) { return Xil_In8(static_cast<UINTPTR>(a)); }
void Hal::out8(uint64_t a, uint8_t v) { Xil_Out8(static_cast<UINTPTR>(a), v); }
uint16_t Hal::in16(uint64_t a) { return Xil_In16(static_cast<UINTPTR>(a)); }
void Hal::out16(uint64_t a, uint16_t v) { Xil_Out16(static_cast<UINTPTR>(a), v); }
uint64_t Hal::in64(uint64_t a) { return Xil_In64(static_cast<UINTPTR>(a)); }
void Hal::out64(uint64_t a, uint64_t v) { Xil_Out64(static_cast<UINTPTR>(a), v); }

void Hal::dcache_flush_range(uint64_t a, uint64_t len) {
  Xil_DCacheFlushRange(static_cast<INTPTR>(a), static_cast<u32>(len));
}
void Hal::dcache_invalidate_range(uint64_t a, uint64_t len) {
  Xil_DCacheInvalidateRange(static_cast<INTPTR>(a), static_cast<u32>(len));
}

void Hal::wait_irq(unsigned f2p) { wait_irq_any(static_cast<uint16_t>(1u << f2p)); }

// The lines of `mask` are connected to a handler that notes them and enabled at the GIC; the CPU
// sleeps in WFI until one was taken, then they are disabled again (the device still holds its
// level-sensitive line high: the application acknowledges it after the wait, as in native mode).
// An interrupt taken between the test and the WFI leaves its line pending, so the WFI returns at
// once and the loop ends.
unsigned Hal::wait_irq_any(uint16_t mask) {
  XScuGic& g = bsp_gic();
  g_lines_taken = g_lines_taken & ~uint32_t(mask);
  for (unsigned f = 0; f < 16; ++f)
    if (mask >> f & 1u) {
      XScuGic_SetPriorityTriggerType(&g, f2p_id(f), 0xA0, 0x1);
      XScuGic_Connect(&g, f2p_id(f), on_f2p, reinterpret_cast<void*>(uintptr_t(f)));
      XScuGic_Enable(&g, f2p_id(f));
    }
  while (!(g_lines_taken & mask)) Xil_WaitForInterrupt();
  unsigned line = 16;
  for (unsigned f = 0; f < 16; ++f)
    if (mask >> f & 1u) {
      XScuGic_Disable(&g, f2p_id(f));
      if (line == 16 && (g_lines_taken >> f & 1u)) line = f;
    }
  return line;
}

bool Hal::irq_pending(unsigned) const {
  throw std::logic_error("Hal::irq_pending is not available on the Cortex-A9 build");
}

// Both busy-wait; the simulator is told so that the spin is not counted as compute.
void Hal::usleep(double us) {
  sim_ctrl::command(ZVP_SIM_IDLE_BEGIN);
  ::usleep(static_cast<unsigned long>(us + 0.5));
  sim_ctrl::command(ZVP_SIM_IDLE_END);
}

void Hal::wait_cycles(double cpu_cycles) {
  sim_ctrl::command(ZVP_SIM_IDLE_BEGIN);
  XTime t0, t;
  XTime_GetTime(&t0);
  const XTime n = static_cast<XTime>(cpu_cycles / 2 + 0.5);
  do XTime_GetTime(&t);
  while (t - t0 < n);
  sim_ctrl::command(ZVP_SIM_IDLE_END);
}

uint64_t Hal::time_ticks() const {
  XTime t;
  XTime_GetTime(&t);
  return t;
}

double Hal::counts_per_second() const { return COUNTS_PER_SECOND; }

double Hal::now_s() const {
  sim_ctrl::command(ZVP_SIM_NOW_FS);
  const uint64_t fs = uint64_t(*ctrl_reg(ZVP_SIM_CTRL_RET_HI)) << 32 | *ctrl_reg(ZVP_SIM_CTRL_RET);
  return static_cast<double>(fs) * 1e-15;
}

bool Hal::gic_connect(unsigned id, void (*handler)(void*), void* ref) {
  XScuGic& g = bsp_gic();
  XScuGic_SetPriorityTriggerType(&g, id, 0xA0, 0x1);
  return XScuGic_Connect(&g, id, handler, ref) == XST_SUCCESS;
}

void Hal::gic_enable(unsigned id, bool on) {
  if (on) XScuGic_Enable(&bsp_gic(), id);
  else XScuGic_Disable(&bsp_gic(), id);
}

void Hal::irq_init() { bsp_gic(); }

void Hal::wfi() { Xil_WaitForInterrupt(); }

void Hal::phase_begin(const std::string& name) {
  sim_ctrl::command(ZVP_SIM_PHASE_BEGIN, addr32(name.data()), static_cast<uint32_t>(name.size()));
}
void Hal::phase_end() { sim_ctrl::command(ZVP_SIM_PHASE_END); }

void Hal::load_ddr(uint64_t addr, const void* src, uint64_t len) {
  sim_ctrl::command(ZVP_SIM_COPY, static_cast<uint32_t>(addr), addr32(src), static_cast<uint32_t>(len));
}
void Hal::read_ddr(uint64_t addr, void* dst, uint64_t len) {
  sim_ctrl::command(ZVP_SIM_COPY, addr32(dst), static_cast<uint32_t>(addr), static_cast<uint32_t>(len));
}

namespace sim_ctrl {

uint32_t command(uint32_t cmd, uint32_t a0, uint32_t a1, uint32_t a2) {
  *ctrl_reg(ZVP_SIM_CTRL_ARG0) = a0;
  *ctrl_reg(ZVP_SIM_CTRL_ARG1) = a1;
  *ctrl_reg(ZVP_SIM_CTRL_ARG2) = a2;
  *ctrl_reg(ZVP_SIM_CTRL_CMD) = cmd;
  return *ctrl_reg(ZVP_SIM_CTRL_RET);
}

void progress(const std::string& line) {
  command(ZVP_SIM_PROGRESS, addr32(line.data()), static_cast<uint32_t>(line.size()));
}
void mark(int i) { command(ZVP_SIM_MARK, static_cast<uint32_t>(i)); }
void error(const std::string& why) { command(ZVP_SIM_ERROR, addr32(why.data()), static_cast<uint32_t>(why.size())); }

void output(unsigned id, const void* data, size_t bytes) {
  command(ZVP_SIM_OUTPUT, id, addr32(data), static_cast<uint32_t>(bytes));
}

std::string abi_string(const volatile char* s, unsigned cap) {
  std::string t;
  for (unsigned i = 0; i < cap && s[i]; ++i) t += s[i];
  return t;
}

std::vector<uint8_t> input(unsigned id) {
  const uint32_t n = command(ZVP_SIM_INPUT_SIZE, id);
  if (n == 0xFFFFFFFFu) return {};
  std::vector<uint8_t> v(n);
  if (n) command(ZVP_SIM_INPUT_READ, id, addr32(v.data()), n);
  return v;
}

}  // namespace sim_ctrl

}  // namespace zvp
