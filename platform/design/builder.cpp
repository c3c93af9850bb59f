#include "platform/design/builder.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "platform/design/ip_catalog.h"
#include "platform/sc/elab_checks.h"
#include "platform/sc/reg_target.h"
#include "platform/sc/trace_probes.h"
#include "platform/sc/vcd_writer.h"
#include "platform/sim/output_file.h"
#include "platform/sim/stats.h"
#include "platform/sim/timeline.h"

namespace zvp {
namespace bd {

namespace {

std::vector<std::string> words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> v;
  for (std::string w; is >> w;) v.push_back(w);
  return v;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& w : v) s += (s.empty() ? "" : ", ") + w;
  return s;
}

std::string hex(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%08llX", static_cast<unsigned long long>(v));
  return b;
}

const std::vector<std::string> kPorts = {"hp0", "hp1", "hp2", "hp3", "acp"};

// The port names are validated against kPorts before these are used.
unsigned port_index(const std::string& p) { return ZynqPs::port_index(p); }
std::string port_title(unsigned i) { return ZynqPs::port_title(kPorts[i]); }

bool valid_name(const std::string& n, bool dots = false) {
  if (n.empty()) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || (dots && c == '.'))) return false;
  return true;
}

}  // namespace

std::string designs_dir() { return std::string(ZVP_SOURCE_DIR) + "/scenarios/designs"; }

struct System::Inst {
  std::string name, type, clock;
  std::vector<std::string> params;
  std::unique_ptr<IpBlock> block;
  IpInterfaces ifs;
  std::map<std::string, std::string> port;    // master interface -> PS port
  std::map<std::string, int> irq;             // interrupt output -> IRQ_F2P line
  std::map<std::string, std::string> stream;  // stream port -> stream name
  uint64_t base = 0, range = 0;
  int master_id = -1;
};

struct System::Stream {
  std::string name;
  unsigned depth = 32, sync_stages = 2;
  bool cdc = false;
  std::string from, from_port, to, to_port;  // producer / consumer instance and port
  unsigned width = 0;
  AxisFifo* in = nullptr;   // the producer's side
  AxisFifo* out = nullptr;  // the consumer's side
  AxisCdc* conv = nullptr;
};

System::System(Config& cfg, const SystemArgs& args) : cfg_(&cfg) {
  zp_.read(cfg);
  read_design(cfg, args);
  elaborate(cfg);
  add_design_check(this, [this] { check_design(); });
}

System::~System() { remove_design_checks(this); }

