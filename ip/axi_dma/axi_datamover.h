// Memory-map <-> stream data movers shared by AXI DMA, AXI VDMA and AXI CDMA.
//
// All three Xilinx IPs are built around the same AXI DataMover (PG022): a command queue, an
// address generator that splits a command into INCR bursts (never across a 4 KB boundary, never
// longer than the configured maximum burst), a data FIFO between the memory-map side and the
// stream side, and a width converter. These classes model that micro-architecture cycle by
// cycle; the register files and control state machines live in the IP cores.
//
// Bus responses: a core may share one BusMasterIf between several movers (AXI CDMA, or a test
// that connects MM2S and S2MM to one memory). The core therefore polls each bus once per cycle
// with drain_responses(), which hands every completed request back to the mover that issued it.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "platform/sim/axis.h"
#include "platform/sim/bus_if.h"

namespace zvp {

class StatsRegistry;

// Burst shaping: bytes of the next burst starting at addr with `remaining` bytes left.
inline uint32_t next_burst_bytes(uint64_t addr, uint64_t remaining, unsigned width_bytes,
                                 unsigned max_beats) {
  uint64_t n = remaining;
  const uint64_t by_len = uint64_t(max_beats) * width_bytes - (addr % width_bytes);
  const uint64_t to_4k = 4096 - (addr & 4095u);
  if (by_len < n) n = by_len;
  if (to_4k < n) n = to_4k;
  return static_cast<uint32_t>(n);
}

// Beats of a burst of len bytes starting at addr (a partial first and last beat each count).
inline uint32_t burst_beats(uint64_t addr, uint32_t len, unsigned width_bytes) {
  return static_cast<uint32_t>(((addr % width_bytes) + len + width_bytes - 1) / width_bytes);
}

// Receives a completed bus request; the request's tag holds the receiving BusClient.
class BusClient {
 public:
  virtual ~BusClient() = default;
  virtual void on_response(BusRequest* r, uint64_t cycle) = 0;
};

// Polls `bus` once for everything completed at `cycle` and routes each request to its issuer.
void drain_responses_due(BusMasterIf* bus, uint64_t cycle);
inline void drain_responses(BusMasterIf* bus, uint64_t cycle) {
  if (cycle >= bus->poll_from()) drain_responses_due(bus, cycle);  // nothing due before
}

// Byte FIFO with a fixed capacity (the data FIFO of the DataMover).
class ByteRing {
 public:
  void init(size_t capacity);
  void clear() { head_ = tail_ = size_ = 0; }
  size_t size() const { return size_; }
  size_t capacity() const { return buf_.size(); }
  size_t room() const { return buf_.size() - size_; }
  void push(const uint8_t* p, size_t n);
  void push_byte(uint8_t b) {
    buf_[tail_] = b;
    if (++tail_ == buf_.size()) tail_ = 0;
    ++size_;
  }
  // Pops n <= 8 bytes as the TDATA word they form (byte i in bits 8i+7..8i, the bytes above n
  // zero): what pop() into a zeroed word gives.
  uint64_t pop_word(size_t n) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (head_ + 8 <= buf_.size()) {  // one load; the bytes past n are masked off
      uint64_t w;
      std::memcpy(&w, buf_.data() + head_, 8);
      head_ += n;
      if (head_ == buf_.size()) head_ = 0;
      size_ -= n;
      return n >= 8 ? w : w & ((uint64_t{1} << (8 * n)) - 1);
    }
#endif
    uint64_t w = 0;
    pop(reinterpret_cast<uint8_t*>(&w), n);
    return w;
  }
  void pop(uint8_t* p, size_t n) {
    if (n <= 8 && head_ + n <= buf_.size()) {  // a stream beat of up to 64 bits, not wrapping
      const uint8_t* q = buf_.data() + head_;
      for (size_t i = 0; i < n; ++i) p[i] = q[i];
      head_ += n;
      if (head_ == buf_.size()) head_ = 0;
      size_ -= n;
      return;
    }
    pop_span(p, n);
  }

 private:
  void pop_span(uint8_t* p, size_t n);
  std::vector<uint8_t> buf_;
  size_t head_ = 0, tail_ = 0, size_ = 0;
};

struct MoverConfig {
  unsigned mm_bytes = 8;          // memory-map data width
  unsigned stream_bytes = 8;      // AXI4-Stream TDATA width
  unsigned max_burst_beats = 16;  // longest burst issued
  unsigned max_outstanding = 4;   // bursts in flight
  unsigned fifo_bytes = 1024;     // data FIFO between the bus side and the stream side
  unsigned axi_id = 0;
  // Throws std::invalid_argument naming `who` and the parameter.
  void validate(const std::string& who) const;
};

