cmake_minimum_required(VERSION 3.20)
project(pltrack VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the tracker is meant to be fast, and tests run the same build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)   # __int128 for exact moment sums
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every static library also goes into the Python module (a shared object):
# position-independent code throughout (outputs do not depend on it).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PLTRACK_WERROR "Treat warnings as errors" OFF)
option(PLTRACK_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(PLTRACK_TSAN "Build with ThreadSanitizer (scripts/tsan.sh)" OFF)
option(PLTRACK_BUILD_TESTS "Build the tests" ON)
option(PLTRACK_BUILD_BENCH "Build the benchmarks" ON)
option(PLTRACK_OPENCL "Build the OpenCL backend (host/, kernels/)" ON)
option(PLTRACK_TBB "Build the oneTBB backend (tbb/) when oneTBB is found" ON)
option(PLTRACK_PYTHON "Build the Python module (python/) when pybind11 and numpy are found" ON)

# -ffp-contract=off: no fused multiply-add may change a floating-point
# decision between builds or between the host code paths of the two backends.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# On aarch64 -ffp-contract=off is not enough: Eigen's NEON packets call the
# fused intrinsics (vfmaq_f64) whenever __ARM_FEATURE_FMA is defined, which it
# always is there. Without it Eigen takes vmlaq_f64 (a multiply, then an add),
# the same roundings as the SSE2 packets on x86-64, so both architectures give
# the same bytes (docs/tx2.md; scripts/test-aarch64.sh checks that the aarch64
# pltrack has no fused multiply-add instruction left).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  add_compile_options(-U__ARM_FEATURE_FMA)
endif()
if(PLTRACK_WERROR)
  add_compile_options(-Werror)
endif()
if(PLTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PLTRACK_TSAN)
  if(PLTRACK_SANITIZE)
    message(FATAL_ERROR "PLTRACK_TSAN and PLTRACK_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Everything includes from the project root: "tracker/tracker.hpp", "io/reader.hpp".
set(PLTRACK_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
# Installed trees use lib/ (not Debian's multiarch lib/<triplet>/ under /usr):
# the same layout for every prefix, as cmake/Install.cmake lists it.
set(CMAKE_INSTALL_LIBDIR lib)
include(GNUInstallDirs)

# Bottom to top: each folder depends only on those above it in this list.
add_subdirectory(core)       # event and time types, batch sizes
add_subdirectory(io)         # readers, writers, JSON
add_subdirectory(tracker)    # the engine: state, commit, ticks, rules, Backend
add_subdirectory(reference)  # the scalar backend
if(PLTRACK_OPENCL)
  find_package(OpenCL REQUIRED)  # -DPLTRACK_OPENCL=OFF builds without the opencl backend
  add_subdirectory(host)
endif()
if(PLTRACK_TBB)
  find_package(TBB CONFIG)  # libtbb-dev; without it the tbb backend is left out
  if(TBB_FOUND)
    add_subdirectory(tbb)
  else()
    message(STATUS "oneTBB not found: building without the tbb backend")
  endif()
endif()
add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(render)     # frames, PNG / GIF / mp4 of events and tracks
add_subdirectory(apps)
add_subdirectory(api)        # libpltrack: the public C++ API (include/pltrack/)
if(PLTRACK_PYTHON)
  add_subdirectory(python)     # the pltrack Python module, build/python/
endif()

include(cmake/Install.cmake)  # cmake --install
include(cmake/Package.cmake)  # cpack: Debian packages

if(PLTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLTRACK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
