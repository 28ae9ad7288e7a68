add_library(pltrack_reference
  params.cpp
  geometry.cpp
  sae_filter.cpp
  chain.cpp
  runs.cpp
  objects.cpp
  commit.cpp
  ticks.cpp
  reference_backend.cpp
  tracker.cpp
)
target_include_directories(pltrack_reference PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_reference PUBLIC Eigen3::Eigen)
