# pltrack_sim: event-camera simulator with ground truth, and the tracking
# quality evaluation against that ground truth.
add_library(pltrack_sim
  motion.cpp
  scene.cpp
  texture.cpp
  renderer.cpp
  pixel_array.cpp
  noise.cpp
  simulator.cpp
  flight_plan.cpp
  sim_params.cpp
  scenarios.cpp
  truth.cpp
  sim_run.cpp
  csv_table.cpp
  eval_read.cpp
  evaluate.cpp
  eval_report.cpp
)
target_include_directories(pltrack_sim PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_sim PUBLIC pltrack_core pltrack_io)
