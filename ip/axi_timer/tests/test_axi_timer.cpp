// AXI Timer (PG079): reset values, exact counting, generate-mode interrupt cycle, auto-reload
// period TLR+2 / MAX-TLR+2, hold mode, LOAD, W1C, cascade.
#include <gtest/gtest.h>

#include <random>

#include "ip/axi_timer/axi_timer_core.h"
#include "platform/sim/stats.h"

using namespace zvp;
using namespace zvp::axi_timer;

namespace {
struct Rig {
  explicit Rig(AxiTimerConfig c = {}) : t(c) { eng.add(&t); }
  uint32_t rd(uint32_t off) {
    uint32_t v = 0;
    EXPECT_EQ(t.regs().read(off, v), RegStatus::Ok);
    return v;
  }
  void wr(uint32_t off, uint32_t v) { EXPECT_EQ(t.regs().write(off, v), RegStatus::Ok); }
  void load(uint32_t tcsr_off, uint32_t tlr_off, uint32_t v) {
    wr(tlr_off, v);
    wr(tcsr_off, kLoad);
    eng.step();
  }
  // Steps until irq() is true; returns the cycle of the edge that raised it.
  uint64_t until_irq(uint64_t max = 1u << 24) {
    eng.run_until([&] { return t.irq(); }, max);
    return eng.cycle() - 1;
  }
  CycleEngine eng;
  AxiTimerCore t;
};
}  // namespace

TEST(AxiTimer, ResetValuesAndMap) {
  Rig r;
  for (uint32_t off : {kTcsr0, kTlr0, kTcr0, kTcsr1, kTlr1, kTcr1}) EXPECT_EQ(r.rd(off), 0u);
  uint32_t v;
  EXPECT_EQ(r.t.regs().read(0x0C, v), RegStatus::AddressError);
  EXPECT_EQ(r.t.regs().read(0x20, v), RegStatus::AddressError);
  r.wr(kTcr0, 1234);  // TCR is read only
  EXPECT_EQ(r.rd(kTcr0), 0u);
  r.wr(kTcsr1, kCasc);  // CASC exists only in TCSR0
  EXPECT_EQ(r.rd(kTcsr1), 0u);
  EXPECT_FALSE(r.t.irq());
}

TEST(AxiTimer, CountsUpExactly) {
  Rig r;
  r.load(kTcsr0, kTlr0, 0);
  r.wr(kTcsr0, kEnt);
  for (int i = 0; i < 12345; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr0), 12345u);
  r.wr(kTcsr0, 0);  // stop: the counter keeps its value
  for (int i = 0; i < 100; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr0), 12345u);
  EXPECT_EQ(r.t.count_cycles[0], 12345u);
}

TEST(AxiTimer, LoadHoldsTlr) {
  Rig r;
  r.wr(kTlr1, 777);
  r.wr(kTcsr1, kLoad | kEnt);
  for (int i = 0; i < 10; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr1), 777u);
  r.wr(kTcsr1, kEnt | kUdt);
  for (int i = 0; i < 7; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr1), 770u);
}

// Down counting from TLR with auto reload: the edge after reaching 0 wraps and sets TINT
// (TLR+1 edges after enabling), the next edge reloads; period TLR + 2 (PG079).
TEST(AxiTimer, DownCountInterruptCycleAndPeriod) {
  Rig r;
  const uint32_t tlr = 100;
  r.load(kTcsr0, kTlr0, tlr);
  const uint64_t c0 = r.eng.cycle();
  r.wr(kTcsr0, kEnt | kUdt | kArht | kEnit);
  const uint64_t first = r.until_irq();
  EXPECT_EQ(first, c0 + tlr);  // edges c0 .. c0+tlr: tlr+1 of them
  EXPECT_TRUE(r.rd(kTcsr0) & kTint);
  r.wr(kTcsr0, kEnt | kUdt | kArht | kEnit | kTint);  // W1C
  EXPECT_FALSE(r.t.irq());
  const uint64_t second = r.until_irq();
  EXPECT_EQ(second - first, tlr + 2u);
  EXPECT_EQ(r.t.events[0], 2u);
}

