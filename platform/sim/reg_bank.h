// Declarative AXI4-Lite register bank (pure C++, shared by IP cores and their SystemC shells).
//
// Each register has an offset, a reset value, a mask of writable bits, a mask of
// write-1-to-clear bits and optional hooks. Unknown offsets and unaligned accesses answer an
// error, which the shell turns into TLM_ADDRESS_ERROR_RESPONSE (SLVERR/DECERR on the bus).
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>
#include <string>

namespace zvp {

enum class RegStatus { Ok, AddressError };

struct RegDef {
  std::string name;
  uint32_t reset = 0;
  uint32_t rw_mask = 0xFFFFFFFFu;  // bits a write stores
  uint32_t w1c_mask = 0;           // bits a write of 1 clears
  // Called after a write with the value as stored; may change other state.
  std::function<void(uint32_t stored, uint32_t written)> on_write;
  // Called on a read; returns the value to answer (default: the stored value).
  std::function<uint32_t(uint32_t stored)> on_read;
};

class RegBank {
 public:
  explicit RegBank(std::string name = "regs") : name_(std::move(name)) {}

  void add(uint32_t offset, RegDef def);
  void reset();

  RegStatus read(uint32_t offset, uint32_t& value);
  RegStatus write(uint32_t offset, uint32_t value, uint32_t byte_strobe = 0xF);

  // Back door for the IP itself (status bits, counters); never used by firmware.
  uint32_t get(uint32_t offset) const;
  void set(uint32_t offset, uint32_t value);
  void set_bits(uint32_t offset, uint32_t bits) { set(offset, get(offset) | bits); }
  void clear_bits(uint32_t offset, uint32_t bits) { set(offset, get(offset) & ~bits); }
  bool has(uint32_t offset) const { return find(offset) != nullptr; }
  const std::string& name() const { return name_; }

  uint64_t reads = 0, writes = 0, errors = 0;

  // Changes whenever a stored value may have changed (a write, set(), reset()): whoever derives
  // something from the registers alone (an interrupt output) re-derives it only then.
  uint64_t version() const { return version_; }
  // Also counts every change of version() into *c (one observer, e.g. the clock domain that
  // samples interrupt outputs of several banks: nothing to sample while *c holds). False when
  // another counter is attached already.
  bool share_version(uint64_t* c) const {
    if (shared_ && shared_ != c) return false;
    shared_ = c;
    return true;
  }

 private:
  void bump(uint64_t n) {
    version_ += n;
    if (shared_) *shared_ += n;
  }
  struct Reg {
    RegDef def;
    uint32_t value = 0;
  };
  // Registers sit at word offsets; a dense index keeps get()/set() cheap enough for cores that
  // read their control and status registers every cycle.
  Reg* find(uint32_t offset) {
    const uint32_t w = offset >> 2;
    return (offset & 3) || w >= index_.size() || index_[w] < 0 ? nullptr : &regs_[index_[w]];
  }
  const Reg* find(uint32_t offset) const { return const_cast<RegBank*>(this)->find(offset); }

  std::string name_;
  std::vector<Reg> regs_;
  std::vector<int32_t> index_;  // word offset -> position in regs_, or -1
  uint64_t version_ = 0;
  mutable uint64_t* shared_ = nullptr;
};

inline void RegBank::add(uint32_t offset, RegDef def) {
  if (offset & 3) throw std::invalid_argument(name_ + ": register offset not word aligned");
  if (offset >= (1u << 20)) throw std::invalid_argument(name_ + ": register offset beyond 1 MiB");
  const uint32_t w = offset >> 2;
  if (w >= index_.size()) index_.resize(w + 1, -1);
  Reg r;
  r.value = def.reset;
  r.def = std::move(def);
  if (index_[w] >= 0) {
    regs_[index_[w]] = std::move(r);
  } else {
    index_[w] = static_cast<int32_t>(regs_.size());
    regs_.push_back(std::move(r));
  }
}

inline void RegBank::reset() {
  bump(1);
  for (auto& r : regs_) r.value = r.def.reset;
}

inline RegStatus RegBank::read(uint32_t offset, uint32_t& value) {
  Reg* r = find(offset);
  if (!r) {
    ++errors;
    return RegStatus::AddressError;
  }
  ++reads;
  value = r->def.on_read ? r->def.on_read(r->value) : r->value;
  return RegStatus::Ok;
}

inline RegStatus RegBank::write(uint32_t offset, uint32_t value, uint32_t byte_strobe) {
  Reg* rp = find(offset);
  if (!rp) {
    ++errors;
    return RegStatus::AddressError;
  }
  ++writes;
  uint32_t lanes = 0;
  for (int i = 0; i < 4; ++i)
    if (byte_strobe & (1u << i)) lanes |= 0xFFu << (8 * i);
  Reg& r = *rp;
  const RegDef& d = r.def;
  uint32_t v = r.value;
  v &= ~(value & d.w1c_mask & lanes);                       // write-1-to-clear
  uint32_t wmask = d.rw_mask & ~d.w1c_mask & lanes;
  v = (v & ~wmask) | (value & wmask);
  r.value = v;
  bump(1);
  if (d.on_write) d.on_write(r.value, value);
  return RegStatus::Ok;
}

inline uint32_t RegBank::get(uint32_t offset) const {
  const Reg* r = find(offset);
  return r ? r->value : 0;
}

inline void RegBank::set(uint32_t offset, uint32_t value) {
  if (Reg* r = find(offset)) {
    bump(r->value != value);
    r->value = value;
  }
}

}  // namespace zvp
