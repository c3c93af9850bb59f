// The ISS's timing rules on small hand-assembled ARM programs, each run to its exit on the PS's
// CPU: the issue model (a dependent chain against independent pairs, a NEON sequence), the
// data caches (an L1-resident loop against one that misses L1 and L2), the branch predictor
// (an indirect branch to one target against one that alternates between two). Each loop runs
// N1 and N2 times; (cycles(N2) - cycles(N1)) / (N2 - N1) is the cost of one iteration, the
// set-up, the predictor's warm-up and the exit cancel out. The expected figures are worked out
// by hand below from the defaults (cpu_a9.ini: two instructions per cycle in order, ALU result
// latency 1, NEON integer 3, NEON multiply 5, one load/store/VFP/NEON instruction per cycle, a
// taken branch ends its issue group, a misprediction 8 cycles; IssParams: L2 hit 25 cycles).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "platform/ps7/a9_iss.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sim/config.h"
#include "tests/support/ps_rig.h"

namespace zvp {
namespace {

// Assembled with arm-none-eabi-as -mcpu=cortex-a9 (ARM state), at kCode:
//   0x00 setup: enable cp10/cp11 (CPACR) and the VFP (FPEXC.EN); r0 = 0x00108000 (kParams);
//               r2 = N [r0], r1 = stride [r0 + 4], r8 = buffer [r0 + 8]; r3-r6 = 0; bx lr
//   0x3c exit:  semihosting SYS_EXIT (r0 = 0x18, r1 = ADP_Stopped_ApplicationExit), svc
//   0x4c chain: bl setup; loop: add r3, r3, #1 (x4, each on the last); subs r2; bne loop; b exit
//   0x6c pairs: bl setup; loop: add r3 / add r4 / add r5 / add r6 (#1 each); subs r2; bne; b exit
//   0x8c neon:  bl setup; loop: vmul.i16 d0, d1, d2; vadd.i16 d3, d0, d4; subs r2; bne; b exit
//   0xa4 load:  bl setup; loop: ldr r3, [r8], r1; subs r2; bne; b exit
//   0xb8 ind_alt / 0xc8 ind_same: bl setup; r5 = t1, r6 = t2 (ind_same: t1); b ind_loop
//   0xd8 ind_loop: mov r7, r5; mov r5, r6; mov r6, r7; bx r7   (swaps r5, r6, jumps to the old r5)
//   0xe8 t1, 0xf4 t2: subs r2, r2, #1; bne ind_loop; b exit
//   0x100 flush: bl setup; N stores of r3, one per line from the buffer (str r3, [r9], #32);
//         r11 = 0xF8F027F0 + [r0 + 12] (PL310 clean and invalidate by PA, or with -0x80
//         invalidate by PA); for each of the N lines: str line, [r11]; then cache sync
//         (str r2, 0xF8F02730); b exit   (the BSP's Xil_DCacheFlushRange / InvalidateRange)
//   0x14c stream: bl setup; loop: ldr r3, [r8], r1; add r4, r4, #1 (x8, each on the last);
//         subs r2; bne loop; b exit   (a load stream with work between the loads)
const uint32_t kProgram[] = {
    0xee110f50, 0xe380060f, 0xee010f50, 0xe3a00101, 0xeee80a10, 0xe3080000, 0xe3400010, 0xe5902000,
    0xe5901004, 0xe5908008, 0xe3a03000, 0xe3a04000, 0xe3a05000, 0xe3a06000, 0xe12fff1e, 0xe3a00018,
    0xe3001026, 0xe3401002, 0xef123456, 0xebffffeb, 0xe2833001, 0xe2833001, 0xe2833001, 0xe2833001,
    0xe2522001, 0x1afffff9, 0xeafffff3, 0xebffffe3, 0xe2833001, 0xe2844001, 0xe2855001, 0xe2866001,
    0xe2522001, 0x1afffff9, 0xeaffffeb, 0xebffffdb, 0xf2110912, 0xf2103804, 0xe2522001, 0x1afffffb,
    0xeaffffe5, 0xebffffd5, 0xe6983001, 0xe2522001, 0x1afffffc, 0xeaffffe0, 0xebffffd0, 0xe28f5024,
    0xe28f602c, 0xea000003, 0xebffffcc, 0xe28f5014, 0xe28f6010, 0xeaffffff, 0xe1a07005, 0xe1a05006,
    0xe1a06007, 0xe12fff17, 0xe2522001, 0x1afffff9, 0xeaffffd1, 0xe2522001, 0x1afffff6, 0xeaffffce,
    0xebffffbe, 0xe1a09008, 0xe1a0a002, 0xe4893020, 0xe25aa001, 0x1afffffc, 0xe302b7f0, 0xe34fb8f0,
    0xe590c00c, 0xe08bb00c, 0xe1a09008, 0xe58b9000, 0xe2899020, 0xe2522001, 0x1afffffb, 0xe302b730,
    0xe34fb8f0, 0xe58b2000, 0xeaffffbb, 0xebffffab, 0xe6983001, 0xe2844001, 0xe2844001, 0xe2844001,
    0xe2844001, 0xe2844001, 0xe2844001, 0xe2844001, 0xe2844001, 0xe2522001, 0x1afffff4, 0xeaffffae,
};
constexpr uint32_t kCode = 0x00100000, kParams = 0x00108000, kBuffer = 0x01000000;
enum Entry : uint32_t {
  kChain = 0x4c, kPairs = 0x6c, kNeon = 0x8c, kLoad = 0xa4, kIndAlt = 0xb8, kIndSame = 0xc8, kFlush = 0x100,
  kStream = 0x14c
};

// The caches without the prefetchers (each miss on its own).
IssParams no_prefetch() {
  IssParams p;
  p.l1_prefetch = false;
  p.l2_prefetch = false;
  return p;
}

using Rig = test::PsRig;

// Runs the program from `entry` with N = n, the stride and the buffer; its statistics.
A9Iss::Stats run(Hal& hal, ZynqPs& ps, Entry entry, uint32_t n, uint32_t stride = 0, IssParams p = IssParams(),
                 uint32_t op = 0, const std::vector<uint32_t>& program = {}) {
  p.enabled = true;
  ElfImage img;
  img.entry = kCode + entry;
  ElfImage::Segment s;
  s.addr = kCode;
  const uint8_t* words = reinterpret_cast<const uint8_t*>(program.empty() ? kProgram : program.data());
  s.mem_size = uint32_t(program.empty() ? sizeof kProgram : 4 * program.size());
  s.bytes.assign(words, words + s.mem_size);
  img.segments.push_back(s);
  SparseMemory& dram = ps.ddr.memory();
  A9Iss iss(p, ps.cpu.params().cpi, img, dram);
  iss.load();
  const uint32_t params[4] = {n, stride, kBuffer, op};
  dram.write(kParams, reinterpret_cast<const uint8_t*>(params), sizeof params);
  EXPECT_EQ(iss.run(hal), 0);
  return iss.stats();
}

constexpr uint32_t kN1 = 1000, kN2 = 3000;
double per_iteration(const A9Iss::Stats& a, const A9Iss::Stats& b, uint32_t n1 = kN1, uint32_t n2 = kN2) {
  return (double(b.cycles) - double(a.cycles)) / double(n2 - n1);
}

bool iss_ready() { return iss_available(); }

TEST(IssTiming, DependentChainAgainstIndependentPairs) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  Rig rig;
  A9Iss::Stats c1, c2, p1, p2;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    c1 = run(hal, *rig.ps, kChain, kN1);
    c2 = run(hal, *rig.ps, kChain, kN2);
    p1 = run(hal, *rig.ps, kPairs, kN1);
    p2 = run(hal, *rig.ps, kPairs, kN2);
  });
  sc_core::sc_start();
  // Chain: each add r3 needs the one before (ALU latency 1), so one per cycle, in order:
  //   cycle 0 add, 1 add, 2 add, 3 add + subs (independent: the two ALU pipes),
  //   cycle 4 bne (two instructions per cycle), the taken back-edge ends the group
  //   -> the next iteration's first add at cycle 5: 5 cycles per iteration.
  EXPECT_DOUBLE_EQ(per_iteration(c1, c2), 5.0);
  // Pairs: four independent adds pair up: cycle 0 add r3 + add r4, 1 add r5 + add r6,
  //   2 subs + bne (the flags are not a dependency of the model's branch) -> 3 cycles.
  EXPECT_DOUBLE_EQ(per_iteration(p1, p2), 3.0);
  EXPECT_EQ(c2.instructions - c1.instructions, 6u * (kN2 - kN1));
  // The loop branch is predicted once the history is warm: no misprediction per iteration.
  EXPECT_EQ(c2.mispredictions, c1.mispredictions);
}

