#include "cca_onescan_types.h"

#include <stdexcept>

#include "cca_onescan_regs.h"

namespace zvp {

namespace {
void reject(const std::string& key, unsigned v, const std::string& accepted) {
  throw std::invalid_argument("cca_onescan: " + key + " = " + std::to_string(v) + ", accepted " +
                              accepted);
}
}  // namespace

void CcaOneScanConfig::validate() const {
  // 16-bit coordinates in the records; the line buffer needs at least two columns.
  if (max_width < 2 || max_width > 16384) reject("max_width", max_width, "2..16384");
  if (max_height < 1 || max_height > 16384) reject("max_height", max_height, "1..16384");
  if (width < 2 || width > max_width)
    reject("width", width,
           "2..max_width (" + std::to_string(max_width) +
               "): frame larger "
               "than the configured maximum");
  if (height < 1 || height > max_height)
    reject("height", height,
           "1..max_height (" + std::to_string(max_height) +
               "): frame larger "
               "than the configured maximum");
  // Labels are nbl = log2(N_L) bits wide and travel in a 16-bit record field.
  if (n_labels < 4 || n_labels > 65536 || (n_labels & (n_labels - 1)) != 0)
    reject("n_labels", n_labels, "a power of two 4..65536 (e.g. 64, 128, 256)");
}

uint32_t CcaOneScanConfig::feature_bits() const {
  uint32_t f = cca_onescan_regs::kFeatureArea;
  if (bbox) f |= cca_onescan_regs::kFeatureBbox;
  if (centroid) f |= cca_onescan_regs::kFeatureCentroid;
  return f;
}

AxisBeat cca_encode_component(const CcaComponent& c) {
  AxisBeat b;
  b.keep = (1ull << kCcaRecordBytes) - 1;
  b.data[0] = (c.label & 0xFFFFu) | (static_cast<uint64_t>(c.area) << 32);
  b.data[1] = static_cast<uint64_t>(c.xmin) | (static_cast<uint64_t>(c.xmax) << 16) |
              (static_cast<uint64_t>(c.ymin) << 32) | (static_cast<uint64_t>(c.ymax) << 48);
  b.data[2] = c.sum_x;
  b.data[3] = c.sum_y;
  return b;
}

AxisBeat cca_encode_summary(const CcaSummary& s) {
  AxisBeat b;
  b.keep = (1ull << kCcaRecordBytes) - 1;
  b.last = true;
  b.data[0] = (static_cast<uint64_t>(s.flags & 0xFFFFu) << 16) |
              (static_cast<uint64_t>(s.components) << 32);
  b.data[1] = s.labels_used | (static_cast<uint64_t>(s.overflow_pixels) << 32);
  return b;
}

bool cca_is_summary(const AxisBeat& b) { return (b.data[0] & 0xFFFFu) == 0; }

CcaComponent cca_decode_component(const AxisBeat& b) {
  CcaComponent c;
  c.label = static_cast<uint32_t>(b.data[0] & 0xFFFFu);
  c.area = static_cast<uint32_t>(b.data[0] >> 32);
  c.xmin = static_cast<uint16_t>(b.data[1]);
  c.xmax = static_cast<uint16_t>(b.data[1] >> 16);
  c.ymin = static_cast<uint16_t>(b.data[1] >> 32);
  c.ymax = static_cast<uint16_t>(b.data[1] >> 48);
  c.sum_x = b.data[2];
  c.sum_y = b.data[3];
  return c;
}

CcaSummary cca_decode_summary(const AxisBeat& b) {
  CcaSummary s;
  s.flags = static_cast<uint32_t>((b.data[0] >> 16) & 0xFFFFu);
  s.components = static_cast<uint32_t>(b.data[0] >> 32);
  s.labels_used = static_cast<uint32_t>(b.data[1]);
  s.overflow_pixels = static_cast<uint32_t>(b.data[1] >> 32);
  return s;
}

}  // namespace zvp
