find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
find_package(nlohmann_json 3.10 REQUIRED)  # nlohmann-json3-dev: parsing of parameter files

add_library(pltrack_io
  file.cpp
  sensor.cpp
  text_format.cpp
  binary_format.cpp
  prophesee_header.cpp
  evt2_format.cpp
  evt3_format.cpp
  decompress.cpp
  aedat4_format.cpp
  open.cpp
  convert.cpp
  info.cpp
  json.cpp
  hdf5_format.cpp
)
target_include_directories(pltrack_io PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_io PUBLIC pltrack_core PRIVATE PkgConfig::LZ4 PkgConfig::ZSTD nlohmann_json::nlohmann_json)

# HDF5 (DSEC layout) when Debian's libhdf5-dev is there; without it an HDF5
# file is still recognised and gets a clear error.
pkg_check_modules(HDF5 IMPORTED_TARGET GLOBAL hdf5)
if(HDF5_FOUND)
  target_sources(pltrack_io PRIVATE hdf5_reader.cpp hdf5_writer.cpp)
  target_link_libraries(pltrack_io PRIVATE PkgConfig::HDF5)
  target_compile_definitions(pltrack_io PUBLIC PLTRACK_HAVE_HDF5)
else()
  message(STATUS "libhdf5 not found (pkg-config hdf5): building without HDF5 support")
endif()
