find_package(benchmark REQUIRED)

# pltrack_add_bench(NAME SOURCES... LIBS ...)
function(pltrack_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_include_directories(${name} PRIVATE ${PLTRACK_ROOT})
  target_compile_definitions(${name} PRIVATE PLTRACK_SOURCE_DIR="${PLTRACK_ROOT}")
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
endfunction()

pltrack_add_bench(bench_reference SOURCES bench_reference.cpp LIBS pltrack_reference pltrack_io)
# Both backends side by side (scripts/bench-backends.sh); the opencl one where it is built.
pltrack_add_bench(bench_backends SOURCES bench_backends.cpp LIBS pltrack_pipeline pltrack_sim)
# The per-step benchmarks (scripts/bench.sh, docs/performance.md).
pltrack_add_bench(bench_steps SOURCES bench_steps.cpp LIBS pltrack_pipeline pltrack_sim)
# The round trip of a cache line between two CPUs (the scripts print it beside the tbb figures).
add_executable(core_latency core_latency.cpp)
target_link_libraries(core_latency PRIVATE Threads::Threads)
if(TARGET pltrack_tbb)
  # Whole runs, reference vs tbb at each thread count (scripts/bench-tbb.sh).
  pltrack_add_bench(bench_tbb SOURCES bench_tbb.cpp LIBS pltrack_pipeline)
endif()
# Live latency of `pltrack track -` fed by a replay (scripts/latency.sh).
add_executable(bench_latency latency.cpp)
target_link_libraries(bench_latency PRIVATE pltrack_io Threads::Threads)
