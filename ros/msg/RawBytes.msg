# One chunk of a device's bytes as the node received it (docs/ros.md, "Topics": raw).
# header.stamp: the host receive time of the chunk, on ROS time; header.frame_id: empty.
Header header
# The device's name in the live file (stim300, gnss, encoders).
string device
# Its recording protocol (docs/sensors.md, "Recordings"): stim300-0x93, nmea0183, asvnav-enc.
string protocol
# The bytes, exactly as read.
uint8[] data
