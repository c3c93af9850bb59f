// Algorithmic model of the one-scan CCA (thesis section 4.5.1, Figure 4.12 and the Features
// Table rules of the text): a plain sequential function, independent of the cycle core, that
// returns the component list the accelerator reports for a frame.
#pragma once
#include <cstdint>
#include <vector>

#include "cca_onescan_types.h"

namespace zvp {

struct CcaOneScanResult {
  std::vector<CcaComponent> components;  // ascending label order, as on the results stream
  CcaSummary summary;
};

// pixels: cfg.height rows of cfg.width bytes, 0 or 255 (other bytes count as errors and are
// background). Uses cfg.width/height as the frame size, n_labels and the feature switches.
CcaOneScanResult cca_onescan_model(const uint8_t* pixels, const CcaOneScanConfig& cfg);

}  // namespace zvp
