find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module; each module's tests live in its folder.
# pltrack_add_test(NAME SOURCES... LIBS ...)
function(pltrack_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PLTRACK_ROOT})
  target_compile_definitions(${name} PRIVATE PLTRACK_SOURCE_DIR="${PLTRACK_ROOT}"
                                             PLTRACK_BINARY="$<TARGET_FILE:pltrack>")
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  add_dependencies(${name} pltrack)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# One folder per module; each module's tests live in its folder.
foreach(module tracker io sim opencl tbb regression render apps python)
  add_subdirectory(${module})
endforeach()
