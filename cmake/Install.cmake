# What `cmake --install build --prefix P` puts into P, relocatably (no
# absolute path is written into any installed file):
#   bin/pltrack                          the CLI
#   lib/libpltrack.so.X.Y.Z (+ SONAME)   the public C++ API
#   include/pltrack/pltrack.hpp          its header (no internal header)
#   lib/cmake/pltrack/                   pltrackConfig.cmake, its version file, pltrack::pltrack
#   lib/pkgconfig/pltrack.pc
#   share/pltrack/plot.py                what `pltrack plot` runs
#   libexec/pltrack/pltrack-hdf5-reader  the HDF5 reader's helper process (where libhdf5 is)
#   lib/python3/dist-packages/           the Python module (where built)
# and the Debian packages of `cpack` (cmake/Package.cmake).
include(CMakePackageConfigHelpers)
set(PLTRACK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pltrack)
set(PLTRACK_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/pltrack)

install(TARGETS pltrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(TARGET pltrack-hdf5-reader)
  # io/hdf5_isolated.cpp finds it in libexec/pltrack/ of a folder above the
  # binary or library: the prefix, whatever the libdir.
  install(TARGETS pltrack-hdf5-reader RUNTIME DESTINATION libexec/pltrack COMPONENT runtime)
endif()
install(TARGETS pltrack_lib EXPORT pltrackTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev)
install(DIRECTORY ${PLTRACK_ROOT}/include/pltrack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT pltrackTargets NAMESPACE pltrack:: DESTINATION ${PLTRACK_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PLTRACK_ROOT}/cmake/pltrackConfig.cmake.in
  ${CMAKE_BINARY_DIR}/pltrackConfig.cmake INSTALL_DESTINATION ${PLTRACK_CMAKE_DIR} PATH_VARS PLTRACK_SHARE_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pltrackConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/pltrackConfig.cmake ${CMAKE_BINARY_DIR}/pltrackConfigVersion.cmake
  DESTINATION ${PLTRACK_CMAKE_DIR} COMPONENT dev)
configure_file(${PLTRACK_ROOT}/cmake/pltrack.pc.in ${CMAKE_BINARY_DIR}/pltrack.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/pltrack.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
install(FILES ${PLTRACK_ROOT}/tools/plot.py DESTINATION ${PLTRACK_SHARE_DIR} COMPONENT runtime)
if(TARGET pltrack_python)
  install(TARGETS pltrack_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/pltrack COMPONENT runtime)
  install(FILES ${PLTRACK_PYTHON_FILES} DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/pltrack COMPONENT runtime)
endif()