TEST(AxiTimer, UpCountPeriod) {
  Rig r;
  const uint32_t tlr = 0xFFFF0000u;
  r.load(kTcsr1, kTlr1, tlr);
  const uint64_t c0 = r.eng.cycle();
  r.wr(kTcsr1, kEnt | kArht | kEnit);
  const uint64_t first = r.until_irq();
  EXPECT_EQ(first, c0 + (0xFFFFFFFFu - tlr));
  r.wr(kTcsr1, kEnt | kArht | kEnit | kTint);
  const uint64_t second = r.until_irq();
  EXPECT_EQ(second - first, 0xFFFFFFFFull - tlr + 2);
}

TEST(AxiTimer, InterruptNeedsEnitButTintLatches) {
  Rig r;
  r.load(kTcsr0, kTlr0, 5);
  r.wr(kTcsr0, kEnt | kUdt | kArht);
  for (int i = 0; i < 6; ++i) r.eng.step();
  EXPECT_TRUE(r.rd(kTcsr0) & kTint);
  EXPECT_FALSE(r.t.irq());
  r.wr(kTcsr0, kEnt | kUdt | kArht | kEnit);
  EXPECT_TRUE(r.t.irq());
}

TEST(AxiTimer, HoldModeStopsAtTerminalCount) {
  Rig r;
  r.load(kTcsr0, kTlr0, 10);
  r.wr(kTcsr0, kEnt | kUdt);  // ARHT = 0
  for (int i = 0; i < 100; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr0), 0xFFFFFFFFu);
  EXPECT_EQ(r.t.events[0], 1u);
  EXPECT_EQ(r.t.count_cycles[0], 11u);
}

TEST(AxiTimer, EnallStartsBothTimers) {
  Rig r;
  r.wr(kTcsr0, kEnall);
  EXPECT_TRUE(r.rd(kTcsr1) & kEnall);
  for (int i = 0; i < 50; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr0), 50u);
  EXPECT_EQ(r.rd(kTcr1), 50u);
}

TEST(AxiTimer, Cascade64BitUp) {
  Rig r;
  r.wr(kTlr0, 0xFFFFFFF0u);
  r.wr(kTlr1, 0);
  r.wr(kTcsr0, kCasc | kLoad);
  r.eng.step();
  r.wr(kTcsr0, kCasc | kEnt);
  for (int i = 0; i < 0x20; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr0), 0x10u);
  EXPECT_EQ(r.rd(kTcr1), 1u);
}

TEST(AxiTimer, Cascade64BitDownBorrowsAcrossHalves) {
  Rig r;
  r.wr(kTlr0, 3);
  r.wr(kTlr1, 1);  // 0x1_0000_0003
  r.wr(kTcsr0, kCasc | kLoad);
  r.eng.step();
  r.wr(kTcsr0, kCasc | kEnt | kUdt);
  for (int i = 0; i < 4; ++i) r.eng.step();
  EXPECT_EQ(r.rd(kTcr0), 0xFFFFFFFFu);
  EXPECT_EQ(r.rd(kTcr1), 0u);
}

// 64-bit up count from 2^64 - 256: the wrap sets TCSR0.TINT after 256 edges, period 257 + 1.
TEST(AxiTimer, Cascade64BitUpInterrupt) {
  Rig r;
  r.wr(kTlr0, 0xFFFFFF00u);
  r.wr(kTlr1, 0xFFFFFFFFu);
  r.wr(kTcsr0, kCasc | kLoad);
  r.eng.step();
  const uint64_t c0 = r.eng.cycle();
  r.wr(kTcsr0, kCasc | kEnt | kEnit | kArht);
  const uint64_t first = r.until_irq();
  EXPECT_EQ(first, c0 + 0xFF);
  EXPECT_EQ(r.rd(kTcr0), 0u);
  EXPECT_EQ(r.rd(kTcr1), 0u);
  EXPECT_EQ(r.rd(kTcsr1) & kTint, 0u);  // cascade events go to timer 0
  r.wr(kTcsr0, kCasc | kEnt | kEnit | kArht | kTint);
  const uint64_t second = r.until_irq();
  EXPECT_EQ(second - first, 0x100u + 1);
}

