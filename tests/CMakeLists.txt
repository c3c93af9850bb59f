find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test source; gtest_discover_tests runs every test in its own process
# (a SystemC simulation can be elaborated once per process).
function(zvp_add_test src)
  get_filename_component(_name ${src} NAME_WE)
  add_executable(${_name} ${src})
  target_link_libraries(${_name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${_name} PRIVATE ZVP_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
                                              ZVP_BUILD_DIR="${CMAKE_BINARY_DIR}"
                                              ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                              ZVP_PYTHON3="${ZVP_PYTHON3}")
  gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB _unit_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
list(FILTER _unit_tests EXCLUDE REGEX "test_(image_read|reproduce_runs)[.]cpp$")
foreach(_t ${_unit_tests})
  zvp_add_test(${_t} zvp_sim)
endforeach()
# The image reader against OpenCV's decoders as the reference.
zvp_add_test(${CMAKE_CURRENT_SOURCE_DIR}/unit/test_image_read.cpp zvp_image zvp_opencv_codecs)

# The run scheduling of reproduce (its own sources, not a library).
zvp_add_test(${CMAKE_CURRENT_SOURCE_DIR}/unit/test_reproduce_runs.cpp zvp_sim nlohmann_json::nlohmann_json)
target_sources(test_reproduce_runs PRIVATE ${CMAKE_SOURCE_DIR}/scenarios/common/reproduce_runs.cpp)
target_compile_definitions(test_reproduce_runs PRIVATE ZVP_ARM_FIRMWARE_DIR="" ZVP_ISS_BUILD=0)

# Tests that live beside an IP: ip/<name>/tests/*.cpp, linked to zvp_ip_<name>.
foreach(_ip ${ZVP_IP_LIST})
  set(_d ${CMAKE_SOURCE_DIR}/ip/${_ip})
  file(GLOB _ip_tests ${_d}/tests/*.cpp)
  foreach(_t ${_ip_tests})
    zvp_add_test(${_t} zvp_ip_${_ip} zvp_sim zvp_image zvp_opencv_codecs)
  endforeach()
endforeach()

# SystemC tests: sc_main runs the gtest cases; one elaboration per process. They may use any
# IP core or shell and the firmware kernels (static libraries: only what is used is linked).
set(_zvp_all_libs "")
foreach(_ip ${ZVP_IP_LIST})
  foreach(_lib zvp_ip_${_ip}_sc zvp_ip_${_ip})
    if(TARGET ${_lib})
      list(APPEND _zvp_all_libs ${_lib})
    endif()
  endforeach()
endforeach()
if(TARGET zvp_fw_kernels)
  list(APPEND _zvp_all_libs zvp_fw_kernels)
endif()
add_library(zvp_sc_test_main OBJECT platform/sc_test_main.cpp)
target_link_libraries(zvp_sc_test_main PUBLIC zvp_platform GTest::gtest)
file(GLOB _platform_tests ${CMAKE_CURRENT_SOURCE_DIR}/platform/test_*.cpp)
foreach(_t ${_platform_tests})
  get_filename_component(_name ${_t} NAME_WE)
  add_executable(${_name} ${_t} $<TARGET_OBJECTS:zvp_sc_test_main>)
  target_link_libraries(${_name} PRIVATE ${_zvp_all_libs} zvp_platform zvp_image zvp_opencv_codecs GTest::gtest)
  target_compile_definitions(${_name} PRIVATE ZVP_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
                                              ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}")
  # The ISS tests run the ARM firmware (empty ZVP_ARM_FIRMWARE_DIR without the cross toolchain).
  if(TARGET zvp_firmware_arm AND _name MATCHES "iss")
    add_dependencies(${_name} zvp_firmware_arm)
  endif()
  gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# System tests drive the scenario binaries a user runs: they are built first.
get_property(_zvp_scenarios GLOBAL PROPERTY ZVP_SCENARIOS)
file(GLOB _system_tests ${CMAKE_CURRENT_SOURCE_DIR}/system/test_*.cpp)
foreach(_t ${_system_tests})
  zvp_add_test(${_t} nlohmann_json::nlohmann_json)
  get_filename_component(_name ${_t} NAME_WE)
  add_dependencies(${_name} ${_zvp_scenarios})
endforeach()

# Every reproduce row of the default configs against the golden file, to the last digit: a change
# that is not meant to move a simulated number must pass it unchanged; a fidelity change that
# moves numbers regenerates the file (reproduce --write-golden) in the same commit and says why.
add_test(NAME Reproduce.EveryRowEqualsTheGoldenFile
         COMMAND reproduce --golden ${CMAKE_SOURCE_DIR}/scenarios/reproduce_golden.json --jobs 2 --quiet)
set_tests_properties(Reproduce.EveryRowEqualsTheGoldenFile PROPERTIES TIMEOUT 1500)

# libFuzzer target for the configuration parser (clang only): ./vp.sh fuzz [seconds].
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(fuzz_config fuzz/fuzz_config.cpp)
  target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_config PRIVATE zvp_sim)
endif()
