# The integral-image system (thesis section 3.5): standalone accelerator, embedded system with
# the four-channel VDMA, and the software IIM on the PS.
# Built from the block designs scenarios/designs/iim*.ini.
if(TARGET zvp_ip_iim_sc AND TARGET zvp_ip_axi_vdma_sc AND TARGET zvp_ip_axis_infra_sc)
  zvp_scenario(iim zvp_design zvp_image zvp_opencv)
  # cpu.mode = iss runs the ARM build of its firmware (firmware/arm, iim.elf).
  target_compile_definitions(iim PRIVATE ZVP_ARM_FIRMWARE_DIR="${ZVP_ARM_FIRMWARE_DIR}")
  if(TARGET zvp_firmware_arm)
    add_dependencies(iim zvp_firmware_arm)
  endif()
endif()

