find_package(BZip2 REQUIRED)  # the test bag writer compresses bz2 chunks
pltrack_add_test(test_io
  SOURCES
    test_shared_data.cpp
    test_text.cpp
    test_binary.cpp
    test_evt.cpp
    test_aedat4.cpp
    test_cross_format.cpp
    test_cli.cpp
    test_rosbag.cpp
    test_stdin.cpp
  LIBS pltrack_pipeline PkgConfig::LZ4 PkgConfig::ZSTD BZip2::BZip2)
if(TARGET PkgConfig::HDF5)
  # The tests build DSEC-style files with libhdf5 itself.
  target_sources(test_io PRIVATE test_hdf5.cpp)
  add_dependencies(test_io pltrack-hdf5-reader)  # the reader's helper process
  if(PLTRACK_HDF5_STATIC_OK)
    # The same copy of libhdf5 as pltrack_io's (io/CMakeLists.txt).
    target_include_directories(test_io PRIVATE ${HDF5_INCLUDE_DIRS})
  else()
    target_link_libraries(test_io PRIVATE PkgConfig::HDF5)
  endif()
endif()
