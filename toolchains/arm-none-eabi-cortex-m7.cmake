# Bare-metal Cortex-M7 with the double-precision FPU, newlib-nano.
# Builds the core and the link-level proofs; the firmware example
# (examples/firmware) runs under qemu-system-arm on the MPS2 AN500 board.
set(DIDSLAM_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
set(DIDSLAM_QEMU_MACHINE mps2-an500)
set(DIDSLAM_CORE_NAME cortex_m7)  # names the core in test names
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
