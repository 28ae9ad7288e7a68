find_package(PNG REQUIRED)
pltrack_add_test(test_render
  SOURCES
    test_image.cpp
    test_frame.cpp
    test_line_rows.cpp
    test_event_window.cpp
    test_render_cli.cpp
  LIBS pltrack_render pltrack_sim PNG::PNG)
