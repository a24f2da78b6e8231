# Bare-metal Cortex-M4 with the single-precision FPU (no double in hardware), newlib-nano.
# Builds the core and the firmware example (examples/firmware), which
# runs under qemu-system-arm on the MPS2 AN386 board.
set(DIDSLAM_CPU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(DIDSLAM_QEMU_MACHINE mps2-an386)
set(DIDSLAM_CORE_NAME cortex_m4)  # names the core in test names
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
