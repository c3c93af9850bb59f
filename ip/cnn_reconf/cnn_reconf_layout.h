// Stream layouts of the reconfigurable CNN accelerator (thesis section 5.4.1, Figure 5.16), a
// source that streams a whole layer as DMA0 MM2S and DMA1 MM2S would, and a layer runner.
//
// Feature maps are plain arrays map-major, row-major: maps[(j * H + y) * W + x].
// Kernels are plain arrays [n][m][s][t]: kern[((n * M + m) * K + s) * K + t].
//
// Ifmap stream (64 bit): the ifmaps are taken in groups of T_M (the config's T_M of the layer's
// pattern: 8, 4 or 2 for K3, K5, K7 in the thesis's design). A beat carries 64/(8*T_M) consecutive raster positions of the group (1, 2 or 4);
// position p of a beat occupies bytes p*T_M .. p*T_M+T_M-1, byte m = ifmap mg*T_M + m. A frame is
// the H*W positions of one group, ceil(H*W*T_M/8) beats, TLAST on its last beat, whose unused
// bytes are zero (TKEEP clear). Ifmaps beyond M in the last group are sent as zeros.
// Weight stream (64 bit): per step the T_N*T_M*K*K coefficients in (n, s, t, m) order, m fastest
// (the homologous-coefficient packing of Figure 5.4), eight per beat, the last beat zero filled.
// Ofmap stream (T_N bytes, 64 bit for T_N = 8): one beat per output position, byte n = ofmap
// ng*T_N + n; the ofmap groups
// follow each other, TLAST at the end of each, TDEST = ng.
// Step order: for ng, for mg (the accumulation over the ifmap groups is innermost).
#pragma once
#include <cstdint>
#include <vector>

#include "ip/cnn_reconf/cnn_reconf_core.h"
#include "platform/sim/axis.h"
#include "platform/sim/cycle_engine.h"

namespace zvp {
namespace cnn_reconf {

// Beat q of the frame of ifmap group mg.
AxisBeat ifmap_beat(const std::vector<uint8_t>& maps, const CnnReconfLayer& l,
                    const CnnReconfConfig& c, unsigned mg, uint64_t q);
uint64_t ifmap_frame_beats(const CnnReconfLayer& l, const CnnReconfConfig& c);
// Beat q of the weight block of step (mg, ng).
AxisBeat kernel_beat(const std::vector<int8_t>& kern, const CnnReconfLayer& l,
                     const CnnReconfConfig& c, unsigned mg, unsigned ng, unsigned q);
unsigned kernel_step_beats(const CnnReconfLayer& l, const CnnReconfConfig& c);
// Ofmap beats back to maps [N][out_h][out_w].
std::vector<uint8_t> decode_ofmaps(const std::vector<AxisBeat>& beats, const CnnReconfLayer& l,
                                   const CnnReconfConfig& c);

// Streams the ifmap frames and the weight blocks of a layer in step order. The ifmap frames of the
// M groups are packed once (each is sent again for every ofmap group), the weight beats are
// computed when they are sent. One beat every `interval` cycles from `start` on each channel.
class LayerStreamer final : public Tickable {
 public:
  LayerStreamer(AxisFifo& ifmap, AxisFifo& kernel, const CnnReconfLayer& l, const CnnReconfConfig& c,
                const std::vector<uint8_t>& maps, const std::vector<int8_t>& kern,
                unsigned in_interval = 1, uint64_t in_start = 0, unsigned k_interval = 1,
                uint64_t k_start = 0);
  void tick(uint64_t cycle) override;
  bool idle() const override { return ifmap_done() && kernel_done(); }
  bool ifmap_done() const { return is_ >= steps_; }
  bool kernel_done() const { return ks_ >= steps_; }
  uint64_t first_ifmap_cycle = kNever, last_ifmap_cycle = 0, ifmap_beats_sent = 0;

 private:
  AxisFifo& in_;
  AxisFifo& kin_;
  CnnReconfLayer l_;
  CnnReconfConfig c_;
  unsigned mgs_, steps_, kbeats_;
  uint64_t fbeats_;
  const std::vector<uint8_t>& maps_;
  const std::vector<int8_t>& kern_;
  unsigned in_interval_, k_interval_;
  uint64_t in_start_, k_start_, in_next_ = 0, k_next_ = 0;
  unsigned is_ = 0, ks_ = 0, kq_ = 0;
  unsigned img_ = 0, kmg_ = 0, kng_ = 0;  // ifmap group of frame is_, groups of step ks_
  uint64_t iq_ = 0;
  std::vector<uint64_t> iwords_;   // [group][beat] ifmap data words
  uint64_t keep_full_ = 0, keep_end_ = 0;  // keep of a frame's beats and of its last one
};

struct LayerRun {
  uint64_t cycles = 0;       // engine cycles until the last ofmap beat was taken
  uint64_t busy_cycles = 0;  // the core's own count, and its breakdown:
  uint64_t shift_cycles = 0, hold_cycles = 0, in_starve_cycles = 0, kernel_wait_cycles = 0,
           drain_cycles = 0;
  std::vector<uint8_t> ofmaps;  // [N][out_h][out_w], empty when not kept
};
// Runs one layer through a core with unthrottled streams and returns the cycle counts (and the
// ofmaps when keep_output). Data are pseudo-random when maps/kern are empty (timing does not
// depend on the values).
LayerRun run_layer(const CnnReconfConfig& cfg, const CnnReconfLayer& l,
                   const std::vector<uint8_t>& maps = {}, const std::vector<int8_t>& kern = {},
                   bool keep_output = false);
// The cycles of the cycle core for a layer (the whole layer is simulated).
inline uint64_t measure_layer_cycles(const CnnReconfConfig& cfg, const CnnReconfLayer& l) {
  return run_layer(cfg, l).busy_cycles;
}

}  // namespace cnn_reconf
}  // namespace zvp
