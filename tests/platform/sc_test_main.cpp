// main for tests that elaborate a SystemC model: the kernel's main() calls sc_main().
// Each test elaborates its own model, so ctest runs every test in its own process.
#include <cstdlib>

#include <gtest/gtest.h>
#include <systemc>

#include "platform/sc/reports.h"

int sc_main(int argc, char* argv[]) {
  ::testing::InitGoogleTest(&argc, argv);
  // Femtoseconds: clock periods such as 1/150 MHz stay exact to well below a cycle.
  sc_core::sc_set_time_resolution(1, sc_core::SC_FS);
  zvp::configure_reports();
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  return RUN_ALL_TESTS();
}

namespace {
const bool kNoBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0) == 0;
}
