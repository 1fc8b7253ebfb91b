<?xml version="1.0"?>
<package format="3">
  <name>airpath_mocap</name>
  <version>0.1.0</version>
  <description>OptiTrack motion capture: NatNet 2.5-4.1 codec, client component, simulated Motive server, pose fusion with odometry and the odometry-only fallback pose, and the `airpath mocap` verb.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>libcli11-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <test_depend>iproute2</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