void System::read_design(Config& c, const SystemArgs& args) {
  const std::string file = c.get_input_file(
      "bd.file", args.default_design,
      "block design loaded under the config's own [bd...] keys (scenarios/designs/*.ini)");
  if (!file.empty()) c.load_defaults(file);
  c.get_string("bd.name", "", {}, "the design's name");
  xp_file_ = c.get_output_file("bd.xparameters_file", "",
                               "write the design's parameter table as a C header (xparameters.h)");
  const std::vector<std::string> inst_names =
      words(c.get_string("bd.instances", "", {}, "IP instances, in elaboration order"));
  const std::vector<std::string> stream_names =
      words(c.get_string("bd.streams", "", {}, "AXI4-Stream connections"));
  clocks_ = words(c.get_string("bd.clocks", "", {}, "PL clocks"));
  if (inst_names.empty()) c.fail("bd.instances", "a block design needs at least one IP instance");
  for (const auto& n : inst_names)
    if (!valid_name(n)) c.fail("bd.instances", "instance name '" + n + "': accepted letters, digits and '_'");
  for (const auto& ck : clocks_)
    if (!valid_name(ck)) c.fail("bd.clocks", "clock name '" + ck + "': accepted letters, digits and '_'");
  const std::vector<std::string> types = ip_types();
  std::vector<std::string> port_names = kPorts;
  std::vector<std::string> stream_choice = stream_names;
  stream_choice.insert(stream_choice.begin(), "");
  std::vector<std::string> port_choice = port_names;
  port_choice.insert(port_choice.begin(), "");

  // Pass 1: type, clock and port of every instance.
  std::vector<std::string> inst_port;
  for (const auto& n : inst_names) {
    if (index_.count(n)) c.fail("bd.instances", "instance '" + n + "' is listed twice");
    auto in = std::make_unique<Inst>();
    Inst& I = *in;
    I.name = n;
    const std::string s = "bd." + n;
    if (!c.has_value(s + ".type"))
      c.fail(s + ".type", "missing: the IP type of instance '" + n + "' (one of " + join(types) + ")");
    I.type = c.get_string(s + ".type", "", types, "IP type");
    if (clocks_.empty()) c.fail("bd.clocks", "the design has no PL clock for instance '" + n + "'");
    I.clock = c.get_string(s + ".clock", clocks_.front(), clocks_, "the PL clock it runs on");
    I.params = words(c.get_string(s + ".params", n, {},
                                  "config sections of its parameters, later ones override earlier ones"));
    if (I.params.empty()) c.fail(s + ".params", "name at least one config section");
    for (const auto& sec : I.params)
      if (!valid_name(sec, true))
        c.fail(s + ".params", "section '" + sec + "': accepted letters, digits, '_' and '.'");
    inst_port.push_back(c.get_string(s + ".m_axi", "", port_choice,
                                     "PS slave port of its AXI masters (empty: no masters)"));
    index_[n] = insts_.size();
    insts_.push_back(std::move(in));
  }

  // Clock frequencies: bd.clock.<c>.mhz when the config gives it; else a clock given for a
  // port its masters drive (hpN.clock_mhz); else the design file's value; else the default
  // clock of that port.
  for (const auto& ck : clocks_) {
    const std::string key = "bd.clock." + ck + ".mhz";
    std::string given_port, any_port;
    double given_f = 0, any_f = 0;
    for (size_t i = 0; i < insts_.size(); ++i) {
      if (insts_[i]->clock != ck || inst_port[i].empty()) continue;
      const std::string pk = inst_port[i] + ".clock_mhz";
      const unsigned p = port_index(inst_port[i]);
      const double pf = p < 4 ? zp_.hp[p].clock_mhz : zp_.acp.clock_mhz;
      if (any_port.empty()) any_port = pk, any_f = pf;
      if (!c.has(pk)) continue;
      if (!given_port.empty() && pf != given_f && !c.has(key))
        c.fail(pk, "the masters on " + port_title(p) + " and on " + given_port.substr(0, given_port.find('.')) +
                       " share clock '" + ck + "' but the two ports are given different clocks (" + given_port +
                       " = " + std::to_string(given_f) + "): set " + key);
      if (given_port.empty()) given_port = pk, given_f = pf;
    }
    double f = 0;
    if (c.has(key) || given_port.empty()) {
      if (!c.has_value(key) && any_port.empty())
        c.fail(key, "missing: the frequency of PL clock '" + ck + "' in MHz");
      f = c.get_double(key, any_f, 1, 1000, "PL clock frequency, MHz");
      if (!c.has_value(key)) c.set_effective(key, f, "the default clock of " + any_port.substr(0, any_port.find('.')));
    } else {
      c.get_double(key, given_f, 1, 1000, "PL clock frequency, MHz");
      f = given_f;
      c.set_effective(key, f, "follows " + given_port + ", the port its masters drive");
    }
    mhz_[ck] = f;
  }

  // Pass 2: parameters, interfaces and their connections.
  int next_master = 0;
  for (size_t i = 0; i < insts_.size(); ++i) {
    Inst& I = *insts_[i];
    const std::string& n = I.name;
    const std::string s = "bd." + n;
    const std::string& all_port = inst_port[i];
    const SlavePortParams* port = all_port.empty() ? nullptr
                                  : port_index(all_port) < 4 ? &zp_.hp[port_index(all_port)]
                                                             : &zp_.acp;
    I.block = make_ip(I.type);
    const std::map<std::string, std::any> none;
    auto ait = args.args.find(n);
    IpSetup setup(c, n, I.params, zp_, mhz_[I.clock], port, ait == args.args.end() ? none : ait->second);
    I.block->configure(setup);
    I.ifs = setup.ifs;
    for (const auto& m : I.ifs.masters) {
      const std::string p = c.get_string(s + "." + m, all_port, port_choice,
                                         "PS slave port of its " + m + " (default: m_axi)");
      if (p.empty())
        c.fail(s + ".m_axi", "instance '" + n + "' (" + I.type + ") has AXI master " + m +
                                 ": connect it to one of " + join(port_names));
      I.port[m] = p;
    }
    if (!I.ifs.masters.empty()) I.master_id = next_master++;
    for (const auto& m : I.ifs.masters) {
      const unsigned p = port_index(I.port[m]);
      const SlavePortParams& sp = p < 4 ? zp_.hp[p] : zp_.acp;
      if (I.ifs.max_burst_beats) check_port_burst(c, I.ifs.burst_key, I.ifs.max_burst_beats, sp, port_title(p));
    }
    for (const auto& r : I.ifs.regions)
      regions_.push_back({"instance '" + n + "''s region", r.key, {n}, r.base, r.bytes, false});
    if (I.ifs.slave) {
      const std::string bk = s + ".base";
      if (!c.has_value(bk))
        c.fail(bk, "missing: instance '" + n + "' has an AXI4-Lite slave, give its address in the GP0 window");
      I.range = static_cast<uint64_t>(c.get_addr(s + ".range", static_cast<int64_t>(I.ifs.slave_range),
                                                 0x1000, 0x40000000, "address window size"));
      if (I.range & (I.range - 1)) c.fail(s + ".range", "must be a power of two");
      // The PS master port's window: M_AXI_GP0 on the Zynq-7000, M_AXI_HPM0_FPD on the ZynqMP.
      const bool mp = zp_.family == "zynqmp";
      const uint64_t lo = mp ? 0xA0000000ull : 0x40000000ull, hi = mp ? 0xAFFFFFFFull : 0x7FFFFFFFull;
      const std::string win = mp ? "M_AXI_HPM0_FPD window" : "M_AXI_GP0 window";
      I.base = static_cast<uint64_t>(c.get_addr(bk, 0, static_cast<int64_t>(lo), static_cast<int64_t>(hi),
                                                "AXI4-Lite base address (" + win + ")"));
      if (I.base % I.range) c.fail(bk, "must be a multiple of its window size " + hex(I.range));
      if (I.base + I.range > hi + 1) c.fail(bk, "window ends past the " + win + " (" + hex(hi) + ")");
    }
    for (const auto& q : I.ifs.irqs) {
      const int line = static_cast<int>(
          c.get_int(s + "." + q, -1, -1, 15, "IRQ_F2P line of its " + q + " (-1: not connected)"));
      if (line >= 0) I.irq[q] = line;
    }
    for (const auto& sp : I.ifs.streams) {
      const std::string v = c.get_string(s + "." + sp.name, "", stream_choice,
                                         std::string(sp.output ? "stream it drives from " : "stream into ") + sp.name);
      if (v.empty() && sp.required)
        c.fail(s + "." + sp.name, "stream port of instance '" + n + "' left unconnected: name one of bd.streams (" +
                                      join(stream_names) + ")");
      if (!v.empty()) I.stream[sp.name] = v;
    }
  }

  // Address map and interrupt lines.
  for (size_t i = 0; i < insts_.size(); ++i) {
    const Inst& a = *insts_[i];
    if (!a.ifs.slave) continue;
    for (size_t j = 0; j < i; ++j) {
      const Inst& b = *insts_[j];
      if (b.ifs.slave && a.base < b.base + b.range && b.base < a.base + a.range)
        c.fail("bd." + a.name + ".base", "window " + hex(a.base) + "-" + hex(a.base + a.range - 1) +
                                             " overlaps instance '" + b.name + "' at " + hex(b.base) + "-" +
                                             hex(b.base + b.range - 1));
    }
  }
  std::map<int, std::string> line_user;
  for (const auto& in : insts_)
    for (const auto& q : in->irq) {
      auto it = line_user.find(q.second);
      if (it != line_user.end())
        c.fail("bd." + in->name + "." + q.first, "IRQ_F2P[" + std::to_string(q.second) +
                                                     "] is already driven by " + it->second);
      line_user[q.second] = in->name + "." + q.first;
    }

  // Streams: one producer, one consumer, one width, one clock unless converted.
  for (const auto& sn : stream_names) {
    auto st = std::make_unique<Stream>();
    st->name = sn;
    const std::string k = "bd.stream." + sn;
    st->depth = static_cast<unsigned>(c.get_int(k + ".depth", args.default_stream_depth, 1, 65536,
                                                "FIFO depth, beats"));
    st->cdc = c.get_bool(k + ".cdc", false, "asynchronous FIFO between two clocks (AXI4-Stream clock converter)");
    if (st->cdc)
      st->sync_stages = static_cast<unsigned>(c.get_int(k + ".sync_stages", 2, 1, 8, "synchroniser stages"));
    unsigned wout = 0, win = 0;
    for (const auto& in : insts_)
      for (const auto& sp : in->ifs.streams) {
        auto it = in->stream.find(sp.name);
        if (it == in->stream.end() || it->second != sn) continue;
        std::string& inst = sp.output ? st->from : st->to;
        if (!inst.empty())
          c.fail("bd." + in->name + "." + sp.name, "stream '" + sn + "' already has a " +
                                                       (sp.output ? "producer: " : "consumer: ") + inst +
                                                       " (one of each per stream)");
        inst = in->name;
        (sp.output ? st->from_port : st->to_port) = sp.name;
        (sp.output ? wout : win) = sp.width_bytes;
      }
    if (st->from.empty() || st->to.empty())
      c.fail("bd.streams", "stream '" + sn + "' has no " + (st->from.empty() ? "producer" : "consumer") +
                               ": connect an instance's " + (st->from.empty() ? "output" : "input") +
                               " stream port to it");
    if (wout != win)
      c.fail("bd." + st->to + "." + st->to_port,
             "stream '" + sn + "' is " + std::to_string(wout * 8) + " bits wide at " + st->from + "." +
                 st->from_port + " and " + std::to_string(win * 8) + " bits at " + st->to + "." + st->to_port +
                 ": the widths must match (no width converter in the design)");
    st->width = wout;
    const std::string& ca = insts_[index_[st->from]]->clock;
    const std::string& cb = insts_[index_[st->to]]->clock;
    if (ca != cb && !st->cdc)
      c.fail(k + ".cdc", "stream '" + sn + "' crosses from clock '" + ca + "' (" + st->from + ") to '" + cb +
                             "' (" + st->to + "): set cdc = true (an AXI4-Stream clock converter)");
    streams_.push_back(std::move(st));
  }

  // Every HP/ACP port runs on the clock of its masters.
  for (unsigned p = 0; p < kPorts.size(); ++p) {
    std::string clock, who;
    for (const auto& in : insts_)
      for (const auto& m : in->port) {
        if (port_index(m.second) != p) continue;
        if (clock.empty()) clock = in->clock, who = in->name;
        else if (clock != in->clock)
          c.fail("bd." + in->name + ".m_axi",
                 port_title(p) + " has masters on clock '" + clock + "' (" + who + ") and '" + in->clock + "' (" +
                     in->name + "): one port, one ACLK (an AXI clock converter is not modelled)");
      }
    if (clock.empty()) continue;
    const std::string key = kPorts[p] + ".clock_mhz";
    SlavePortParams& sp = p < 4 ? zp_.hp[p] : zp_.acp;
    const double f = mhz_[clock];
    if (c.has(key) && sp.clock_mhz != f)
      c.fail(key, port_title(p) + "_ACLK is the clock of its masters, '" + clock + "' (bd.clock." + clock +
                      ".mhz = " + std::to_string(f) + "): set that clock, or leave this key out");
    sp.clock_mhz = f;
    c.set_effective(key, f, "follows bd.clock." + clock + ".mhz, the clock of its masters");
  }
}

