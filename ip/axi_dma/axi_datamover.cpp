// AXI DataMover model (PG022 structure, as embedded in PG021 AXI DMA, PG020 AXI VDMA and
// PG034 AXI CDMA): burst splitting, data FIFO, width conversion, in-order completion.
#include "axi_datamover.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "platform/sim/stats.h"

namespace zvp {

void drain_responses_due(BusMasterIf* bus, uint64_t cycle) {
  while (BusRequest* r = bus->poll(cycle)) {
    reinterpret_cast<BusClient*>(static_cast<uintptr_t>(r->tag))->on_response(r, cycle);
  }
}

void ByteRing::init(size_t capacity) {
  buf_.assign(capacity, 0);
  clear();
}

void ByteRing::push(const uint8_t* p, size_t n) {
  const size_t cap = buf_.size();
  const size_t first = std::min(n, cap - tail_);
  std::memcpy(buf_.data() + tail_, p, first);
  if (n > first) std::memcpy(buf_.data(), p + first, n - first);
  tail_ += n;  // n <= cap
  if (tail_ >= cap) tail_ -= cap;
  size_ += n;
}

void ByteRing::pop_span(uint8_t* p, size_t n) {
  const size_t cap = buf_.size();
  const size_t first = std::min(n, cap - head_);
  std::memcpy(p, buf_.data() + head_, first);
  if (n > first) std::memcpy(p + first, buf_.data(), n - first);
  head_ += n;
  if (head_ >= cap) head_ -= cap;
  size_ -= n;
}

namespace {
bool pow2(unsigned v) { return v != 0 && (v & (v - 1)) == 0; }
[[noreturn]] void bad(const std::string& who, const std::string& key, uint64_t v,
                      const std::string& accepted) {
  throw std::invalid_argument(who + ": " + key + " = " + std::to_string(v) + ", accepted " +
                              accepted);
}
uint64_t keep_mask(unsigned n) { return n >= 64 ? ~0ull : ((1ull << n) - 1); }
MoverSlot* find_slot(std::vector<MoverSlot>& slots, BusRequest* r) {
  for (auto& s : slots)
    if (&s.req == r) return &s;
  throw std::logic_error("bus response for a request this mover did not issue");
}
// A free slot for the burst of sequence number seq: its own slot when free, else the first free
// one (nullptr when none). Which free slot a burst takes changes nothing but where its data waits.
MoverSlot* issue_slot(std::vector<MoverSlot>& slots, uint64_t seq) {
  MoverSlot* own = &slots[seq % slots.size()];
  if (!own->busy) return own;
  for (auto& s : slots)
    if (!s.busy) return &s;
  return nullptr;
}
}  // namespace

void MoverConfig::validate(const std::string& who) const {
  if (!pow2(mm_bytes) || mm_bytes < 4 || mm_bytes > 128)
    bad(who, "memory-map data width (bytes)", mm_bytes, "4, 8, 16, 32, 64, 128");
  if (!pow2(stream_bytes) || stream_bytes > 64)
    bad(who, "stream data width (bytes)", stream_bytes, "1, 2, 4, ... 64");
  if (!pow2(max_burst_beats) || max_burst_beats < 2 || max_burst_beats > 256)
    bad(who, "max burst length (beats)", max_burst_beats, "2, 4, ... 256");
  if (max_outstanding < 1 || max_outstanding > 64)
    bad(who, "max outstanding requests", max_outstanding, "1..64");
  const unsigned need = std::max(max_burst_beats * mm_bytes, stream_bytes);
  if (fifo_bytes < need)
    bad(who, "data FIFO (bytes)", fifo_bytes,
        ">= max burst x memory-map width = " + std::to_string(need));
}

// ---------------------------------------------------------------------------------------------
// MM2S

void Mm2sMover::configure(const MoverConfig& cfg, BusMasterIf* bus, AxisFifo* out) {
  cfg_ = cfg;
  bus_ = bus;
  out_ = out;
  slots_.assign(cfg.max_outstanding, MoverSlot{});
  for (auto& s : slots_) s.buf.assign(size_t(cfg.max_burst_beats) * cfg.mm_bytes, 0);
  fifo_.init(cfg.fifo_bytes);
  strm_words_ = (out->width_bytes() + 7) / 8;
  ndone_ = 0;
  abort();
}

void Mm2sMover::push_cmd(const Cmd& c) {
  cmds_[(head_ + ncmd_) % kCmdQueue] = c;
  ++ncmd_;
}

void Mm2sMover::abort() {
  for (auto& s : slots_) {
    if (!s.busy) continue;
    if (s.done) {  // returned but not yet committed: free it now
      s.busy = s.done = s.stale = false;
      --outstanding_;
      --ndone_;
    } else {
      s.stale = true;
    }
  }
  head_ = ncmd_ = addr_idx_ = 0;
  issue_left_ = 0;
  issue_loaded_ = strm_loaded_ = false;
  strm_left_ = 0;
  fifo_.clear();
  reserved_ = 0;
  commit_seq_ = next_seq_;
}

void Mm2sMover::on_response(BusRequest* r, uint64_t) {
  MoverSlot* s = find_slot(slots_, r);
  if (s->stale) {
    s->busy = s->done = s->stale = false;
    --outstanding_;
    return;
  }
  s->done = true;
  ++ndone_;
  if (r->resp != BusResp::Okay && error == BusResp::Okay) error = r->resp;
}

void Mm2sMover::commit_in_order() {
  while (ndone_ != 0) {  // a response waiting to be committed
    // Bursts take the slot of their sequence number when it is free (issue_slot()), so the
    // next one in order is usually there; a slot taken out of turn after an abort is searched.
    MoverSlot* s = &slots_[commit_seq_ % slots_.size()];
    if (!(s->busy && s->done && !s->stale && s->seq == commit_seq_)) {
      s = nullptr;
      for (auto& x : slots_)
        if (x.busy && x.done && !x.stale && x.seq == commit_seq_) {
          s = &x;
          break;
        }
      if (!s) return;
    }
    if (error == BusResp::Okay) fifo_.push(s->buf.data(), s->req.len);
    reserved_ -= s->req.len;
    s->busy = s->done = false;
    --outstanding_;
    --ndone_;
    ++commit_seq_;
  }
}

void Mm2sMover::step(uint64_t cycle) {
  stalled_now_ = false;
  if (!active()) return;
  ++busy_cycles;
  if (ndone_ != 0) commit_in_order();
  if (error != BusResp::Okay) return;  // the owner halts the channel

  // Address side: one AR per cycle.
  if (!issue_loaded_ && addr_idx_ < ncmd_) {
    const Cmd& c = cmds_[(head_ + addr_idx_) % kCmdQueue];
    issue_addr_ = c.addr;
    issue_left_ = c.len;
    issue_loaded_ = true;
    issue_n_ = next_burst_bytes(issue_addr_, issue_left_, cfg_.mm_bytes, cfg_.max_burst_beats);
  }
  if (issue_loaded_) {
    const uint32_t n = issue_n_;
    if (fifo_.size() + reserved_ + n > fifo_.capacity()) {
      ++fifo_full_cycles;
    } else {
      MoverSlot* free_slot = issue_slot(slots_, next_seq_);
      if (!free_slot || !bus_->can_issue()) {
        ++issue_stall_cycles;
      } else {
        BusRequest& r = free_slot->req;
        r = BusRequest{};
        r.addr = issue_addr_;
        r.len = n;
        r.beats = burst_beats(issue_addr_, n, cfg_.mm_bytes);
        r.beat_bytes = cfg_.mm_bytes;
        r.write = false;
        r.data = free_slot->buf.data();
        r.id = cfg_.axi_id;
        r.tag = reinterpret_cast<uintptr_t>(static_cast<BusClient*>(this));
        free_slot->busy = true;
        free_slot->done = free_slot->stale = false;
        free_slot->seq = next_seq_++;
        reserved_ += n;
        ++outstanding_;
        ++bursts;
        bus_beats += r.beats;
        bus_->issue(&r, cycle);
        issue_addr_ += n;
        issue_left_ -= n;
        if (issue_left_ == 0) {
          issue_loaded_ = false;
          ++addr_idx_;
        } else {
          issue_n_ = next_burst_bytes(issue_addr_, issue_left_, cfg_.mm_bytes,
                                      cfg_.max_burst_beats);
        }
      }
    }
  }

  // Stream side: one beat per cycle.
  if (!strm_loaded_ && ncmd_ > 0) {
    strm_left_ = cmds_[head_].len;
    strm_loaded_ = true;
    strm_first_ = true;
  }
  if (strm_loaded_) {
    const uint32_t n = std::min<uint32_t>(cfg_.stream_bytes, strm_left_);
    if (fifo_.size() < n) {
      ++data_wait_cycles;
    } else if (!out_->can_push()) {
      out_->note_stall();  // counts the stall on the stream
      ++stream_stall_cycles;
      stalled_now_ = true;
    } else {
      const Cmd& c = cmds_[head_];
      // Written in place: the TDATA words of the stream's width are cleared (bytes beyond n are
      // zero), the words above it are never written by this mover and stay zero.
      AxisBeat& b = out_->push_slot();
      if (strm_words_ == 1) {
        b.data[0] = fifo_.pop_word(n);
      } else {
        for (unsigned w = 0; w < strm_words_; ++w) b.data[w] = 0;
        fifo_.pop(reinterpret_cast<uint8_t*>(b.data.data()), n);
      }
      b.keep = keep_mask(n);
      b.last = c.tlast && strm_left_ == n;
      b.user = (c.sof && strm_first_) ? 1u : 0u;
      b.id = 0;
      b.dest = 0;
      strm_first_ = false;
      strm_left_ -= n;
      bytes += n;
      ++beats;
      if (strm_left_ == 0) {
        strm_loaded_ = false;
        head_ = (head_ + 1) % kCmdQueue;
        --ncmd_;
        --addr_idx_;
        ++cmds_done;
      }
    }
  }
}

void Mm2sMover::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".bytes", &bytes, "B", "bytes sent on the stream");
  reg.counter(p + ".beats", &beats, "beats", "stream beats sent");
  reg.counter(p + ".bursts", &bursts, "bursts", "read bursts issued");
  reg.counter(p + ".bus_beats", &bus_beats, "beats", "read data beats on the memory map");
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "cycles with work queued or in flight");
  reg.counter(p + ".data_wait_cycles", &data_wait_cycles, "cycles",
              "cycles the stream side waited for read data from the bus");
  reg.counter(p + ".issue_stall_cycles", &issue_stall_cycles, "cycles",
              "cycles a read burst waited for the address channel or the outstanding limit");
  reg.counter(p + ".fifo_full_cycles", &fifo_full_cycles, "cycles",
              "cycles a read burst waited for data FIFO room (stream back-pressure)");
  reg.counter(p + ".stream_stall_cycles", &stream_stall_cycles, "cycles",
              "cycles a beat was blocked by the output stream");
}

