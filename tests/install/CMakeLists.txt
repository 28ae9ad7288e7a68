# pltrack as a user installs it: the install tree (relocatable, the embed
# example built against it, pkg-config, the Python module), the Debian
# package, and `pip install .` into a venv. Native builds without a
# sanitizer only (an instrumented libpltrack cannot be loaded by the plain
# example program).
if(NOT CMAKE_CROSSCOMPILING AND NOT PLTRACK_SANITIZE AND NOT PLTRACK_TSAN)
  add_test(NAME Install.TreeIsRelocatableAndTheExampleGivesTheClisRows
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install_tree.sh ${CMAKE_BINARY_DIR} ${PLTRACK_ROOT})
  add_test(NAME Install.DebianPackageUnpacksAndRuns
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_deb.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(Install.TreeIsRelocatableAndTheExampleGivesTheClisRows Install.DebianPackageUnpacksAndRuns
                       PROPERTIES TIMEOUT 600 RESOURCE_LOCK install)
  if(TARGET pltrack_python)
    add_test(NAME Install.PipInstallFromTheCheckout
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_pip.sh ${PLTRACK_ROOT} ${PLTRACK_PYTHON_EXECUTABLE} $<TARGET_FILE:pltrack>)
    set_tests_properties(Install.PipInstallFromTheCheckout PROPERTIES TIMEOUT 1200)
  endif()
endif()
