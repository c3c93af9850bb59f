cmake_minimum_required(VERSION 3.16)
project(zynq_vp LANGUAGES CXX VERSION 0.1)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
add_compile_options(-Wall -Wextra)

include(cmake/Deps.cmake)

# Pure C++ simulation core (no SystemC): cycle engine, streams, stats, config.
add_subdirectory(platform)

# PL IPs: every ip/<name>/CMakeLists.txt is picked up.
file(GLOB _ip_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/ip/*)
foreach(_d ${_ip_dirs})
  if(EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/CMakeLists.txt)
  add_subdirectory(firmware)
endif()
add_subdirectory(scenarios)

option(ZVP_BUILD_TESTS "Build the test suite" ON)
if(ZVP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