TEST(IssTiming, NeonMultiplyThenDependentAdd) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  Rig rig;
  A9Iss::Stats a, b;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    a = run(hal, *rig.ps, kNeon, kN1);
    b = run(hal, *rig.ps, kNeon, kN2);
  });
  sc_core::sc_start();
  // cycle 0 vmul.i16 d0 (NEON multiply latency 5: d0 ready at 5),
  // cycle 5 vadd.i16 d3, d0 + subs (NEON and ALU pair), cycle 6 bne, group ends
  // -> the next vmul at cycle 7 (d1, d2 are not written in the loop): 7 cycles.
  EXPECT_DOUBLE_EQ(per_iteration(a, b), 7.0);
  EXPECT_EQ(b.by_class[int(A9Op::kNeonMul)] - a.by_class[int(A9Op::kNeonMul)], kN2 - kN1);
  EXPECT_EQ(b.by_class[int(A9Op::kNeon)] - a.by_class[int(A9Op::kNeon)], kN2 - kN1);
}

TEST(IssTiming, CacheMissingLoopAgainstL1ResidentLoop) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  Rig rig;
  // Missing: a 32-byte stride (one line per load) over 10000 and 30000 lines (320 KB and
  // 960 KB: the extra 20000 lines are more than the L2's 16384 and never seen before).
  constexpr uint32_t kM1 = 10000, kM2 = 30000;
  A9Iss::Stats r1, r2, m1, m2, off1, off2;
  IssParams no_caches;
  no_caches.caches = false;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    r1 = run(hal, *rig.ps, kLoad, kN1, 0);
    r2 = run(hal, *rig.ps, kLoad, kN2, 0);
    m1 = run(hal, *rig.ps, kLoad, kM1, 32, no_prefetch());
    m2 = run(hal, *rig.ps, kLoad, kM2, 32, no_prefetch());
    off1 = run(hal, *rig.ps, kLoad, kM1, 32, no_caches);
    off2 = run(hal, *rig.ps, kLoad, kM2, 32, no_caches);
  });
  sc_core::sc_start();
  // L1-resident (stride 0: the same word every time, an L1 hit after the first):
  //   cycle 0 ldr r3 + subs r2 (load/store and ALU pipes; nothing waits for r3),
  //   cycle 1 bne, group ends -> 2 cycles per iteration, no line from the DDR.
  EXPECT_DOUBLE_EQ(per_iteration(r1, r2), 2.0);
  EXPECT_EQ(r2.ddr_read_bytes, r1.ddr_read_bytes);
  EXPECT_EQ(r2.l1_misses, r1.l1_misses);
  // Caches off: every access at the L1-hit latency, the same 2 cycles at any stride.
  EXPECT_DOUBLE_EQ(per_iteration(off1, off2, kM1, kM2), 2.0);
  // Missing (prefetchers off): each extra load misses L1 and L2: 2 + 25 (the L2 lookup) + the
  // line fill from the DDR model, which the CPU waits for (mem_stall_cycles counts both).
  const double n = kM2 - kM1;
  EXPECT_EQ(m2.l1_misses - m1.l1_misses, kM2 - kM1);
  EXPECT_EQ(m2.l2_misses - m1.l2_misses, kM2 - kM1);
  EXPECT_EQ(m2.ddr_read_bytes - m1.ddr_read_bytes, 32ull * (kM2 - kM1));
  const double stall = (m2.mem_stall_cycles - m1.mem_stall_cycles) / n;
  EXPECT_NEAR(per_iteration(m1, m2, kM1, kM2), 2.0 + stall, 0.01);
  // The fill: a 32-byte read on an idle DDR3 (UG585: DDR3-1066, 32 bits) takes its 4 clocks
  // of data at 533 MHz plus the CAS latency and the controller's pipeline: more than 20 ns (13
  // CPU cycles), less than 150 ns (100 cycles) with an occasional row change.
  EXPECT_GT(stall, 25.0 + 13.0);
  EXPECT_LT(stall, 25.0 + 100.0);
  std::printf("L2-missing load: %.2f cycles per iteration (%.2f waiting for the L2 and the DDR)\n",
              per_iteration(m1, m2, kM1, kM2), stall);
}

