find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
find_package(BZip2 REQUIRED)  # libbz2-dev: bz2 chunks of ROS bags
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
  rosbag_format.cpp
  rosbag_records.cpp
  ros_event_messages.cpp
  open.cpp
  convert.cpp
  replay.cpp
  info.cpp
  json.cpp
  hdf5_format.cpp
)
target_include_directories(pltrack_io PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_io PUBLIC pltrack_core PRIVATE PkgConfig::LZ4 PkgConfig::ZSTD BZip2::BZip2 nlohmann_json::nlohmann_json)

# HDF5 (DSEC layout) when Debian's libhdf5-dev is there; without it an HDF5
# file is still recognised and gets a clear error.
pkg_check_modules(HDF5 IMPORTED_TARGET GLOBAL hdf5)
if(HDF5_FOUND)
  target_sources(pltrack_io PRIVATE hdf5_reader.cpp hdf5_local.cpp hdf5_isolated.cpp hdf5_writer.cpp)
  target_compile_definitions(pltrack_io PUBLIC PLTRACK_HAVE_HDF5)
  target_link_libraries(pltrack_io PRIVATE ${CMAKE_DL_LIBS})  # dladdr: where the HDF5 reader's helper is
  set(PLTRACK_HAVE_HDF5 ON PARENT_SCOPE)
  # Executables take Debian's static libhdf5.a where it is there: the shared
  # libhdf5 brings about 30 more libraries (curl, gnutls, krb5, ldap, ...,
  # for drivers we never use), whose loading and relocation were 6-7 ms of
  # every process's start (`pltrack --version` 9 ms instead of 3) and made
  # every lazily bound call search them all. The archive is not position-independent, so shared
  # objects (the Python module) keep the shared library. Either way the same
  # libhdf5 version and the same bytes.
  find_library(PLTRACK_HDF5_STATIC NAMES libhdf5.a HINTS ${HDF5_LIBRARY_DIRS} NO_DEFAULT_PATH)
  find_library(PLTRACK_SZ_LIBRARY NAMES sz)  # libaec's szip, which libhdf5.a calls
  find_package(ZLIB)
  set(PLTRACK_HDF5_STATIC_OK FALSE)
  if(PLTRACK_HDF5_STATIC AND PLTRACK_SZ_LIBRARY AND ZLIB_FOUND)
    set(PLTRACK_HDF5_STATIC_OK TRUE)
  endif()
  set(PLTRACK_HDF5_STATIC_OK ${PLTRACK_HDF5_STATIC_OK} PARENT_SCOPE)
  if(PLTRACK_HDF5_STATIC_OK)
    set(exe "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
    target_include_directories(pltrack_io PRIVATE ${HDF5_INCLUDE_DIRS})
    target_link_libraries(pltrack_io PRIVATE
      "$<${exe}:${PLTRACK_HDF5_STATIC}>" "$<${exe}:${PLTRACK_SZ_LIBRARY}>" "$<${exe}:ZLIB::ZLIB>"
      "$<${exe}:${CMAKE_DL_LIBS}>" "$<${exe}:m>" "$<$<NOT:${exe}>:PkgConfig::HDF5>")
    message(STATUS "HDF5: executables link ${PLTRACK_HDF5_STATIC}")
  else()
    target_link_libraries(pltrack_io PRIVATE PkgConfig::HDF5)
  endif()
else()
  message(STATUS "libhdf5 not found (pkg-config hdf5): building without HDF5 support")
endif()
