pltrack_add_test(test_io
  SOURCES
    test_shared_data.cpp
    test_text.cpp
    test_binary.cpp
    test_evt.cpp
    test_aedat4.cpp
    test_cross_format.cpp
    test_cli.cpp
  LIBS pltrack_pipeline PkgConfig::LZ4 PkgConfig::ZSTD)
if(TARGET PkgConfig::HDF5)
  # The tests build DSEC-style files with libhdf5 itself.
  target_sources(test_io PRIVATE test_hdf5.cpp)
  target_link_libraries(test_io PRIVATE PkgConfig::HDF5)
endif()