// ---------------------------------------------------------------------------------------------
// S2MM

void S2mmMover::configure(const MoverConfig& cfg, BusMasterIf* bus, AxisFifo* in) {
  cfg_ = cfg;
  bus_ = bus;
  in_ = in;
  slots_.assign(cfg.max_outstanding, MoverSlot{});
  for (auto& s : slots_) s.buf.assign(size_t(cfg.max_burst_beats) * cfg.mm_bytes, 0);
  fifo_.init(cfg.fifo_bytes);
  abort();
}

void S2mmMover::push_cmd(const Cmd& c) {
  Entry& e = q_[(head_ + ncmd_) % kCmdQueue];
  e = Entry{};
  e.cmd = c;
  ++ncmd_;
}

bool S2mmMover::pop_status(Status& s) {
  if (nst_ == 0) return false;
  s = stq_[st_head_];
  st_head_ = (st_head_ + 1) % kCmdQueue;
  --nst_;
  return true;
}

void S2mmMover::abort() {
  for (auto& s : slots_)
    if (s.busy) s.stale = true;
  head_ = ncmd_ = rx_idx_ = wr_idx_ = 0;
  st_head_ = nst_ = 0;
  fifo_.clear();
}

void S2mmMover::on_response(BusRequest* r, uint64_t) {
  MoverSlot* s = find_slot(slots_, r);
  s->busy = false;
  --outstanding_;
  if (s->stale) {
    s->stale = false;
    return;
  }
  Entry& e = q_[s->cmd];
  --e.inflight;
  if (r->resp != BusResp::Okay && error == BusResp::Okay) error = r->resp;
}

