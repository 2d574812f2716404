<?xml version="1.0"?>
<!-- The ROS package of the node, so that roslaunch finds it (docs/ros.md, "The launch file",
     "Install"): in the build tree build/<preset>/ros (ROS_PACKAGE_PATH=build/release/ros),
     installed PREFIX/share/asvnav (ROS_PACKAGE_PATH=PREFIX/share; /usr/share is Debian's
     default). -->
<package format="2">
  <name>asvnav</name>
  <version>0.1.0</version>
  <description>State estimation of an autonomous survey vessel: the asvnav_ros node.</description>
  <maintainer email="asvnav@example.org">asvnav</maintainer>
  <license>proprietary</license>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
