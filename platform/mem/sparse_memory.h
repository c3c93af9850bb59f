// Sparse backing store: pages allocated on first write; unwritten bytes read as zero.
#pragma once
#include <cstdint>
#include <cstring>
#include <memory>
#include <unordered_map>

namespace zvp {

class SparseMemory {
 public:
  explicit SparseMemory(uint64_t size) : size_(size) {}
  uint64_t size() const { return size_; }
  bool contains(uint64_t addr, uint64_t len) const { return addr < size_ && len <= size_ - addr; }

  void read(uint64_t addr, uint8_t* dst, uint64_t len) const {
    while (len) {
      uint64_t off = addr & (kPage - 1), n = std::min<uint64_t>(len, kPage - off);
      auto it = pages_.find(addr >> kShift);
      if (it == pages_.end()) std::memset(dst, 0, n);
      else std::memcpy(dst, it->second.get() + off, n);
      addr += n, dst += n, len -= n;
    }
  }
  void write(uint64_t addr, const uint8_t* src, uint64_t len) {
    while (len) {
      uint64_t off = addr & (kPage - 1), n = std::min<uint64_t>(len, kPage - off);
      auto& p = pages_[addr >> kShift];
      if (!p) {
        p.reset(new uint8_t[kPage]);
        std::memset(p.get(), 0, kPage);
      }
      std::memcpy(p.get() + off, src, n);
      addr += n, src += n, len -= n;
    }
  }
  size_t pages_allocated() const { return pages_.size(); }

 private:
  static constexpr unsigned kShift = 16;
  static constexpr uint64_t kPage = 1ull << kShift;
  uint64_t size_;
  std::unordered_map<uint64_t, std::unique_ptr<uint8_t[]>> pages_;
};

}  // namespace zvp
