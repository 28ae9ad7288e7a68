# pltrack_render: frames of events with tracked (and true) lines drawn on
# them, written as PNG (libpng), GIF (giflib) or mp4 (ffmpeg through a pipe).
find_package(PNG REQUIRED)
find_package(GIF REQUIRED)

add_library(pltrack_render
  image.cpp
  font.cpp
  frame.cpp
  line_rows.cpp
  event_window.cpp
  sink.cpp
  png_sink.cpp
  gif_sink.cpp
  mp4_sink.cpp
  render_run.cpp
)
target_include_directories(pltrack_render PUBLIC ${PLTRACK_ROOT})
# csv_table (tracks and truth CSVs) lives in sim.
target_link_libraries(pltrack_render PUBLIC pltrack_core pltrack_io PRIVATE pltrack_sim PNG::PNG GIF::GIF)
