find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test source; gtest_discover_tests runs every test in its own process
# (a SystemC simulation can be elaborated once per process).
function(zvp_add_test src)
  get_filename_component(_name ${src} NAME_WE)
  add_executable(${_name} ${src})
  target_link_libraries(${_name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${_name} PRIVATE ZVP_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
                                              ZVP_BUILD_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB _unit_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
foreach(_t ${_unit_tests})
  zvp_add_test(${_t} zvp_sim)
endforeach()

# Tests that live beside an IP: ip/<name>/tests/*.cpp, linked to zvp_ip_<name>.
foreach(_ip ${ZVP_IP_LIST})
  set(_d ${CMAKE_SOURCE_DIR}/ip/${_ip})
  file(GLOB _ip_tests ${_d}/tests/*.cpp)
  foreach(_t ${_ip_tests})
    zvp_add_test(${_t} zvp_ip_${_ip} zvp_sim zvp_opencv)
  endforeach()
endforeach()
