# pltrack_tbb: the oneTBB backend (per-event work on every core, the shared
# sequential commit) and its pipelined whole-stream driver.
add_library(pltrack_tbb
  tile_filter.cpp
  match_grid.cpp
  tbb_backend.cpp
  feed.cpp
  contention_guard.cpp
)
target_include_directories(pltrack_tbb PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_tbb PUBLIC pltrack_tracker pltrack_reference TBB::tbb)
target_compile_definitions(pltrack_tbb PUBLIC PLTRACK_HAVE_TBB)
