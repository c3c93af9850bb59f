#include "a9_iss.h"

#include <elf.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "platform/mem/sparse_memory.h"
#include "platform/sc/fast_time.h"
#include "platform/ps7/ps7_cpu.h"
#include "platform/ps7/sim_ctrl.h"
#include "platform/sim/config.h"
#include "platform/sim/hex_text.h"
#include "platform/sim/stats.h"

#ifdef ZVP_HAVE_ISS
#include <capstone/capstone.h>
#include <unicorn/unicorn.h>
#endif

namespace zvp {

namespace {
std::string hex32(uint64_t v) { return hex_text(v); }
}  // namespace

void IssParams::read(Config& c, const std::string& s, const std::string& default_elf) {
  enabled = c.get_string(s + ".mode", "native", {"native", "iss"},
                         "PS software: native (the firmware's C++ on the host, charged by the "
                         "cost model) or iss (the ARM build of the firmware, cpu.elf, executed "
                         "instruction by instruction)") == "iss";
  if (!enabled) return;
  elf = c.get_input_file(s + ".elf", default_elf, "the ARM ELF the ISS executes (cpu.mode = iss)");
  if (elf.empty()) c.fail(s + ".elf", "cpu.mode = iss needs the program (an ARM ELF)");
  block_timing = c.get_string(s + ".iss_timing", "block", {"block", "instruction"},
                              "ISS timing: block (each basic block on the A9 issue model) or "
                              "instruction (cpu.iss_cycles_per_instruction each)") == "block";
  cycles_per_instruction = c.get_double(s + ".iss_cycles_per_instruction", cycles_per_instruction, 0.1,
                                        100, "cycles per instruction with cpu.iss_timing = instruction");
  quantum_cycles = static_cast<unsigned>(c.get_int(s + ".iss_quantum_cycles", quantum_cycles, 1, 1000000,
                                                   "CPU cycles the ISS may run ahead of SystemC time"));
  ppi_access_cycles = c.get_double(s + ".iss_ppi_access_cycles", ppi_access_cycles, 0, 10000,
                                   "cycles of an access to a PS peripheral (GIC, timers, UART, SLCR, L2C)");
  irq_entry_cycles = c.get_double(s + ".iss_irq_entry_cycles", irq_entry_cycles, 0, 10000,
                                  "IRQ exception entry, interrupt line to the vector's first instruction");
  auto on_off = [&](const std::string& key, bool v, const char* what) {
    return c.get_string(s + "." + key, v ? "on" : "off", {"on", "off"}, what) == "on";
  };
  auto pow2 = [&](const std::string& key, unsigned v, unsigned lo, unsigned hi, const char* what) {
    const long long x = c.get_int(s + "." + key, v, lo, hi, what);
    if (x & (x - 1)) c.fail(s + "." + key, std::to_string(x) + " is not a power of two (accepted: 1, 2, 4, 8, ...)");
    return static_cast<unsigned>(x);
  };
  // Sources: Cortex-A9 TRM "Level 1 memory system" (32 KB 4-way data cache of 32-byte
  // lines) and "Prefetch unit" / "Branch prediction" (4096-entry GHB of 2-bit counters,
  // 512-entry BTAC, 8-entry return stack); UG585 (v1.11) chapter 3, its L1 caches (write-back
  // write-allocate, up to four outstanding data cache write misses) and L2 cache (PL310:
  // 512 KB 8-way, 32-byte lines) sections. The L2 hit latency is an estimate (no figure in UG585 or
  // the PL310 TRM in CPU cycles): the PL310's tag (2) and data (3) RAM latencies as the
  // standalone BSP programs them, the SCU and the controller's request and response stages,
  // about 25 CPU cycles; not fitted to a thesis figure. The misprediction penalty is
  // cpu.mispredict_penalty (cpu_a9.ini).
  caches = on_off("iss_caches", caches,
                  "ISS data caches: on (L1 D and L2 tags on the executed loads and stores, misses and "
                  "write-backs as DDR bursts) or off (every access at the L1-hit latency)");
  l2 = on_off("iss_l2", l2, "ISS: the PL310 L2 between the L1 D-cache and the DDR (off: L1 misses go to the DDR)");
  l1d_kb = pow2("iss_l1d_kb", l1d_kb, 1, 1024, "L1 data cache size, KB (Cortex-A9 TRM: 32 on the Zynq)");
  l1d_ways = pow2("iss_l1d_ways", l1d_ways, 1, 64, "L1 data cache ways (Cortex-A9 TRM: 4)");
  l2_kb = pow2("iss_l2_kb", l2_kb, 16, 65536, "L2 cache size, KB (UG585 chapter 3: 512)");
  l2_ways = pow2("iss_l2_ways", l2_ways, 1, 64, "L2 cache ways (UG585 chapter 3: 8)");
  l2_hit_cycles = c.get_double(s + ".iss_l2_hit_cycles", l2_hit_cycles, 0, 1000,
                               "cycles an L1 load miss that hits in L2 adds (estimate, see a9_iss.cpp)");
  line_buffers = static_cast<unsigned>(c.get_int(s + ".iss_line_buffers", line_buffers, 1, 64,
                                                 "line write-backs in flight (Cortex-A9 TRM, AXI master 0 "
                                                 "attributes: four evictions)"));
  // Memory-level parallelism. Cortex-A9 TRM (r2p0 DDI 0388E "Data prefetching and
  // monitoring"; r4p1 DDI 0388I "Data prefetching"): the L1 data prefetcher, enabled by ACTLR
  // bit 2, watches the data cache's misses, prefetches independent streams (two in the r2p0
  // text, up to eight in r4p1; the Zynq's r3p0 is taken with two), ascending or descending
  // with a stride of at most 8 lines, starts after a few misses on the pattern, goes on while
  // the program hits the prefetched lines and stops at a 4 KB page boundary; its lines may be
  // dropped before allocation. The TRM gives neither the number of misses that confirm a
  // stream nor how far ahead it fetches: three misses (two equal strides) and two lines,
  // estimates not fitted to a thesis figure. The AXI master 0 attributes (read issuing
  // capability: six linefill reads) bound the line reads in flight. The PL310 (L2C-310 TRM
  // r3p2, auxiliary control bit 28 = data prefetch, aliased in the prefetch control register
  // at 0xF60 with the prefetch offset in bits 4:0 and double linefill in bit 30) fetches the
  // next line (plus the offset) of each read request into L2, within its 4 KB page. The
  // Xilinx standalone BSP's boot.S sets ACTLR bits 2 (D-side prefetch), 1 (L2 prefetch hint),
  // 6 (SMP) and 0 (maintenance broadcast), ORs 0x72360000 into the PL310 auxiliary control
  // (early BRESP, instruction and data prefetch, round-robin replacement, parity, event bus,
  // 64 KB ways) and leaves the prefetch control register at its reset value (offset 0, double
  // linefill off): the defaults below. The A9 is non-blocking (hit under miss, several
  // linefills outstanding) but a demand miss here waits (see a9_iss.h).
  linefills = static_cast<unsigned>(c.get_int(s + ".iss_linefills", linefills, 1, 64,
                                              "line reads in flight: store-miss fills and prefetches (Cortex-A9 "
                                              "TRM, AXI master 0 attributes: six linefill reads)"));
  l1_prefetch = on_off("iss_l1_prefetch", l1_prefetch,
                       "the A9's L1 data prefetcher (ACTLR bit 2, which the Xilinx BSP's boot code sets): on or off");
  prefetch.streams = static_cast<unsigned>(c.get_int(s + ".iss_prefetch_streams", prefetch.streams, 1, 16,
                                                     "data streams the L1 prefetcher tracks (Cortex-A9 TRM r2p0: two)"));
  prefetch.depth = static_cast<unsigned>(c.get_int(s + ".iss_prefetch_depth", prefetch.depth, 1, 16,
                                                   "lines the L1 prefetcher fetches ahead of the program (estimate: "
                                                   "the TRM does not give it)"));
  l2_prefetch = on_off("iss_l2_prefetch", l2_prefetch,
                       "the PL310's data prefetch (auxiliary control bit 28, which the Xilinx BSP's boot code "
                       "sets): on or off");
  l2_prefetch_offset = static_cast<unsigned>(c.get_int(s + ".iss_l2_prefetch_offset", l2_prefetch_offset, 0, 31,
                                                       "PL310 prefetch offset, prefetch control bits 4:0 (reset "
                                                       "and BSP: 0, the next line)"));
  if (l2_prefetch_offset > 7 && l2_prefetch_offset % 8 != 7)
    c.fail(s + ".iss_l2_prefetch_offset", std::to_string(l2_prefetch_offset) +
                                              " is not a PL310 prefetch offset (accepted: 0-7, 15, 23, 31)");
  branch_prediction = on_off("iss_branch_prediction", branch_prediction,
                             "ISS branch prediction: on (GHB, BTAC, return stack; a misprediction costs "
                             "cpu.mispredict_penalty) or off (every branch predicted)");
  bp.ghb_entries = pow2("iss_ghb_entries", bp.ghb_entries, 2, 1u << 20,
                        "global history buffer, 2-bit counters (Cortex-A9 TRM: 4096)");
  bp.btac_entries = pow2("iss_btac_entries", bp.btac_entries, 1, 1u << 20, "branch target address cache entries "
                         "(Cortex-A9 TRM: 512)");
  bp.return_stack = static_cast<unsigned>(c.get_int(s + ".iss_return_stack", bp.return_stack, 1, 64,
                                                    "return stack entries (Cortex-A9 TRM: 8)"));
  if (l2_kb * 1024 < l2_ways * 32u) c.fail(s + ".iss_l2_ways", "more ways than 32-byte lines in the L2");
  if (l1d_kb * 1024 < l1d_ways * 32u) c.fail(s + ".iss_l1d_ways", "more ways than 32-byte lines in the L1");
}

uint32_t ElfImage::symbol(const std::string& name) const {
  auto it = symbols.find(name);
  if (it == symbols.end()) throw std::runtime_error("the program has no symbol '" + name + "'");
  return it->second;
}

ElfImage ElfImage::read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot be read");
  const std::vector<uint8_t> d((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto bad = [&](const std::string& why) { return std::runtime_error(path + ": " + why); };
  if (d.size() < sizeof(Elf32_Ehdr) || std::memcmp(d.data(), ELFMAG, SELFMAG) != 0)
    throw bad("not an ELF file");
  Elf32_Ehdr eh;
  std::memcpy(&eh, d.data(), sizeof eh);
  if (eh.e_ident[EI_CLASS] != ELFCLASS32 || eh.e_ident[EI_DATA] != ELFDATA2LSB || eh.e_machine != EM_ARM)
    throw bad("not a 32-bit little-endian ARM ELF (accepted: the arm-none-eabi build of firmware/arm)");
  if (eh.e_type != ET_EXEC) throw bad("not an executable (ET_EXEC)");
  auto in_file = [&](uint64_t off, uint64_t len) { return off <= d.size() && len <= d.size() - off; };
  ElfImage img;
  img.entry = eh.e_entry;
  if (!in_file(eh.e_phoff, uint64_t(eh.e_phnum) * sizeof(Elf32_Phdr))) throw bad("truncated program headers");
  for (unsigned i = 0; i < eh.e_phnum; ++i) {
    Elf32_Phdr ph;
    std::memcpy(&ph, d.data() + eh.e_phoff + i * sizeof ph, sizeof ph);
    if (ph.p_type != PT_LOAD || ph.p_memsz == 0) continue;
    if (!in_file(ph.p_offset, ph.p_filesz) || ph.p_filesz > ph.p_memsz) throw bad("truncated segment");
    Segment s;
    s.addr = ph.p_paddr;
    s.mem_size = ph.p_memsz;
    s.bytes.assign(d.begin() + ph.p_offset, d.begin() + ph.p_offset + ph.p_filesz);
    img.segments.push_back(std::move(s));
  }
  if (img.segments.empty()) throw bad("no loadable segment");
  if (in_file(eh.e_shoff, uint64_t(eh.e_shnum) * sizeof(Elf32_Shdr))) {
    for (unsigned i = 0; i < eh.e_shnum; ++i) {
      Elf32_Shdr sh;
      std::memcpy(&sh, d.data() + eh.e_shoff + i * sizeof sh, sizeof sh);
      if ((sh.sh_flags & SHF_ALLOC) && (sh.sh_flags & SHF_EXECINSTR) && sh.sh_size) {
        const uint32_t end = sh.sh_addr + sh.sh_size;
        if (img.code_begin == img.code_end) img.code_begin = sh.sh_addr, img.code_end = end;
        img.code_begin = std::min(img.code_begin, sh.sh_addr);
        img.code_end = std::max(img.code_end, end);
      }
      if (sh.sh_type != SHT_SYMTAB || sh.sh_link >= eh.e_shnum) continue;
      Elf32_Shdr st;
      std::memcpy(&st, d.data() + eh.e_shoff + sh.sh_link * sizeof st, sizeof st);
      if (!in_file(sh.sh_offset, sh.sh_size) || !in_file(st.sh_offset, st.sh_size)) throw bad("truncated symbol table");
      for (uint32_t k = 0; k + sizeof(Elf32_Sym) <= sh.sh_size; k += sizeof(Elf32_Sym)) {
        Elf32_Sym sym;
        std::memcpy(&sym, d.data() + sh.sh_offset + k, sizeof sym);
        if (sym.st_name == 0 || sym.st_name >= st.sh_size || sym.st_shndx == SHN_UNDEF) continue;
        const char* n = reinterpret_cast<const char*>(d.data() + st.sh_offset + sym.st_name);
        const size_t len = strnlen(n, st.sh_size - sym.st_name);
        img.symbols[std::string(n, len)] = sym.st_value;
      }
    }
  }
  return img;
}

void A9Iss::report(const Stats& st, StatsRegistry& reg, const std::string& pre) {
  auto v = [&](const char* name, double x, const char* unit, const char* what) { reg.value(pre + "." + name, x, unit, what); };
  auto ratio = [](uint64_t a, uint64_t b) { return a + b ? double(a) / double(a + b) : 0.0; };
  v("instructions", double(st.instructions), "count", "instructions the ISS executed");
  v("cycles", double(st.cycles), "cycles", "CPU cycles of the executed code (timing model, memory stalls included)");
  v("ipc", st.cycles ? double(st.instructions) / double(st.cycles) : 0.0, "ratio", "instructions per cycle");
  v("blocks_decoded", double(st.blocks_decoded), "count", "basic blocks decoded and costed");
  v("l1d_hits", double(st.l1_hits), "count", "L1 data cache hits (loads and stores to the DDR)");
  v("l1d_misses", double(st.l1_misses), "count", "L1 data cache misses of the program's loads and stores");
  v("l1d_hit_rate", ratio(st.l1_hits, st.l1_misses), "ratio", "L1 data cache hits / accesses");
  v("l1d_writebacks", double(st.l1_writebacks), "count", "dirty L1 lines written back to L2");
  v("l2_hits", double(st.l2_hits), "count", "L2 hits (L1 misses and L1 write-backs)");
  v("l2_misses", double(st.l2_misses), "count", "L2 misses (prefetches apart)");
  v("l2_hit_rate", ratio(st.l2_hits, st.l2_misses), "ratio", "L2 hits / accesses");
  v("l2_writebacks", double(st.l2_writebacks), "count", "dirty L2 lines written back to the DDR");
  v("ddr_read_bytes", double(st.ddr_read_bytes), "B", "line fills the CPU read from the DDR");
  v("ddr_write_bytes", double(st.ddr_write_bytes), "B", "write-backs the CPU wrote to the DDR");
  v("mem_stall_cycles", st.mem_stall_cycles, "cycles", "cycles waiting for L2 hits and DDR line fills");
  v("l1_prefetches", double(st.l1_prefetches), "count", "lines the L1 data prefetcher fetched");
  v("l2_prefetches", double(st.l2_prefetches), "count", "lines the PL310's data prefetch fetched from the DDR");
  v("prefetches_dropped", double(st.prefetches_dropped), "count", "prefetches dropped (no line buffer free)");
  v("prefetch_hits", double(st.prefetch_hits), "count", "loads that found a prefetched line arriving");
  v("cond_branches", double(st.cond_branches), "count", "conditional branches executed");
  v("indirect_branches", double(st.indirect_branches), "count", "indirect branches and returns taken");
  v("mispredictions", double(st.mispredictions), "count", "branches the predictor got wrong");
  v("irqs_taken", double(st.irqs_taken), "count", "IRQ exceptions taken");
  v("wfi", double(st.wfi), "count", "WFI instructions executed");
  v("gp_accesses", double(st.gp_accesses), "count", "MMIO accesses over M_AXI_GP0");
}

#ifndef ZVP_HAVE_ISS

bool iss_available() { return false; }
IssBlockCost iss_block_cost(const uint8_t*, size_t, uint32_t, bool, const CpiTable&) {
  throw std::logic_error("this build has no ISS");
}
struct A9Iss::Impl {
  ElfImage img;
  Stats st;
  std::string uart, error;
  std::vector<std::vector<uint8_t>> none;
};
A9Iss::A9Iss(const IssParams&, const CpiTable&, ElfImage, SparseMemory&) {
  throw std::logic_error("this build has no ISS (libunicorn-dev and libcapstone-dev were not found)");
}
A9Iss::~A9Iss() = default;
const ElfImage& A9Iss::image() const { return impl_->img; }
void A9Iss::load() {}
int A9Iss::run(Hal&) { return -1; }
const A9Iss::Stats& A9Iss::stats() const { return impl_->st; }
const std::string& A9Iss::uart_output() const { return impl_->uart; }
void A9Iss::set_input(unsigned, std::vector<uint8_t>) {}
void A9Iss::set_hooks(std::function<void(const std::string&)>, std::function<void(int)>) {}
const std::string& A9Iss::program_error() const { return impl_->error; }
const std::vector<std::vector<uint8_t>>& A9Iss::output(unsigned) const { return impl_->none; }

#else

bool iss_available() { return true; }

namespace {

// Register numbers of the issue model: r0-r15 0-15, the flags 16, FPSCR 17, d0-d31 32-63,
// s0-s31 64-95 (their aliasing with the d registers is not followed), q n as d 2n.
int reg_id(unsigned r) {
  if (r >= ARM_REG_R0 && r <= ARM_REG_R12) return int(r - ARM_REG_R0);
  switch (r) {
    case ARM_REG_SP: return 13;
    case ARM_REG_LR: return 14;
    case ARM_REG_PC: return -1;  // the PC is never waited for
    case ARM_REG_CPSR:
    case ARM_REG_APSR:
    case ARM_REG_APSR_NZCV: return 16;
    case ARM_REG_FPSCR:
    case ARM_REG_FPSCR_NZCV: return 17;
    default: break;
  }
  if (r >= ARM_REG_D0 && r <= ARM_REG_D31) return 32 + int(r - ARM_REG_D0);
  if (r >= ARM_REG_S0 && r <= ARM_REG_S31) return 64 + int(r - ARM_REG_S0);
  if (r >= ARM_REG_Q0 && r <= ARM_REG_Q15) return 32 + 2 * int(r - ARM_REG_Q0);
  return -1;
}

bool name_starts(const char* m, const char* p) { return std::strncmp(m, p, std::strlen(p)) == 0; }

// The issue class of one instruction.
A9Op classify(csh h, const cs_insn& in, bool& multi) {
  const char* m = in.mnemonic;
  multi = false;
  const bool neon = cs_insn_group(h, &in, ARM_GRP_NEON);
  const bool vfp = cs_insn_group(h, &in, ARM_GRP_VFP2) || cs_insn_group(h, &in, ARM_GRP_VFP3) ||
                   cs_insn_group(h, &in, ARM_GRP_VFP4) || m[0] == 'v';
  switch (in.id) {
    case ARM_INS_B: case ARM_INS_BL: case ARM_INS_BX: case ARM_INS_BLX: case ARM_INS_CBZ:
    case ARM_INS_CBNZ: case ARM_INS_TBB: case ARM_INS_TBH:
      return A9Op::kBranch;
    case ARM_INS_LDM: case ARM_INS_LDMDA: case ARM_INS_LDMDB: case ARM_INS_LDMIB: case ARM_INS_POP:
    case ARM_INS_VLDMIA: case ARM_INS_VLDMDB: case ARM_INS_VPOP:
      multi = true;
      return A9Op::kLoad;
    case ARM_INS_STM: case ARM_INS_STMDA: case ARM_INS_STMDB: case ARM_INS_STMIB: case ARM_INS_PUSH:
    case ARM_INS_VSTMIA: case ARM_INS_VSTMDB: case ARM_INS_VPUSH:
      multi = true;
      return A9Op::kStore;
    case ARM_INS_MUL: case ARM_INS_MLA: case ARM_INS_MLS: case ARM_INS_UMULL: case ARM_INS_UMLAL:
    case ARM_INS_SMULL: case ARM_INS_SMLAL: case ARM_INS_SMULBB: case ARM_INS_SMULBT:
    case ARM_INS_SMULTB: case ARM_INS_SMULTT: case ARM_INS_SMULWB: case ARM_INS_SMULWT:
    case ARM_INS_SMLABB: case ARM_INS_SMLABT: case ARM_INS_SMLATB: case ARM_INS_SMLATT:
    case ARM_INS_SMMUL: case ARM_INS_SMMLA: case ARM_INS_SMUAD: case ARM_INS_SMLAD: case ARM_INS_UMAAL:
      return A9Op::kMul;
    default: break;
  }
  if (name_starts(m, "ldr") || name_starts(m, "vldr") || name_starts(m, "vld")) return A9Op::kLoad;
  if (name_starts(m, "str") || name_starts(m, "vstr") || name_starts(m, "vst")) return A9Op::kStore;
  if (neon) {
    if (name_starts(m, "vmul") || name_starts(m, "vmla") || name_starts(m, "vmls") ||
        name_starts(m, "vqdmul") || name_starts(m, "vfma") || name_starts(m, "vfms"))
      return A9Op::kNeonMul;
    return A9Op::kNeon;
  }
  if (vfp) {
    if (name_starts(m, "vdiv") || name_starts(m, "vsqrt")) return A9Op::kVfpDiv;
    if (name_starts(m, "vmla") || name_starts(m, "vmls") || name_starts(m, "vnmla") ||
        name_starts(m, "vnmls") || name_starts(m, "vfma") || name_starts(m, "vfms"))
      return A9Op::kVfpMac;
    if (name_starts(m, "vmul") || name_starts(m, "vnmul")) return A9Op::kVfpMul;
    if (name_starts(m, "vcmp")) return A9Op::kVfpCmp;
    if (name_starts(m, "vmov") || name_starts(m, "vmrs") || name_starts(m, "vmsr")) return A9Op::kVfpMove;
    return A9Op::kVfpAdd;
  }
  return A9Op::kAlu;
}

// The kind of branch `in` (the block's last instruction) is, if it is one.
void branch_exit(const cs_insn& in, const uint16_t* wr, uint8_t nwr, IssBlockCost& r) {
  const cs_arm& a = in.detail->arm;
  bool writes_pc = std::any_of(wr, wr + nwr, [](uint16_t x) { return x == ARM_REG_PC; });
  for (unsigned k = 0; k < a.op_count; ++k)
    writes_pc |= a.operands[k].type == ARM_OP_REG && a.operands[k].reg == ARM_REG_PC &&
                 (a.operands[k].access & CS_AC_WRITE);
  const bool reg0 = a.op_count > 0 && a.operands[0].type == ARM_OP_REG;
  IssExit e = IssExit::kNone;
  switch (in.id) {
    case ARM_INS_B: e = IssExit::kDirect; break;
    case ARM_INS_CBZ: case ARM_INS_CBNZ: e = IssExit::kDirect; break;
    case ARM_INS_BL: e = IssExit::kCall; break;
    case ARM_INS_BLX: e = reg0 ? IssExit::kIndirectCall : IssExit::kCall; break;
    case ARM_INS_BX: e = reg0 && a.operands[0].reg == ARM_REG_LR ? IssExit::kReturn : IssExit::kIndirect; break;
    case ARM_INS_TBB: case ARM_INS_TBH: e = IssExit::kIndirect; break;
    default:
      if (!writes_pc) break;
      e = IssExit::kIndirect;
      if (in.id == ARM_INS_POP) e = IssExit::kReturn;
      else if (in.id == ARM_INS_MOV && a.op_count == 2 && a.operands[1].type == ARM_OP_REG &&
               a.operands[1].reg == ARM_REG_LR)
        e = IssExit::kReturn;
      else
        for (unsigned k = 0; k < a.op_count; ++k)
          if (a.operands[k].type == ARM_OP_MEM && a.operands[k].mem.base == ARM_REG_SP) e = IssExit::kReturn;
      if ((in.id == ARM_INS_LDM || in.id == ARM_INS_LDMIB || in.id == ARM_INS_LDMDA || in.id == ARM_INS_LDMDB) &&
          reg0 && a.operands[0].reg == ARM_REG_SP)
        e = IssExit::kReturn;
      break;
  }
  r.exit = e;
  r.exit_pc = static_cast<uint32_t>(in.address);
  r.exit_conditional = e != IssExit::kNone &&
                       (in.id == ARM_INS_CBZ || in.id == ARM_INS_CBNZ || (a.cc != ARM_CC_AL && a.cc != ARM_CC_INVALID));
}

struct Capstone {
  csh h = 0;
  explicit Capstone(bool thumb) {
    if (cs_open(CS_ARCH_ARM, thumb ? CS_MODE_THUMB : CS_MODE_ARM, &h) != CS_ERR_OK)
      throw std::runtime_error("capstone: cannot open the ARM disassembler");
    cs_option(h, CS_OPT_DETAIL, CS_OPT_ON);
  }
  ~Capstone() { cs_close(&h); }
};

}  // namespace

IssBlockCost iss_block_cost(const uint8_t* code, size_t size, uint32_t addr, bool thumb,
                            const CpiTable& cpi) {
  static Capstone cs_arm(false), cs_thumb(true);
  const csh h = thumb ? cs_thumb.h : cs_arm.h;
  IssBlockCost r;
  r.body.name = hex32(addr);
  cs_insn* insn = nullptr;
  const size_t n = cs_disasm(h, code, size, addr, 0, &insn);
  for (size_t i = 0; i < n; ++i) {
    const cs_insn& in = insn[i];
    bool multi = false;
    const A9Op op = classify(h, in, multi);
    ++r.by_class[static_cast<int>(op)];
    cs_regs rd, wr;
    uint8_t nrd = 0, nwr = 0;
    if (cs_regs_access(h, &in, rd, &nrd, wr, &nwr) != CS_ERR_OK) nrd = nwr = 0;
    std::vector<int> src, dst;
    for (unsigned k = 0; k < nrd; ++k) {
      const int id = reg_id(rd[k]);
      if (id >= 0 && std::find(src.begin(), src.end(), id) == src.end()) src.push_back(id);
    }
    for (unsigned k = 0; k < nwr; ++k) {
      const int id = reg_id(wr[k]);
      if (id >= 0 && std::find(dst.begin(), dst.end(), id) == dst.end()) dst.push_back(id);
    }
    // Explicit operands the access lists miss (capstone 4 lists none for bx, for instance).
    auto add_unique = [](std::vector<int>& v, int id) {
      if (id >= 0 && std::find(v.begin(), v.end(), id) == v.end()) v.push_back(id);
    };
    for (unsigned k = 0; k < in.detail->arm.op_count; ++k) {
      const cs_arm_op& o = in.detail->arm.operands[k];
      if (o.type == ARM_OP_REG) {
        if (o.access & CS_AC_WRITE) add_unique(dst, reg_id(o.reg));
        if ((o.access & CS_AC_READ) || !o.access) add_unique(src, reg_id(o.reg));
      } else if (o.type == ARM_OP_MEM) {
        add_unique(src, reg_id(o.mem.base));
        add_unique(src, reg_id(o.mem.index));
      }
    }
    // The primary result: the first register written other than the flags and a writeback
    // base (the flags when nothing else is written).
    auto primary = [&](const std::vector<int>& regs) {
      for (int d : regs)
        if (d != 16) return d;
      return regs.empty() ? -1 : regs.front();
    };
    auto add = [&](int d, const std::vector<int>& s) {
      A9Instr x{op};
      x.dst = static_cast<int8_t>(d);
      for (size_t k = 0; k < s.size() && k < 3; ++k) x.src[k] = static_cast<int8_t>(s[k]);
      r.body.code.push_back(x);
    };
    if (multi) {
      // Load/store multiple moves two registers per cycle on the 64-bit load/store path: one
      // operation per register pair, each writing (loads) one of the registers.
      std::vector<int> regs;
      for (unsigned k = 0; k < in.detail->arm.op_count; ++k) {
        const cs_arm_op& o = in.detail->arm.operands[k];
        if (o.type == ARM_OP_REG) {
          const int id = reg_id(o.reg);
          if (id >= 0) regs.push_back(id);
        }
      }
      const bool writes_pc = std::any_of(wr, wr + nwr, [](uint16_t x) { return x == ARM_REG_PC; });
      const size_t ops = std::max<size_t>(1, (regs.size() + 1) / 2);
      for (size_t k = 0; k < ops; ++k) {
        if (op == A9Op::kLoad) add(k < regs.size() ? regs[std::min(regs.size() - 1, 2 * k + 1)] : -1, {13});
        else add(-1, src);
      }
      if (writes_pc) {
        A9Instr b{A9Op::kBranch};
        r.body.code.push_back(b);
      }
    } else {
      add(op == A9Op::kBranch || op == A9Op::kStore ? -1 : primary(dst), src);
    }
    if (i + 1 == n) branch_exit(in, wr, nwr, r);
  }
  r.instructions = static_cast<unsigned>(n);
  cs_free(insn, n);
  InstrMix mix;
  mix.run(r.body, 1);
  r.cycles = r.body.code.empty() ? 0.0 : cpi.cycles(mix);
  return r;
}

namespace {

constexpr uint32_t kGp0Base = 0x40000000, kGp0Size = 0x40000000;
constexpr uint32_t kUartBase = 0xE0000000, kUartSize = 0x2000;
constexpr uint32_t kSlcrBase = 0xF8000000, kSlcrSize = 0x1000;
constexpr uint32_t kMpcoreBase = 0xF8F00000, kMpcoreSize = 0x3000;  // SCU, GIC, timers, L2C
constexpr uint32_t kGicCpu = 0xF8F00100, kGtimer = 0xF8F00200, kGicDist = 0xF8F01000;
constexpr uint32_t kL2c = 0xF8F02000;  // PL310 registers
constexpr uint32_t kL2cSync = kL2c + 0x730, kL2cInvPa = kL2c + 0x770, kL2cCleanPa = kL2c + 0x7B0,
                   kL2cCleanInvPa = kL2c + 0x7F0;
constexpr unsigned kLine = 32, kLineShift = 5;  // L1 D and L2 line (Cortex-A9 TRM, PL310 TRM)
constexpr uint32_t kCpsrModeMask = 0x1F, kCpsrT = 0x20, kCpsrI = 0x80, kModeIrq = 0x12;

// IRQ_F2P line of a GIC id (61-68 -> 0-7, 84-91 -> 8-15), -1 for others.
int f2p_line(unsigned id) {
  if (id >= 61 && id <= 68) return int(id - 61);
  if (id >= 84 && id <= 91) return int(id - 84 + 8);
  return -1;
}

}  // namespace

struct A9Iss::Impl {
  IssParams p;
  CpiTable cpi;
  ElfImage img;
  SparseMemory& dram;
  Hal* hal = nullptr;
  uc_engine* uc = nullptr;
  Stats st;
  std::string uart, uart_line;

  double local = 0;  // cycles executed ahead of SystemC time
  double quantum = 0;  // p.quantum_cycles
  double cycles = 0;  // executed and memory-stall cycles up to SystemC time (st.cycles rounds)
  // Cycles the firmware declared as busy-waiting (ZVP_SIM_IDLE_BEGIN .. END), and where the
  // open span began (-1: none).
  double idle_cycles = 0, idle_from = -1;
  bool quantum_stop = false, exited = false;
  // SystemC time caught up inside a block (an MMIO or timer access): an interrupt that became
  // pending meanwhile is looked for at the next block, even when a polling loop's accesses
  // keep `local` below the quantum.
  bool synced = false;
  int exit_code = 0;
  std::string fault;

  struct Block {
    uint32_t size = 0;
    unsigned instructions = 0;
    double cycles = 0;
    unsigned by_class[kA9OpCount] = {};
    IssExit exit = IssExit::kNone;
    bool exit_conditional = false;
    uint32_t exit_pc = 0, end = 0;  // the branch's address, the block's fall-through address
    uint64_t runs = 0;              // executions not yet in the statistics (count_runs)
  };
  std::unordered_map<uint64_t, Block> blocks;
  // The blocks last looked up, by address (in front of the map; its elements do not move).
  // A slot holds one address (its block's address bits 12:1 are the slot's number) and what the
  // block hook needs of its block: the costed size (~0u: to be costed again at the next run),
  // the cycles, whether it ends with a branch to resolve.
  struct Recent {
    uint64_t addr = ~0ull;
    Block* b = nullptr;
    double cycles = 0;
    uint32_t size = ~0u;
    bool exit = false;
  };
  static constexpr size_t kRecentBlocks = 4096;
  Recent recent[kRecentBlocks];
  // The block of `addr` in `rc`, decoded and costed if it is new or its size changed.
  __attribute__((noinline)) void find_block(Recent& rc, uint64_t addr, uint32_t size) {
    if (rc.addr != addr) {
      rc.addr = addr;
      rc.b = &blocks[addr];
    }
    Block& b = *rc.b;
    if (b.size != size || (size && !b.instructions)) decode(b, addr, size);
    // A block of code that did not decode is decoded again at each run.
    rc.size = b.size == size && (!size || b.instructions) ? size : ~0u;
    rc.cycles = b.cycles;
    rc.exit = b.exit != IssExit::kNone;
  }
  // The runs of `b` into the statistics: blocks, instructions, instructions by class.
  void count_runs(Block& b) {
    st.blocks_executed += b.runs;
    st.instructions += b.runs * b.instructions;
    for (int k = 0; k < kA9OpCount; ++k) st.by_class[k] += b.runs * b.by_class[k];
    b.runs = 0;
  }
  void count_all_runs() {
    for (auto& b : blocks) count_runs(b.second);
  }
  const Block* pending = nullptr;  // the last block, ending with a branch to resolve

  // Timing-only caches and the branch predictor.
  CacheTags l1, l2;
  A9BranchPredictor bp;
  A9Prefetcher pf;
  // Lines a prefetch is bringing (by line number): into L1 by the L1 prefetcher or into L2
  // only by the PL310; from the DDR (done when the posted transfer is) or from L2 (at `ready`,
  // in CPU cycles). Dropped once a load found them, or when long past.
  struct Arriving {
    bool l1 = false, ddr = false;
    double ready = 0;  // L2: when the line is in L1; DDR: when the read was posted
  };
  LineTable<Arriving> arriving;
  std::vector<uint32_t> pf_lines;
  // Tag look-ups the prefetches made (the statistics count the program's accesses only).
  uint64_t l1_pf_allocs = 0, l2_pf_hits = 0, l2_pf_misses = 0;
  // Lines hit in L1 lately (besides last_line) whose next access is a plain L1 hit, one per
  // slot of a direct-mapped table (line number & (kHitSlots - 1)): each is in L1 (dirty if the
  // entry's low bit is set) and no prefetch is bringing it. An entry is line << 1 | dirty, ~0u
  // none. Its eviction, invalidation or clean, or a prefetch of it, drops it (forget); another
  // line of its slot replaces it.
  static constexpr uint32_t kHitSlots = 1024;
  uint32_t recent_hits[kHitSlots];
  void remember(uint32_t ln, bool write) {
    uint32_t& e = recent_hits[ln & (kHitSlots - 1)];
    e = (e >> 1) == ln ? e | uint32_t(write) : ln << 1 | uint32_t(write);
  }
  void forget(uint32_t ln) {
    uint32_t& e = recent_hits[ln & (kHitSlots - 1)];
    if ((e >> 1) == ln) e = ~0u;
  }
  // True when the access is a plain L1 hit by what recent_hits knows.
  bool recent_hit(uint32_t ln, bool write) const {
    const uint32_t e = recent_hits[ln & (kHitSlots - 1)];
    return (e >> 1) == ln && ((e & 1u) || !write);
  }
  void evicted(const CacheTags::Access& r) {
    if (r.evicted) forget(r.victim >> kLineShift);
  }
  uint32_t code_lo = 0, code_hi = 0;  // the program's code (on_store)
  uint8_t* store_base = nullptr;      // the DRAM's bytes and their number (on_store)
  uint64_t store_size = 0;
  // The bytes of an unaligned store still to be offered again one by one, the next one's address.
  unsigned store_again = 0;
  uint64_t store_again_at = 0;
  uint32_t last_line = ~0u;  // the line of the last access (it is in L1) ...
  bool last_dirty = false;   // ... and whether that access wrote it
  uint64_t last_hits = 0;    // accesses to that line, not looked up again
  double period_s = 0;
  std::optional<FastTime> ft;  // made when the run starts (the time resolution is fixed by then)

  // GIC state.
  bool dist_en = false, cpu_en = false;
  uint32_t enabled[3] = {0, 0, 0};
  uint8_t prio[96] = {};
  uint32_t pmr = 0;
  int active = -1;
  std::map<uint32_t, uint32_t> regs;  // other PS peripheral registers, as written

  // Simulator-control device (sim_ctrl.h).
  uint32_t ctrl_arg[4] = {};
  uint64_t ctrl_ret = 0;
  std::map<unsigned, std::vector<uint8_t>> inputs;
  std::map<unsigned, std::vector<std::vector<uint8_t>>> outputs;
  const std::vector<std::vector<uint8_t>> no_output;
  std::function<void(const std::string&)> on_progress;
  std::function<void(int)> on_mark;
  std::string error;

  Impl(const IssParams& pp, const CpiTable& c, ElfImage i, SparseMemory& d)
      : p(pp), cpi(c), img(std::move(i)), dram(d), l1(pp.l1d_kb * 1024, pp.l1d_ways, kLine),
        l2(pp.l2_kb * 1024, pp.l2_ways, kLine), bp(pp.bp), pf(pp.prefetch) {
    quantum = p.quantum_cycles;
    std::fill(std::begin(recent_hits), std::end(recent_hits), ~0u);
  }

  sc_core::sc_time ahead() const { return ft->sec(local * period_s); }
  // The L2's line transfers on the DDR port: posted `local` cycles ahead (SystemC time is
  // behind the CPU's), a fill after bringing SystemC time to the CPU's.
  void post_line(uint32_t addr, bool write) {
    (write ? st.ddr_write_bytes : st.ddr_read_bytes) += kLine;
    const sc_core::sc_time w =
        hal->l2_post(addr, write, write ? p.line_buffers : p.linefills, ahead());
    if (w == sc_core::SC_ZERO_TIME) return;
    // Every buffer was busy: SystemC time caught up with the CPU's and the CPU waited on.
    const double waited = ft->seconds(w) / period_s;
    st.mem_stall_cycles += std::max(0.0, waited - local);
    cycles += std::max(waited, local);
    st.cycles = static_cast<uint64_t>(cycles + 0.5);
    local = 0;
  }
  void fill_line(uint32_t addr) {
    st.ddr_read_bytes += kLine;
    sync();
    const sc_core::sc_time t0 = sc_core::sc_time_stamp();
    hal->l2_fill(addr);
    const double stall = ft->seconds(sc_core::sc_time_stamp() - t0) / period_s;
    st.mem_stall_cycles += stall;
    cycles += stall;
    st.cycles = static_cast<uint64_t>(cycles + 0.5);
  }
  // An L1 victim (or a line the L1 cleaned) into the L2: a full-line write, no fill.
  void to_l2(uint32_t line_addr) {
    if (!p.l2) return post_line(line_addr, true);
    const CacheTags::Access r = l2.access(line_addr, true);
    if (r.writeback) post_line(r.victim, true);
  }
  // A load found line `ln` arriving: it waits for the rest of the transfer.
  void await(uint32_t ln, bool load) {
    Arriving* it = arriving.find(ln);
    if (!it) return;
    const Arriving x = *it;
    arriving.erase(it);
    if (!load) return;  // a store goes into the store buffer
    ++st.prefetch_hits;
    if (x.ddr) {
      if (hal->l2_busy(uint64_t(ln) << kLineShift, ahead())) {
        sync();
        const sc_core::sc_time t0 = sc_core::sc_time_stamp();
        hal->l2_wait(uint64_t(ln) << kLineShift);
        const double stall = ft->seconds(sc_core::sc_time_stamp() - t0) / period_s;
        st.mem_stall_cycles += stall;
        cycles += stall;
        st.cycles = static_cast<uint64_t>(cycles + 0.5);
      }
    } else if (x.ready > cycles + local) {
      st.mem_stall_cycles += x.ready - (cycles + local);
      local = x.ready - cycles;
    }
    if (x.l1 && p.l1_prefetch) pf.used(ln << kLineShift, pf_lines);
  }
  // A prefetch read of `line` from the DDR (false: no line buffer free, dropped).
  bool prefetch_read(uint32_t line, bool into_l1) {
    if (!hal->l2_try_post(line, p.linefills, ahead())) {
      ++st.prefetches_dropped;
      return false;
    }
    st.ddr_read_bytes += kLine;
    forget(line >> kLineShift);
    arriving.put(line >> kLineShift, Arriving{into_l1, true, cycles + local});
    return true;
  }
  // The PL310's data prefetch on a read request for `line`: the next line plus the offset,
  // within the 4 KB page, into L2 if it is not there.
  void l2_prefetch(uint32_t line) {
    if (!p.l2 || !p.l2_prefetch) return;
    const uint32_t next = line + (p.l2_prefetch_offset + 1) * kLine;
    if ((next ^ line) & ~0xFFFu || next >= dram.size() || l2.contains(next)) return;
    const CacheTags::Access r = l2.access(next, false);
    ++l2_pf_misses;
    if (r.writeback) post_line(r.victim, true);
    if (prefetch_read(next, false)) ++st.l2_prefetches;
    else l2.invalidate(next);
  }
  // The L1 prefetcher's lines (pf_lines): each allocated in L1 and read through L2.
  void l1_prefetches() {
    for (size_t k = 0; k < pf_lines.size(); ++k) {
      const uint32_t line = pf_lines[k];
      if (line >= dram.size() || l1.contains(line)) continue;
      const CacheTags::Access r = l1.access(line, false);
      evicted(r);
      ++l1_pf_allocs;
      if (r.writeback) to_l2(r.victim);
      ++st.l1_prefetches;
      if (Arriving* was = arriving.find(line >> kLineShift)) {  // the PL310 is already bringing it
        was->l1 = true;
        continue;
      }
      if (p.l2) {
        const CacheTags::Access r2 = l2.access(line, false);
        ++(r2.hit ? l2_pf_hits : l2_pf_misses);
        if (r2.writeback) post_line(r2.victim, true);
        l2_prefetch(line);
        if (r2.hit) {
          forget(line >> kLineShift);
          arriving.put(line >> kLineShift, Arriving{true, false, cycles + local + p.l2_hit_cycles});
          continue;
        }
      }
      if (!prefetch_read(line, true)) {
        forget(line >> kLineShift);
        l1.invalidate(line);
        if (p.l2) l2.invalidate(line);
        --st.l1_prefetches;
      }
    }
    pf_lines.clear();
    // Lines no load asked for: forgotten once long past (a line transfer takes far less).
    if (arriving.size() > 1024) {
      const double old = cycles + local - 1e6;
      arriving.erase_if([old](uint32_t, const Arriving& a) { return a.ready < old; });
    }
  }
  // One load or store to the DDR range.
  void data_access(uint32_t a, bool write) {
    const uint32_t ln = a >> kLineShift;
    if (ln == last_line && (last_dirty || !write)) {
      ++last_hits;
      return;
    }
    last_line = ln;
    last_dirty = write;
    if (recent_hit(ln, write)) {  // what the look-up would do
      ++last_hits;
      return;
    }
    look_up(a, write);
  }
  // An access data_access could not answer from the last line or the recent hits (last_line
  // and last_dirty are the access's already).
  __attribute__((noinline)) void look_up(uint32_t a, bool write) {
    const uint32_t ln = a >> kLineShift;
    const CacheTags::Access r = l1.access(a, write);
    if (r.hit) {
      if (!arriving.empty()) await(ln, !write);
      remember(ln, write);
      if (!pf_lines.empty()) l1_prefetches();
      return;
    }
    evicted(r);
    if (r.writeback) to_l2(r.victim);
    if (!write && p.l1_prefetch) pf.miss(a, pf_lines);
    const uint32_t line = ln << kLineShift;
    if (p.l2) {
      const CacheTags::Access r2 = l2.access(line, false);
      if (r2.writeback) post_line(r2.victim, true);
      if (!write) {
        local += p.l2_hit_cycles;
        st.mem_stall_cycles += p.l2_hit_cycles;
      }
      if (r2.hit) {
        if (!arriving.empty()) await(ln, !write);
        l2_prefetch(line);
        if (!pf_lines.empty()) l1_prefetches();
        return;
      }
    }
    // A store: the store buffer goes on, the line comes meanwhile.
    if (write) post_line(line, false);
    else fill_line(line);
    l2_prefetch(line);
    if (!pf_lines.empty()) l1_prefetches();
  }
  // PL310 maintenance by PA, applied to the L1 line as well (the BSP does the CP15 operation on
  // the same line beside it).
  void l2_maintenance(uint32_t a, uint32_t pa) {
    last_line = ~0u;
    const uint32_t line = pa & ~(kLine - 1);
    if (a != kL2cSync) forget(line >> kLineShift);  // invalidated or cleaned in L1
    if (a == kL2cSync) {
      sync();
      hal->l2_drain();
    } else if (a == kL2cInvPa) {
      l1.invalidate(line);
      l2.invalidate(line);
    } else if (a == kL2cCleanPa || a == kL2cCleanInvPa) {
      const bool inv = a == kL2cCleanInvPa;
      if (inv ? l1.invalidate(line) : l1.clean(line)) {
        l1.writebacks += inv;  // clean() counted its own
        to_l2(line);
      }
      if (p.l2 && (inv ? l2.invalidate(line) : l2.clean(line))) {
        l2.writebacks += inv;
        post_line(line, true);
      }
    }
  }

  // Resolves the branch that ended the last block: `next` is where execution went on.
  __attribute__((noinline)) void resolve_branch(uint32_t next) {
    const Block& b = *pending;
    pending = nullptr;
    const bool taken = !b.exit_conditional || next != b.end;
    bool ok = true;
    if (b.exit_conditional) {
      ++st.cond_branches;
      ok = bp.conditional(b.exit_pc, taken);
    }
    switch (b.exit) {
      case IssExit::kCall:
        if (taken) bp.call(b.end);
        break;
      case IssExit::kIndirectCall:
        if (taken) {
          ++st.indirect_branches;
          ok = bp.indirect(b.exit_pc, next) && ok;
          bp.call(b.end);
        }
        break;
      case IssExit::kIndirect:
        if (taken) {
          ++st.indirect_branches;
          ok = bp.indirect(b.exit_pc, next) && ok;
        }
        break;
      case IssExit::kReturn:
        if (taken) {
          ++st.indirect_branches;
          ok = bp.ret(next) && ok;
        }
        break;
      default: break;
    }
    if (!ok) {
      ++st.mispredictions;
      local += cpi.a9.mispredict_penalty;
    }
  }

  void sync() {
    if (local > 0) {
      cycles += local;
      st.cycles = static_cast<uint64_t>(cycles + 0.5);
      hal->wait_cycles(local);
      synced = true;
    }
    local = 0;
  }

  bool id_enabled(unsigned id) const { return id < 96 && ((enabled[id / 32] >> (id % 32)) & 1u); }
  int highest_pending() const {
    if (!dist_en || !cpu_en || active >= 0) return -1;
    int best = -1;
    for (unsigned id = 61; id <= 91; ++id) {
      const int f = f2p_line(id);
      if (f < 0 || !id_enabled(id) || prio[id] >= pmr || !hal->irq_pending(unsigned(f))) continue;
      if (best < 0 || prio[id] < prio[best]) best = int(id);
    }
    return best;
  }
  uint16_t wake_mask() const {
    uint16_t m = 0;
    for (unsigned id = 61; id <= 91; ++id)
      if (f2p_line(id) >= 0 && id_enabled(id)) m |= uint16_t(1u << f2p_line(id));
    return m;
  }

  uint64_t ppi_read(uint32_t a, unsigned size) {
    ++st.ppi_accesses;
    local += p.ppi_access_cycles;
    if (a >= kGtimer && a < kGtimer + 0x20) {
      // The global timer is the PS's own: it is read at the CPU's local time, without a
      // synchronisation (a busy-wait on it would otherwise hand control to the PL every few
      // instructions).
      const uint64_t t = hal->time_ticks_after(local);
      if (a == kGtimer) return static_cast<uint32_t>(t);
      if (a == kGtimer + 4) return static_cast<uint32_t>(t >> 32);
      if (a == kGtimer + 8) return 1;  // enabled
      return 0;
    }
    if (a == kGicCpu + 0x0C) {  // ICCIAR: acknowledge
      sync();
      const int id = highest_pending();
      if (id < 0) return 1023;
      active = id;
      return uint32_t(id);
    }
    if (a == kGicCpu + 0x18) {  // ICCHPIR
      sync();
      const int id = highest_pending();
      return id < 0 ? 1023 : uint32_t(id);
    }
    if (a == kGicCpu) return cpu_en;
    if (a == kGicCpu + 4) return pmr;
    if (a == kGicDist) return dist_en;
    if (a >= kGicDist + 0x100 && a < kGicDist + 0x10C) return enabled[(a - kGicDist - 0x100) / 4];
    if (a >= kGicDist + 0x400 && a < kGicDist + 0x400 + 96) {
      uint32_t v = 0;
      for (unsigned k = 0; k < size; ++k) v |= uint32_t(prio[a - kGicDist - 0x400 + k]) << (8 * k);
      return v;
    }
    if ((a & ~0xFFFu) == kUartBase || (a & ~0xFFFu) == kUartBase + 0x1000) {
      if ((a & 0xFFF) == 0x2C) return 0x08;  // channel status: TX FIFO empty, never full
      return 0;
    }
    auto it = regs.find(a);
    return it == regs.end() ? 0 : it->second;
  }

  void ppi_write(uint32_t a, unsigned size, uint64_t v) {
    ++st.ppi_accesses;
    local += p.ppi_access_cycles;
    const uint32_t w = static_cast<uint32_t>(v);
    if (a == kGicCpu) cpu_en = w & 1u;
    else if (a == kGicCpu + 4) pmr = w & 0xFF;
    else if (a == kGicCpu + 0x10) {  // ICCEOIR
      if (int(w & 0x3FF) == active) active = -1;
    } else if (a == kGicDist) dist_en = w & 1u;
    else if (a >= kGicDist + 0x100 && a < kGicDist + 0x10C) enabled[(a - kGicDist - 0x100) / 4] |= w;
    else if (a >= kGicDist + 0x180 && a < kGicDist + 0x18C) enabled[(a - kGicDist - 0x180) / 4] &= ~w;
    else if (a >= kGicDist + 0x400 && a < kGicDist + 0x400 + 96) {
      for (unsigned k = 0; k < size && a - kGicDist - 0x400 + k < 96; ++k)
        prio[a - kGicDist - 0x400 + k] = uint8_t(w >> (8 * k));
    } else if (((a & ~0xFFFu) == kUartBase || (a & ~0xFFFu) == kUartBase + 0x1000) && (a & 0xFFF) == 0x30) {
      const char c = static_cast<char>(w & 0xFF);
      uart += c;
      if (c == '\n') {
        std::fprintf(stderr, "uart: %s", uart_line.c_str());
        std::fputc('\n', stderr);
        uart_line.clear();
      } else if (c != '\r') {
        uart_line += c;
      }
    } else {
      if (p.caches && (a == kL2cSync || a == kL2cInvPa || a == kL2cCleanPa || a == kL2cCleanInvPa))
        l2_maintenance(a, w);
      regs[a] = w;
    }
  }

  std::string program_string(uint32_t addr, uint32_t len) {
    std::string t(std::min<uint32_t>(len, 4096), '\0');
    if (!t.empty() && uc_mem_read(uc, addr, &t[0], t.size()) != UC_ERR_OK) return "?";
    return t;
  }
  bool in_dram(uint64_t a, uint64_t len) const { return dram.contains(a, len) && a + len <= kGp0Base; }

  // A command of the simulator-control device: no CPU or bus time, at the CPU's time.
  void ctrl_command(uint32_t cmd) {
    sync();
    const uint32_t* a = ctrl_arg;
    ctrl_ret = 0;
    switch (cmd) {
      case ZVP_SIM_COPY:
        if (!in_dram(a[0], a[2]) || !in_dram(a[1], a[2])) {
          fault = "simulator-control copy of " + std::to_string(a[2]) + " bytes from " + hex32(a[1]) + " to " +
                  hex32(a[0]) + " leaves the DRAM";
          uc_emu_stop(uc);
          return;
        }
        std::memmove(dram.data() + a[0], dram.data() + a[1], a[2]);
        break;
      case ZVP_SIM_NOW_FS:
        ctrl_ret = sc_core::sc_time_stamp().value() *
                   static_cast<uint64_t>(sc_core::sc_get_time_resolution().to_seconds() * 1e15 + 0.5);
        break;
      case ZVP_SIM_PHASE_BEGIN: hal->phase_begin(program_string(a[0], a[1])); break;
      case ZVP_SIM_PHASE_END: hal->phase_end(); break;
      case ZVP_SIM_IDLE_BEGIN:
        if (idle_from < 0) idle_from = cycles + local;
        break;
      case ZVP_SIM_IDLE_END:
        if (idle_from >= 0) idle_cycles += cycles + local - idle_from;
        idle_from = -1;
        break;
      case ZVP_SIM_PROGRESS: if (on_progress) on_progress(program_string(a[0], a[1])); break;
      case ZVP_SIM_MARK: if (on_mark) on_mark(int(a[0])); break;
      case ZVP_SIM_INPUT_SIZE: {
        auto it = inputs.find(a[0]);
        ctrl_ret = it == inputs.end() ? 0xFFFFFFFFu : it->second.size();
        break;
      }
      case ZVP_SIM_INPUT_READ: {
        auto it = inputs.find(a[0]);
        const uint32_t n = it == inputs.end() ? 0 : uint32_t(std::min<uint64_t>(a[2], it->second.size()));
        if (n && !in_dram(a[1], n)) {
          fault = "simulator-control input " + std::to_string(a[0]) + " read to " + hex32(a[1]) + " leaves the DRAM";
          uc_emu_stop(uc);
          return;
        }
        if (n) std::memcpy(dram.data() + a[1], it->second.data(), n);
        ctrl_ret = n;
        break;
      }
      case ZVP_SIM_ERROR: error = program_string(a[0], a[1]); break;
      case ZVP_SIM_OUTPUT:
        if (!in_dram(a[1], a[2])) {
          fault = "simulator-control output " + std::to_string(a[0]) + " from " + hex32(a[1]) + " leaves the DRAM";
          uc_emu_stop(uc);
          return;
        }
        outputs[a[0]].emplace_back(dram.data() + a[1], dram.data() + a[1] + a[2]);
        break;
      default:
        fault = "simulator-control command " + std::to_string(cmd) + " at pc " + hex32(reg(UC_ARM_REG_PC)) +
                " (accepted: 1-12 of sim_ctrl.h)";
        uc_emu_stop(uc);
    }
  }
  uint64_t ctrl_read(uint32_t off) {
    if (off == ZVP_SIM_CTRL_RET) return uint32_t(ctrl_ret);
    if (off == ZVP_SIM_CTRL_RET_HI) return uint32_t(ctrl_ret >> 32);
    if (off < ZVP_SIM_CTRL_CMD) return ctrl_arg[off / 4];
    return 0;
  }
  void ctrl_write(uint32_t off, uint64_t v) {
    if (off < ZVP_SIM_CTRL_CMD) ctrl_arg[off / 4] = uint32_t(v);
    else if (off == ZVP_SIM_CTRL_CMD) ctrl_command(uint32_t(v));
  }
  static uint64_t ctrl_rd(uc_engine*, uint64_t off, unsigned, void* u) {
    return static_cast<Impl*>(u)->ctrl_read(uint32_t(off));
  }
  static void ctrl_wr(uc_engine*, uint64_t off, unsigned, uint64_t v, void* u) {
    static_cast<Impl*>(u)->ctrl_write(uint32_t(off), v);
  }

  uint64_t gp_read(uint32_t a, unsigned size) {
    sync();
    ++st.gp_accesses;
    switch (size) {
      case 1: return hal->in8(a);
      case 2: return hal->in16(a);
      case 8: return hal->in64(a);
      default: return hal->in32(a);
    }
  }
  void gp_write(uint32_t a, unsigned size, uint64_t v) {
    sync();
    ++st.gp_accesses;
    switch (size) {
      case 1: hal->out8(a, uint8_t(v)); break;
      case 2: hal->out16(a, uint16_t(v)); break;
      case 8: hal->out64(a, v); break;
      default: hal->out32(a, uint32_t(v)); break;
    }
  }

  uint32_t reg(int r) {
    uint32_t v = 0;
    uc_reg_read(uc, r, &v);
    return v;
  }
  void set_reg(int r, uint32_t v) { uc_reg_write(uc, r, &v); }

  uint32_t vbar() {
    for (uint32_t sec : {1u, 0u}) {
      uc_arm_cp_reg cp{};
      cp.cp = 15, cp.is64 = 0, cp.sec = sec, cp.crn = 12, cp.crm = 0, cp.opc1 = 0, cp.opc2 = 0;
      if (uc_reg_read(uc, UC_ARM_REG_CP_REG, &cp) == UC_ERR_OK && cp.val) return static_cast<uint32_t>(cp.val);
    }
    return img.has("_vector_table") ? img.symbol("_vector_table") : 0;
  }

  // IRQ exception entry (ARM ARM B1.8.10): IRQ mode, SPSR_irq = CPSR, LR_irq = return + 4,
  // IRQs masked, ARM state, PC = VBAR + 0x18.
  void enter_irq() {
    const uint32_t cpsr = reg(UC_ARM_REG_CPSR), pc = reg(UC_ARM_REG_PC);
    const uint32_t irq_cpsr = (cpsr & ~(kCpsrModeMask | kCpsrT | 0x0600FC00u)) | kModeIrq | kCpsrI;
    set_reg(UC_ARM_REG_CPSR, irq_cpsr);
    set_reg(UC_ARM_REG_SPSR, cpsr);
    set_reg(UC_ARM_REG_LR, pc + 4);
    set_reg(UC_ARM_REG_PC, vbar() + 0x18);
    pending = nullptr;  // the exception, not the last branch, decides where execution goes on
    local += p.irq_entry_cycles;
    ++st.irqs_taken;
  }

  bool at_wfi() {
    const uint32_t pc = reg(UC_ARM_REG_PC);
    const bool thumb = reg(UC_ARM_REG_CPSR) & kCpsrT;
    uint8_t b[4] = {};
    if (thumb) {
      if (uc_mem_read(uc, pc - 2, b, 2) == UC_ERR_OK && b[0] == 0x30 && b[1] == 0xBF) return true;
      if (uc_mem_read(uc, pc - 4, b, 4) == UC_ERR_OK && b[0] == 0xAF && b[1] == 0xF3 && b[2] == 0x03 &&
          b[3] == 0x80)
        return true;
      return false;
    }
    if (uc_mem_read(uc, pc - 4, b, 4) != UC_ERR_OK) return false;
    const uint32_t w = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    return (w & 0x0FFFFFFFu) == 0x0320F003u;
  }

  // Callbacks.
  static void on_block(uc_engine* uc, uint64_t addr, uint32_t size, void* u) {
    Impl& s = *static_cast<Impl*>(u);
    if (const Block* pb = s.pending) {
      if (pb->exit == IssExit::kDirect && pb->exit_conditional) {  // resolve_branch's common case
        s.pending = nullptr;
        ++s.st.cond_branches;
        if (!s.bp.conditional(pb->exit_pc, uint32_t(addr) != pb->end)) {
          ++s.st.mispredictions;
          s.local += s.cpi.a9.mispredict_penalty;
        }
      } else {
        s.resolve_branch(uint32_t(addr));
      }
    }
    if ((s.local >= s.quantum || s.synced) && s.catch_up()) {
      uc_emu_stop(uc);
      return;
    }
    Recent& rc = s.recent[(addr >> 1) & (kRecentBlocks - 1)];
    if (rc.addr != addr || rc.size != size) s.find_block(rc, addr, size);
    if (rc.exit) s.pending = rc.b;
    s.local += rc.cycles;
    ++rc.b->runs;
  }
  // SystemC time catches up with the CPU's; true when a pending interrupt is to be taken before
  // the block whose hook runs (stopped there, the block has not run).
  __attribute__((noinline)) bool catch_up() {
    sync();
    synced = false;
    if (!(reg(UC_ARM_REG_CPSR) & kCpsrI) && highest_pending() >= 0) {
      quantum_stop = true;
      return true;
    }
    return false;
  }
  // Decodes and costs the block of `size` bytes at `addr` into `b` (its first run, or its code
  // changed size).
  __attribute__((noinline)) void decode(Block& b, uint64_t addr, uint32_t size) {
    Impl& s = *this;
    s.count_runs(b);
    std::vector<uint8_t> code(size);
    b.size = size;
    b.instructions = 0;
    b.cycles = 0;
    for (unsigned& k : b.by_class) k = 0;
    if (size && uc_mem_read(uc, addr, code.data(), size) == UC_ERR_OK) {
      const bool thumb = s.reg(UC_ARM_REG_CPSR) & kCpsrT;
      if (s.p.block_timing || s.p.branch_prediction) {
        const IssBlockCost c = iss_block_cost(code.data(), size, uint32_t(addr), thumb, s.cpi);
        b.instructions = c.instructions;
        b.cycles = s.p.block_timing ? c.cycles : c.instructions * s.p.cycles_per_instruction;
        for (int k = 0; k < kA9OpCount; ++k) b.by_class[k] = c.by_class[k];
        b.exit = s.p.branch_prediction ? c.exit : IssExit::kNone;
        b.exit_conditional = c.exit_conditional;
        b.exit_pc = c.exit_pc;
        b.end = uint32_t(addr) + size;
      } else {
        b.instructions = thumb ? 0 : size / 4;
        if (thumb) {  // 16- or 32-bit encodings
          for (uint32_t k = 0; k + 1 < size; ++b.instructions) {
            const uint16_t hw = uint16_t(code[k] | code[k + 1] << 8);
            k += ((hw >> 11) >= 0x1D) ? 4 : 2;
          }
        }
        b.cycles = b.instructions * s.p.cycles_per_instruction;
      }
      ++s.st.blocks_decoded;
    }
  }

  static void on_intr(uc_engine* uc, uint32_t intno, void* u) {
    Impl& s = *static_cast<Impl*>(u);
    const uint32_t pc = s.reg(UC_ARM_REG_PC);
    if (intno == 2) {  // SVC: semihosting
      const uint32_t op = s.reg(UC_ARM_REG_R0), arg = s.reg(UC_ARM_REG_R1);
      if (op == 0x18) {  // SYS_EXIT
        s.exit_code = arg == 0x20026 ? 0 : 1;
        s.exited = true;
      } else if (op == 0x20) {  // SYS_EXIT_EXTENDED
        uint32_t blk[2] = {0, 1};
        uc_mem_read(uc, arg, blk, sizeof blk);
        s.exit_code = blk[0] == 0x20026 ? int(blk[1]) : 1;
        s.exited = true;
      } else {
        s.fault = "SVC with r0 = " + hex32(op) + " at pc " + hex32(pc) +
                  " (accepted: semihosting SYS_EXIT 0x18, SYS_EXIT_EXTENDED 0x20)";
      }
    } else {
      static const char* const names[] = {"", "undefined instruction", "SVC", "prefetch abort",
                                          "data abort", "IRQ", "FIQ", "breakpoint"};
      s.fault = std::string(intno < 8 ? names[intno] : "exception") + " (exception " +
                std::to_string(intno) + ") near pc " + hex32(pc);
    }
    uc_emu_stop(uc);
  }

  // A load from the DRAM (the stores' accesses are on_store's).
  static void on_mem(uc_engine*, uc_mem_type, uint64_t addr, int, int64_t, void* u) {
    static_cast<Impl*>(u)->data_access(uint32_t(addr), false);
  }

  // A store to the DRAM (mapped read-only, open): its access to the data caches, then its
  // bytes. An unaligned one is offered again byte by byte after that (unicorn's write hook,
  // which the access would take otherwise, sees the store once), each byte with its own value:
  // the same bytes again, no access. Translated code of the bytes a store into the program's
  // code changed is dropped (the block that stored goes on as translated, as a core goes on
  // with what it fetched until an ISB).
  static bool on_store(uc_engine* uc, uc_mem_type, uint64_t addr, int size, int64_t value, void* u) {
    Impl& s = *static_cast<Impl*>(u);
    if (s.store_again && size == 1 && addr == s.store_again_at) {
      --s.store_again;
      ++s.store_again_at;
    } else {
      s.store_again = 0;
      if (s.p.caches) s.data_access(uint32_t(addr), true);
      if (size > 1 && (addr & uint64_t(size - 1))) s.store_again = unsigned(size), s.store_again_at = addr;
    }
    const uint64_t v = static_cast<uint64_t>(value);
    if (size < 1 || size > 8 || addr >= s.store_size || uint64_t(size) > s.store_size - addr) return false;
    uint8_t* const d = s.store_base + addr;
    switch (size) {  // little-endian host and guest
      case 1: *d = uint8_t(v); break;
      case 2: std::memcpy(d, &v, 2); break;
      case 4: std::memcpy(d, &v, 4); break;
      case 8: std::memcpy(d, &v, 8); break;
      default: std::memcpy(d, &v, size_t(size)); break;
    }
    if (addr < s.code_hi && addr + uint64_t(size) > s.code_lo)
      uc_ctl_remove_cache(uc, uint64_t(addr), uint64_t(addr + uint64_t(size)));
    return true;
  }
  static bool on_unmapped(uc_engine*, uc_mem_type, uint64_t addr, int, int64_t, void* u) {
    Impl& s = *static_cast<Impl*>(u);
    s.fault = "access to the unmapped address " + hex32(addr) + " (pc " + hex32(s.reg(UC_ARM_REG_PC)) + ")";
    return false;
  }

  static uint64_t gp_rd(uc_engine*, uint64_t off, unsigned size, void* u) {
    return static_cast<Impl*>(u)->gp_read(uint32_t(kGp0Base + off), size);
  }
  static void gp_wr(uc_engine*, uint64_t off, unsigned size, uint64_t v, void* u) {
    static_cast<Impl*>(u)->gp_write(uint32_t(kGp0Base + off), size, v);
  }
  template <uint32_t Base>
  static uint64_t ppi_rd(uc_engine*, uint64_t off, unsigned size, void* u) {
    return static_cast<Impl*>(u)->ppi_read(uint32_t(Base + off), size);
  }
  template <uint32_t Base>
  static void ppi_wr(uc_engine*, uint64_t off, unsigned size, uint64_t v, void* u) {
    static_cast<Impl*>(u)->ppi_write(uint32_t(Base + off), size, v);
  }

  void check(uc_err e, const char* what) {
    if (e != UC_ERR_OK) throw std::runtime_error(std::string("ISS: ") + what + ": " + uc_strerror(e));
  }

  void open() {
    check(uc_open(UC_ARCH_ARM, UC_MODE_ARM, &uc), "uc_open");
    check(uc_ctl_set_cpu_model(uc, UC_CPU_ARM_CORTEX_A9), "CPU model Cortex-A9");
    // The DDR: the store's own bytes (one contiguous host range), so the CPU and the PL
    // masters see the same memory.
    const uint64_t dram_bytes = std::min<uint64_t>(dram.size(), kGp0Base) & ~uint64_t(0xFFF);
    // Mapped read-only, the stores done by on_store: unicorn then discards each store instead of
    // looking for translated code to invalidate (notdirty_write, on every store to RAM);
    // on_store invalidates the translations of what a store into the program's code changed.
    if (dram_bytes) {
      store_base = dram.data();
      store_size = dram.size();
      check(uc_mem_map_ptr(uc, 0, dram_bytes, UC_PROT_ALL, store_base), "DRAM");
      check(uc_mem_protect(uc, 0, dram_bytes, UC_PROT_READ | UC_PROT_EXEC), "DRAM stores");
      uc_hook h;
      check(uc_hook_add(uc, &h, UC_HOOK_MEM_WRITE_PROT, reinterpret_cast<void*>(on_store), this, 0, dram_bytes - 1),
            "DRAM store hook");
      code_lo = img.code_begin, code_hi = img.code_end;
      if (code_lo >= code_hi)  // no section headers: the loadable segments
        for (const auto& sg : img.segments) {
          if (code_lo >= code_hi) code_lo = sg.addr, code_hi = sg.addr;
          code_lo = std::min(code_lo, sg.addr);
          code_hi = std::max(code_hi, sg.addr + sg.mem_size);
        }
    }
    check(uc_mmio_map(uc, kGp0Base, kGp0Size, gp_rd, this, gp_wr, this), "M_AXI_GP0 window");
    check(uc_mmio_map(uc, kUartBase, kUartSize, ppi_rd<kUartBase>, this, ppi_wr<kUartBase>, this), "UART");
    check(uc_mmio_map(uc, kSlcrBase, kSlcrSize, ppi_rd<kSlcrBase>, this, ppi_wr<kSlcrBase>, this), "SLCR");
    check(uc_mmio_map(uc, kMpcoreBase, kMpcoreSize, ppi_rd<kMpcoreBase>, this, ppi_wr<kMpcoreBase>, this),
          "private peripherals");
    check(uc_mmio_map(uc, ZVP_SIM_CTRL_BASE, ZVP_SIM_CTRL_SIZE, ctrl_rd, this, ctrl_wr, this), "simulator control");
    uc_hook h;
    check(uc_hook_add(uc, &h, UC_HOOK_BLOCK, reinterpret_cast<void*>(on_block), this, 1, 0), "block hook");
    check(uc_hook_add(uc, &h, UC_HOOK_INTR, reinterpret_cast<void*>(on_intr), this, 1, 0), "exception hook");
    if (p.caches && dram_bytes)
      check(uc_hook_add(uc, &h, UC_HOOK_MEM_READ, reinterpret_cast<void*>(on_mem), this, 0,
                        dram_bytes - 1),
            "data cache hook");
    check(uc_hook_add(uc, &h, UC_HOOK_MEM_UNMAPPED, reinterpret_cast<void*>(on_unmapped), this, 1, 0),
          "memory hook");
    // Reset state: supervisor mode, IRQ and FIQ masked, ARM state.
    set_reg(UC_ARM_REG_CPSR, 0x1D3);
  }
};

A9Iss::A9Iss(const IssParams& p, const CpiTable& cpi, ElfImage image, SparseMemory& dram)
    : impl_(new Impl(p, cpi, std::move(image), dram)) {
  for (const auto& s : impl_->img.segments)
    if (!dram.contains(s.addr, s.mem_size))
      throw std::runtime_error("the program's segment at " + hex32(s.addr) + " (" + std::to_string(s.mem_size) +
                               " bytes) is outside the DRAM");
}

A9Iss::~A9Iss() {
  if (impl_ && impl_->uc) uc_close(impl_->uc);
}

const ElfImage& A9Iss::image() const { return impl_->img; }
const A9Iss::Stats& A9Iss::stats() const {
  Impl& s = *impl_;
  s.count_all_runs();
  s.st.l1_hits = s.l1.hits + s.last_hits;
  s.st.l1_misses = s.l1.misses - s.l1_pf_allocs;
  s.st.l1_writebacks = s.l1.writebacks;
  s.st.l2_hits = s.l2.hits - s.l2_pf_hits;
  s.st.l2_misses = s.l2.misses - s.l2_pf_misses;
  s.st.l2_writebacks = s.l2.writebacks;
  return s.st;
}
const std::string& A9Iss::uart_output() const { return impl_->uart; }
void A9Iss::set_input(unsigned id, std::vector<uint8_t> bytes) { impl_->inputs[id] = std::move(bytes); }
void A9Iss::set_hooks(std::function<void(const std::string&)> progress, std::function<void(int)> mark) {
  impl_->on_progress = std::move(progress);
  impl_->on_mark = std::move(mark);
}
const std::string& A9Iss::program_error() const { return impl_->error; }
const std::vector<std::vector<uint8_t>>& A9Iss::output(unsigned id) const {
  auto it = impl_->outputs.find(id);
  return it == impl_->outputs.end() ? impl_->no_output : it->second;
}

void A9Iss::load() {
  for (const auto& s : impl_->img.segments) {
    impl_->dram.write(s.addr, s.bytes.data(), s.bytes.size());
    impl_->dram.zero(s.addr + s.bytes.size(), s.mem_size - s.bytes.size());
  }
}

int A9Iss::run(Hal& hal) {
  Impl& s = *impl_;
  s.hal = &hal;
  s.period_s = 1.0 / (hal.counts_per_second() * 2.0);
  s.ft.emplace();
  s.open();
  s.set_reg(UC_ARM_REG_PC, s.img.entry);
  while (true) {
    const uint32_t cpsr = s.reg(UC_ARM_REG_CPSR);
    if (!(cpsr & kCpsrI) && s.highest_pending() >= 0) s.enter_irq();
    const uint32_t pc = s.reg(UC_ARM_REG_PC) | ((s.reg(UC_ARM_REG_CPSR) & kCpsrT) ? 1u : 0u);
    s.quantum_stop = false;
    const uc_err e = uc_emu_start(s.uc, pc, 0, 0, 0);
    if (!s.fault.empty()) throw std::runtime_error("ISS: " + s.fault);
    if (e != UC_ERR_OK)
      throw std::runtime_error(std::string("ISS: ") + uc_strerror(e) + " at pc " + hex32(s.reg(UC_ARM_REG_PC)));
    if (s.exited) break;
    if (s.quantum_stop) {
      s.sync();
      continue;
    }
    if (!s.at_wfi())
      throw std::runtime_error("ISS: execution stopped at pc " + hex32(s.reg(UC_ARM_REG_PC)));
    // WFI: the core sleeps until an interrupt is pending at the GIC (even a masked one).
    ++s.st.wfi;
    s.sync();
    while (s.highest_pending() < 0) {
      const uint16_t m = s.wake_mask();
      if (!m || !s.dist_en || !s.cpu_en)
        throw std::runtime_error("ISS: WFI at pc " + hex32(s.reg(UC_ARM_REG_PC)) +
                                 " with no interrupt enabled at the GIC: it would sleep forever");
      hal.wait_irq_line(m, s.p.irq_entry_cycles);
      if (s.highest_pending() < 0) hal.wait_cycles(s.p.quantum_cycles);
    }
  }
  s.sync();
  if (s.p.caches) hal.l2_drain();
  // The executed code is the CPU's compute (its busy share names the PS in the bottleneck),
  // less the busy-waits the firmware declared.
  s.count_all_runs();
  hal.count_executed(s.cycles - s.idle_cycles, s.st.instructions);
  uc_close(s.uc);
  s.uc = nullptr;
  return s.exit_code;
}

#endif  // ZVP_HAVE_ISS

}  // namespace zvp
