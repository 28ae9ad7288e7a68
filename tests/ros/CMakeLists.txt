# The ROS node end to end (scripts/ros-check.sh): a real roscore, rosbag
# play, the node's LineArray rows against `pltrack track BAG`, for bags of
# each of the three event message types. Native builds without a sanitizer,
# where ROS is installed (scripts/install-deps.sh installs it).
find_program(PLTRACK_CATKIN_MAKE catkin_make)
if(NOT CMAKE_CROSSCOMPILING AND NOT PLTRACK_SANITIZE AND NOT PLTRACK_TSAN)
  if(PLTRACK_CATKIN_MAKE)
    add_test(NAME Ros.NodeRowsEqualTheClisForEveryMessageType
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ros.sh ${PLTRACK_ROOT} $<TARGET_FILE:pltrack>)
    set_tests_properties(Ros.NodeRowsEqualTheClisForEveryMessageType PROPERTIES TIMEOUT 1200 RESOURCE_LOCK install)
  else()
    message(STATUS "ROS 1 not found (catkin_make): the ROS node test is left out (scripts/install-deps.sh installs ROS)")
  endif()
endif()