// One bus request in flight with its data buffer (allocated once, at configure()).
struct MoverSlot {
  BusRequest req;
  std::vector<uint8_t> buf;
  uint64_t seq = 0;
  unsigned cmd = 0;  // index of the command it belongs to (S2MM)
  bool busy = false;
  bool done = false;
  bool stale = false;  // issued before an abort(): its response is dropped
};

// Memory -> stream. A command reads `len` bytes at `addr` and sends them as stream beats, with
// TLAST on the last beat when `tlast` and TUSER[0] on the first beat when `sof`.
// Read data enters the FIFO when its burst completes (the bus interface reports whole bursts),
// in issue order; a burst is issued only when the FIFO has room for all of it, so the read
// channel never back-pressures the memory.
class Mm2sMover final : public BusClient {
 public:
  struct Cmd {
    uint64_t addr = 0;
    uint32_t len = 0;
    bool tlast = true;
    bool sof = false;
  };
  static constexpr unsigned kCmdQueue = 4;

  void configure(const MoverConfig& cfg, BusMasterIf* bus, AxisFifo* out);
  bool cmd_full() const { return ncmd_ == kCmdQueue; }
  void push_cmd(const Cmd& c);
  // One clock edge after the responses of this cycle were delivered: move completed bursts into
  // the FIFO, issue at most one read burst, send at most one stream beat.
  void step(uint64_t cycle);
  void on_response(BusRequest* r, uint64_t cycle) override;
  // Drops queued commands and buffered data; bursts in flight complete and are discarded.
  void abort();
  void clear_error() { error = BusResp::Okay; }

  bool active() const { return ncmd_ != 0 || outstanding_ != 0; }
  unsigned outstanding() const { return outstanding_; }

  // Dormancy (cycle_engine.h): after a step whose beat was blocked by the full output stream,
  // with no burst in flight and no burst that could be issued (none left, or no FIFO room),
  // every further step only counts the same cycles until the stream has room. blocked() says
  // whether that holds; count_blocked(n, ...) counts n such steps at once (burst_waits: the
  // value of blocked_burst_waits() when it fell asleep).
  bool blocked() const {
    return stalled_now_ && outstanding_ == 0 && error == BusResp::Okay &&
           (issue_loaded_ ? fifo_.size() + issue_n_ > fifo_.capacity() : addr_idx_ >= ncmd_);
  }
  bool blocked_burst_waits() const { return issue_loaded_; }
  bool stalled_now() const { return stalled_now_; }
  void count_blocked(uint64_t n, bool burst_waits) {
    busy_cycles += n;
    if (burst_waits) fifo_full_cycles += n;
    stream_stall_cycles += n;
    out_->add_stall_cycles(n);
  }
  AxisFifo* stream() const { return out_; }

  uint64_t cmds_done = 0;           // commands whose last beat was sent
  BusResp error = BusResp::Okay;    // first error response (the mover stops on it)

  uint64_t bytes = 0, beats = 0, bursts = 0, bus_beats = 0;
  uint64_t busy_cycles = 0;          // a command queued or a burst in flight
  uint64_t data_wait_cycles = 0;     // a beat to send but its data still on the bus
  uint64_t issue_stall_cycles = 0;   // a burst ready but the bus or the outstanding limit refused it
  uint64_t fifo_full_cycles = 0;     // a burst ready but no FIFO room (stream back-pressure)
  uint64_t stream_stall_cycles = 0;  // a beat ready but the output stream full

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  void commit_in_order();
  MoverConfig cfg_;
  BusMasterIf* bus_ = nullptr;
  AxisFifo* out_ = nullptr;
  std::vector<MoverSlot> slots_;
  ByteRing fifo_;
  Cmd cmds_[kCmdQueue];
  unsigned head_ = 0, ncmd_ = 0;
  unsigned addr_idx_ = 0;  // commands (from head) whose bursts are all issued
  uint64_t issue_addr_ = 0;
  uint64_t issue_left_ = 0;
  bool issue_loaded_ = false;
  uint32_t strm_left_ = 0;
  bool strm_loaded_ = false, strm_first_ = false;
  uint64_t next_seq_ = 0, commit_seq_ = 0;
  uint64_t reserved_ = 0;  // FIFO bytes promised to bursts in flight
  unsigned outstanding_ = 0;
  unsigned ndone_ = 0;     // slots returned and not yet committed
  uint32_t issue_n_ = 0;   // bytes of the next burst of the loaded command
  unsigned strm_words_ = 0;  // TDATA words of the output stream
  bool stalled_now_ = false;  // the last step's beat was blocked by the output stream
};