void System::elaborate(Config& c) {
  const unsigned quantum = static_cast<unsigned>(
      c.get_int("sim.quantum_cycles", 256, 1, 1 << 20, "max cycles a domain runs ahead"));
  ps_ = std::make_unique<ZynqPs>("ps", zp_);
  // A clock domain for every clock a cycle-stepped block runs on.
  for (const auto& ck : clocks_) {
    bool used = false;
    for (const auto& in : insts_) used |= in->clock == ck && in->ifs.cycle_stepped;
    if (!used) continue;
    domains_[ck] = std::make_unique<ClockDomain>(ck.c_str(), mhz_[ck], quantum);
    domain_order_.push_back(ck);
  }
  for (auto& st : streams_) {
    ClockDomain& src = domain(insts_[index_[st->from]]->clock);
    ClockDomain& dst = domain(insts_[index_[st->to]]->clock);
    if (st->cdc) {
      cdcs_.push_back(std::make_unique<AxisCdc>(st->name, src, dst, st->width, st->depth, st->sync_stages));
      st->conv = cdcs_.back().get();
      st->in = &st->conv->s_axis();
      st->out = &st->conv->m_axis();
    } else {
      st->in = st->out = &src.engine().make_fifo(st->name, st->width, st->depth);
    }
  }
  for (auto& in : insts_) {
    Inst& I = *in;
    auto dit = domains_.find(I.clock);
    ClockDomain* dom = dit == domains_.end() ? nullptr : dit->second.get();
    IpBuild b(I.name, dom, mhz_[I.clock], I.master_id, [this, &I](const std::string& port) -> AxisFifo* {
      auto it = I.stream.find(port);
      if (it == I.stream.end()) return nullptr;
      for (auto& st : streams_)
        if (st->name == it->second) return st->from == I.name && st->from_port == port ? st->in : st->out;
      return nullptr;
    });
    I.block->build(b);
  }
  // Every stream's occupancy in the report's time series.
  for (auto& st : streams_)
    series_stream(domain(insts_[index_[st->to]]->clock), *st->out, st->conv, st->name);
  // The timeline's view of the IPs' state machines and of the streams.
  if (Timeline::active()) {
    for (auto& in : insts_)
      if (domains_.count(in->clock))
        for (const auto& p : in->block->probes()) timeline_state(*domains_[in->clock], in->name, p);
    for (auto& st : streams_)
      timeline_stream(domain(insts_[index_[st->from]]->clock), *st->in, domain(insts_[index_[st->to]]->clock),
                      *st->out, st->name);
  }
  // The interconnect in front of each PS port: direct for one master, an N:1 crossbar else.
  for (unsigned p = 0; p < kPorts.size(); ++p) {
    std::vector<std::pair<Inst*, std::string>> ms;
    for (auto& in : insts_)
      for (const auto& m : in->ifs.masters)
        if (port_index(in->port[m]) == p) ms.emplace_back(in.get(), m);
    if (ms.empty()) continue;
    auto& target = p < 4 ? ps_->s_axi_hp[p].s_axi : ps_->s_axi_acp.s_axi;
    const sc_core::sc_time period(1e6 / mhz_[ms.front().first->clock], sc_core::SC_PS);
    if (ms.size() == 1) {
      ms[0].first->block->master(ms[0].second).bind(target);
      ms[0].first->block->set_lookahead(ms[0].second, ps_->lookahead(p));
      ms[0].first->block->set_ps_port(ms[0].second, p < 4 ? ps_->s_axi_hp[p] : ps_->s_axi_acp);
      continue;
    }
    merges_.push_back(std::make_unique<AxiMerge>((kPorts[p] + "_merge").c_str(), period));
    AxiMerge& mg = *merges_.back();
    for (auto& m : ms) {
      m.first->block->master(m.second).bind(mg.s_axi);
      m.first->block->set_lookahead(m.second, ps_->lookahead(p) + period);
    }
    mg.m_axi.bind(target);
  }
  // GP0 address map, interrupts, parameter table.
  std::map<std::string, unsigned> device_id;
  for (auto& in : insts_) {
    Inst& I = *in;
    std::string canon;  // the canonical name of an IP with a Xilinx driver (AXIDMA_0)
    if (I.ifs.slave) {
      RegTarget* t = I.block->slave();
      if (!t) throw std::logic_error("IP type " + I.type + " declares a slave but has none");
      ps_->m_axi_gp0.map(I.base, I.range, I.name);
      ps_->m_axi_gp0.m_axi.bind(t->s_axi_lite);
      xp_.set(XParams::key(I.name, "BASEADDR"), I.base);
      xp_.set(XParams::key(I.name, "HIGHADDR"), I.base + I.range - 1);
      const unsigned id = device_id[I.type]++;
      xp_.set(XParams::key(I.name, "DEVICE_ID"), id);
      const std::string drv = I.block->driver_name();
      if (!drv.empty()) {
        canon = drv + "_" + std::to_string(id);
        std::vector<std::pair<std::string, uint64_t>> ps = I.block->driver_params();
        ps.insert(ps.begin(), {{"BASEADDR", I.base}, {"HIGHADDR", I.base + I.range - 1}, {"DEVICE_ID", id}});
        for (const auto& kv : ps) {
          xp_.set(XParams::key(I.name, kv.first), kv.second);
          xp_.set(XParams::key(canon, kv.first), kv.second);
        }
        xp_.set("XPAR_X" + drv + "_NUM_INSTANCES", id + 1);
      }
    }
    std::map<std::string, sc_core::sc_signal<bool>*> lines;
    for (const auto& q : I.ifs.irqs)
      if (!I.irq.count(q))
        xp_.unconnected("XPAR_FABRIC_" + XParams::upper(I.name) + "_" + XParams::upper(q) + "_INTR",
                        "bd." + I.name + "." + q);
    for (const auto& q : I.irq) {
      lines[q.first] = &ps_->irq_f2p[static_cast<unsigned>(q.second)];
      xp_.set("XPAR_FABRIC_" + XParams::upper(I.name) + "_" + XParams::upper(q.first) + "_INTR",
              ZynqPs::gic_id(static_cast<unsigned>(q.second)));
      if (!canon.empty())
        xp_.set("XPAR_FABRIC_" + canon + "_" + XParams::upper(q.first) + "_VEC_ID",
                ZynqPs::gic_id(static_cast<unsigned>(q.second)));
      irq_names_.emplace_back(static_cast<unsigned>(q.second), I.name + "_" + q.first);
    }
    if (!lines.empty()) I.block->connect_irqs(lines);
  }
  std::sort(irq_names_.begin(), irq_names_.end());
  if (!xp_file_.empty()) {
    std::ostringstream os;
    xp_.write_header(os);
    const std::string why = write_file_atomic(xp_file_, os.str());
    if (!why.empty()) throw std::runtime_error("cannot write bd.xparameters_file '" + xp_file_ + "': " + why);
  }
  // Every domain respects the CPU's horizon: those of blocks with a slave or an interrupt
  // because a register access must land on its cycle, the others (a camera's or a display's
  // pixel clock) because the run ends where the firmware returns and no domain may have
  // stepped past that instant.
  for (const auto& ck : domain_order_) ps_->attach_domain(*domains_[ck]);
}

