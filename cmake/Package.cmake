# `cpack` in a build folder: pltrack_<version>_<arch>.deb with everything
# cmake/Install.cmake installs, under /usr. The architecture is the
# target's (amd64; arm64 from the cross build, cmake/aarch64-linux-gnu.cmake,
# for Jetson boards on Ubuntu). Package dependencies are taken from the
# binaries by dpkg-shlibdeps (which knows the target's libraries through
# their multiarch packages), plus what is loaded at run time.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pltrack)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "pltrack developers <pltrack@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Line (power line) tracking in event-camera streams")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # pltrack_<version>_<arch>.deb
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
endif()
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Loaded at run time, not linked: an OpenCL driver for --backend opencl,
# matplotlib for `pltrack plot`, numpy for the Python module.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "pocl-opencl-icd | opencl-icd, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
