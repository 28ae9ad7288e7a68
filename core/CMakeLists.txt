# pltrack_core: the vocabulary every module speaks (event and time types,
# the batch sizes). Header-only; depends on nothing.
add_library(pltrack_core INTERFACE)
target_include_directories(pltrack_core INTERFACE ${PLTRACK_ROOT})
