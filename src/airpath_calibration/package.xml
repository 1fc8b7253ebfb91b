<?xml version="1.0"?>
<package format="3">
  <name>airpath_calibration</name>
  <version>0.1.0</version>
  <description>Calibration of the robot as it really is: a bounded excitation drive, estimators of the actuator dead time and wheel lag, wheel scales and base, gyro scale and bias, the rigid body's mounting offset and the mocap latency from commands, odometry, gyro and mocap; the Calibrator component and `airpath calibrate`, which writes a params file for `airpath run --params-file`.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>airpath_kobuki</depend>
  <depend>airpath_mocap</depend>
  <depend>airpath_cli</depend>
  <depend>libeigen3-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>nlohmann-json3-dev</depend>
  <depend>libcli11-dev</depend>
  <depend>libyaml-cpp-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