TEST(AxiTimer, NarrowCounterWraps) {
  AxiTimerConfig c;
  c.counter_width_bits = 8;
  Rig r(c);
  r.wr(kTcsr0, kEnt | kEnit | kArht);
  const uint64_t first = r.until_irq();
  EXPECT_EQ(first, 255u);
  c.counter_width_bits = 40;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(AxiTimer, Stats) {
  Rig r;
  StatsRegistry reg;
  r.t.register_stats(reg, "timer");
  r.wr(kTcsr0, kEnt);
  for (int i = 0; i < 9; ++i) r.eng.step();
  EXPECT_EQ(reg.get("timer.timer0.count_cycles"), 9.0);
}

// Counting by arithmetic (set_clock): a core ticked only when it is not idle, at its
// next_event() and after each register access (as a clock domain does) reads the same TCR,
// TCSR and interrupt at every access and counts the same cycles as a core ticked every cycle,
// under random programming (up/down, auto-reload and hold, LOAD, ENALL, W1C, cascade, 8- and
// 32-bit counters).
TEST(AxiTimer, ArithmeticCountingEqualsTickingEveryCycle) {
  uint64_t skipped = 0;
  for (unsigned width : {8u, 12u, 32u}) {
    for (uint32_t seed = 1; seed <= 20; ++seed) {
      AxiTimerConfig cfg;
      cfg.counter_width_bits = width;
      AxiTimerCore a(cfg), b(cfg);
      uint64_t now = 0;
      b.set_clock([&now] { return now; });
      std::mt19937 rng(seed * 7919u + width);
      const uint32_t modes[] = {kEnt,
                                kEnt | kEnit,
                                kEnt | kArht | kEnit,
                                kEnt | kUdt | kArht | kEnit,
                                kEnt | kUdt,
                                kLoad,
                                kEnall | kArht,
                                0,
                                kTint,
                                kEnt | kCasc | kArht | kEnit};
      uint64_t ticked = 0, accesses = 0;
      bool once = false;
      uint64_t next_access = rng() % 50;
      for (now = 0; now < 200000; ++now) {
        if (now == next_access) {
          ++accesses;
          const unsigned op = rng() % 8;
          const uint32_t t = (rng() % 2) ? kTimer1Offset : 0;
          uint32_t va = 0, vb = 0;
          if (op < 3) {
            const uint32_t m = modes[rng() % 10];
            ASSERT_EQ(a.regs().write(t + kTcsr0, m), b.regs().write(t + kTcsr0, m));
          } else if (op == 3) {
            const uint32_t v = (rng() % 4 == 0) ? ~0u - rng() % 300 : rng() % 3000;
            a.regs().write(t + kTlr0, v);
            b.regs().write(t + kTlr0, v);
          } else {
            for (uint32_t off : {kTcr0, kTcsr0}) {
              a.regs().read(t + off, va);
              b.regs().read(t + off, vb);
              ASSERT_EQ(va, vb) << "width " << width << " seed " << seed << " cycle " << now
                                << " offset " << (t + off);
            }
          }
          ASSERT_EQ(a.irq(), b.irq()) << "cycle " << now;
          once = true;
          next_access = now + 1 + (rng() % 8 == 0 ? rng() % 5000 : rng() % 40);
        }
        a.tick(now);
        if (once || !b.idle() || b.next_event() <= now) {
          b.tick(now);
          ++ticked;
        }
        once = false;
      }
      StatsRegistry ra, rb;
      a.register_stats(ra, "t");
      b.register_stats(rb, "t");
      for (const char* k : {"t.timer0.count_cycles", "t.timer1.count_cycles", "t.timer0.events",
                            "t.timer1.events"})
        EXPECT_EQ(ra.get(k), rb.get(k)) << k << " width " << width << " seed " << seed;
      EXPECT_GT(accesses, 300u);
      if (width == 8) {
        EXPECT_GT(ra.get("t.timer0.events"), 0.0);
      }
      skipped += 200000 - ticked;
    }
  }
  EXPECT_GT(skipped, 1000000u);  // the arithmetic core was not simply ticked every cycle
}
