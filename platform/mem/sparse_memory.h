// Backing store of a memory: one contiguous range of host address space reserved for the whole
// size, whose pages the host kernel supplies (zero-filled) on first touch, so an untouched byte
// reads as zero and costs nothing. Contiguity gives every client (bus models, an instruction-set
// simulator mapping DRAM) the same bytes through one pointer, and an access is a plain copy with
// no page lookup. The store also remembers which 64 KiB pages were ever written: until a client
// takes the writable host view, a read of pages never written is answered with zeros without
// touching the host pages (a host kernel may supply fresh zero-filled pages even for reads).
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

namespace zvp {

class SparseMemory {
 public:
  explicit SparseMemory(uint64_t size) : size_(size), written_((size + kPage - 1) / kPage, false) {
    if (size_ == 0) return;
    void* p = ::mmap(nullptr, size_, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED)
      throw std::runtime_error("memory: cannot reserve " + std::to_string(size_) +
                               " bytes of host address space for the DRAM store");
    base_ = static_cast<uint8_t*>(p);
    // Large host pages where the kernel offers them (best effort): far fewer first-touch faults
    // and TLB misses when masters scatter bursts over tens of MiB.
    (void)::madvise(base_, size_, MADV_HUGEPAGE);
  }
  ~SparseMemory() {
    if (base_) ::munmap(base_, size_);
  }
  SparseMemory(const SparseMemory&) = delete;
  SparseMemory& operator=(const SparseMemory&) = delete;

  uint64_t size() const { return size_; }
  bool contains(uint64_t addr, uint64_t len) const { return addr < size_ && len <= size_ - addr; }

  // The caller checks contains(addr, len) first (bus models answer an error response otherwise).
  void read(uint64_t addr, uint8_t* dst, uint64_t len) const {
    if (!len) return;
    if (!exposed_ && never_written(addr, len)) std::memset(dst, 0, len);
    else std::memcpy(dst, base_ + addr, len);
  }
  void write(uint64_t addr, const uint8_t* src, uint64_t len) {
    if (!len) return;
    std::memcpy(base_ + addr, src, len);
    mark_written(addr, len);
  }
  // Clears [addr, addr + len) as write() of zeros would: the whole host pages inside go back
  // to the kernel (they read as zero and cost nothing until touched again), the edges are set.
  void zero(uint64_t addr, uint64_t len) {
    if (!len) return;
    const uint64_t hp = uint64_t(::sysconf(_SC_PAGESIZE));
    const uint64_t lo = (addr + hp - 1) / hp * hp, hi = (addr + len) / hp * hp;
    if (lo >= hi || ::madvise(base_ + lo, hi - lo, MADV_DONTNEED) != 0) {
      std::memset(base_ + addr, 0, len);
    } else {
      std::memset(base_ + addr, 0, lo - addr);
      std::memset(base_ + hi, 0, addr + len - hi);
    }
    mark_written(addr, len);
  }
  // Host view of the whole store (size() bytes). Writes through it are not counted by
  // pages_allocated(); from then on every read copies from the host pages.
  uint8_t* data() {
    exposed_ = true;
    return base_;
  }
  const uint8_t* data() const { return base_; }
  // Number of 64 KiB pages written at least once through write().
  size_t pages_allocated() const { return pages_written_; }

 private:
  void mark_written(uint64_t addr, uint64_t len) {
    for (uint64_t pg = addr >> kShift, last = (addr + len - 1) >> kShift; pg <= last; ++pg)
      if (!written_[pg]) written_[pg] = true, ++pages_written_;
  }
  bool never_written(uint64_t addr, uint64_t len) const {
    for (uint64_t pg = addr >> kShift, last = (addr + len - 1) >> kShift; pg <= last; ++pg)
      if (written_[pg]) return false;
    return true;
  }

  static constexpr unsigned kShift = 16;
  static constexpr uint64_t kPage = 1ull << kShift;
  uint64_t size_;
  uint8_t* base_ = nullptr;
  std::vector<bool> written_;
  size_t pages_written_ = 0;
  bool exposed_ = false;  // data() handed out a writable view
};

}  // namespace zvp
