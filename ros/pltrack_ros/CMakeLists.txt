# pltrack_node over the installed pltrack library (find_package(pltrack):
# CMAKE_PREFIX_PATH names its prefix), and two tools of scripts/ros-check.sh:
# pltrack_lines_to_csv (LineArray messages -> the tracks CSV) and
# pltrack_make_bag (a recording -> a bag of one of the event message types).
cmake_minimum_required(VERSION 3.10)
project(pltrack_ros CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
find_package(catkin REQUIRED COMPONENTS roscpp topic_tools std_msgs visualization_msgs pltrack_msgs rosbag
                                        dvs_msgs prophesee_event_msgs event_camera_msgs)
find_package(pltrack 0.1 REQUIRED)
catkin_package()
include_directories(${catkin_INCLUDE_DIRS})

add_executable(pltrack_node src/pltrack_node.cpp src/line_markers.cpp)
target_link_libraries(pltrack_node ${catkin_LIBRARIES} pltrack::pltrack)
add_dependencies(pltrack_node ${catkin_EXPORTED_TARGETS})

add_executable(pltrack_lines_to_csv src/lines_to_csv.cpp)
target_link_libraries(pltrack_lines_to_csv ${catkin_LIBRARIES} pltrack::pltrack)
add_dependencies(pltrack_lines_to_csv ${catkin_EXPORTED_TARGETS})

add_executable(pltrack_make_bag src/make_bag.cpp)
target_link_libraries(pltrack_make_bag ${catkin_LIBRARIES} pltrack::pltrack)
add_dependencies(pltrack_make_bag ${catkin_EXPORTED_TARGETS})

install(TARGETS pltrack_node pltrack_lines_to_csv RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
