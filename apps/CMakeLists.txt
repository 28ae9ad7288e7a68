add_executable(pltrack
  main.cpp
  cmd_info.cpp
  cmd_track.cpp
  cmd_convert.cpp
  cmd_replay.cpp
  cmd_batch.cpp
  cmd_simulate.cpp
  cmd_evaluate.cpp
  cmd_devices.cpp
  cmd_render.cpp
  cmd_plot.cpp
  progress.cpp
  help.cpp
)
target_compile_definitions(pltrack PRIVATE PLTRACK_VERSION="${PROJECT_VERSION}")
target_link_libraries(pltrack PRIVATE pltrack_pipeline pltrack_sim pltrack_render)
# The CLI lands at build/pltrack.
set_target_properties(pltrack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# `pltrack plot` finds its script beside the binary, as in an installed tree
# (cmd_plot.cpp): also from a build folder outside the source tree.
configure_file(${PLTRACK_ROOT}/tools/plot.py ${CMAKE_BINARY_DIR}/share/pltrack/plot.py COPYONLY)
