# The ROS 1 node (docs/ros.md), built when Debian's roscpp is found (ASVNAV_BUILD_ROS).
# The frame conversion at the ROS boundary: no ROS header, tested on its own (tests/ros).
add_library(asvnav_ros_frames STATIC frames.cpp)
target_include_directories(asvnav_ros_frames PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(asvnav_ros_frames PRIVATE ${ASVNAV_WARNINGS})
target_link_libraries(asvnav_ros_frames PUBLIC asvnav_core)

# The messages and publishers, as C++17: ROS 1's generated message headers use
# std::allocator<void>::rebind, which C++20 removed (publisher.h). Debian's ROS packages ship
# pkg-config files (roscpp.pc, tf2_ros.pc); their headers are system includes, so their
# warnings do not stop the -Werror build.
add_library(asvnav_ros_publisher STATIC publisher.cpp messages.cpp)
set_target_properties(asvnav_ros_publisher PROPERTIES CXX_STANDARD 17)
target_compile_options(asvnav_ros_publisher PRIVATE ${ASVNAV_WARNINGS})
target_link_libraries(asvnav_ros_publisher PUBLIC asvnav_core asvnav_geo asvnav_filter
  asvnav_sensors asvnav_ros_frames PRIVATE PkgConfig::ROS)

add_executable(asvnav_ros asvnav_ros.cpp)
target_compile_options(asvnav_ros PRIVATE ${ASVNAV_WARNINGS})
target_compile_definitions(asvnav_ros PRIVATE ASVNAV_VERSION="${PROJECT_VERSION}")
target_link_libraries(asvnav_ros PRIVATE asvnav_all asvnav_ros_publisher PkgConfig::ROS)
set_target_properties(asvnav_ros PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The build tree's ROS package (ROS_PACKAGE_PATH=build/<preset>/ros): package.xml, the launch
# file and the node, for `roslaunch asvnav asvnav.launch` (docs/ros.md).
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)
configure_file(launch/asvnav.launch ${CMAKE_CURRENT_BINARY_DIR}/launch/asvnav.launch COPYONLY)
add_custom_command(TARGET asvnav_ros POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:asvnav_ros>
    ${CMAKE_CURRENT_BINARY_DIR}/asvnav_ros)
