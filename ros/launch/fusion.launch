<!-- The fusion-only mode (docs/ros.md, "Fusion-only mode"): asvnav's estimators on other drivers'
     sensor topics, the estimates on the node's topics (odometry, pose, /tf, map_origin).
     roslaunch asvnav fusion.launch config:=$PWD/config/live/falcon360t.yaml
       imu:=/imu/data fix:=/gnss/fix heading:=/gnss/heading vel:=/gnss/vel
       thruster:=/thruster/state [inclinometer:=/imu/inclinometer | use_inclinometer:=false] -->
<launch>
  <arg name="config" doc="the live file, config/live/*.yaml (docs/live.md): the estimators' files"/>
  <arg name="imu" default="/imu/data" doc="sensor_msgs/Imu: rates and specific force"/>
  <arg name="inclinometer" default="/imu/inclinometer"
       doc="geometry_msgs/Vector3Stamped: the inclinometer's specific force (asvnav's own IMU)"/>
  <arg name="use_inclinometer" default="true"
       doc="false: the accelerometer serves as the inclinometer (docs/deviations.md)"/>
  <arg name="fix" default="/gnss/fix" doc="sensor_msgs/NavSatFix"/>
  <arg name="heading" default="/gnss/heading" doc="sensor_msgs/Imu: the dual-antenna heading"/>
  <arg name="vel" default="/gnss/vel" doc="geometry_msgs/TwistWithCovarianceStamped, ENU"/>
  <arg name="thruster" default="/thruster/state" doc="sensor_msgs/JointState: joint thruster"/>
  <arg name="duration_s" default="0.0" doc="stop after S seconds (0: at shutdown)"/>
  <node pkg="asvnav" type="asvnav_ros" name="asvnav" required="true" output="screen"
        clear_params="true">
    <param name="config" value="$(arg config)"/>
    <param name="mode" value="fusion"/>
    <param name="use_inclinometer" value="$(arg use_inclinometer)"/>
    <param name="duration_s" value="$(arg duration_s)"/>
    <remap from="imu/data" to="$(arg imu)"/>
    <remap from="imu/inclinometer" to="$(arg inclinometer)"/>
    <remap from="gnss/fix" to="$(arg fix)"/>
    <remap from="gnss/heading" to="$(arg heading)"/>
    <remap from="gnss/vel" to="$(arg vel)"/>
    <remap from="thruster/state" to="$(arg thruster)"/>
  </node>
</launch>
