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

# The HDF5 reader's helper process (io/hdf5_isolated.cpp): libhdf5 decodes
# untrusted files there, so that a crash of libhdf5 is an error, not a
# crash of pltrack. It lands where io/hdf5_isolated.cpp looks for it: in
# libexec/pltrack/ of the build folder, as in the install tree.
if(PLTRACK_HAVE_HDF5)
  add_executable(pltrack-hdf5-reader hdf5_helper.cpp)
  target_link_libraries(pltrack-hdf5-reader PRIVATE pltrack_io)
  set_target_properties(pltrack-hdf5-reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/libexec/pltrack)
  # Every reader of HDF5 files in the build (the CLI, the tests, the Python
  # module) finds it there, so it is built with them.
  add_dependencies(pltrack pltrack-hdf5-reader)
endif()
