// Two runs of one AXI DMA that must agree cycle for cycle (a fast path against the plain one):
// the movers' counters and the cycles the channels last completed.
#pragma once
#include <gtest/gtest.h>

#include "ip/axi_dma/axi_dma_core.h"

namespace zvp::test {

inline void expect_same_dma(const AxiDmaCore& a, const AxiDmaCore& b) {
  const Mm2sMover &m1 = a.mm2s_mover(), &m2 = b.mm2s_mover();
  EXPECT_EQ(m1.busy_cycles, m2.busy_cycles);
  EXPECT_EQ(m1.data_wait_cycles, m2.data_wait_cycles);
  EXPECT_EQ(m1.issue_stall_cycles, m2.issue_stall_cycles);
  EXPECT_EQ(m1.fifo_full_cycles, m2.fifo_full_cycles);
  EXPECT_EQ(m1.stream_stall_cycles, m2.stream_stall_cycles);
  EXPECT_EQ(m1.bursts, m2.bursts);
  const S2mmMover &s1 = a.s2mm_mover(), &s2 = b.s2mm_mover();
  EXPECT_EQ(s1.busy_cycles, s2.busy_cycles);
  EXPECT_EQ(s1.stream_wait_cycles, s2.stream_wait_cycles);
  EXPECT_EQ(s1.fifo_full_cycles, s2.fifo_full_cycles);
  EXPECT_EQ(s1.issue_stall_cycles, s2.issue_stall_cycles);
  EXPECT_EQ(s1.resp_wait_cycles, s2.resp_wait_cycles);
  EXPECT_EQ(s1.bursts, s2.bursts);
  EXPECT_EQ(a.mm2s_last_done_cycle, b.mm2s_last_done_cycle);
  EXPECT_EQ(a.s2mm_last_done_cycle, b.s2mm_last_done_cycle);
}

}  // namespace zvp::test
