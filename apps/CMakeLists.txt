add_executable(pltrack
  main.cpp
  cmd_info.cpp
  cmd_track.cpp
  cmd_convert.cpp
)
target_link_libraries(pltrack PRIVATE pltrack_pipeline)
# The CLI lands at build/pltrack.
set_target_properties(pltrack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
