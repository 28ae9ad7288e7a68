# The public C++ API (include/pltrack/pltrack.hpp) through the shared
# library, as an embedding program uses it: only the public header (and the
# test bag writer, which compresses chunks itself).
find_package(BZip2 REQUIRED)
pltrack_add_test(test_api SOURCES test_api.cpp LIBS pltrack_lib PkgConfig::LZ4 BZip2::BZip2)