// Stream -> memory. A command offers a buffer of `len` bytes at `addr`; it receives beats until
// TLAST or until the buffer is full. A write burst is issued once the FIFO holds all of its data
// (store and forward), or the rest of the packet after TLAST. The command completes when its
// last write response returned; its status tells what the stream did.
class S2mmMover final : public BusClient {
 public:
  struct Cmd {
    uint64_t addr = 0;
    uint32_t len = 0;
    bool wait_sof = false;       // drop beats until one with TUSER[0] (video frame start)
    bool drop_overflow = false;  // buffer full without TLAST: drop until TLAST (VDMA) or stop (DMA)
  };
  struct Status {
    uint32_t bytes = 0;     // bytes received and written
    bool tlast = false;     // the packet ended with TLAST inside the buffer
    bool overflow = false;  // the buffer filled before TLAST
    bool early = false;     // TLAST before the buffer was full
  };
  static constexpr unsigned kCmdQueue = 4;

  void configure(const MoverConfig& cfg, BusMasterIf* bus, AxisFifo* in);
  bool cmd_full() const { return ncmd_ == kCmdQueue; }
  void push_cmd(const Cmd& c);
  void step(uint64_t cycle);
  void on_response(BusRequest* r, uint64_t cycle) override;
  bool pop_status(Status& s);
  void abort();
  void clear_error() { error = BusResp::Okay; }

  bool active() const { return ncmd_ != 0 || outstanding_ != 0; }
  bool receiving() const { return rx_idx_ < ncmd_; }
  unsigned outstanding() const { return outstanding_; }

  // Dormancy (cycle_engine.h): after a step that found the input stream empty, with no burst
  // in flight and too little received for the next write burst (of a packet that goes on),
  // every further step only counts the same wait until a beat arrives. starving() says
  // whether that holds; count_starving(n) counts n such steps at once.
  bool starving() const {
    if (!starved_now_ || outstanding_ != 0 || error != BusResp::Okay || rx_idx_ >= ncmd_) return false;
    if (wr_idx_ >= ncmd_) return true;
    const Entry& e = q_[(head_ + wr_idx_) % kCmdQueue];
    if (e.rx_done) return false;
    if (e.rx == e.issued) return true;
    return e.rx - e.issued < next_burst_bytes(e.cmd.addr + e.issued, e.cmd.len - e.issued,
                                              cfg_.mm_bytes, cfg_.max_burst_beats);
  }
  void count_starving(uint64_t n) {
    busy_cycles += n;
    stream_wait_cycles += n;
    in_->add_starve_cycles(n);
  }
  AxisFifo* stream() const { return in_; }
  bool starved_now() const { return starved_now_; }

  uint64_t cmds_done = 0;
  BusResp error = BusResp::Okay;

  uint64_t bytes = 0, beats = 0, bursts = 0, bus_beats = 0, dropped_beats = 0;
  uint64_t busy_cycles = 0;
  uint64_t stream_wait_cycles = 0;   // receiving but the input stream empty
  uint64_t fifo_full_cycles = 0;     // a beat waiting but no FIFO room (bus back-pressure)
  uint64_t issue_stall_cycles = 0;   // a burst ready but the bus or the outstanding limit refused it
  uint64_t resp_wait_cycles = 0;     // all data issued, waiting for write responses

  void register_stats(StatsRegistry& reg, const std::string& prefix) const;

 private:
  struct Entry {
    Cmd cmd;
    uint32_t rx = 0;      // bytes received into the FIFO
    uint32_t issued = 0;  // bytes handed to write bursts
    unsigned inflight = 0;
    bool rx_done = false, sof_seen = false, dropping = false;
    Status st;
  };
  Entry& at(unsigned i) { return q_[(head_ + i) % kCmdQueue]; }
  void receive(uint64_t cycle);
  void issue(uint64_t cycle);
  void retire();

  MoverConfig cfg_;
  BusMasterIf* bus_ = nullptr;
  AxisFifo* in_ = nullptr;
  std::vector<MoverSlot> slots_;
  ByteRing fifo_;
  Entry q_[kCmdQueue];
  unsigned head_ = 0, ncmd_ = 0;
  unsigned rx_idx_ = 0;  // command (from head) being received
  unsigned wr_idx_ = 0;  // command (from head) being written
  uint64_t seq_base_ = 0;
  unsigned outstanding_ = 0;
  Status stq_[kCmdQueue];
  unsigned st_head_ = 0, nst_ = 0;
  bool starved_now_ = false;  // the last step found the input stream empty
};

}  // namespace zvp