void S2mmMover::receive(uint64_t) {
  if (rx_idx_ >= ncmd_) return;
  Entry& e = at(rx_idx_);
  if (!in_->can_pop()) {
    in_->note_starve();  // counts the starve cycle on the stream
    ++stream_wait_cycles;
    starved_now_ = true;
    return;
  }
  if (!e.dropping && fifo_.room() < cfg_.stream_bytes) {
    ++fifo_full_cycles;
    return;
  }
  const AxisBeat& b = in_->pop_ref();
  ++beats;
  if (e.cmd.wait_sof && !e.sof_seen) {
    if (!(b.user & 1u)) {
      ++dropped_beats;
      return;
    }
    e.sof_seen = true;
  }
  if (e.dropping) {
    ++dropped_beats;
  } else {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(b.data.data());
    const unsigned w = in_->width_bytes();
    for (unsigned i = 0; i < w; ++i) {
      if (!((b.keep >> i) & 1u)) continue;
      if (e.rx == e.cmd.len) {  // more data than buffer
        e.st.overflow = true;
        break;
      }
      fifo_.push_byte(p[i]);
      ++e.rx;
      ++bytes;
    }
  }
  bool end = false;
  if (b.last) {
    if (!e.dropping && !e.st.overflow) {
      e.st.tlast = true;
      e.st.early = e.rx < e.cmd.len;
    }
    end = true;
  } else if (!e.dropping && (e.st.overflow || e.rx == e.cmd.len)) {
    // Buffer full and no TLAST yet.
    e.st.overflow = true;
    if (e.cmd.drop_overflow) e.dropping = true;
    else end = true;
  }
  if (end) {
    e.rx_done = true;
    e.dropping = false;
    ++rx_idx_;
  }
}

