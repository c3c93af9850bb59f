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

TEST(SparseMemory, ZeroClearsWhatAWriteOfZerosWould) {
  SparseMemory m(64ull << 20);
  const long pg = ::sysconf(_SC_PAGESIZE);
  const uint64_t at = 3 * uint64_t(pg) - 100, len = 5 * uint64_t(pg) + 300;  // odd edges, whole pages inside
  std::vector<uint8_t> ones(len + 400, 0xFF);
  m.write(at - 200, ones.data(), ones.size());
  uint8_t* host = m.data();
  m.zero(at, len);
  std::vector<uint8_t> r(len + 400, 0x5A);
  m.read(at - 200, r.data(), r.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const bool inside = i >= 200 && i < 200 + len;
    ASSERT_EQ(r[i], inside ? 0 : 0xFF) << i;
  }
  // A page handed back reads as zero through the host view and takes writes again.
  host[at + uint64_t(pg)] = 7;
  m.read(at + uint64_t(pg), r.data(), 2);
  EXPECT_EQ(r[0], 7);
  EXPECT_EQ(r[1], 0);
  // A range within one host page.
  m.write(16, ones.data(), 64);
  m.zero(20, 8);
  m.read(16, r.data(), 16);
  EXPECT_EQ(r[3], 0xFF);
  EXPECT_EQ(r[4], 0);
  EXPECT_EQ(r[11], 0);
  EXPECT_EQ(r[12], 0xFF);
}
