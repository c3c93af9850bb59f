# One binary per system; each is a scenario_main() with its own model.
# Every scenario is recorded in the global property ZVP_SCENARIOS (tests/system depends on them).
function(zvp_scenario name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE zvp_platform ${ARGN})
  set_property(GLOBAL APPEND PROPERTY ZVP_SCENARIOS ${name})
endfunction()

zvp_scenario(ddr_bw zvp_design)

# Each system adds its binaries in scenarios/<system>.cmake.
file(GLOB _scenario_cmake ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(_f ${_scenario_cmake})
  include(${_f})
endforeach()
zvp_scenario(dma_loopback zvp_design)
# Any design with any ARM program on the ISS (cpu.elf).
zvp_scenario(arm_program zvp_design)
# cpu.mode = iss runs the ARM build of its firmware (firmware/arm).
target_compile_definitions(dma_loopback PRIVATE ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}")
if(TARGET zvp_firmware_arm)
  add_dependencies(dma_loopback zvp_firmware_arm)
endif()

# The paper reproduction driver: plain C++, runs the scenario binaries as child processes.
add_executable(reproduce reproduce.cpp common/reproduce_runs.cpp common/reproduce_report.cpp)
target_link_libraries(reproduce PRIVATE zvp_sim nlohmann_json::nlohmann_json)
target_compile_definitions(reproduce PRIVATE ZVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ZVP_PYTHON3="${ZVP_PYTHON3}"
                                             ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}"
                                             ZVP_ISS_BUILD=$<BOOL:${ZVP_HAVE_ISS}>)
# reproduce runs the ARM programs of its ps = iss rows: they are built first.
if(TARGET zvp_firmware_arm)
  add_dependencies(reproduce zvp_firmware_arm)
endif()
