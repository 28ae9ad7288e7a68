# CMake toolchain file: cross-builds pltrack for aarch64 (Jetson TX2 and other
# 64-bit Arm Linux machines) on a Debian 12 x86-64 host with Debian's
# cross compiler (g++-aarch64-linux-gnu) and the arm64 packages of the
# dependencies installed through multiarch (dpkg --add-architecture arm64).
# scripts/install-deps-aarch64.sh installs them; scripts/build-aarch64.sh uses
# this file. The programs it builds run here under qemu-aarch64-static
# (CMAKE_CROSSCOMPILING_EMULATOR: ctest and gtest_discover_tests use it).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(PLTRACK_CROSS_TRIPLET aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${PLTRACK_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${PLTRACK_CROSS_TRIPLET}-g++)

# Debian multiarch: arm64 libraries live in /usr/lib/aarch64-linux-gnu and
# their CMake packages in /usr/lib/aarch64-linux-gnu/cmake; arch-independent
# ones (Eigen, OpenCL headers) in /usr/include and /usr/share. Search /usr
# with the arm64 library architecture and never the host's.
set(CMAKE_LIBRARY_ARCHITECTURE ${PLTRACK_CROSS_TRIPLET})
set(CMAKE_FIND_ROOT_PATH /usr/${PLTRACK_CROSS_TRIPLET} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)   # host tools (pkg-config, python)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu
                      /usr/lib/x86_64-linux-gnu/cmake /usr/include/x86_64-linux-gnu)

# pkg-config (pkg_check_modules) must see the arm64 .pc files only.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${PLTRACK_CROSS_TRIPLET}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "")

# Run the aarch64 programs (tests, test discovery) under qemu-user. The arm64
# dynamic loader and libraries are the multiarch ones (/lib/ld-linux-aarch64.so.1),
# so no -L prefix is needed.
find_program(PLTRACK_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(PLTRACK_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${PLTRACK_QEMU_AARCH64})
endif()
