# What the bare-metal Cortex-M toolchain files share: arm-none-eabi GCC with
# newlib-nano, and qemu-system-arm on an MPS2 board as the emulator. The
# including file sets DIDSLAM_CPU_FLAGS (-mcpu/-mfpu/-mfloat-abi) and
# DIDSLAM_QEMU_MACHINE (the board) first.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(DIDSLAM_TRIPLE arm-none-eabi)
set(CMAKE_C_COMPILER ${DIDSLAM_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${DIDSLAM_TRIPLE}-g++)
# Compiler checks cannot link a program without a board's startup code.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_FLAGS_INIT "${DIDSLAM_CPU_FLAGS} -mthumb")
set(CMAKE_CXX_FLAGS_INIT "${DIDSLAM_CPU_FLAGS} -mthumb")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs")

set(CMAKE_FIND_ROOT_PATH /usr/lib/${DIDSLAM_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Header-only dependency outside the sysroot.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 config")

# A whole-board emulator: the ELF is loaded as the board's image, printing
# goes over semihosting to stdout and the program's exit status becomes
# qemu's. `-kernel` must stay the last word (ctest appends the ELF).
set(CMAKE_CROSSCOMPILING_EMULATOR
  "qemu-system-arm;-M;${DIDSLAM_QEMU_MACHINE};-nographic;-monitor;none;-serial;none;-chardev;stdio,id=sh0;-semihosting-config;enable=on,target=native,chardev=sh0;-kernel")
