# libpltrack: the public C++ API (include/pltrack/pltrack.hpp) as a shared
# library with a SONAME. The internal static libraries it is made of stay
# inside it: only the API's symbols are exported (hidden visibility, and
# --exclude-libs for the static libraries' own).
add_library(pltrack_lib SHARED pltrack.cpp)
set_target_properties(pltrack_lib PROPERTIES
  OUTPUT_NAME pltrack
  EXPORT_NAME pltrack
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(pltrack_lib
  PUBLIC $<BUILD_INTERFACE:${PLTRACK_ROOT}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PLTRACK_ROOT} ${PLTRACK_ROOT}/include)
target_compile_features(pltrack_lib PUBLIC cxx_std_17)
target_link_libraries(pltrack_lib PRIVATE pltrack_pipeline)
target_link_options(pltrack_lib PRIVATE "LINKER:--exclude-libs,ALL")
target_compile_definitions(pltrack_lib PRIVATE PLTRACK_VERSION="${PROJECT_VERSION}")
add_library(pltrack::pltrack ALIAS pltrack_lib)
