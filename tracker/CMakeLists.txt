# pltrack_tracker: the tracker's state and everything that changes it (the
# sequential commit, ticks, fits, IDs), the pure rule functions (filter
# verdict, line and cluster distance tests) and the Backend interface. Every
# backend (reference/, host/) drives this same engine.
add_library(pltrack_tracker
  params.cpp
  geometry.cpp
  sae_filter.cpp
  chain.cpp
  runs.cpp
  objects.cpp
  commit.cpp
  ticks.cpp
  line_checks.cpp
  line_ids.cpp
  tracker.cpp
  read_ahead.cpp
  # Beyond the spec (preset robust): one file per rule, called through the
  # hooks of extensions/extensions.hpp.
  extensions/extensions.cpp
  extensions/flanks.cpp
  extensions/centre_correction.cpp
  extensions/occupancy.cpp
  extensions/crossings.cpp
  extensions/scene_motion.cpp
  extensions/id_handover.cpp
  extensions/birth_join.cpp
  extensions/motion_model.cpp
  extensions/stall.cpp
  extensions/merge_evidence.cpp
)
target_include_directories(pltrack_tracker PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_tracker PUBLIC pltrack_core Eigen3::Eigen Threads::Threads)