// The stream loop: ldr + add (load/store and ALU pipes) at cycle 0, the seven other adds of
// the chain at cycles 1-7, the eighth with subs at 7, bne at 8, the taken branch ends the
// group: 9 cycles per iteration when the load hits (checked with the caches off).
// Runs of 10 and 30 pages of 4 KB (so the differences are whole pages).
constexpr uint32_t kPage = 4096;

TEST(IssTiming, L1PrefetcherHidesAStreamsMisses) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  Rig rig;
  // A 4-byte stride: 8 loads per line, 1024 per page.
  constexpr uint32_t kP1 = 10 * kPage / 4, kP2 = 30 * kPage / 4, kPages = 20;
  A9Iss::Stats h1, h2, o1, o2, p1, p2;
  IssParams no_caches;
  no_caches.caches = false;
  IssParams l1_only;
  l1_only.l2_prefetch = false;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    h1 = run(hal, *rig.ps, kStream, kP1, 4, no_caches);
    h2 = run(hal, *rig.ps, kStream, kP2, 4, no_caches);
    o1 = run(hal, *rig.ps, kStream, kP1, 4, no_prefetch());
    o2 = run(hal, *rig.ps, kStream, kP2, 4, no_prefetch());
    p1 = run(hal, *rig.ps, kStream, kP1, 4, l1_only);
    p2 = run(hal, *rig.ps, kStream, kP2, 4, l1_only);
  });
  sc_core::sc_start();
  EXPECT_DOUBLE_EQ(per_iteration(h1, h2, kP1, kP2), 9.0);
  // Prefetcher off: every 8th load misses L1 and L2 and waits 25 + the fill F:
  //   9 + (25 + F) / 8 per iteration; F from the stall the runs counted.
  const double lines = kPages * kPage / 32.0;
  EXPECT_EQ(o2.l1_misses - o1.l1_misses, uint64_t(lines));
  const double miss = (o2.mem_stall_cycles - o1.mem_stall_cycles) / lines;  // 25 + F
  EXPECT_GT(miss, 25.0 + 13.0);
  EXPECT_NEAR(per_iteration(o1, o2, kP1, kP2), 9.0 + miss / 8, 0.01);
  // Prefetcher on: on each page the loads of lines 0, 1 and 2 miss (a new stream, then the
  // same stride twice confirms it), then it fetches two lines ahead and one more per line the
  // loop starts: 3 misses and 125 prefetched lines per page. A prefetched line is asked for
  // 8 x 9 = 72 cycles (the first) or 144 cycles (the others) after its read was posted,
  // longer than a fill on the idle DDR: the loop waits only for the 3 misses per page,
  //   9 + 3 (25 + F) / 1024 per iteration.
  EXPECT_EQ(p2.l1_misses - p1.l1_misses, 3u * kPages);
  EXPECT_EQ(p2.l1_prefetches - p1.l1_prefetches, 125u * kPages);
  EXPECT_EQ(p2.prefetches_dropped, 0u);
  EXPECT_EQ(p2.ddr_read_bytes - p1.ddr_read_bytes, uint64_t(32 * lines));
  EXPECT_NEAR(per_iteration(p1, p2, kP1, kP2), 9.0 + 3.0 * miss / 1024, 0.02);
  std::printf("stream, 4-byte stride: %.3f cycles per iteration without the prefetcher, %.3f with it\n",
              per_iteration(o1, o2, kP1, kP2), per_iteration(p1, p2, kP1, kP2));
}

