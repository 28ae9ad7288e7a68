# The Python module as a user imports it: the test script and the README's
# example, run by the interpreter the module was built for.
if(TARGET pltrack_python)
  set(python_tests test_module test_readme_example)
  execute_process(COMMAND ${PLTRACK_PYTHON_EXECUTABLE} -c "import distributed" RESULT_VARIABLE no_dask OUTPUT_QUIET ERROR_QUIET)
  if(no_dask EQUAL 0)
    list(APPEND python_tests test_dask)
  else()
    message(STATUS "dask.distributed not found for ${PLTRACK_PYTHON_EXECUTABLE}: tests/python/test_dask.py left out (python3-distributed)")
  endif()
  foreach(test ${python_tests})
    add_test(NAME python_${test} COMMAND ${PLTRACK_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${test}.py)
    set_tests_properties(python_${test} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PLTRACK_BINARY=$<TARGET_FILE:pltrack>;PLTRACK_SOURCE_DIR=${PLTRACK_ROOT}")
  endforeach()
endif()
