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
  json.cpp
)
target_include_directories(pltrack_io PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_io PUBLIC pltrack_core PRIVATE PkgConfig::LZ4 PkgConfig::ZSTD nlohmann_json::nlohmann_json)
