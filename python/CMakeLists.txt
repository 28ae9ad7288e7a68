# The pltrack Python module (pybind11 + numpy), built into build/python/
# when Debian's pybind11-dev and python3-numpy are there.
#
# Debian's pybind11 and numpy belong to /usr/bin/python3, which need not be
# the python3 first on PATH: use it unless the caller names another.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
set(PLTRACK_PYTHON_MISSING "")
if(PLTRACK_SANITIZE OR PLTRACK_TSAN)
  # An ASan module cannot be loaded into an uninstrumented interpreter.
  set(PLTRACK_PYTHON_MISSING "a sanitizer build (PLTRACK_SANITIZE or PLTRACK_TSAN) is on")
elseif(NOT Python_FOUND)
  set(PLTRACK_PYTHON_MISSING "no Python headers (python3-dev)")
elseif(NOT pybind11_FOUND)
  set(PLTRACK_PYTHON_MISSING "no pybind11 (pybind11-dev)")
else()
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE numpy_status OUTPUT_QUIET ERROR_QUIET)
  if(NOT numpy_status EQUAL 0)
    set(PLTRACK_PYTHON_MISSING "no numpy for ${Python_EXECUTABLE} (python3-numpy)")
  endif()
endif()
if(PLTRACK_PYTHON_MISSING)
  message(STATUS "Python module not built: ${PLTRACK_PYTHON_MISSING}")
  return()
endif()

# No link-time optimization: pybind11 adds a plain -flto otherwise, and
# g++ 12 warns at every link that its LTRANS jobs run serially; the module's
# wrappers gain nothing from it (the work is in pltrack_pipeline, built
# without LTO like every other target). Defining the variable is what makes
# pybind11_add_module leave pybind11::lto out.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
# The package build/python/pltrack/: the compiled core (_pltrack) beside
# the Python files of python/pltrack/ (copied at every build).
pybind11_add_module(pltrack_python module.cpp arrays.cpp)
set_target_properties(pltrack_python PROPERTIES OUTPUT_NAME _pltrack LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/pltrack)
target_link_libraries(pltrack_python PRIVATE pltrack_pipeline)
if(TARGET pltrack-hdf5-reader)
  add_dependencies(pltrack_python pltrack-hdf5-reader)  # the module reads HDF5 through it (setup.py ships it)
endif()
set(PLTRACK_PYTHON_FILES ${CMAKE_CURRENT_SOURCE_DIR}/pltrack/__init__.py ${CMAKE_CURRENT_SOURCE_DIR}/pltrack/dask.py)
add_custom_command(TARGET pltrack_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PLTRACK_PYTHON_FILES} ${CMAKE_BINARY_DIR}/python/pltrack/)
set(PLTRACK_PYTHON_FILES ${PLTRACK_PYTHON_FILES} PARENT_SCOPE)
# For tests/python: the interpreter the module is built for.
set(PLTRACK_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
