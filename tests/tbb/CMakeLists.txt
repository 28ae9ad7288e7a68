if(TARGET pltrack_tbb)
  pltrack_add_test(test_tbb
    SOURCES
      test_tile_filter.cpp
      test_match_grid.cpp
      test_identity.cpp
      test_cli.cpp
      test_crossing.cpp
      test_parallel_loop.cpp
      test_verdict_code.cpp
      test_contention_guard.cpp
    LIBS pltrack_tbb pltrack_pipeline pltrack_sim)
endif()