TEST(IssTiming, L2PrefetchOverlapsTheNextLinesFill) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  Rig rig;
  // A 32-byte stride: one line per iteration, 128 per page.
  constexpr uint32_t kP1 = 10 * kPage / 32, kP2 = 30 * kPage / 32, kLines = kP2 - kP1;
  A9Iss::Stats o1, o2, q1, q2;
  IssParams l2_only;
  l2_only.l1_prefetch = false;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    o1 = run(hal, *rig.ps, kStream, kP1, 32, no_prefetch());
    o2 = run(hal, *rig.ps, kStream, kP2, 32, no_prefetch());
    q1 = run(hal, *rig.ps, kStream, kP1, 32, l2_only);
    q2 = run(hal, *rig.ps, kStream, kP2, 32, l2_only);
  });
  sc_core::sc_start();
  // Off: 9 + 25 + F per line.
  const double off = per_iteration(o1, o2, kP1, kP2);
  const double fill = off - 9.0 - 25.0;
  EXPECT_GT(fill, 13.0);
  // The PL310's prefetch: the read request for line n (after its 25-cycle lookup) also posts
  // the read of line n + 1 into L2, which the loop asks for 9 + 25 cycles later: it waits the
  // rest of the fill, F - 34 (F > 34). Per line 9 + 25 + (F - 34) = F, but on each page the
  // first line (the prefetch stays in its 4 KB page) waits 9 + 25 + F:
  //   (127 F + 9 + 25 + F) / 128 per iteration; every line is still read once from the DDR.
  EXPECT_EQ(q2.l2_prefetches - q1.l2_prefetches, 127u * (kLines / 128));
  EXPECT_EQ(q2.ddr_read_bytes - q1.ddr_read_bytes, 32ull * kLines);
  if (fill > 34.0) {
    EXPECT_NEAR(per_iteration(q1, q2, kP1, kP2), (127 * fill + 34 + fill) / 128, 1.0);
  }
  std::printf("stream, 32-byte stride: %.2f cycles per line without the L2 prefetch, %.2f with it (F = %.1f)\n",
              off, per_iteration(q1, q2, kP1, kP2), fill);
}

