# PS software kernels of the thesis systems (stereo rectification and refinement, FC layers +
# softmax), each counting the instruction mix a Cortex-A9 would execute (platform/sim/cost_model.h).
add_library(zvp_fw_kernels STATIC stereo_rectify.cpp stereo_refine.cpp fc_layers.cpp)
target_link_libraries(zvp_fw_kernels PUBLIC zvp_sim Eigen3::Eigen)

if(ZVP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB _fw_tests ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp)
  foreach(_t ${_fw_tests})
    get_filename_component(_name ${_t} NAME_WE)
    add_executable(${_name} ${_t})
    target_link_libraries(${_name} PRIVATE zvp_fw_kernels zvp_opencv_codecs GTest::gtest_main)
    # The refinement is checked against the golden model of the stereo IP when it is built.
    if(TARGET zvp_ip_stereo)
      target_link_libraries(${_name} PRIVATE zvp_ip_stereo)
      target_compile_definitions(${_name} PRIVATE ZVP_HAVE_STEREO_ALGO=1)
    endif()
    target_compile_definitions(${_name} PRIVATE ZVP_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
    gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endif()
