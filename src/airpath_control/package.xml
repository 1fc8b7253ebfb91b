<?xml version="1.0"?>
<package format="3">
  <name>airpath_control</name>
  <version>0.1.0</version>
  <description>Path following: the seed's 1 Hz arc law as the baseline, regulated pure pursuit and Kanayama trajectory tracking at 50 Hz with latency prediction, within the Kobuki's speed and acceleration limits; follow mode (a moving target at a stand-off); the PathFollower component; a closed-loop harness on the simulated Kobuki and the tracking benchmark.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>airpath_planning</depend>
  <depend>airpath_kobuki</depend>
  <depend>airpath_mocap</depend>
  <depend>airpath_calibration</depend>
  <depend>airpath_eval</depend>
  <depend>libcli11-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
