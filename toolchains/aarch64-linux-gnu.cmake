# Linux on 64-bit ARM (Cortex-A53). Tests run under qemu-user through
# CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(DIDSLAM_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${DIDSLAM_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${DIDSLAM_TRIPLE}-g++)

set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-a53")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a53")

set(CMAKE_FIND_ROOT_PATH /usr/${DIDSLAM_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Header-only dependencies live outside the sysroot.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 config")
set(doctest_DIR /usr/lib/cmake/doctest CACHE PATH "doctest config")

set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/usr/${DIDSLAM_TRIPLE})
