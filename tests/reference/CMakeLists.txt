pltrack_add_test(test_reference
  SOURCES
    test_params.cpp
  LIBS pltrack_pipeline)
