if(TARGET pltrack_opencl)
  pltrack_add_test(test_opencl
    SOURCES
      test_runtime.cpp
      test_filter_kernel.cpp
      test_match_kernel.cpp
      test_identity.cpp
      test_start.cpp
      test_read_ahead.cpp
      test_gpu_compile.cpp
    LIBS pltrack_opencl pltrack_pipeline pltrack_sim)
  # clang's OpenCL front end for the GPU compile check (test_gpu_compile.cpp).
  find_program(PLTRACK_CLANG_EXE NAMES clang-14 clang)
  set(clang_for_test "")
  if(PLTRACK_CLANG_EXE)
    set(clang_for_test "${PLTRACK_CLANG_EXE}")
  endif()
  target_compile_definitions(test_opencl PRIVATE PLTRACK_CLANG="${clang_for_test}")
endif()
