// The DRAM store: bytes read back as written, untouched bytes read as zero, and a writable host
// view (as an instruction-set simulator maps it) is honoured by later reads.
#include <gtest/gtest.h>

#include <vector>

#include <sys/mman.h>
#include <unistd.h>

#include "platform/mem/sparse_memory.h"

using zvp::SparseMemory;

TEST(SparseMemory, UntouchedBytesReadAsZeroAndAllocateNothing) {
  SparseMemory m(64ull << 20);
  std::vector<uint8_t> b(4096, 0x5A);
  m.read(0x01230000, b.data(), b.size());
  for (uint8_t v : b) EXPECT_EQ(v, 0);
  EXPECT_EQ(m.pages_allocated(), 0u);
  // The host page behind the read was not faulted in.
  const SparseMemory& cm = m;
  const long pg = ::sysconf(_SC_PAGESIZE);
  unsigned char resident = 1;
  void* page = const_cast<uint8_t*>(cm.data()) + 0x01230000;
  ASSERT_EQ(::mincore(page, static_cast<size_t>(pg), &resident), 0);
  EXPECT_EQ(resident & 1, 0);
}

TEST(SparseMemory, ReadsReturnWhatWasWrittenAcrossPages) {
  SparseMemory m(64ull << 20);
  std::vector<uint8_t> w(256);
  for (size_t i = 0; i < w.size(); ++i) w[i] = static_cast<uint8_t>(i + 1);
  const uint64_t at = (1u << 16) - 128;  // straddles a 64 KiB page boundary
  m.write(at, w.data(), w.size());
  EXPECT_EQ(m.pages_allocated(), 2u);
  std::vector<uint8_t> r(512, 0xEE);
  m.read(at - 128, r.data(), r.size());
  for (size_t i = 0; i < 128; ++i) EXPECT_EQ(r[i], 0) << i;
  for (size_t i = 0; i < 256; ++i) EXPECT_EQ(r[128 + i], w[i]) << i;
  for (size_t i = 384; i < 512; ++i) EXPECT_EQ(r[i], 0) << i;
}

TEST(SparseMemory, WritesThroughTheHostViewAreRead) {
  SparseMemory m(64ull << 20);
  uint8_t* host = m.data();
  host[0x00200010] = 0xC3;  // a page write() never touched
  uint8_t b[4] = {1, 1, 1, 1};
  m.read(0x00200010, b, sizeof b);
  EXPECT_EQ(b[0], 0xC3);
  EXPECT_EQ(b[1], 0);
}
