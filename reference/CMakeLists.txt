# pltrack_reference: the scalar backend, every verdict by the rule functions
# of tracker/, event after event. Single-threaded: the oracle.
add_library(pltrack_reference
  reference_backend.cpp
  match_index.cpp
)
target_include_directories(pltrack_reference PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_reference PUBLIC pltrack_tracker)
