pltrack_add_test(test_sim
  SOURCES
    test_simulator.cpp
    test_truth.cpp
    test_evaluate.cpp
    test_quality.cpp
    test_sim_cli.cpp
  LIBS pltrack_sim pltrack_pipeline)
