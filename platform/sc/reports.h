// Message types of the platform. Bus misuse and model errors are reported with
// SC_REPORT_ERROR under these types; they are displayed and counted, not thrown, so one bad
// burst does not stop a simulation (its TLM response carries the error to the master).
#pragma once
#include <string>
#include <vector>

#include <systemc>

namespace zvp {

inline const std::vector<std::string>& report_types() {
  static const std::vector<std::string> t = {"zvp/ddr",     "zvp/axi_port", "zvp/gp", "zvp/axi_lite",
                                             "zvp/ps7",     "zvp/axi_dma",  "zvp/axi_vdma",
                                             "zvp/axi_cdma", "zvp/axi_timer", "zvp/accel",
                                             "zvp/stream"};
  return t;
}

inline void configure_reports() {
  for (const auto& t : report_types())
    sc_core::sc_report_handler::set_actions(t.c_str(), sc_core::SC_ERROR,
                                            sc_core::SC_DISPLAY | sc_core::SC_LOG);
}

inline int reported_errors() {
  int n = 0;
  for (const auto& t : report_types()) n += sc_core::sc_report_handler::get_count(t.c_str());
  return n;
}

}  // namespace zvp
