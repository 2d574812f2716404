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
# The message asvnav/RawBytes (raw_bytes.h) takes its text from msg/RawBytes.msg.
file(READ msg/RawBytes.msg ASVNAV_RAW_BYTES_MSG)
configure_file(raw_bytes_definition.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/raw_bytes_definition.h
  @ONLY)
add_library(asvnav_ros_publisher STATIC publisher.cpp messages.cpp subscriber.cpp)
set_target_properties(asvnav_ros_publisher PROPERTIES CXX_STANDARD 17)
target_compile_options(asvnav_ros_publisher PRIVATE ${ASVNAV_WARNINGS})
target_include_directories(asvnav_ros_publisher PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(asvnav_ros_publisher PUBLIC asvnav_core asvnav_geo asvnav_filter
  asvnav_sensors asvnav_ros_frames PRIVATE PkgConfig::ROS)

# The fusion-only mode's core (fusion.h): no ROS header, C++20 like the library.
add_library(asvnav_ros_fusion STATIC fusion.cpp)
target_compile_options(asvnav_ros_fusion PRIVATE ${ASVNAV_WARNINGS})
target_include_directories(asvnav_ros_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(asvnav_ros_fusion PUBLIC asvnav_nav asvnav_sensors asvnav_geo)

# Bags (bag.h) through Debian's rosbag_storage (librosbag-storage-dev), C++17. Its pkg-config
# file requires a pluginlib.pc that Debian does not ship, and bag.h includes pluginlib and
# class_loader headers, which Debian installs in folders of their own (ROS 2's layout).
find_library(ROSBAG_STORAGE_LIB rosbag_storage)
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h)
if(NOT ROSBAG_STORAGE_LIB OR NOT ROSBAG_INCLUDE_DIR)
  message(FATAL_ERROR "ASVNAV_BUILD_ROS needs Debian's rosbag_storage (librosbag-storage-dev; "
                      "scripts/install-deps installs it)")
endif()
add_library(asvnav_ros_bag STATIC bag.cpp)
set_target_properties(asvnav_ros_bag PROPERTIES CXX_STANDARD 17)
target_compile_options(asvnav_ros_bag PRIVATE ${ASVNAV_WARNINGS})
target_include_directories(asvnav_ros_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(asvnav_ros_bag SYSTEM PRIVATE ${ROSBAG_INCLUDE_DIR}
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcutils /usr/include/rcpputils
  /usr/include/ament_index_cpp)
target_link_libraries(asvnav_ros_bag PUBLIC asvnav_ros_publisher PRIVATE ${ROSBAG_STORAGE_LIB}
  PkgConfig::ROS)

# asvnav's bag subcommands (export-bag, import-bag) and `asvnav filter --bag`: only in a build
# with ROS (docs/ros.md, "Bags").
target_sources(asvnav PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bag_command.cpp)
target_include_directories(asvnav PRIVATE ${PROJECT_SOURCE_DIR}/apps/asvnav)
target_compile_definitions(asvnav PRIVATE ASVNAV_WITH_ROS=1)
target_link_libraries(asvnav PRIVATE asvnav_ros_bag asvnav_ros_fusion)

add_executable(asvnav_ros asvnav_ros.cpp)
target_compile_options(asvnav_ros PRIVATE ${ASVNAV_WARNINGS})
target_compile_definitions(asvnav_ros PRIVATE ASVNAV_VERSION="${PROJECT_VERSION}")
target_link_libraries(asvnav_ros PRIVATE asvnav_all asvnav_ros_publisher asvnav_ros_fusion
  PkgConfig::ROS)
set_target_properties(asvnav_ros PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The build tree's ROS package (ROS_PACKAGE_PATH=build/<preset>/ros): package.xml, the launch
# file and the node, for `roslaunch asvnav asvnav.launch` (docs/ros.md).
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)
configure_file(launch/asvnav.launch ${CMAKE_CURRENT_BINARY_DIR}/launch/asvnav.launch COPYONLY)
configure_file(launch/fusion.launch ${CMAKE_CURRENT_BINARY_DIR}/launch/fusion.launch COPYONLY)
add_custom_command(TARGET asvnav_ros POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:asvnav_ros>
    ${CMAKE_CURRENT_BINARY_DIR}/asvnav_ros)

# The installed ROS package (docs/ros.md, "Install"): share/asvnav/package.xml and the launch
# files in share/asvnav/launch, the node in bin/ beside asvnav, and a link to it in
# share/asvnav, where roslaunch and rosrun look for a package's executables (roslib's
# find_resource: the package's folder; catkin's lib/<package> is searched only in catkin
# workspaces and /usr). Debian's rospkg finds packages in /usr/share (the Debian package's
# prefix) and in ROS_PACKAGE_PATH (PREFIX/share for any other prefix).
install(TARGETS asvnav_ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/asvnav)
install(FILES launch/asvnav.launch launch/fusion.launch DESTINATION ${CMAKE_INSTALL_DATADIR}/asvnav/launch)
file(RELATIVE_PATH asvnav_ros_link_target /${CMAKE_INSTALL_DATADIR}/asvnav
  /${CMAKE_INSTALL_BINDIR}/asvnav_ros)
install(CODE "file(CREATE_LINK ${asvnav_ros_link_target}
  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/asvnav/asvnav_ros\" SYMBOLIC)")
