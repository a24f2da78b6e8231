# Linux on 32-bit ARM (Cortex-A7, or a Cortex-A53 in AArch32), hard-float NEON.
# Tests run under qemu-user through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(DIDSLAM_TRIPLE arm-linux-gnueabihf)
set(CMAKE_C_COMPILER ${DIDSLAM_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${DIDSLAM_TRIPLE}-g++)

set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard")

set(CMAKE_FIND_ROOT_PATH /usr/${DIDSLAM_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Header-only dependencies live outside the sysroot.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 config")
set(doctest_DIR /usr/lib/cmake/doctest CACHE PATH "doctest config")

set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm;-L;/usr/${DIDSLAM_TRIPLE})
