find_package(GTest REQUIRED)
include(GoogleTest)

# The CLI the tests run. A cross build (cmake/aarch64-linux-gnu.cmake) runs
# it through the emulator: a two-line script that tests can run like the binary.
set(PLTRACK_TEST_CLI "$<TARGET_FILE:pltrack>")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _pltrack_emulator)
  set(PLTRACK_TEST_CLI "${CMAKE_BINARY_DIR}/pltrack-emulated")
  file(GENERATE OUTPUT ${PLTRACK_TEST_CLI}
       CONTENT "#!/bin/sh\nexec ${_pltrack_emulator} \"$<TARGET_FILE:pltrack>\" \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endif()

# One test executable per module; each module's tests live in its folder.
# pltrack_add_test(NAME SOURCES... LIBS ...)
function(pltrack_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PLTRACK_ROOT})
  target_compile_definitions(${name} PRIVATE PLTRACK_SOURCE_DIR="${PLTRACK_ROOT}"
                                             PLTRACK_BINARY="${PLTRACK_TEST_CLI}")
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  add_dependencies(${name} pltrack)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# One folder per module; each module's tests live in its folder.
foreach(module tracker io sim opencl tbb regression render apps python api install ros)
  add_subdirectory(${module})
endforeach()
