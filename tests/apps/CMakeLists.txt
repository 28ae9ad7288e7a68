find_package(PNG REQUIRED)
pltrack_add_test(test_apps
  SOURCES
    test_help.cpp
    test_outputs.cpp
    test_progress.cpp
    test_plot.cpp
    test_batch.cpp
  LIBS pltrack_pipeline PNG::PNG)
