// Disparity-map refinement run on the PS, thesis section 3.2.3 (timed in section 3.4.2): the
// asymmetric uniqueness validity check, hole filling and the 5x5 median, with the semantics of
// the golden model in ip/stereo/stereo_algo.h (stereo_uniqueness_check, stereo_fill_holes,
// stereo_median5x5, stereo_refine), bit-exact, written as the plain C a Cortex-A9 would run and
// counting its instructions per class into a zvp::InstrMix as they execute:
//  - uniqueness: per row a byte table of hit flags (0, 1, 2+) indexed by the candidate column
//    c - d, cleared with word stores; two passes over the row;
//  - filling: one pass per row; a run of holes is scanned once and filled with the larger of the
//    valid disparities on either side (0 when there is none);
//  - median: Huang's sliding histogram (256 bins of 16 bit, one histogram per row, the window
//    slides one column per pixel: 5 removals + 5 insertions) with the running median and the
//    count of elements below it, so the median moves by a few bins per pixel on smooth maps.
//    Borders replicate the edge rows and columns, as in the golden model.
// Memory traffic: the map is read from DDR once (written there by the PL) and the result written
// back once; the tables and the five rows of the window stay in L1.
#pragma once
#include <cstdint>
#include <vector>

#include "platform/sim/cost_model.h"

namespace zvp {

constexpr uint8_t kRefineInvalid = 255;  // the same marker as kStereoInvalid of the stereo IP

void refine_uniqueness_check(uint8_t* disp, unsigned width, unsigned height, uint8_t invalid,
                             InstrMix& mix);
void refine_fill_holes(uint8_t* disp, unsigned width, unsigned height, uint8_t invalid,
                       InstrMix& mix);
void refine_median5x5(const uint8_t* in, uint8_t* out, unsigned width, unsigned height,
                      InstrMix& mix);
// Uniqueness check, filling, median of a width x height map; adds the DDR traffic of the map.
std::vector<uint8_t> refine_disparity(const std::vector<uint8_t>& disp, unsigned width,
                                      unsigned height, InstrMix& mix);

}  // namespace zvp