TEST(IssTiming, AlternatingIndirectBranchMispredicts) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  Rig rig;
  A9Iss::Stats s1, s2, a1, a2, o1, o2;
  IssParams no_prediction;
  no_prediction.branch_prediction = false;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    s1 = run(hal, *rig.ps, kIndSame, kN1);
    s2 = run(hal, *rig.ps, kIndSame, kN2);
    a1 = run(hal, *rig.ps, kIndAlt, kN1);
    a2 = run(hal, *rig.ps, kIndAlt, kN2);
    o1 = run(hal, *rig.ps, kIndAlt, kN1, 0, no_prediction);
    o2 = run(hal, *rig.ps, kIndAlt, kN2, 0, no_prediction);
  });
  sc_core::sc_start();
  // Per iteration two blocks: ind_loop, cycle 0 mov r7, r5 + mov r5, r6 (no true dependency),
  // cycle 1 mov r6, r7 + bx r7 (r7 ready at 1), 2 cycles; t1/t2, cycle 0 subs + bne, 1 cycle.
  // Same target: the BTAC predicts bx r7 after the first time, bne is taken every time:
  // 3 cycles.
  EXPECT_DOUBLE_EQ(per_iteration(s1, s2), 3.0);
  EXPECT_EQ(s2.mispredictions, s1.mispredictions);
  // Alternating targets t1, t2, t1 ...: the BTAC holds the last target, always the wrong one:
  // 3 + 8 cycles, one misprediction per iteration.
  EXPECT_DOUBLE_EQ(per_iteration(a1, a2), 11.0);
  EXPECT_EQ(a2.mispredictions - a1.mispredictions, kN2 - kN1);
  EXPECT_EQ(a2.indirect_branches - a1.indirect_branches, kN2 - kN1);
  // Without the predictor model: 3 cycles again.
  EXPECT_DOUBLE_EQ(per_iteration(o1, o2), 3.0);
}

