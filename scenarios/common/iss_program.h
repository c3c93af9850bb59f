// A system's ARM program on the instruction-set simulator (cpu.mode = iss), seen from its
// scenario: the program (cpu.elf, by default the system's ELF of the ARM firmware build) is
// downloaded into the DRAM, its parameter block written and its result block read by symbol
// (the system's *_abi.h), the design's parameter table handed over as the simulator-control
// input ZVP_SIM_INPUT_XPARAMS (platform/ps7/sim_ctrl.h), and the run reported as iss.*.
#pragma once
#include <algorithm>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "platform/design/builder.h"
#include "platform/design/xparameters.h"
#include "platform/mem/sparse_memory.h"
#include "platform/ps7/a9_iss.h"
#include "platform/ps7/sim_ctrl.h"
#include "platform/ps7/zynq_ps.h"
#include "platform/sim/config.h"
#include "platform/sim/stats.h"

namespace zvp {

class IssProgram {
 public:
  // Reads cpu.mode and cpu.elf (default: `elf_name`.elf of the ARM firmware build in
  // `firmware_dir`; no default when `firmware_dir` is empty); false in native mode. The program must define `symbols`. A problem is a
  // config error naming cpu.mode or cpu.elf.
  bool configure(Config& c, const std::string& firmware_dir, const std::string& elf_name, ZynqPs& ps,
                 const std::vector<std::string>& symbols) {
    p_.read(c, "cpu", firmware_dir.empty() ? std::string() : firmware_dir + "/" + elf_name + ".elf");
    if (!p_.enabled) return false;
    if (p_.elf.empty()) c.fail("cpu.elf", elf_name + " needs the ARM ELF to run");
    if (!iss_available())
      c.fail("cpu.mode", "this build has no instruction-set simulator (configure with libunicorn-dev "
                         "and libcapstone-dev installed; accepted here: native)");
    ps_ = &ps;
    try {
      ElfImage img = ElfImage::read(p_.elf);
      for (const auto& s : symbols)
        if (!img.has(s)) throw std::runtime_error(p_.elf + ": no symbol " + s + " (not the " + elf_name + " program)");
      iss_ = std::make_unique<A9Iss>(p_, ps.cpu.params().cpi, std::move(img), ps.ddr.memory());
    } catch (const std::runtime_error& e) {
      c.fail("cpu.elf", e.what());
    }
    iss_->load();
    return true;
  }
  bool enabled() const { return iss_ != nullptr; }
  // The DRAM the program occupies (its loadable segments: code, data, heap, stacks) as a buffer
  // of the design, so that a system buffer over it is refused (naming cpu.elf).
  void declare_image(bd::System& sys) const {
    uint64_t lo = ~0ull, hi = 0;
    for (const auto& seg : iss_->image().segments) {
      if (seg.mem_size == 0) continue;
      lo = std::min<uint64_t>(lo, seg.addr);
      hi = std::max<uint64_t>(hi, uint64_t{seg.addr} + seg.mem_size);
    }
    if (hi > lo) sys.declare_dram_region("the ARM program " + p_.elf, lo, hi - lo, "cpu.elf");
  }
  A9Iss& iss() { return *iss_; }
  const IssParams& params() const { return p_; }

  void set_xparams(const XParams& xp) {
    std::ostringstream os;
    for (const auto& kv : xp.all()) os << kv.first << ' ' << kv.second << '\n';
    const std::string t = os.str();
    iss_->set_input(ZVP_SIM_INPUT_XPARAMS, std::vector<uint8_t>(t.begin(), t.end()));
  }
  // Copies a design instance's name into a parameter block's char[cap] (NUL-terminated); a
  // longer name is a config error on `key`.
  static void put_name(Config& c, char* dst, size_t cap, const std::string& name, const std::string& key) {
    if (name.size() >= cap)
      c.fail(key, "'" + name + "' is too long for the ARM program (accepted: up to " + std::to_string(cap - 1) +
                      " characters)");
    name.copy(dst, name.size());
    dst[name.size()] = '\0';
  }
  template <class T>
  void write(const std::string& symbol, const T& v) {
    ps_->ddr.memory().write(iss_->image().symbol(symbol), reinterpret_cast<const uint8_t*>(&v), sizeof v);
  }
  template <class T>
  void read(const std::string& symbol, T& v) const {
    ps_->ddr.memory().read(iss_->image().symbol(symbol), reinterpret_cast<uint8_t*>(&v), sizeof v);
  }
  // Chunk `i` of the program's output `id` as T values; a missing chunk or a size that is not
  // a multiple of T's is a std::runtime_error.
  template <class T>
  std::vector<T> output(unsigned id, size_t i = 0) const {
    const auto& ch = iss_->output(id);
    if (i >= ch.size() || ch[i].size() % sizeof(T))
      throw std::runtime_error("the ARM program " + p_.elf + " did not send output " + std::to_string(id) +
                               " chunk " + std::to_string(i));
    std::vector<T> v(ch[i].size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), ch[i].data(), ch[i].size());
    return v;
  }
  size_t output_chunks(unsigned id) const { return iss_->output(id).size(); }
  // Runs the program to its exit in the CPU's firmware thread; an exit code other than 0 is a
  // std::runtime_error with the program's message.
  void run(Hal& hal) {
    const int code = iss_->run(hal);
    if (code != 0)
      throw std::runtime_error("the ARM program " + p_.elf + " exited with code " + std::to_string(code) +
                               (iss_->program_error().empty() ? std::string() : ": " + iss_->program_error()));
  }
  void report(StatsRegistry& st) const { A9Iss::report(iss_->stats(), st, "iss"); }

 private:
  IssParams p_;
  ZynqPs* ps_ = nullptr;
  std::unique_ptr<A9Iss> iss_;
};

}  // namespace zvp
