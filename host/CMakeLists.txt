# pltrack_opencl: the OpenCL backend (host side) with the kernels of
# kernels/ embedded as raw string literals at build time.
set(PLTRACK_KERNEL_FILES
  ${PLTRACK_ROOT}/kernels/shared_types.h
  ${PLTRACK_ROOT}/kernels/filter.cl
  ${PLTRACK_ROOT}/kernels/match.cl
)
set(PLTRACK_EMBEDDED_KERNELS ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${PLTRACK_EMBEDDED_KERNELS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${PLTRACK_EMBEDDED_KERNELS} "-DINPUTS=${PLTRACK_KERNEL_FILES}"
          -P ${PLTRACK_ROOT}/kernels/embed.cmake
  DEPENDS ${PLTRACK_KERNEL_FILES} ${PLTRACK_ROOT}/kernels/embed.cmake
  COMMENT "Embedding OpenCL kernels"
  VERBATIM)

add_library(pltrack_opencl
  cl_status.cpp
  device_list.cpp
  kernel_sources.cpp
  program_cache.cpp
  runtime.cpp
  runtime_start.cpp
  records.cpp
  filter_stage.cpp
  match_stage.cpp
  opencl_backend.cpp
  ${PLTRACK_EMBEDDED_KERNELS}
)
target_include_directories(pltrack_opencl PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_opencl PUBLIC pltrack_tracker pltrack_reference OpenCL::OpenCL Threads::Threads)
# Users of the library know the backend is built in.
target_compile_definitions(pltrack_opencl PUBLIC PLTRACK_HAVE_OPENCL=1)