IpBlock& System::block(const std::string& inst) {
  auto it = index_.find(inst);
  if (it == index_.end()) throw std::logic_error("bd::System: no instance '" + inst + "'");
  return *insts_[it->second]->block;
}

std::vector<std::string> System::instances_of(const std::string& type) const {
  std::vector<std::string> v;
  for (const auto& in : insts_)
    if (in->type == type) v.push_back(in->name);
  return v;
}

const std::string& System::type_of(const std::string& inst) const { return insts_.at(index_.at(inst))->type; }
const std::string& System::clock_of(const std::string& inst) const {
  return insts_.at(index_.at(inst))->clock;
}

ClockDomain& System::domain(const std::string& clock) {
  auto it = domains_.find(clock);
  if (it == domains_.end()) throw std::logic_error("bd::System: no clock domain '" + clock + "'");
  return *it->second;
}

double System::clock_mhz(const std::string& clock) const { return mhz_.at(clock); }

std::string System::port_of(const std::string& inst, const std::string& master) const {
  const Inst& I = *insts_.at(index_.at(inst));
  if (I.port.empty()) return "";
  return master.empty() ? I.port.begin()->second : I.port.at(master);
}

AxisFifo& System::stream(const std::string& name) {
  for (auto& st : streams_)
    if (st->name == name) return *st->out;
  throw std::logic_error("bd::System: no stream '" + name + "'");
}