TEST(IssTiming, FlushRangeWritesTheDirtyLinesBackToTheDdr) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  Rig rig;
  constexpr uint32_t kLines = 64;
  A9Iss::Stats none, flush, inv;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    // Without the prefetchers (the PL310's would fetch the line after each store's line).
    none = run(hal, *rig.ps, kFlush, 0 + 1, 0, no_prefetch(), 0);  // one line (N = 0 would wrap)
    flush = run(hal, *rig.ps, kFlush, kLines, 0, no_prefetch(), 0);
    inv = run(hal, *rig.ps, kFlush, kLines, 0, no_prefetch(), uint32_t(-0x80));
  });
  sc_core::sc_start();
  // Each store misses L1 and L2: the line is allocated dirty in L1, its fill read from the DDR
  // in the background (64 more reads than the one-line run). Clean and invalidate by PA: the
  // dirty L1 line goes to L2 (an L1 write-back), the L2's dirty copy to the DDR (an L2
  // write-back, one 32-byte burst): 64 lines written back at both levels, 2 KB to the DDR.
  EXPECT_EQ(flush.ddr_read_bytes - none.ddr_read_bytes, 32ull * (kLines - 1));
  EXPECT_EQ(flush.l1_writebacks, kLines);
  EXPECT_EQ(flush.l2_writebacks, kLines);
  EXPECT_EQ(flush.ddr_write_bytes, 32ull * kLines);
  // Invalidate only: the dirty lines are dropped, nothing is written.
  EXPECT_EQ(inv.l1_writebacks, 0u);
  EXPECT_EQ(inv.l2_writebacks, 0u);
  EXPECT_EQ(inv.ddr_write_bytes, 0u);
  EXPECT_EQ(inv.ddr_read_bytes, flush.ddr_read_bytes);
}

// Stores of every size, unaligned ones (one across a 4 KB page) and a store into the program's
// own code: the bytes in the DRAM are those the ARM semantics give, the patched instruction
// runs the new way although it had been translated before (the DRAM is mapped read-only with
// the stores done beside unicorn, see A9Iss::Impl::open), and each store is one data-cache
// access however unicorn splits an unaligned one.
//   0x00 r8 = 0x01000000 (kBuffer), r1 = 0x12345678
//   0x10 str r1, [r8]; strh r1, [r8, #5]; strb r1, [r8, #9]; str r1, [r8, #13]; str r1, [r8, #4094]
//   0x24 r2 = r1, r3 = 0x55; strd r2, r3, [r8, #16]
//   0x30 bl target (r0 = 0); r4 = "mov r0, #1" (literal at 0x60); str r4, [target]; bl target;
//        str r0, [r8, #32]; semihosting SYS_EXIT
//   0x58 target: mov r0, #0; bx lr
TEST(IssMemory, StoresOfEverySizeAndAStoreIntoTheCode) {
  if (!iss_ready()) GTEST_SKIP() << "built without the ISS (libunicorn-dev, libcapstone-dev)";
  const std::vector<uint32_t> prog = {
      0xE3008000, 0xE3408100, 0xE3051678, 0xE3411234, 0xE5881000, 0xE1C810B5, 0xE5C81009, 0xE588100D,
      0xE5881FFE, 0xE1A02001, 0xE3A03055, 0xE1C821F0, 0xEB000008, 0xE59F4024, 0xE28F5018, 0xE5854000,
      0xEB000004, 0xE5880020, 0xE3A00018, 0xE3001026, 0xE3401002, 0xEF123456, 0xE3A00000, 0xE12FFF1E,
      0xE3A00001,
  };
  Rig rig;
  std::vector<uint8_t> got(4100, 0xEE);
  A9Iss::Stats st;
  rig.ps->cpu.set_firmware([&](Hal& hal) {
    st = run(hal, *rig.ps, Entry(0), 0, 0, IssParams(), 0, prog);
    rig.ps->ddr.memory().read(kBuffer, got.data(), got.size());
  });
  sc_core::sc_start();
  const std::vector<uint8_t> head = {0x78, 0x56, 0x34, 0x12, 0, 0x78, 0x56, 0, 0, 0x78, 0, 0, 0, 0x78, 0x56, 0x34,
                                     0x78, 0x56, 0x34, 0x12, 0x55, 0, 0, 0};
  EXPECT_EQ(std::vector<uint8_t>(got.begin(), got.begin() + 24), head);
  EXPECT_EQ(std::vector<uint8_t>(got.begin() + 32, got.begin() + 36), (std::vector<uint8_t>{1, 0, 0, 0}));
  EXPECT_EQ(std::vector<uint8_t>(got.begin() + 4094, got.begin() + 4098), (std::vector<uint8_t>{0x78, 0x56, 0x34, 0x12}));
  EXPECT_EQ(got[4098], 0);
  // Nine stores (strd is two) and the literal load of the new instruction.
  EXPECT_EQ(st.l1_hits + st.l1_misses, 10u);
}

}  // namespace
}  // namespace zvp
