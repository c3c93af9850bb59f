# Firmware run by the PS: the BSP-style HAL and drivers are header-only (firmware/hal,
# firmware/drivers); the kernels compute real results and count Cortex-A9 instructions.
add_subdirectory(kernels)
