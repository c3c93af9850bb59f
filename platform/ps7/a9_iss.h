// Instruction-set simulation of the PS's Cortex-A9 (cpu.mode = iss): a bare-metal ARM ELF
// (firmware/arm) executes in the CPU's firmware thread on unicorn (UC_CPU_ARM_CORTEX_A9).
// - The DDR is the DDR controller's storage, mapped as one range: the CPU and the PL masters
//   see the same bytes (no cache between them: a store is in DRAM at once). It is mapped
//   read-only and a hook does the stores (unicorn 2.0's store to RAM looks for translated code
//   to invalidate each time); a store into the program's code drops the translations of the
//   bytes it changed.
// - M_AXI_GP0 (0x4000_0000-0x7FFF_FFFF) is MMIO through the Hal: every access is a TLM
//   transaction with its latency, the firmware thread waits for it.
// - The PS peripherals the BSP touches are modelled locally: the GIC distributor and CPU
//   interface (IRQ_F2P lines, level-sensitive, enable, priority mask, acknowledge / end of
//   interrupt), the global timer (read), the UART transmit FIFO (never full), the SLCR and the
//   L2 cache controller (registers kept, maintenance operations cost their access only).
// - A pending, enabled IRQ_F2P interrupt is taken as an IRQ exception (IRQ mode, SPSR, LR,
//   VBAR + 0x18) when CPSR.I is clear; WFI waits for an interrupt line.
// - Time: instructions run in chunks of at most `quantum_cycles` ahead of SystemC time; an MMIO
//   access, a timer or GIC read first brings SystemC time to the CPU's. Each basic block is
//   decoded once (capstone) and costed by the A9 issue model (a9_issue.h), or at a fixed
//   cost per instruction (cpu.iss_timing = instruction).
// - Exit through ARM semihosting (SYS_EXIT, SYS_EXIT_EXTENDED): the exit code is the result.
// - Data caches (cpu.iss_caches): every load and store to the DDR range (a unicorn memory hook)
//   looks up the L1 D-cache (32 KB, 4-way) and on a miss the PL310 L2 (512 KB, 8-way), both
//   with 32-byte lines, write-back, write-allocate, tags only (a9_memory.h): the data stays in
//   the DRAM store. A load that misses L1 costs the L2 hit latency; one that misses L2 as well
//   waits for the line fill, a real burst on the DDR port (Hal::l2_fill) at the CPU's time, so
//   it competes with the PL masters. A store miss allocates and fetches its line in the
//   background, dirty victims are written back in the background (Hal::l2_post, up to
//   `linefills` reads and `line_buffers` write-backs in flight). The PL310 maintenance by PA (clean, invalidate, clean and
//   invalidate at 0xF8F027B0/770/7F0, which the BSP's Xil_DCacheFlushRange/InvalidateRange
//   issue for each line beside the CP15 L1 operation) applies to both levels; cache sync
//   (0xF8F02730) waits until every write-back is done.
// - Branch prediction (cpu.iss_branch_prediction): each executed conditional branch, indirect
//   branch and return is predicted (A9BranchPredictor: GHB, BTAC, return stack); a wrong
//   prediction costs cpu.mispredict_penalty cycles.
// - The simulator-control device (sim_ctrl.h, 0xFB00_0000): the debugger's channel through
//   which the firmware's Hal (firmware/hal/hal_arm.h) asks for what the native Hal does at no
//   cost: DRAM loads and reads, the simulation time, phases, progress, marks, the run's inputs.
// - Prefetchers (cpu.iss_l1_prefetch, cpu.iss_l2_prefetch; sources in IssParams::read): the
//   A9's L1 data prefetcher (A9Prefetcher) fetches the lines of a detected load stream ahead
//   into L1 (through L2) and the PL310 fetches the line after each read request into L2, both
//   in the background on the posted line reads (`linefills` in flight; a prefetch that finds
//   none free is dropped). A load to a line still arriving waits for the rest of its transfer.
// Not modelled: instruction fetch (always an L1-I hit), the overlap of demand load misses (a
// load that misses waits; the A9 goes on until an instruction needs the data, which the
// memory hook cannot see), the L2 prefetch hints (ACTLR bit 1) and the PL310's double
// linefill, CP15 cache maintenance by set/way and the PL310 operations by way, the private
// timer and its interrupt, GP1, the UART's baud rate. Memory hooks see the accesses of a block after the block's issue cycles
// were charged: a miss is timed at the end of its block.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "platform/sim/a9_issue.h"
#include "platform/sim/a9_memory.h"
#include "platform/sim/cost_model.h"

