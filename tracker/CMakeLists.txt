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
  motion.cpp
  commit.cpp
  ticks.cpp
  tracker.cpp
)
target_include_directories(pltrack_tracker PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_tracker PUBLIC pltrack_core Eigen3::Eigen)
