add_library(pltrack_io
  file.cpp
  sensor.cpp
  text_format.cpp
  binary_format.cpp
  open.cpp
)
target_include_directories(pltrack_io PUBLIC ${PLTRACK_ROOT})