void System::register_stats(StatsRegistry& reg) const {
  ps_->register_stats(reg);
  for (const auto& in : insts_) in->block->register_stats(reg, "ips." + in->name);
  for (const auto& st : streams_) {
    const std::string p = "streams." + st->name;
    if (st->conv) {
      // The converter, and the FIFO on each side of it (in the source and destination clocks).
      st->conv->register_stats(reg, p);
      st->in->register_stats(reg, p + ".s_axis");
      st->out->register_stats(reg, p + ".m_axis");
    } else {
      st->in->register_stats(reg, p);
    }
  }
  for (const auto& ck : domain_order_) domains_.at(ck)->register_stats(reg, "sim." + ck);
}

void System::trace(sc_core::sc_trace_file* tf) {
  for (const auto& ck : domain_order_) domains_[ck]->set_tracing(true);
  ps_->trace(tf);
  for (auto& in : insts_) in->block->trace(tf, in->name);
  // Every stream's TVALID at its producer, as "<stream>_tvalid".
  stream_tvalid_ = std::make_unique<sc_core::sc_vector<sc_core::sc_signal<bool>>>("stream_tvalid", streams_.size());
  for (size_t i = 0; i < streams_.size(); ++i) {
    AxisFifo* f = streams_[i]->in;
    sc_core::sc_signal<bool>* sig = &(*stream_tvalid_)[i];
    domain(insts_[index_[streams_[i]->from]]->clock).add_trace_hook([f, sig] { sig->write(f->tvalid_last()); });
    sc_core::sc_trace(tf, *sig, streams_[i]->name + "_tvalid");
  }
  for (const auto& q : irq_names_)
    sc_core::sc_trace(tf, ps_->irq_f2p[q.first], "irq_f2p_" + std::to_string(q.first) + "_" + q.second);
  if (auto* w = dynamic_cast<VcdWriter*>(tf)) {
    for (auto& in : insts_)
      if (domains_.count(in->clock))
        for (const auto& p : in->block->probes()) vcd_state(*domains_[in->clock], *w, in->name, p);
    for (auto& st : streams_) vcd_stream(domain(insts_[index_[st->to]]->clock), *w, *st->out, st->name);
  }
}

