# The firmware cross-compiled for the Cortex-A9 (cmake/arm-none-eabi.cmake): the project's
# standalone BSP (start-up, vector table, linker script, newlib system calls, xil_* and the
# GIC) and one ELF per application. Built from the main project as an external project, so
# the host build stays as it is.
cmake_minimum_required(VERSION 3.16)
project(zvp_firmware_arm C CXX ASM)

set(ZVP_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(BSP ${ZVP_SRC}/firmware/bsp)
add_compile_options(-O2 -g -Wall -Wextra)

add_library(zvp_bsp STATIC
  ${BSP}/src/boot.S
  ${BSP}/src/syscalls.c
  ${BSP}/src/xil_printf.c
  ${BSP}/src/xil_cache.c
  ${BSP}/src/xtime_l.c
  ${BSP}/src/xscugic.c
  ${BSP}/src/xil_exception.c
  ${BSP}/src/xil_assert.c
  ${BSP}/src/xil_util.c)
target_include_directories(zvp_bsp PUBLIC ${BSP}/include)
target_compile_definitions(zvp_bsp PUBLIC ZVP_BAREMETAL)

# zvp_arm_app(name sources...): name.elf linked with the BSP and newlib.
function(zvp_arm_app name)
  add_executable(${name} ${ARGN})
  # Linked as C: these programs use no C++ library (no exceptions, RTTI or standard
  # containers); the systems' firmware below does.
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" CXX_STANDARD 17 LINKER_LANGUAGE C)
  target_include_directories(${name} PRIVATE ${ZVP_SRC})
  # The BSP's objects are linked whole (the vector table and the start-up are not referenced).
  target_link_libraries(${name} PRIVATE -Wl,--whole-archive zvp_bsp -Wl,--no-whole-archive)
  target_link_options(${name} PRIVATE -nostartfiles -T${BSP}/src/lscript.ld -Wl,-Map=${name}.map)
  target_link_libraries(${name} PRIVATE -Wl,--start-group c m gcc -Wl,--end-group)
endfunction()

# zvp_arm_system(name [HEAP bytes] sources...): a system's firmware, the application source of
# native mode (firmware/apps/<system>/*_app.h) on the Hal of firmware/hal/hal_arm.h, with the C++
# library (Debian's libstdc++-arm-none-eabi-newlib) and exceptions, and a heap of 64 MiB (the
# frames the application holds) unless HEAP gives another size (a program whose system keeps
# its buffers in the DDR below 0x0410_0000). Left out when that library is not installed.
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -mcpu=cortex-a9 -mfpu=neon -mfloat-abi=hard -print-file-name=libstdc++.a
                OUTPUT_VARIABLE ZVP_ARM_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
if(IS_ABSOLUTE "${ZVP_ARM_LIBSTDCXX}" AND EXISTS "${ZVP_ARM_LIBSTDCXX}")
  set(ZVP_ARM_CXX_LIBRARY ON)
  add_library(zvp_hal_arm STATIC
    ${ZVP_SRC}/firmware/hal/hal_arm.cpp
    ${ZVP_SRC}/firmware/hal/xparameters_arm.cpp
    ${ZVP_SRC}/platform/sim/a9_issue.cpp)
  target_include_directories(zvp_hal_arm PUBLIC ${ZVP_SRC})
  target_link_libraries(zvp_hal_arm PUBLIC zvp_bsp)
  target_compile_options(zvp_hal_arm PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fexceptions>)
  set_target_properties(zvp_hal_arm PROPERTIES CXX_STANDARD 17)
  message(STATUS "ARM firmware: systems with ${ZVP_ARM_LIBSTDCXX}")
else()
  set(ZVP_ARM_CXX_LIBRARY OFF)
  message(STATUS "ARM firmware: systems skipped (install libstdc++-arm-none-eabi-newlib)")
endif()
function(zvp_arm_system name)
  if(NOT ZVP_ARM_CXX_LIBRARY)
    return()
  endif()
  cmake_parse_arguments(ARG "" "HEAP" "" ${ARGN})
  if(NOT ARG_HEAP)
    set(ARG_HEAP 0x4000000)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" CXX_STANDARD 17 LINKER_LANGUAGE CXX)
  target_include_directories(${name} PRIVATE ${ZVP_SRC})
  target_compile_options(${name} PRIVATE -fexceptions)
  target_link_libraries(${name} PRIVATE -Wl,--whole-archive zvp_bsp -Wl,--no-whole-archive zvp_hal_arm)
  target_link_options(${name} PRIVATE -nostartfiles -T${BSP}/src/lscript.ld -Wl,--defsym=_HEAP_SIZE=${ARG_HEAP}
                      -Wl,-Map=${name}.map)
  target_link_libraries(${name} PRIVATE -Wl,--start-group stdc++ supc++ c m gcc -Wl,--end-group)
endfunction()

zvp_arm_app(refine_kernel ${ZVP_SRC}/firmware/apps/refine_kernel/refine_kernel_arm.cpp)
zvp_arm_app(fc_kernel ${ZVP_SRC}/firmware/apps/fc_kernel/fc_kernel_arm.cpp)
zvp_arm_app(iim_kernel ${ZVP_SRC}/firmware/apps/iim_kernel/iim_kernel_arm.cpp)
zvp_arm_system(dma_loopback ${ZVP_SRC}/firmware/apps/dma_loopback/dma_loopback_arm.cpp)
zvp_arm_system(iim ${ZVP_SRC}/firmware/apps/iim/iim_arm.cpp ${ZVP_SRC}/ip/iim/iim_sw.cpp)
zvp_arm_system(cca1s ${ZVP_SRC}/firmware/apps/cca/cca1s_arm.cpp ${ZVP_SRC}/ip/cca_onescan/cca_onescan_types.cpp)
zvp_arm_system(cca2d ${ZVP_SRC}/firmware/apps/cca/cca2d_arm.cpp)
zvp_arm_system(stereo ${ZVP_SRC}/firmware/apps/stereo/stereo_arm.cpp ${ZVP_SRC}/firmware/apps/stereo/stereo_app.cpp
               ${ZVP_SRC}/firmware/kernels/stereo_rectify.cpp ${ZVP_SRC}/firmware/kernels/stereo_refine.cpp
               ${ZVP_SRC}/ip/stereo/stereo_algo.cpp)
# The CNN system's feature maps start at 0x0100_0000: an 8 MiB heap keeps the program below.
zvp_arm_system(cnn_vgg16 HEAP 0x800000 ${ZVP_SRC}/firmware/apps/cnn_vgg16/cnn_vgg16_arm.cpp
               ${ZVP_SRC}/firmware/kernels/fc_layers.cpp ${ZVP_SRC}/ip/cnn_simd/cnn_layout.cpp
               ${ZVP_SRC}/ip/cnn_simd/cnn_ref.cpp)
zvp_arm_system(vdma_frames ${ZVP_SRC}/firmware/apps/vdma_frames/vdma_frames_arm.cpp)
# The calibration's matrices: Eigen, header-only (the host's libeigen3-dev), scalar code (its
# NEON packets do not compile against newlib's int32_t; the matrices are 3x3).
find_path(ZVP_EIGEN3_DIR Eigen/Dense PATHS /usr/include/eigen3 NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
if(TARGET stereo)
  target_include_directories(stereo SYSTEM PRIVATE ${ZVP_EIGEN3_DIR})
  target_compile_definitions(stereo PRIVATE EIGEN_DONT_VECTORIZE)
endif()

# The BSP's failed-assert path (tests/system/test_xilinx_drivers.cpp).
zvp_arm_app(bsp_assert_fail ${BSP}/test/assert_fail.c)
target_compile_options(bsp_assert_fail PRIVATE -UNDEBUG)

# Optional: Xilinx's standalone drivers and examples from an embeddedsw tree, built unmodified
# against this BSP and a design's generated xparameters.h (firmware/arm/xilinx_drivers.cmake).
if(ZVP_XILINX_EMBEDDEDSW)
  include(${CMAKE_CURRENT_SOURCE_DIR}/xilinx_drivers.cmake)
endif()
