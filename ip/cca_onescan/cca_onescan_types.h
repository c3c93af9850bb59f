// Configuration, component record and AXI4-Stream result format of the one-scan CCA
// accelerator (thesis section 4.5). Shared by the cycle core, the algorithmic model, the
// SystemC shell and the firmware that decodes the results packet.
#pragma once
#include <cstdint>
#include <string>

#include "platform/sim/axis.h"

namespace zvp {

struct CcaOneScanConfig {
  // Synthesis-time maxima: the line buffer holds max_width labels; coordinates are 16 bit.
  unsigned max_width = 640;
  unsigned max_height = 480;
  // Reset values of the WIDTH/HEIGHT registers (the frame size used unless firmware changes it).
  unsigned width = 640;
  unsigned height = 480;
  // N_L: table depth of the Translator LUT and the Features Table. Label 0 is background,
  // so N_L - 1 provisional labels can be assigned per frame. Powers of two 4..65536.
  unsigned n_labels = 256;
  // The area is always computed (it also marks a live Features Table entry).
  bool bbox = true;
  bool centroid = true;

  // Throws std::invalid_argument naming the parameter, its value and the accepted range.
  void validate() const;
  uint32_t feature_bits() const;
};

// One connected component as the accelerator reports it. label is the provisional label that
// holds the component's Features Table entry (the smallest label merged into it, i.e. the
// label of its first pixel in raster order). Disabled features read 0.
struct CcaComponent {
  uint32_t label = 0;
  uint32_t area = 0;
  uint16_t xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  uint64_t sum_x = 0, sum_y = 0;  // centroid = sum / area
  bool operator==(const CcaComponent& o) const {
    return label == o.label && area == o.area && xmin == o.xmin && xmax == o.xmax &&
           ymin == o.ymin && ymax == o.ymax && sum_x == o.sum_x && sum_y == o.sum_y;
  }
  bool operator!=(const CcaComponent& o) const { return !(*this == o); }
};

// The trailer record that closes every results packet.
struct CcaSummary {
  uint32_t components = 0;       // component records before the trailer
  uint32_t labels_used = 0;      // provisional labels assigned
  uint32_t overflow_pixels = 0;  // foreground pixels dropped for lack of a label
  uint32_t flags = 0;            // kSummary* bits
  bool operator==(const CcaSummary& o) const {
    return components == o.components && labels_used == o.labels_used &&
           overflow_pixels == o.overflow_pixels && flags == o.flags;
  }
};
constexpr uint32_t kSummaryOverflow = 1u << 0;
constexpr uint32_t kSummaryPixelErr = 1u << 1;
constexpr uint32_t kSummaryTlastErr = 1u << 2;

// Results stream (m_axis): 32-byte beats, one per component in ascending label order, then one
// trailer beat with TLAST. Lanes are 64-bit little-endian words of TDATA:
//   component: lane0 = label[15:0] | area[63:32]; lane1 = xmin[15:0] xmax[31:16] ymin[47:32]
//              ymax[63:48]; lane2 = sum_x; lane3 = sum_y
//   trailer:   lane0 = 0[15:0] | flags[31:16] | components[63:32];
//              lane1 = labels_used[31:0] | overflow_pixels[63:32]; lane2 = lane3 = 0
// A trailer is recognised by label 0 (real labels start at 1).
constexpr unsigned kCcaRecordBytes = 32;
AxisBeat cca_encode_component(const CcaComponent& c);
AxisBeat cca_encode_summary(const CcaSummary& s);
bool cca_is_summary(const AxisBeat& b);
CcaComponent cca_decode_component(const AxisBeat& b);
CcaSummary cca_decode_summary(const AxisBeat& b);

// Input pixel encoding (s_axis, 8-bit beats): 0 = background, 255 = foreground, as the thesis
// assumes; any other byte is an error (STATUS.PIXEL_ERR) and is processed as background.
constexpr uint8_t kCcaBackground = 0;
constexpr uint8_t kCcaForeground = 255;

}  // namespace zvp