void System::declare_dram_region(const std::string& what, uint64_t base, uint64_t bytes, const std::string& key,
                                 const std::vector<std::string>& masters) {
  for (const auto& m : masters)
    if (!index_.count(m)) throw std::logic_error("bd::System: region '" + what + "' of unknown instance '" + m + "'");
  regions_.push_back({what, key, masters, base, bytes, true});
}

void System::declare_interval(const std::string& timer, double span_s, const std::string& what) {
  if (!index_.count(timer) || !insts_[index_[timer]]->ifs.counter_bits)
    throw std::logic_error("bd::System: interval '" + what + "' of '" + timer + "', not a counter instance");
  intervals_.push_back({timer, what, span_s});
}

const std::string& System::counter_key(const std::string& timer) const {
  const Inst& I = *insts_.at(index_.at(timer));
  if (!I.ifs.counter_bits) throw std::logic_error("bd::System: '" + timer + "' has no counter");
  return I.ifs.counter_key;
}

void System::check_design() {
  Config& c = *cfg_;
  auto name = [](const Region& r) {
    return r.what + (r.key.empty() ? "" : " (" + r.key + ")") + " [" + hex(r.base) + ", " + hex(r.base + r.bytes) + ")";
  };
  // A region outside the window its ports would forward with any DRAM is its key's fault.
  for (const Region& r : regions_)
    for (const auto& in : r.masters)
      for (const auto& m : insts_[index_[in]]->port) {
        const unsigned p = port_index(m.second);
        SlavePortParams sp = p < 4 ? zp_.hp[p] : zp_.acp;
        sp.size = std::max(sp.size, sp.size_max);
        if (r.key.empty() && (r.base < sp.base || r.base + r.bytes > sp.base + sp.size))
          throw std::logic_error("bd::System: the firmware's " + name(r) + " lies outside " + port_title(p));
        if (!r.key.empty()) check_port_region(c, r.key, r.base, r.bytes, sp, port_title(p));
      }
  // The DRAM holds every region: the size needed covers the highest end.
  const uint64_t dram = zp_.ddr.size_bytes;
  uint64_t need = 0;
  std::string past;
  for (const Region& r : regions_)
    if (r.base + r.bytes > dram) {
      need = std::max(need, r.base + r.bytes);
      past += (past.empty() ? "" : ", ") + name(r);
    }
  if (need) {
    char b[120];
    std::snprintf(b, sizeof b, "; accepted at least %llu MiB",
                  static_cast<unsigned long long>((need + (1ull << 20) - 1) >> 20));
    c.fail("ddr.size_mb", past + ": past the end of the DRAM (" + std::to_string(dram >> 20) + " MiB)" + b);
  }
  // The system's buffers are disjoint.
  for (size_t i = 0; i < regions_.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      const Region &a = regions_[i], &b = regions_[j];
      if (!a.declared || !b.declared || !(a.base < b.base + b.bytes && b.base < a.base + a.bytes)) continue;
      const std::string& key = !a.key.empty() ? a.key : b.key;
      if (key.empty()) throw std::logic_error("bd::System: the firmware's " + name(a) + " overlaps " + name(b));
      c.fail(key, name(a) + " overlaps " + name(b) + "; accepted disjoint buffers");
    }
  for (const Interval& t : intervals_) {
    const Inst& I = *insts_[index_[t.timer]];
    check_counter_span(c, I.ifs.counter_key, I.ifs.counter_bits, mhz_[I.clock], t.span_s, t.what);
  }
}

double System::time_bound_ms() const {
  double t = 0;
  for (const auto& in : insts_) t = std::max(t, in->block->time_bound_ms());
  return t;
}

}  // namespace bd
}  // namespace zvp
