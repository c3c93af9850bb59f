# Every dependency comes from Debian 12 packages; a missing one stops configure with the
# package that provides it.
find_package(PkgConfig)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkg-config'")
endif()

pkg_check_modules(SYSTEMC IMPORTED_TARGET systemc)
if(NOT SYSTEMC_FOUND)
  message(FATAL_ERROR "SystemC not found (systemc.pc): install the Debian package 'libsystemc-dev'")
endif()

find_package(Boost 1.70 COMPONENTS program_options)
if(NOT Boost_FOUND)
  message(FATAL_ERROR "Boost.Program_options not found: install 'libboost-program-options-dev'")
endif()

find_package(Eigen3 3.3 NO_MODULE QUIET)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "Eigen3 not found: install the Debian package 'libeigen3-dev'")
endif()

find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "nlohmann_json not found: install the Debian package 'nlohmann-json3-dev'")
endif()

pkg_check_modules(PNG IMPORTED_TARGET libpng)
if(NOT PNG_FOUND)
  message(FATAL_ERROR "libpng not found (libpng.pc): install the Debian package 'libpng-dev'")
endif()

# OpenCV: the split -dev packages ship neither the CMake config nor opencv4.pc. The programs use
# core and imgproc (zvp_opencv); only the tests read images through imgcodecs
# (zvp_opencv_codecs), as a reference for platform/sim/image_read: the codecs load about 140
# shared libraries at start-up.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
find_library(OPENCV_CORE_LIB opencv_core)
find_library(OPENCV_IMGPROC_LIB opencv_imgproc)
find_library(OPENCV_IMGCODECS_LIB opencv_imgcodecs)
if(NOT OPENCV_INCLUDE_DIR OR NOT OPENCV_CORE_LIB OR NOT OPENCV_IMGPROC_LIB OR NOT OPENCV_IMGCODECS_LIB)
  message(FATAL_ERROR "OpenCV not found: install 'libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev'")
endif()
add_library(zvp_opencv INTERFACE)
target_include_directories(zvp_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(zvp_opencv INTERFACE ${OPENCV_IMGPROC_LIB} ${OPENCV_CORE_LIB})
add_library(zvp_opencv_codecs INTERFACE)
target_link_libraries(zvp_opencv_codecs INTERFACE zvp_opencv ${OPENCV_IMGCODECS_LIB})
