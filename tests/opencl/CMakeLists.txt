if(TARGET pltrack_opencl)
  pltrack_add_test(test_opencl
    SOURCES
      test_runtime.cpp
      test_filter_kernel.cpp
      test_match_kernel.cpp
      test_identity.cpp
    LIBS pltrack_opencl pltrack_pipeline pltrack_sim)
endif()
