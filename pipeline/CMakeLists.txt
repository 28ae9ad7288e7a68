add_library(pltrack_pipeline
  recorder.cpp
  track_run.cpp
  params_json.cpp
  backends.cpp
  batch.cpp
)
target_include_directories(pltrack_pipeline PUBLIC ${PLTRACK_ROOT})
target_link_libraries(pltrack_pipeline PUBLIC pltrack_tracker pltrack_reference pltrack_io)
if(TARGET pltrack_opencl)
  target_link_libraries(pltrack_pipeline PUBLIC pltrack_opencl)  # defines PLTRACK_HAVE_OPENCL
endif()
if(TARGET pltrack_tbb)
  target_link_libraries(pltrack_pipeline PUBLIC pltrack_tbb)  # defines PLTRACK_HAVE_TBB
endif()