void S2mmMover::issue(uint64_t cycle) {
  while (wr_idx_ < ncmd_) {
    Entry& e = at(wr_idx_);
    if (e.rx_done && e.issued == e.rx) {
      if (wr_idx_ + 1 > rx_idx_) return;
      ++wr_idx_;  // everything of this command is on the bus; move to the next
      continue;
    }
    const uint32_t target = e.rx_done ? e.rx : e.cmd.len;
    // Nothing received beyond what is on the bus and more to come: no burst can be whole yet.
    // A full buffer that drops the rest of its packet until TLAST has nothing more to write.
    if (e.rx == e.issued && (e.issued < target || !e.rx_done)) return;
    const uint64_t addr = e.cmd.addr + e.issued;
    const uint32_t n = next_burst_bytes(addr, target - e.issued, cfg_.mm_bytes,
                                        cfg_.max_burst_beats);
    if (e.rx - e.issued < n) return;  // store and forward: wait for the whole burst
    MoverSlot* free_slot = issue_slot(slots_, bursts);
    if (!free_slot || !bus_->can_issue()) {
      ++issue_stall_cycles;
      return;
    }
    BusRequest& r = free_slot->req;
    r = BusRequest{};
    r.addr = addr;
    r.len = n;
    r.beats = burst_beats(addr, n, cfg_.mm_bytes);
    r.beat_bytes = cfg_.mm_bytes;
    r.write = true;
    r.data = free_slot->buf.data();
    r.id = cfg_.axi_id;
    r.tag = reinterpret_cast<uintptr_t>(static_cast<BusClient*>(this));
    fifo_.pop(free_slot->buf.data(), n);
    free_slot->busy = true;
    free_slot->stale = false;
    free_slot->cmd = (head_ + wr_idx_) % kCmdQueue;
    e.issued += n;
    ++e.inflight;
    ++outstanding_;
    ++bursts;
    bus_beats += r.beats;
    bus_->issue(&r, cycle);
    return;  // one AW per cycle
  }
}

void S2mmMover::retire() {
  while (ncmd_ > 0) {
    Entry& e = q_[head_];
    if (!(e.rx_done && e.issued == e.rx && e.inflight == 0)) return;
    e.st.bytes = e.rx;
    stq_[(st_head_ + nst_) % kCmdQueue] = e.st;
    ++nst_;
    ++cmds_done;
    head_ = (head_ + 1) % kCmdQueue;
    --ncmd_;
    if (rx_idx_ > 0) --rx_idx_;
    if (wr_idx_ > 0) --wr_idx_;
  }
}

void S2mmMover::step(uint64_t cycle) {
  starved_now_ = false;
  if (!active()) return;
  ++busy_cycles;
  if (error != BusResp::Okay) return;
  const bool rx_pending = rx_idx_ < ncmd_;
  receive(cycle);
  if (wr_idx_ < ncmd_) {
    // Everything received so far is on the bus and the packet goes on: nothing to write yet
    // (issue() would return at once).
    const Entry& e = at(wr_idx_);
    if (e.rx_done || e.rx != e.issued) issue(cycle);
  }
  if (!rx_pending && ncmd_ > 0 && outstanding_ > 0) ++resp_wait_cycles;
  retire();
}

void S2mmMover::register_stats(StatsRegistry& reg, const std::string& p) const {
  reg.counter(p + ".bytes", &bytes, "B", "bytes received from the stream and written");
  reg.counter(p + ".beats", &beats, "beats", "stream beats accepted");
  reg.counter(p + ".dropped_beats", &dropped_beats, "beats",
              "stream beats dropped (before start of frame or beyond the buffer)");
  reg.counter(p + ".bursts", &bursts, "bursts", "write bursts issued");
  reg.counter(p + ".bus_beats", &bus_beats, "beats", "write data beats on the memory map");
  reg.counter(p + ".busy_cycles", &busy_cycles, "cycles", "cycles with work queued or in flight");
  reg.counter(p + ".stream_wait_cycles", &stream_wait_cycles, "cycles",
              "cycles the channel waited for a beat on the input stream");
  reg.counter(p + ".fifo_full_cycles", &fifo_full_cycles, "cycles",
              "cycles a beat waited for data FIFO room (bus back-pressure)");
  reg.counter(p + ".issue_stall_cycles", &issue_stall_cycles, "cycles",
              "cycles a write burst waited for the address channel or the outstanding limit");
  reg.counter(p + ".resp_wait_cycles", &resp_wait_cycles, "cycles",
              "cycles all data was issued and write responses were awaited");
}

}  // namespace zvp
