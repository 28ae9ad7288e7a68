# The public C++ API (include/pltrack/pltrack.hpp) through the shared
# library, as an embedding program uses it: only the public header.
pltrack_add_test(test_api SOURCES test_api.cpp LIBS pltrack_lib)
