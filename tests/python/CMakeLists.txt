# The Python module as a user imports it: the test script and the README's
# example, run by the interpreter the module was built for.
if(TARGET pltrack_python)
  foreach(test test_module test_readme_example)
    add_test(NAME python_${test} COMMAND ${PLTRACK_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${test}.py)
    set_tests_properties(python_${test} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=$<TARGET_FILE_DIR:pltrack_python>;PLTRACK_BINARY=$<TARGET_FILE:pltrack>;PLTRACK_SOURCE_DIR=${PLTRACK_ROOT}")
  endforeach()
endif()
