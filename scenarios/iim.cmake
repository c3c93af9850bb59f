# The integral-image system (thesis section 3.5): standalone accelerator, embedded system with
# the four-channel VDMA, and the software IIM on the PS.
if(TARGET zvp_ip_iim_sc AND TARGET zvp_ip_axi_vdma_sc AND TARGET zvp_ip_axis_infra)
  zvp_scenario(iim zvp_ip_iim_sc zvp_ip_axi_vdma_sc zvp_ip_axis_infra zvp_opencv)
endif()

