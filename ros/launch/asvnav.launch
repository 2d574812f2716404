<!-- The thesis's system (ch. 4.3: imu_driver_node, gps_driver_node, thrust_node, angle_node and
     the fusion) as one process, asvnav_ros, with the thesis's topics /imu_data and /gps_data
     (docs/ros.md, "The launch file", says why one process).
     roslaunch asvnav asvnav.launch config:=$PWD/config/live/falcon360t.yaml
       [devices:="{stim300: 'serial:/dev/ttyUSB0?baud=921600'}"] [duration_s:=S] -->
<launch>
  <arg name="config" doc="the live file, config/live/*.yaml (docs/live.md)"/>
  <arg name="devices" default="{}" doc="devices replacing the live file's: {NAME: URI}"/>
  <arg name="duration_s" default="0.0" doc="stop after S seconds (0: at shutdown)"/>
  <node pkg="asvnav" type="asvnav_ros" name="asvnav" required="true" output="screen"
        clear_params="true">
    <param name="config" value="$(arg config)"/>
    <rosparam param="devices" subst_value="true">$(arg devices)</rosparam>
    <param name="duration_s" value="$(arg duration_s)"/>
    <remap from="imu/data" to="/imu_data"/>
    <remap from="gnss/fix" to="/gps_data"/>
  </node>
</launch>
