find_package(PNG REQUIRED)
pltrack_add_test(test_apps
  SOURCES
    test_help.cpp
    test_outputs.cpp
    test_progress.cpp
    test_plot.cpp
    test_batch.cpp
    test_delay_histogram.cpp
  LIBS pltrack_pipeline PNG::PNG)
# 50 kill -9 at random moments of track, convert, render and batch: outputs
# old or complete, no temporary file left after the next run.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME Outputs.KilledRunsLeaveOldOrCompleteOutputsAndNoLitter
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_kills.sh $<TARGET_FILE:pltrack>)
  set_tests_properties(Outputs.KilledRunsLeaveOldOrCompleteOutputsAndNoLitter PROPERTIES TIMEOUT 600)
endif()
