# Pinned output digests: no speed or structure change may alter behaviour
# silently. digests.txt changes only with a deliberate behaviour change.
pltrack_add_test(test_regression
  SOURCES
    test_digests.cpp
  LIBS pltrack_pipeline pltrack_sim)
target_compile_definitions(test_regression PRIVATE
  PLTRACK_DIGESTS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/digests.txt")