namespace zvp {

class Config;
class Hal;
class SparseMemory;
class StatsRegistry;

struct IssParams {
  bool enabled = false;           // cpu.mode = iss
  std::string elf;                // the program
  bool block_timing = true;       // per basic block on the issue model, else per instruction
  double cycles_per_instruction = 1.0;
  unsigned quantum_cycles = 1000;
  double ppi_access_cycles = 20;  // GIC, timers, UART, SLCR, L2C register access
  double irq_entry_cycles = 12;   // IRQ exception entry up to the vector's first instruction
  // Data caches (timing only, a9_memory.h): the loads and stores to the DDR through L1 and L2.
  bool caches = true;             // cpu.iss_caches (off: every access at the L1-hit latency)
  bool l2 = true;                 // cpu.iss_l2 (off: L1 misses go to the DDR)
  unsigned l1d_kb = 32, l1d_ways = 4, l2_kb = 512, l2_ways = 8;
  double l2_hit_cycles = 25;      // an L1 load miss that hits in L2, beyond the L1-hit latency
  unsigned line_buffers = 4;      // write-backs in flight
  unsigned linefills = 6;         // posted line reads in flight (store-miss fills, prefetches)
  // Prefetchers, as the Xilinx standalone BSP's boot code enables them (IssParams::read).
  bool l1_prefetch = true;        // cpu.iss_l1_prefetch: the A9's L1 data prefetcher (ACTLR bit 2)
  PrefetcherParams prefetch;
  bool l2_prefetch = true;        // cpu.iss_l2_prefetch: the PL310's data prefetch (aux control bit 28)
  unsigned l2_prefetch_offset = 0;  // PL310 prefetch control bits 4:0 (the line after the next `offset`)
  bool branch_prediction = true;  // cpu.iss_branch_prediction
  BranchPredictorParams bp;
  // Reads cpu.mode, cpu.elf (default `default_elf`) and cpu.iss_*.
  void read(Config& c, const std::string& section, const std::string& default_elf);
};

// True when the build has the ISS (libunicorn-dev and libcapstone-dev were found).
bool iss_available();

// A 32-bit little-endian ARM executable: its loadable segments and its symbols.
struct ElfImage {
  struct Segment {
    uint32_t addr = 0, mem_size = 0;
    std::vector<uint8_t> bytes;  // file contents; mem_size - bytes.size() zeros follow
  };
  uint32_t entry = 0;
  std::vector<Segment> segments;
  // The extent of the executable sections (code_begin == code_end: the file names none).
  uint32_t code_begin = 0, code_end = 0;
  std::map<std::string, uint32_t> symbols;
  // std::runtime_error naming the file and what is wrong.
  static ElfImage read(const std::string& path);
  bool has(const std::string& name) const { return symbols.count(name) != 0; }
  uint32_t symbol(const std::string& name) const;
};

constexpr int kA9OpCount = static_cast<int>(A9Op::kNeonMul) + 1;

// How a basic block ends, for the branch predictor: not with a branch, a direct branch (b,
// cbz), a call (bl, blx label), an indirect branch (bx rN, ldr pc, tbb, mov pc, rN), an
// indirect call (blx rN) or a return (bx lr, pop {..., pc}, ldm sp!, {..., pc}, mov pc, lr).
enum class IssExit : uint8_t { kNone, kDirect, kCall, kIndirect, kIndirectCall, kReturn };

// One basic block as the timing model sees it.
struct IssBlockCost {
  IssExit exit = IssExit::kNone;
  bool exit_conditional = false;  // the block's last instruction is a conditional branch
  uint32_t exit_pc = 0;           // its address
  unsigned instructions = 0;
  unsigned by_class[kA9OpCount] = {};  // instructions per class (an ldm/stm is one)
  double cycles = 0;
  LoopBody body;  // the block's instructions as issue-model classes and registers
};
// Decodes `size` bytes of code at `addr` (ARM or Thumb state) and costs them: the block as a
// loop body on the A9 issue model of `cpi` (dual or single issue), steady state.
IssBlockCost iss_block_cost(const uint8_t* code, size_t size, uint32_t addr, bool thumb,
                            const CpiTable& cpi);

class A9Iss {
 public:
  A9Iss(const IssParams& p, const CpiTable& cpi, ElfImage image, SparseMemory& dram);
  ~A9Iss();
  A9Iss(const A9Iss&) = delete;
  A9Iss& operator=(const A9Iss&) = delete;

  const ElfImage& image() const;
  // Writes the program's segments into the DRAM (a debugger's download; no bus time).
  void load();
  // Runs the loaded program to its exit in the firmware thread of `hal`'s CPU; returns the
  // exit code. A fault (unmapped access, undefined instruction, WFI with no interrupt enabled)
  // is a std::runtime_error naming it and the PC.
  int run(Hal& hal);

  struct Stats {
    uint64_t instructions = 0, blocks_executed = 0, blocks_decoded = 0, cycles = 0;
    uint64_t irqs_taken = 0, wfi = 0, gp_accesses = 0, ppi_accesses = 0;
    // Executed instructions per class (A9Op, indexed by its value; per-block timing only).
    uint64_t by_class[kA9OpCount] = {};
    // Data caches: hits, misses, dirty lines written back; lines to and from the DDR.
    uint64_t l1_hits = 0, l1_misses = 0, l1_writebacks = 0, l2_hits = 0, l2_misses = 0, l2_writebacks = 0;
    uint64_t ddr_read_bytes = 0, ddr_write_bytes = 0;
    double mem_stall_cycles = 0;  // cycles the CPU waited for L2 hits and DDR line fills
    // Prefetches: lines the L1 prefetcher and the PL310 fetched, those dropped (no line
    // buffer free), demand accesses that found a prefetched line (in the cache or arriving).
    uint64_t l1_prefetches = 0, l2_prefetches = 0, prefetches_dropped = 0, prefetch_hits = 0;
    // Branches: conditional and indirect ones (returns included) executed, mispredicted.
    uint64_t cond_branches = 0, indirect_branches = 0, mispredictions = 0;
  };
  const Stats& stats() const;
  const std::string& uart_output() const;
  // The run's figures as report values under `prefix` (instructions, cycles, IPC, caches, DDR
  // bytes, branches).
  static void report(const Stats& st, StatsRegistry& reg, const std::string& prefix);

  // The simulator-control device: an input the program reads by id (ZVP_SIM_INPUT_*), the
  // hooks its progress and mark commands call (in the CPU's thread, at the CPU's time).
  void set_input(unsigned id, std::vector<uint8_t> bytes);
  void set_hooks(std::function<void(const std::string&)> progress, std::function<void(int)> mark);
  // The chunks of output `id` the program sent (ZVP_SIM_OUTPUT), in order.
  const std::vector<std::vector<uint8_t>>& output(unsigned id) const;
  // The program's ZVP_SIM_ERROR message (empty if it sent none).
  const std::string& program_error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zvp
